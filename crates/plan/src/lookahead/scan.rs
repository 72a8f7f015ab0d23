//! Queries over the window ahead of the motion: the interval holding a position, the lowest
//! ceiling and the smallest budgets up to a position, the jerk an acceleration is ramped out
//! with.

use super::state::Budget;
use super::{Planner, REL_EPS};
use crate::brake::Brake;

impl Planner {
    /// Index of the interval containing `s`, searching forward from `from`.
    pub(super) fn locate(&self, s: f64, from: usize) -> usize {
        let mut i = from.max(self.win.base());
        let end = self.win.end();
        while i < end {
            let iv = self.win.get(i);
            if s < iv.s1 {
                break;
            }
            i += 1;
        }
        i
    }

    /// Lowest ceiling from interval `i0` up to (not including) path position `at`.
    pub(super) fn lowest_ceiling_until(&self, i0: usize, at: f64) -> f64 {
        let mut c = f64::INFINITY;
        let mut i = i0;
        while i < self.win.end() && self.win.get(i).s0 < at {
            c = c.min(self.win.ceiling(i));
            i += 1;
        }
        c
    }

    /// The braking `brake` from the current state, ending at path position `at` (mm), crosses
    /// every interval within its geometric ceiling (the curve's and the junctions' limits,
    /// without the feed): a braking after an override cut runs above the lowered feed
    /// ceilings, which it brings the speed down to, but never above what the axes allow.
    pub(super) fn keeps_geometric_ceilings(&self, brake: &Brake, at: f64) -> bool {
        let (s, v, a) = (self.s, self.v, self.a);
        let peak = brake.peak(v, a);
        let (peak_at, peak_speed) = (s + peak.distance_mm, peak.speed_mm_s);
        let mut i = self.cur_iv;
        while i < self.win.end() && self.win.get(i).s0 < at {
            let iv = self.win.get(i);
            let allowed = iv.geometric_mm_s * (1.0 + REL_EPS) + 1e-9;
            if allowed < peak_speed {
                let entry = if iv.s0 > s {
                    brake.speed_after(v, a, iv.s0 - s)
                } else {
                    0.0
                };
                let inside = if iv.s0 <= peak_at && peak_at < iv.s1 {
                    peak_speed
                } else {
                    0.0
                };
                if entry.max(inside) > allowed {
                    return false;
                }
            }
            i += 1;
        }
        true
    }

    /// Smallest tangential budgets of the intervals from the current one up to path position
    /// `end` (mm).
    pub(super) fn budgets_until(&self, end: f64) -> Budget {
        self.budgets_while(|s0| s0 <= end)
    }

    /// Smallest tangential budgets of the intervals from the current one on, while their
    /// start (mm) is `within`.
    pub(super) fn budgets_while(&self, within: impl Fn(f64) -> bool) -> Budget {
        let (mut ra, mut rj) = (f64::INFINITY, f64::INFINITY);
        let mut i = self.cur_iv;
        while i < self.win.end() && within(self.win.get(i).s0) {
            let iv = self.win.get(i);
            ra = ra.min(iv.accel_mm_s2);
            rj = rj.min(iv.jerk_mm_s3);
            i += 1;
        }
        Budget {
            accel: ra,
            jerk: rj,
        }
    }

    /// The jerk (mm/s³) an acceleration left at the end of a step in interval `i` is ramped
    /// out with: the smaller budget of `i` and the interval after it.
    pub(super) fn ramp_jerk(&self, i: usize) -> f64 {
        let mut jr = self.win.get(i).jerk_mm_s3;
        if i + 1 < self.win.end() {
            jr = jr.min(self.win.get(i + 1).jerk_mm_s3);
        }
        jr
    }
}
