//! Sampling planned pieces at `t = k·T`, fed through a wait-free ring.
//!
//! # The rings
//!
//! [`channel`] creates two single-producer single-consumer rings:
//!
//! - the *piece ring* (`Feeder` → `Sampler`) of [`Item`]s: pieces in time order, then
//!   [`Item::End`] after the last piece of the program;
//! - the *return ring* (`Sampler` → `Feeder`) of used pieces. A [`Piece`] holds an
//!   `Arc<Segment>`; dropping it may drop the last reference and free the segment's memory (the
//!   NURBS tables, the arc-length table), which must never happen on the real-time thread. The
//!   sampler therefore never drops a piece: it sends it back and the feeder drops it.
//!
//! Both rings are [`rtrb`]: wait-free push and pop (one atomic load and one atomic store,
//! no compare-and-swap loop, no lock, no system call), storage allocated once at construction,
//! `no_std` + alloc, MIT/Apache, maintained and widely used for audio threads, which have the
//! same constraints as an interpolator. crossbeam's channels were rejected because waking a
//! parked receiver takes a mutex.
//!
//! # Why the return ring never overflows
//!
//! The return ring holds two more slots than the piece ring, and [`Feeder::push`] drains it
//! before every push. Every piece in the return ring was popped by the sampler after the last
//! drain, so it was in the piece ring at that drain (at most its capacity) or was the
//! sampler's current piece (one more). Should it overflow anyway (it cannot through this API),
//! the sampler leaks the piece rather than dropping it, and counts it in
//! [`Sampler::lost_returns`].
//!
//! # Sampling rule
//!
//! For cycle `k`, `t = k as f64 * period_s` (from the integer, never accumulated). Pieces with
//! `t1_s <= t` are skipped (and returned); the first piece with `t1_s > t` is sampled with
//! [`Piece::sample`] (pieces are contiguous in time, so it covers `t`; were there a gap, the
//! next piece would be sampled clamped to its start), through [`Piece::sample_with`] and a
//! cursor kept for the current segment, which gives the same setpoint without searching the
//! arc-length table every cycle. When no such piece is in the ring yet (the planner is behind) the cycle
//! is *starved*: the position is held where the last piece ended (or, before any piece, at the
//! start position) with zero velocity and acceleration, and [`FLAG_STARVED`] is set. When the
//! last piece has ended and [`Item::End`] follows it, the cycle is the *end of program*:
//! `last.sample(t)` is output with [`FLAG_END`] (a final piece with `stops_at_end` gives the
//! segment's programmed end point exactly), and every later cycle repeats that position at
//! rest.
//!
//! The time base is never shifted: after starvation, sampling resumes at `k·T` on whatever
//! piece covers it. A planner that may fall behind must end what it has sent with a stop
//! (`stops_at_end`) and start the next pieces at rest where it stopped, or replan from the
//! current time.

use alloc::sync::Arc;
use contour_geom::prefetch::prefetch;
use contour_geom::{Cursor, Point};
use contour_plan::io::{IoEvent, IoKind};
use contour_plan::{Piece, Sample};
use core::fmt;
use rtrb::{Consumer, Producer, PushError, RingBuffer};

/// Flag: this is the end of the program (the last setpoint, and every one after it).
pub const FLAG_END: u32 = 1 << 0;
/// Flag: no piece covered this cycle's time; the position is held at rest.
pub const FLAG_STARVED: u32 = 1 << 1;
/// Flag (set by the runner): the cycle started more than one period after its deadline (after
/// the next cycle's deadline), in a catch-up burst.
pub const FLAG_LATE: u32 = 1 << 2;
/// Flag: I/O events take effect at this setpoint ([`Sampler::io_events`]).
pub const FLAG_IO: u32 = 1 << 3;
/// Most I/O events one cycle reports; more are counted in [`Sampler::lost_io`].
pub const IO_PER_CYCLE: usize = 32;

/// Fills the event buffer before the first event.
const NO_EVENT: IoEvent = IoEvent {
    kind: IoKind::DigitalOut,
    code: 0,
    channel: 0,
    value: 0.0,
    q: 0.0,
    line: 0,
};

/// What travels from the planner to the real-time side.
#[derive(Debug, Clone)]
pub enum Item {
    /// The next piece of the feed profile.
    Piece(Piece),
    /// The program ends after the pieces before this item.
    End,
}

/// One cycle's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Output {
    /// Cycle index; the setpoint is for `t = k·T`.
    pub k: u64,
    /// The setpoint.
    pub sample: Sample,
    /// [`FLAG_END`], [`FLAG_STARVED`], [`FLAG_IO`] (the sampler sets no other flag).
    pub flags: u32,
}

impl Output {
    /// True at the end of the program.
    pub fn is_end(&self) -> bool {
        self.flags & FLAG_END != 0
    }

    /// True when the cycle was starved (position held).
    pub fn is_starved(&self) -> bool {
        self.flags & FLAG_STARVED != 0
    }
}

/// The piece ring has no free slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Full;

impl fmt::Display for Full {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("the interpolator's piece ring is full")
    }
}

impl core::error::Error for Full {}

/// Creates the rings between the planner and the real-time sampler.
///
/// `capacity` is the number of [`Item`]s the piece ring holds (at least 1); `period_s` the
/// interpolation period T in seconds, computed the same way as the offline simulator's (for
/// example `period_us as f64 * 1e-6`), since setpoints are sampled at `k as f64 * period_s`;
/// `start` the position held if the loop starts before the first piece arrives.
///
/// # Panics
///
/// If `capacity` is 0 or `period_s` is not finite and positive.
pub fn channel(capacity: usize, period_s: f64, start: Point) -> (Feeder, Sampler) {
    assert!(capacity > 0, "piece ring capacity must be at least 1");
    assert!(
        period_s.is_finite() && period_s > 0.0,
        "interpolation period must be finite and positive, got {period_s}"
    );
    let (input_tx, input_rx) = RingBuffer::new(capacity);
    let (return_tx, return_rx) = RingBuffer::new(capacity + 2);
    let feeder = Feeder {
        input: input_tx,
        returns: return_rx,
    };
    let sampler = Sampler {
        input: input_rx,
        returns: return_tx,
        period_s,
        current: None,
        hold: Sample {
            position: start,
            ..Sample::default()
        },
        ended: false,
        ahead: Ahead::Done,
        cursor: Cursor::default(),
        starved: 0,
        lost_returns: 0,
        io: [NO_EVENT; IO_PER_CYCLE],
        io_len: 0,
        lost_io: 0,
    };
    (feeder, sampler)
}

/// The planner's (non-real-time) side of the rings: pushes items, drops used pieces.
pub struct Feeder {
    input: Producer<Item>,
    returns: Consumer<Piece>,
}

impl fmt::Debug for Feeder {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Feeder")
            .field("free_slots", &self.input.slots())
            .field("returned", &self.returns.slots())
            .finish()
    }
}

impl Feeder {
    /// Queues the next piece (after dropping the pieces the sampler has returned). Gives the
    /// piece back when the ring is full.
    pub fn push(&mut self, piece: Piece) -> Result<(), Piece> {
        self.reclaim();
        match self.input.push(Item::Piece(piece)) {
            Ok(()) => Ok(()),
            Err(PushError::Full(Item::Piece(piece))) => Err(piece),
            Err(PushError::Full(Item::End)) => unreachable!("a piece was pushed"),
        }
    }

    /// Queues the end of the program (after dropping returned pieces).
    pub fn end(&mut self) -> Result<(), Full> {
        self.reclaim();
        self.input.push(Item::End).map_err(|_| Full)
    }

    /// Drops every piece the sampler has returned; returns how many.
    pub fn reclaim(&mut self) -> usize {
        let mut n = 0;
        while let Ok(piece) = self.returns.pop() {
            drop(piece);
            n += 1;
        }
        n
    }

    /// Free slots in the piece ring.
    pub fn free_slots(&self) -> usize {
        self.input.slots()
    }

    /// Capacity of the piece ring.
    pub fn capacity(&self) -> usize {
        self.input.buffer().capacity()
    }

    /// True once the sampler has been dropped.
    pub fn is_abandoned(&self) -> bool {
        self.input.is_abandoned()
    }
}

/// Preparing the next piece's first cycle while the current piece is sampled, so that a
/// piece switch does not wait for memory the loop has not touched for seconds. The switch
/// itself prefetches the ring slots the next switch will use (the piece ring's slot, written by
/// the planner long ago, and the return ring's); when the next piece starts a new segment,
/// whose data were last touched when it was planned, the following cycles prefetch that
/// segment, one level of indirection per cycle (a prefetch does not wait, but reading the
/// addresses of the next level does). Prefetches are hints: they change no setpoint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ahead {
    /// If the next piece runs on another segment, prefetch that segment's header.
    Segment,
    /// If the next piece runs on another segment, prefetch the start of its curve's tables
    /// ([`contour_geom::Curve::prefetch_start`]).
    Curve,
    /// Nothing left to prepare until the next switch.
    Done,
}

/// The real-time side: one setpoint per cycle, without allocating, freeing or locking.
pub struct Sampler {
    input: Consumer<Item>,
    returns: Producer<Piece>,
    period_s: f64,
    /// The piece sampled last (it may have expired).
    current: Option<Piece>,
    /// Held setpoint when starved or after the end: at rest.
    hold: Sample,
    ended: bool,
    /// How far the next piece's first cycle has been prepared.
    ahead: Ahead,
    /// Where the current segment was sampled last (its arc-length leaf).
    cursor: Cursor,
    starved: u64,
    lost_returns: u64,
    /// The I/O events of this cycle: those of the pieces it switched to.
    io: [IoEvent; IO_PER_CYCLE],
    io_len: usize,
    lost_io: u64,
}

impl fmt::Debug for Sampler {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Sampler")
            .field("period_s", &self.period_s)
            .field("current", &self.current.as_ref().map(|p| (p.t0_s, p.t1_s)))
            .field("queued", &self.input.slots())
            .field("ended", &self.ended)
            .field("starved", &self.starved)
            .finish()
    }
}

/// `sample` with velocity, acceleration and path speed set to zero.
#[inline]
fn at_rest(sample: Sample) -> Sample {
    Sample {
        position: sample.position,
        line: sample.line,
        ..Sample::default()
    }
}

impl Sampler {
    /// The setpoint of cycle `k`, at `t = k as f64 * period_s`.
    ///
    /// Call it with `k = 0, 1, 2, …`; the sampler only moves forward through the pieces (a
    /// smaller `k` than before samples the current piece clamped to its start). Bounded work:
    /// one curve evaluation plus one ring operation per piece that ended since the last call,
    /// and a few prefetches of what the next switch will read (see `Ahead`).
    #[inline]
    pub fn step(&mut self, k: u64) -> Output {
        let t = k as f64 * self.period_s;
        self.io_len = 0;
        if self.ended {
            return Output {
                k,
                sample: self.hold,
                flags: FLAG_END,
            };
        }
        let mut out = self.step_pieces(k, t);
        if self.io_len > 0 {
            out.flags |= FLAG_IO;
        }
        out
    }

    /// [`Sampler::step`] once the cycle is known not to follow the end.
    #[inline]
    fn step_pieces(&mut self, k: u64, t: f64) -> Output {
        // A cycle that switches pieces prepares nothing more (it is the slow one already).
        let mut switched = false;
        loop {
            if let Some(piece) = &self.current
                && piece.t1_s > t
            {
                let sample = piece.sample_with(t, &mut self.cursor);
                if !switched {
                    self.prepare_next();
                }
                return Output {
                    k,
                    sample,
                    flags: 0,
                };
            }
            // The current piece (if any) has ended at t: look for the next one.
            match self.input.pop() {
                Ok(Item::Piece(next)) => {
                    if self
                        .current
                        .as_ref()
                        .is_none_or(|done| !Arc::ptr_eq(&done.segment, &next.segment))
                    {
                        self.cursor = Cursor::default();
                    }
                    self.take_io(&next);
                    if let Some(done) = self.current.replace(next) {
                        self.retire(done);
                    }
                    self.prefetch_slots();
                    self.ahead = Ahead::Segment;
                    switched = true;
                }
                Ok(Item::End) => {
                    self.ended = true;
                    let sample = match self.current.take() {
                        Some(last) => {
                            let sample = last.sample(t);
                            self.retire(last);
                            sample
                        }
                        None => self.hold,
                    };
                    self.hold = at_rest(sample);
                    return Output {
                        k,
                        sample,
                        flags: FLAG_END,
                    };
                }
                Err(_) => {
                    // Planner behind: hold where the last piece ended, at rest.
                    if let Some(last) = self.current.take() {
                        self.hold = at_rest(last.sample(t));
                        self.retire(last);
                    }
                    self.starved += 1;
                    return Output {
                        k,
                        sample: self.hold,
                        flags: FLAG_STARVED,
                    };
                }
            }
        }
    }

    /// Takes the next stage of preparing the next piece's first cycle (see `Ahead`), after
    /// a cycle that sampled the current piece without switching to it.
    #[inline]
    fn prepare_next(&mut self) {
        self.ahead = match self.ahead {
            Ahead::Done => return,
            Ahead::Segment => match self.next_on_other_segment() {
                Some(next) => {
                    prefetch(&*next.segment);
                    Ahead::Curve
                }
                None => Ahead::Done,
            },
            Ahead::Curve => {
                if let Some(next) = self.next_on_other_segment() {
                    next.segment.curve.prefetch_start();
                }
                Ahead::Done
            }
        };
    }

    /// Prefetches the next item's slot in the piece ring, written by the planner long ago, and
    /// the return ring's next slot.
    #[inline]
    fn prefetch_slots(&mut self) {
        if let Ok(next) = self.input.peek() {
            prefetch(next);
        }
        if let Ok(mut slot) = self.returns.write_chunk_uninit(1) {
            prefetch(slot.as_mut_slices().0);
        }
    }

    /// The next piece in the ring, when it runs on another segment than the current one.
    #[inline]
    fn next_on_other_segment(&self) -> Option<&Piece> {
        let current = self.current.as_ref()?;
        match self.input.peek() {
            Ok(Item::Piece(next)) if !Arc::ptr_eq(&next.segment, &current.segment) => Some(next),
            _ => None,
        }
    }

    /// Copies the I/O events of a piece this cycle switches to.
    #[inline]
    fn take_io(&mut self, piece: &Piece) {
        for e in piece.io_events() {
            match self.io.get_mut(self.io_len) {
                Some(slot) => {
                    *slot = *e;
                    self.io_len += 1;
                }
                None => self.lost_io += 1,
            }
        }
    }

    /// The I/O events that take effect at the setpoint of the last [`Sampler::step`], in
    /// program order.
    pub fn io_events(&self) -> &[IoEvent] {
        &self.io[..self.io_len]
    }

    /// I/O events not reported because a cycle had more than [`IO_PER_CYCLE`].
    pub fn lost_io(&self) -> u64 {
        self.lost_io
    }

    /// Sends a used piece back to the feeder, never dropping it here.
    #[inline]
    fn retire(&mut self, piece: Piece) {
        if let Err(PushError::Full(piece)) = self.returns.push(piece) {
            // Unreachable through `Feeder` (see the module docs). Leaking is the real-time-safe
            // choice: dropping could free memory here.
            core::mem::forget(piece);
            self.lost_returns += 1;
        }
    }

    /// The interpolation period T, s.
    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// True once the end of the program has been output.
    pub fn is_ended(&self) -> bool {
        self.ended
    }

    /// Number of starved cycles so far.
    pub fn starved_cycles(&self) -> u64 {
        self.starved
    }

    /// Pieces that could not be returned because the return ring was full (and were leaked
    /// instead of being dropped on the real-time thread). Zero when fed through [`Feeder`].
    pub fn lost_returns(&self) -> u64 {
        self.lost_returns
    }

    /// Items waiting in the piece ring.
    pub fn queued(&self) -> usize {
        self.input.slots()
    }
}

/// What the real-time loop samples: a [`Sampler`], or a wrapper that switches between
/// samplers (the daemon replaces the queued tail of the motion this way). Every method is
/// called on the real-time thread and must not allocate, free or lock.
pub trait Source {
    /// The interpolation period T, s.
    fn period_s(&self) -> f64;
    /// The setpoint of cycle `k` (see [`Sampler::step`]).
    fn step(&mut self, k: u64) -> Output;
    /// Starved cycles so far.
    fn starved_cycles(&self) -> u64;
    /// Pieces leaked instead of being dropped on the real-time thread so far.
    fn lost_returns(&self) -> u64;
    /// The I/O events of the last step's setpoint (see [`Sampler::io_events`]).
    fn io_events(&self) -> &[IoEvent] {
        &[]
    }
}

impl Source for Sampler {
    #[inline]
    fn period_s(&self) -> f64 {
        Sampler::period_s(self)
    }

    #[inline]
    fn step(&mut self, k: u64) -> Output {
        Sampler::step(self, k)
    }

    fn starved_cycles(&self) -> u64 {
        Sampler::starved_cycles(self)
    }

    fn lost_returns(&self) -> u64 {
        Sampler::lost_returns(self)
    }

    fn io_events(&self) -> &[IoEvent] {
        Sampler::io_events(self)
    }
}
