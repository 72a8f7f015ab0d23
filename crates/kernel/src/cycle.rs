//! The real-time side: one setpoint per cycle from the ring the kernel fills.

use crate::shared::Shared;
use contour_interp::{Output, Sampler};
use contour_plan::io::IoEvent;
use std::sync::Arc;
use std::sync::atomic::Ordering;

/// The real-time side of a [`crate::Kernel`]: [`Cycle::step`] never allocates, frees, locks
/// or blocks (it is `contour-interp`'s [`Sampler`] plus three relaxed atomic stores).
#[derive(Debug)]
pub struct Cycle {
    sampler: Sampler,
    shared: Arc<Shared>,
}

impl Cycle {
    pub(crate) fn new(sampler: Sampler, shared: Arc<Shared>) -> Cycle {
        Cycle { sampler, shared }
    }

    /// The setpoint of cycle `k`, at `t = k as f64 · T` (call with `k = 0, 1, 2, …`). Its
    /// flags: [`contour_interp::FLAG_END`] at the end of the program and every cycle after
    /// it; [`contour_interp::FLAG_STARVED`] when nothing was queued for this cycle: the
    /// position is held at rest (waiting for input, a hold, or, if the previous cycle was
    /// moving, a planning thread that fell behind).
    #[inline]
    pub fn step(&mut self, k: u64) -> Output {
        let out = self.sampler.step(k);
        self.shared
            .next_cycle
            .store(k.wrapping_add(1), Ordering::Relaxed);
        self.shared.line.store(out.sample.line, Ordering::Relaxed);
        self.shared.flags.store(out.flags, Ordering::Relaxed);
        out
    }

    /// The interpolation period T, s.
    pub fn period_s(&self) -> f64 {
        self.sampler.period_s()
    }

    /// The I/O events that take effect at the setpoint of the last [`Cycle::step`] (its
    /// output carries [`contour_interp::FLAG_IO`] when there are some), in program order.
    pub fn io_events(&self) -> &[IoEvent] {
        self.sampler.io_events()
    }

    /// Cycles starved so far.
    pub fn starved_cycles(&self) -> u64 {
        self.sampler.starved_cycles()
    }
}
