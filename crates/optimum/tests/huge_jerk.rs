//! With a huge jerk limit (1e9 mm/s³) the jerk-limited optimum is the velocity/acceleration
//! optimum: it matches `contour_plan::program_lower_bound` within 0.5 % on arcs, helices and
//! NURBS, and is never below it by more than the bound's own grid error.

mod common;

use common::{inputs, low_jerk, with_jerk};
use contour_optimum::{Settings, optimum};
use contour_plan::program_lower_bound;

const ARC: &str = "G21 G90 G17\nG1 X0 Y0 F6000\nG2 X20 Y0 I10 J0\nG2 X0 Y0 I-10 J0\nM2\n";
const HELIX: &str = "G21 G90 G17\nG1 X10 F3000\nG3 X10 Y0 Z-3 I-10 J0 P3\nM2\n";
const RATIONAL: &str = "G21 G90 G17\nG1 F6000\nG5.2 P1 L4\nX10 Y15 P1\nX25 Y20 P2\n\
                        X40 Y5 P1\nX55 Y-10 P0.5\nX70 Y0 P1\nX80 Y15 P1\nG5.3\nM2\n";

fn compare(name: &str, text: &str) {
    let m = with_jerk(low_jerk(), 1e9);
    let inp = inputs(text, &m);
    let o = optimum(&inp, &m, &Settings::default()).unwrap();
    let bound = program_lower_bound(&inp, &m, 0.01);
    let q = o.duration_s / bound.duration_s;
    println!(
        "{name}: optimum {:.6} s, velocity/acceleration bound {:.6} s, ratio {q:.5}",
        o.duration_s, bound.duration_s
    );
    assert!((0.999..1.005).contains(&q), "{name}: ratio {q}");
}

#[test]
fn arcs_match_the_velocity_acceleration_bound() {
    compare("arc", ARC);
}

#[test]
fn a_helix_matches_the_velocity_acceleration_bound() {
    compare("helix", HELIX);
}

#[test]
fn a_rational_nurbs_matches_the_velocity_acceleration_bound() {
    compare("rational G5.2", RATIONAL);
}
