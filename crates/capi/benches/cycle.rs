//! The cycle call through the C ABI (`contour_cycle`) against `contour-interp`'s `Sampler`
//! called from Rust, on the same planned program: every cycle of it, the queue filled
//! beforehand, only the cycle calls timed. Reports the time per cycle of each.
//!
//! Run: `cargo bench -p contour-capi`.

use contour_ffi::{ContourKernel, ContourSetpoint, ContourStatus};
use contour_interp::channel;
use contour_machine::Machine;
use contour_plan::offline::{Builder, plan_all, sample_count};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// The program's pieces (planned as `contour simulate` plans) and its cycle count.
fn planned(text: &[u8], m: &Machine) -> (Vec<contour_plan::Piece>, u64) {
    let mut b = Builder::for_machine(m.planner_limits());
    let dialect = contour_gcode::dialect::detect(text);
    for o in contour_gcode::Program::new(text, dialect, m.interp_config()) {
        if let contour_gcode::Output::Command(c) = o {
            b.command(&c, m.gcode.arc_radius_tolerance_mm).unwrap();
        }
    }
    let (_, inputs) = b.finish();
    let limits = m.planner_limits();
    let plan = plan_all(inputs, limits, m.interpolator.lookahead_blocks as usize).unwrap();
    let n = sample_count(plan.duration_s, limits.period_s);
    (plan.pieces, n)
}

/// A handle with the whole program queued.
fn handle(text: &[u8], m: &Machine, capacity: usize) -> *mut ContourKernel {
    let toml = m.to_toml_string();
    let mut h = std::ptr::null_mut();
    // SAFETY: valid pointers and lengths; the handle is freed by the caller.
    unsafe {
        let s = contour_ffi::contour_new_from_toml(
            toml.as_ptr().cast(),
            toml.len(),
            capacity,
            std::ptr::null(),
            &mut h,
        );
        assert_eq!(s, ContourStatus::Ok);
        assert_eq!(
            contour_ffi::contour_push_program(h, text.as_ptr().cast(), text.len(), 0),
            ContourStatus::Ok
        );
        assert_eq!(contour_ffi::contour_finish(h), ContourStatus::Ok);
        assert_eq!(
            contour_ffi::contour_plan_ahead(h, std::ptr::null_mut()),
            ContourStatus::Ok
        );
    }
    h
}

fn bench_program(c: &mut Criterion, name: &str, file: &str) {
    let text = std::fs::read(format!(
        "{}/../../gcode-samples/{file}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let m = Machine::builtin();
    let (pieces, n) = planned(&text, &m);
    let period_s = m.planner_limits().period_s;
    let capacity = pieces.len() + 2;
    let mut group = c.benchmark_group(format!("cycle/{name}"));
    group.throughput(Throughput::Elements(n));
    group.bench_function("rust_sampler", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let (mut feeder, mut sampler) = channel(capacity, period_s, [0.0; 6]);
                for p in &pieces {
                    feeder.push(p.clone()).unwrap();
                }
                feeder.end().unwrap();
                let start = Instant::now();
                for k in 0..n {
                    black_box(sampler.step(black_box(k)));
                }
                total += start.elapsed();
            }
            total
        })
    });
    group.bench_function("c_abi", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let h = handle(&text, &m, capacity);
                let mut sp = ContourSetpoint::default();
                let start = Instant::now();
                for k in 0..n {
                    // SAFETY: a live handle and a writable setpoint.
                    black_box(unsafe { contour_ffi::contour_cycle(h, black_box(k), &mut sp) });
                    black_box(&sp);
                }
                total += start.elapsed();
                // SAFETY: the handle from `handle`, freed once.
                unsafe { contour_ffi::contour_free(h) };
            }
            total
        })
    });
    group.finish();
}

fn cycles(c: &mut Criterion) {
    bench_program(c, "pocket-arcs", "pocket-arcs.ngc");
    bench_program(c, "siemens-bspline", "siemens-bspline.mpf");
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(4));
    targets = cycles
}
criterion_main!(benches);
