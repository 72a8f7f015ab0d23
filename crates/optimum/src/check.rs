//! The sampled check: the motion `s(t)` ([`crate::timing::Motion`]) sampled at the
//! interpolation period, each sample's position on the path, and the per-axis finite
//! differences the verifier takes ([`contour_plan::verify()`]): velocity
//! `(x[k] − x[k−1]) / T`, acceleration `(x[k+1] − 2x[k] + x[k−1]) / T²`, jerk
//! `(x[k+1] − 3x[k] + 3x[k−1] − x[k−2]) / T³` (where all four samples run under SOFT). The
//! limits are each sample's segment's (dynamics factors applied; a velocity difference takes
//! the rapid limits when either sample is on a rapid). Two samples at rest are added before
//! and after the motion.
//!
//! A profile that the check finds over a limit is slowed down uniformly in time by the
//! factor `σ` that brings the worst ratio within the project's verification tolerances
//! ([`VELOCITY_TOLERANCE`], [`ACCELERATION_TOLERANCE`], [`JERK_TOLERANCE`]; velocity scales
//! with `1/σ`, acceleration `1/σ²`, jerk `1/σ³`) and checked again.

use contour_geom::{AXES, Cursor, Point};
use contour_plan::path::segment_starts;

use crate::limits::SegmentLimits;
use crate::section::Section;
use crate::timing::Motion;

/// Velocity ratios up to `1 +` this pass (as `contour simulate --verify`).
pub const VELOCITY_TOLERANCE: f64 = 1e-6;
/// Acceleration ratios up to `1 +` this pass.
pub const ACCELERATION_TOLERANCE: f64 = 1e-6;
/// Jerk ratios up to `1 +` this pass.
pub const JERK_TOLERANCE: f64 = 0.01;
/// Most slow-down rounds.
const MAX_ROUNDS: usize = 8;
/// Samples at rest added on either side.
const PAD: usize = 2;

/// The largest ratio to its limit of each sampled quantity, over all axes and samples.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Peaks {
    /// Largest `|v| / v_max`.
    pub velocity: f64,
    /// Largest `|a| / a_max`.
    pub acceleration: f64,
    /// Largest `|j| / j_max` (SOFT stencils only).
    pub jerk: f64,
}

impl Peaks {
    /// True when every ratio is within the tolerances.
    pub fn pass(&self) -> bool {
        self.velocity <= 1.0 + VELOCITY_TOLERANCE
            && self.acceleration <= 1.0 + ACCELERATION_TOLERANCE
            && self.jerk <= 1.0 + JERK_TOLERANCE
    }

    /// The time factor that brings the ratios within the tolerances (1 when they are).
    fn slow_down(&self) -> f64 {
        (self.velocity / (1.0 + VELOCITY_TOLERANCE))
            .max((self.acceleration / (1.0 + ACCELERATION_TOLERANCE)).sqrt())
            .max((self.jerk / (1.0 + JERK_TOLERANCE)).cbrt())
            .max(1.0)
    }
}

/// The checked motion: its time factor and what the check found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Checked {
    /// Time factor applied to the motion (1 when it passed as it was).
    pub scale: f64,
    /// The ratios of the scaled motion.
    pub peaks: Peaks,
}

/// Samples of one section: positions and the segment of each.
struct Samples {
    pos: Vec<Point>,
    seg: Vec<usize>,
}

/// Samples the motion `motion` slowed by `scale` along `section` at `period_s`.
fn sample(section: &Section, motion: &Motion, scale: f64, period_s: f64) -> Samples {
    let duration = motion.duration_s() * scale;
    let steps = (duration / period_s).ceil() as usize;
    let starts = segment_starts(section.segments.iter().copied());
    let length = starts[starts.len() - 1];
    let mut out = Samples {
        pos: Vec::with_capacity(steps + 2 * PAD + 1),
        seg: Vec::with_capacity(steps + 2 * PAD + 1),
    };
    let (mut cell, mut k_seg, mut cursor) = (0, 0, Cursor::default());
    let last = section.segments.len() - 1;
    for k in 0..steps + 2 * PAD + 1 {
        let t = (k as f64 - PAD as f64) * period_s / scale;
        let s = motion.position(t, &mut cell).clamp(0.0, length);
        while k_seg < last && s > starts[k_seg + 1] {
            k_seg += 1;
            cursor = Cursor::default();
        }
        let start = starts[k_seg];
        let curve = &section.segments[k_seg].curve;
        let local = (s - start).clamp(0.0, curve.length());
        out.pos.push(curve.point_at_s_cursor(local, &mut cursor));
        out.seg.push(k_seg);
    }
    out
}

/// The peaks of the samples against `limits` (by segment) at `period_s`.
fn peaks(sm: &Samples, limits: &[SegmentLimits], period_s: f64) -> Peaks {
    let (t1, t2, t3) = (
        period_s,
        period_s * period_s,
        period_s * period_s * period_s,
    );
    let n = sm.pos.len();
    let mut out = Peaks::default();
    let ratio = |d: f64, limit: f64| if limit > 0.0 { d.abs() / limit } else { 0.0 };
    for k in 1..n {
        let (la, lb) = (&limits[sm.seg[k - 1]], &limits[sm.seg[k]]);
        for ax in 0..AXES {
            let x = |i: usize| sm.pos[i][ax];
            let v_lim = la.velocity_mm_s[ax].max(lb.velocity_mm_s[ax]);
            out.velocity = out.velocity.max(ratio((x(k) - x(k - 1)) / t1, v_lim));
            if k + 1 < n {
                let lc = &limits[sm.seg[k + 1]];
                let a_lim = la.acceleration_mm_s2[ax]
                    .min(lb.acceleration_mm_s2[ax])
                    .min(lc.acceleration_mm_s2[ax]);
                let a = (x(k + 1) - 2.0 * x(k) + x(k - 1)) / t2;
                out.acceleration = out.acceleration.max(ratio(a, a_lim));
                if k >= 2 {
                    let ld = &limits[sm.seg[k - 2]];
                    if [la, lb, lc, ld].iter().all(|l| l.soft) {
                        let j_lim = [la, lb, lc, ld]
                            .iter()
                            .map(|l| l.jerk_mm_s3[ax])
                            .fold(f64::INFINITY, f64::min);
                        let j = (x(k + 1) - 3.0 * x(k) + 3.0 * x(k - 1) - x(k - 2)) / t3;
                        out.jerk = out.jerk.max(ratio(j, j_lim));
                    }
                }
            }
        }
    }
    out
}

/// Checks the motion `motion` along `section` (segments under `limits`) at `period_s`,
/// slowing it down until it passes (at most a few rounds; the last round's ratios are
/// reported either way).
pub fn check(
    section: &Section,
    limits: &[SegmentLimits],
    motion: &Motion,
    period_s: f64,
) -> Checked {
    let mut scale = 1.0;
    let mut found = peaks(&sample(section, motion, scale, period_s), limits, period_s);
    for _ in 0..MAX_ROUNDS {
        if found.pass() {
            break;
        }
        scale *= found.slow_down() * (1.0 + 1e-9);
        found = peaks(&sample(section, motion, scale, period_s), limits, period_s);
    }
    Checked {
        scale,
        peaks: found,
    }
}
