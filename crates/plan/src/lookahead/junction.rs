//! The junction of a new segment with the last one received: its speed cap, the curvature
//! step there, and the rewrite of the last segment's tail with the step's zone once the
//! next segment shows it ([`crate::ceiling::Tail`]).

use super::Planner;
use super::state::Budget;
use crate::brake::brake_distance;
use crate::ceiling::{
    Interval, JunctionStep, Part, SegmentEnds, curvature_step_cap, segment_intervals,
};
use crate::path::{Segment, TANGENT_ANGLE_RAD};
use alloc::vec::Vec;
use contour_geom::Derivs;

/// The junction of the last segment received with the next one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Junction {
    /// Its speed cap, mm/s: 0 at a corner or a required stop, infinite where nothing steps.
    pub(super) cap_mm_s: f64,
    /// The curvature step there, when it can be crossed moving under SOFT.
    pub(super) step: Option<JunctionStep>,
}

impl Planner {
    /// The junction of `prev`, the last segment received, with `next`.
    pub(super) fn junction(&self, prev: &Segment, next: &Segment) -> Junction {
        let before = prev.curve.derivs_at_s(prev.curve.length());
        let after = next.curve.derivs_at_s(0.0);
        let soft = prev.modes.soft && next.modes.soft;
        let cap_mm_s = if self.stop_at_end {
            0.0
        } else {
            self.junction_cap(&before, &after, soft)
        };
        let step = (cap_mm_s.is_finite() && cap_mm_s > 0.0 && soft).then_some(JunctionStep {
            before,
            after,
            cap_mm_s,
        });
        Junction { cap_mm_s, step }
    }

    /// Replaces the tail of the last segment received by one that keeps free the share of
    /// the jerk that the curvature step `step` at its exit takes, when the step takes a
    /// measurable share and the motion, however it goes on, cannot reach the first interval
    /// that changes before it could stop (so that what it has planned stays safe).
    pub(super) fn rewrite_tail(&mut self, step: JunctionStep) {
        let Some(prev) = self.segs.back() else {
            return;
        };
        let at = prev.tail_iv;
        let untouched = self.win.checkpoint_at() == Some(at) && self.win.base() <= at;
        if !untouched || at >= self.win.end() {
            return;
        }
        let ends = SegmentEnds {
            entry: prev.entry,
            exit: Some(step),
        };
        let mut ivs = Vec::new();
        let Ok(tail) = segment_intervals(
            &prev.seg,
            prev.s0,
            &self.m,
            &ends,
            &prev.reach,
            Part::Tail,
            &mut ivs,
        ) else {
            return;
        };
        if !tail.exit_zone {
            return;
        }
        let changes_at = self.first_change(at, &ivs);
        if changes_at == f64::INFINITY || self.committed_reach() >= changes_at {
            return;
        }
        // The new tail must start where the old one does.
        if ivs.first().map(|iv| iv.s0) != Some(self.win.get(at).s0) {
            return;
        }
        if self.win.rollback() {
            for iv in ivs {
                self.win.push(iv);
            }
        }
    }

    /// Where (mm) the intervals `new`, which replace those of the window from global index
    /// `at` on and split them further, first differ from them in a limit: the start of the
    /// first one whose ceiling or budgets differ from those of the interval it lies in.
    fn first_change(&self, at: usize, new: &[Interval]) -> f64 {
        let limits = |iv: &Interval| {
            (
                iv.geometric_mm_s,
                iv.feed_mm_s,
                iv.rapid,
                iv.accel_mm_s2,
                iv.jerk_mm_s3,
                iv.budget_mm_s,
            )
        };
        let mut old = at;
        for iv in new.iter().filter(|iv| iv.length() > 0.0) {
            let mid = 0.5 * (iv.s0 + iv.s1);
            while old < self.win.end()
                && (self.win.get(old).length() == 0.0 || self.win.get(old).s1 <= mid)
            {
                old += 1;
            }
            if old >= self.win.end() || limits(self.win.get(old)) != limits(iv) {
                return iv.s0;
            }
        }
        f64::INFINITY
    }

    /// How far the motion planned so far may run before it can be at rest, mm: the end of the
    /// braking it follows (to its end, then to rest), else its shortest braking to rest within
    /// the smallest budgets of the window.
    fn committed_reach(&self) -> f64 {
        let floor = Budget::from(self.win.min_budget());
        let to_rest =
            |s: f64, v: f64, a: f64| s + brake_distance(v, a, 0.0, floor.accel, floor.jerk);
        if let Some(l) = &self.landing {
            return to_rest(l.at, l.speed, 0.0);
        }
        if let Some(h) = &self.hold_brake {
            return match h.lands {
                Some(arrival) => to_rest(arrival.at, arrival.speed, 0.0),
                None => self.s + h.brake.distance(self.v, self.a),
            };
        }
        to_rest(self.s, self.v, self.a)
    }

    /// The speed cap (mm/s) at a junction between derivatives `before` and `after` (by arc
    /// length): zero at a corner, else what the step of curvature leaves (`soft`: both
    /// segments run under SOFT).
    fn junction_cap(&self, before: &Derivs, after: &Derivs, soft: bool) -> f64 {
        let dot: f64 = before.d1.iter().zip(&after.d1).map(|(x, y)| x * y).sum();
        if libm::acos(dot.clamp(-1.0, 1.0)) >= TANGENT_ANGLE_RAD {
            return 0.0;
        }
        let jerk = self.m.limits.jerk;
        let acc = self.m.limits.acceleration;
        curvature_step_cap(before, after, &jerk, &acc, soft, self.m.period_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ceiling::Reach;
    use crate::lookahead::fixture::{inputs, machine, place};
    use crate::offline::Input;

    /// A diagonal line into a tangent arc of radius 2 mm at (10, 10): the curvature steps
    /// there, on both axes the line moves.
    const LINE_INTO_ARC: &str =
        "G21 G90 G64 G1 X10 Y10 F6000\nG3 X10 Y12.8284271 I-1.4142136 J1.4142136\nM2\n";

    /// Where the junction cap of `p` lies, mm.
    fn junction_mm(p: &Planner) -> f64 {
        (p.win.base()..p.win.end())
            .map(|i| *p.win.get(i))
            .find(|iv| iv.length() == 0.0 && iv.geometric_mm_s > 0.0)
            .unwrap()
            .s0
    }

    /// The intervals of positive length in the window of `p`.
    fn stretches(p: &Planner) -> Vec<Interval> {
        (p.win.base()..p.win.end())
            .map(|i| *p.win.get(i))
            .filter(|iv| iv.length() > 0.0)
            .collect()
    }

    /// The segments of `text`, in order.
    fn segments(text: &str) -> Vec<Input> {
        inputs(text)
            .into_iter()
            .filter(|i| matches!(i, Input::Segment(_)))
            .collect()
    }

    #[test]
    fn a_line_into_an_arc_keeps_the_steps_share_of_the_jerk_free_on_both_sides() {
        let mut p = Planner::new(machine(), 100);
        let segs = segments(LINE_INTO_ARC);
        let Input::Segment(arc) = segs[1].clone() else {
            unreachable!()
        };
        for s in segs {
            p.push_input(s).unwrap();
        }
        let ivs = stretches(&p);
        let end = junction_mm(&p);
        let at = ivs.iter().position(|iv| iv.s1 == end).unwrap();
        let (line, tail, entry) = (ivs[at - 1], ivs[at], ivs[at + 1]);
        // The line splits within three periods' travel at the cap of the junction.
        assert_eq!((line.s0, line.s1), (0.0, tail.s0));
        assert!(tail.length() > 0.0 && tail.length() < 0.1, "{tail:?}");
        assert!(
            tail.jerk_mm_s3 < 0.99 * line.jerk_mm_s3,
            "{tail:?} {line:?}"
        );
        let mut alone = Vec::new();
        let m = machine();
        let ends = SegmentEnds::default();
        segment_intervals(
            &arc,
            end,
            &m,
            &ends,
            &Reach::UNBOUNDED,
            Part::Whole,
            &mut alone,
        )
        .unwrap();
        let first = alone.iter().find(|iv| iv.length() > 0.0).unwrap();
        assert!(entry.length() < first.length());
        assert!(
            entry.jerk_mm_s3 < 0.99 * first.jerk_mm_s3,
            "{entry:?} {first:?}"
        );
    }

    #[test]
    fn a_step_crossed_at_the_fastest_speed_rewrites_the_whole_tail() {
        // At F600 the cap of the step into a 100 mm arc is above the fastest speed (twice
        // the feed), so the exit zone is as wide as the tail allows.
        let text = "G21 G90 G64 G1 X10 Y10 F600\nG3 X10 Y151.42 I-70.71 J70.71\nM2\n";
        let mut p = Planner::new(machine(), 100);
        for s in segments(text) {
            p.push_input(s).unwrap();
        }
        let ivs = stretches(&p);
        for pair in ivs.windows(2) {
            assert_eq!(pair[0].s1, pair[1].s0, "{pair:?}");
        }
        let end = junction_mm(&p);
        let tail = ivs.iter().find(|iv| iv.s1 == end).unwrap();
        assert!(tail.jerk_mm_s3 < 0.999 * ivs[0].jerk_mm_s3, "{tail:?}");
    }

    #[test]
    fn a_tail_rewritten_while_the_motion_runs_far_from_it_matches_the_whole_program() {
        let whole = {
            let mut p = Planner::new(machine(), 100);
            for s in segments(LINE_INTO_ARC) {
                p.push_input(s).unwrap();
            }
            stretches(&p)
        };
        let mut segs = segments(LINE_INTO_ARC).into_iter();
        let mut p = Planner::new(machine(), 100);
        p.push_input(segs.next().unwrap()).unwrap();
        // Some motion along the line, far from its end.
        while p.s < 1.0 {
            p.next_piece().unwrap();
        }
        p.push_input(segs.next().unwrap()).unwrap();
        let streamed = stretches(&p);
        let from = |ivs: &[Interval]| -> Vec<Interval> {
            ivs.iter().filter(|iv| iv.s0 >= 2.0).copied().collect()
        };
        assert_eq!(from(&streamed), from(&whole));
    }

    #[test]
    fn a_tail_the_motion_may_reach_before_it_could_stop_is_kept() {
        let mut segs = segments(LINE_INTO_ARC).into_iter();
        let mut p = Planner::new(machine(), 100);
        p.push_input(segs.next().unwrap()).unwrap();
        // Within reach of the line's end at 50 mm/s.
        let line_mm = p.path_end;
        place(&mut p, line_mm - 0.1, 50.0, 0.0);
        p.push_input(segs.next().unwrap()).unwrap();
        let line = stretches(&p)[0];
        assert_eq!((line.s0, line.s1), (0.0, line_mm));
    }
}
