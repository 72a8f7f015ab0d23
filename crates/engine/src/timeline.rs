//! The lead's timeline: a planner, the ring of pieces it fills for the loop, the journal of
//! its calls and the snapshots a cut replays from (see [`crate::lead`]).

use crate::lead::{Logged, REPLAY_BUDGET, REST_PIECE_S, SNAPSHOT_MAX_S, SNAPSHOT_MIN_S, apply};
use contour_gcode::command::Axes;
use contour_interp::{Feeder, Piece};
use contour_plan::lookahead::{PlanError, Planner};
use std::collections::VecDeque;
use std::time::{Duration, Instant};

/// One `next_piece` call of the planner.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Call {
    /// Log position given to the planner before the call.
    pub(crate) inputs: u64,
    /// The earliest start set before the call, s.
    pub(crate) earliest_s: Option<f64>,
    /// End of the piece returned, s (`None`: none was).
    pub(crate) piece_end_s: Option<f64>,
}

/// The planner as it was before a call.
#[derive(Clone)]
pub(crate) struct Snapshot {
    pub(crate) planner: Planner,
    /// Index of the call it was taken before.
    pub(crate) call: u64,
    /// Log position given to it.
    pub(crate) consumed: u64,
    /// End of the last piece it had handed out, s.
    pub(crate) at_s: f64,
}

/// A ring of pieces and what was pushed into it.
pub(crate) struct Ring {
    /// The epoch of the tail offer that brought it (0: the program's first ring).
    pub(crate) epoch: u64,
    pub(crate) feeder: Feeder,
    /// End of the last piece queued (at rest or not), s.
    pub(crate) queued_s: f64,
    /// End of the last piece the planner made, s.
    pub(crate) motion_s: f64,
    /// That piece, for the position pieces at rest hold.
    pub(crate) last: Option<Piece>,
    /// The end of the program is queued.
    pub(crate) ended: bool,
}

impl Ring {
    /// Queues a piece; waits should the ring be full (the caller checks for a free slot).
    pub(crate) fn push(&mut self, piece: Piece, at_rest: bool) {
        self.queued_s = piece.t1_s;
        if !at_rest {
            self.motion_s = piece.t1_s;
            self.last = Some(piece.clone());
        }
        let mut piece = piece;
        while let Err(back) = self.feeder.push(piece) {
            piece = back;
            std::thread::sleep(Duration::from_millis(1));
        }
    }

    /// A piece at rest where the last piece ended, from the end of the queue for `dur_s`.
    pub(crate) fn rest_piece(&self, dur_s: f64) -> Option<Piece> {
        let last = self.last.as_ref()?;
        let (s, _, _) = last.state_at(last.t1_s);
        Some(Piece {
            segment: last.segment.clone(),
            t0_s: self.queued_s,
            t1_s: self.queued_s + dur_s,
            s0_mm: s.clamp(0.0, last.segment.curve.length()),
            v0_mm_s: 0.0,
            a0_mm_s2: 0.0,
            jerk_mm_s3: 0.0,
            stops_at_end: last.stops_at_end,
            io: None,
        })
    }

    /// Queues pieces at rest up to `until_s` (as many as there are free slots).
    pub(crate) fn pad_rest(&mut self, until_s: f64) {
        while self.queued_s < until_s && self.feeder.free_slots() > 0 {
            let Some(p) = self.rest_piece(REST_PIECE_S) else {
                return;
            };
            self.push(p, true);
        }
    }

    /// Queues the end of the program; false when the ring is full.
    pub(crate) fn end(&mut self) -> bool {
        if !self.ended {
            self.ended = self.feeder.end().is_ok();
        }
        self.ended
    }

    /// Where the motion stands at the end of the queue.
    pub(crate) fn end_position(&self) -> Option<Axes> {
        self.last.as_ref().map(|p| p.sample(p.t1_s).position)
    }
}

/// A planner, the ring it fills, and its journal (see the module docs).
pub(crate) struct Timeline {
    pub(crate) planner: Planner,
    /// Log position given to the planner.
    pub(crate) consumed: u64,
    pub(crate) calls: VecDeque<Call>,
    /// Index of `calls[0]`.
    pub(crate) calls_base: u64,
    /// Never empty: the oldest is where a replay can start.
    pub(crate) snapshots: VecDeque<Snapshot>,
    pub(crate) ring: Ring,
    /// The planner's last call returned no piece.
    pub(crate) drained: bool,
    /// It did, and the planner is not done: the ring is padded at rest.
    pub(crate) resting: bool,
    /// Planning time (inputs and calls) since the last snapshot.
    pub(crate) work: Duration,
}

impl Timeline {
    /// A timeline whose planner starts here (`call` is the index of its next call).
    pub(crate) fn new(planner: Planner, consumed: u64, call: u64, ring: Ring) -> Timeline {
        let at_s = ring.queued_s;
        Timeline {
            snapshots: VecDeque::from([Snapshot {
                planner: planner.clone(),
                call,
                consumed,
                at_s,
            }]),
            planner,
            consumed,
            calls: VecDeque::new(),
            calls_base: call,
            ring,
            drained: false,
            resting: false,
            work: Duration::ZERO,
        }
    }

    pub(crate) fn next_call(&self) -> u64 {
        self.calls_base + self.calls.len() as u64
    }

    /// The planner's next piece, journaled; a snapshot follows when one is due.
    pub(crate) fn call(&mut self, earliest_s: Option<f64>) -> Option<Piece> {
        if let Some(e) = earliest_s {
            self.planner.set_earliest_start(e);
        }
        let started = Instant::now();
        let piece = self.planner.next_piece();
        self.work += started.elapsed();
        self.drained = piece.is_none();
        self.calls.push_back(Call {
            inputs: self.consumed,
            earliest_s,
            piece_end_s: piece.as_ref().map(|p| p.t1_s),
        });
        if let Some(p) = &piece {
            let last = self.snapshots.back().map_or(f64::NEG_INFINITY, |s| s.at_s);
            let since = p.t1_s - last;
            if since >= SNAPSHOT_MIN_S && (self.work >= REPLAY_BUDGET || since >= SNAPSHOT_MAX_S) {
                self.work = Duration::ZERO;
                self.snapshots.push_back(Snapshot {
                    planner: self.planner.clone(),
                    call: self.next_call(),
                    consumed: self.consumed,
                    at_s: p.t1_s,
                });
            }
        }
        piece
    }

    /// Gives the planner the logged inputs it wants and `log` (whose first entry is input
    /// `log_base`) has; the error of the first one it refuses.
    pub(crate) fn take_from(&mut self, log: &VecDeque<Logged>, log_base: u64) -> Option<PlanError> {
        let started = Instant::now();
        let mut error = None;
        while self.planner.wants_input() && self.consumed < log_base + log.len() as u64 {
            let item = &log[(self.consumed - log_base) as usize];
            self.consumed += 1;
            if let Err(e) = apply(&mut self.planner, item) {
                error.get_or_insert(e);
            }
        }
        self.work += started.elapsed();
        error
    }

    /// Plans and queues the next piece; when there is none, the timeline rests.
    pub(crate) fn step(&mut self, earliest_s: Option<f64>) {
        match self.call(earliest_s) {
            Some(p) => self.ring.push(p, false),
            None => self.resting = !self.planner.done(),
        }
    }

    /// Starts the journal afresh from the planner as it is (after a change the journal does
    /// not record).
    pub(crate) fn restart_journal(&mut self) {
        let call = self.next_call();
        self.calls.clear();
        self.calls_base = call;
        self.snapshots.clear();
        self.work = Duration::ZERO;
        self.snapshots.push_back(Snapshot {
            planner: self.planner.clone(),
            call,
            consumed: self.consumed,
            at_s: self.ring.queued_s,
        });
    }

    /// Drops the snapshots (and calls) no cut after `present_s` can start from.
    pub(crate) fn prune(&mut self, present_s: f64) {
        while self.snapshots.len() >= 2 && self.snapshots[1].at_s <= present_s {
            self.snapshots.pop_front();
        }
        let first = self.snapshots[0].call;
        while self.calls_base < first && !self.calls.is_empty() {
            self.calls.pop_front();
            self.calls_base += 1;
        }
    }
}
