//! The machining-time lower bound against closed forms: straight lines (trapezoid and
//! triangle), per-axis limits on a diagonal, the centripetal limit on a circle, stops at
//! corners, exact stops, dwells, dynamics factors, monotonicity in the limits and grid
//! convergence on a NURBS; and against the planner: finite, positive and never above the
//! planned duration on every sample and on feed-per-revolution programs.

mod common;

use common::inputs;
use contour_gcode::command::{Command, Move};
use contour_gcode::config::InterpConfig;
use contour_gcode::{Dialect, Output, Program};
use contour_plan::ceiling::{DynamicsTable, MachineLimits};
use contour_plan::offline::plan_all;
use contour_plan::{Bound, Limits, Path, lower_bound, program_lower_bound};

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

/// The built-in machine: its limits, period, chord tolerance and `[dynamics]` table
/// (gcode-samples/machines/default.toml).
fn machine() -> MachineLimits {
    MachineLimits {
        limits: common::limits(),
        dynamics: DynamicsTable {
            factors: [(1.0, 1.0), (1.0, 1.0), (1.0, 1.5), (0.8, 0.6), (0.6, 0.3)],
        },
        period_s: common::PERIOD,
        chord_mm: 0.001,
    }
}

/// The bound of `text` on the built-in machine, 0.05 mm grid (as `contour plan` takes it).
fn program_bound(text: &str) -> Bound {
    program_lower_bound(&inputs(text.as_bytes()), &machine(), 0.05)
}

/// Bound and planned duration of `text` on the built-in machine, s.
fn bound_and_plan(text: &[u8]) -> (f64, f64) {
    let inputs = inputs(text);
    let bound = program_lower_bound(&inputs, &machine(), 0.05).duration_s;
    let plan = plan_all(inputs, machine(), 1000).unwrap();
    (bound, plan.duration_s)
}

/// Rest-to-rest time-optimal (velocity, acceleration) time over `d` mm: trapezoid or
/// triangle.
fn trapezoid(d: f64, v: f64, a: f64) -> f64 {
    if d >= v * v / a {
        d / v + v / a
    } else {
        2.0 * (d / a).sqrt()
    }
}

#[test]
fn rest_to_rest_line_is_the_closed_form_trapezoid() {
    // Built-in machine: 500 mm/s, 5000 mm/s² per axis. The grid does not fall on the
    // points where the speed reaches or leaves the cruise speed, nor on the peak of the
    // triangle: the step model still gives the closed form.
    for (text, d, v) in [
        ("G21 G90 G1 X100 F30000\nM2\n", 100.0, 500.0),
        ("G21 G90 G1 X100.013 F30000\nM2\n", 100.013, 500.0),
        ("G21 G90 G1 X33.3 F1234\nM2\n", 33.3, 1234.0 / 60.0),
        ("G21 G90 G1 X37.77 F30000\nM2\n", 37.77, 500.0),
        ("G21 G90 G0 X12.345\nM2\n", 12.345, 500.0),
    ] {
        let b = program_bound(text);
        let exact = trapezoid(d, v, 5000.0);
        assert!(
            rel(b.duration_s, exact) < 1e-9,
            "{text}: {} vs {exact}",
            b.duration_s
        );
    }
}

#[test]
fn a_dwell_adds_exactly_its_time() {
    let base = "G21 G90 G1 X40 F6000\nM0\nG1 X100\nM2\n";
    let with = "G21 G90 G1 X40 F6000\nG4 P0.75\nG1 X100\nM2\n";
    let (b0, b1) = (program_bound(base), program_bound(with));
    assert_eq!(b0.dwell_s, 0.0);
    assert_eq!(b1.dwell_s, 0.75);
    assert!(
        (b1.duration_s - b0.duration_s - 0.75).abs() < 1e-12,
        "{} vs {}",
        b1.duration_s,
        b0.duration_s
    );
    // Both stop between the lines: two trapezoids at 100 mm/s.
    let two = trapezoid(40.0, 100.0, 5000.0) + trapezoid(60.0, 100.0, 5000.0);
    assert!(rel(b0.duration_s, two) < 1e-9, "{} vs {two}", b0.duration_s);
    // Dwells before any motion and after the last move count too; a zero dwell adds nothing.
    let ends = program_bound("G21 G90 G4 P0.5\nG1 X40 F6000\nG4 P0.25\nG4 P0\nM2\n");
    assert_eq!(ends.dwell_s, 0.75);
    let exact = 0.75 + trapezoid(40.0, 100.0, 5000.0);
    assert!(rel(ends.duration_s, exact) < 1e-9, "{}", ends.duration_s);
    // A program that only dwells takes its dwell time.
    assert_eq!(program_bound("G4 P2\nM2\n").duration_s, 2.0);
}

#[test]
fn exact_stops_and_dynamics_modes_count() {
    // G61.1 stops between collinear moves; G64 runs through them.
    let stop = program_bound("G21 G90 G61.1 G1 X40 F30000\nX100\nM2\n");
    let two = trapezoid(40.0, 500.0, 5000.0) + trapezoid(60.0, 500.0, 5000.0);
    assert!(
        rel(stop.duration_s, two) < 1e-9,
        "{} vs {two}",
        stop.duration_s
    );
    let through = program_bound("G21 G90 G64 G1 X40 F30000\nX100\nM2\n");
    let one = trapezoid(100.0, 500.0, 5000.0);
    assert!(
        rel(through.duration_s, one) < 1e-9,
        "{}",
        through.duration_s
    );
    // G9 on one move only.
    let g9 = program_bound("G21 G90 G64 G1 X40 F30000\nG9 X100\nX150\nM2\n");
    let exact = trapezoid(100.0, 500.0, 5000.0) + trapezoid(50.0, 500.0, 5000.0);
    assert!(rel(g9.duration_s, exact) < 1e-9, "{}", g9.duration_s);
    // DYNFINISH scales the acceleration by 0.6 on the built-in machine.
    let finish = program_bound("N10 G1 X100 F30000 DYNFINISH\nM30\n");
    let exact = trapezoid(100.0, 500.0, 0.6 * 5000.0);
    assert!(
        rel(finish.duration_s, exact) < 1e-9,
        "{}",
        finish.duration_s
    );
}

#[test]
fn a_full_circle_into_a_corner_is_finite() {
    // The circle's last grid sample used to fall a rounding error before its end: two rest
    // samples a sliver apart took forever.
    let text = "G21 G90 G17 G1 X15 Y5 F400\nG3 X15 Y5 I-5 J0\nG1 X0 Y0\nM2\n";
    let b = program_bound(text);
    assert!(
        b.duration_s.is_finite() && b.duration_s > 0.0,
        "{}",
        b.duration_s
    );
    let (bound, plan) = bound_and_plan(text.as_bytes());
    assert!(bound <= plan, "{bound} > {plan}");
    // Slower than the straight-line time at the feed over the same length.
    let p = path(text);
    assert!(b.duration_s > p.length() / (400.0 / 60.0));
}

#[test]
fn every_sample_bound_is_finite_positive_and_below_the_plan() {
    for file in common::sample_programs() {
        let name = file.display();
        let text = std::fs::read(&file).unwrap();
        // With every corner blended: the bound is below the plan too.
        let (bound, plan) = bound_and_plan(&text);
        assert!(bound.is_finite() && bound > 0.0, "{name}: bound {bound}");
        assert!(bound <= plan, "{name}: bound {bound} > planned {plan}");
        // Built as `contour plan` builds it (a raster's step-over corners, too tight to blend
        // at speed, are stopped at), the plan is near the bound.
        let inputs = common::machine_inputs(&text);
        let bound = program_lower_bound(&inputs, &machine(), 0.05).duration_s;
        let plan = plan_all(inputs, machine(), 1000).unwrap().duration_s;
        assert!(bound.is_finite() && bound > 0.0, "{name}: bound {bound}");
        assert!(bound <= plan, "{name}: bound {bound} > planned {plan}");
        // The plan is jerk-limited but not far off (issue 4 targets 1.10 under SOFT).
        assert!(plan / bound < 1.25, "{name}: ratio {}", plan / bound);
    }
}

#[test]
fn feed_per_revolution_is_feed_times_spindle_speed() {
    // G95 F0.05 at S8000: 400 mm/min, as G94 F400; a line, a full circle, a line.
    let g95 = "G21 G90 G17\nS8000 M3\nG95 F0.05\nG1 X15 Y5\nG3 X15 Y5 I-5 J0\nG1 X40\nM2\n";
    let g94 = "G21 G90 G17\nS8000 M3\nG94 F400\nG1 X15 Y5\nG3 X15 Y5 I-5 J0\nG1 X40\nM2\n";
    let (b95, p95) = bound_and_plan(g95.as_bytes());
    let (b94, p94) = bound_and_plan(g94.as_bytes());
    assert!(b95.is_finite() && b95 > 0.0, "{b95}");
    assert!(b95 <= p95, "G95: bound {b95} > planned {p95}");
    assert!(rel(b95, b94) < 1e-12, "{b95} vs {b94}");
    assert!(rel(p95, p94) < 1e-12, "{p95} vs {p94}");
    // A new S changes the feed of the following G95 moves (in inch, F in inches/rev), through
    // tangent junctions: the G94 program with F·S per move.
    let g95 = b"G20 G90\nS500 M3\nG95 F0.004\nG1 X1\nG1 X2 S2000\nG1 X3 S250\nM2\n";
    let g94 = b"G20 G90\nS500 M3\nG94 G1 X1 F2\nG1 X2 F8\nG1 X3 F1\nM2\n";
    let (b95, p95) = bound_and_plan(g95);
    let (b94, p94) = bound_and_plan(g94);
    assert!(b95 <= p95, "{b95} > {p95}");
    assert!(rel(b95, b94) < 1e-12, "{b95} vs {b94}");
    assert!(rel(p95, p94) < 1e-12, "{p95} vs {p94}");
    // Mostly cruising: 25.4 mm at each of 0.847, 3.39 and 0.423 mm/s.
    let cruise: f64 = [500.0, 2000.0, 250.0]
        .iter()
        .map(|s| 25.4 / (0.004 * 25.4 * s / 60.0))
        .sum();
    assert!(b95 > cruise && b95 < cruise + 1e-3, "{b95} vs {cruise}");
}

#[test]
fn every_sample_under_brisk_is_near_its_bound() {
    // BRISK limits acceleration only; the bound ignores jerk, so the two differ by the
    // discrete period and the corner blends' curvature steps alone (issue 4 targets 1.02).
    // Built as the commands build it for the machine, with every move under BRISK: the
    // choice between blending a corner and stopping at it depends on the mode.
    for file in common::sample_programs() {
        let name = file.display();
        let inputs = common::brisk_machine_inputs(&std::fs::read(&file).unwrap());
        let bound = program_lower_bound(&inputs, &machine(), 0.05).duration_s;
        let plan = plan_all(inputs, machine(), 1000).unwrap().duration_s;
        println!(
            "{name}: BRISK {plan:.4} s, bound {bound:.4} s, ratio {:.4}",
            plan / bound
        );
        assert!(bound <= plan, "{name}: bound {bound} > planned {plan}");
        assert!(plan / bound <= 1.02, "{name}: BRISK ratio {}", plan / bound);
    }
}

/// Rule: the "time bound by" breakdown (`PlanStats::binding`) accounts for the whole planned
/// time of every sample, within 0.05 %: brakings followed over several periods, recoveries and
/// dwells included (before, the periods of a braking after its first went uncounted: 135.9 s
/// of the dense pass's 145.0 s).
#[test]
fn the_binding_breakdown_sums_to_the_planned_time() {
    for file in common::sample_programs() {
        let name = file.display();
        let text = std::fs::read(&file).unwrap();
        let plan = plan_all(common::machine_inputs(&text), machine(), 1000).unwrap();
        let b = &plan.stats.binding;
        let counted = b.free_s + b.feed_s + b.geometry_s + b.junction_s + b.stop_s + b.window_s;
        let counted = counted + b.dwell_s;
        let missing = (plan.duration_s - counted) / plan.duration_s;
        assert!(
            missing.abs() <= 5e-4,
            "{name}: {counted} s counted of {} s",
            plan.duration_s
        );
    }
}
