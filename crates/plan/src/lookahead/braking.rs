//! Brakings the planner commits to and follows to their end: within the budgets of every
//! interval they cross, to a target speed, or to the highest speed at most the target whose
//! arrival leaves a safe step.

use super::Planner;
use super::bisect::{Until, bisect};
use super::state::{Budget, Landing};
use crate::brake::{Brake, shortest_within};

/// Bisection steps for the speed a braking brakes to when arriving at its target would not be
/// safe ([`Planner::safe_braking`]): to 1/1024 of the target, as more only costs planning
/// time (recoveries are frequent on dense programs).
const SAFE_TARGET_STEPS: usize = 10;
/// Speeds tried, evenly below the target, where the bisection finds none that arrives safe.
const SCAN_STEPS: usize = 16;
/// Bisection steps between the highest speed of the scan that arrives safe and the one above.
const SCAN_REFINE_STEPS: usize = 6;
/// Rounds in which a braking's budgets are lowered to those of what it crosses before the
/// window's smallest are taken ([`Planner::settled_braking`]).
const SETTLE_ROUNDS: usize = 8;

impl Planner {
    /// The braking to commit to for `target` (mm/s) within `budget` and those of all it
    /// crosses, where `clear` accepts it (given where it ends, mm): the one to `target` when
    /// its arrival, with zero acceleration, is safe, else the one to the highest speed below
    /// `target` that ends there, is accepted and arrives safe (bisection; where it finds none,
    /// as when its low speeds end only past the window, a scan down from `target`). A braking never
    /// passes a ceiling below the speed it ends at (a junction's stop on the way is not
    /// braked through to land beyond it). `None` when the braking to `target` does not end
    /// there or is not accepted, or no speed arrives safe.
    pub(super) fn safe_braking(
        &self,
        target: f64,
        budget: Budget,
        h: f64,
        clear: impl Fn(&Brake, f64) -> bool,
    ) -> Option<Landing> {
        let braking = |speed: f64| {
            let brake = self.braking_within(speed, budget);
            let at = self.s + brake.distance(self.v, self.a);
            let passes_no_lower = self.lowest_ceiling_until(self.cur_iv + 1, at) >= speed;
            (brake.ends_at(self.v, self.a, speed)
                && passes_no_lower
                && self.keeps_geometric_ceilings(&brake, at)
                && clear(&brake, at))
            .then_some(Landing {
                brake,
                at,
                speed,
                stop: false,
            })
        };
        let first = braking(target)?;
        if self.arrival_at_is_safe(first.at, target, h) {
            return Some(first);
        }
        let arrival =
            |speed: f64| braking(speed).filter(|found| self.arrival_at_is_safe(found.at, speed, h));
        let mut best = None;
        let mut keep = |speed: f64| match arrival(speed) {
            Some(found) => {
                best = Some(found);
                true
            }
            None => false,
        };
        let (highest_safe, _) = bisect(0.0, target, Until::Steps(SAFE_TARGET_STEPS), &mut keep);
        if highest_safe == 0.0 {
            // Too low a speed is reached only past the end of the window: the speeds that
            // arrive safe may lie between, where the bisection did not look.
            let mut above = target;
            for k in 1..SCAN_STEPS {
                let speed = target * (1.0 - k as f64 / SCAN_STEPS as f64);
                if keep(speed) {
                    bisect(speed, above, Until::Steps(SCAN_REFINE_STEPS), &mut keep);
                    break;
                }
                above = speed;
            }
        }
        best
    }

    /// The shortest braking from the current state to `target` (mm/s) within `budget` and
    /// those of every interval it crosses (the smallest of the window where that does not
    /// settle), for a braking that is followed to its end.
    pub(super) fn braking_within(&self, target: f64, budget: Budget) -> Brake {
        let (v, a) = (self.v, self.a);
        self.settled_braking(
            budget,
            |end| self.budgets_until(end),
            |ra, rj| shortest_within(v, a, target, ra, rj),
        )
    }

    /// The braking `make(acceleration mm/s², jerk mm/s³)` builds from the current state within
    /// the smallest budgets of what it crosses: from `start`, lowered to `crossed(end)` (the
    /// budgets of the path up to where the braking ends, mm) until they hold, for at most
    /// [`SETTLE_ROUNDS`] rounds, else with the window's smallest budgets too.
    pub(super) fn settled_braking(
        &self,
        start: Budget,
        crossed: impl Fn(f64) -> Budget,
        make: impl Fn(f64, f64) -> Brake,
    ) -> Brake {
        let (mut ra, mut rj) = (start.accel, start.jerk);
        for _ in 0..SETTLE_ROUNDS {
            let b = make(ra, rj);
            let c = crossed(self.s + b.distance(self.v, self.a));
            if c.accel >= ra && c.jerk >= rj {
                return b;
            }
            (ra, rj) = (ra.min(c.accel), rj.min(c.jerk));
        }
        let (wa, wj) = self.win.min_budget();
        make(ra.min(wa), rj.min(wj))
    }
}
