//! One interpolator cycle: `Sampler::step` (piece lookup, `Piece::sample` at `k·T`: arc-length
//! inversion and curve evaluation) plus publishing into a sink, on a line, an arc and a NURBS
//! segment; and `Piece::sample` alone for comparison.
//!
//! Run: `cargo bench -p contour-interp`.

#[path = "../tests/common/mod.rs"]
mod common;

use common::{arc, cruise, line, nurbs};
use contour_interp::{LastSink, Sink, channel};
use contour_plan::Segment;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::sync::Arc;
use std::time::Duration;

/// 125 µs, the built-in machine's period.
const T: f64 = 125e-6;
/// The bench piece lasts 10 s: 80 000 cycles, sampled in order and then again.
const DURATION_S: f64 = 10.0;
const CYCLES: u64 = 80_000;

fn bench_cycle(c: &mut Criterion, name: &str, seg: &Arc<Segment>) {
    let piece = cruise(seg, DURATION_S);
    let (mut feeder, mut sampler) = channel(4, T, [0.0; 6]);
    feeder.push(piece.clone()).unwrap();
    let mut sink = LastSink::default();
    let mut k = 0;
    c.bench_function(&format!("cycle/{name}"), |b| {
        b.iter(|| {
            let out = sampler.step(black_box(k));
            sink.publish(out.k, &out.sample, out.flags);
            k = (k + 1) % CYCLES;
        })
    });
    black_box(&sink.last);
    let mut k = 0;
    c.bench_function(&format!("piece_sample/{name}"), |b| {
        b.iter(|| {
            let s = piece.sample(black_box(k) as f64 * T);
            k = (k + 1) % CYCLES;
            black_box(s)
        })
    });
}

fn cycles(c: &mut Criterion) {
    let line = line(1, [0.0; 6], [300.0, 200.0, 10.0, 0.0, 0.0, 0.0]);
    let arc = arc(
        2,
        [50.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [50.0, 0.0, 5.0, 0.0, 0.0, 0.0],
        [0.0; 6],
        false,
    );
    let nurbs = nurbs(3, 12);
    bench_cycle(c, "line", &line);
    bench_cycle(c, "arc", &arc);
    bench_cycle(c, "nurbs", &nurbs);
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = cycles
}
criterion_main!(benches);
