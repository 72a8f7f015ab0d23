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
//! budget speed): `a_eff[i] = min(A_i, a_eff[i+1] + J_i ℓ_i / c_i)`, that is
//! `min over k ≥ i of (A_k + R_k) − R_i` with `R_i` the sum of `J ℓ / c` over the intervals
//! before `i`. A sliding minimum of `A_k + R_k` answers it in O(log n) for any `i`; a backward
//! pass that lowered every earlier entry took quadratic time where the limits fall slowly
//! along thousands of tiny intervals.
//!
//! A chain member that can be met by braking from the previous member's ceiling (with zero
//! acceleration there) is *dominated*: whoever can meet the previous one can meet it, so the
//! walk skips it. This keeps a tight spot (a small blend with little tangential budget) from
//! making the braking for every later constraint as slow as inside that spot.

use crate::brake::brake_distance;
use crate::ceiling::Interval;
use alloc::collections::VecDeque;
use alloc::vec::Vec;
use undo::{Change, Checkpoint};

mod undo;

/// Marks "no lower interval in the window: the end of the window is next".
pub const END: usize = usize::MAX;

#[derive(Debug, Clone, Copy)]
struct Entry {
    idx: usize,
    /// Smallest budgets over [idx, next stack entry or window end).
    a: f64,
    j: f64,
}

/// One interval of the window with what the chain walk reads about it, kept together so
/// that a walk touches one place per member.
#[derive(Debug, Clone)]
struct Node {
    iv: Interval,
    /// Ceiling under the current override, mm/s.
    ceil: f64,
    /// The next interval with a ceiling not above this one's, or [`END`].
    next_lower: usize,
    /// Smallest (acceleration, jerk) budgets up to `next_lower`; NaN while it is not known.
    range: (f64, f64),
    /// Lowest ceiling strictly between this interval and its next lower one (infinite when
    /// they are adjacent); NaN while the next lower one is not known yet.
    between: f64,
    /// `R_i`: the sum of `J ℓ / c` over the intervals appended before this one, mm/s².
    ramp_before: f64,
    /// Braking from this interval's ceiling meets the next lower one's.
    dominated: bool,
}

/// Which sliding-window minima: of the acceleration budgets, of the jerk budgets, or of
/// `A_k + R_k` (the acceleration entries, see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Minimum {
    Accel,
    Jerk,
    Entry,
}

/// `J ℓ / c` of an interval: by how much the acceleration may fall over it at its jerk
/// budget and budget speed, mm/s² (0 for an interval of no length).
fn ramp(iv: &Interval) -> f64 {
    if iv.length() > 0.0 {
        iv.jerk_mm_s3 * iv.length() / iv.budget_mm_s
    } else {
        0.0
    }
}

/// Dropped intervals are compacted away once they are this many and half of the storage.
const COMPACT_AFTER: usize = 256;

/// The intervals between the executing position and the end of the received path.
#[derive(Debug)]
pub struct Window {
    base: usize,
    /// Global index of `nodes[0]`: nodes before `base` are dropped but not compacted yet.
    first: usize,
    nodes: Vec<Node>,
    stack: Vec<Entry>,
    /// Sliding-window minima of the intervals' tangential acceleration and jerk budgets:
    /// (global index, budget), increasing budgets from front to back.
    min_accel: VecDeque<(usize, f64)>,
    min_jerk: VecDeque<(usize, f64)>,
    /// Sliding minima of `A_k + R_k` (see the module docs), increasing from front to back.
    min_entry: VecDeque<(usize, f64)>,
    /// `R` of the next interval to be appended, mm/s².
    ramp_end: f64,
    factor: f64,
    period_s: f64,
    /// The appends since the checkpoint, if one is set ([`Window::rollback`]).
    undo: Option<Checkpoint>,
}

impl Clone for Window {
    /// A copy of the intervals held, without the dropped ones not compacted away yet (the
    /// daemon keeps clones as snapshots).
    fn clone(&self) -> Window {
        Window {
            base: self.base,
            first: self.base,
            nodes: self.nodes[self.base - self.first..].to_vec(),
            stack: self.stack.clone(),
            min_accel: self.min_accel.clone(),
            min_jerk: self.min_jerk.clone(),
            min_entry: self.min_entry.clone(),
            ramp_end: self.ramp_end,
            factor: self.factor,
            period_s: self.period_s,
            undo: self.undo.clone(),
        }
    }
}

impl Window {
    /// An empty window with feed override `factor` for a planner stepping at `period_s`.
    pub fn new(factor: f64, period_s: f64) -> Window {
        Window {
            base: 0,
            first: 0,
            nodes: Vec::new(),
            stack: Vec::new(),
            min_accel: VecDeque::new(),
            min_jerk: VecDeque::new(),
            min_entry: VecDeque::new(),
            ramp_end: 0.0,
            factor,
            period_s,
            undo: None,
        }
    }

    fn node(&self, idx: usize) -> &Node {
        &self.nodes[idx - self.first]
    }

    fn node_mut(&mut self, idx: usize) -> &mut Node {
        &mut self.nodes[idx - self.first]
    }

    /// Global index one past the last interval.
    pub fn end(&self) -> usize {
        self.first + self.nodes.len()
    }

    /// Global index of the first interval held.
    pub fn base(&self) -> usize {
        self.base
    }

    /// Interval `idx` (global index).
    pub fn get(&self, idx: usize) -> &Interval {
        &self.node(idx).iv
    }

    /// Ceiling of interval `idx` under the current override, mm/s.
    pub fn ceiling(&self, idx: usize) -> f64 {
        self.node(idx).ceil
    }

    /// The next interval after `idx` with a lower ceiling, or [`END`].
    pub fn next_lower(&self, idx: usize) -> usize {
        self.node(idx).next_lower
    }

    /// True when leaving interval `idx` at its ceiling with zero acceleration is enough to
    /// meet the ceiling of its next lower interval (which then never needs its own check).
    pub fn dominates_next(&self, idx: usize) -> bool {
        self.node(idx).dominated
    }

    /// Smallest tangential (acceleration, jerk) over `idx` up to its next lower interval (or the
    /// window end).
    #[inline]
    pub fn range_budget(&self, idx: usize) -> (f64, f64) {
        let r = self.node(idx).range;
        if r.0.is_nan() {
            self.stack_range_budget(idx)
        } else {
            r
        }
    }

    /// [`Window::range_budget`] of an interval still on the stack (no next lower one yet).
    #[cold]
    fn stack_range_budget(&self, idx: usize) -> (f64, f64) {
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
        let b = self.node(idx).between;
        if !b.is_nan() {
            return b;
        }
        // Still on the stack: the entry above it holds the lowest ceiling after it.
        let pos = self.stack.partition_point(|e| e.idx <= idx);
        self.stack
            .get(pos)
            .map_or(f64::INFINITY, |e| self.node(e.idx).ceil)
    }

    /// Largest |acceleration| at the start of interval `idx` from which every later interval's
    /// acceleration limit can be met with the jerk available, mm/s².
    pub fn accel_entry(&self, idx: usize) -> f64 {
        let node = self.node(idx);
        let first_after = self.min_entry.partition_point(|e| e.0 < idx);
        let ahead = self
            .min_entry
            .get(first_after)
            .map_or(f64::INFINITY, |e| e.1);
        node.iv.accel_mm_s2.min(ahead - node.ramp_before)
    }

    /// Appends an interval.
    pub fn push(&mut self, iv: Interval) {
        self.nodes.push(Node {
            iv,
            ceil: iv.ceiling(self.factor),
            next_lower: END,
            range: (f64::NAN, f64::NAN),
            between: f64::NAN,
            ramp_before: self.ramp_end,
            dominated: false,
        });
        self.log(Change::Appended);
        let x = self.end() - 1;
        self.push_minimum(Minimum::Accel, x, iv.accel_mm_s2);
        self.push_minimum(Minimum::Jerk, x, iv.jerk_mm_s3);
        self.push_minimum(Minimum::Entry, x, iv.accel_mm_s2 + self.ramp_end);
        self.ramp_end += ramp(&iv);
        self.link(x);
    }

    fn link(&mut self, x: usize) {
        let c = self.node(x).ceil;
        let x_s0 = self.node(x).iv.s0;
        let (mut ra, mut rj) = (f64::INFINITY, f64::INFINITY);
        // Stack entries have increasing ceilings and everything between two neighbours was
        // undercut by the upper one: the lowest ceiling between a popped entry and `x` is that
        // of the entry popped just before it.
        let mut above = f64::INFINITY;
        while let Some(top) = self.stack.last().copied() {
            if self.node(top.idx).ceil < c {
                break;
            }
            ra = ra.min(top.a);
            rj = rj.min(top.j);
            let period_s = self.period_s;
            let k = self.node_mut(top.idx);
            k.next_lower = x;
            k.range = (ra, rj);
            // Robust to entering k at its ceiling still accelerating at its limit, and to the
            // one-period margin the planner keeps.
            let gap = x_s0 - k.iv.s0 - c * period_s;
            let entry = k.iv.accel_mm_s2.min(ra);
            k.dominated = brake_distance(k.ceil, entry, c, ra, rj) <= gap;
            k.between = above;
            above = k.ceil;
            self.stack.pop();
            self.log(Change::Popped(top));
        }
        if let Some(top) = self.stack.last_mut() {
            let old = *top;
            top.a = top.a.min(ra);
            top.j = top.j.min(rj);
            self.log(Change::TopBudgets(old));
        }
        let iv = self.node(x).iv;
        self.stack.push(Entry {
            idx: x,
            a: iv.accel_mm_s2,
            j: iv.jerk_mm_s3,
        });
        self.log(Change::Stacked);
    }

    /// Drops intervals before global index `idx`.
    pub fn release_before(&mut self, idx: usize) {
        let idx = idx.min(self.end());
        while self.base < idx {
            if self.stack.first().is_some_and(|e| e.idx == self.base) {
                self.stack.remove(0);
            }
            self.base += 1;
        }
        let dropped = self.base - self.first;
        if dropped >= COMPACT_AFTER && 2 * dropped >= self.nodes.len() {
            self.nodes.drain(..dropped);
            self.first = self.base;
        }
        for mins in [&mut self.min_accel, &mut self.min_jerk, &mut self.min_entry] {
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
        if let Some(c) = &mut self.undo {
            c.replayable = false;
        }
        self.stack.clear();
        for x in self.base..self.end() {
            let node = self.node_mut(x);
            node.ceil = node.iv.ceiling(factor);
            node.next_lower = END;
            node.range = (f64::NAN, f64::NAN);
            node.dominated = false;
            node.between = f64::NAN;
            self.link(x);
        }
    }

    /// The sliding-window minima of one kind.
    fn minima(&mut self, kind: Minimum) -> &mut VecDeque<(usize, f64)> {
        match kind {
            Minimum::Accel => &mut self.min_accel,
            Minimum::Jerk => &mut self.min_jerk,
            Minimum::Entry => &mut self.min_entry,
        }
    }

    /// Appends `(idx, value)` to the monotone deque of the minima of `kind`.
    fn push_minimum(&mut self, kind: Minimum, idx: usize, value: f64) {
        while let Some(&entry) = self.minima(kind).back().filter(|e| e.1 >= value) {
            self.minima(kind).pop_back();
            self.log(Change::MinPopped { kind, entry });
        }
        self.minima(kind).push_back((idx, value));
        self.log(Change::MinPushed { kind });
    }

    /// Smallest budgets (acceleration mm/s², jerk mm/s³) over the whole window; infinite
    /// when it is empty.
    pub fn min_budget(&self) -> (f64, f64) {
        let front = |m: &VecDeque<(usize, f64)>| m.front().map_or(f64::INFINITY, |e| e.1);
        (front(&self.min_accel), front(&self.min_jerk))
    }
}
