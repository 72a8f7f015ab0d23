//! Planning throughput: the dense CAM-like finishing pass (0.01-0.1 mm segments) through the
//! whole pipeline after the interpreter (blending, intervals, lookahead with a 1000-segment
//! window, pieces), in blocks per second.

use contour_gcode::config::InterpConfig;
use contour_gcode::{Output, Program, dialect};
use contour_plan::Limits;
use contour_plan::ceiling::{DynamicsTable, MachineLimits};
use contour_plan::offline::{Builder, Input, plan_all};
use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

/// Blocks in the benchmarked program.
const BLOCKS: usize = 100_000;

fn machine() -> MachineLimits {
    MachineLimits {
        limits: Limits {
            velocity: [500.0, 500.0, 500.0, 0.0, 0.0, 0.0],
            rapid: [500.0, 500.0, 500.0, 0.0, 0.0, 0.0],
            acceleration: [5000.0, 5000.0, 5000.0, 0.0, 0.0, 0.0],
            jerk: [100_000.0, 100_000.0, 100_000.0, 0.0, 0.0, 0.0],
        },
        dynamics: DynamicsTable::default(),
        period_s: 125e-6,
        chord_mm: 0.001,
    }
}

fn inputs(text: &[u8]) -> Vec<Input> {
    let mut b = Builder::for_machine(machine());
    for o in Program::new(text, dialect::detect(text), InterpConfig::default()) {
        if let Output::Command(c) = o {
            b.command(&c, 0.028).expect("the sample is valid");
        }
    }
    b.finish().1
}

fn bench(c: &mut Criterion) {
    let mut text = Vec::new();
    contour_samples::dense_finishing(&mut text, BLOCKS).expect("generate");
    let ready = inputs(&text);
    let mut g = c.benchmark_group("plan");
    g.sample_size(10);
    g.throughput(Throughput::Elements(BLOCKS as u64));
    // The inputs are cloned outside the timed part: copying 16 000 curves with their tables
    // is not planning.
    g.bench_function("dense_100k_lookahead_1000", |b| {
        b.iter_batched(
            || ready.clone(),
            |inputs| black_box(plan_all(inputs, machine(), 1000).expect("plans")),
            BatchSize::LargeInput,
        )
    });
    g.bench_function("dense_100k_blend_and_plan", |b| {
        b.iter(|| {
            let ready = inputs(&text);
            black_box(plan_all(ready, machine(), 1000).expect("plans"))
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
