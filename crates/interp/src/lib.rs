//! The real-time interpolator of contour.
//!
//! The planner (`contour-plan`) produces [`Piece`]s: stretches of constant path jerk on one
//! segment, in time order and contiguous in time. This crate turns them into one setpoint per
//! interpolation cycle `k`, at time `t = k·T`, in a hard-real-time loop:
//!
//! ```text
//!  planner thread (non-RT)                     RT thread
//!  Feeder::push(piece) ──Item ring (SPSC)──▶ Sampler::step(k) ──▶ Sink::publish(k, sample, flags)
//!  Feeder::reclaim()  ◀──used pieces ring───┘     ▲
//!  (drops Arc<Segment> here)                      └── Runner: clock_nanosleep(TIMER_ABSTIME)
//! ```
//!
//! - [`sampler`] (`no_std`, no allocation, no locks): the [`Sampler`] owns the consumer side
//!   of the piece ring and the producer side of the return ring; [`Feeder`] is the planner's
//!   side of both. [`Sampler::step`] samples with exactly `piece.sample(k as f64 * period_s)`,
//!   the expression the offline simulator uses, so offline and real-time setpoints are
//!   bit-identical.
//! - [`sink`] (`no_std`): the [`Sink`] trait the transport implements, and [`VecSink`], a sink
//!   writing into preallocated storage (tests, offline capture).
//! - [`hist`] (`no_std`): fixed-size log-linear histograms of nanosecond durations.
//! - `rt` and `runner` (feature `std`, Linux): thread setup (SCHED_FIFO, mlockall, CPU
//!   affinity, with one warning where not permitted), the loop waking at absolute deadlines,
//!   catching up every missed cycle in order, and its [`Stats`].
//! - `rt_alloc` (feature `std`, Linux): the real-time global allocator, a lock-free pool of
//!   fixed-size blocks for threads marked real-time (the loop's thread is), so that what a
//!   transport allocates per cycle (iceoryx2 0.10's per-sample `Rc`) never reaches the system
//!   allocator.
//! - `counting_alloc` (feature `test-support`): a global allocator counting each thread's
//!   calls, for the tests that check that code allocates nothing.
//!
//! The loop allocates nothing, takes no lock and makes no system call other than its sleep
//! (and whatever the sink's publish does); `tests/no_alloc.rs` checks the allocation part.
#![no_std]
#![deny(clippy::undocumented_unsafe_blocks)]

extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

#[cfg(feature = "test-support")]
pub mod counting_alloc;
pub mod hist;
#[cfg(all(feature = "std", target_os = "linux"))]
pub mod rt;
#[cfg(all(feature = "std", target_os = "linux"))]
pub mod rt_alloc;
#[cfg(all(feature = "std", target_os = "linux"))]
pub mod runner;
pub mod sampler;
pub mod sink;

pub use contour_plan::{Piece, Sample};
#[cfg(target_has_atomic = "64")]
pub use hist::SharedHistogram;
pub use hist::{Histogram, Summary};
#[cfg(all(feature = "std", target_os = "linux"))]
pub use rt::{ContextSwitches, RtConfig, RtStatus};
#[cfg(all(feature = "std", target_os = "linux"))]
pub use runner::{DelayHook, Hook, NoHook, Runner, Stats, StopReason, spawn};
pub use sampler::{
    FLAG_END, FLAG_IO, FLAG_LATE, FLAG_STARVED, Feeder, Full, IO_PER_CYCLE, Item, Output, Sampler,
    Source, channel,
};
pub use sink::{LastSink, Published, Sink, VecSink};
