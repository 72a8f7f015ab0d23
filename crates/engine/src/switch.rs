//! Replacing the queued tail of the motion at a given cycle: the real-time side
//! ([`TailSource`], what the loop samples) and the motion thread's side ([`TailPort`]).
//!
//! The motion thread keeps a deep lead of pieces in the ring, so that a late planner thread
//! never starves the loop. To change the motion sooner than that lead (a control request, a
//! restart from rest), it plans a *replacement tail*: a fresh ring whose pieces continue the
//! motion from a boundary `t_cut` a few milliseconds after the loop's present, where the
//! queued motion and the replacement are in the same state. It offers the tail's sampler with
//! the cycle `k_cut` at which it takes over: the first cycle whose time `k·T` is at or after
//! `t_cut`, the cycle at which the old ring would have moved past the boundary anyway. The
//! cycles before `k_cut` still come from the old ring, so the setpoints up to the cut are
//! exactly those that were queued.
//!
//! # Handshake
//!
//! An offer carries an epoch. At the start of each cycle `k` the loop takes the next offer
//! (once the one before it has taken over) and decides once: *accepted* when `k ≤ k_cut`
//! (the cut is still ahead), else *rejected*, and publishes the decision. A rejected tail is
//! handed back unused and the motion thread tries again at a later boundary: a cut the loop
//! has already passed is never applied. The decision is usually known without waiting: the
//! motion thread reads the loop's cycle count after offering, with a sequentially consistent
//! fence on both sides (the loop's between storing its cycle count and taking an offer), so
//! if it reads `c` cycles, the loop takes the offer at cycle `c + 1` at the latest, and
//! `c + 1 ≤ k_cut` means accepted. Otherwise it waits for the published decision, which comes
//! with the loop's next cycle.
//!
//! The real-time side is wait-free: single-producer single-consumer rings ([`rtrb`], as the
//! piece ring), relaxed and release stores, one fence per cycle, moves of samplers. Samplers
//! that are done with (switched away from or rejected) go back to the motion thread, which
//! drops them with their pieces: nothing is freed on the real-time thread.

use contour_interp::{Output, Sampler, Source};
use rtrb::{Consumer, Producer, RingBuffer};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering, fence};
use std::time::Duration;

/// Offers that can wait for the loop (it takes one per cycle at most, and only once the one
/// before has taken over).
const OFFERS: usize = 8;
/// How often the loop's decision is looked for, when it is not known at once.
const DECISION_POLL: Duration = Duration::from_micros(100);

/// A replacement tail on its way to the loop.
struct Offer {
    epoch: u64,
    k_cut: u64,
    sampler: Sampler,
}

/// A sampler the loop is done with, tagged with the epoch it was offered with (0: the
/// program's first ring).
pub struct Retired {
    /// The epoch of its offer.
    pub epoch: u64,
    /// The sampler, to be dropped off the real-time thread.
    pub sampler: Sampler,
}

/// The decision word: `epoch << 1 | accepted`, 0 before the first decision.
fn decision(epoch: u64, accepted: bool) -> u64 {
    epoch << 1 | u64::from(accepted)
}

/// What the real-time loop samples: the current ring's sampler, switching to an offered
/// tail at its cycle.
pub struct TailSource {
    current: Sampler,
    pending: Option<Offer>,
    offers: Consumer<Offer>,
    retired: Producer<Retired>,
    epoch: u64,
    decided: Arc<AtomicU64>,
    /// Starved cycles and lost returns of the samplers switched away from.
    starved_before: u64,
    lost_before: u64,
    /// Samplers that could not be handed back (the return ring full) and were leaked.
    leaked: u64,
}

/// The motion thread's side: offers tails, learns the decisions, takes back the samplers the
/// loop is done with.
pub struct TailPort {
    offers: Producer<Offer>,
    retired: Consumer<Retired>,
    decided: Arc<AtomicU64>,
    next_epoch: u64,
}

/// Creates the two sides for a program whose first ring is sampled by `first`.
pub fn tail_switch(first: Sampler) -> (TailPort, TailSource) {
    let (offers_tx, offers_rx) = RingBuffer::new(OFFERS);
    // Every offer ends up retired once at most, plus the first sampler.
    let (retired_tx, retired_rx) = RingBuffer::new(OFFERS + 2);
    let decided = Arc::new(AtomicU64::new(0));
    let port = TailPort {
        offers: offers_tx,
        retired: retired_rx,
        decided: decided.clone(),
        next_epoch: 1,
    };
    let source = TailSource {
        current: first,
        pending: None,
        offers: offers_rx,
        retired: retired_tx,
        epoch: 0,
        decided,
        starved_before: 0,
        lost_before: 0,
        leaked: 0,
    };
    (port, source)
}

impl TailSource {
    /// Takes offers and switches at their cycles, before cycle `k` is sampled.
    #[inline]
    fn switch_for(&mut self, k: u64) {
        loop {
            if let Some(offer) = &self.pending {
                if k < offer.k_cut {
                    return;
                }
                let offer = self.pending.take().expect("checked");
                let old = std::mem::replace(&mut self.current, offer.sampler);
                self.starved_before += old.starved_cycles();
                self.lost_before += old.lost_returns();
                let epoch = std::mem::replace(&mut self.epoch, offer.epoch);
                self.retire(epoch, old);
            }
            // Pairs with the fence in `TailPort::offer` (see the module docs): the cycle count
            // stored after the last cycle is ordered before this look at the offers.
            fence(Ordering::SeqCst);
            let Ok(offer) = self.offers.pop() else {
                return;
            };
            let accepted = k <= offer.k_cut;
            self.decided
                .store(decision(offer.epoch, accepted), Ordering::Release);
            if accepted {
                self.pending = Some(offer);
            } else {
                self.retire(offer.epoch, offer.sampler);
            }
        }
    }

    #[inline]
    fn retire(&mut self, epoch: u64, sampler: Sampler) {
        if let Err(rtrb::PushError::Full(r)) = self.retired.push(Retired { epoch, sampler }) {
            // Unreachable while the motion thread drains the ring; never free here.
            std::mem::forget(r);
            self.leaked += 1;
        }
    }
}

impl Source for TailSource {
    #[inline]
    fn period_s(&self) -> f64 {
        self.current.period_s()
    }

    #[inline]
    fn step(&mut self, k: u64) -> Output {
        self.switch_for(k);
        self.current.step(k)
    }

    fn starved_cycles(&self) -> u64 {
        self.starved_before + self.current.starved_cycles()
    }

    fn lost_returns(&self) -> u64 {
        self.lost_before + self.current.lost_returns() + self.leaked
    }

    fn io_events(&self) -> &[contour_plan::io::IoEvent] {
        self.current.io_events()
    }
}

/// What became of an offer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The tail takes over at its cycle.
    Accepted,
    /// The loop had passed the cut (or is gone): the tail was not used.
    Rejected,
    /// Too many offers are waiting for the loop: the tail was not offered.
    Busy,
}

impl TailPort {
    /// The epoch the next offer gets.
    pub fn next_epoch(&self) -> u64 {
        self.next_epoch
    }

    /// Offers `sampler` to take over at cycle `k_cut`. `cycles` reads the loop's published
    /// cycle count; `running` tells whether the loop still runs (a loop that has not started
    /// yet takes every offer with `k_cut ≥ 1`, one that has ended takes none).
    pub fn offer(
        &mut self,
        sampler: Sampler,
        k_cut: u64,
        cycles: impl Fn() -> u64,
        running: impl Fn() -> bool,
    ) -> Verdict {
        let epoch = self.next_epoch;
        if self
            .offers
            .push(Offer {
                epoch,
                k_cut,
                sampler,
            })
            .is_err()
        {
            return Verdict::Busy;
        }
        self.next_epoch += 1;
        fence(Ordering::SeqCst);
        if cycles() < k_cut {
            return Verdict::Accepted;
        }
        // The loop decides at its next cycle; should it end first, it never will.
        let decided = || {
            let d = self.decided.load(Ordering::Acquire);
            (d >> 1 == epoch).then_some(d & 1 == 1)
        };
        loop {
            let stopped = !running();
            match decided() {
                Some(true) => return Verdict::Accepted,
                Some(false) => return Verdict::Rejected,
                None if stopped => return Verdict::Rejected,
                None => std::thread::sleep(DECISION_POLL),
            }
        }
    }

    /// The next sampler the loop is done with, if any.
    pub fn retired(&mut self) -> Option<Retired> {
        self.retired.pop().ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use contour_gcode::program::{Output as GOutput, Program};
    use contour_interp::{Piece, channel};
    use contour_plan::offline::Builder;
    use contour_plan::path::Segment;

    /// A 10 mm line along X.
    fn line() -> Arc<Segment> {
        let m = contour_machine::Machine::builtin();
        let text = b"G21 G90 G1 X10 F600\n";
        let program = Program::new(
            &text[..],
            contour_gcode::Dialect::LinuxCnc,
            m.interp_config(),
        );
        let mut builder = Builder::default();
        for item in program {
            if let GOutput::Command(c) = item {
                builder.command(&c, 0.01).unwrap();
            }
        }
        Arc::new(builder.finish().0.segments.remove(0))
    }

    /// A piece at constant `speed` mm/s over `[t0, t1)`, from `s0`.
    fn cruise(seg: &Arc<Segment>, t0: f64, t1: f64, s0: f64, speed: f64) -> Piece {
        Piece {
            segment: seg.clone(),
            t0_s: t0,
            t1_s: t1,
            s0_mm: s0,
            v0_mm_s: speed,
            a0_mm_s2: 0.0,
            jerk_mm_s3: 0.0,
            stops_at_end: false,
            io: None,
        }
    }

    #[test]
    fn a_tail_takes_over_at_its_cycle_and_a_passed_cut_is_rejected() {
        let seg = line();
        let (mut a, sampler) = channel(16, 0.001, [0.0; 6]);
        a.push(cruise(&seg, 0.0, 0.010, 0.0, 10.0)).unwrap();
        a.push(cruise(&seg, 0.010, 0.020, 0.1, 10.0)).unwrap();
        let (mut port, mut source) = tail_switch(sampler);
        let x = |o: Output| o.sample.position[0];
        assert!(x(source.step(0)).abs() < 1e-12);
        // Cut at 5 ms: the tail stands still at 0.05 mm from there.
        let (mut b, tail) = channel(16, 0.001, [0.0; 6]);
        b.push(cruise(&seg, 0.005, 1.0, 0.05, 0.0)).unwrap();
        let cycles = std::cell::Cell::new(1);
        let verdict = port.offer(tail, 5, || cycles.get(), || true);
        assert_eq!(verdict, Verdict::Accepted);
        for k in 1..5 {
            assert!(
                (x(source.step(k)) - k as f64 * 0.01).abs() < 1e-12,
                "old ring at {k}"
            );
        }
        for k in 5..9 {
            assert!((x(source.step(k)) - 0.05).abs() < 1e-12, "tail at {k}");
        }
        let r = port.retired().expect("the first ring comes back");
        assert_eq!(r.epoch, 0);
        // An offer whose cut the loop has passed: the loop rejects it and keeps its ring.
        let (_c, late) = channel(16, 0.001, [0.0; 6]);
        cycles.set(9);
        let epoch = port.next_epoch();
        std::thread::scope(|s| {
            let src = &mut source;
            s.spawn(move || {
                while port_decided(src, epoch).is_none() {
                    src.step(9);
                }
            });
            assert_eq!(
                port.offer(late, 7, || cycles.get(), || true),
                Verdict::Rejected
            );
        });
        assert_eq!(port.retired().map(|r| r.epoch), Some(epoch));
        assert!((x(source.step(10)) - 0.05).abs() < 1e-12);
        assert_eq!(source.starved_cycles(), 0);
    }

    fn port_decided(source: &TailSource, epoch: u64) -> Option<bool> {
        let d = source.decided.load(Ordering::Acquire);
        (d >> 1 == epoch).then_some(d & 1 == 1)
    }
}
