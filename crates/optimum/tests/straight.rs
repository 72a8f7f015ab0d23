//! Straight rest-to-rest moves against Ruckig's time-optimal jerk-limited duration (rsruckig,
//! one degree of freedom with the path limits of the move): within 1 %, and never more than
//! the grid's tolerance below it (the optimum cannot beat the time-optimal profile).

mod common;

use common::{inputs, low_jerk};
use contour_optimum::{Settings, optimum};
use rsruckig::prelude::*;

/// Ruckig's duration (s) of a rest-to-rest move of `len_mm` with path limits `v`, `a`, `j`.
fn ruckig_s(len_mm: f64, v: f64, a: f64, j: f64) -> f64 {
    let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, 0.001);
    let mut input = InputParameter::new(None);
    input.current_position[0] = 0.0;
    input.target_position[0] = len_mm;
    input.max_velocity[0] = v;
    input.max_acceleration[0] = a;
    input.max_jerk[0] = j;
    let mut traj = Trajectory::new(None);
    otg.calculate(&input, &mut traj).expect("ruckig");
    traj.get_duration()
}

/// Optimum / Ruckig for a move given as G-code on the low-jerk machine.
fn ratio(text: &str, len_mm: f64, path: (f64, f64, f64)) -> f64 {
    let m = low_jerk();
    let o = optimum(&inputs(text, &m), &m, &Settings::default()).unwrap();
    let r = ruckig_s(len_mm, path.0, path.1, path.2);
    let q = o.duration_s / r;
    println!(
        "{len_mm} mm: optimum {:.6} s, Ruckig {r:.6} s, ratio {q:.5} (check scale {:.6})",
        o.duration_s,
        o.worst_scale()
    );
    q
}

#[test]
fn moves_along_x_of_0_01_to_500_mm_match_ruckig_within_one_percent() {
    for len in [0.01, 0.05, 0.3, 5.0, 100.0, 500.0] {
        // F60000 is 1000 mm/s, above X's 250 mm/s: the axis limits bind.
        let q = ratio(
            &format!("G21 G90 G1 X{len} F60000\nM2\n"),
            len,
            (250.0, 2000.0, 50_000.0),
        );
        assert!((0.999..1.01).contains(&q), "{len} mm: ratio {q}");
    }
}

#[test]
fn a_diagonal_move_runs_at_the_path_limits_of_its_axes() {
    // X and Y at 45°: every path limit is √2 times the axes' (X and Y alike); the feed caps
    // the speed at 300 mm/s below √2 · 250.
    let len = 30.0 * 2f64.sqrt();
    let r2 = 2f64.sqrt();
    let q = ratio(
        "G21 G90 G1 X30 Y30 F18000\nM2\n",
        len,
        (300.0, 2000.0 * r2, 50_000.0 * r2),
    );
    assert!((0.999..1.01).contains(&q), "ratio {q}");
}
