//! The machining-time lower bound against closed forms: straight lines (trapezoid and
//! triangle), per-axis limits on a diagonal, the centripetal limit on a circle, stops at
//! corners, monotonicity in the limits and grid convergence on a NURBS.

use contour_gcode::command::{Command, Move};
use contour_gcode::config::InterpConfig;
use contour_gcode::{Dialect, Output, Program};
use contour_plan::{Limits, Path, lower_bound};

fn path(src: &str) -> Path {
    let mut p = Path::default();
    for o in Program::new(src.as_bytes(), Dialect::LinuxCnc, InterpConfig::default()) {
        match o {
            Output::Command(Command::Move(m)) => {
                let m: Move = m;
                p.push(&m, 0.028).unwrap();
            }
            Output::Command(_) => {}
            Output::Diagnostic(d) => assert!(!d.is_error(), "{d}"),
        }
    }
    p
}

/// Equal limits on X Y Z (A B C never move in these tests).
fn limits(v: f64, a: f64) -> Limits {
    Limits {
        velocity: [v; 6],
        rapid: [2.0 * v; 6],
        acceleration: [a; 6],
        jerk: [1e9; 6],
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn straight_line_is_a_trapezoid_or_a_triangle() {
    let (v, a) = (100.0, 1000.0);
    // Trapezoid: 100 mm, accelerating takes v²/a = 10 mm.
    let b = lower_bound(&path("G1 X100 F60000\nM2\n"), &limits(v, a), 0.01);
    let exact = 100.0 / v + v / a;
    assert!(
        rel(b.duration_s, exact) < 1e-3,
        "{} vs {exact}",
        b.duration_s
    );
    assert!(b.samples >= 10_001);
    let peak = b.profile.iter().map(|p| p[1]).fold(0.0, f64::max);
    assert!(rel(peak, v) < 1e-12, "{peak}");
    assert_eq!(b.profile[0][1], 0.0);
    assert_eq!(b.profile.last().unwrap()[1], 0.0);
    // Triangle: 5 mm never reaches v.
    let b = lower_bound(&path("G1 X5 F60000\nM2\n"), &limits(v, a), 0.01);
    let exact = 2.0 * (5.0f64 / a).sqrt();
    assert!(
        rel(b.duration_s, exact) < 1e-3,
        "{} vs {exact}",
        b.duration_s
    );
    // The programmed feed caps the speed: F3000 = 50 mm/s.
    let b = lower_bound(&path("G1 X100 F3000\nM2\n"), &limits(v, a), 0.01);
    let exact = 100.0 / 50.0 + 50.0 / a;
    assert!(
        rel(b.duration_s, exact) < 1e-3,
        "{} vs {exact}",
        b.duration_s
    );
    // A rapid uses the rapid limits (2v here).
    let b = lower_bound(&path("G0 X100\nM2\n"), &limits(v, a), 0.01);
    let exact = 100.0 / (2.0 * v) + 2.0 * v / a;
    assert!(
        rel(b.duration_s, exact) < 1e-3,
        "{} vs {exact}",
        b.duration_s
    );
}

#[test]
fn diagonal_line_gets_sqrt2_times_the_axis_limits() {
    let (v, a) = (100.0, 1000.0);
    let l = 100.0 * 2f64.sqrt();
    let (vp, ap) = (v * 2f64.sqrt(), a * 2f64.sqrt());
    let b = lower_bound(&path("G1 X100 Y100 F60000\nM2\n"), &limits(v, a), 0.01);
    let exact = l / vp + vp / ap;
    assert!(
        rel(b.duration_s, exact) < 1e-3,
        "{} vs {exact}",
        b.duration_s
    );
    let peak = b.profile.iter().map(|p| p[1]).fold(0.0, f64::max);
    assert!(rel(peak, vp) < 1e-9, "{peak}");
}

#[test]
fn circle_runs_at_the_centripetal_limit() {
    let (r, a) = (10.0, 1000.0);
    let p = path("G2 X0 Y0 I10 J0 P10 F60000\nM2\n");
    let turn = 2.0 * core::f64::consts::PI * r;
    assert!(rel(p.length(), 10.0 * turn) < 1e-9, "{}", p.length());
    let b = lower_bound(&p, &limits(1000.0, a), 0.05);
    let steady = 10.0 * turn / (a * r).sqrt();
    assert!(
        rel(b.duration_s, steady) < 0.05,
        "{} vs {steady}",
        b.duration_s
    );
    // Per axis: never above the cap where one axis carries all the centripetal acceleration.
    let lowest_peak = (2.0f64.sqrt() * a * r).sqrt();
    assert!(b.profile.iter().all(|p| p[1] <= lowest_peak * (1.0 + 1e-9)));
}

#[test]
fn square_stops_at_every_corner() {
    let (v, a) = (100.0, 1000.0);
    let p = path("G1 X50 F60000\nY50\nX0\nY0\nM2\n");
    let b = lower_bound(&p, &limits(v, a), 0.01);
    let side = 50.0 / v + v / a;
    assert!(
        rel(b.duration_s, 4.0 * side) < 1e-3,
        "{} vs {}",
        b.duration_s,
        4.0 * side
    );
    for corner in [50.0, 100.0, 150.0] {
        let at: Vec<f64> = b
            .profile
            .iter()
            .filter(|q| (q[0] - corner).abs() < 1e-9)
            .map(|q| q[1])
            .collect();
        assert_eq!(at, [0.0, 0.0], "corner at s = {corner}");
    }
}

const NURBS: &str = "G1 F12000\nG5.2 P1 L4\nX10 Y15 P1\nX25 Y20 P1\nX40 Y5 P1\nX55 Y-10 P1\n\
                     X70 Y0 P1\nX80 Y15 P1\nG5.3\nG3 X100 Y15 I10 J0\nG1 X120\nM2\n";

#[test]
fn raising_limits_never_lengthens_the_bound() {
    let p = path(NURBS);
    let base = lower_bound(&p, &limits(100.0, 500.0), 0.1).duration_s;
    assert!(base.is_finite() && base > 0.0);
    for (fv, fa) in [(1.0, 2.0), (2.0, 1.0), (1.5, 1.5), (10.0, 10.0)] {
        let t = lower_bound(&p, &limits(100.0 * fv, 500.0 * fa), 0.1).duration_s;
        assert!(t <= base * (1.0 + 1e-12), "{fv} {fa}: {t} > {base}");
    }
    // Raising only one axis' acceleration.
    let mut l = limits(100.0, 500.0);
    l.acceleration[1] = 2000.0;
    assert!(lower_bound(&p, &l, 0.1).duration_s <= base * (1.0 + 1e-12));
    // Lowering the feed lengthens it.
    let slow = path(&NURBS.replace("F12000", "F600"));
    assert!(lower_bound(&slow, &limits(100.0, 500.0), 0.1).duration_s > base);
}

#[test]
fn grid_refinement_converges_on_a_nurbs() {
    let p = path(NURBS);
    let l = limits(100.0, 500.0);
    let coarse = lower_bound(&p, &l, 0.1);
    let fine = lower_bound(&p, &l, 0.05);
    assert!(fine.samples > coarse.samples);
    assert!(
        rel(coarse.duration_s, fine.duration_s) < 0.01,
        "{} vs {}",
        coarse.duration_s,
        fine.duration_s
    );
    // The curvature binds somewhere: slower than the straight-line time over the same length.
    let v = 100.0;
    assert!(fine.duration_s > p.length() / (v * 2f64.sqrt()));
}

#[test]
fn an_axis_without_limits_cannot_move() {
    let mut l = limits(100.0, 1000.0);
    l.velocity[2] = 0.0;
    l.acceleration[2] = 0.0;
    let b = lower_bound(&path("G1 X10 Z1 F600\nM2\n"), &l, 0.1);
    assert_eq!(b.duration_s, f64::INFINITY);
    let b = lower_bound(&path("G1 X10 F600\nM2\n"), &l, 0.1);
    assert!(b.duration_s.is_finite());
    assert_eq!(lower_bound(&Path::default(), &l, 0.1).duration_s, 0.0);
}
