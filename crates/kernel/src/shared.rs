//! What the threads share: control requests (any thread → planning thread) and the cycle's
//! progress (real-time thread → any thread), all in atomics: no lock anywhere.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, Ordering};

/// The atomics behind [`Controls`], the [`crate::Kernel`] and the [`crate::Cycle`].
#[derive(Debug)]
pub(crate) struct Shared {
    /// The cycle after the last one output (0 before the first).
    pub next_cycle: AtomicU64,
    /// Source line of the last setpoint output.
    pub line: AtomicU32,
    /// Flags of the last setpoint output.
    pub flags: AtomicU32,
    /// Requested feed override, `f64` bits.
    pub override_bits: AtomicU64,
    /// Feed hold requested.
    pub hold: AtomicBool,
    /// Aborts requested so far.
    pub aborts: AtomicU64,
}

impl Shared {
    pub fn new() -> Arc<Shared> {
        Arc::new(Shared {
            next_cycle: AtomicU64::new(0),
            line: AtomicU32::new(0),
            flags: AtomicU32::new(0),
            override_bits: AtomicU64::new(1.0f64.to_bits()),
            hold: AtomicBool::new(false),
            aborts: AtomicU64::new(0),
        })
    }
}

/// Feed override, hold, resume and abort, callable from any thread (an operator panel, a
/// watchdog). A request only sets an atomic: the planning thread applies it at its next
/// [`crate::Kernel::plan_ahead`], to the motion not yet queued. The motion already queued
/// (at most the queue's capacity in pieces, each at most 2 ms long) runs first, so the
/// reaction time is at most `capacity × 2 ms` plus the time to the next `plan_ahead`; the
/// transition itself is planned within the machine's limits.
#[derive(Debug, Clone)]
pub struct Controls {
    pub(crate) shared: Arc<Shared>,
}

impl Controls {
    /// Feed override, 0 to 2 (1 = 100 %; values outside are clamped, NaN means 1). Rapids
    /// are not affected.
    pub fn set_feed_override(&self, factor: f64) {
        self.shared
            .override_bits
            .store(factor.to_bits(), Ordering::Relaxed);
    }

    /// Feed hold: brake to a stop along the path as fast as the limits allow.
    pub fn hold(&self) {
        self.shared.hold.store(true, Ordering::Relaxed);
    }

    /// Continue after a hold.
    pub fn resume(&self) {
        self.shared.hold.store(false, Ordering::Relaxed);
    }

    /// Controlled stop: brake to a stop along the path, drop all input not yet planned
    /// (the program text, moves, `finish`), then take new input from where the motion stopped.
    pub fn abort(&self) {
        self.shared.aborts.fetch_add(1, Ordering::Relaxed);
    }

    /// Source line of the setpoint output last (0 before the first).
    pub fn executing_line(&self) -> u32 {
        self.shared.line.load(Ordering::Relaxed)
    }

    /// True once the cycle has output the end of the program (after
    /// [`crate::Kernel::finish`], everything executed).
    pub fn is_done(&self) -> bool {
        self.shared.flags.load(Ordering::Relaxed) & contour_interp::FLAG_END != 0
    }
}
