//! The daemon's real-time thread: owns the iceoryx2 publisher for the daemon's life and runs
//! the interpolation loop ([`Runner`]) once per program, from cycle 0.
//!
//! Before a program's first cycle the thread waits for a consumer to subscribe (a program
//! never runs blind). While the loop runs, the sink and the hook share what status needs
//! through [`Live`], with relaxed atomic stores only: the loop takes no lock.

use crate::run::to_setpoint;
use contour_interp::{RtConfig, Runner, Sample, Sampler, Sink, Stats};
use contour_ipc::{FLAG_HOLD, IpcConfig, SetpointPublisher};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU8, AtomicU32, AtomicU64, Ordering};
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
    /// Set by the motion thread while a feed hold is in force: setpoints carry `FLAG_HOLD`.
    pub hold: AtomicBool,
    phase: AtomicU8,
}

impl Live {
    /// Cycles published in the current run.
    pub fn cycles(&self) -> u64 {
        self.cycles.load(Ordering::Relaxed)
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
    /// The sampler of the program's ring.
    pub sampler: Sampler,
    /// Raised to give up waiting for a consumer (abort before the first cycle).
    pub cancel: Arc<AtomicBool>,
}

/// What a program's run did.
pub struct RtDone {
    /// The sampler, handed back so that its pieces are dropped off the real-time thread.
    pub sampler: Sampler,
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
        self.live.line.store(sample.line, Ordering::Relaxed);
        self.live
            .speed_bits
            .store(sample.speed_mm_s.to_bits(), Ordering::Relaxed);
    }
}

/// Counts the published cycles for the planner's lead.
struct CycleHook<'a>(&'a Live);

impl contour_interp::Hook for CycleHook<'_> {
    #[inline]
    fn after_cycle(&mut self, k: u64) {
        self.0.cycles.store(k + 1, Ordering::Relaxed);
    }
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
    let RtJob {
        mut sampler,
        cancel,
    } = job;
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
            sampler,
            stats: None,
            last: None,
            publish_errors: 0,
        };
    }
    live.cycles.store(0, Ordering::Relaxed);
    sink.errors = 0;
    sink.last = None;
    live.set_phase(Phase::Running);
    let stats = runner.run_with_hook(
        &mut sampler,
        sink,
        &AtomicBool::new(false),
        &mut CycleHook(live),
    );
    let _ = sink.publisher.notify();
    live.set_phase(Phase::Idle);
    RtDone {
        sampler,
        stats: Some(stats),
        last: sink.last,
        publish_errors: sink.errors,
    }
}
