//! The lookahead window's intervals and the structure that finds the constraints ahead fast.
//!
//! Seen from any interval `i`, only the "record lows" ahead can bind a braking: the next
//! interval with a lower ceiling, the next one lower still, and so on up to the stop at the
//! end of the window. Each interval keeps a pointer to the next lower one (`next_lower`) and
//! the smallest tangential acceleration and jerk on the way there, so a walk along the chain
//! visits a handful of intervals however dense the path is. Intervals still waiting for a
//! lower successor sit on a stack (increasing ceilings); appending pops those that the new
//! interval undercuts, so building the chain costs amortised O(1) per interval.
//!
//! `a_eff[i]` is the largest |acceleration| at the start of interval `i` from which every later
//! interval's acceleration limit can be met with the jerk available (at most the interval's
//! budget speed): a backward pass `a_eff[i] = min(A_i, a_eff[i+1] + J_i ℓ_i / c_i)` that stops
//! as soon as a value does not change.
//!
//! A chain member that can be met by braking from the previous member's ceiling (with zero
//! acceleration there) is *dominated*: whoever can meet the previous one can meet it, so the
//! walk skips it. This keeps a tight spot (a small blend with little tangential budget) from
//! making the braking for every later constraint as slow as inside that spot.

use crate::brake::brake_distance;
use crate::ceiling::Interval;
use alloc::collections::VecDeque;
use alloc::vec::Vec;

/// Marks "no lower interval in the window: the end of the window is next".
pub const END: usize = usize::MAX;

#[derive(Debug, Clone, Copy)]
struct Entry {
    idx: usize,
    /// Smallest budgets over [idx, next stack entry or window end).
    a: f64,
    j: f64,
}

/// The intervals between the executing position and the end of the received path.
#[derive(Debug, Clone)]
pub struct Window {
    base: usize,
    ivs: VecDeque<Interval>,
    ceil: VecDeque<f64>,
    next_lower: VecDeque<usize>,
    range: VecDeque<(f64, f64)>,
    dominated: VecDeque<bool>,
    /// Lowest ceiling strictly between an interval and its next lower one (infinite when
    /// they are adjacent); NaN while the next lower one is not known yet.
    between: VecDeque<f64>,
    a_eff: VecDeque<f64>,
    stack: Vec<Entry>,
    /// Sliding-window minima of the intervals' tangential acceleration and jerk budgets:
    /// (global index, budget), increasing budgets from front to back.
    min_accel: VecDeque<(usize, f64)>,
    min_jerk: VecDeque<(usize, f64)>,
    factor: f64,
    period_s: f64,
}

impl Window {
    /// An empty window with feed override `factor` for a planner stepping at `period_s`.
    pub fn new(factor: f64, period_s: f64) -> Window {
        Window {
            base: 0,
            ivs: VecDeque::new(),
            ceil: VecDeque::new(),
            next_lower: VecDeque::new(),
            range: VecDeque::new(),
            dominated: VecDeque::new(),
            between: VecDeque::new(),
            a_eff: VecDeque::new(),
            stack: Vec::new(),
            min_accel: VecDeque::new(),
            min_jerk: VecDeque::new(),
            factor,
            period_s,
        }
    }

    /// Global index one past the last interval.
    pub fn end(&self) -> usize {
        self.base + self.ivs.len()
    }

    /// Global index of the first interval held.
    pub fn base(&self) -> usize {
        self.base
    }

    /// Interval `idx` (global index).
    pub fn get(&self, idx: usize) -> &Interval {
        &self.ivs[idx - self.base]
    }

    /// Ceiling of interval `idx` under the current override, mm/s.
    pub fn ceiling(&self, idx: usize) -> f64 {
        self.ceil[idx - self.base]
    }

    /// The next interval after `idx` with a lower ceiling, or [`END`].
    pub fn next_lower(&self, idx: usize) -> usize {
        self.next_lower[idx - self.base]
    }

    /// True when leaving interval `idx` at its ceiling with zero acceleration is enough to
    /// meet the ceiling of its next lower interval (which then never needs its own check).
    pub fn dominates_next(&self, idx: usize) -> bool {
        self.dominated[idx - self.base]
    }

    /// Smallest tangential (acceleration, jerk) over `idx` up to its next lower interval (or the
    /// window end).
    pub fn range_budget(&self, idx: usize) -> (f64, f64) {
        let r = self.range[idx - self.base];
        if !r.0.is_nan() {
            return r;
        }
        let pos = self.stack.partition_point(|e| e.idx < idx);
        self.stack[pos..]
            .iter()
            .fold((f64::INFINITY, f64::INFINITY), |(a, j), e| {
                (a.min(e.a), j.min(e.j))
            })
    }

    /// Lowest ceiling strictly between interval `idx` and its next lower interval (or the
    /// window end), mm/s; infinite when there is none.
    pub fn between_ceiling(&self, idx: usize) -> f64 {
        let b = self.between[idx - self.base];
        if !b.is_nan() {
            return b;
        }
        // Still on the stack: the entry above it holds the lowest ceiling after it.
        let pos = self.stack.partition_point(|e| e.idx <= idx);
        self.stack
            .get(pos)
            .map_or(f64::INFINITY, |e| self.ceil[e.idx - self.base])
    }

    /// Largest |acceleration| at the start of interval `idx` from which every later interval's
    /// acceleration limit can be met with the jerk available, mm/s².
    pub fn accel_entry(&self, idx: usize) -> f64 {
        self.a_eff[idx - self.base]
    }

    /// Appends an interval.
    pub fn push(&mut self, iv: Interval) {
        let c = iv.ceiling(self.factor);
        self.ivs.push_back(iv);
        self.ceil.push_back(c);
        self.next_lower.push_back(END);
        self.range.push_back((f64::NAN, f64::NAN));
        self.dominated.push_back(false);
        self.between.push_back(f64::NAN);
        self.a_eff.push_back(iv.accel_mm_s2);
        let x = self.end() - 1;
        push_min(&mut self.min_accel, x, iv.accel_mm_s2);
        push_min(&mut self.min_jerk, x, iv.jerk_mm_s3);
        self.link(x);
        self.smooth_back(x);
    }

    fn link(&mut self, x: usize) {
        let c = self.ceil[x - self.base];
        let (mut ra, mut rj) = (f64::INFINITY, f64::INFINITY);
        // Stack entries have increasing ceilings and everything between two neighbours was
        // undercut by the upper one: the lowest ceiling between a popped entry and `x` is that
        // of the entry popped just before it.
        let mut above = f64::INFINITY;
        while let Some(top) = self.stack.last().copied() {
            if self.ceil[top.idx - self.base] < c {
                break;
            }
            ra = ra.min(top.a);
            rj = rj.min(top.j);
            let k = top.idx - self.base;
            self.next_lower[k] = x;
            self.range[k] = (ra, rj);
            // Robust to entering k at its ceiling still accelerating at its limit, and to the
            // one-period margin the planner keeps.
            let gap = self.ivs[x - self.base].s0 - self.ivs[k].s0 - c * self.period_s;
            let entry = self.ivs[k].accel_mm_s2.min(ra);
            self.dominated[k] = brake_distance(self.ceil[k], entry, c, ra, rj) <= gap;
            self.between[k] = above;
            above = self.ceil[k];
            self.stack.pop();
        }
        if let Some(top) = self.stack.last_mut() {
            top.a = top.a.min(ra);
            top.j = top.j.min(rj);
        }
        let iv = &self.ivs[x - self.base];
        self.stack.push(Entry {
            idx: x,
            a: iv.accel_mm_s2,
            j: iv.jerk_mm_s3,
        });
    }

    fn smooth_back(&mut self, x: usize) {
        let mut i = x - self.base;
        while i > 0 {
            i -= 1;
            let iv = &self.ivs[i];
            let next = self.a_eff[i + 1];
            let val = if iv.length() > 0.0 {
                iv.accel_mm_s2
                    .min(next + iv.jerk_mm_s3 * iv.length() / iv.budget_mm_s)
            } else {
                iv.accel_mm_s2.min(next)
            };
            if val >= self.a_eff[i] {
                break;
            }
            self.a_eff[i] = val;
        }
    }

    /// Drops intervals before global index `idx`.
    pub fn release_before(&mut self, idx: usize) {
        while self.base < idx && !self.ivs.is_empty() {
            self.ivs.pop_front();
            self.ceil.pop_front();
            self.next_lower.pop_front();
            self.range.pop_front();
            self.dominated.pop_front();
            self.between.pop_front();
            self.a_eff.pop_front();
            if self.stack.first().is_some_and(|e| e.idx == self.base) {
                self.stack.remove(0);
            }
            self.base += 1;
        }
        for mins in [&mut self.min_accel, &mut self.min_jerk] {
            while mins.front().is_some_and(|&(k, _)| k < self.base) {
                mins.pop_front();
            }
        }
    }

    /// Current feed override factor.
    pub fn factor(&self) -> f64 {
        self.factor
    }

    /// Changes the feed override and rebuilds the ceilings and chain.
    pub fn set_factor(&mut self, factor: f64) {
        self.factor = factor;
        self.stack.clear();
        for k in 0..self.ivs.len() {
            self.ceil[k] = self.ivs[k].ceiling(factor);
            self.next_lower[k] = END;
            self.range[k] = (f64::NAN, f64::NAN);
            self.dominated[k] = false;
            self.between[k] = f64::NAN;
            let x = self.base + k;
            self.link(x);
        }
    }

    /// Smallest budgets (acceleration mm/s², jerk mm/s³) over the whole window; infinite
    /// when it is empty.
    pub fn min_budget(&self) -> (f64, f64) {
        let front = |m: &VecDeque<(usize, f64)>| m.front().map_or(f64::INFINITY, |e| e.1);
        (front(&self.min_accel), front(&self.min_jerk))
    }
}

/// Appends `(idx, value)` to a monotone deque of sliding-window minima.
fn push_min(mins: &mut VecDeque<(usize, f64)>, idx: usize, value: f64) {
    while mins.back().is_some_and(|e| e.1 >= value) {
        mins.pop_back();
    }
    mins.push_back((idx, value));
}
