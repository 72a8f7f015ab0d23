//! Curvature steps: points where the curvature vector jumps (a knot of a spline whose second
//! derivative is not continuous, a junction of a line and an arc). Each axis's acceleration
//! then steps at the path speed's square, which the sampled jerk sees. A step caps the speed
//! it is crossed with ([`curvature_step_cap`]), and under SOFT the path around it keeps the
//! step's share of each axis's jerk free ([`StepZone`]), on both sides of a junction too.

use contour_geom::Derivs;

/// Share of an axis's jerk limit that the acceleration step at a curvature step (a knot or a
/// junction where the curvature jumps) may take in the sampled jerk under SOFT; the intervals
/// the samples of its jerk stencils reach keep what it takes for the path's own jerk.
pub const CURVATURE_STEP_SHARE: f64 = 0.25;
/// Largest weight of an acceleration step `Δa` in the sampled jerk, in units of `Δa / T`: the
/// third difference of the samples is the mean of the jerk under a quadratic B-spline three
/// periods wide, whose peak is 3/4.
const STEP_JERK_WEIGHT: f64 = 0.75;
/// A curvature step whose share of every axis's sampled jerk stays below this fraction of the
/// limit (the rounding-sized steps at the knots of a fitted spline, curvature-continuous in
/// exact arithmetic) gets no zone: splitting the intervals around every such knot would cost
/// planning time for nothing measurable.
const NEGLIGIBLE_STEP_SHARE: f64 = 1e-3;
/// Periods on either side of a curvature step whose samples share a jerk stencil with it.
const STEP_ZONE_STENCIL_PERIODS: f64 = 3.0;

/// A curvature step at the junction of two segments that both run under SOFT.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JunctionStep {
    /// Derivatives by arc length at the end of the segment before the junction.
    pub before: Derivs,
    /// Derivatives by arc length at the start of the segment after it.
    pub after: Derivs,
    /// The junction's speed cap ([`curvature_step_cap`]), mm/s.
    pub cap_mm_s: f64,
}

/// Near a curvature step, the stretch of path whose samples share a jerk stencil with the
/// step, and the share of each axis's jerk limit the path keeps there.
#[derive(Debug, Clone, Copy)]
pub(super) struct StepZone {
    /// Start, mm from the segment start.
    pub(super) lo_mm: f64,
    /// End, mm from the segment start.
    pub(super) hi_mm: f64,
    /// Factor on each axis's jerk limit.
    pub(super) keep: [f64; 6],
}

impl StepZone {
    /// The step takes a measurable share of some axis's jerk.
    pub(super) fn matters(&self) -> bool {
        self.keep.iter().any(|&k| k < 1.0 - NEGLIGIBLE_STEP_SHARE)
    }

    /// `s` (mm from the segment start) lies strictly inside the zone.
    pub(super) fn covers(&self, s: f64) -> bool {
        self.lo_mm < s && s < self.hi_mm
    }
}

/// The zone of the curvature step at `s` (mm from the segment start, within `[0, len_mm]`)
/// between the second derivatives of `l` and `r`, crossed at most at `speed` (mm/s): within
/// [`zone_half_width_mm`] of it, each axis keeps what the step's share of its sampled jerk
/// at that speed leaves of `jerk` (mm/s³).
pub(super) fn step_zone(
    s: f64,
    (l, r): (&Derivs, &Derivs),
    speed: f64,
    len_mm: f64,
    (acc, jerk): (&[f64; 6], &[f64; 6]),
    period_s: f64,
) -> StepZone {
    let mut keep = [1.0; 6];
    for i in 0..6 {
        let dk = (l.d2[i] - r.d2[i]).abs();
        if dk > 1e-9 && jerk[i] > 0.0 {
            let share = STEP_JERK_WEIGHT * dk * speed * speed / (period_s * jerk[i]);
            keep[i] = 1.0 - share.min(CURVATURE_STEP_SHARE);
        }
    }
    let w_mm = zone_half_width_mm(speed, acc, period_s);
    StepZone {
        lo_mm: (s - w_mm).max(0.0),
        hi_mm: (s + w_mm).min(len_mm),
        keep,
    }
}

/// How far (mm) on either side of a step crossed at most at `speed` (mm/s) its zone reaches:
/// the travel of [`STEP_ZONE_STENCIL_PERIODS`] periods at that speed plus what the highest
/// tangential acceleration the axis limits `acc` (mm/s²) allow adds in that time.
pub(super) fn zone_half_width_mm(speed: f64, acc: &[f64; 6], period_s: f64) -> f64 {
    let a_mm_s2 = libm::sqrt(acc.iter().map(|a| a * a).sum::<f64>());
    let t_s = STEP_ZONE_STENCIL_PERIODS * period_s;
    t_s * (speed + 0.5 * t_s * a_mm_s2)
}

/// Highest speed at which a jump of the curvature vector from `l` to `r` keeps the axis
/// acceleration step's share of the sampled jerk within [`CURVATURE_STEP_SHARE`] of the jerk
/// limit (SOFT), or the step within the acceleration limit (BRISK).
pub fn curvature_step_cap(
    l: &Derivs,
    r: &Derivs,
    jerk: &[f64; 6],
    acc: &[f64; 6],
    soft: bool,
    period_s: f64,
) -> f64 {
    let mut cap = f64::INFINITY;
    for i in 0..6 {
        let dk = (l.d2[i] - r.d2[i]).abs();
        if dk > 1e-9 {
            let allowed = if soft {
                CURVATURE_STEP_SHARE * jerk[i] * period_s / STEP_JERK_WEIGHT
            } else {
                acc[i]
            };
            cap = cap.min(libm::sqrt(allowed / dk));
        }
    }
    cap
}
