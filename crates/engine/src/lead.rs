//! The retractable lead: the motion queued ahead of the real-time loop, which a control
//! request can cut a few milliseconds after the loop's present.
//!
//! The motion thread keeps a deep lead in the ring (robust against a planner thread that is
//! briefly late), yet a feed hold, an override or an abort acts within [`CUT_MARGIN_S`] and a
//! piece or two of motion. It works on a [`Timeline`]: the planner, the ring it fills, and a
//! *journal* of the planner's calls (what it had received and the earliest start it was given
//! before each `next_piece`, and the end of the piece it returned), with a *snapshot* (a
//! clone of the planner) every [`SNAPSHOT_MIN_S`] to [`SNAPSHOT_MAX_S`] of motion: the next
//! one is taken once replaying from the last would cost [`REPLAY_BUDGET`] (the planning time
//! the timeline itself spent since, which is what a replay repeats), so that cheap motion
//! (long moves) keeps few clones and expensive motion (dense CAM code, a slow build) keeps a
//! replay short. The inputs pushed since the oldest snapshot are kept in a log (shared
//! segments), so that they can be pushed again.
//!
//! A control request ([`Lead::control`]):
//!
//! 1. picks the boundary: the first journaled piece that ends at or after the loop's present
//!    plus [`CUT_MARGIN_S`]; that piece stays, what follows it is replaced;
//! 2. replays the journal from the latest snapshot before it up to that piece: the planner
//!    is deterministic, so the replayed planner is the queued motion's, bit for bit;
//! 3. applies the control and plans a replacement tail into a fresh ring, [`PREFILL_S`] past
//!    the boundary;
//! 4. offers the tail to the loop at the boundary's cycle ([`crate::switch`]); when the loop
//!    has already passed it, the tail is dropped and the next boundary is tried (the replay
//!    goes on from where it stopped). Once accepted, the tail's timeline becomes the live
//!    one;
//! 5. once the control is answered, the tail is planned on from the log at once, to the
//!    usual depth ([`Lead::refill`]): handed over with [`PREFILL_S`] of motion past the cut,
//!    it would otherwise depend on the motion thread's next wake-ups to be topped up.
//!
//! The control takes effect where the replayed planner's own time stands (it plans a piece or
//! so past the boundary to hand it out): the setpoints before that time are the queued ones.
//! When less than the margin is queued (the planner behind), the control goes to the live
//! planner and acts on what it plans next.
//!
//! While the planner has nothing to plan (a hold has stopped the motion, the upload has
//! stalled), the ring is kept filled with pieces at rest, so the loop never starves; the
//! motion that follows (a resume, more input) replaces them from a cut the same way
//! ([`Lead::restart`]), and so does the end of the program ([`Lead::end`]).
//!
//! Memory is bounded by the lead, whatever the length of the program: 5 to 20 snapshots
//! (`LEAD_TARGET_S / SNAPSHOT_MAX_S` to `LEAD_TARGET_S / SNAPSHOT_MIN_S`; a clone holds the
//! planner's window: 50 to 150 kB on the sample programs, 0.5 to 0.9 MB with a full window
//! of dense CAM code), a journal entry per queued piece, and the inputs pushed since the
//! oldest snapshot.

use crate::rt::{Live, Phase};
use crate::switch::{TailPort, TailSource, Verdict, tail_switch};
use crate::timeline::{Call, Ring, Snapshot, Timeline};
use contour_gcode::command::Axes;
use contour_interp::{Piece, channel};
use contour_plan::lookahead::{PlanError, Planner};
use contour_plan::offline::Input;
use contour_plan::path::Segment;
use std::collections::VecDeque;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// A cut (control request, restart from rest, end) is at least this long after the loop's
/// present, s: the time to replay and plan the tail and hand it over, with room for a late
/// wake-up of the motion thread.
pub const CUT_MARGIN_S: f64 = 0.008;
/// A replacement tail is planned at least this far past its cut before it is offered, s.
pub(crate) const PREFILL_S: f64 = 0.01;
/// Least motion between two snapshots of the planner, s.
pub(crate) const SNAPSHOT_MIN_S: f64 = 0.025;
/// Most motion between two snapshots of the planner, s: a replay covers at most this much.
pub(crate) const SNAPSHOT_MAX_S: f64 = 0.1;
/// Planning time after which the next snapshot is due (once [`SNAPSHOT_MIN_S`] of motion
/// has passed): about what a replay from the last one costs, a small part of
/// [`CUT_MARGIN_S`].
pub(crate) const REPLAY_BUDGET: Duration = Duration::from_micros(1500);
/// Length of the pieces at rest queued while the planner has nothing to plan, s.
pub(crate) const REST_PIECE_S: f64 = 0.01;
/// Boundaries tried for one control request before it goes to the live planner.
const CUT_ATTEMPTS: usize = 4;

/// One planner input as the log keeps it.
#[derive(Debug, Clone)]
pub enum Logged {
    /// A segment (shared with the planners that hold it).
    Segment(Arc<Segment>),
    /// An exact stop.
    Stop,
    /// An exact stop and a dwell, s.
    Dwell(f64),
    /// An I/O event.
    Io(contour_plan::io::IoEvent),
    /// An exact stop and an M66 wait.
    Wait(contour_plan::io::Wait),
    /// The input is over.
    Finish,
}

impl From<Input> for Logged {
    fn from(i: Input) -> Logged {
        match i {
            Input::Segment(s) => Logged::Segment(Arc::new(s)),
            Input::Stop => Logged::Stop,
            Input::Dwell(s) => Logged::Dwell(s),
            Input::Io(e) => Logged::Io(e),
            Input::Wait(w) => Logged::Wait(w),
        }
    }
}

/// Gives one input to a planner.
pub(crate) fn apply(p: &mut Planner, item: &Logged) -> Result<(), PlanError> {
    match item {
        Logged::Segment(s) => return p.push_shared_segment(s.clone()),
        Logged::Stop => p.push_stop(),
        Logged::Dwell(s) => p.push_dwell(*s),
        Logged::Io(e) => p.push_io(*e),
        Logged::Wait(w) => p.push_wait(*w),
        Logged::Finish => p.finish(),
    }
    Ok(())
}

/// The first cycle `k` whose time `k as f64 * period_s` (the sampling rule) is at or after
/// `t_s`.
pub fn first_cycle_at(t_s: f64, period_s: f64) -> u64 {
    let mut k = (t_s / period_s).ceil().max(0.0) as u64;
    while k > 0 && (k - 1) as f64 * period_s >= t_s {
        k -= 1;
    }
    while (k as f64 * period_s) < t_s {
        k += 1;
    }
    k
}

/// A planner replayed from a snapshot along the journal.
pub(crate) struct Replay {
    pub(crate) planner: Planner,
    /// Log position given to it.
    pub(crate) consumed: u64,
    /// Index of the next call to replay.
    pub(crate) call: u64,
    /// The piece the last replayed call returned.
    pub(crate) last: Option<Piece>,
}

impl Replay {
    /// A replay starting where `snap` was taken.
    pub(crate) fn from_snapshot(snap: &Snapshot) -> Replay {
        Replay {
            planner: snap.planner.clone(),
            consumed: snap.consumed,
            call: snap.call,
            last: None,
        }
    }

    /// Replays the journaled calls of `line` up to call `through` (included), giving the
    /// planner the inputs of `log` (whose first entry is input `log_base`) each call had
    /// been given; returns the calls replayed.
    pub(crate) fn run_through(
        &mut self,
        line: &Timeline,
        log: &VecDeque<Logged>,
        log_base: u64,
        through: u64,
    ) -> u64 {
        let from = self.call;
        while self.call <= through {
            let call = line.calls[(self.call - line.calls_base) as usize];
            while self.consumed < call.inputs {
                let item = &log[(self.consumed - log_base) as usize];
                // The live planner met (and reported) the same errors.
                let _ = apply(&mut self.planner, item);
                self.consumed += 1;
            }
            if let Some(e) = call.earliest_s {
                self.planner.set_earliest_start(e);
            }
            self.last = self.planner.next_piece();
            self.call += 1;
        }
        self.call - from
    }
}

/// When a control acts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Effect {
    /// The loop's cycle count when the request was handled.
    pub request_cycle: u64,
    /// The first cycle planned with the control in force.
    pub cycle: u64,
    /// Its time, s.
    pub t_s: f64,
    /// The piece boundary the queued motion was cut at, s: the setpoints of the cycles
    /// before the first at or after it are the queued ones. `None` when the live planner
    /// took the control (less than the cut margin was queued).
    pub cut_s: Option<f64>,
}

/// A cut whose tail took over.
struct Cut {
    /// The boundary, s.
    cut_s: f64,
    /// Where the control takes effect, s.
    effect_s: f64,
}

/// What the last cut did, for status: how deep the queue was once it was handed over.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CutStats {
    /// Cuts made (tails the loop accepted for a control or a restart).
    pub cuts: u64,
    /// `next_piece` calls replayed for the last control's cut.
    pub replayed_calls: u64,
    /// Wall-clock time the last control took to replay, plan and hand over its tail, µs
    /// (for diagnosis: the cut margin must cover it).
    pub control_us: u64,
    /// Motion queued ahead of the loop's present when the last cut's tail was accepted, s.
    pub handover_ahead_s: f64,
    /// Motion queued ahead once the tail was planned on after it (to the usual depth), s.
    pub refilled_ahead_s: f64,
}

/// What a timeline replaced by a tail leaves to free: kept only to be dropped later.
struct Leftover {
    _planner: Planner,
    _snapshots: VecDeque<Snapshot>,
    _calls: VecDeque<Call>,
}

/// The running program's planning: the live timeline, the input log, the tail switch.
pub struct Lead {
    pub(crate) line: Timeline,
    pub(crate) log: VecDeque<Logged>,
    /// Log position of `log[0]`.
    pub(crate) log_base: u64,
    port: TailPort,
    /// Rings replaced by a tail, kept (their used pieces reclaimed) until the loop hands
    /// their samplers back.
    old: Vec<Ring>,
    period_s: f64,
    capacity: usize,
    live: Arc<Live>,
    /// Log position at the last restart that found nothing to plan.
    tried_restart: Option<u64>,
    /// Log position of the end of the input, once it has arrived.
    finish_at: Option<u64>,
    cut_stats: CutStats,
    /// A tail took over and has not been refilled yet.
    refill_due: bool,
    /// What the timelines replaced by tails left to free (see [`Lead::reclaim`]).
    dropped: Vec<Leftover>,
}

impl Lead {
    /// The lead of a program planned by `planner`, in rings of `capacity` pieces, the machine
    /// standing at `start`. The returned source is what the loop samples.
    pub fn new(
        planner: Planner,
        period_s: f64,
        capacity: usize,
        start: Axes,
        live: Arc<Live>,
    ) -> (Lead, TailSource) {
        let (feeder, sampler) = channel(capacity, period_s, start);
        let (port, source) = tail_switch(sampler);
        let ring = Ring {
            epoch: 0,
            feeder,
            queued_s: 0.0,
            motion_s: 0.0,
            last: None,
            ended: false,
        };
        let lead = Lead {
            line: Timeline::new(planner, 0, 0, ring),
            log: VecDeque::new(),
            log_base: 0,
            port,
            old: Vec::new(),
            period_s,
            capacity,
            live,
            tried_restart: None,
            finish_at: None,
            cut_stats: CutStats::default(),
            refill_due: false,
            dropped: Vec::new(),
        };
        (lead, source)
    }

    /// True when the planner wants an input that has not arrived yet.
    pub fn wants_input(&self) -> bool {
        self.line.planner.wants_input() && self.line.consumed == self.log_end()
    }

    fn log_end(&self) -> u64 {
        self.log_base + self.log.len() as u64
    }

    /// Appends an input that has arrived (call [`Lead::feed`] next).
    pub fn receive(&mut self, item: Logged) {
        if matches!(item, Logged::Finish) {
            self.finish_at.get_or_insert(self.log_end());
        }
        self.log.push_back(item);
    }

    /// True when the program's motion is over: the planner's last call returned no piece,
    /// and it is done or, not `held`, has the whole input (then it has nothing left to plan
    /// and never will: see [`Lead::stalled`]).
    pub fn over(&self, held: bool) -> bool {
        let input_over = self.finish_at.is_some_and(|f| self.line.consumed > f);
        self.line.drained && (self.line.planner.done() || (input_over && !held))
    }

    /// True when the motion is [over](Lead::over) and yet the planner is not done: it came
    /// to rest short of the end of the path (a planner defect; the program ends there rather
    /// than waiting forever).
    pub fn stalled(&self) -> bool {
        self.line.drained && !self.line.planner.done()
    }

    /// Gives the planner the logged inputs it wants; the error of a segment it refuses.
    pub fn feed(&mut self) -> Option<PlanError> {
        self.line.take_from(&self.log, self.log_base)
    }

    /// End of the motion queued (pieces at rest included), s.
    pub fn queued_s(&self) -> f64 {
        self.line.ring.queued_s
    }

    /// End of the last piece the planner made, s.
    pub fn motion_s(&self) -> f64 {
        self.line.ring.motion_s
    }

    /// Free slots in the live ring.
    pub fn free_slots(&self) -> usize {
        self.line.ring.feeder.free_slots()
    }

    /// True while the planner has nothing to plan and the ring is padded at rest.
    pub fn resting(&self) -> bool {
        self.line.resting
    }

    /// True once the end of the program is queued.
    pub fn ended(&self) -> bool {
        self.line.ring.ended
    }

    /// What the last cut did.
    pub fn cut_stats(&self) -> CutStats {
        self.cut_stats
    }

    /// Planner clones kept for cuts (the live timeline's snapshots).
    pub fn snapshots(&self) -> usize {
        self.line.snapshots.len()
    }

    fn present_s(&self) -> f64 {
        self.live.cycles() as f64 * self.period_s
    }

    /// Drops used pieces and the samplers the loop is done with, and what no cut after the
    /// loop's present can need.
    pub fn reclaim(&mut self) {
        self.dropped.clear();
        self.line.ring.feeder.reclaim();
        for ring in &mut self.old {
            ring.feeder.reclaim();
        }
        while let Some(r) = self.port.retired() {
            drop(r.sampler);
            self.old.retain(|ring| ring.epoch != r.epoch);
        }
        let present = self.present_s();
        self.line.prune(present);
        let keep = self.line.snapshots[0].consumed;
        while self.log_base < keep && !self.log.is_empty() {
            self.log.pop_front();
            self.log_base += 1;
        }
    }

    /// Plans and queues the next piece, no piece starting from rest before `earliest_s`.
    pub fn step(&mut self, earliest_s: Option<f64>) {
        self.line.step(earliest_s);
    }

    /// Pads the ring at rest up to `until_s` while resting.
    pub fn pad_rest(&mut self, until_s: f64) {
        if self.line.resting {
            self.line.ring.pad_rest(until_s);
        }
    }

    /// Right after a tail has taken over (a control, a restart): plans on from the log, with
    /// no pause, until the ring holds `depth_s` of motion ahead of the loop's present (or
    /// the planner needs input the log does not have, rests, or is done), so that a late
    /// motion thread cannot starve the loop on the shallow tail (it holds [`PREFILL_S`]
    /// when handed over). `rt_started`: the loop runs (pieces after a standstill start no
    /// earlier than its present plus [`CUT_MARGIN_S`]).
    pub fn refill(&mut self, depth_s: f64, rt_started: bool) {
        if !std::mem::take(&mut self.refill_due) {
            return;
        }
        let present = self.present_s();
        let until = present + depth_s;
        let earliest = rt_started.then_some(present + CUT_MARGIN_S);
        loop {
            // The log's inputs were all given to the planner replaced, which reported their
            // errors.
            let _ = self.feed();
            let line = &mut self.line;
            if line.planner.done() {
                break;
            }
            if line.ring.queued_s >= until || line.ring.feeder.free_slots() == 0 {
                break;
            }
            if line.resting {
                line.ring.pad_rest(until);
                break;
            }
            if self.wants_input() {
                break;
            }
            self.line.step(earliest);
        }
        self.cut_stats.refilled_ahead_s = self.queued_s() - self.present_s();
    }

    /// A fresh ring for a tail that starts at `t_s` after `last` (the piece before the cut),
    /// the machine standing at `start` should it ever starve.
    fn tail_ring(
        &self,
        t_s: f64,
        last: Option<Piece>,
        start: Axes,
    ) -> (Ring, contour_interp::Sampler) {
        let (feeder, sampler) = channel(self.capacity, self.period_s, start);
        let ring = Ring {
            epoch: self.port.next_epoch(),
            feeder,
            queued_s: t_s,
            motion_s: t_s,
            last,
            ended: false,
        };
        (ring, sampler)
    }

    /// Plans a tail [`PREFILL_S`] past its cut at `t_cut_s`, from the log only.
    fn prefill(&self, tail: &mut Timeline, t_cut_s: f64) {
        let until = t_cut_s + PREFILL_S;
        loop {
            // The live planner met (and reported) the same errors.
            let _ = tail.take_from(&self.log, self.log_base);
            if tail.planner.done() {
                tail.ring.end();
                return;
            }
            if tail.ring.queued_s >= until || tail.ring.feeder.free_slots() == 0 {
                return;
            }
            if tail.resting {
                tail.ring.pad_rest(until);
                return;
            }
            tail.step(Some(t_cut_s));
        }
    }

    /// Offers `tail`, whose ring takes over at cycle `k_cut`; true when it did (it is the
    /// live timeline then).
    fn offer(&mut self, tail: Timeline, sampler: contour_interp::Sampler, k_cut: u64) -> bool {
        let live = self.live.clone();
        let verdict = self.port.offer(
            sampler,
            k_cut,
            || live.cycles(),
            || live.phase() == Phase::Running,
        );
        if verdict != Verdict::Accepted {
            return false;
        }
        let Timeline {
            planner,
            snapshots,
            calls,
            ring,
            ..
        } = std::mem::replace(&mut self.line, tail);
        self.old.push(ring);
        // Dropped by the next reclaim, after the refill: freeing a timeline's planner clones
        // takes a while.
        self.dropped.push(Leftover {
            _planner: planner,
            _snapshots: snapshots,
            _calls: calls,
        });
        self.tried_restart = None;
        self.refill_due = true;
        self.cut_stats.cuts += 1;
        self.cut_stats.handover_ahead_s = self.queued_s() - self.present_s();
        self.cut_stats.refilled_ahead_s = self.cut_stats.handover_ahead_s;
        true
    }

    /// Applies a control request (see the module docs) and tells when it acts.
    pub fn control(&mut self, control: impl Fn(&mut Planner)) -> Effect {
        let request_cycle = self.live.cycles();
        let started = Instant::now();
        self.cut_stats.replayed_calls = 0;
        let mut replay = None;
        for _ in 0..CUT_ATTEMPTS {
            let t_min = self.present_s() + CUT_MARGIN_S;
            let Some(effect) = self.try_cut(t_min, &control, &mut replay) else {
                break;
            };
            if let Some(cut) = effect {
                self.cut_stats.control_us = started.elapsed().as_micros() as u64;
                return Effect {
                    request_cycle,
                    cycle: first_cycle_at(cut.effect_s, self.period_s),
                    t_s: cut.effect_s,
                    cut_s: Some(cut.cut_s),
                };
            }
        }
        // Less than the margin is queued (or every boundary was passed): the live planner
        // takes the control for what it plans next.
        control(&mut self.line.planner);
        self.line.restart_journal();
        self.line.drained = false;
        self.tried_restart = None;
        let t_s = self.line.planner.time_s().max(self.present_s());
        Effect {
            request_cycle,
            cycle: first_cycle_at(t_s, self.period_s),
            t_s,
            cut_s: None,
        }
    }

    /// One cut at the first boundary at or after `t_min_s`: `None` when there is no such
    /// boundary, `Some(None)` when the loop passed it, `Some(Some(cut))` when the tail took
    /// over. `replay` carries the replayed planner from one attempt to the next, so
    /// that a retry replays only the calls since the boundary the loop passed.
    fn try_cut(
        &mut self,
        t_min_s: f64,
        control: &impl Fn(&mut Planner),
        replay: &mut Option<Replay>,
    ) -> Option<Option<Cut>> {
        let line = &self.line;
        let b = line
            .calls
            .iter()
            .position(|c| c.piece_end_s.is_some_and(|t| t >= t_min_s))? as u64
            + line.calls_base;
        let mut r = match replay.take() {
            Some(r) if r.call <= b + 1 && r.call >= line.calls_base => r,
            _ => Replay::from_snapshot(line.snapshots.iter().rev().find(|s| s.call <= b)?),
        };
        self.cut_stats.replayed_calls += r.run_through(line, &self.log, self.log_base, b);
        let boundary = r.last.clone()?;
        debug_assert_eq!(
            Some(boundary.t1_s),
            line.calls[(b - line.calls_base) as usize].piece_end_s
        );
        let t_cut = boundary.t1_s;
        let t_effect = r.planner.time_s();
        let mut planner = r.planner.clone();
        control(&mut planner);
        let start = boundary.sample(t_cut).position;
        let (ring, sampler) = self.tail_ring(t_cut, Some(boundary), start);
        let mut tail = Timeline::new(planner, r.consumed, b + 1, ring);
        self.prefill(&mut tail, t_cut);
        let k_cut = first_cycle_at(t_cut, self.period_s);
        if self.offer(tail, sampler, k_cut) {
            return Some(Some(Cut {
                cut_s: t_cut,
                effect_s: t_effect,
            }));
        }
        *replay = Some(r);
        Some(None)
    }

    /// While resting: plans the motion that follows (more input, a resume) when there is any,
    /// replacing the pieces at rest queued after the loop's present plus [`CUT_MARGIN_S`].
    /// Returns the time the motion starts, s.
    pub fn restart(&mut self, rt_started: bool) -> Option<f64> {
        if !self.line.resting || self.tried_restart == Some(self.line.consumed) {
            return None;
        }
        let earliest = rt_started.then(|| self.present_s() + CUT_MARGIN_S);
        let t_start = earliest
            .unwrap_or(0.0)
            .max(self.line.planner.time_s())
            .max(self.line.ring.motion_s);
        if self.line.ring.queued_s <= t_start {
            // Nothing queued past the start: continue in the same ring.
            match self.line.call(Some(t_start)) {
                Some(p) => {
                    self.line.resting = false;
                    let t0 = p.t0_s;
                    self.line.ring.push(p, false);
                    return Some(t0);
                }
                None => {
                    self.tried_restart = Some(self.line.consumed);
                    return None;
                }
            }
        }
        let start = self.line.ring.end_position()?;
        let (ring, sampler) = self.tail_ring(t_start, self.line.ring.last.clone(), start);
        let mut tail = Timeline::new(
            self.line.planner.clone(),
            self.line.consumed,
            self.line.next_call(),
            ring,
        );
        let first = match tail.call(Some(t_start)) {
            Some(p) => p,
            None => {
                // Nothing to plan: the live planner makes the same (idle) call.
                self.line.call(Some(t_start));
                self.tried_restart = Some(self.line.consumed);
                return None;
            }
        };
        let t0 = first.t0_s;
        tail.ring.queued_s = t0;
        tail.ring.push(first, false);
        self.prefill(&mut tail, t0);
        self.offer(tail, sampler, first_cycle_at(t0, self.period_s))
            .then_some(t0)
    }

    /// Queues the end of the program (the planner is done); while resting, the pieces at
    /// rest after the loop's present plus [`CUT_MARGIN_S`] are replaced by the end. False
    /// when it must be tried again (ring full, or the cut passed).
    pub fn end(&mut self) -> bool {
        let t_end = self.present_s() + CUT_MARGIN_S;
        if !self.line.resting || self.line.ring.queued_s <= t_end {
            return self.line.ring.end();
        }
        let Some(start) = self.line.ring.end_position() else {
            return self.line.ring.end();
        };
        let t_end = t_end.max(self.line.ring.motion_s);
        let (mut ring, sampler) = self.tail_ring(t_end, self.line.ring.last.clone(), start);
        // One period at rest so that the last setpoint carries the last piece's line.
        if let Some(p) = ring.rest_piece(self.period_s) {
            ring.push(p, true);
        }
        ring.end();
        let mut tail = Timeline::new(
            self.line.planner.clone(),
            self.line.consumed,
            self.line.next_call(),
            ring,
        );
        tail.resting = true;
        self.offer(tail, sampler, first_cycle_at(t_end, self.period_s))
    }
}
