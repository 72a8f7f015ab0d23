//! The daemon's real-time thread: owns the iceoryx2 publisher for the daemon's life and runs
//! the interpolation loop ([`Runner`]) once per program, from cycle 0.
//!
//! Before a program's first cycle the thread waits for a consumer to subscribe (a program
//! never runs blind). The loop samples a [`TailSource`], which switches to a replacement
//! tail of the motion at the cycle it is offered for. While the loop runs, the sink and the
//! hook share what status needs through [`Live`] (cycle, line, speed, position, and the
//! running timing statistics), with atomic stores only: the loop takes no lock.

use crate::publish::{PublisherSink, RtSpawnError, spawn_rt_thread};
use crate::report::Timing;
use crate::switch::TailSource;
use contour_interp::{
    FLAG_END, FLAG_LATE, FLAG_STARVED, RtConfig, Runner, Sample, SharedHistogram, Sink, Stats,
};
use contour_ipc::FLAG_HOLD;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU8, AtomicU32, AtomicU64, Ordering, fence};
use std::sync::mpsc::{self, Receiver, Sender};

/// What the real-time thread is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// No program.
    Idle = 0,
    /// A program is ready; waiting for a consumer to subscribe.
    WaitingForConsumer = 1,
    /// The loop runs.
    Running = 2,
}

/// State shared between the real-time thread and the motion thread, as atomics.
#[derive(Debug, Default)]
pub struct Live {
    /// Cycles published in the current run.
    cycles: AtomicU64,
    /// Source line of the last setpoint.
    line: AtomicU32,
    /// Path speed of the last setpoint, mm/s (`f64` bits).
    speed_bits: AtomicU64,
    /// Position of the last setpoint, mm/degrees (`f64` bits), under `position_seq`.
    position_bits: [AtomicU64; 6],
    /// Odd while the position is being written (a sequence lock with a wait-free writer).
    position_seq: AtomicU64,
    /// Set by the motion thread while a feed hold is in force: setpoints carry `FLAG_HOLD`.
    pub hold: AtomicBool,
    /// The end of the current run's program has been published (the consumer may go).
    ended: AtomicBool,
    phase: AtomicU8,
    timing: LiveTiming,
}

#[cfg(test)]
impl Live {
    /// Publishes the loop's cycle count as the real-time thread's hook does (tests drive the
    /// loop by hand).
    pub(crate) fn set_cycles(&self, cycles: u64) {
        self.cycles.store(cycles, Ordering::Relaxed);
    }
}

/// The running loop's statistics, kept as the runner keeps its [`Stats`].
#[derive(Debug, Default)]
struct LiveTiming {
    wakeups: AtomicU64,
    overruns: AtomicU64,
    late_cycles: AtomicU64,
    max_burst: AtomicU64,
    starved_cycles: AtomicU64,
    compute_ns: SharedHistogram,
    latency_ns: SharedHistogram,
}

impl Live {
    /// Cycles published in the current run (0 from [`Live::reset_cycles`] until it runs).
    pub fn cycles(&self) -> u64 {
        self.cycles.load(Ordering::Relaxed)
    }

    /// Sets the cycle count to 0 for the next program, before its source is offered tails
    /// (the real-time thread is between runs then).
    pub fn reset_cycles(&self) {
        self.cycles.store(0, Ordering::Relaxed);
    }

    /// True once the current run has published the end of its program.
    pub fn ended(&self) -> bool {
        self.ended.load(Ordering::Relaxed)
    }

    /// Position of the last setpoint, mm/degrees.
    pub fn position(&self) -> [f64; 6] {
        loop {
            let before = self.position_seq.load(Ordering::Acquire);
            if before & 1 == 0 {
                let p = std::array::from_fn(|i| {
                    f64::from_bits(self.position_bits[i].load(Ordering::Relaxed))
                });
                fence(Ordering::Acquire);
                if self.position_seq.load(Ordering::Relaxed) == before {
                    return p;
                }
            }
            std::hint::spin_loop();
        }
    }

    /// The running loop's timing statistics so far.
    pub fn timing(&self) -> Timing {
        let t = &self.timing;
        let n = |a: &AtomicU64| a.load(Ordering::Relaxed);
        Timing {
            cycles: self.cycles(),
            overruns: n(&t.overruns),
            late_cycles: n(&t.late_cycles),
            max_burst: n(&t.max_burst),
            starved_cycles: n(&t.starved_cycles),
            compute_ns: t.compute_ns.snapshot().summary(),
            latency_ns: t.latency_ns.snapshot().summary(),
            alloc: None,
        }
    }

    /// Writer's side of [`Live::position`] (the real-time thread).
    #[inline]
    fn store_position(&self, p: &[f64; 6]) {
        let seq = self.position_seq.load(Ordering::Relaxed);
        self.position_seq.store(seq + 1, Ordering::Relaxed);
        fence(Ordering::Release);
        for (to, x) in self.position_bits.iter().zip(p) {
            to.store(x.to_bits(), Ordering::Relaxed);
        }
        self.position_seq.store(seq + 2, Ordering::Release);
    }

    /// Empties the statistics before a run (the real-time thread).
    fn reset_timing(&self) {
        let t = &self.timing;
        for a in [
            &t.wakeups,
            &t.overruns,
            &t.late_cycles,
            &t.max_burst,
            &t.starved_cycles,
        ] {
            a.store(0, Ordering::Relaxed);
        }
        t.compute_ns.reset();
        t.latency_ns.reset();
    }

    /// Source line of the last setpoint.
    pub fn line(&self) -> u32 {
        self.line.load(Ordering::Relaxed)
    }

    /// Path speed of the last setpoint, mm/s.
    pub fn speed_mm_s(&self) -> f64 {
        f64::from_bits(self.speed_bits.load(Ordering::Relaxed))
    }

    /// What the real-time thread is doing.
    pub fn phase(&self) -> Phase {
        match self.phase.load(Ordering::Relaxed) {
            1 => Phase::WaitingForConsumer,
            2 => Phase::Running,
            _ => Phase::Idle,
        }
    }

    pub(crate) fn set_phase(&self, p: Phase) {
        self.phase.store(p as u8, Ordering::Relaxed);
    }
}

/// A program for the loop.
pub struct RtJob {
    /// What the loop samples: the program's rings.
    pub source: TailSource,
    /// Raised to give up waiting for a consumer (abort before the first cycle).
    pub cancel: Arc<AtomicBool>,
}

/// What a program's run did.
pub struct RtDone {
    /// The source, handed back so that its pieces are dropped off the real-time thread.
    pub source: TailSource,
    /// The loop's statistics; `None` when the job was cancelled before it started.
    pub stats: Option<Stats>,
    /// The last setpoint published (where the machine stands).
    pub last: Option<Sample>,
    /// Setpoints the transport failed to publish.
    pub publish_errors: u64,
}

/// The handle of the real-time thread.
pub struct LoopThread {
    /// Programs to run, in order.
    pub jobs: Sender<RtJob>,
    /// Their results, in the same order.
    pub done: Receiver<RtDone>,
}

/// Publishes each cycle and records what status shows.
struct LoopSink<'a> {
    out: PublisherSink,
    live: &'a Live,
    last: Option<Sample>,
}

impl Sink for LoopSink<'_> {
    #[inline]
    fn publish(&mut self, k: u64, sample: &Sample, flags: u32) {
        let hold = if self.live.hold.load(Ordering::Relaxed) {
            FLAG_HOLD
        } else {
            0
        };
        self.out.publish_with(k, sample, flags, hold);
        self.last = Some(*sample);
        if flags & FLAG_END != 0 {
            self.live.ended.store(true, Ordering::Relaxed);
        }
        self.live.store_position(&sample.position);
        self.live.line.store(sample.line, Ordering::Relaxed);
        self.live
            .speed_bits
            .store(sample.speed_mm_s.to_bits(), Ordering::Relaxed);
    }

    #[inline]
    fn publish_io(&mut self, k: u64, events: &[contour_plan::io::IoEvent]) {
        self.out.publish_io(k, events);
    }
}

/// Counts the published cycles for the planner's lead, and keeps the live statistics.
pub(crate) struct CycleHook<'a> {
    live: &'a Live,
    /// The cycle before was late, in the same wake-up.
    behind: bool,
    /// Cycles of the current wake-up.
    burst: u64,
}

impl<'a> CycleHook<'a> {
    /// A hook publishing into `live`.
    pub(crate) fn new(live: &'a Live) -> CycleHook<'a> {
        CycleHook {
            live,
            behind: false,
            burst: 0,
        }
    }
}

impl contour_interp::Hook for CycleHook<'_> {
    #[inline]
    fn after_cycle(&mut self, k: u64) {
        self.live.cycles.store(k + 1, Ordering::Relaxed);
    }

    #[inline]
    fn woke(&mut self, latency_ns: u64) {
        let t = &self.live.timing;
        t.latency_ns.record(latency_ns);
        bump(&t.wakeups);
        (self.behind, self.burst) = (false, 0);
    }

    #[inline]
    fn timed(&mut self, _k: u64, compute_ns: u64, flags: u32) {
        let t = &self.live.timing;
        t.compute_ns.record(compute_ns);
        let late = flags & FLAG_LATE != 0;
        if late {
            bump(&t.late_cycles);
            if !self.behind {
                bump(&t.overruns);
            }
        }
        self.behind = late;
        if flags & FLAG_STARVED != 0 {
            bump(&t.starved_cycles);
        }
        self.burst += 1;
        if self.burst > t.max_burst.load(Ordering::Relaxed) {
            t.max_burst.store(self.burst, Ordering::Relaxed);
        }
    }
}

/// Adds one to a counter that only this thread writes.
#[inline]
fn bump(a: &AtomicU64) {
    a.store(a.load(Ordering::Relaxed) + 1, Ordering::Relaxed);
}

/// Starts the real-time thread publishing on `service`; fails when the publisher cannot be
/// created (for instance when another process publishes for this machine).
pub fn spawn(service: String, period_ns: u64, live: Arc<Live>) -> Result<LoopThread, RtSpawnError> {
    let (jobs_tx, jobs) = mpsc::channel::<RtJob>();
    let (done, done_rx) = mpsc::channel::<RtDone>();
    spawn_rt_thread(service, period_ns, move |out| {
        let mut sink = LoopSink {
            out,
            live: &live,
            last: None,
        };
        let mut runner = Runner::new(RtConfig::default());
        while let Ok(job) = jobs.recv() {
            let result = run_job(job, &mut runner, &mut sink);
            if done.send(result).is_err() {
                break;
            }
        }
    })?;
    Ok(LoopThread {
        jobs: jobs_tx,
        done: done_rx,
    })
}

fn run_job(job: RtJob, runner: &mut Runner, sink: &mut LoopSink<'_>) -> RtDone {
    let RtJob { mut source, cancel } = job;
    let live = sink.live;
    live.set_phase(Phase::WaitingForConsumer);
    if !sink.out.wait_for_consumer(&cancel, None) {
        live.set_phase(Phase::Idle);
        return RtDone {
            source,
            stats: None,
            last: None,
            publish_errors: 0,
        };
    }
    live.reset_timing();
    live.ended.store(false, Ordering::Relaxed);
    sink.out.errors = 0;
    sink.last = None;
    live.set_phase(Phase::Running);
    let mut hook = CycleHook::new(live);
    let stats = runner.run_with_hook(&mut source, sink, &AtomicBool::new(false), &mut hook);
    sink.out.notify();
    live.set_phase(Phase::Idle);
    RtDone {
        source,
        stats: Some(stats),
        last: sink.last,
        publish_errors: sink.out.errors,
    }
}
