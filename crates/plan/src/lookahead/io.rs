//! I/O events in the planner: each waits for the first piece that starts after the path and
//! the dwells received before it, and rides on that piece ([`Piece::io`]); M66 waits are
//! resolved against the simulated inputs when the motion reaches them.

use super::Planner;
use super::state::Dwell;
use crate::io::{Inputs, IoEvent, Wait};
use contour_gcode::command::Input;

/// Longest piece at rest of a wait, s.
const WAIT_PIECE_S: f64 = 0.01;
/// A wait this close to its end (s) has ended.
const END_SLACK_S: f64 = 1e-9;

/// The wait in progress.
#[derive(Debug, Clone, Copy)]
pub(super) struct Waiting {
    wait: Wait,
    /// When the motion reached it, s.
    start_s: f64,
}
use crate::piece::Piece;
use alloc::sync::Arc;
use alloc::vec::Vec;

/// An event waiting for its piece.
#[derive(Debug, Clone, Copy)]
pub(super) struct Mark {
    /// Segments received before the event (the global index of the one after it).
    seg: usize,
    /// Dwells and waits received before it.
    dwells: usize,
    event: IoEvent,
    /// The result of a wait not yet reached (its value is not known).
    unresolved: bool,
}

impl Planner {
    /// An I/O event after everything received so far.
    pub fn push_io(&mut self, event: IoEvent) {
        self.push_mark(event, false);
    }

    /// An M66 wait at the end of the path received so far, after an exact stop. Its result
    /// is an event at the first piece after it.
    pub fn push_wait(&mut self, wait: Wait) {
        self.stop_at_end = true;
        self.dwells.push_back(Dwell {
            at: self.path_end,
            seconds: 0.0,
            wait: Some(wait),
        });
        self.dwells_pushed += 1;
        self.push_mark(wait.result(f64::NAN), true);
    }

    /// The simulated inputs waits are resolved against (all 0 unless set).
    pub fn set_inputs(&mut self, inputs: Arc<Inputs>) {
        self.inputs = inputs;
    }

    fn push_mark(&mut self, event: IoEvent, unresolved: bool) {
        self.marks.push_back(Mark {
            seg: self.seg_base + self.segs.len(),
            dwells: self.dwells_pushed,
            event,
            unresolved,
        });
    }

    /// From now on, `input` has `value` (the daemon's `INPUT`): a wait in progress or
    /// reached later sees it.
    pub fn set_input(&mut self, input: Input, value: f64) {
        Arc::make_mut(&mut self.inputs).set(input, value, self.t);
    }

    /// The motion has reached a wait, at rest.
    pub(super) fn begin_wait(&mut self, wait: Wait) {
        self.waiting = Some(Waiting {
            wait,
            start_s: self.t,
        });
        self.wait_step();
    }

    /// One step of the wait in progress: at most [`WAIT_PIECE_S`] at rest, so that an
    /// input set while waiting ends it within that, or its end (its result set).
    pub(super) fn wait_step(&mut self) {
        let Some(w) = self.waiting else {
            return;
        };
        let r = self.inputs.resolve(&w.wait, w.start_s);
        let left = w.start_s + r.seconds - self.t;
        if left > END_SLACK_S {
            self.rest_for(left.min(WAIT_PIECE_S));
            return;
        }
        if let Some(m) = self.marks.iter_mut().find(|m| m.unresolved) {
            m.event.value = r.value;
            m.unresolved = false;
        }
        self.waiting = None;
        self.dwells_done += 1;
    }

    /// True when an event is due at a piece that starts having reached `reached` segments.
    pub(super) fn io_due(&self, reached: usize) -> bool {
        self.marks
            .front()
            .is_some_and(|m| m.seg <= reached && m.dwells <= self.dwells_done && !m.unresolved)
    }

    /// The events due at a piece that starts having reached `reached` segments, taken.
    pub(super) fn take_io(&mut self, reached: usize) -> Option<Arc<[IoEvent]>> {
        if !self.io_due(reached) {
            return None;
        }
        let mut due = Vec::new();
        while self.io_due(reached) {
            due.extend(self.marks.pop_front().map(|m| m.event));
        }
        Some(due.into())
    }

    /// At the end of the program, events still waiting (after the last move, or
    /// synchronised ones with no move after them) go out on a rest of one period.
    pub(super) fn trailing_io(&mut self) {
        let at_rest = self.v == 0.0 && self.a == 0.0 && self.s >= self.path_end;
        if self.marks.is_empty() || !self.finished || self.aborted || !at_rest {
            return;
        }
        if self.segs.is_empty() || !self.dwells.is_empty() || self.waiting.is_some() {
            return;
        }
        self.dwells_done = self.dwells_pushed;
        let period = self.m.period_s;
        self.rest_for(period);
        if let Some(p) = self.out.back_mut() {
            let mut all: Vec<IoEvent> = p.io.iter().flat_map(|e| e.iter().copied()).collect();
            all.extend(self.marks.drain(..).map(|m| m.event));
            p.io = Some(all.into());
        }
    }
}

impl Piece {
    /// The I/O events of the piece (taking effect at its first setpoint).
    pub fn io_events(&self) -> &[IoEvent] {
        self.io.as_deref().unwrap_or(&[])
    }
}
