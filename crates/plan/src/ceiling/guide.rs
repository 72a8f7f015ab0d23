//! How an interval's ceiling and budgets are chosen where its curvature leaves little of the
//! axis limits for speed changes.
//!
//! Most curves keep shares of the floors ([`Shares::at_most`]): the motion passes them at
//! speed, and the budgets serve the speed changes around them. An arc's curvature is the same
//! all along it; where it binds below the feed at the highest override, the budget speed
//! that runs the arc fastest is found once for the whole arc
//! ([`Shares::fastest`]: the least time from rest to rest over its length at the feed, with
//! the budgets each speed leaves), where that is faster than the kept shares; each interval
//! then takes that speed and those budgets, or less where its own maxima leave less
//! ([`Shares::guided`]), so that the budgets do not vary along the arc. Any choice is safe:
//! the budgets hold at the budget speed and below it.

use super::share::{Budgets, Run};
use super::{MAX_OVERRIDE, MachineLimits, Maxima, Shares, geometric_ceiling};
use crate::path::Segment;

/// Per-axis velocity (mm/s), acceleration (mm/s²) and jerk (mm/s³) limits.
type AxisLimits<'a> = (&'a [f64; 6], &'a [f64; 6], &'a [f64; 6]);

/// How an interval's ceiling and budgets are chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Choice {
    /// Keep shares of the floors (`Shares::at_most`): for curves the motion passes at speed.
    Floors,
    /// The budget speed and budgets chosen for the whole segment (an arc: `Shares::fastest`
    /// over its maxima); each interval takes at most those (`Shares::guided`).
    Guided {
        /// Budget speed, mm/s.
        speed_mm_s: f64,
        /// The budgets at that speed.
        most: Budgets,
    },
}

/// The [`Choice::Guided`] of an arc whose curvature binds below the highest override's feed,
/// [`Shares::fastest`] over its maxima sampled at [`GUIDE_SAMPLES`] points, where it runs the
/// arc faster than the kept shares do.
pub(super) fn arc_guide(
    seg: &Segment,
    len: f64,
    feed: f64,
    rapid: bool,
    (vel, acc, jerk): AxisLimits,
    m: &MachineLimits,
) -> Choice {
    let mut mx = Maxima::default();
    for k in 0..=GUIDE_SAMPLES {
        mx.add(&seg.curve.derivs_at_s(len * k as f64 / GUIDE_SAMPLES as f64));
    }
    mx.widen(1.02);
    let Ok(c) = geometric_ceiling(&mx, vel, acc, jerk, true, m) else {
        return Choice::Floors;
    };
    let feed_mm_s = if rapid { f64::INFINITY } else { feed };
    if feed_mm_s * MAX_OVERRIDE <= c {
        // The feed binds at every override: the ceiling keeps the override's headroom.
        return Choice::Floors;
    }
    // Below, the curvature binds: `c` is the arc's top speed.
    let shares = Shares {
        mx: &mx,
        acc,
        jerk,
        soft: true,
        period_s: m.period_s,
    };
    let run = Run {
        feed_mm_s,
        stretch_mm: len,
    };
    let (speed_mm_s, most) = shares.fastest(&run, c);
    let (kept_speed, kept) = shares.at_most(c);
    if run.time(speed_mm_s, &most) < run.time(kept_speed, &kept) {
        Choice::Guided { speed_mm_s, most }
    } else {
        Choice::Floors
    }
}

/// Points an arc's maxima are sampled at for its [`Choice::Guided`].
const GUIDE_SAMPLES: usize = 32;
