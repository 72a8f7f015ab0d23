//! Taking back the intervals appended since a checkpoint, so that the planner can replace the
//! end of the last segment once it knows what follows it (the zone of a curvature step at the
//! junction). While a checkpoint is set, every change an append makes is logged with what it
//! overwrote, and a rollback undoes the changes newest first: the window is then exactly as
//! it was at the checkpoint, except for what releases dropped meanwhile (changes to dropped
//! intervals are not undone). An override rebuilds the chain, after which a rollback
//! rebuilds the window's structures from its intervals instead.

use super::{END, Entry, Minimum, Window};
use alloc::vec::Vec;

/// One change an append made to the window.
#[derive(Debug, Clone, Copy)]
pub(super) enum Change {
    /// An interval appended.
    Appended,
    /// An entry pushed on the stack.
    Stacked,
    /// An entry popped from the stack (its interval's links were then set).
    Popped(Entry),
    /// The budgets of the stack's top entry before they were lowered.
    TopBudgets(Entry),
    /// An entry dropped from the back of the minima of `kind`.
    MinPopped { kind: Minimum, entry: (usize, f64) },
    /// An entry appended to the back of those minima.
    MinPushed { kind: Minimum },
}

/// The changes made since the checkpoint.
#[derive(Debug, Clone)]
pub(super) struct Checkpoint {
    /// Global index of the first interval appended after it.
    pub(super) at: usize,
    pub(super) log: Vec<Change>,
    /// False once an override rebuilt the chain: the log no longer applies.
    pub(super) replayable: bool,
}

impl Window {
    /// Starts logging appends: [`Window::rollback`] takes back every interval appended from
    /// now on. Forgets an earlier checkpoint.
    pub fn checkpoint(&mut self) {
        self.undo = Some(Checkpoint {
            at: self.end(),
            log: Vec::new(),
            replayable: true,
        });
    }

    /// Forgets the checkpoint: appends are no longer logged.
    pub fn clear_checkpoint(&mut self) {
        self.undo = None;
    }

    /// Global index of the first interval appended since the checkpoint, if one is set.
    pub fn checkpoint_at(&self) -> Option<usize> {
        self.undo.as_ref().map(|c| c.at)
    }

    /// Records a change when a checkpoint is set.
    pub(super) fn log(&mut self, change: Change) {
        if let Some(c) = &mut self.undo {
            c.log.push(change);
        }
    }

    /// Takes back every interval appended since the checkpoint and clears it. Returns false
    /// (and changes nothing) when there is no checkpoint or a release has dropped intervals
    /// appended after it.
    pub fn rollback(&mut self) -> bool {
        match &self.undo {
            Some(c) if c.at >= self.base => {}
            _ => return false,
        }
        let Some(c) = self.undo.take() else {
            return false;
        };
        if c.replayable {
            for change in c.log.into_iter().rev() {
                self.undo_change(change);
            }
        } else {
            self.rebuild_until(c.at);
        }
        true
    }

    fn undo_change(&mut self, change: Change) {
        match change {
            Change::Appended => {
                if let Some(node) = self.nodes.pop() {
                    self.ramp_end = node.ramp_before;
                }
            }
            Change::Stacked => {
                self.stack.pop();
            }
            Change::Popped(entry) => {
                if entry.idx >= self.base {
                    let node = self.node_mut(entry.idx);
                    node.next_lower = END;
                    node.range = (f64::NAN, f64::NAN);
                    node.between = f64::NAN;
                    node.dominated = false;
                    self.stack.push(entry);
                }
            }
            Change::TopBudgets(old) => {
                if let Some(top) = self.stack.last_mut().filter(|t| t.idx == old.idx) {
                    *top = old;
                }
            }
            Change::MinPopped { kind, entry } => {
                if entry.0 >= self.base {
                    self.minima(kind).push_back(entry);
                }
            }
            Change::MinPushed { kind } => {
                self.minima(kind).pop_back();
            }
        }
    }

    /// Drops the intervals from global index `at` on and rebuilds the chain, the acceleration
    /// entries and the minima from the intervals left.
    fn rebuild_until(&mut self, at: usize) {
        if at < self.end() {
            self.ramp_end = self.node(at).ramp_before;
        }
        self.nodes.truncate(at - self.first);
        self.min_accel.clear();
        self.min_jerk.clear();
        self.min_entry.clear();
        for x in self.base..self.end() {
            let node = self.node(x);
            let (iv, ramp_before) = (node.iv, node.ramp_before);
            self.push_minimum(Minimum::Accel, x, iv.accel_mm_s2);
            self.push_minimum(Minimum::Jerk, x, iv.jerk_mm_s3);
            self.push_minimum(Minimum::Entry, x, iv.accel_mm_s2 + ramp_before);
        }
        self.set_factor(self.factor);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ceiling::Interval;
    use alloc::string::String;
    use alloc::{format, vec};
    use proptest::prelude::*;

    /// Intervals from (length mm, ceiling mm/s, acceleration and jerk budgets): zero lengths
    /// are point caps, as the planner pushes them.
    fn intervals(raw: &[(f64, f64, f64, f64)]) -> Vec<Interval> {
        let mut s = 0.0;
        raw.iter()
            .map(|&(len, c, a, j)| {
                let iv = Interval {
                    s0: s,
                    s1: s + len,
                    geometric_mm_s: c,
                    feed_mm_s: 80.0,
                    rapid: len == 0.0,
                    accel_mm_s2: if len == 0.0 { f64::INFINITY } else { a },
                    jerk_mm_s3: if len == 0.0 { f64::INFINITY } else { j },
                    budget_mm_s: c.max(1.0),
                };
                s += len;
                iv
            })
            .collect()
    }

    fn raw() -> impl Strategy<Value = (f64, f64, f64, f64)> {
        (
            prop_oneof![1 => Just(0.0), 4 => 0.001..2.0f64],
            prop_oneof![1 => Just(0.0), 6 => 1.0..200.0f64],
            100.0..5000.0f64,
            1e3..1e5f64,
        )
    }

    /// Everything the planner reads from a window, per interval and over the whole.
    fn view(w: &Window) -> Vec<String> {
        let mut out = vec![format!("{} {} {:?}", w.base(), w.end(), w.min_budget())];
        for i in w.base()..w.end() {
            out.push(format!(
                "{i}: {} {} {:?} {} {} {}",
                w.ceiling(i),
                w.next_lower(i),
                w.range_budget(i),
                w.between_ceiling(i),
                w.accel_entry(i),
                w.dominates_next(i)
            ));
        }
        out
    }

    proptest! {
        /// A rollback leaves the window as if the intervals after the checkpoint had never
        /// been appended, with releases and an override in between.
        #[test]
        fn a_rollback_takes_back_what_followed_the_checkpoint(
            before in prop::collection::vec(raw(), 1..40),
            after in prop::collection::vec(raw(), 1..40),
            release in 0.0..1.0f64,
            factor in prop::option::of(0.1..2.0f64),
        ) {
            let (kept, taken) = (intervals(&before), intervals(&[before.clone(), after].concat()));
            let mut reference = Window::new(1.0, 125e-6);
            let mut w = Window::new(1.0, 125e-6);
            for iv in &kept {
                reference.push(*iv);
                w.push(*iv);
            }
            w.checkpoint();
            for iv in &taken[kept.len()..] {
                w.push(*iv);
            }
            let at = (release * kept.len() as f64) as usize;
            reference.release_before(at);
            w.release_before(at);
            if let Some(f) = factor {
                reference.set_factor(f);
                w.set_factor(f);
            }
            prop_assert!(w.rollback());
            prop_assert_eq!(w.checkpoint_at(), None);
            prop_assert_eq!(view(&w), view(&reference));
            // The window goes on as the reference does.
            for iv in &taken[kept.len()..] {
                reference.push(*iv);
                w.push(*iv);
            }
            prop_assert_eq!(view(&w), view(&reference));
        }
    }

    proptest! {
        /// Each acceleration entry is the backward recursion's
        /// `a_eff[i] = min(A_i, a_eff[i+1] + J_i ℓ_i / c_i)` over the intervals held, after
        /// releases too.
        #[test]
        fn the_acceleration_entry_is_the_backward_recursion(
            raw in prop::collection::vec(raw(), 1..200),
            release in 0.0..1.0f64,
        ) {
            let ivs = intervals(&raw);
            let mut w = Window::new(1.0, 125e-6);
            for iv in &ivs {
                w.push(*iv);
            }
            w.release_before((release * ivs.len() as f64) as usize);
            let mut next = f64::INFINITY;
            for i in (w.base()..w.end()).rev() {
                let iv = &ivs[i];
                let expected = iv.accel_mm_s2.min(next + super::super::ramp(iv));
                let got = w.accel_entry(i);
                prop_assert!(
                    (got - expected).abs() <= 1e-9 * expected.abs().max(1.0) || got == expected,
                    "interval {}: {} against {}", i, got, expected
                );
                next = expected;
            }
        }
    }

    /// 4 000 tiny intervals after a checkpoint, each with a lower acceleration budget than
    /// the one before, lower the acceleration entries of all before them: the log holds a
    /// bounded number of changes per append (logging every lowering took 24 million changes,
    /// gigabytes on a real path of 80 000).
    #[test]
    fn the_log_grows_with_the_intervals_not_with_their_lowerings() {
        let n = 4000;
        let raw: Vec<_> = (0..2 * n)
            .map(|k| (1e-5, 5.0, 5000.0 - k as f64 * 0.5, 1e3))
            .collect();
        let ivs = intervals(&raw);
        let mut w = Window::new(1.0, 125e-6);
        for iv in &ivs[..n] {
            w.push(*iv);
        }
        w.checkpoint();
        for iv in &ivs[n..] {
            w.push(*iv);
        }
        let logged = w.undo.as_ref().map_or(0, |c| c.log.len());
        assert!(logged <= 12 * n, "{logged} changes logged");
        assert!(
            w.accel_entry(0) < 5000.0 - 0.5 * n as f64,
            "{}",
            w.accel_entry(0)
        );
    }

    #[test]
    fn no_rollback_without_a_checkpoint_or_past_a_release() {
        let ivs = intervals(&[(1.0, 50.0, 1e3, 1e4); 4]);
        let mut w = Window::new(1.0, 125e-6);
        w.push(ivs[0]);
        assert!(!w.rollback());
        w.checkpoint();
        for iv in &ivs[1..] {
            w.push(*iv);
        }
        w.release_before(3);
        assert!(!w.rollback());
        assert_eq!(w.end(), 4);
    }
}
