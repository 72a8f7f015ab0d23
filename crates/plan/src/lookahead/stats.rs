//! The planner's counters: steps, recoveries, stops, and what limited the feed for how long.

use super::Planner;
use super::safety::Verdict;
use crate::ceiling::Interval;
use alloc::vec::Vec;

/// Most source lines kept in [`PlanStats::window_limited_lines`].
pub const MAX_WINDOW_LIMITED_LINES: usize = 10_000;

/// Most recovery times kept in [`PlanStats::recovery_times_s`].
const MAX_RECOVERY_TIMES: usize = 16;

/// What limited the feed, per kind, in seconds of motion.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Binding {
    /// Moving at the jerk or acceleration limit with nothing ahead binding.
    pub free_s: f64,
    /// The programmed feed (with override) binds.
    pub feed_s: f64,
    /// Axis velocity, curvature (acceleration, jerk) or chord error binds.
    pub geometry_s: f64,
    /// A junction cap (curvature step) binds.
    pub junction_s: f64,
    /// Braking for an exact stop.
    pub stop_s: f64,
    /// The end of the lookahead window binds although the program goes on.
    pub window_s: f64,
    /// At rest in a dwell (G4, a canned cycle's dwell).
    pub dwell_s: f64,
}

/// Counters of the planner.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlanStats {
    /// Steps planned.
    pub steps: u64,
    /// Steps where no jerk was safe (after an override cut or a hold): braking at the limit.
    pub recovery_steps: u64,
    /// Times (s) of the first few recovery steps, for diagnosis.
    pub recovery_times_s: Vec<f64>,
    /// Seconds of motion per binding kind.
    pub binding: Binding,
    /// Source lines where the window end limited the feed (first occurrence of each run; the
    /// first [`MAX_WINDOW_LIMITED_LINES`], so that memory stays constant on endless streams).
    pub window_limited_lines: Vec<u32>,
    /// Exact stops made.
    pub stops: u64,
}

impl PlanStats {
    /// Counts a recovery step at time `t_s`.
    pub(super) fn record_recovery(&mut self, t_s: f64) {
        self.recovery_steps += 1;
        if self.recovery_times_s.len() < MAX_RECOVERY_TIMES {
            self.recovery_times_s.push(t_s);
        }
    }
}

/// The kind of limit that bound a period of motion (see [`Binding`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Bound {
    Free,
    Feed,
    Geometry,
    Junction,
    Stop,
    Window,
}

impl Planner {
    /// The kind of limit of `why`, while the interval it names is in the window.
    pub(super) fn bound_by(&self, why: Verdict) -> Bound {
        match why {
            Verdict::Safe | Verdict::Limit => Bound::Free,
            Verdict::Stop { window: true, .. } => Bound::Window,
            Verdict::Stop { window: false, .. } => Bound::Stop,
            Verdict::Ceiling { q, .. } => {
                let iv: &Interval = self.win.get(q);
                if iv.length() == 0.0 {
                    Bound::Junction
                } else if self.win.ceiling(q) < iv.geometric_mm_s {
                    Bound::Feed
                } else {
                    Bound::Geometry
                }
            }
        }
    }

    /// Adds `h` seconds of motion to the binding kind of `why`.
    pub(super) fn account(&mut self, why: Verdict, h: f64) {
        let bound = self.bound_by(why);
        self.count(bound, h);
    }

    /// Adds `h` seconds of motion to `bound` for a step that may start a braking followed
    /// over later periods, which are counted to the same ([`Planner::landing_binding`]).
    pub(super) fn count_first_period(&mut self, bound: Bound, h: f64) {
        self.landing_binding = bound;
        self.count(bound, h);
    }

    /// Adds `h` seconds of motion to `bound`.
    pub(super) fn count(&mut self, bound: Bound, h: f64) {
        let b = &mut self.stats.binding;
        match bound {
            Bound::Free => b.free_s += h,
            Bound::Window => {
                b.window_s += h;
                if !self.window_limited
                    && self.stats.window_limited_lines.len() < MAX_WINDOW_LIMITED_LINES
                {
                    let line = self.segs[self.cur_seg - self.seg_base].seg.line;
                    self.stats.window_limited_lines.push(line);
                }
                self.window_limited = true;
                return;
            }
            Bound::Stop => b.stop_s += h,
            Bound::Junction => b.junction_s += h,
            Bound::Feed => b.feed_s += h,
            Bound::Geometry => b.geometry_s += h,
        }
        self.window_limited = false;
    }
}
