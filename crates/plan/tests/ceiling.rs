//! The intervals' ceilings and budgets: whatever split of the axis limits an interval takes
//! (kept shares, or the one that runs an arc or a curve from rest fastest), its budgets hold
//! at its budget speed on every point of it (also where the curvature rate peaks between
//! samples), and a rest-to-rest arc on a low-jerk machine runs near its jerk-limited optimum.

mod common;

use contour_plan::ceiling::{Interval, MachineLimits, Part, Reach, SegmentEnds, segment_intervals};
use contour_plan::offline::{Input, plan_all};
use contour_plan::{Limits, Path, Segment};
use proptest::prelude::*;

/// A machine with per-axis acceleration (mm/s²) and jerk (mm/s³) limits, 250 mm/s.
fn machine(acc: [f64; 3], jerk: [f64; 3]) -> MachineLimits {
    machine_with([250.0; 3], [250.0; 3], acc, jerk)
}

/// A machine with per-axis feed and rapid speed (mm/s), acceleration (mm/s²) and jerk (mm/s³)
/// limits.
fn machine_with(vel: [f64; 3], rapid: [f64; 3], acc: [f64; 3], jerk: [f64; 3]) -> MachineLimits {
    let axes = |x: [f64; 3]| [x[0], x[1], x[2], 0.0, 0.0, 0.0];
    MachineLimits {
        limits: Limits {
            velocity: axes(vel),
            rapid: axes(rapid),
            acceleration: axes(acc),
            jerk: axes(jerk),
        },
        ..common::machine()
    }
}

/// The intervals of `seg` alone (no junction steps at its ends).
fn intervals_of(seg: &Segment, m: &MachineLimits) -> Vec<Interval> {
    let mut ivs = Vec::new();
    segment_intervals(
        seg,
        0.0,
        m,
        &SegmentEnds::default(),
        &Reach::UNBOUNDED,
        Part::Whole,
        &mut ivs,
    )
    .unwrap();
    ivs
}

/// Checks, at both ends and `points` evenly spaced points inside every interval of every
/// segment, that the interval's budgets at its budget speed keep each axis's acceleration and
/// jerk.
fn assert_budgets_hold_at<'a>(
    segments: impl IntoIterator<Item = &'a Segment>,
    m: &MachineLimits,
    points: usize,
) {
    for seg in segments {
        for iv in intervals_of(seg, m).iter().filter(|iv| iv.length() > 0.0) {
            let (c, a, j) = (iv.budget_mm_s, iv.accel_mm_s2, iv.jerk_mm_s3);
            assert!(iv.geometric_mm_s <= c * (1.0 + 1e-12), "{iv:?}");
            // A hair inside both ends (at a knot the derivatives step, and an interval holds
            // those of its own span), and `points` points between.
            let inside = (0..points).map(|k| (k as f64 + 0.5) / points as f64);
            for f in [1e-9, 1.0 - 1e-9].into_iter().chain(inside) {
                let s = iv.s0 + (iv.s1 - iv.s0) * f;
                let d = seg.curve.derivs_at_s(s);
                for i in 0..3 {
                    let acc = d.d1[i].abs() * a + d.d2[i].abs() * c * c;
                    let jerk =
                        d.d1[i].abs() * j + 3.0 * d.d2[i].abs() * c * a + d.d3[i].abs() * c * c * c;
                    let (al, jl) = (m.limits.acceleration[i], m.limits.jerk[i]);
                    assert!(
                        acc <= al * (1.0 + 1e-9),
                        "axis {i} at {s}: a {acc} > {al}, {iv:?}"
                    );
                    assert!(
                        jerk <= jl * (1.0 + 1e-9),
                        "axis {i} at {s}: j {jerk} > {jl}, {iv:?}"
                    );
                }
            }
        }
    }
}

/// [`assert_budgets_hold_at`] at both ends and the middle of every interval of `path`'s first
/// segment.
fn assert_budgets_hold(path: &Path, m: &MachineLimits) {
    assert_budgets_hold_at(&path.segments[..1], m, 1);
}

/// The segments of `program` as the planner sees them: NURBS cut at their knots.
fn planned_segments(program: &str) -> Vec<Segment> {
    let inputs = common::inputs(program.as_bytes());
    inputs
        .into_iter()
        .filter_map(|input| match input {
            Input::Segment(seg) => Some(seg),
            _ => None,
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn arc_budgets_hold_at_their_speed(
        radius in 0.2f64..80.0,
        sweep in 0.3f64..6.0,
        pitch in -2.0f64..2.0,
        plane in 0usize..3,
        acc in prop::array::uniform3(200.0f64..20_000.0),
        jerk in prop::array::uniform3(1_000.0f64..1_000_000.0),
        feed in 300.0f64..60_000.0,
    ) {
        let (g, ends) = [("G17", ["X", "Y", "Z"]), ("G18", ["Z", "X", "Y"]), ("G19", ["Y", "Z", "X"])][plane];
        // From the origin around the centre at +radius along the plane's first axis.
        let (u, v) = (radius * (1.0 - sweep.cos()), radius * sweep.sin());
        let first = ["I", "K", "J"][plane];
        let program = format!(
            "G21 G90 {g} G64 F{feed:.1}\nG2 {}{u:.6} {}{v:.6} {}{pitch:.6} {first}{radius:.6}\nM30\n",
            ends[0], ends[1], ends[2]
        );
        let path = common::programmed(program.as_bytes());
        prop_assume!(!path.segments.is_empty());
        let m = machine(acc, jerk);
        assert_budgets_hold(&path, &m);
    }
}

/// A helix of radius 27 mm in the YZ plane on a machine with jerk 5000 mm/s³ (the random
/// smooth-path family `contour-samples smooth --family arc --seed 2`): its jerk-limited
/// optimum is 1.071 s (`contour plan --optimum`); kept shares of the floors took 2.73 s (the
/// shares held the ceiling at 50 mm/s for the acceleration the huge acceleration limits
/// promise), the budget speed that runs it fastest takes 1.65 s.
#[test]
fn a_rest_to_rest_helix_on_a_low_jerk_machine_runs_near_its_optimum() {
    let program =
        "G21 G90 G19 G94 G64 F18135.89\nG2 X0 Y-15.9628 Z-49.567 J-0.6026 K-27.1598\nM30\n";
    let speed = [156.0, 188.0, 202.0];
    let m = machine_with(speed, speed, [5090.0, 3190.0, 4720.0], [5000.0; 3]);
    let path = common::programmed(program.as_bytes());
    assert_budgets_hold(&path, &m);
    let inputs = common::inputs(program.as_bytes());
    let planned_s = plan_all(inputs, m, 1000).unwrap().duration_s;
    assert!(planned_s < 1.7, "planned {planned_s} s, optimum 1.071 s");
}

/// A rational cubic BSPLINE with weights from 0.37 to 2.6 (campaign seed 46220): just after
/// its fourth knot `|K'_x|` peaks at 27.8 /mm² between an interval's samples, which show at
/// most 10.2, and the motion's X jerk reached 1.29 x its limit there.
#[test]
fn budgets_hold_where_the_curvature_rate_peaks_between_samples() {
    let program = "G71 G90 G17 G94 SOFT G61 F3780.56
G0 X0.0676 Y-0.0896 Z0.0024
BSPLINE SD=3 X0.0748 Y-0.0338 Z0.0024 PL=1.742 PW=1.119
X0.0883 Y0.0707 Z0.0024 PL=2.782 PW=0.503
X0.0684 Y0.4765 Z0.0024 PL=1.358 PW=0.598
X0.1484 Y1.0685 Z0.0024 PL=1.717 PW=1.845
X0.1674 Y1.1655 Z0.0024 PL=1.04 PW=0.501
X0.1805 Y1.263 Z0.0024 PL=0.614 PW=2.6
X0.2828 Y1.8838 Z0.0024 PL=1.614 PW=0.374
M30
";
    let m = machine_with(
        [116.0, 99.8, 110.0],
        [111.0, 94.0, 66.7],
        [5010.0, 6910.0, 7950.0],
        [48200.0, 42900.0, 56900.0],
    );
    assert_budgets_hold_at(&planned_segments(program), &m, 64);
}

/// A full circle of radius 9.36 mm (`contour-samples smooth --family arc --seed 13`): its
/// pieces' ends meet within 7e-15 mm of an interval end, and a sample taken a hair before
/// such a knot fell outside that sliver interval, whose curvature rate then came out huge
/// (ceiling 0.4 mm/s, everywhere else 58 mm/s).
#[test]
fn sliver_intervals_at_knots_keep_the_curves_ceiling() {
    let program = "G21 G90 G17 G94 G61 F71045.3\nG3 X0 Y0 Z0 I9.3048 J0.9872\nM30\n";
    let speed = [99.6, 120.0, 141.0];
    let m = machine_with(
        speed,
        speed,
        [662.0, 601.0, 500.0],
        [31_300.0, 48_500.0, 34_500.0],
    );
    for seg in &planned_segments(program) {
        let lowest = intervals_of(seg, &m)
            .iter()
            .filter(|iv| iv.length() > 0.0)
            .map(|iv| iv.geometric_mm_s)
            .fold(f64::INFINITY, f64::min);
        assert!(lowest > 50.0, "lowest ceiling {lowest} mm/s");
    }
}
