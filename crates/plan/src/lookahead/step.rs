//! One planning step: rest and dwells, the feed hold, the end of the window, and otherwise
//! the greedy choice of the next period's jerk (the highest safe one, a cruise of several
//! periods at the ceiling, a landing, or a recovery).

use super::recovery::Ahead;
use super::safety::Verdict;
use super::state::{Budget, State};
use super::{MAX_PIECE_S, Planner, REL_EPS};

/// Speed (mm/s) and acceleration (mm/s²) at or below which a state outside a landing is at
/// rest: a step from rest at any jerk limit reaches far more (the built-in machine: 8e-4 mm/s).
const CREEP_MM_S: f64 = 1e-9;
/// See [`CREEP_MM_S`].
const CREEP_MM_S2: f64 = 1e-6;
/// A speed (mm/s) and an acceleration (mm/s²) this small are set to zero where the motion
/// must be at rest (past the end of the window): the step they leave in the trace is far
/// below a period's worth of jerk.
const HAIRLINE_MM_S: f64 = 1e-6;
/// See [`HAIRLINE_MM_S`].
const HAIRLINE_MM_S2: f64 = 1e-3;

/// The jerks (mm/s³) a step may take, lowest first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct JerkRange {
    /// Lowest (the hardest braking), mm/s³.
    pub(super) lo: f64,
    /// Highest, mm/s³.
    pub(super) hi: f64,
}

impl Planner {
    /// One step; false when nothing can be planned now. A cut that no step could follow was
    /// deferred within the step, and the braking a resume gave up was taken up if it had to
    /// be: after a step, both are done with.
    pub(super) fn step(&mut self) -> bool {
        let stepped = self.step_once();
        if stepped {
            self.fresh_cut = None;
            self.resumed_brake = None;
        }
        stepped
    }

    fn step_once(&mut self) -> bool {
        // No landing, or a landing to rest.
        let settles = self.landing.is_none_or(|l| l.speed == 0.0);
        if settles
            && (self.v != 0.0 || self.a != 0.0)
            && self.v.abs() <= CREEP_MM_S
            && self.a.abs() <= CREEP_MM_S2
        {
            // A braking that ends within creep of rest (or a landing to rest from creep, whose
            // gentlest profile would hold that state for days) is at rest: left moving, the
            // steps would keep that acceleration and creep on without end. A stop within a
            // rounding error is reached there; one further on, by a move from rest.
            if let Some(l) = self.landing.take()
                && (l.at - self.s).abs() <= 1e-9
            {
                self.s = l.at;
            }
            self.hold_brake = None;
            self.close_at_rest();
        }
        if self.hold {
            if self.v > 0.0 || self.a != 0.0 {
                self.brake_to_rest();
                return true;
            }
            if self.aborted {
                self.dwells.clear();
                self.path_end = self.s;
            }
            return false;
        }
        if self.v == 0.0 && self.a == 0.0 {
            let dwell = self.dwells.front().filter(|d| d.at <= self.s + 1e-9);
            let dwell = dwell.copied();
            let waiting = self.waiting.is_some();
            if !waiting && dwell.is_none() && self.s >= self.path_end {
                return false;
            }
            // A dwell after a standstill starts no earlier than the motion would.
            if self.t < self.earliest_start {
                self.flush_open();
                self.t = self.earliest_start;
            }
            if waiting {
                self.wait_step();
                return true;
            }
            if let Some(d) = dwell {
                self.dwells.pop_front();
                match d.wait {
                    Some(wait) => self.begin_wait(wait),
                    None => {
                        self.rest_for(d.seconds);
                        self.stats.binding.dwell_s += d.seconds;
                        self.dwells_done += 1;
                    }
                }
                return true;
            }
        }
        self.cur_iv = self.locate(self.s, self.cur_iv);
        if self.cur_iv >= self.win.end() {
            let moving = self.v != 0.0 || self.a != 0.0;
            if self.win.end() == self.win.base() || !(moving || self.landing.is_some()) {
                return false;
            }
            self.cur_iv = self.win.end() - 1;
            if self.landing.is_none() {
                // At the end of the window and still moving: a control dropped the landing
                // on it after the position had reached it by a rounding error (or a braking
                // overran it). Come to rest there.
                self.settle_past_end();
                self.release();
                return true;
            }
            // A landing on the end passes it by a rounding error before its last phase has
            // run: follow it to its end, where it is snapped onto the end at rest.
        }
        if self.v == 0.0 && self.a == 0.0 && self.short_move(self.m.period_s) {
            self.release();
            return true;
        }
        self.retry_deferred_cut(self.m.period_s);
        self.greedy_step();
        self.release();
        true
    }

    /// The step of the motion along the window: follows the landing being followed, else
    /// takes the highest safe jerk (following the braking or approach it rides, or cruising
    /// several periods where holding the ceiling is safe), else lands on a stop, else
    /// recovers.
    pub(super) fn greedy_step(&mut self) {
        let h = self.m.period_s;
        if let Some(active) = self.landing.take() {
            self.stats.steps += 1;
            let t0 = self.t;
            self.continue_landing(active, h);
            self.count(self.landing_binding, self.t - t0);
            return;
        }
        let i0 = self.cur_iv;
        let JerkRange { lo: j_lo, hi: j_hi } = self.jerk_range(h);
        self.stats.steps += 1;
        let floor = Budget::from(self.win.min_budget());
        let top = self.check(j_hi, h, floor);
        let cruising = self.a == 0.0 && self.v >= self.win.ceiling(i0) * (1.0 - 1e-12);
        let mut cruise = false;
        let (j, binding) = if top == Verdict::Safe {
            (j_hi, Verdict::Safe)
        } else if cruising && j_lo <= 0.0 && self.check(0.0, h, floor) == Verdict::Safe {
            // At the ceiling with nothing ahead binding: hold the speed.
            cruise = true;
            (0.0, top)
        } else if let Some(found) = self.highest_safe(j_lo, j_hi, top, h, floor) {
            (found.jerk, found.binding)
        } else if let Some(resumed) = self.resumed_brake.take() {
            // Resumed during the hold's braking where no step is safe: the braking goes on.
            let t0 = self.t;
            self.continue_landing(resumed, h);
            self.count_first_period(self.bound_by(top), self.t - t0);
            return;
        } else if self.land_on_stop(i0, h) {
            self.count_first_period(self.bound_by(top), h);
            return;
        } else {
            self.stats.record_recovery(self.t);
            let ahead = match top {
                Verdict::Ceiling { q, budget } => Some(Ahead {
                    speed: self.win.ceiling(q),
                    budget,
                    stop_at: None,
                }),
                Verdict::Stop { budget, at, window } => Some(Ahead {
                    speed: 0.0,
                    budget,
                    // Under an override of 0 every feed interval stops the motion.
                    stop_at: (!window && self.win.factor() > 0.0).then_some(at),
                }),
                _ => None,
            };
            // Resolved before the step: the interval `top` names may be released by it.
            let bound = self.bound_by(top);
            let t0 = self.t;
            self.recover(h, ahead);
            self.count_first_period(bound, self.t - t0);
            return;
        };
        if j < j_hi && self.follow_boundary(i0, binding, h, floor) {
            self.count_first_period(self.bound_by(binding), h);
            return;
        }
        let periods = if cruise {
            self.cruise_periods(h, floor)
        } else {
            1
        };
        self.stats.steps += periods - 1;
        let span = h * periods as f64;
        self.account(binding, span);
        self.advance(j, span, false);
    }

    /// Periods (at least 1, at most one piece's worth) for which holding the current speed
    /// stays safe and nothing better is possible, given that one period is: each period
    /// starts on intervals whose ceiling is the speed held, and the state after the last one
    /// is checked with every interval crossed on the way (a cruise that ends safe is safe
    /// throughout: the same ceilings at the same speed, no acceleration to take out).
    fn cruise_periods(&self, h: f64, floor: Budget) -> u64 {
        let most = (MAX_PIECE_S / h) as u64;
        // Every period must start where the ceiling is still the one held: a higher one lets
        // a step accelerate again.
        let reach = self.s + most as f64 * h * self.v;
        let mut i = self.cur_iv;
        while i < self.win.end()
            && self.win.get(i).s0 < reach
            && self.win.ceiling(i) <= self.v * (1.0 + REL_EPS)
        {
            i += 1;
        }
        let flat_end = if i < self.win.end() {
            self.win.get(i).s0.min(reach)
        } else {
            reach
        };
        let mut n = 1;
        while 2 * n <= most {
            let before_last = State {
                s: self.s + (2 * n - 1) as f64 * h * self.v,
                v: self.v,
                a: 0.0,
            };
            if before_last.s >= flat_end
                || before_last.s >= self.path_end
                || self.check_from(before_last, self.cur_iv, 0.0, h, floor) != Verdict::Safe
            {
                break;
            }
            n *= 2;
        }
        n
    }

    /// The jerks a step of `h` seconds from the current state may take: within the jerk
    /// limits of the intervals it reaches, ending within their acceleration limits.
    pub(super) fn jerk_range(&self, h: f64) -> JerkRange {
        let limits = self.step_limits(h);
        let hi = limits.jerk.min((limits.accel - self.a) / h);
        let lo = (-limits.jerk).max((-limits.accel - self.a) / h).min(hi);
        JerkRange { lo, hi }
    }

    /// Tangential acceleration and jerk limits for a step of `h` seconds from the current
    /// state.
    pub(super) fn step_limits(&self, h: f64) -> Budget {
        let now = State {
            s: self.s,
            v: self.v,
            a: self.a,
        };
        self.step_limits_from(now, self.cur_iv, h)
    }

    /// Tangential acceleration and jerk limits for a step of `h` seconds from `from` (in
    /// interval `i`): the smallest of every interval it can reach.
    pub(super) fn step_limits_from(&self, from: State, i: usize, h: f64) -> Budget {
        let reach = from.s + h * (from.v + h * (from.a.abs() + h * 1e7));
        let mut i = i;
        let mut a = f64::INFINITY;
        let mut j = f64::INFINITY;
        while i < self.win.end() {
            let iv = self.win.get(i);
            a = a.min(iv.accel_mm_s2);
            j = j.min(iv.jerk_mm_s3);
            if iv.s1 > reach {
                break;
            }
            i += 1;
        }
        Budget { accel: a, jerk: j }
    }

    /// Motion left at or past the end of the window without a landing to follow: a hairline
    /// (at most [`HAIRLINE_MM_S`] and [`HAIRLINE_MM_S2`]) ends at rest where it is; anything
    /// more brakes to rest as fast as the limits allow (as a hold does).
    fn settle_past_end(&mut self) {
        self.stats.steps += 1;
        if self.v.abs() <= HAIRLINE_MM_S && self.a.abs() <= HAIRLINE_MM_S2 {
            self.close_at_rest();
        } else {
            self.brake_to_rest();
        }
    }
}
