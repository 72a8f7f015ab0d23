//! The safety check of a candidate step: after a step of jerk `j` for one period, every
//! constraint ahead can still be met by a jerk-limited braking, and the limits of the
//! intervals the step crosses hold.
//!
//! The constraints ahead are walked along the window's "next lower ceiling" chain from the
//! interval the step ends in: only a member of the chain can bind before a lower one does,
//! and a member that its predecessor dominates never binds. Nothing farther than the longest
//! braking to any target with the window's smallest budgets ([`stop_bound`]) can bind.

use super::state::{Budget, State, StepEnd};
use super::{Planner, REL_EPS};
use crate::brake::{brake_distance, longest_braking};
use crate::window::END;

/// Outcome of checking one candidate step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Verdict {
    Safe,
    /// A stop at path position `at` binds (an exact stop, or the end of the window when
    /// `window`), with the braking budgets up to it.
    Stop {
        at: f64,
        window: bool,
        budget: Budget,
    },
    /// The ceiling of interval `q` binds, with the braking budgets up to it (unlimited when
    /// the interval is already being crossed).
    Ceiling {
        q: usize,
        budget: Budget,
    },
    /// A limit of the crossed intervals (acceleration, jerk, reversal).
    Limit,
}

/// The scan of [`Planner::ramp_overshoot`] along the chain, carried between its calls.
#[derive(Debug, Clone, Copy)]
struct RampScan {
    /// The lowest ceiling reached so far, mm/s (NaN before the first call).
    cap: f64,
    /// The member it belongs to: END for the lowest ceiling between the step's interval and
    /// the first member.
    cap_member: usize,
    /// The first member not reached yet.
    reached: usize,
}

impl Planner {
    /// The current state of the motion.
    pub(super) fn state(&self) -> State {
        State {
            s: self.s,
            v: self.v,
            a: self.a,
        }
    }

    /// Whether the state after a step of jerk `j` for `h` seconds is safe.
    pub(super) fn check(&self, j: f64, h: f64, floor: Budget) -> Verdict {
        self.check_from(self.state(), self.cur_iv, j, h, floor)
    }

    /// Whether the state after a step of jerk `j` for `h` seconds from `from` (in interval
    /// `i0`) is safe; `floor` is the window's smallest budgets.
    pub(super) fn check_from(
        &self,
        from: State,
        i0: usize,
        j: f64,
        h: f64,
        floor: Budget,
    ) -> Verdict {
        let a0 = from.a;
        let step = from.after(j, h);
        let (s1, v1, a1, v_hi) = (step.s, step.v, step.a, step.v_hi);
        if v1 < -1e-9 {
            return Verdict::Limit;
        }
        let end = self.win.end();
        let mut i = i0;
        loop {
            if i >= end {
                return Verdict::Stop {
                    at: self.path_end,
                    window: !self.finished,
                    budget: Budget::UNLIMITED,
                };
            }
            let iv = self.win.get(i);
            if iv.s0 > s1 {
                break;
            }
            let c = self.win.ceiling(i);
            if v_hi > c * (1.0 + REL_EPS) + 1e-12 {
                return if c == 0.0 {
                    Verdict::Stop {
                        at: iv.s0,
                        window: false,
                        budget: Budget::UNLIMITED,
                    }
                } else {
                    Verdict::Ceiling {
                        q: i,
                        budget: Budget::UNLIMITED,
                    }
                };
            }
            if j.abs() > iv.jerk_mm_s3 * (1.0 + REL_EPS)
                || a0.abs().max(a1.abs()) > iv.accel_mm_s2 * (1.0 + REL_EPS)
            {
                return Verdict::Limit;
            }
            if s1 < iv.s1 {
                break;
            }
            i += 1;
        }
        // Interval i holds s1.
        let jr = self.ramp_jerk(i);
        if !self.accel_can_drop(i, step, jr, h) {
            return Verdict::Limit;
        }
        if a1 > 0.0 && v1 + a1 * a1 / (2.0 * jr) > self.win.ceiling(i) * (1.0 + REL_EPS) + 1e-12 {
            return Verdict::Ceiling {
                q: i,
                budget: Budget::UNLIMITED,
            };
        }
        if a1 < 0.0 && v1 < a1 * a1 / (2.0 * jr) * (1.0 - REL_EPS) - 1e-12 {
            return Verdict::Limit;
        }
        // Beyond this distance nothing can bind: no braking to any target takes longer with
        // the smallest budgets of the window.
        let prune = stop_bound(v1, a1, floor);
        // Braking must fit one period at the target speed early: the steps are discrete, and
        // the last moments of a continuous braking can be shorter than a period.
        let margin = |c: f64| c * h + 1e-9;
        let (mut ra, mut rj) = self.win.range_budget(i);
        let mut q = self.win.next_lower(i);
        // Whether the member before q (when q is not the first) dominates q.
        let mut skip = false;
        let mut prev = i;
        // The end's dominance by the last member assumes that member is reached with zero
        // acceleration: it is only when the acceleration `a1` can be ramped out (at the jerk
        // limit up to the member) before it.
        let ramp_out = |j: f64| {
            if a1 <= 0.0 || !j.is_finite() {
                return 0.0;
            }
            let tau = a1 / j;
            tau * (v1 + tau * (a1 / 2.0 - tau * j / 6.0))
        };
        // The ramp-out jerk at `prev`.
        let mut prev_rj = f64::INFINITY;
        // The chain holds only the intervals not above interval i's ceiling, but a braking
        // first ramps `a1` out at the smallest jerk on the way to its target, and the speed
        // keeps rising meanwhile: it must stay under the lowest ceiling it reaches, which is
        // the lowest one between i and the first member until it reaches that member, then
        // the ceiling of the last member it reaches ([`Planner::ramp_overshoot`]). The
        // ramp-out at jerk `rj` tops out at `v1 + half_a2 / rj`, mm/s.
        let mut ramp = RampScan {
            cap: f64::NAN,
            cap_member: END,
            reached: q,
        };
        let half_a2 = 0.5 * a1 * a1;
        let above = |c: f64| c * (1.0 + REL_EPS) + 1e-12;
        // Below the ceiling of the member before the one checked (of i for the first), that
        // lowest ceiling never falls: `lowest` (with the slack) settles most checks at once.
        let mut lowest = above(self.win.ceiling(i));
        while q != END {
            let qi = self.win.get(q);
            let d = qi.s0 - s1;
            let c = self.win.ceiling(q);
            // The ramp-out may reach into q: its jerk limit counts too.
            let rjq = rj.min(qi.jerk_mm_s3);
            // Checked before the member's distance prunes: the ceilings the ramp-out rises
            // against lie before it.
            if !skip
                && a1 > 0.0
                && half_a2 > (lowest - v1) * rjq
                && let Some(verdict) = self.ramp_overshoot(i, step, rjq, q, &mut ramp)
            {
                return verdict;
            }
            if d - v1 * h - 1e-9 >= prune {
                return Verdict::Safe;
            }
            if !skip && brake_distance(v1, a1, c, ra, rjq) > (d - margin(c)).max(0.0) {
                let budget = Budget {
                    accel: ra,
                    jerk: rjq,
                };
                return if c == 0.0 {
                    Verdict::Stop {
                        at: qi.s0,
                        window: false,
                        budget,
                    }
                } else {
                    Verdict::Ceiling { q, budget }
                };
            }
            let (qa, qj) = self.win.range_budget(q);
            ra = ra.min(qa);
            rj = rj.min(qj);
            prev_rj = rjq;
            skip = self.win.dominates_next(q);
            prev = q;
            lowest = above(c);
            q = self.win.next_lower(q);
        }
        if a1 > 0.0
            && half_a2 > (lowest - v1) * rj
            && let Some(verdict) = self.ramp_overshoot(i, step, rj, END, &mut ramp)
        {
            return verdict;
        }
        let d = self.path_end - s1;
        let prev_flat = || {
            let c = self.win.ceiling(prev);
            ramp_out(prev_rj) <= (self.win.get(prev).s0 - s1 - margin(c)).max(0.0)
        };
        if prev != i && prev_flat() {
            // The last member dominates the end of the window when braking from its ceiling
            // fits in the distance to the end, started up to a period late: the steps reach
            // the member's start only on their grid.
            let pi = self.win.get(prev);
            let (pa, pj) = self.win.range_budget(prev);
            let gap = self.path_end - pi.s0;
            let c = self.win.ceiling(prev);
            if brake_distance(c, 0.0, 0.0, pa, pj) <= gap - margin(c) {
                return Verdict::Safe;
            }
        }
        if brake_distance(v1, a1, 0.0, ra, rj) > (d - margin(0.0)).max(0.0) {
            return Verdict::Stop {
                at: self.path_end,
                window: !self.finished,
                budget: Budget {
                    accel: ra,
                    jerk: rj,
                },
            };
        }
        Verdict::Safe
    }

    /// The rare part of [`Planner::check_from`]'s ramp-out check, kept out of its loop: from
    /// the step's end `step` in interval `i`, the verdict when ramping its acceleration out
    /// at jerk `rj` rises above the lowest ceiling it reaches before member `until`.
    #[cold]
    #[inline(never)]
    fn ramp_overshoot(
        &self,
        i: usize,
        step: StepEnd,
        rj: f64,
        until: usize,
        ramp: &mut RampScan,
    ) -> Option<Verdict> {
        let (s1, v1, a1) = (step.s, step.v, step.a);
        if ramp.cap.is_nan() {
            ramp.cap = self.win.between_ceiling(i);
        }
        let top = v1 + 0.5 * a1 * a1 / rj;
        let reach = s1 + a1 / rj * top;
        while ramp.reached != until && ramp.reached != END && self.win.get(ramp.reached).s0 < reach
        {
            ramp.cap = ramp.cap.min(self.win.ceiling(ramp.reached));
            ramp.cap_member = ramp.reached;
            ramp.reached = self.win.next_lower(ramp.reached);
        }
        if top <= ramp.cap * (1.0 + REL_EPS) + 1e-12 {
            None
        } else if ramp.cap_member == END {
            Some(Verdict::Limit)
        } else {
            Some(Verdict::Ceiling {
                q: ramp.cap_member,
                budget: Budget::UNLIMITED,
            })
        }
    }

    /// Whether the acceleration at the step's end `step` (in interval `i`) can be ramped
    /// down with jerk `jerk` to what the next interval can be entered with.
    fn accel_can_drop(&self, i: usize, step: StepEnd, jerk: f64, h: f64) -> bool {
        let (s1, v1, a1) = (step.s, step.v, step.a);
        let mag = a1.abs();
        // The next step starts with `a1` and crosses every interval it reaches within one
        // period (intervals can be shorter than a period's travel, in tight blends): each
        // must admit |a1|, since a step's acceleration is checked at both of its ends.
        let reach = s1 + h * (v1 + h * (mag + h * jerk));
        let mut k = i + 1;
        while k < self.win.end() && self.win.get(k).s0 <= reach {
            if mag > self.win.get(k).accel_mm_s2 * (1.0 + REL_EPS) {
                return false;
            }
            k += 1;
        }
        let next = i + 1;
        if next >= self.win.end() {
            return true;
        }
        let allowed = self.win.accel_entry(next);
        if mag <= allowed {
            return true;
        }
        let gap = self.win.get(next).s0 - s1 - self.win.ceiling(next) * h;
        let tau = (mag - allowed) / jerk;
        let j = if a1 > 0.0 { -jerk } else { jerk };
        let dist = tau * (v1 + tau * (a1 / 2.0 + tau * j / 6.0));
        // One period of travel early (the steps are discrete), at the speed the next step can
        // reach: the next interval's ceiling can be far above it, and a margin at that speed
        // could pass one step and fail the next, with nothing safe left.
        let step_speed = (v1 + mag * h).min(self.win.ceiling(next));
        if dist <= self.win.get(next).s0 - s1 - step_speed * h {
            return true;
        }
        // Or brake to the next interval's ceiling, arriving with zero acceleration.
        let iv = self.win.get(i);
        let need = brake_distance(v1, a1, self.win.ceiling(next), iv.accel_mm_s2, jerk);
        need > 0.0 && need <= gap
    }

    /// Whether arriving at the start of interval `q` at its ceiling with zero acceleration
    /// leaves a safe step.
    pub(super) fn arrival_is_safe(&self, q: usize, h: f64, floor: Budget) -> bool {
        let at = State {
            s: self.win.get(q).s0,
            v: self.win.ceiling(q),
            a: 0.0,
        };
        self.safe_after_arrival(at, q, h, floor)
    }

    /// Whether arriving at path position `at` (mm) at `speed` (mm/s) with zero acceleration
    /// leaves a safe step.
    pub(super) fn arrival_at_is_safe(&self, at: f64, speed: f64, h: f64) -> bool {
        let i = self.locate(at, self.cur_iv);
        if i >= self.win.end() {
            return false;
        }
        let arrival = State {
            s: at,
            v: speed,
            a: 0.0,
        };
        self.safe_after_arrival(arrival, i, h, self.win.min_budget().into())
    }

    /// Whether from `arrival` (in interval `i`) holding the speed or braking at the jerk limit
    /// is safe. An arrival on the start of `i` may end a rounding error short of it, in the
    /// last interval of some length before it, whose limits the next step then keeps: it must
    /// be safe from there too.
    fn safe_after_arrival(&self, arrival: State, i: usize, h: f64, floor: Budget) -> bool {
        let mut from = i;
        if arrival.s == self.win.get(i).s0 {
            while from > self.win.base() && self.win.get(from - 1).s1 == arrival.s {
                from -= 1;
                if self.win.get(from).length() > 0.0 {
                    break;
                }
            }
        }
        // The braking a step from there may take: within every interval that step reaches.
        let jerk = self.step_limits_from(arrival, from, h).jerk;
        [0.0, -jerk]
            .into_iter()
            .any(|j| self.check_from(arrival, from, j, h, floor) == Verdict::Safe)
    }
}

/// Upper bound on the distance (mm) of any braking from speed `v1` (mm/s) and acceleration `a1`
/// (mm/s²) to any lower speed within `floor`, and on how far [`Planner::ramp_overshoot`] looks
/// for ceilings that ramping `a1` out reaches.
fn stop_bound(v1: f64, a1: f64, floor: Budget) -> f64 {
    let (a_max, j_max) = (floor.accel, floor.jerk);
    let a_up = a1.max(0.0);
    let top = v1 + a_up * a_up / (2.0 * j_max);
    longest_braking(v1, a1, a_max, j_max).max(a_up / j_max * top)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lookahead::fixture::{
        BINDING, PERIOD, place, place_at_boundary, planner, range, safe,
    };

    const LINE: &str = "G21 G90 G1 X10 F6000\nM2\n";

    /// `n + 1` evenly spaced jerks over the step's range.
    fn jerks(p: &Planner, n: usize) -> impl Iterator<Item = f64> {
        let (lo, hi, _) = range(p);
        (0..=n).map(move |k| lo + (hi - lo) * k as f64 / n as f64)
    }

    #[test]
    fn a_step_is_safe_exactly_when_the_braking_to_rest_fits_before_the_end() {
        let mut p = planner(LINE, true);
        let (mut safe_steps, mut stops) = (0, 0);
        for k in 0..=59 {
            let s = 4.0 + 0.1 * k as f64;
            place(&mut p, s, 60.0, 0.0);
            let budget = Budget::from(p.win.range_budget(p.cur_iv));
            let (_, _, floor) = range(&p);
            for j in jerks(&p, 8) {
                let end = p.state().after(j, PERIOD);
                let need = brake_distance(end.v, end.a, 0.0, budget.accel, budget.jerk);
                let fits = need <= (p.path_end - end.s - 1e-9).max(0.0);
                match p.check(j, PERIOD, floor) {
                    Verdict::Safe => {
                        assert!(fits, "s {s} j {j}: safe, but braking needs {need}");
                        safe_steps += 1;
                    }
                    Verdict::Stop { at, window, .. } => {
                        assert!(!fits, "s {s} j {j}: the braking fits, yet {at} binds");
                        assert!(at == p.path_end && !window, "s {s} j {j}: {at} {window}");
                        stops += 1;
                    }
                    v => panic!("s {s} j {j}: {v:?}"),
                }
            }
        }
        assert!(
            safe_steps > 0 && stops > 0,
            "{safe_steps} safe, {stops} stops"
        );
    }

    #[test]
    fn the_end_of_an_unfinished_window_binds_as_the_window() {
        for finished in [false, true] {
            let mut p = planner(LINE, finished);
            place(&mut p, 9.0, 100.0, 0.0);
            let (_, _, floor) = range(&p);
            match p.check(0.0, PERIOD, floor) {
                Verdict::Stop { at, window, budget } => {
                    assert_eq!((at, window), (p.path_end, !finished));
                    assert!(budget.is_finite(), "{budget:?}");
                }
                v => panic!("{v:?}"),
            }
        }
    }

    #[test]
    fn a_lower_feed_ahead_binds_as_its_ceiling_with_the_budgets_up_to_it() {
        let mut p = planner("G21 G90 G1 X10 F6000\nG1 X20 F600\nM2\n", true);
        place(&mut p, 8.0, 100.0, 0.0);
        let (_, _, floor) = range(&p);
        let Verdict::Ceiling { q, budget } = p.check(0.0, PERIOD, floor) else {
            panic!("{:?}", p.check(0.0, PERIOD, floor));
        };
        assert!(
            (p.win.ceiling(q) - 10.0).abs() < 1e-9,
            "{}",
            p.win.ceiling(q)
        );
        assert!((p.win.get(q).s0 - 10.0).abs() < 1e-9, "{}", p.win.get(q).s0);
        assert!(budget.is_finite(), "{budget:?}");
        // Far from it, nothing binds.
        place(&mut p, 1.0, 100.0, 0.0);
        assert!(safe(&p, 0.0));
    }

    #[test]
    fn a_speed_above_the_ceiling_binds_the_interval_being_crossed() {
        let mut p = planner(LINE, true);
        place(&mut p, 2.0, 120.0, 0.0);
        let (_, _, floor) = range(&p);
        for j in jerks(&p, 8) {
            let v = p.check(j, PERIOD, floor);
            let expected = Verdict::Ceiling {
                q: p.cur_iv,
                budget: Budget::UNLIMITED,
            };
            assert_eq!(v, expected, "j {j}");
        }
    }

    #[test]
    fn a_jerk_or_an_acceleration_beyond_the_interval_limit_is_refused() {
        let mut p = planner(LINE, true);
        place(&mut p, 2.0, 50.0, 0.0);
        let iv = *p.win.get(p.cur_iv);
        let (_, _, floor) = range(&p);
        let too_hard = iv.jerk_mm_s3 * 1.01;
        assert_eq!(p.check(-too_hard, PERIOD, floor), Verdict::Limit);
        place(&mut p, 2.0, 50.0, -iv.accel_mm_s2 * 1.01);
        assert_eq!(p.check(0.0, PERIOD, floor), Verdict::Limit);
    }

    #[test]
    fn the_safe_jerks_form_an_interval() {
        for (text, v, a, from, to) in BINDING {
            let mut p = planner(text, true);
            assert!(place_at_boundary(&mut p, v, a, from, to), "{text}");
            let flags: alloc::vec::Vec<bool> = jerks(&p, 400).map(|j| safe(&p, j)).collect();
            let first = flags.iter().position(|&f| f).expect("the lowest is safe");
            let last = flags.iter().rposition(|&f| f).expect("the lowest is safe");
            assert!(flags[first..=last].iter().all(|&f| f), "{text}: holes");
        }
    }

    /// Rule: an arrival judged safe leaves a safe step from where the rounding may leave the
    /// position, a hair short of it in the interval before, whose limits that step keeps.
    #[test]
    fn an_arrival_judged_safe_leaves_a_safe_step_from_a_hair_short_of_it() {
        // Curves (an arc, corner blends) whose intervals keep less jerk than the short line
        // after them, which ends in a stop or a sharp corner.
        let (mut judged_safe, mut failed) = (0, alloc::vec::Vec::new());
        for text in [
            "G21 G90 G17 G1 X0 Y0 F6000\nG3 X10 Y10 I0 J10\nG1 Y10.6\nM2\n",
            "G21 G90 G64 P0.02 G1 X1 F6000\nG1 X1.03 Y0.05\nG1 X1.05\nM2\n",
            "G21 G90 G64 P0.01 G1 X0.5 F6000\nG1 Y0.5\nG1 Y0.53\nG1 X0\nM2\n",
            "G21 G90 G64 P0.005 G1 X0.2 F3000\nG1 X0.3 Y0.1\nG1 X0.32 Y0.12\nG1 X0.2 Y0.3\nM2\n",
        ] {
            let mut p = planner(text, true);
            for q in p.win.base() + 1..p.win.end() {
                let iv = *p.win.get(q);
                let Some(before) = (p.win.base()..q)
                    .rev()
                    .map(|k| *p.win.get(k))
                    .find(|b| b.length() > 0.0)
                else {
                    continue;
                };
                if before.s1 != iv.s0 {
                    continue;
                }
                // Arrival speeds every interval from `before` on admits (junction caps too).
                let top = (p.locate(before.s0, p.win.base())..=q)
                    .map(|k| p.win.ceiling(k))
                    .fold(100.0, f64::min);
                for k in 1..=200 {
                    let v = top * k as f64 / 200.0;
                    let arrival = State {
                        s: iv.s0,
                        v,
                        a: 0.0,
                    };
                    if !p.safe_after_arrival(arrival, q, PERIOD, p.win.min_budget().into()) {
                        continue;
                    }
                    judged_safe += 1;
                    place(&mut p, iv.s0.next_down(), v, 0.0);
                    let (lo, hi, _) = range(&p);
                    if !(safe(&p, lo) || safe(&p, 0.0f64.clamp(lo, hi))) {
                        failed.push((q, v));
                    }
                }
            }
        }
        assert!(judged_safe > 0);
        assert!(
            failed.is_empty(),
            "{} of {judged_safe}: {failed:?}",
            failed.len()
        );
    }
}
