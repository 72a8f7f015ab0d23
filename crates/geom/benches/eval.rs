//! Evaluation benchmarks: degree 3 and 5, 3 and 6 axes.
//!
//! Run: `cargo bench -p contour-geom`.

use std::hint::black_box;
use std::time::Duration;

use contour_geom::{Cursor, Curve, Nurbs, Parametric, Point};
use criterion::{Criterion, criterion_group, criterion_main};

/// Smooth rational test curve: `n` control points on a wavy 3-D/6-D path,
/// uniform clamped knots on [0, 1], weights in [0.8, 1.2].
fn test_curve(degree: usize, axes: usize, n: usize) -> Nurbs {
    let points: Vec<Point> = (0..n)
        .map(|i| {
            let t = i as f64;
            let mut p = [0.0; 6];
            let vals = [
                10.0 * t,
                20.0 * (0.7 * t).sin(),
                5.0 * (0.3 * t).cos(),
                30.0 * (0.1 * t).sin(),
                15.0 * (0.2 * t).cos(),
                2.0 * t,
            ];
            p[..axes].copy_from_slice(&vals[..axes]);
            p
        })
        .collect();
    let weights = (0..n).map(|i| 1.0 + 0.2 * (1.3 * i as f64).sin()).collect();
    let inner = n - degree - 1;
    let mut knots = vec![0.0; degree + 1];
    knots.extend((1..=inner).map(|i| i as f64 / (inner + 1) as f64));
    knots.extend(std::iter::repeat_n(1.0, degree + 1));
    Nurbs::new(degree, knots, points, weights).unwrap()
}

/// Pseudo-random parameters in [0, 1) (fixed sequence).
fn params(k: usize) -> Vec<f64> {
    let mut x: u64 = 0x1234_5678_9abc_def1;
    (0..k)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        })
        .collect()
}

fn benches(c: &mut Criterion) {
    let us = params(1024);
    for degree in [3, 5] {
        for axes in [3, 6] {
            let nurbs = test_curve(degree, axes, 50);
            let curve = Curve::from(nurbs.clone());
            let len = curve.length();
            let mut g = c.benchmark_group(format!("p{degree}_{axes}ax"));
            g.warm_up_time(Duration::from_millis(500))
                .measurement_time(Duration::from_secs(2))
                .sample_size(40);

            let mut i = 0;
            g.bench_function("point", |b| {
                b.iter(|| {
                    i = (i + 1) & 1023;
                    black_box(nurbs.eval(black_box(us[i])))
                })
            });
            g.bench_function("point_3_derivs", |b| {
                b.iter(|| {
                    i = (i + 1) & 1023;
                    black_box(nurbs.eval_derivs(black_box(us[i])))
                })
            });
            g.bench_function("u_of_s_random", |b| {
                b.iter(|| {
                    i = (i + 1) & 1023;
                    black_box(curve.table().u_at_s(black_box(us[i] * len)))
                })
            });
            // Monotone feed: 1e5 setpoints along the curve, then wrap.
            let ds = len / 100_000.0;
            let mut s = 0.0;
            let mut cursor = Cursor::default();
            g.bench_function("u_of_s_monotone", |b| {
                b.iter(|| {
                    s += ds;
                    if s > len {
                        s = 0.0;
                    }
                    black_box(curve.table().u_at_s_cursor(black_box(s), &mut cursor))
                })
            });
            g.bench_function("setpoint_point_from_s", |b| {
                b.iter(|| {
                    s += ds;
                    if s > len {
                        s = 0.0;
                    }
                    black_box(curve.point_at_s_cursor(black_box(s), &mut cursor))
                })
            });
            g.bench_function("setpoint_derivs_from_s", |b| {
                b.iter(|| {
                    s += ds;
                    if s > len {
                        s = 0.0;
                    }
                    black_box(curve.derivs_at_s_cursor(black_box(s), &mut cursor))
                })
            });
            g.finish();
            // Keep the trait in scope for readers: the span-local API.
            black_box(nurbs.piece_count());
        }
    }
}

criterion_group!(geom, benches);
criterion_main!(geom);
