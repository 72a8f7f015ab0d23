//! The jerk search: the highest jerk in a range whose step the safety check accepts.
//!
//! The safe set is an interval of jerks, and the constraint that binds at the top of the range
//! usually binds at the answer too: the search first solves that constraint alone with
//! [`crate::root`]'s bracketed search (one constraint, few evaluations) and confirms the
//! bracket with full checks. Otherwise it brackets the boundary from the previous step's jerk,
//! which the boundary rarely leaves by much, and bisects with full checks.

use super::Planner;
use super::REL_EPS;
use super::bisect::{Until, bisect};
use super::safety::Verdict;
use super::state::Budget;
use crate::brake::brake_distance;

/// Bisection steps for the jerk of one period: the resolution is the jerk range over 2^this.
const BISECTION_STEPS: usize = 18;
/// First bracketing step of the warm-started jerk search, in units of the resolution.
const WARM_START_STEPS: f64 = 4.0;
/// Binding constraints tried one after another by the jerk search before it bisects.
const MAX_ROOT_TRIES: usize = 3;
/// Evenly spaced probes for a safe jerk when none is found at or below the warm start.
const PROBES: usize = 16;

/// A constraint the jerk search solves for before it bisects.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Target {
    /// A braking that must end at `at` (mm) at `speed` (mm/s) within `budget`.
    Braking { at: f64, speed: f64, budget: Budget },
    /// The highest speed (mm/s, slack included) allowed during the step and after ramping its
    /// acceleration out: the ceiling of an interval it crosses or ends in.
    Ceiling(f64),
}

/// The jerk the search found and what binds just above it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Found {
    /// The highest safe jerk, mm/s³.
    pub(super) jerk: f64,
    /// The verdict of the check just above it.
    pub(super) binding: Verdict,
}

impl Planner {
    /// The highest safe jerk in `[lo, hi]` to the resolution `(hi − lo)·2^-BISECTION_STEPS`,
    /// with the verdict just above it (`top`, the verdict at `hi`, when nothing between
    /// fails); `None` when no jerk in the range is safe. It is kept as the start of the next
    /// search: bracketing from it grows by steps from the resolution times
    /// [`WARM_START_STEPS`].
    pub(super) fn highest_safe(
        &mut self,
        lo: f64,
        hi: f64,
        top: Verdict,
        h: f64,
        floor: Budget,
    ) -> Option<Found> {
        let resolution = (hi - lo) * libm::ldexp(1.0, -(BISECTION_STEPS as i32));
        // Another constraint binding before the one solved for narrows the range.
        let (mut hi, mut top) = (hi, top);
        for _ in 0..MAX_ROOT_TRIES {
            let Some(target) = self.search_target(top) else {
                break;
            };
            let overrun = |j: f64| -self.target_slack(target, j, h);
            let Some((jl, ju)) = crate::root::sign_change(overrun, lo, hi, resolution) else {
                break;
            };
            // One resolution below the boundary, as bisection lands on average half of one:
            // a step exactly on a braking boundary leaves rounding no room, and the next
            // step would find no safe jerk.
            let jl = jl.min(ju - resolution).max(lo);
            match self.check(jl, h, floor) {
                Verdict::Safe => {
                    let why = if ju == hi {
                        top
                    } else {
                        self.check(ju, h, floor)
                    };
                    if why != Verdict::Safe {
                        self.last_jerk = jl;
                        return Some(Found {
                            jerk: jl,
                            binding: why,
                        });
                    }
                    // The full check disagrees with the constraint alone (the chain differs
                    // between the two): search from the safe end.
                    self.last_jerk = ju;
                    break;
                }
                v => (hi, top) = (jl, v),
            }
        }
        let guess = if hi - lo > 2.0 * resolution {
            self.last_jerk.clamp(lo + resolution, hi - resolution)
        } else {
            lo
        };
        let (mut safe, mut unsafe_, mut why) = (lo, hi, top);
        let mut bracketed = false;
        if guess > lo && guess < hi {
            let mut step = resolution * WARM_START_STEPS;
            match self.check(guess, h, floor) {
                Verdict::Safe => {
                    safe = guess;
                    loop {
                        let probe = safe + step;
                        if probe >= hi {
                            break;
                        }
                        match self.check(probe, h, floor) {
                            Verdict::Safe => safe = probe,
                            v => {
                                (unsafe_, why) = (probe, v);
                                break;
                            }
                        }
                        step *= 2.0;
                    }
                    bracketed = true;
                }
                v => {
                    (unsafe_, why) = (guess, v);
                    loop {
                        let probe = (unsafe_ - step).max(lo);
                        match self.check(probe, h, floor) {
                            Verdict::Safe => {
                                safe = probe;
                                bracketed = true;
                                break;
                            }
                            v if probe > lo => (unsafe_, why) = (probe, v),
                            _ => break,
                        }
                        step *= 2.0;
                    }
                    // Braking as hard as the range allows is common: settle it at once.
                    if bracketed && safe == lo && unsafe_ - lo > resolution {
                        match self.check(lo + resolution, h, floor) {
                            Verdict::Safe => safe = lo + resolution,
                            v => (unsafe_, why) = (lo + resolution, v),
                        }
                    }
                }
            }
        }
        if !bracketed {
            // Nothing safe at or below the guess: the safe set, if any, lies above it.
            (unsafe_, why) = (hi, top);
            safe = self.lowest_safe(lo, hi, h, floor)?;
        }
        let (safe, _) = bisect(safe, unsafe_, Until::Width(resolution), |mid| {
            match self.check(mid, h, floor) {
                Verdict::Safe => true,
                v => {
                    why = v;
                    false
                }
            }
        });
        self.last_jerk = safe;
        Some(Found {
            jerk: safe,
            binding: why,
        })
    }

    /// What a verdict reports as binding, for the jerk search to solve; `None` for verdicts
    /// without a continuous measure (limits, a crossed stop).
    fn search_target(&self, v: Verdict) -> Option<Target> {
        let (speed, budget, at) = match v {
            Verdict::Ceiling { q, budget } => (self.win.ceiling(q), budget, self.win.get(q).s0),
            Verdict::Stop { at, budget, .. } => (0.0, budget, at),
            _ => return None,
        };
        if budget.is_finite() {
            Some(Target::Braking { at, speed, budget })
        } else if speed > 0.0 {
            Some(Target::Ceiling(speed * (1.0 + REL_EPS) + 1e-12))
        } else {
            None
        }
    }

    /// How far (mm for a braking, mm/s for a ceiling) a step of jerk `j` for `h` seconds stays
    /// inside `target`, by the same rules as [`Planner::check_from`]: negative outside.
    fn target_slack(&self, target: Target, j: f64, h: f64) -> f64 {
        let end = self.state().after(j, h);
        let (s1, v1, a1, v_hi) = (end.s, end.v, end.a, end.v_hi);
        let (room, need) = match target {
            Target::Braking { at, speed, budget } => (
                (at - s1 - (speed * h + 1e-9)).max(0.0),
                brake_distance(v1, a1, speed, budget.accel, budget.jerk),
            ),
            Target::Ceiling(limit) if a1 > 0.0 => {
                let i = self.locate(s1, self.cur_iv);
                let jr = if i < self.win.end() {
                    self.ramp_jerk(i)
                } else {
                    f64::INFINITY
                };
                (limit, v_hi.max(v1 + a1 * a1 / (2.0 * jr)))
            }
            Target::Ceiling(limit) => (limit, v_hi),
        };
        if need > room {
            -(need - room).max(f64::MIN_POSITIVE)
        } else {
            room - need
        }
    }

    /// A safe jerk in `[lo, hi]` to bisect up from: `lo` itself, else the highest safe one of
    /// a few probes (the safe set is an interval, but not always at the bottom of the range).
    fn lowest_safe(&self, lo: f64, hi: f64, h: f64, floor: Budget) -> Option<f64> {
        if self.check(lo, h, floor) == Verdict::Safe {
            return Some(lo);
        }
        (1..PROBES)
            .rev()
            .map(|k| lo + (hi - lo) * k as f64 / PROBES as f64)
            .find(|&j| self.check(j, h, floor) == Verdict::Safe)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lookahead::fixture::{
        BINDING, PERIOD, place, place_at_boundary, planner, range, safe,
    };

    /// The resolution of the search over `[lo, hi]`.
    fn resolution(lo: f64, hi: f64) -> f64 {
        (hi - lo) * libm::ldexp(1.0, -(BISECTION_STEPS as i32))
    }

    /// A binding window placed at its boundary, with the search's range.
    struct Window {
        text: &'static str,
        p: Planner,
        lo: f64,
        hi: f64,
        /// The verdict at `hi`.
        top: Verdict,
        floor: Budget,
    }

    impl Window {
        /// The search's answer from the window's state.
        fn search(&mut self) -> Found {
            let (lo, hi, top, floor) = (self.lo, self.hi, self.top, self.floor);
            let found = self.p.highest_safe(lo, hi, top, PERIOD, floor);
            found.expect(self.text)
        }
    }

    fn windows() -> impl Iterator<Item = Window> {
        BINDING.into_iter().map(|(text, v, a, from, to)| {
            let mut p = planner(text, true);
            assert!(place_at_boundary(&mut p, v, a, from, to), "{text}");
            let (lo, hi, floor) = range(&p);
            let top = p.check(hi, PERIOD, floor);
            Window {
                text,
                p,
                lo,
                hi,
                top,
                floor,
            }
        })
    }

    #[test]
    fn the_jerk_found_is_safe_and_one_resolution_more_is_not() {
        for mut w in windows() {
            let found = w.search();
            let (text, p, hi) = (w.text, &w.p, w.hi);
            let res = resolution(w.lo, hi);
            assert!(found.jerk < hi && safe(p, found.jerk), "{text}: {found:?}");
            assert_ne!(found.binding, Verdict::Safe, "{text}");
            let above = found.jerk + 1.01 * res;
            assert!(above > hi || !safe(p, above), "{text}: {found:?} {above}");
            assert_eq!(
                p.last_jerk, found.jerk,
                "{text}: the next search starts there"
            );
        }
    }

    #[test]
    fn no_jerk_of_a_fine_scan_is_safe_above_the_one_found() {
        for mut w in windows() {
            let found = w.search();
            let (text, p, lo, hi) = (w.text, &w.p, w.lo, w.hi);
            let res = resolution(lo, hi);
            let n = 2000;
            for k in 0..=n {
                let j = lo + (hi - lo) * k as f64 / n as f64;
                if j > found.jerk + 1.01 * res {
                    assert!(!safe(p, j), "{text}: {j} is safe above {found:?}");
                }
            }
        }
    }

    #[test]
    fn the_answer_does_not_depend_on_the_warm_start_beyond_the_resolution() {
        for w in windows() {
            let (text, lo, hi) = (w.text, w.lo, w.hi);
            let res = resolution(lo, hi);
            let found: alloc::vec::Vec<f64> = [lo, 0.25 * lo + 0.75 * hi, 0.5 * (lo + hi), hi]
                .into_iter()
                .map(|start| {
                    let mut q = Window {
                        p: w.p.clone(),
                        ..w
                    };
                    q.p.last_jerk = start;
                    q.search().jerk
                })
                .collect();
            let (min, max) = found
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &j| {
                    (a.min(j), b.max(j))
                });
            assert!(
                max - min <= 1.01 * res,
                "{text}: {found:?}, resolution {res}"
            );
        }
    }

    #[test]
    fn nothing_is_found_where_no_jerk_is_safe() {
        // At full speed a hair before the end of the program: no braking fits.
        let mut p = planner("G21 G90 G1 X10 F6000\nM2\n", true);
        place(&mut p, 9.5, 100.0, 0.0);
        let (lo, hi, floor) = range(&p);
        assert!(!safe(&p, lo));
        let top = p.check(hi, PERIOD, floor);
        assert_eq!(p.highest_safe(lo, hi, top, PERIOD, floor), None);
    }

    #[test]
    fn the_constraint_alone_bounds_the_full_check() {
        // Where the search solves the binding constraint alone, its slack is negative exactly
        // where the full check reports that constraint.
        for w in windows() {
            let (text, p, lo, hi) = (w.text, &w.p, w.lo, w.hi);
            let Some(target) = p.search_target(w.top) else {
                continue;
            };
            for k in 0..=200 {
                let j = lo + (hi - lo) * k as f64 / 200.0;
                if p.target_slack(target, j, PERIOD) < 0.0 {
                    assert!(!safe(p, j), "{text}: {j}");
                }
            }
        }
    }
}
