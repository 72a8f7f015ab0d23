//! The intervals' ceilings and budgets: whatever split of the axis limits an interval takes
//! (kept shares, or the one that runs an arc or a curve from rest fastest), its budgets hold
//! at its budget speed on every point of it, and a rest-to-rest arc on a low-jerk machine
//! runs near its jerk-limited optimum.

mod common;

use contour_plan::ceiling::{MachineLimits, Part, SegmentEnds, segment_intervals};
use contour_plan::offline::plan_all;
use contour_plan::{Limits, Path};
use proptest::prelude::*;

/// A machine with per-axis acceleration (mm/s²) and jerk (mm/s³) limits, 250 mm/s.
fn machine(acc: [f64; 3], jerk: [f64; 3]) -> MachineLimits {
    let v = [250.0, 250.0, 250.0, 0.0, 0.0, 0.0];
    MachineLimits {
        limits: Limits {
            velocity: v,
            rapid: v,
            acceleration: [acc[0], acc[1], acc[2], 0.0, 0.0, 0.0],
            jerk: [jerk[0], jerk[1], jerk[2], 0.0, 0.0, 0.0],
        },
        ..common::machine()
    }
}

/// Checks, at both ends and the middle of every interval of `path`'s first segment, that the
/// interval's budgets at its budget speed keep each axis's acceleration and jerk.
fn assert_budgets_hold(path: &Path, m: &MachineLimits) {
    let seg = &path.segments[0];
    let ends = SegmentEnds::default();
    let mut ivs = Vec::new();
    segment_intervals(seg, 0.0, m, &ends, Part::Whole, &mut ivs).unwrap();
    for iv in ivs.iter().filter(|iv| iv.length() > 0.0) {
        let (c, a, j) = (iv.budget_mm_s, iv.accel_mm_s2, iv.jerk_mm_s3);
        assert!(iv.geometric_mm_s <= c * (1.0 + 1e-12), "{iv:?}");
        for s in [iv.s0, 0.5 * (iv.s0 + iv.s1), iv.s1] {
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
    let m = MachineLimits {
        limits: Limits {
            velocity: [156.0, 188.0, 202.0, 0.0, 0.0, 0.0],
            rapid: [156.0, 188.0, 202.0, 0.0, 0.0, 0.0],
            acceleration: [5090.0, 3190.0, 4720.0, 0.0, 0.0, 0.0],
            jerk: [5000.0, 5000.0, 5000.0, 0.0, 0.0, 0.0],
        },
        ..common::machine()
    };
    let path = common::programmed(program.as_bytes());
    assert_budgets_hold(&path, &m);
    let inputs = common::inputs(program.as_bytes());
    let planned_s = plan_all(inputs, m, 1000).unwrap().duration_s;
    assert!(planned_s < 1.7, "planned {planned_s} s, optimum 1.071 s");
}
