//! The verifier: an exact S-curve trace passes with ratios reaching 1, broken traces fail on
//! the right bound at the right sample.

use contour_gcode::command::{Command, Move};
use contour_gcode::config::InterpConfig;
use contour_gcode::{Dialect, Output, Program};
mod common;

use contour_geom::Parametric;
use contour_plan::verify::{Search, verify_with};
use contour_plan::{Check, Kinematics, Limits, Path, Profile, blend, rest_to_rest, verify};

const PERIOD: f64 = 125e-6;

/// X and Y limits: mm/s, mm/s², mm/s³; Z A B C do not exist.
const V: f64 = 100.0;
const A: f64 = 2000.0;
const J: f64 = 50_000.0;

const LIMITS: Limits = Limits {
    velocity: [V, V, 0.0, 0.0, 0.0, 0.0],
    rapid: [2.0 * V, 2.0 * V, 0.0, 0.0, 0.0, 0.0],
    acceleration: [A, A, 0.0, 0.0, 0.0, 0.0],
    jerk: [J, J, 0.0, 0.0, 0.0, 0.0],
};

const K: Kinematics = Kinematics {
    v_max: V,
    a_max: A,
    j_max: J,
};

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

/// Samples `profile` along the straight line from `start` in unit direction `dir`, at
/// `PERIOD`, up to and including the first sample at or after its end.
fn line_trace(profile: &Profile, start: [f64; 6], dir: [f64; 6]) -> Vec<[f64; 6]> {
    let n = (profile.duration() / PERIOD).ceil() as usize;
    (0..=n)
        .map(|k| {
            let s = profile.state_at(k as f64 * PERIOD).s;
            core::array::from_fn(|i| start[i] + s * dir[i])
        })
        .collect()
}

const X: [f64; 6] = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
const ORIGIN: [f64; 6] = [0.0; 6];

fn x_line() -> (Path, Vec<[f64; 6]>) {
    let p = path("G1 X20 F6000\nM2\n");
    let profile = rest_to_rest(20.0, &K);
    (p, line_trace(&profile, ORIGIN, X))
}

#[test]
fn exact_s_curve_on_x_passes_with_ratios_reaching_one() {
    let (p, trace) = x_line();
    let r = verify(&trace, PERIOD, &p, &LIMITS);
    let (v, a, j) = (
        r.velocity[0].ratio,
        r.acceleration[0].ratio,
        r.jerk[0].ratio,
    );
    assert!((1.0 - 1e-9..=1.0 + 1e-6).contains(&v), "v ratio {v}");
    assert!((1.0 - 1e-6..=1.0 + 1e-6).contains(&a), "a ratio {a}");
    assert!((0.99..=1.01).contains(&j), "j ratio {j}");
    for ax in 1..6 {
        assert_eq!(r.velocity[ax].ratio, 0.0);
        assert_eq!(r.acceleration[ax].ratio, 0.0);
        assert_eq!(r.jerk[ax].ratio, 0.0);
    }
    assert!(r.deviation_mm <= 1e-9, "{}", r.deviation_mm);
    assert!(r.end_error_mm <= 1e-9, "{}", r.end_error_mm);
    assert_eq!(r.within(1e-6, 1e-6, 0.01, 1e-9, 1e-9), Ok(()));
    // Tighter than the trace: each kinematic check can fail.
    let e = r.within(-1e-6, 1.0, 1.0, 1.0, 1.0).unwrap_err();
    assert_eq!((e.check, e.axis), (Check::Velocity, Some(0)));
    let e = r.within(1.0, -1e-3, 1.0, 1.0, 1.0).unwrap_err();
    assert_eq!((e.check, e.axis), (Check::Acceleration, Some(0)));
    let e = r.within(1.0, 1.0, -0.02, 1.0, 1.0).unwrap_err();
    assert_eq!((e.check, e.axis), (Check::Jerk, Some(0)));
}

#[test]
fn one_sample_displaced_by_a_micron_is_a_jerk_violation_there() {
    let (p, mut trace) = x_line();
    let m = trace.len() / 3;
    trace[m][0] += 1e-3;
    let r = verify(&trace, PERIOD, &p, &LIMITS);
    // 3 µm / T³ ≈ 1.5e9 mm/s³ against 5e4.
    assert!(r.jerk[0].ratio > 1e4, "{}", r.jerk[0].ratio);
    assert!(r.jerk[0].sample == m || r.jerk[0].sample == m + 1);
    let e = r.within(1e-6, 1e-6, 0.01, 1e-9, 1e-9).unwrap_err();
    assert_eq!(e.check, Check::Jerk);
    assert_eq!(e.axis, Some(0));
    assert!(e.sample == m || e.sample == m + 1, "{} vs {m}", e.sample);
    assert!(e.excess() > 1e4);
}

#[test]
fn cutting_a_square_corner_is_a_deviation_violation() {
    let p = path("G1 X10 F600\nY10\nX0\nY0\nM2\n");
    // Along the first side to (10 − c, 0), a chord to (10, c), on up the second side.
    let (c, h): (f64, f64) = (0.1, 0.001);
    let mut trace = Vec::new();
    let steps = ((10.0 - c) / h).round() as usize;
    for k in 0..steps {
        trace.push([k as f64 * h, 0.0, 0.0, 0.0, 0.0, 0.0]);
    }
    let chord = 100;
    let mid = trace.len() + chord / 2;
    for k in 0..chord {
        let f = k as f64 / chord as f64;
        trace.push([10.0 - c + f * c, f * c, 0.0, 0.0, 0.0, 0.0]);
    }
    for k in 0..=steps {
        trace.push([10.0, c + k as f64 * h, 0.0, 0.0, 0.0, 0.0]);
    }
    let r = verify(&trace, PERIOD, &p, &LIMITS);
    // The chord's midpoint (10 − c/2, c/2) is c/2 from both sides (c/√2 from the corner
    // point itself).
    assert!(
        (r.deviation_mm - c / 2.0).abs() <= 1e-6,
        "{}",
        r.deviation_mm
    );
    assert_eq!(r.deviation_sample, mid);
    let e = r.within(1e9, 1e9, 1e9, 0.01, 1e9).unwrap_err();
    assert_eq!(e.check, Check::Deviation);
    assert_eq!(e.axis, None);
    assert_eq!(e.sample, mid);
    assert!((e.excess() - (c / 2.0 - 0.01)).abs() <= 1e-6);
}

#[test]
fn stopping_short_is_an_end_point_error() {
    let p = path("G1 X20 F6000\nM2\n");
    let profile = rest_to_rest(19.95, &K);
    let trace = line_trace(&profile, ORIGIN, X);
    let r = verify(&trace, PERIOD, &p, &LIMITS);
    assert!((r.end_error_mm - 0.05).abs() <= 1e-9, "{}", r.end_error_mm);
    assert!(r.deviation_mm <= 1e-9);
    let e = r.within(1e-6, 1e-6, 0.01, 1e-9, 1e-3).unwrap_err();
    assert_eq!(e.check, Check::EndPoint);
    assert_eq!(e.sample, trace.len() - 1);
}

#[test]
fn samples_exactly_on_arcs_have_no_deviation() {
    // A line, a CCW quarter about (10, 10), a CW quarter about (30, 10).
    let p = path("G1 X10 Y0 F600\nG3 X20 Y10 I0 J10\nG2 X30 Y20 I10 J0\nM2\n");
    assert_eq!(p.segments.len(), 3);
    let mut trace = Vec::new();
    let n = 2000;
    for k in 0..=n {
        trace.push([10.0 * k as f64 / n as f64, 0.0, 0.0, 0.0, 0.0, 0.0]);
    }
    let quarter = core::f64::consts::FRAC_PI_2;
    for k in 1..=n {
        let th = -quarter + quarter * k as f64 / n as f64;
        trace.push([
            10.0 + 10.0 * th.cos(),
            10.0 + 10.0 * th.sin(),
            0.0,
            0.0,
            0.0,
            0.0,
        ]);
    }
    for k in 1..=n {
        let th = 2.0 * quarter - quarter * k as f64 / n as f64;
        trace.push([
            30.0 + 10.0 * th.cos(),
            10.0 + 10.0 * th.sin(),
            0.0,
            0.0,
            0.0,
            0.0,
        ]);
    }
    let r = verify(&trace, PERIOD, &p, &LIMITS);
    assert!(r.deviation_mm <= 1e-9, "{}", r.deviation_mm);
    assert!(r.end_error_mm <= 1e-9, "{}", r.end_error_mm);
}

#[test]
fn diagonal_line_ratios_are_scaled_by_direction_cosines() {
    let p = path("G1 X30 Y40 F6000\nM2\n");
    let profile = rest_to_rest(50.0, &K);
    let dir = [0.6, 0.8, 0.0, 0.0, 0.0, 0.0];
    let trace = line_trace(&profile, ORIGIN, dir);
    let r = verify(&trace, PERIOD, &p, &LIMITS);
    for (ax, cos) in [(0, 0.6), (1, 0.8)] {
        let (v, a, j) = (
            r.velocity[ax].ratio,
            r.acceleration[ax].ratio,
            r.jerk[ax].ratio,
        );
        assert!((v - cos).abs() <= 1e-6, "axis {ax} v {v}");
        assert!((a - cos).abs() <= 1e-6, "axis {ax} a {a}");
        assert!((j - cos).abs() <= 0.01 * cos, "axis {ax} j {j}");
    }
    assert!(r.deviation_mm <= 1e-9);
    assert!(r.end_error_mm <= 1e-9);
}

#[test]
fn motion_on_an_axis_with_zero_limits_is_an_infinite_ratio() {
    let p = path("G1 X20 F6000\nM2\n");
    let profile = rest_to_rest(20.0, &K);
    let mut trace = line_trace(&profile, ORIGIN, X);
    let m = trace.len() / 2;
    trace[m][2] = 1e-6;
    let r = verify(&trace, PERIOD, &p, &LIMITS);
    assert_eq!(r.velocity[2].ratio, f64::INFINITY);
    assert_eq!(r.velocity[2].sample, m);
    assert_eq!(r.velocity[3].ratio, 0.0);
    let e = r.within(1e-6, 1e-6, 0.01, 1e-3, 1e-9).unwrap_err();
    assert_eq!(e.axis, Some(2));
    assert_eq!(e.value, f64::INFINITY);
}

#[test]
fn rapid_segments_use_the_rapid_limit() {
    let p = path("G0 X20\nM2\n");
    let k = Kinematics {
        v_max: 1.5 * V,
        ..K
    };
    let trace = line_trace(&rest_to_rest(20.0, &k), ORIGIN, X);
    let r = verify(&trace, PERIOD, &p, &LIMITS);
    assert!(
        (r.velocity[0].ratio - 0.75).abs() <= 1e-6,
        "{}",
        r.velocity[0].ratio
    );
}

#[test]
fn a_trace_jumping_back_along_the_path_is_tracked() {
    // Out along X and back on a parallel line 1 mm higher, then a trace that jumps from the
    // start of the first segment to the end of the last: the tracked search must not stay on
    // the first segment.
    let p = path("G1 X10 F600\nY1\nX0\nM2\n");
    let mut trace = Vec::new();
    for k in 0..=100 {
        trace.push([k as f64 * 0.01, 0.0, 0.0, 0.0, 0.0, 0.0]);
    }
    for k in 0..=100 {
        trace.push([1.0 - k as f64 * 0.01, 1.0, 0.0, 0.0, 0.0, 0.0]);
    }
    let r = verify(&trace, PERIOD, &p, &LIMITS);
    assert!(r.deviation_mm <= 1e-12, "{}", r.deviation_mm);
    assert!(r.end_error_mm <= 1e-12);
}

#[test]
fn empty_inputs() {
    let p = path("G1 X20 F6000\nM2\n");
    let r = verify(&[], PERIOD, &p, &LIMITS);
    assert_eq!(r.deviation_mm, 0.0);
    assert_eq!(r.end_error_mm, f64::INFINITY);
    let e = r.within(0.0, 0.0, 0.0, 0.0, 1.0).unwrap_err();
    assert_eq!(e.check, Check::EndPoint);
    let r = verify(&[[0.0; 6]], PERIOD, &Path::default(), &LIMITS);
    assert_eq!(r.deviation_mm, f64::INFINITY);
}

/// A raster of `passes` lines of 20 mm along X, 1 mm apart in Y, corners blended within
/// 0.05 mm; and a trace on the programmed lines every 0.01 mm.
fn raster(passes: usize) -> (Path, Vec<[f64; 6]>) {
    let mut src = String::from("G64 P0.05\nG1 X0 Y0 F6000\n");
    let mut corners = vec![[0.0, 0.0]];
    for k in 0..passes {
        let x = if k % 2 == 0 { 20.0 } else { 0.0 };
        let y = k as f64;
        src.push_str(&format!("X{x} Y{y}\nY{}\n", y + 1.0));
        corners.push([x, y]);
        corners.push([x, y + 1.0]);
    }
    src.push_str("M2\n");
    let mut trace = Vec::new();
    for w in corners.windows(2) {
        let len = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
        let steps = (len / 0.01).round() as usize;
        for k in 0..steps {
            let f = k as f64 / steps as f64;
            trace.push([
                w[0][0] + f * (w[1][0] - w[0][0]),
                w[0][1] + f * (w[1][1] - w[0][1]),
                0.0,
                0.0,
                0.0,
                0.0,
            ]);
        }
    }
    trace.push([
        corners.last().unwrap()[0],
        corners.last().unwrap()[1],
        0.0,
        0.0,
        0.0,
        0.0,
    ]);
    (path(&src), trace)
}

#[test]
fn an_injected_deviation_is_the_true_distance_to_the_whole_path() {
    let (p, mut trace) = raster(40);
    assert_eq!(blend::max_tolerance(&p), 0.05);
    let clean = verify(&trace, PERIOD, &p, &LIMITS);
    assert!(clean.deviation_mm <= 1e-9, "{}", clean.deviation_mm);
    // In the middle of pass 30 (along X at y = 30), a sample pushed 0.7 mm up: 0.7 mm from
    // its own pass, but 0.3 mm from pass 31, which the tracked window does not reach.
    let m = trace
        .iter()
        .position(|q| q[1] == 30.0 && (q[0] - 10.0).abs() < 0.005)
        .unwrap();
    trace[m][1] += 0.7;
    // Later, in pass 35, one sample jumps to 0.2 mm beside pass 2, far behind the tracker.
    let far = trace
        .iter()
        .position(|q| q[1] == 35.0 && (q[0] - 7.0).abs() < 0.005)
        .unwrap();
    trace[far] = [5.0, 2.2, 0.0, 0.0, 0.0, 0.0];
    let fast = verify(&trace, PERIOD, &p, &LIMITS);
    let exhaustive = verify_with(&trace, PERIOD, &p, &LIMITS, Search::Exhaustive);
    assert!(
        (fast.deviation_mm - 0.3).abs() <= 1e-9,
        "{}",
        fast.deviation_mm
    );
    assert_eq!(fast.deviation_mm, exhaustive.deviation_mm);
    assert_eq!(fast.deviation_sample, m);
    assert_eq!(exhaustive.deviation_sample, m);
    // Without the first one, the jump is the largest deviation: 0.2 mm, found far behind.
    trace[m][1] -= 0.7;
    let fast = verify(&trace, PERIOD, &p, &LIMITS);
    assert!(
        (fast.deviation_mm - 0.2).abs() <= 1e-9,
        "{}",
        fast.deviation_mm
    );
    assert_eq!(fast.deviation_sample, far);
    let e = fast.within(1e9, 1e9, 1e9, 0.05 + 1e-6, 1e9).unwrap_err();
    assert_eq!((e.check, e.sample), (Check::Deviation, far));
}

#[test]
fn a_deviation_growing_along_the_trace_is_exact_at_its_maximum() {
    // The trace drifts up to 0.12 mm off the raster and back, smoothly: every sample over
    // the tolerance is confirmed over the whole path.
    let (p, mut trace) = raster(10);
    let n = trace.len();
    for (k, q) in trace.iter_mut().enumerate() {
        q[2] = 0.12 * (core::f64::consts::PI * k as f64 / n as f64).sin();
    }
    let fast = verify(&trace, PERIOD, &p, &LIMITS);
    let exhaustive = verify_with(&trace, PERIOD, &p, &LIMITS, Search::Exhaustive);
    assert!(fast.deviation_mm > 0.11, "{}", fast.deviation_mm);
    assert_eq!(fast.deviation_mm, exhaustive.deviation_mm);
}

/// Plans, samples (every period) a sample program on the built-in machine.
fn planned(file: &std::path::Path) -> (Path, Vec<[f64; 6]>) {
    use contour_plan::ceiling::{DynamicsTable, MachineLimits};
    use contour_plan::offline::{Builder, plan_all, sample, sample_count};
    let text = std::fs::read(file).unwrap();
    let dialect = contour_gcode::dialect::detect(&text);
    let mut b = Builder::default();
    for o in Program::new(&text[..], dialect, InterpConfig::default()) {
        if let Output::Command(c) = o {
            b.command(&c, 0.028).unwrap();
        }
    }
    let (programmed, inputs) = b.finish();
    let m = MachineLimits {
        limits: common::limits(),
        dynamics: DynamicsTable::default(),
        period_s: common::PERIOD,
        chord_mm: 0.001,
    };
    let plan = plan_all(inputs, m, 1000).unwrap();
    let mut cursor = 0;
    let trace = (0..sample_count(plan.duration_s, common::PERIOD))
        .map(|k| {
            sample(&plan.pieces, k, common::PERIOD, &mut cursor)
                .unwrap()
                .position
        })
        .collect();
    (programmed, trace)
}

#[test]
fn tracked_and_exhaustive_searches_agree_on_sample_programs() {
    let mut checked = 0;
    for file in common::sample_programs() {
        let name = file.file_name().unwrap().to_string_lossy().into_owned();
        if ![
            "pocket-arcs.ngc",
            "helical-bore.ngc",
            "linuxcnc-nurbs.ngc",
            "inch-part.ngc",
        ]
        .contains(&name.as_str())
        {
            continue;
        }
        let (p, trace) = planned(&file);
        // Every 16th sample keeps the exhaustive search short; the trace is still continuous
        // enough to track.
        let mut trace: Vec<[f64; 6]> = trace.into_iter().step_by(16).collect();
        let l = common::limits();
        let fast = verify(&trace, common::PERIOD, &p, &l);
        let exhaustive = verify_with(&trace, common::PERIOD, &p, &l, Search::Exhaustive);
        // Within the tolerance the tracked distance is an upper bound; it is exact unless the
        // nearest point lies on a neighbouring pass of a pocket, which the tracking does not
        // visit (pocket-arcs), and even there it stays within the tolerance.
        if name == "pocket-arcs.ngc" {
            assert!(
                fast.deviation_mm >= exhaustive.deviation_mm && fast.deviation_mm <= 0.01 + 1e-6,
                "{name}: tracked {} against the exhaustive {}",
                fast.deviation_mm,
                exhaustive.deviation_mm
            );
        } else {
            assert_eq!(fast.deviation_mm, exhaustive.deviation_mm, "{name}");
        }
        // Off the path by more than the tolerance (a slow wave in Z): exact by construction.
        let n = trace.len();
        for (k, q) in trace.iter_mut().enumerate() {
            q[2] += 0.2 * (7.0 * core::f64::consts::PI * k as f64 / n as f64).sin();
        }
        let fast = verify(&trace, common::PERIOD, &p, &l);
        let exhaustive = verify_with(&trace, common::PERIOD, &p, &l, Search::Exhaustive);
        assert!(fast.deviation_mm > 0.1, "{name}: {}", fast.deviation_mm);
        assert_eq!(fast.deviation_mm, exhaustive.deviation_mm, "{name}");
        eprintln!("{name}: {} samples, max deviation {}", n, fast.deviation_mm);
        checked += 1;
    }
    assert_eq!(checked, 4);
}

/// With the executed segments' modes given, jerk counts only where the samples ran under SOFT:
/// the same acceleration step passes as BRISK motion and fails as SOFT motion.
#[test]
fn executed_modes_decide_where_jerk_is_checked() {
    let p = path("G1 X20 F6000\nM2\n");
    // Constant acceleration from rest, jumping from 0 to A at sample 10: a jerk step of
    // A / PERIOD, far above J.
    let trace: Vec<[f64; 6]> = (0..40)
        .map(|k| {
            let t = (k as f64 - 10.0).max(0.0) * PERIOD;
            [0.5 * A * t * t, 0.0, 0.0, 0.0, 0.0, 0.0]
        })
        .collect();
    let brisk = contour_plan::verify::verify_executed(&trace, &[false; 40], PERIOD, &p, &LIMITS);
    assert_eq!(brisk.jerk[0].ratio, 0.0, "BRISK: jerk not checked");
    let soft = contour_plan::verify::verify_executed(&trace, &[true; 40], PERIOD, &p, &LIMITS);
    assert!(soft.jerk[0].ratio > 10.0, "SOFT: {}", soft.jerk[0].ratio);
}

/// A G61 cubic whose last control point is its end point (P0 Q0) has zero parametric speed
/// there: near that end the distance to the curve is stationary in the parameter at the end
/// itself, so the closest-point search used to stop at the end point and report 4e-3 mm
/// for a sample 4.4e-8 mm from the curve, which would fail a correct G61 program.
#[test]
fn a_sample_near_a_zero_speed_end_is_measured_to_the_curve() {
    let p = path("G21 G90 G61 G1 X0 Y0 F600\nG5 I3 J4 P0 Q0 X10 Y0\nM2\n");
    let curve = &p.segments.last().unwrap().curve;
    let d = curve.geometry().derivs(1.0);
    assert!(
        d.d1.iter().all(|x| *x == 0.0),
        "zero speed at the end: {:?}",
        d.d1
    );
    let len = curve.length();
    let mut trace: Vec<[f64; 6]> = (0..200)
        .map(|k| curve.point_at_s(len * k as f64 / 200.0))
        .collect();
    for back in [4e-3, 1e-3, 1e-4, 1e-5] {
        // A point 4.4e-8 mm off the curve, `back` mm of arc before its end.
        let on = curve.derivs_at_s(len - back);
        let normal = [-on.d1[1], on.d1[0]];
        let q = [
            on.p[0] + 4.4e-8 * normal[0],
            on.p[1] + 4.4e-8 * normal[1],
            0.0,
            0.0,
            0.0,
            0.0,
        ];
        trace.push(q);
        let c = curve.closest_point(&q);
        assert!(c.distance <= 4.5e-8, "{back} mm before the end: {c:?}");
        let near = curve.closest_point_near(&q, 1.0);
        assert!(
            near.distance <= 4.5e-8,
            "{back} mm before the end, local: {near:?}"
        );
    }
    trace.push(curve.point_at_s(len));
    for search in [
        Search::Exhaustive,
        Search::Tracked {
            exact_above_mm: 0.0,
        },
    ] {
        let r = verify_with(&trace, PERIOD, &p, &LIMITS, search);
        assert!(r.deviation_mm <= 4.5e-8, "{search:?}: {r:?}");
    }
}
