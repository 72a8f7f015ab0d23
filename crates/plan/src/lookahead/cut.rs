//! Feed override cuts: the braking that follows a cut to the lower ceiling, and the cut
//! that waits. A cut that leaves no safe step (a constraint ahead that its lower ceilings
//! make unreachable, or no braking to the new ceiling that arrives safe) is deferred: the
//! motion goes on under the factor before it, which its plan was safe for, and the cut
//! applies at the first step from which the motion can follow it.

use super::Planner;
use super::safety::Verdict;
use super::state::{Budget, Landing};
use crate::brake::{Brake, shortest};

/// Lower ceilings an override cut's braking retargets to at most, one after the other.
const MAX_CUT_TARGETS: usize = 4;

/// An override cut that no step has followed yet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct FreshCut {
    /// The factor in effect before it (the highest, over cuts in a row).
    pub(super) before: f64,
    /// The braking being followed when it came, which the factor before it was safe for.
    pub(super) dropped: Option<Landing>,
}

impl FreshCut {
    /// The cut from factor `before`, dropping braking `dropped`, after `earlier` (a cut no
    /// step followed either): the first cut's factor and braking are the ones to go back to.
    pub(super) fn after(earlier: Option<FreshCut>, before: f64, dropped: Option<Landing>) -> Self {
        match earlier {
            Some(e) => FreshCut {
                before: e.before.max(before),
                dropped: e.dropped.or(dropped),
            },
            None => FreshCut { before, dropped },
        }
    }
}

impl Planner {
    /// Defers a fresh override cut (one no step has followed yet) that leaves no safe step:
    /// the motion goes on under the factor in effect before it, which its plan is safe for,
    /// with the braking it was following, until it can follow the cut
    /// ([`Planner::retry_deferred_cut`]). False when there is no fresh cut.
    pub(super) fn defer_cut(&mut self) -> bool {
        let Some(fresh) = self.fresh_cut.take() else {
            return false;
        };
        if self.deferred_cut.is_some() {
            return false;
        }
        self.deferred_cut = Some(self.win.factor());
        self.win.set_factor(fresh.before);
        self.landing = self.landing.or(fresh.dropped);
        true
    }

    /// Applies a deferred override cut when the motion, in interval `cur_iv`, can follow it
    /// from where it is now: within the cut's ceiling with a safe step, or above it with a
    /// braking to it that arrives safe.
    pub(super) fn retry_deferred_cut(&mut self, h: f64) {
        let Some(cut) = self.deferred_cut else {
            return;
        };
        let before = self.win.factor();
        self.win.set_factor(cut);
        let c = self.win.ceiling(self.cur_iv);
        let followable = if self.v <= c * (1.0 + 1e-3) {
            self.some_step_is_safe(h)
        } else {
            let reach = self.s + h * (self.v.max(0.0) + 0.5 * h * self.a.max(0.0)) + 1e-9;
            let budget = self.budgets_until(reach);
            self.safe_cut_braking(c, budget, h).is_some()
        };
        if followable {
            self.deferred_cut = None;
            self.landing = None;
        } else {
            self.win.set_factor(before);
        }
    }

    /// Some jerk of the step's range is safe from the current state (the lowest is the
    /// safest).
    fn some_step_is_safe(&self, h: f64) -> bool {
        let floor = Budget::from(self.win.min_budget());
        self.check(self.jerk_range(h).lo, h, floor) == Verdict::Safe
    }

    /// After an override cut to ceiling `c` (mm/s): the braking to commit to within `budget`
    /// and those of all it crosses. That is the shortest braking to `c`, or, where arriving
    /// at `c` with zero acceleration would leave no safe step (a corner blend just after: its
    /// lower ceilings could no longer be met), the one to the highest lower speed whose
    /// arrival is safe. `None` when there is none, or it would pass a ceiling below `c` on
    /// the way.
    pub(super) fn safe_cut_braking(&self, c: f64, budget: Budget, h: f64) -> Option<Landing> {
        let clear = |_: &Brake, at: f64| self.lowest_ceiling_until(self.cur_iv + 1, at) >= c;
        if let Some(safe) = self.safe_braking(c, budget, h, clear) {
            return Some(safe);
        }
        // A lower ceiling comes first (a corner blend just after the cut, whose ceiling the
        // cut left as it was): brake for the lowest one the braking would pass instead, as
        // the plan before the cut could, within the budgets of all it crosses.
        let mut target = c;
        for _ in 0..MAX_CUT_TARGETS {
            let b = self.braking_within(target, budget);
            let lower =
                self.lowest_ceiling_until(self.cur_iv + 1, self.s + b.distance(self.v, self.a));
            if lower >= target {
                break;
            }
            target = lower;
            let clear =
                |_: &Brake, at: f64| self.lowest_ceiling_until(self.cur_iv + 1, at) >= target;
            if let Some(safe) = self.safe_braking(target, budget, h, clear) {
                return Some(safe);
            }
        }
        None
    }

    /// The last resort after an override cut to ceiling `c` (mm/s) that no braking follows
    /// safely and that cannot be deferred: the shortest braking to `c` within `budget`,
    /// unless it passes a lower ceiling on the way.
    pub(super) fn cut_braking_within(&self, c: f64, budget: Budget) -> Option<Landing> {
        let clear = |_: &Brake, at: f64| self.lowest_ceiling_until(self.cur_iv + 1, at) >= c;
        let brake = shortest(self.v, self.a, c, budget.accel, budget.jerk);
        let at = self.s + brake.distance(self.v, self.a);
        (clear(&brake, at) && self.keeps_geometric_ceilings(&brake, at)).then_some(Landing {
            brake,
            at,
            speed: c,
            stop: false,
        })
    }
}
