//! Proptest over random programs: lines with random corners, arcs in all three planes,
//! helices and random NURBS, under random blend tolerances, planned, sampled at k·T and
//! verified (v, a within 1 + 1e-6 of the limits, j within 1.01, deviation within the
//! tolerance, end point exact to 1e-9 mm).

mod common;

use common::{PERIOD, limits, machine};
use contour_gcode::config::InterpConfig;
use contour_gcode::{Output, Program, dialect::Dialect};
use contour_plan::offline::{Builder, plan_all, sample, sample_count};
use contour_plan::{blend, verify};
use proptest::prelude::*;
use std::fmt::Write;

/// One random move, as LinuxCNC G-code relative to the current point.
#[derive(Debug, Clone)]
enum Step {
    Line {
        dx: f64,
        dy: f64,
        dz: f64,
    },
    Arc {
        plane: u8,
        ccw: bool,
        r: f64,
        turn: f64,
        lift: f64,
    },
    Spline {
        p1: (f64, f64),
        p2: (f64, f64),
        end: (f64, f64),
    },
}

fn step() -> impl Strategy<Value = Step> {
    prop_oneof![
        4 => (-20.0..20.0f64, -20.0..20.0f64, -2.0..2.0f64)
            .prop_map(|(dx, dy, dz)| Step::Line { dx, dy, dz }),
        2 => (0u8..3, any::<bool>(), 0.5..15.0f64, 0.2..6.0f64, -2.0..2.0f64)
            .prop_map(|(plane, ccw, r, turn, lift)| Step::Arc { plane, ccw, r, turn, lift }),
        // Splines monotone in X (no loop, no cusp): see `closed_spline_loop` for the others.
        1 => ((1.0..4.0f64, -5.0..5.0f64), (1.0..4.0f64, -5.0..5.0f64),
              (5.0..10.0f64, -10.0..10.0f64))
            .prop_map(|(p1, (c, d), end)| Step::Spline { p1, p2: (end.0 - c, end.1 + d), end }),
    ]
}

/// The program text; positions tracked so arcs and splines can be written absolutely.
fn program(steps: &[Step], feed: f64, tol: f64) -> String {
    let mut g = String::new();
    let (mut x, mut y, mut z) = (0.0f64, 0.0f64, 0.0f64);
    writeln!(g, "G21 G90 G64 P{tol:.4} G1 X0 Y0 Z0 F{feed:.1}").unwrap();
    for s in steps {
        match *s {
            Step::Line { dx, dy, dz } => {
                (x, y, z) = (x + dx, y + dy, z + dz);
                writeln!(g, "G1 X{x:.4} Y{y:.4} Z{z:.4}").unwrap();
            }
            Step::Arc {
                plane,
                ccw,
                r,
                turn,
                lift,
            } => {
                // Centre at distance r along the first in-plane axis; end after `turn` rad.
                let code = if ccw { "G3" } else { "G2" };
                let sweep = if ccw { turn } else { -turn };
                let (a0, b0) = (-r, 0.0f64);
                let (a1, b1) = (-r * sweep.cos(), -r * sweep.sin());
                let (da, db) = (a1 - a0, b1 - b0);
                match plane {
                    0 => {
                        let (cx, cy) = (x + r, y);
                        (x, y, z) = (x + da, y + db, z + lift);
                        writeln!(
                            g,
                            "G17 {code} X{x:.4} Y{y:.4} Z{z:.4} I{:.4} J0",
                            cx - (x - da)
                        )
                        .unwrap();
                        let _ = cy;
                    }
                    1 => {
                        (x, z, y) = (x + da, z + db, y + lift);
                        writeln!(g, "G18 {code} X{x:.4} Z{z:.4} Y{y:.4} I{r:.4} K0").unwrap();
                    }
                    _ => {
                        (y, z, x) = (y + da, z + db, x + lift);
                        writeln!(g, "G19 {code} Y{y:.4} Z{z:.4} X{x:.4} J{r:.4} K0").unwrap();
                    }
                }
                writeln!(g, "G17").unwrap();
            }
            Step::Spline { p1, p2, end } => {
                let (ex, ey) = (x + end.0, y + end.1);
                writeln!(
                    g,
                    "G5 I{:.4} J{:.4} P{:.4} Q{:.4} X{ex:.4} Y{ey:.4}",
                    p1.0,
                    p1.1,
                    p2.0 - end.0,
                    p2.1 - end.1
                )
                .unwrap();
                (x, y) = (ex, ey);
            }
        }
    }
    writeln!(g, "M2").unwrap();
    g
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    #[test]
    fn random_programs_keep_limits_tolerance_and_end(
        steps in prop::collection::vec(step(), 1..8),
        feed in 300.0..30000.0f64,
        tol in 0.001..0.1f64,
    ) {
        let text = program(&steps, feed, tol);
        let mut b = Builder::default();
        let mut accepted = true;
        for o in Program::new(text.as_bytes(), Dialect::LinuxCnc, InterpConfig::default()) {
            match o {
                Output::Command(c) => {
                    if b.command(&c, 0.028).is_err() {
                        accepted = false;
                    }
                }
                Output::Diagnostic(d) => {
                    if d.severity == contour_gcode::Severity::Error {
                        accepted = false;
                    }
                }
            }
        }
        // Random arcs may be refused by the interpreter (radius rules): nothing to plan.
        prop_assume!(accepted);
        let (programmed, inputs) = b.finish();
        prop_assume!(!programmed.segments.is_empty());
        let plan = plan_all(inputs, machine(), 1000).unwrap();
        let n = sample_count(plan.duration_s, PERIOD);
        let mut cursor = 0;
        let pos: Vec<[f64; 6]> = (0..n)
            .map(|k| sample(&plan.pieces, k, PERIOD, &mut cursor).unwrap().position)
            .collect();
        let report = verify::verify(&pos, PERIOD, &programmed, &limits());
        let tolerance = blend::max_tolerance(&programmed) + 1e-6;
        if let Err(v) = report.within(1e-6, 1e-6, 0.01, tolerance, 1e-9) {
            prop_assert!(false, "{v:?}\n{text}");
        }
    }
}

/// A G5 cubic that closes on itself and turns back twice where its parametric speed nearly
/// vanishes (near u = 0.09, and a near-cusp of radius 0.15 µm at u = 0.702).
const CLOSED_SPLINE_LOOP: &str =
    "G21 G90 G64 P0.0010 G1 X0 Y0 Z0 F300.0\nG5 I1.3058 J-0.1981 P-5.6965 Q1.2062 X0 Y0\nM2\n";

/// `text` planned, sampled and verified with the tracked and the exhaustive search.
fn spline_report(text: &str) -> (verify::Report, verify::Report) {
    let mut b = Builder::default();
    for o in Program::new(text.as_bytes(), Dialect::LinuxCnc, InterpConfig::default()) {
        if let Output::Command(c) = o {
            b.command(&c, 0.028).unwrap();
        }
    }
    let (programmed, inputs) = b.finish();
    let plan = plan_all(inputs, machine(), 1000).unwrap();
    let n = sample_count(plan.duration_s, PERIOD);
    let mut cursor = 0;
    let pos: Vec<[f64; 6]> = (0..n)
        .map(|k| {
            sample(&plan.pieces, k, PERIOD, &mut cursor)
                .unwrap()
                .position
        })
        .collect();
    let tracked = verify::verify(&pos, PERIOD, &programmed, &limits());
    let exhaustive = verify::verify_with(
        &pos,
        PERIOD,
        &programmed,
        &limits(),
        verify::Search::Exhaustive,
    );
    (tracked, exhaustive)
}

/// The samples lie on the curve (the pieces are sampled on it), so both deviation searches
/// must find them there: the grid of the closest-point search used to confuse the branches
/// where the curve turns back (5.6 µm reported at sample 377).
#[test]
fn closed_spline_loop_stays_on_the_path() {
    let (tracked, exhaustive) = spline_report(CLOSED_SPLINE_LOOP);
    assert!(exhaustive.deviation_mm <= 1e-9, "{exhaustive:?}");
    assert!(tracked.deviation_mm <= 1e-9, "{tracked:?}");
    assert!(tracked.end_error_mm <= 1e-9, "{tracked:?}");
}

/// The whole check on the loop: the intervals must see the curvature peak of the near-cusp
/// (they once missed it and the trace passed it at 5 mm/s, jerk ratio 3116 at sample 4381).
#[test]
fn closed_spline_loop() {
    let (tracked, _) = spline_report(CLOSED_SPLINE_LOOP);
    tracked.within(1e-6, 1e-6, 0.01, 1e-6, 1e-9).unwrap();
}

/// A fast G5 cubic whose middle control leg is short (a near-cusp), found by the random
/// programs test. It broke the acceleration limit 41 times and the jerk limit 16 465 times
/// at its end: the planner accelerated out of the near-cusp at 1255 mm/s² while the braking
/// for the end needed the lower jerk budget of the curve's end, because the check took the
/// end as dominated by the lowest ceiling ahead, which assumes that ceiling is reached with
/// zero acceleration; the braking overran the end by 0.39 mm at 29 mm/s.
#[test]
fn fast_near_cusp() {
    let text = "G21 G90 G64 P0.0010 G1 X0 Y0 Z0 F28867.2\n\
                G5 I3.3366 J3.3169 P-3.8771 Q0.9452 X7.4780 Y2.4178\nM2\n";
    let (tracked, _) = spline_report(text);
    tracked.within(1e-6, 1e-6, 0.01, 1e-6, 1e-9).unwrap();
}

/// A fast G5 cubic found by the random programs test (also on main before the end-of-path
/// fixes): the plan follows a committed profile into a state from which the end cannot be
/// reached at rest (recovery at t = 0.1746 s) and overruns the end by 0.38 mm (jerk X 10 896
/// times the limit where the samples clamp at the end). The profile was a recovery's braking
/// for a ceiling it had missed by a hair (at t = 0.096 s, accelerating out of the near-cusp),
/// followed to its end for 78 ms without a look at where it ended: at 64.6 mm/s, 2.79 mm
/// before the end, where braking to rest takes 3.17 mm. A recovery's braking now ends where
/// the next step is safe. (Since the arc-length tables changed by rounding, this program no
/// longer reaches that recovery; the fix was checked on the tree where it did.)
#[test]
fn fast_cubic_overruns_its_end() {
    let text = "G21 G90 G64 P0.0010 G1 X0 Y0 Z0 F15807.1\n\
                G5 I2.5320 J-1.4685 P-3.4643 Q-1.0505 X9.5237 Y2.7369\nM2\n";
    let (tracked, _) = spline_report(text);
    tracked.within(1e-6, 1e-6, 0.01, 1e-6, 1e-9).unwrap();
}
