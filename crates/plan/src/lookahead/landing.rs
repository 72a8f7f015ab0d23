//! Exact landings: on the boundary of a braking constraint the steps follow the braking that
//! meets it exactly (its phase switches at their exact times) instead of hunting around it one
//! period at a time; a flat ceiling is approached exactly from below; a stop that leaves no
//! room for a recovery is landed on; a stop a hair ahead of rest is reached in one move.

use super::safety::Verdict;
use super::state::{Budget, Landing, State};
use super::{Planner, REL_EPS};
use crate::brake::{brake_distance, landing, shortest, speed_up};
use crate::scurve::{Kinematics, rest_to_rest};

/// From rest, a stop at most this far ahead (mm) is reached by one closed-form rest-to-rest
/// move at the jerk limit ([`Planner::short_move`]): the period-by-period steps keep a margin
/// of 1e-9 mm before a stop, so they cannot start a move shorter than that.
const SHORT_MOVE_MM: f64 = 1e-6;

/// A stop ahead of a state at rest: where it is (mm along the window) and the limits along
/// the way.
struct StopAhead {
    at: f64,
    limits: Kinematics,
}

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
            // reachable (q dominating its next lower interval is not enough: a stop after
            // that one may not be).
            Verdict::Ceiling { q, budget }
                if budget.is_finite() && self.arrival_is_safe(q, h, floor) =>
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
        if self.a == 0.0 && self.v > target {
            // Cruising into it: hold the speed up to where the shortest braking starts, then
            // brake; a gentler braking from here would take longer.
            let brake = shortest(self.v, 0.0, target, budget.accel, budget.jerk);
            let cruise_s = (at - self.s - brake.distance(self.v, 0.0)) / self.v;
            if cruise_s > 0.0 && cruise_s <= h * (1.0 + 1e-9) {
                self.advance(0.0, cruise_s, false);
                let l = Landing {
                    brake,
                    at,
                    speed: target,
                    stop,
                };
                self.continue_landing(l, (h - cruise_s).max(0.0));
                return true;
            }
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
            let b = speed_up(self.v, self.a, c, amax, jmax);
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

    /// At rest on a stop point with the next stop ahead (a stop junction, or the end of a
    /// finished program or before a stop) and every interval up to it allowing the same speed,
    /// acceleration and jerk (a line between exact stops): speeds up exactly as the
    /// time-optimal rest-to-rest profile within those limits does ([`rest_to_rest`]), to its
    /// peak speed, followed as a landing period by period; the steps then cruise and land on the stop as on any other. The
    /// period-by-period steps alone would reach the stop periods later. A stop at most
    /// [`SHORT_MOVE_MM`] ahead is reached at once (the steps keep a margin of 1e-9 mm before
    /// a stop, so they cannot start a move shorter than that). False when there is no such
    /// stop (then the steps take the move).
    pub(super) fn short_move(&mut self, h: f64) -> bool {
        let Some(ahead) = self.uniform_stop_ahead() else {
            return false;
        };
        let d = ahead.at - self.s;
        let profile = rest_to_rest(d, &ahead.limits);
        if d > SHORT_MOVE_MM {
            if !self.on_a_stop() {
                // At rest inside a segment (a hold, an override of zero): the steps go on.
                return false;
            }
            // The approach to the profile's peak speed.
            let peak = profile.phases().iter().zip(profile.phase_starts());
            let peak = peak.map(|(p, &t)| profile.state_at(t + p.duration).v);
            let vp = peak.fold(0.0, f64::max).min(ahead.limits.v_max);
            let up = speed_up(0.0, 0.0, vp, ahead.limits.a_max, ahead.limits.j_max);
            let at = self.s + up.distance(0.0, 0.0);
            if !(vp > 0.0 && at < ahead.at) {
                return false;
            }
            // Arriving there must be safe by the steps' own check, as for any approach, but
            // for the braking onto the stop itself, which starts there when the profile has
            // no cruise.
            let arrival = State {
                s: at,
                v: vp,
                a: 0.0,
            };
            let here = self.locate(at, self.cur_iv);
            let floor = Budget::from(self.win.min_budget());
            if here >= self.win.end() {
                return false;
            }
            match self.check_from(arrival, here, 0.0, h, floor) {
                Verdict::Safe => {}
                Verdict::Stop { at: stop, .. } if (stop - ahead.at).abs() <= 1e-9 => {}
                _ => return false,
            }
            self.stats.steps += 1;
            self.continue_landing(
                Landing {
                    brake: up,
                    at,
                    speed: vp,
                    stop: false,
                },
                h,
            );
            return true;
        }
        self.stats.steps += 1;
        self.stats.binding.stop_s += profile.duration();
        for phase in profile.phases() {
            self.advance(phase.jerk, phase.duration, true);
        }
        self.s = ahead.at;
        self.close_at_rest();
        self.stats.stops += 1;
        true
    }

    /// Whether the motion stands on a stop point of the path (its start, an exact stop or an
    /// unblended corner).
    fn on_a_stop(&self) -> bool {
        let before = self.cur_iv.checked_sub(1).filter(|&i| i >= self.win.base());
        let stop_behind = before.is_some_and(|i| {
            let iv = self.win.get(i);
            iv.is_stop() && iv.s0 == self.s
        });
        stop_behind || self.s == 0.0
    }

    /// The next stop ahead of a state at rest and the limits up to it, when every interval up
    /// to it allows the same speed, acceleration and jerk or the stop is at most
    /// [`SHORT_MOVE_MM`] ahead (then the lowest of them); `None` otherwise.
    fn uniform_stop_ahead(&self) -> Option<StopAhead> {
        let first = self.win.get(self.cur_iv);
        let (a0, j0) = (first.accel_mm_s2, first.jerk_mm_s3);
        let c0 = self.win.ceiling(self.cur_iv);
        let same = |x: f64, y: f64| (x - y).abs() <= 1e-12 * y.abs();
        let mut uniform = true;
        let mut at = None;
        let (mut amin, mut jmin, mut cmin) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        let mut i = self.cur_iv;
        while i < self.win.end() {
            let iv = self.win.get(i);
            if iv.s0 > self.s && iv.is_stop() {
                at = Some(iv.s0);
                break;
            }
            uniform &= same(iv.accel_mm_s2, a0) && same(iv.jerk_mm_s3, j0);
            uniform &= same(self.win.ceiling(i), c0);
            if !uniform && iv.s0 > self.s + SHORT_MOVE_MM {
                return None;
            }
            amin = amin.min(iv.accel_mm_s2);
            jmin = jmin.min(iv.jerk_mm_s3);
            cmin = cmin.min(self.win.ceiling(i));
            i += 1;
        }
        let stop_at_end = self.finished || self.stop_at_end;
        let at = match at {
            Some(at) => at,
            None if stop_at_end => self.path_end,
            None => return None,
        };
        let d = at - self.s;
        let usable = |x: f64| x.is_finite() && x > 0.0;
        let fits = uniform || d <= SHORT_MOVE_MM;
        (fits && d > 0.0 && usable(amin) && usable(jmin) && usable(cmin)).then_some(StopAhead {
            at,
            limits: Kinematics {
                v_max: cmin,
                a_max: amin,
                j_max: jmin,
            },
        })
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

    /// Runs a landing's braking to its end, and sets the end state exactly to its speed with
    /// zero acceleration (and to its position, at rest, on a stop) when the braking does end
    /// there (up to rounding: 1e-9 mm, 1e-6 relative speed). A braking that does not (a
    /// recovery can build one from a state whose deceleration overshoots its target while
    /// being ramped out) leaves the state where its pieces end, at rest if the speed is down to 1e-9 mm/s:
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
        if l.stop {
            self.s = l.at;
            self.close_at_rest();
        } else {
            // The next piece starts from the exact speed, where the pieces end: a jump of the
            // position by its rounding error (some 1e-10 mm) would show in the sampled jerk
            // (3·δ/T³, 2 % of a 30 000 mm/s³ limit at 125 µs).
            self.v = l.speed;
            self.flush_open();
        }
    }
}
