//! The daemon's real-time thread: owns the iceoryx2 publisher for the daemon's life and runs
//! the interpolation loop ([`Runner`]) once per program, from cycle 0.
//!
//! Before a program's first cycle the thread waits for a consumer to subscribe (a program
//! never runs blind). The loop samples a [`TailSource`], which switches to a replacement
//! tail of the motion at the cycle it is offered for. While the loop runs, the sink and the
//! hook share what status needs through [`Live`] (cycle, line, speed, position, and the
//! running timing statistics), with atomic stores only: the loop takes no lock.

use super::switch::TailSource;
use crate::rt_stats::micros;
use crate::transport::{to_io_event, to_setpoint};
use contour_interp::{
    FLAG_END, FLAG_LATE, FLAG_STARVED, RtConfig, Runner, Sample, SharedHistogram, Sink, Stats,
};
use contour_ipc::{FLAG_HOLD, IpcConfig, SetpointPublisher};
use serde_json::{Value, json};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU8, AtomicU32, AtomicU64, Ordering, fence};
use std::sync::mpsc::{self, Receiver, Sender};
use std::time::Duration;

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

    /// The running loop's timing statistics (the report's `timing` object).
    pub fn timing(&self) -> Value {
        let t = &self.timing;
        let n = |a: &AtomicU64| a.load(Ordering::Relaxed);
        json!({
            "cycles": self.cycles(),
            "overruns": n(&t.overruns),
            "late_cycles": n(&t.late_cycles),
            "max_burst": n(&t.max_burst),
            "starved_cycles": n(&t.starved_cycles),
            "compute_us": micros(&t.compute_ns.snapshot().summary()),
            "latency_us": micros(&t.latency_ns.snapshot().summary()),
        })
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

    fn set_phase(&self, p: Phase) {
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
pub struct RtThread {
    /// Programs to run, in order.
    pub jobs: Sender<RtJob>,
    /// Their results, in the same order.
    pub done: Receiver<RtDone>,
}

/// Publishes each cycle and records what status shows.
struct DaemonSink<'a> {
    publisher: SetpointPublisher,
    period_ns: u64,
    live: &'a Live,
    last: Option<Sample>,
    errors: u64,
}

impl Sink for DaemonSink<'_> {
    #[inline]
    fn publish(&mut self, k: u64, sample: &Sample, flags: u32) {
        let mut setpoint = to_setpoint(k, self.period_ns, sample, flags);
        if self.live.hold.load(Ordering::Relaxed) {
            setpoint.flags |= FLAG_HOLD;
        }
        if self.publisher.publish(&setpoint).is_err() {
            self.errors += 1;
        }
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
        for e in events {
            let event = to_io_event(k, self.period_ns, e);
            if self.publisher.publish_io(&event).is_err() {
                self.errors += 1;
            }
        }
    }
}

/// Counts the published cycles for the planner's lead, and keeps the live statistics.
struct CycleHook<'a> {
    live: &'a Live,
    /// The cycle before was late, in the same wake-up.
    behind: bool,
    /// Cycles of the current wake-up.
    burst: u64,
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
pub fn spawn(service: String, period_ns: u64, live: Arc<Live>) -> Result<RtThread, String> {
    let (jobs_tx, jobs) = mpsc::channel::<RtJob>();
    let (done, done_rx) = mpsc::channel::<RtDone>();
    let (ready_tx, ready) = mpsc::channel::<Result<(), String>>();
    std::thread::Builder::new()
        .name("contour-rt".into())
        .spawn(move || {
            contour_interp::rt_alloc::mark_current_thread();
            let publisher = match SetpointPublisher::new(&service, &IpcConfig::default()) {
                Ok(p) => p,
                Err(e) => {
                    let _ = ready_tx.send(Err(e.to_string()));
                    return;
                }
            };
            let _ = ready_tx.send(Ok(()));
            let mut sink = DaemonSink {
                publisher,
                period_ns,
                live: &live,
                last: None,
                errors: 0,
            };
            let mut runner = Runner::new(RtConfig::default());
            while let Ok(job) = jobs.recv() {
                let result = run_job(job, &mut runner, &mut sink);
                if done.send(result).is_err() {
                    break;
                }
            }
        })
        .map_err(|e| format!("cannot start the real-time thread: {e}"))?;
    ready
        .recv()
        .map_err(|_| "the real-time thread ended at start-up".to_owned())??;
    Ok(RtThread {
        jobs: jobs_tx,
        done: done_rx,
    })
}

fn run_job(job: RtJob, runner: &mut Runner, sink: &mut DaemonSink<'_>) -> RtDone {
    let RtJob { mut source, cancel } = job;
    let live = sink.live;
    live.set_phase(Phase::WaitingForConsumer);
    let connected = loop {
        if cancel.load(Ordering::Relaxed) {
            break false;
        }
        if sink
            .publisher
            .wait_for_subscribers(1, Duration::from_millis(50))
        {
            break true;
        }
    };
    if !connected {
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
    sink.errors = 0;
    sink.last = None;
    live.set_phase(Phase::Running);
    let mut hook = CycleHook {
        live,
        behind: false,
        burst: 0,
    };
    let stats = runner.run_with_hook(&mut source, sink, &AtomicBool::new(false), &mut hook);
    let _ = sink.publisher.notify();
    live.set_phase(Phase::Idle);
    RtDone {
        source,
        stats: Some(stats),
        last: sink.last,
        publish_errors: sink.errors,
    }
}
