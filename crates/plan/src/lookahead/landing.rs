//! Exact landings: on the boundary of a braking constraint the steps follow the braking that
//! meets it exactly (its phase switches at their exact times) instead of hunting around it one
//! period at a time; a flat ceiling is approached exactly from below; a stop that leaves no
//! room for a recovery is landed on; a stop a hair ahead of rest is reached in one move.

use super::safety::Verdict;
use super::state::{Budget, Landing, State};
use super::{Planner, REL_EPS};
use crate::brake::{brake_distance, landing, shortest};

/// From rest, a stop at most this far ahead (mm) is reached by one closed-form rest-to-rest
/// move at the jerk limit ([`Planner::short_move`]): the period-by-period steps keep a margin
/// of 1e-9 mm before a stop, so they cannot start a move shorter than that.
const SHORT_MOVE_MM: f64 = 1e-6;

impl Planner {
    /// On the boundary of the `binding` constraint (from interval `i0`): follows the braking
    /// that meets it exactly, else the approach that settles on it from below, for one
    /// period. False when there is neither.
    pub(super) fn follow_boundary(
        &mut self,
        i0: usize,
        binding: Verdict,
        h: f64,
        floor: Budget,
    ) -> bool {
        self.follow_landing(i0, binding, h, floor) || self.follow_approach(i0, binding, h, floor)
    }

    /// On the boundary of a braking constraint, follows the braking that meets it exactly
    /// (with its phase switches at their exact times) for one period, or to its end when it
    /// ends within the period. False when there is nothing to follow.
    fn follow_landing(&mut self, i0: usize, binding: Verdict, h: f64, floor: Budget) -> bool {
        let (at, target, budget, stop) = match binding {
            Verdict::Stop {
                at,
                window: false,
                budget,
            } => (at, 0.0, budget, true),
            // Arriving at q's ceiling with zero acceleration must leave everything after q
            // reachable: q dominates its next lower interval, or the arrival state is safe.
            Verdict::Ceiling { q, budget }
                if budget.is_finite()
                    && (self.win.dominates_next(q) || self.arrival_is_safe(q, h, floor)) =>
            {
                (self.win.get(q).s0, self.win.ceiling(q), budget, false)
            }
            _ => return false,
        };
        if !budget.is_finite() {
            return false;
        }
        let peak = if self.a > 0.0 {
            self.v + self.a * self.a / (2.0 * budget.jerk)
        } else {
            self.v
        };
        if self.lowest_ceiling_until(i0, at) < peak * (1.0 - REL_EPS) {
            return false;
        }
        let Some(brake) = landing(
            self.v,
            self.a,
            target,
            at - self.s,
            budget.accel,
            budget.jerk,
        ) else {
            return false;
        };
        self.continue_landing(
            Landing {
                brake,
                at,
                speed: target,
                stop,
            },
            h,
        );
        true
    }

    /// Accelerating into a ceiling from below: follows the fastest profile that reaches it
    /// exactly with zero acceleration (ramp up, hold, ramp down at the limits), so the speed
    /// settles on the ceiling instead of hunting around it one period at a time. False when
    /// the binding constraint is not such a ceiling, or the approach would cross a lower
    /// ceiling or arrive where holding the speed is not safe.
    fn follow_approach(&mut self, i0: usize, binding: Verdict, h: f64, floor: Budget) -> bool {
        let Verdict::Ceiling { q, .. } = binding else {
            return false;
        };
        let c = self.win.ceiling(q);
        if !(self.v < c && self.a >= 0.0) {
            return false;
        }
        let iv = self.win.get(i0);
        let (mut amax, mut jmax) = (iv.accel_mm_s2, iv.jerk_mm_s3);
        for _ in 0..2 {
            if self.v + self.a * self.a / (2.0 * jmax) >= c {
                return false;
            }
            // The approach is a braking from −v to −c mirrored.
            let mut b = shortest(-self.v, -self.a, -c, amax, jmax);
            for phase in b.phases.iter_mut() {
                phase.1 = -phase.1;
            }
            let at = self.s + b.distance(self.v, self.a);
            let (mut a_in, mut j_in, mut lowest) = (amax, jmax, f64::INFINITY);
            let mut i = i0;
            while i < self.win.end() && self.win.get(i).s0 <= at {
                let x = self.win.get(i);
                a_in = a_in.min(x.accel_mm_s2);
                j_in = j_in.min(x.jerk_mm_s3);
                lowest = lowest.min(self.win.ceiling(i));
                i += 1;
            }
            // Only a ceiling met by the end of the approach: reaching a later one early and
            // cruising to it would be slower than the braking boundary the greedy rides.
            if lowest < c * (1.0 - REL_EPS) || at >= self.path_end || self.win.get(q).s0 > at {
                return false;
            }
            if a_in < amax || j_in < jmax {
                (amax, jmax) = (a_in, j_in);
                continue;
            }
            // Where the ceiling keeps rising (out of a curve), settling on it would waste the
            // acceleration the greedy steps keep: only flat ceilings are approached.
            let here = self.locate(at, i0);
            let arrival = State {
                s: at,
                v: c,
                a: 0.0,
            };
            if here >= self.win.end()
                || self.win.ceiling(here) > c * (1.0 + REL_EPS)
                || self.check_from(arrival, here, 0.0, h, floor) != Verdict::Safe
            {
                return false;
            }
            self.continue_landing(
                Landing {
                    brake: b,
                    at,
                    speed: c,
                    stop: false,
                },
                h,
            );
            return true;
        }
        false
    }

    /// At rest with a stop (a stop junction, or the end of a finished program or before a
    /// stop) at most [`SHORT_MOVE_MM`] ahead: moves there at once with the time-optimal
    /// rest-to-rest profile under the jerk limit (jerk `+J, −J, −J, +J` for `τ` each, covering
    /// `2Jτ³`), landing on the stop exactly. False when there is no such stop, or the profile
    /// would break a ceiling or an acceleration limit on the way (then the steps take it).
    pub(super) fn short_move(&mut self) -> bool {
        let reach = self.s + SHORT_MOVE_MM;
        let mut at = None;
        let (mut amin, mut jmin, mut cmin) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        let mut i = self.cur_iv;
        while i < self.win.end() && self.win.get(i).s0 <= reach {
            let iv = self.win.get(i);
            if iv.s0 > self.s && iv.is_stop() {
                at = Some(iv.s0);
                break;
            }
            amin = amin.min(iv.accel_mm_s2);
            jmin = jmin.min(iv.jerk_mm_s3);
            cmin = cmin.min(self.win.ceiling(i));
            i += 1;
        }
        let stop_at_end = self.finished || self.stop_at_end;
        let at = match at {
            Some(at) => at,
            None if stop_at_end && self.path_end <= reach => self.path_end,
            None => return false,
        };
        let d = at - self.s;
        if !(d > 0.0 && jmin.is_finite() && jmin > 0.0) {
            return false;
        }
        let tau = libm::cbrt(d / (2.0 * jmin));
        if jmin * tau > amin || jmin * tau * tau > cmin {
            return false;
        }
        self.stats.steps += 1;
        self.stats.binding.stop_s += 4.0 * tau;
        for (j, dur) in [(jmin, tau), (-jmin, 2.0 * tau), (jmin, tau)] {
            self.advance(j, dur, true);
        }
        self.s = at;
        self.close_at_rest();
        self.stats.stops += 1;
        true
    }

    /// No jerk is safe and the next stop ahead (a stop junction, or the end of a finished
    /// program or before a stop) leaves no room for a recovery to the current ceiling first
    /// (the braking to the ceiling and from there to rest needs more than the distance left,
    /// as after an override cut during the braking for the stop, or when the braking to the
    /// stop ends within the period): follows the braking that lands on the stop exactly. The
    /// stop is a position the path must not pass; the ceiling is met on the way down. False
    /// when there is no such stop, the landing is not feasible, or it would pass a geometric
    /// ceiling faster than it allows (then [`Planner::recover`] takes the step).
    pub(super) fn land_on_stop(&mut self, i0: usize, h: f64) -> bool {
        let (v, a) = (self.v, self.a);
        let c = self.win.ceiling(i0).min(v);
        // Distance of the braking to the ceiling and from there to rest, within budgets.
        let via_ceiling = |ra: f64, rj: f64| {
            brake_distance(v, a, c, ra, rj) + brake_distance(c, 0.0, 0.0, ra, rj)
        };
        let (mut ra, mut rj, mut geometric) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        let mut at = None;
        let mut i = i0;
        while i < self.win.end() {
            let iv = self.win.get(i);
            if iv.s0 > self.s && iv.is_stop() {
                at = Some(iv.s0);
                break;
            }
            // A stop beyond the braking to the ceiling and on to rest leaves that room.
            if ra.is_finite()
                && rj.is_finite()
                && iv.s0 - self.s > via_ceiling(ra, rj) + c * h + 1e-9
            {
                return false;
            }
            ra = ra.min(iv.accel_mm_s2);
            rj = rj.min(iv.jerk_mm_s3);
            geometric = geometric.min(iv.geometric_mm_s);
            i += 1;
        }
        let at = match at {
            Some(at) => at,
            None if self.finished || self.stop_at_end => self.path_end,
            None => return false,
        };
        if !(ra.is_finite() && rj.is_finite()) {
            return false;
        }
        let d = at - self.s;
        if via_ceiling(ra, rj) <= d - (c * h + 1e-9) {
            return false;
        }
        let peak = if a > 0.0 { v + a * a / (2.0 * rj) } else { v };
        if geometric < peak * (1.0 - REL_EPS) {
            return false;
        }
        let Some(brake) = landing(v, a, 0.0, d, ra, rj) else {
            return false;
        };
        self.continue_landing(
            Landing {
                brake,
                at,
                speed: 0.0,
                stop: true,
            },
            h,
        );
        true
    }

    /// Follows an active braking for one period (to its end when it ends within it).
    pub(super) fn continue_landing(&mut self, active: Landing, h: f64) {
        let mut active = active;
        if active.brake.duration() <= h {
            self.run_brake(&active);
            if active.stop {
                self.stats.stops += 1;
            }
            return;
        }
        let mut left = h;
        for phase in active.brake.phases.iter_mut() {
            let run = phase.0.min(left);
            if run > 0.0 {
                self.advance(phase.1, run, false);
                left -= run;
                phase.0 -= run;
            }
        }
        self.landing = Some(active);
    }

    /// Runs a landing's braking to its end, and sets the end state exactly to its path
    /// position and speed (at rest on a stop) when the braking does end there (up to
    /// rounding: 1e-9 mm, 1e-6 relative speed). A braking that does not (a recovery can
    /// build one from a state whose deceleration overshoots its target while being ramped
    /// out) leaves the state where its pieces end, at rest if the speed is down to 1e-9 mm/s:
    /// snapping it would jump the speed (and the position, past the end of the path).
    fn run_brake(&mut self, l: &Landing) {
        for &(tau, j) in &l.brake.phases {
            if tau > 0.0 {
                self.advance(j, tau, true);
            }
        }
        let exact =
            (self.s - l.at).abs() <= 1e-9 && (self.v - l.speed).abs() <= 1e-6 * l.speed.max(1.0);
        if !exact {
            if self.v <= 1e-9 {
                self.close_at_rest();
            } else {
                self.flush_open();
            }
            return;
        }
        self.a = 0.0;
        self.s = l.at;
        if l.stop {
            self.close_at_rest();
        } else {
            self.v = l.speed;
            // The next piece starts from the exact state.
            self.flush_open();
        }
    }
}
