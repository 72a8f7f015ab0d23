//! `contour bench --breakdown`: the compute times by what the cycle did, to see what the tail
//! is made of.
//!
//! During the run a [`Hook`] keeps every cycle's compute time (as the histogram recorded it)
//! and whether it was the first cycle of its wake-up, in storage allocated before the loop;
//! its `timed` call runs outside the measured compute time, its `woke` call (a store) inside
//! that of a wake-up's first cycle. Afterwards each cycle is classified by
//! replaying the sampler's rule on the looped pieces' end times: a cycle whose time has passed
//! the current piece's end switches pieces, onto the same segment or a new one; the two
//! cycles after a switch to a piece whose successor lies on another segment are the ones in
//! which the sampler prefetches that segment.

use super::{TARGET_NS, us};
use crate::rt_stats::micros;
use contour_interp::{Histogram, Hook, Piece, Summary};
use serde_json::json;
use std::sync::Arc;

/// What a cycle did, as far as its cost goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
    /// The first cycle of a wake-up, sampling the piece the previous cycle sampled.
    Plain,
    /// A plain cycle in which the sampler also prefetches the next piece's new segment.
    Prefetch,
    /// The first cycle of a wake-up, switching to a later piece on the same segment.
    SwitchSameSegment,
    /// The first cycle of a wake-up, switching to a piece on another segment.
    SwitchNewSegment,
    /// A later cycle of a wake-up (catching up after a late wake-up).
    CatchUp,
}

impl Kind {
    /// Every kind, in the order printed.
    pub(super) const ALL: [Kind; 5] = [
        Kind::Plain,
        Kind::Prefetch,
        Kind::SwitchSameSegment,
        Kind::SwitchNewSegment,
        Kind::CatchUp,
    ];

    /// The row label.
    pub(super) fn label(self) -> &'static str {
        match self {
            Kind::Plain => "plain",
            Kind::Prefetch => "plain, prefetching",
            Kind::SwitchSameSegment => "switch, same segment",
            Kind::SwitchNewSegment => "switch, new segment",
            Kind::CatchUp => "catch-up",
        }
    }

    /// The JSON key.
    fn key(self) -> &'static str {
        match self {
            Kind::Plain => "plain",
            Kind::Prefetch => "prefetching",
            Kind::SwitchSameSegment => "switch_same_segment",
            Kind::SwitchNewSegment => "switch_new_segment",
            Kind::CatchUp => "catch_up",
        }
    }
}

/// Every cycle's compute time and whether it began a wake-up, in preallocated storage.
pub(super) struct CycleLog {
    /// Compute time of cycle `k`, ns (saturated at `u32::MAX`).
    compute_ns: Vec<u32>,
    /// Whether cycle `k` was the first of its wake-up.
    first_of_wake: Vec<bool>,
    /// A wake-up was timed and its first cycle not yet.
    woke: bool,
}

impl CycleLog {
    /// Room for `cycles` cycles (none for 0: the hook then records nothing); later cycles
    /// are not kept.
    pub(super) fn with_capacity(cycles: usize) -> CycleLog {
        CycleLog {
            compute_ns: Vec::with_capacity(cycles),
            first_of_wake: Vec::with_capacity(cycles),
            woke: false,
        }
    }
}

impl Hook for CycleLog {
    #[inline]
    fn woke(&mut self, latency_ns: u64) {
        let _ = latency_ns;
        self.woke = true;
    }

    #[inline]
    fn timed(&mut self, k: u64, compute_ns: u64, flags: u32) {
        let _ = (k, flags);
        if self.compute_ns.len() < self.compute_ns.capacity() {
            self.compute_ns
                .push(u32::try_from(compute_ns).unwrap_or(u32::MAX));
            self.first_of_wake.push(self.woke);
        }
        self.woke = false;
    }
}

/// The compute times of each [`Kind`] of cycle.
pub(super) struct Breakdown {
    /// One histogram per kind, in [`Kind::ALL`] order.
    kinds: Vec<(Kind, Histogram)>,
}

impl Breakdown {
    /// Classifies the cycles of `log`, sampled from `pieces` looped with laps of
    /// `duration_s`, at `period_s`.
    pub(super) fn new(log: &CycleLog, pieces: &[Piece], duration_s: f64, period_s: f64) -> Self {
        let mut kinds: Vec<(Kind, Histogram)> =
            Kind::ALL.iter().map(|&k| (k, Histogram::new())).collect();
        let mut pieces_seen = Switches::new(pieces, duration_s);
        // Cycles without a switch still to prefetch in (the sampler's two stages).
        let mut stages: u8 = 0;
        for (k, (&ns, &first)) in log.compute_ns.iter().zip(&log.first_of_wake).enumerate() {
            let switch = pieces_seen.advance(k as f64 * period_s);
            let prefetching = switch.is_none() && stages > 0;
            if switch.is_some() {
                stages = if pieces_seen.next_is_new_segment() {
                    2
                } else {
                    0
                };
            } else {
                stages = stages.saturating_sub(1);
            }
            let kind = match (first, switch) {
                (false, _) => Kind::CatchUp,
                (true, None) if prefetching => Kind::Prefetch,
                (true, None) => Kind::Plain,
                (true, Some(false)) => Kind::SwitchSameSegment,
                (true, Some(true)) => Kind::SwitchNewSegment,
            };
            if let Some((_, h)) = kinds.iter_mut().find(|(c, _)| *c == kind) {
                h.record(u64::from(ns));
            }
        }
        Breakdown { kinds }
    }

    /// Each kind with its summary and its number of cycles over the target.
    pub(super) fn rows(&self) -> impl Iterator<Item = (Kind, Summary, u64)> + '_ {
        self.kinds
            .iter()
            .map(|(k, h)| (*k, h.summary(), h.count_above(TARGET_NS)))
    }

    /// The breakdown as JSON: per kind, the summary (µs) and the cycles over the target.
    pub(super) fn json(&self) -> serde_json::Value {
        let mut m = serde_json::Map::new();
        for (kind, s, over) in self.rows() {
            let mut v = micros(&s);
            v["over_target"] = json!(over);
            m.insert(kind.key().to_owned(), v);
        }
        serde_json::Value::Object(m)
    }

    /// The table rows, under the main table's header.
    pub(super) fn table_rows(&self) -> Vec<String> {
        self.rows()
            .map(|(kind, s, over)| {
                format!(
                    "{:<22} {:>7} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8}",
                    kind.label(),
                    s.count,
                    us(s.p50_ns),
                    us(s.p99_ns),
                    us(s.p99_9_ns),
                    us(s.max_ns),
                    over
                )
            })
            .collect()
    }
}

/// The sampler's piece switches, replayed on the looped pieces.
struct Switches<'a> {
    pieces: &'a [Piece],
    duration_s: f64,
    /// The current piece and its lap.
    next: usize,
    lap: u64,
}

impl<'a> Switches<'a> {
    fn new(pieces: &'a [Piece], duration_s: f64) -> Switches<'a> {
        Switches {
            pieces,
            duration_s,
            next: 0,
            lap: 0,
        }
    }

    /// End of the current piece, shifted by its lap as the bench's feeder shifts it.
    fn end_s(&self) -> f64 {
        let mut t1 = self.pieces[self.next].t1_s;
        if self.lap > 0 {
            t1 += self.lap as f64 * self.duration_s;
        }
        t1
    }

    /// Whether the piece after the current one lies on another segment.
    fn next_is_new_segment(&self) -> bool {
        let after = (self.next + 1) % self.pieces.len();
        !Arc::ptr_eq(&self.pieces[self.next].segment, &self.pieces[after].segment)
    }

    /// Moves to the piece that covers `t_s`, as the sampler does: `None` when it is the
    /// current one, else whether the piece switched to lies on another segment.
    fn advance(&mut self, t_s: f64) -> Option<bool> {
        let before = self.next;
        let mut moved = false;
        while self.end_s() <= t_s {
            self.next += 1;
            if self.next == self.pieces.len() {
                self.next = 0;
                self.lap += 1;
            }
            moved = true;
        }
        moved.then(|| {
            !Arc::ptr_eq(
                &self.pieces[before].segment,
                &self.pieces[self.next].segment,
            )
        })
    }
}
