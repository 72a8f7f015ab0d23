//! The stop-and-go planner on every sample program: the sampled trace keeps every axis within
//! its velocity, acceleration and jerk limits, stays on the programmed path (1e-9 mm: nothing
//! is blended) and ends exactly.

mod common;

use common::{PERIOD, limits, programmed};
use contour_plan::{Path, stopgo, verify};

fn trace(path: &Path, plan: &stopgo::Plan) -> Vec<[f64; 6]> {
    let n = (plan.duration_s / PERIOD).ceil() as usize + 3;
    let mut cursor = 0;
    (0..=n)
        .map(|k| plan.sample(path, k as f64 * PERIOD, &mut cursor).0)
        .collect()
}

fn check(text: &[u8], name: &str) -> f64 {
    let path = programmed(text);
    let plan = stopgo::plan(&path, &limits(), PERIOD, 0.001).unwrap();
    let samples = trace(&path, &plan);
    let report = verify::verify(&samples, PERIOD, &path, &limits());
    if let Err(v) = report.within(1e-6, 1e-6, 0.01, 1e-9, 1e-9) {
        panic!("{name}: {v:?}");
    }
    plan.duration_s
}

#[test]
fn a_straight_line_takes_the_closed_form_s_curve_time() {
    // 500 mm along X at F30000 (500 mm/s) with the full X limits: the time-optimal S-curve.
    let t = check(b"G1 X500 F30000\nM2\n", "line");
    let (v, a, j) = (500.0f64, 5000.0f64, 100_000.0f64);
    let closed = 500.0 / v + v / a + a / j;
    assert!((t - closed).abs() < 1e-9, "{t} vs {closed}");
}

#[test]
fn every_sample_keeps_the_limits_and_the_path() {
    for file in common::sample_programs() {
        let t = check(&std::fs::read(&file).unwrap(), &file.display().to_string());
        assert!(t > 0.0 && t.is_finite());
    }
}
