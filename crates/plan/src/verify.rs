//! The verifier: checks a sampled position trace against the machine's limits and the
//! programmed path.
//!
//! [`verify`] takes the commanded positions at a fixed period and reports, per axis, the
//! largest velocity, acceleration and jerk as fractions of the limits (by finite
//! differences), the largest distance of a sample from the path, and the distance between the
//! last sample and the end of the path. [`Report::within`] turns the report into pass/fail.

use alloc::vec::Vec;
use contour_gcode::command::Feed;
use contour_geom::{AXES, Point, distance};

use crate::limits::Limits;
use crate::path::Path;

/// Slack (mm) added to the 1-Lipschitz bound before the tracked local search is distrusted.
const TRACK_SLACK_MM: f64 = 1e-9;

/// A tracked distance above twice the previous one plus this (mm) also triggers the full
/// search (the trace has jumped to another part of the path).
const JUMP_MM: f64 = 1e-6;

/// The largest value of one quantity on one axis.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Peak {
    /// Largest `|value| / limit` (0 when the axis never moves; `f64::INFINITY` when it moves
    /// with a zero limit; NaN when a sample is not finite).
    pub ratio: f64,
    /// Sample index the maximum is reported at (see [`verify`] for the stencils).
    pub sample: usize,
}

/// What [`verify`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Per axis (X Y Z A B C): largest `|v| / v_max`.
    pub velocity: [Peak; AXES],
    /// Per axis: largest `|a| / a_max`.
    pub acceleration: [Peak; AXES],
    /// Per axis: largest `|j| / j_max`.
    pub jerk: [Peak; AXES],
    /// Largest distance of a sample from the path, mm (`f64::INFINITY` for an empty path
    /// with samples; 0 without samples).
    pub deviation_mm: f64,
    /// Sample where the largest deviation occurs.
    pub deviation_sample: usize,
    /// Distance between the last sample and the path's end point, mm (`f64::INFINITY` when
    /// there are no samples or the path is empty).
    pub end_error_mm: f64,
    /// Index of the last sample (0 without samples).
    pub end_sample: usize,
}

/// Which bound a trace broke.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Check {
    /// Velocity limit.
    Velocity,
    /// Acceleration limit.
    Acceleration,
    /// Jerk limit.
    Jerk,
    /// Deviation from the path.
    Deviation,
    /// Distance of the last sample from the path's end.
    EndPoint,
}

/// A failed bound, as returned by [`Report::within`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Violation {
    /// The bound that failed.
    pub check: Check,
    /// The axis (0..6 = X Y Z A B C) for the kinematic checks, `None` for the geometric ones.
    pub axis: Option<usize>,
    /// What was measured: a ratio to the limit for the kinematic checks, mm otherwise.
    pub value: f64,
    /// What was allowed, in the same unit (`1 + tol` for ratios).
    pub allowed: f64,
    /// Sample index where `value` occurs (the last sample for [`Check::EndPoint`]).
    pub sample: usize,
}

impl Violation {
    /// How far over the bound, in the unit of `value` (`value - allowed`).
    pub fn excess(&self) -> f64 {
        self.value - self.allowed
    }

    /// `value / allowed`: how many times the bound was exceeded (used to pick the worst).
    pub fn severity(&self) -> f64 {
        let r = self.value / self.allowed;
        if r.is_nan() { f64::INFINITY } else { r }
    }
}

impl Report {
    /// Passes when every velocity ratio is ≤ `1 + v_tol`, every acceleration ratio
    /// ≤ `1 + a_tol`, every jerk ratio ≤ `1 + j_tol`, the deviation ≤ `deviation_mm` and the
    /// end error ≤ `end_mm`. NaN values fail.
    ///
    /// Otherwise returns the worst failed bound, the one with the largest
    /// [`Violation::severity`] (`value / allowed`); ties go to the earlier check in the order
    /// velocity, acceleration, jerk, deviation, end point, and within a check to the lower axis.
    /// (The worst rather than the first, because one bad sample breaks all three kinematic
    /// bounds and the jerk bound by far the most.)
    pub fn within(
        &self,
        v_tol: f64,
        a_tol: f64,
        j_tol: f64,
        deviation_mm: f64,
        end_mm: f64,
    ) -> Result<(), Violation> {
        let mut worst: Option<Violation> = None;
        let mut consider = |v: Violation| {
            let passes = v.value <= v.allowed;
            if !passes && worst.is_none_or(|w: Violation| v.severity() > w.severity()) {
                worst = Some(v);
            }
        };
        for (check, peaks, tol) in [
            (Check::Velocity, &self.velocity, v_tol),
            (Check::Acceleration, &self.acceleration, a_tol),
            (Check::Jerk, &self.jerk, j_tol),
        ] {
            for (axis, p) in peaks.iter().enumerate() {
                consider(Violation {
                    check,
                    axis: Some(axis),
                    value: p.ratio,
                    allowed: 1.0 + tol,
                    sample: p.sample,
                });
            }
        }
        consider(Violation {
            check: Check::Deviation,
            axis: None,
            value: self.deviation_mm,
            allowed: deviation_mm,
            sample: self.deviation_sample,
        });
        consider(Violation {
            check: Check::EndPoint,
            axis: None,
            value: self.end_error_mm,
            allowed: end_mm,
            sample: self.end_sample,
        });
        match worst {
            None => Ok(()),
            Some(v) => Err(v),
        }
    }
}

/// `|d| / limit`, with a zero (or negative) limit giving 0 for no motion and infinity else.
fn ratio(d: f64, limit: f64) -> f64 {
    if limit > 0.0 {
        libm::fabs(d) / limit
    } else if d == 0.0 {
        0.0
    } else {
        // Includes NaN differences: they must not pass.
        if d.is_nan() { f64::NAN } else { f64::INFINITY }
    }
}

/// Raises `peak` to `r` at `sample` if larger (NaN always wins and sticks).
fn raise(peak: &mut Peak, r: f64, sample: usize) {
    if peak.ratio.is_nan() {
        return;
    }
    if r > peak.ratio || r.is_nan() {
        *peak = Peak { ratio: r, sample };
    }
}

/// Closest distance from `q` to segment `i` of `path`.
fn seg_distance(path: &Path, i: usize, q: &Point) -> f64 {
    path.segments[i].curve.closest_point(q).distance
}

/// Nearest segment to `q` over the whole path: `(index, distance)`.
fn nearest_all(path: &Path, q: &Point) -> (usize, f64) {
    let mut best = (0, f64::INFINITY);
    for i in 0..path.segments.len() {
        let d = seg_distance(path, i, q);
        if d < best.1 {
            best = (i, d);
        }
    }
    best
}

/// Checks a trace of commanded positions against `limits` and `path`.
///
/// `samples[k]` is the position (X Y Z A B C, mm/degrees) at `t = k·period_s`.
///
/// **Kinematics.** Per axis, with `T = period_s`, the backward stencils
/// - velocity at sample `k ≥ 1`: `(x[k] − x[k−1]) / T`, centred at `t = (k − ½)T`;
/// - acceleration at `1 ≤ k ≤ n−2`: `(x[k+1] − 2x[k] + x[k−1]) / T²`, centred at `t = kT`;
/// - jerk at `2 ≤ k ≤ n−2`: `(x[k+1] − 3x[k] + 3x[k−1] − x[k−2]) / T³`, centred at
///   `t = (k − ½)T` (the same centre as the velocity at `k`).
///
/// For a piecewise-polynomial trace each difference is a weighted mean (B-spline kernel) of
/// the exact derivative over the stencil, so a trace within its limits gives ratios ≤ 1 up to
/// rounding. A single displaced sample `m` moves the jerk stencils at `m` and `m + 1` by the
/// same amount (weight 3), so its jerk peak is reported at one of the two.
///
/// The velocity limit is `limits.rapid` for a difference where either sample is nearest a
/// G0 segment of the path, `limits.velocity` otherwise. A zero limit counts as "the axis does
/// not exist": no motion on it gives ratio 0, any motion an infinite ratio.
///
/// **Deviation.** The distance of each sample to the nearest curve of the path
/// ([`contour_geom::Curve::closest_point`]). The search tracks the segment nearest the
/// previous sample and checks it and its two neighbours; because the distance to the path is
/// 1-Lipschitz in the sample, the tracked result is certainly wrong when it exceeds the
/// previous sample's distance plus the step between the samples (plus 1e-9 mm); it is also
/// distrusted when it exceeds twice the previous distance plus 1e-6 mm (a jump). Either way
/// the whole path is searched. The first sample is searched over the whole path. On a trace
/// that follows the path this costs O(samples + segments) closest-point queries (a
/// deviation growing from zero triggers only a few full searches). A trace that leaves the
/// tracked segments without a jump in distance, onto a segment that is not a neighbour, can
/// be reported too far from the path (never too close).
///
/// **BRISK.** Jerk is only checked where all four samples of the stencil are nearest to
/// segments run under SOFT.
///
/// **End point.** The distance between the last sample and [`Path::end`].
///
/// # Panics
/// In debug builds, when `period_s` is not positive and finite.
pub fn verify(samples: &[[f64; 6]], period_s: f64, path: &Path, limits: &Limits) -> Report {
    debug_assert!(
        period_s > 0.0 && period_s.is_finite(),
        "period must be positive: {period_s}"
    );
    let n = samples.len();

    // Deviation, with the nearest segment of every sample for the velocity limits.
    let mut nearest: Vec<usize> = Vec::with_capacity(n);
    let (mut deviation_mm, mut deviation_sample) = (0.0f64, 0usize);
    if path.segments.is_empty() {
        if n > 0 {
            deviation_mm = f64::INFINITY;
        }
    } else {
        let last = path.segments.len() - 1;
        let mut cur = 0usize;
        let mut prev_d = 0.0f64;
        for (k, q) in samples.iter().enumerate() {
            let (i, d) = if k == 0 {
                nearest_all(path, q)
            } else {
                // The segments the trace can reach in one step: neighbours, and every short
                // segment it may have skipped within twice the step's length.
                let step = distance(q, &samples[k - 1]);
                let reach = 2.0 * step + TRACK_SLACK_MM;
                let mut best = (cur, seg_distance(path, cur, q));
                let consider = |j: usize, best: &mut (usize, f64)| {
                    let d = seg_distance(path, j, q);
                    if d < best.1 {
                        *best = (j, d);
                    }
                };
                let (mut lo, mut hi, mut back, mut ahead) = (cur, cur, 0.0, 0.0);
                while lo > 0 && back <= reach {
                    lo -= 1;
                    consider(lo, &mut best);
                    back += path.segments[lo].curve.length();
                }
                while hi < last && ahead <= reach {
                    hi += 1;
                    consider(hi, &mut best);
                    ahead += path.segments[hi].curve.length();
                }
                let lipschitz = prev_d + step + TRACK_SLACK_MM;
                // Any distance above the tracking slack is confirmed by the whole-path search,
                // so a lost tracker costs time but never reports a false deviation. (This is
                // O(samples x segments) on traces that leave the path, such as blended ones: a
                // better tracker must come with blending.)
                if best.1 <= lipschitz
                    && best.1 <= 2.0 * prev_d + JUMP_MM
                    && best.1 <= TRACK_SLACK_MM
                {
                    best
                } else {
                    nearest_all(path, q)
                }
            };
            nearest.push(i);
            cur = i;
            prev_d = d;
            if d > deviation_mm || d.is_nan() && !deviation_mm.is_nan() {
                deviation_mm = d;
                deviation_sample = k;
            }
        }
    }
    let rapid_at = |k: usize| {
        nearest
            .get(k)
            .is_some_and(|&i| matches!(path.segments[i].feed, Feed::Rapid))
    };

    // Jerk is limited only under SOFT: BRISK blocks change acceleration in steps.
    let soft_at = |k: usize| nearest.get(k).is_none_or(|&i| path.segments[i].modes.soft);

    let mut velocity = [Peak::default(); AXES];
    let mut acceleration = [Peak::default(); AXES];
    let mut jerk = [Peak::default(); AXES];
    let (t1, t2, t3) = (
        period_s,
        period_s * period_s,
        period_s * period_s * period_s,
    );
    for k in 1..n {
        let v_lim = if rapid_at(k - 1) || rapid_at(k) {
            &limits.rapid
        } else {
            &limits.velocity
        };
        for ax in 0..AXES {
            let x = |i: usize| samples[i][ax];
            raise(
                &mut velocity[ax],
                ratio((x(k) - x(k - 1)) / t1, v_lim[ax]),
                k,
            );
            if k + 1 < n {
                let a = (x(k + 1) - 2.0 * x(k) + x(k - 1)) / t2;
                raise(&mut acceleration[ax], ratio(a, limits.acceleration[ax]), k);
                if k >= 2 && (k - 2..=k + 1).all(soft_at) {
                    let j = (x(k + 1) - 3.0 * x(k) + 3.0 * x(k - 1) - x(k - 2)) / t3;
                    raise(&mut jerk[ax], ratio(j, limits.jerk[ax]), k);
                }
            }
        }
    }

    let end_error_mm = match (samples.last(), path.end()) {
        (Some(q), Some(e)) => distance(q, &e),
        _ => f64::INFINITY,
    };
    Report {
        velocity,
        acceleration,
        jerk,
        deviation_mm,
        deviation_sample,
        end_error_mm,
        end_sample: n.saturating_sub(1),
    }
}
