//! Whether rounding a corner saves time over stopping at it.
//!
//! A blend inside a small tolerance is a tight curve: its ceiling (centripetal acceleration,
//! and under SOFT the jerk of the curvature changing along it, which grows as the blend
//! shrinks) can be a few mm/s. Crawling through it then takes longer than braking to rest at
//! the corner and accelerating away, which stays on the programmed path and so inside any
//! tolerance. [`blend_pays`] compares the two with the planner's own limits on the lines
//! and the blend ([`segment_intervals`]) and the closed-form S-curve speed change:
//!
//! - stopping costs `T(v, 0)` over passing at the approach speed `v`, plus the two trimmed
//!   line ends (`2l − L_b` longer than the blend) at `v`;
//! - blending costs half of `T(v, v_b)·(v − v_b)/v` for accelerating from the blend's lowest
//!   ceiling `v_b`, the other half for braking into it as the planner brakes (for each
//!   ceiling lower than all before it, with the smallest budgets up to it, the blend's
//!   among them), plus the time through the blend at its ceilings less `L_b / v`,
//!
//! where `T(v, u)` is the duration of a jerk-limited speed change (`(v−u)/A + A/J` when the
//! acceleration limit is reached, `2√((v−u)/J)` otherwise, `(v−u)/A` under BRISK): a speed
//! change between cruises covers `(v+u)/2·T`, so it loses `T(v−u)/2v` against cruising, once
//! braking and once accelerating. The approach speed is the lower of the lines' ceilings and
//! of the speeds from which each line can stop within its length.

use crate::ceiling::{Interval, MachineLimits, Part, Reach, SegmentEnds, segment_intervals};
use crate::path::Segment;
use alloc::vec::Vec;

/// Whether passing the corner between lines `a` and `b` on `blend` (which replaces the last
/// `trim_mm` of `a` and the first `trim_mm` of `b`) is faster than stopping at the corner.
/// True when the limits cannot say (a segment the machine cannot move along).
pub fn blend_pays(
    a: &Segment,
    b: &Segment,
    blend: &Segment,
    trim_mm: f64,
    m: &MachineLimits,
) -> bool {
    let (Some(la), Some(lb), Some(through)) =
        (line_limits(a, m), line_limits(b, m), intervals(blend, m))
    else {
        return true;
    };
    let budgets = Budgets {
        accel_mm_s2: la.accel_mm_s2.min(lb.accel_mm_s2),
        jerk_mm_s3: la.jerk_mm_s3.min(lb.jerk_mm_s3),
        soft: a.modes.soft && b.modes.soft,
    };
    let v = [
        la.ceiling(1.0),
        lb.ceiling(1.0),
        budgets.stoppable_within(a.curve.length()),
        budgets.stoppable_within(b.curve.length()),
    ]
    .into_iter()
    .fold(f64::INFINITY, f64::min);
    let v_b = through
        .iter()
        .map(|iv| iv.ceiling(1.0))
        .fold(f64::INFINITY, f64::min);
    if !(v > 0.0 && v.is_finite() && v_b > 0.0) || v_b >= v {
        return true;
    }
    let length: f64 = through.iter().map(Interval::length).sum();
    let time: f64 = through.iter().map(|iv| iv.length() / iv.ceiling(1.0)).sum();
    let blending = braking_into(&through, budgets, v, m.period_s)
        + 0.5 * budgets.change_s(v - v_b) * (v - v_b) / v
        + (time - length / v);
    let stopping = budgets.change_s(v) + (2.0 * trim_mm - length).max(0.0) / v;
    blending <= stopping
}

/// Time (s) that braking from `v` (mm/s) for the blend's intervals `through` loses against
/// passing at `v`, as the planner brakes: for each ceiling that is lower than all before it,
/// with the smallest budgets up to it, the line's among them; a ceiling that braking from the
/// one before it (at zero acceleration) already meets is left out, an estimate of the chain's
/// dominance test (which also allows for arriving there still accelerating). Accelerating out is counted
/// apart, with the line's budgets (half of a speed change each way).
fn braking_into(through: &[Interval], line: Budgets, v: f64, period_s: f64) -> f64 {
    let mut before = line;
    let mut lowest: Option<&Interval> = None;
    let mut worst: f64 = 0.0;
    for iv in through {
        let c = iv.ceiling(1.0);
        let below = lowest.is_none_or(|p| c < p.ceiling(1.0));
        let met = lowest.is_some_and(|p| {
            let gap = iv.s0 - p.s0 - c * period_s;
            crate::brake::brake_distance(
                p.ceiling(1.0),
                0.0,
                c,
                before.accel_mm_s2,
                before.jerk_mm_s3,
            ) <= gap
        });
        if below && !met && c < v {
            worst = worst.max(0.5 * before.change_s(v - c) * (v - c) / v);
        }
        if below {
            lowest = Some(iv);
        }
        before.accel_mm_s2 = before.accel_mm_s2.min(iv.accel_mm_s2);
        before.jerk_mm_s3 = before.jerk_mm_s3.min(iv.jerk_mm_s3);
    }
    worst
}

/// Tangential limits shared by the two lines.
#[derive(Clone, Copy)]
struct Budgets {
    accel_mm_s2: f64,
    jerk_mm_s3: f64,
    soft: bool,
}

impl Budgets {
    /// Duration (s) of a speed change by `dv` mm/s between two cruises.
    fn change_s(&self, dv: f64) -> f64 {
        let (a, j) = (self.accel_mm_s2, self.jerk_mm_s3);
        if !self.soft {
            dv / a
        } else if dv * j >= a * a {
            dv / a + a / j
        } else {
            2.0 * libm::sqrt(dv / j)
        }
    }

    /// Highest speed (mm/s) from which a stop takes at most `length_mm`.
    fn stoppable_within(&self, length_mm: f64) -> f64 {
        let covers = |v: f64| 0.5 * v * self.change_s(v);
        let mut hi = 1.0;
        while covers(hi) < length_mm && hi < 1e9 {
            hi *= 2.0;
        }
        let mut lo = 0.0;
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if covers(mid) <= length_mm {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }
}

/// The one interval of a straight segment.
fn line_limits(s: &Segment, m: &MachineLimits) -> Option<Interval> {
    intervals(s, m)?.into_iter().find(|iv| iv.length() > 0.0)
}

/// The planner's intervals of `s`, without its point caps.
fn intervals(s: &Segment, m: &MachineLimits) -> Option<Vec<Interval>> {
    let mut out = Vec::new();
    segment_intervals(
        s,
        0.0,
        m,
        &SegmentEnds::default(),
        &Reach::UNBOUNDED,
        Part::Whole,
        &mut out,
    )
    .ok()?;
    out.retain(|iv| iv.length() > 0.0);
    (!out.is_empty()).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_speed_change_covers_its_closed_form_distance() {
        let soft = Budgets {
            accel_mm_s2: 5000.0,
            jerk_mm_s3: 1e5,
            soft: true,
        };
        // 500 mm/s to rest: the acceleration limit is reached (500 > A²/J = 250).
        assert!((soft.change_s(500.0) - (0.1 + 0.05)).abs() < 1e-12);
        // 100 mm/s: it is not, 2√(100/1e5).
        assert!((soft.change_s(100.0) - 2.0 * libm::sqrt(1e-3)).abs() < 1e-12);
        // The stoppable speed inverts the distance of the stop.
        let v = soft.stoppable_within(10.0);
        assert!((0.5 * v * soft.change_s(v) - 10.0).abs() < 1e-9, "{v}");
        let brisk = Budgets {
            soft: false,
            ..soft
        };
        assert!((brisk.change_s(500.0) - 0.1).abs() < 1e-12);
    }
}
