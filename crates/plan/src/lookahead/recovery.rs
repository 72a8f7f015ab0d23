//! The step when no jerk is safe (the override was cut, the window changed under a running
//! plan, or the discrete steps fell off a braking boundary by a hair): brake towards the
//! current ceiling at the limits, or follow the braking to the binding constraint's speed,
//! never reversing. Where even the shortest braking to rest at the budgets up to a stop (or
//! the end of the path) would pass it, brake as hard as each interval allows: the intervals
//! beyond the tightest one may allow more.

use super::Planner;
use super::bisect::{Until, bisect};
use super::state::{Budget, Landing};
use crate::brake::{brake_distance, shortest};

/// Halvings of the step that stops where the speed would reach zero.
const NO_REVERSAL_STEPS: usize = 60;

/// A braking constraint ahead that no safe jerk meets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Ahead {
    /// Its target speed, mm/s.
    pub(super) speed: f64,
    /// The braking budgets up to it.
    pub(super) budget: Budget,
    /// Where it stops the motion (path position, mm), if it is a stop that stays (an exact
    /// stop or the end of the program, not the end of the window).
    pub(super) stop_at: Option<f64>,
}

impl Planner {
    /// Brakes towards the current ceiling at the limits, or, below it with a braking
    /// constraint `ahead`, follows the shortest braking to that speed, never reversing.
    pub(super) fn recover(&mut self, h: f64, ahead: Option<Ahead>) {
        let c = self.win.ceiling(self.cur_iv);
        // Taking a positive acceleration out, the budgets of every interval the step can reach
        // (a period at the speed and the acceleration it has): at the current interval's jerk
        // it may run on into a curve that leaves less. Braking keeps the current interval's,
        // which its braking was planned with.
        let reach = if self.a > 0.0 {
            self.s + h * (self.v.max(0.0) + 0.5 * h * self.a) + 1e-9
        } else {
            self.s
        };
        let Budget {
            accel: amax,
            jerk: jmax,
        } = self.budgets_until(reach);
        if self.a.abs() <= jmax * h * 1e-9 {
            self.a = 0.0;
        }
        let overspeed = self.v > c * (1.0 + 1e-6);
        let braking = overspeed && brake_distance(self.v, self.a, c, amax, jmax) > 0.0;
        let cut = braking && self.v > c * (1.0 + 1e-3);
        let budget = Budget {
            accel: amax,
            jerk: jmax,
        };
        if cut {
            // Well above the ceiling (an override cut): commit to the shortest braking to it
            // (or below it, see `safe_cut_braking`), followed exactly.
            if let Some(committed) = self.safe_cut_braking(c, budget, h) {
                self.continue_landing(committed, h);
                return;
            }
        }
        if self.defer_cut() {
            self.greedy_step();
            return;
        }
        if let Some(committed) = cut.then(|| self.cut_braking_within(c, budget)).flatten() {
            self.continue_landing(committed, h);
            return;
        }
        if let (false, Some(ahead)) = (braking, ahead) {
            // Missed by a hair: the shortest braking to the constraint's speed overshoots its
            // position by as little as possible and ends with zero acceleration, where giving
            // up the deceleration would overshoot by far more. Where arriving at that speed
            // would leave no safe step (the first interval of a corner blend, whose next
            // ceilings fall faster than a braking can follow), the braking goes on to the
            // highest lower speed whose arrival is safe, within the budgets of all it crosses.
            // (A stop keeps its braking: it must not be passed.)
            let target = ahead.speed;
            let budget = Budget {
                accel: ahead.budget.accel.min(amax),
                jerk: ahead.budget.jerk.min(jmax),
            };
            if brake_distance(self.v, self.a, target, budget.accel, budget.jerk) > 0.0 {
                let safe = (target > 0.0)
                    .then(|| self.safe_braking(target, budget, h, |_, _| true))
                    .flatten();
                let committed = match safe {
                    Some(found) => found,
                    None => {
                        // No speed arrives safe: come to rest as soon as the budgets allow,
                        // within the acceleration budgets of all it crosses up to the stop
                        // where such a braking exists.
                        let (v, a) = (self.v, self.a);
                        let stop = ahead.stop_at.unwrap_or(f64::INFINITY).min(self.path_end);
                        let within = self.settled_braking(
                            budget,
                            |end| Budget {
                                accel: self.budgets_while(|s0| s0 <= end && s0 < stop).accel,
                                jerk: budget.jerk,
                            },
                            |ra, rj| shortest(v, a, 0.0, ra, rj),
                        );
                        let brake = if within.ends_at(v, a, 0.0) {
                            within
                        } else {
                            shortest(v, a, 0.0, budget.accel, budget.jerk)
                        };
                        let at = self.s + brake.distance(v, a);
                        if at > stop + 1e-9 {
                            // That passes the stop or the end of the path: brake as hard as
                            // each interval allows instead.
                            self.emergency_step(h);
                            return;
                        }
                        Landing {
                            brake,
                            at,
                            speed: 0.0,
                            stop: false,
                        }
                    }
                };
                let stop = committed.speed == 0.0;
                self.continue_landing(Landing { stop, ..committed }, h);
                return;
            }
        }
        let (j, dur) = if braking {
            let b = shortest(self.v, self.a, c, amax, jmax);
            let first = b
                .phases
                .iter()
                .find(|p| p.0 > 0.0)
                .copied()
                .unwrap_or((h, 0.0));
            (first.1, first.0.clamp(h / 64.0, h))
        } else if self.a != 0.0 {
            // Take the acceleration out, as fast as the jerk limit allows.
            let j = -self.a.signum() * jmax;
            (j, (self.a.abs() / jmax).clamp(h / 64.0, h))
        } else {
            (-jmax, h)
        };
        self.run_without_reversal(j, dur);
    }

    /// Runs jerk `j` for `dur` seconds, stopping where the speed would reach zero (and
    /// closing the motion at rest there).
    fn run_without_reversal(&mut self, j: f64, dur: f64) {
        let (v, a) = (self.v, self.a);
        let speed = |t: f64| v + t * (a + t * j / 2.0);
        let dur = if speed(dur) < 0.0 {
            // Where the speed is NaN the step counts as not reversing, as the test above does.
            let forward = |t: f64| {
                let v = speed(t);
                v >= 0.0 || v.is_nan()
            };
            bisect(0.0, dur, Until::Steps(NO_REVERSAL_STEPS), forward).0
        } else {
            dur
        };
        if dur > 0.0 {
            self.advance(j, dur, false);
        }
        if self.v <= 1e-9 && self.a <= 0.0 {
            self.close_at_rest();
        }
    }

    /// Brakes as hard as the limits of the intervals the step reaches allow, never
    /// reversing: where no braking at the budgets up to a stop fits, the budgets beyond the
    /// tightest interval may still stop the motion before it.
    fn emergency_step(&mut self, h: f64) {
        let j = self.jerk_range(h).lo;
        self.run_without_reversal(j, h);
    }
}
