//! The feed hold's braking: to rest along the path as fast as the limits allow, landing on
//! the first ceiling it would otherwise cross too fast, handed out a piece's worth per step.

use super::bisect::{Until, bisect};
use super::safety::Verdict;
use super::state::{Arrival, Budget, HoldBrake};
use super::step::JerkRange;
use super::{MAX_PIECE_S, Planner, REL_EPS};
use crate::brake::{Brake, landing, shortest};

/// Halvings of the search for the lowest safe jerk of [`Planner::hardest_safe_step`].
const HARDEST_STEP_HALVINGS: usize = 24;

impl Planner {
    /// Brakes to rest as fast as the limits allow (feed hold), [`MAX_PIECE_S`] of the braking
    /// per step, so that a control request during the braking (resume, abort, override) acts
    /// as soon as elsewhere. The braking is chosen at its first step and followed to its end
    /// (an abort during it keeps it); the pieces are those of the braking in one go, split.
    /// Until a braking meets every ceiling on its way, each step is a period at the plan's
    /// lowest safe jerk instead.
    pub(super) fn brake_to_rest(&mut self) {
        let HoldBrake { mut brake, lands } = match self.hold_brake.take() {
            Some(b) => b,
            None => {
                let (braking, meets_ceilings) = self.hold_braking();
                if !meets_ceilings && self.hardest_safe_step() {
                    return;
                }
                braking
            }
        };
        if let Some(phase) = brake.phases.iter_mut().find(|p| p.0 > 0.0) {
            // No sliver of a phase is left for a step of its own.
            let run = if phase.0 <= MAX_PIECE_S * (1.0 + 1e-9) {
                phase.0
            } else {
                MAX_PIECE_S
            };
            // The braking ends at rest: where it ends a hair past a segment end (a corner
            // it lands on, or one its own braking distance reaches), that is the rounding of
            // its distance, and the motion stays on the segment.
            self.advance(phase.1, run, true);
            phase.0 -= run;
        }
        if brake.phases.iter().any(|p| p.0 > 0.0) {
            self.hold_brake = Some(HoldBrake { brake, lands });
            return;
        }
        self.a = 0.0;
        match lands {
            Some(Arrival { at, speed }) if speed > 0.0 => {
                // On a lower ceiling: the braking to rest goes on from there, next step.
                (self.s, self.v) = (at, speed);
                self.flush_open();
            }
            _ => {
                if let Some(l) = lands {
                    self.s = l.at;
                }
                self.close_at_rest();
            }
        }
    }

    /// One period at the lowest safe jerk (the plan's own steps are safe from here); false
    /// when no jerk is safe.
    fn hardest_safe_step(&mut self) -> bool {
        let h = self.m.period_s;
        let JerkRange { lo, hi } = self.jerk_range(h);
        let floor = Budget::from(self.win.min_budget());
        let lowest = if self.check(lo, h, floor) == Verdict::Safe {
            lo
        } else {
            let top = self.check(hi, h, floor);
            let Some(found) = self.highest_safe(lo, hi, top, h, floor) else {
                return false;
            };
            let unsafe_at = |j: f64| self.check(j, h, floor) != Verdict::Safe;
            bisect(
                lo,
                found.jerk,
                Until::Steps(HARDEST_STEP_HALVINGS),
                unsafe_at,
            )
            .1
        };
        self.stats.steps += 1;
        self.advance(lowest, h, false);
        true
    }

    /// The shortest braking to rest from the current state within the budgets of the
    /// intervals it crosses (the axis limits where they are infinite), or of the whole window
    /// should that not settle. When it would cross a ceiling too fast (an exact stop or a
    /// sharp corner: a point of ceiling 0; the end of the path; a junction cap, a curve), the
    /// braking that lands on the first such ceiling within the budgets up to it (the one the
    /// planner was following or would have followed), with where it lands. With it, whether
    /// it meets every ceiling on its way: false when there is no such landing, or when it
    /// lands on a lower ceiling from which no step is safe (ceilings that fall faster than a
    /// braking from zero acceleration follows).
    fn hold_braking(&self) -> (HoldBrake, bool) {
        let axis_min = |x: &[f64; 6]| {
            x.iter()
                .copied()
                .filter(|&v| v > 0.0)
                .fold(f64::INFINITY, f64::min)
        };
        let (axis_a, axis_j) = (
            axis_min(&self.m.limits.acceleration),
            axis_min(&self.m.limits.jerk),
        );
        let (s, v, a) = (self.s, self.v, self.a);
        let braking = |amin: f64, jmin: f64| {
            if a < 0.0 && v <= a * a / (2.0 * jmin) {
                // Already braking hard enough: ramp the deceleration out over the speed left.
                let tau = 2.0 * v / -a;
                Brake {
                    phases: [(tau, -a / tau.max(1e-300)), (0.0, 0.0), (0.0, 0.0)],
                }
            } else {
                shortest(v, a, 0.0, amin, jmin)
            }
        };
        let here = self.locate(s, self.cur_iv).max(self.win.base());
        // The budgets of the intervals from where the motion is up to path position `end`;
        // with a braking `b`, only up to the first ceiling it would cross too fast, and that
        // ceiling.
        let budgets = |end: f64, b: Option<&Brake>| {
            // The speed still rises while a positive acceleration is ramped out.
            let top = b.map_or(v, |b| b.peak(v, a).speed_mm_s.max(v));
            let (mut ra, mut rj, mut hit) = (f64::INFINITY, f64::INFINITY, None);
            let mut i = here;
            while i < self.win.end() && self.win.get(i).s0 <= end {
                let iv = self.win.get(i);
                let c = self.win.ceiling(i);
                let too_fast = |b: &Brake| {
                    c < top
                        && iv.s0 >= s
                        && b.speed_after(v, a, iv.s0 - s) > c * (1.0 + REL_EPS) + 1e-9
                };
                if b.is_some_and(too_fast) {
                    hit = Some(Arrival {
                        at: iv.s0,
                        speed: c,
                    });
                    break;
                }
                ra = ra.min(iv.accel_mm_s2);
                rj = rj.min(iv.jerk_mm_s3);
                i += 1;
            }
            let finite = |x: f64, axis: f64| if x.is_finite() { x } else { axis };
            let budget = Budget {
                accel: finite(ra, axis_a),
                jerk: finite(rj, axis_j),
            };
            (budget, hit)
        };
        // The braking never asks more deceleration than the weakest axis has.
        let crossed = |end: f64| {
            let (budget, _) = budgets(end, None);
            Budget {
                accel: budget.accel.min(axis_a),
                ..budget
            }
        };
        let brake = self.settled_braking(crossed(s), crossed, braking);
        let end = s + brake.distance(v, a);
        let (budget, mut hit) = budgets(end, Some(&brake));
        if hit.is_none() && end > self.path_end + 1e-9 {
            hit = Some(Arrival {
                at: self.path_end,
                speed: 0.0,
            });
        }
        let Some(arrival) = hit else {
            return (HoldBrake { brake, lands: None }, true);
        };
        let lands = landing(
            v,
            a,
            arrival.speed,
            arrival.at - s,
            budget.accel,
            budget.jerk,
        );
        match lands {
            Some(l) => (
                HoldBrake {
                    brake: l,
                    lands: Some(arrival),
                },
                arrival.speed == 0.0
                    || self.arrival_at_is_safe(arrival.at, arrival.speed, self.m.period_s),
            ),
            None => (HoldBrake { brake, lands: None }, false),
        }
    }
}
