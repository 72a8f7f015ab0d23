//! The random machine of a case.

use crate::rng::{Rng, Span};
use contour_machine::{AxisLimits, DynamicsFactors, Machine};

/// Range of the axis velocity limits, mm/s.
pub const VELOCITY_MM_S: Span = Span {
    lo: 50.0,
    hi: 500.0,
};
/// Range of the axis acceleration limits, mm/s².
pub const ACCELERATION_MM_S2: Span = Span {
    lo: 500.0,
    hi: 10_000.0,
};
/// Range of the axis jerk limits, mm/s³ (100× from the gentlest to the stiffest).
pub const JERK_MM_S3: Span = Span {
    lo: 5_000.0,
    hi: 500_000.0,
};
/// The interpolation periods drawn, µs.
const PERIODS_US: [u32; 2] = [125, 250];
/// Share of machines whose axes are drawn independently (the others scale one draw per
/// quantity by 0.5-1 per axis, as on a gantry with a slower Z).
const INDEPENDENT_AXES: f64 = 0.3;

/// `x` rounded to 3 significant digits (readable machine files; the writer keeps the value
/// exactly).
fn round3(x: f64) -> f64 {
    format!("{x:.2e}").parse().expect("a number")
}

/// One value of `range` (log-uniform), or the shared `base` scaled by 0.5-1 and kept in the
/// range.
fn draw(rng: &mut Rng, range: Span, base: Option<f64>) -> f64 {
    let v = match base {
        Some(b) => (b * rng.range(0.5, 1.0)).max(range.lo),
        None => rng.log_in(range),
    };
    round3(v.clamp(range.lo, range.hi))
}

/// Acceleration and jerk factors of a DYN mode, each in `[lo, 1]`.
fn factors(rng: &mut Rng, lo: f64) -> DynamicsFactors {
    DynamicsFactors {
        acceleration: round3(rng.range(lo, 1.0)),
        jerk: round3(rng.range(lo, 1.0)),
    }
}

/// A random machine named `campaign-<seed>`: X, Y, Z limits in the ranges above, rapid at
/// 0.6-1 of the velocity, period 125 or 250 µs, path tolerance 0.002-0.05 mm, chord
/// tolerance 0.0005-0.005 mm, a 200- or 1000-block window, DYNNORM at 1 and the other DYN
/// factors in [0.3, 1] (DYNFINISH) to [0.7, 1] (DYNPOS).
pub(crate) fn machine(rng: &mut Rng, seed: u64) -> Machine {
    let mut m = Machine::builtin();
    m.name = format!("campaign-{seed}");
    m.interpolator.period_us = PERIODS_US[rng.below(PERIODS_US.len())];
    m.interpolator.lookahead_blocks = if rng.chance(0.2) { 200 } else { 1000 };
    m.tolerance.path_mm = round3(rng.log_range(0.002, 0.05));
    m.tolerance.chord_mm = round3(rng.log_range(0.0005, 0.005));
    let shared = !rng.chance(INDEPENDENT_AXES);
    let base = |rng: &mut Rng, range: Span| shared.then(|| rng.log_in(range));
    let (v, a, j) = (
        base(rng, VELOCITY_MM_S),
        base(rng, ACCELERATION_MM_S2),
        base(rng, JERK_MM_S3),
    );
    let axis = |rng: &mut Rng| {
        let velocity = draw(rng, VELOCITY_MM_S, v);
        AxisLimits {
            max_velocity_mm_s: velocity,
            max_acceleration_mm_s2: draw(rng, ACCELERATION_MM_S2, a),
            max_jerk_mm_s3: draw(rng, JERK_MM_S3, j),
            max_rapid_mm_s: round3(velocity * rng.range(0.6, 1.0)).min(velocity),
        }
    };
    m.axes.x = axis(rng);
    m.axes.y = axis(rng);
    m.axes.z = axis(rng);
    m.dynamics.pos = factors(rng, 0.7);
    m.dynamics.rough = factors(rng, 0.6);
    m.dynamics.semi_finish = factors(rng, 0.4);
    m.dynamics.finish = factors(rng, 0.3);
    m
}
