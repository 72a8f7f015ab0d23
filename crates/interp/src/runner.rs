//! The real-time loop: wake at absolute deadlines, compute every due cycle in order, publish.
//!
//! Cycle `k` is due at `start + k·T_ns` (computed from the integer `k`, never accumulated),
//! with `start` one period after the loop starts. At each wake-up the runner computes all
//! cycles that are due, oldest first: a late wake-up publishes every missed cycle, so the
//! published `k` run 0, 1, 2, … without gap or duplicate whatever the scheduling.
//!
//! A cycle that starts more than one period after its deadline (that is, after the next
//! cycle's deadline) is *late*: it carries [`FLAG_LATE`] and counts in
//! [`Stats::late_cycles`]. An *overrun* is counted each time the loop falls behind like this:
//! a wake-up later than one period after its deadline, or, within a catch-up burst, a cycle
//! that is late again after the one before it was not (a cycle whose computation took more
//! than a period). A late wake-up followed by its catch-up burst is one overrun.
//!
//! Per cycle the runner reads the clock once (vDSO, no system call), calls
//! [`Source::step`] (a [`Sampler`]'s, or a wrapper's), [`Sink::publish`] and the [`Hook`],
//! and records the compute time in a preallocated [`Histogram`]; per wake-up it reads the
//! clock once more and records the latency. The only system call is the sleep
//! (`clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)`). Diagnosis only
//! ([`Runner::measure_cpu_time`]): each cycle's compute is also measured in thread CPU time,
//! at the cost of one more system call per cycle.
//!
//! The loop's thread is marked real-time for the [real-time allocator](crate::rt_alloc): if
//! the binary installs it, whatever the sink allocates (iceoryx2's per-sample `Rc`) comes
//! from its preallocated pool, and [`Stats::alloc`] counts what still reached the system
//! allocator.

use crate::hist::{Histogram, Summary};
use crate::rt::{
    ContextSwitches, RtConfig, RtStatus, monotonic_ns, setup_current_thread, sleep_until,
    thread_cpu_ns,
};
use crate::rt_alloc::{self, LoopAlloc};
use crate::sampler::{FLAG_END, FLAG_IO, FLAG_LATE, Sampler, Source};
use crate::sink::Sink;
use core::sync::atomic::{AtomicBool, Ordering};
use core::time::Duration;
use std::boxed::Box;
use std::sync::Arc;
use std::thread::{self, JoinHandle};

/// Called after each cycle has been published, inside the measured compute time. The default
/// method does nothing; with [`NoHook`] the call compiles to nothing.
pub trait Hook {
    /// After cycle `k` was published.
    #[inline(always)]
    fn after_cycle(&mut self, k: u64) {
        let _ = k;
    }

    /// After a wake-up was timed, before its cycles: the wake-up latency (wake-up time minus
    /// deadline), ns. Inside the measured compute time of the wake-up's first cycle (which
    /// starts at the wake-up), unless CPU time is measured too.
    #[inline(always)]
    fn woke(&mut self, latency_ns: u64) {
        let _ = latency_ns;
    }

    /// After cycle `k` was timed: its compute time (as recorded in [`Stats::compute_ns`]),
    /// ns, and its flags ([`FLAG_LATE`] and the sampler's). Outside the measured compute
    /// time; live statistics are kept with it.
    #[inline(always)]
    fn timed(&mut self, k: u64, compute_ns: u64, flags: u32) {
        let _ = (k, compute_ns, flags);
    }
}

/// The hook that does nothing (zero cost).
#[derive(Debug, Clone, Copy, Default)]
pub struct NoHook;

impl Hook for NoHook {}

/// Test hook: sleeps `delay` after every `every`-th cycle (cycles `every − 1`, `2·every − 1`,
/// …), making the loop late on purpose.
#[derive(Debug, Clone, Copy)]
pub struct DelayHook {
    /// Period of the delays, in cycles (0 disables them).
    pub every: u64,
    /// How long each delay lasts.
    pub delay: Duration,
}

impl Hook for DelayHook {
    fn after_cycle(&mut self, k: u64) {
        if self.every != 0 && k % self.every == self.every - 1 {
            thread::sleep(self.delay);
        }
    }
}

/// Why the loop stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub enum StopReason {
    /// The end of the program was published.
    #[default]
    End,
    /// The stop flag was raised.
    Stopped,
}

/// What a run did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Stats {
    /// Why it stopped.
    pub stop: StopReason,
    /// The deadline period, ns.
    pub period_ns: u64,
    /// Cycles published (cycles `0..cycles`).
    pub cycles: u64,
    /// Wake-ups.
    pub wakeups: u64,
    /// Times the loop fell more than one period behind (late wake-ups, and cycles whose
    /// computation overran; see the module docs).
    pub overruns: u64,
    /// Cycles started more than one period after their deadline ([`FLAG_LATE`]).
    pub late_cycles: u64,
    /// Most cycles computed in one wake-up.
    pub max_burst: u64,
    /// Starved cycles (no piece yet; position held).
    pub starved_cycles: u64,
    /// Pieces the sampler had to leak (0 unless the return ring overflowed).
    pub lost_returns: u64,
    /// Compute time per cycle (step + publish + hook), wall clock, ns.
    pub compute_ns: Summary,
    /// The same compute time in thread CPU time, ns: it leaves out time the thread was not
    /// running (preempted, or the VM descheduled). `None` unless
    /// [`Runner::measure_cpu_time`] was set.
    pub compute_cpu_ns: Option<Summary>,
    /// Wake-up latency (wake-up time minus deadline), ns.
    pub latency_ns: Summary,
    /// Context switches of the loop's thread during the loop (each sleep is a voluntary one).
    pub context_switches: ContextSwitches,
    /// Allocations of the loop, through the real-time allocator.
    pub alloc: LoopAlloc,
    /// What the thread setup got.
    pub rt: RtStatus,
}

/// The deadline period in ns for a sampling period in s (rounded to the nearest ns).
pub fn period_ns(period_s: f64) -> u64 {
    ((period_s * 1e9).round() as u64).max(1)
}

/// Runs the real-time loop; owns the preallocated histograms, reusable across runs.
#[derive(Debug, Clone)]
pub struct Runner {
    config: RtConfig,
    cpu_time: bool,
    compute: Box<Histogram>,
    compute_cpu: Box<Histogram>,
    latency: Box<Histogram>,
}

impl Runner {
    /// A runner that will set its thread up with `config`.
    pub fn new(config: RtConfig) -> Runner {
        Runner {
            config,
            cpu_time: false,
            compute: Box::new(Histogram::new()),
            compute_cpu: Box::new(Histogram::new()),
            latency: Box::new(Histogram::new()),
        }
    }

    /// Also measures each cycle's compute in thread CPU time ([`Stats::compute_cpu_ns`]), to
    /// tell work from preemption: a diagnosis for benchmarks, since it adds one system call
    /// (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)`) and one clock read per cycle, outside the
    /// wall-clock compute time.
    pub fn measure_cpu_time(mut self, on: bool) -> Runner {
        self.cpu_time = on;
        self
    }

    /// The thread setup asked for.
    pub fn config(&self) -> &RtConfig {
        &self.config
    }

    /// Compute time per cycle of the last run, ns.
    pub fn compute_histogram(&self) -> &Histogram {
        &self.compute
    }

    /// Compute time per cycle of the last run in thread CPU time, ns (empty unless
    /// [`Runner::measure_cpu_time`]).
    pub fn compute_cpu_histogram(&self) -> &Histogram {
        &self.compute_cpu
    }

    /// Wake-up latency of the last run, ns.
    pub fn latency_histogram(&self) -> &Histogram {
        &self.latency
    }

    /// Marks the calling thread real-time ([`rt_alloc::mark_current_thread`]), sets it up
    /// (see [`setup_current_thread`]) and runs the loop on it from cycle 0 until the end of
    /// the program or until `stop` is raised. The thread keeps its mark and its scheduling
    /// afterwards, and memory stays locked.
    pub fn run<Src: Source, S: Sink>(
        &mut self,
        sampler: &mut Src,
        sink: &mut S,
        stop: &AtomicBool,
    ) -> Stats {
        self.run_with_hook(sampler, sink, stop, &mut NoHook)
    }

    /// [`Runner::run`] with a hook called after each cycle (tests inject delays with it).
    pub fn run_with_hook<Src: Source, S: Sink, H: Hook>(
        &mut self,
        sampler: &mut Src,
        sink: &mut S,
        stop: &AtomicBool,
        hook: &mut H,
    ) -> Stats {
        rt_alloc::mark_current_thread();
        let pooled = rt_alloc::serves_current_thread();
        let rt = setup_current_thread(&self.config);
        let period = period_ns(sampler.period_s());
        self.compute.reset();
        self.compute_cpu.reset();
        self.latency.reset();
        let cpu_time = self.cpu_time;
        let starved_before = sampler.starved_cycles();
        let lost_before = sampler.lost_returns();
        let switches_before = ContextSwitches::current_thread();
        let alloc_before = rt_alloc::thread_counts();

        let mut stats = Stats {
            period_ns: period,
            rt,
            ..Stats::default()
        };
        let start = monotonic_ns() + period;
        let deadline = |k: u64| start.saturating_add(k.saturating_mul(period));
        let mut k: u64 = 0;
        stats.stop = 'run: loop {
            let target = deadline(k);
            sleep_until(target);
            let wake = monotonic_ns();
            self.latency.record(wake.saturating_sub(target));
            hook.woke(wake.saturating_sub(target));
            stats.wakeups += 1;
            let mut burst = 0;
            let mut behind = false;
            // With CPU time, each cycle's wall clock starts after the CPU clock's system call.
            let mut cpu = if cpu_time { thread_cpu_ns() } else { 0 };
            let mut now = if cpu_time { monotonic_ns() } else { wake };
            loop {
                if stop.load(Ordering::Relaxed) {
                    break 'run StopReason::Stopped;
                }
                let mut flags = 0;
                let late = now > deadline(k + 1);
                if late {
                    flags |= FLAG_LATE;
                    stats.late_cycles += 1;
                    if !behind {
                        stats.overruns += 1;
                    }
                }
                behind = late;
                let out = sampler.step(k);
                flags |= out.flags;
                sink.publish(k, &out.sample, flags);
                if out.flags & FLAG_IO != 0 {
                    sink.publish_io(k, sampler.io_events());
                }
                hook.after_cycle(k);
                let done = monotonic_ns();
                self.compute.record(done.saturating_sub(now));
                if cpu_time {
                    let c = thread_cpu_ns();
                    self.compute_cpu.record(c.saturating_sub(cpu));
                    cpu = c;
                }
                hook.timed(k, done.saturating_sub(now), flags);
                burst += 1;
                stats.max_burst = stats.max_burst.max(burst);
                k += 1;
                if flags & FLAG_END != 0 {
                    break 'run StopReason::End;
                }
                now = if cpu_time { monotonic_ns() } else { done };
                if deadline(k) > now {
                    break;
                }
            }
        };
        stats.alloc = LoopAlloc::between(pooled, alloc_before, rt_alloc::thread_counts());
        stats.context_switches = ContextSwitches::current_thread().since(switches_before);
        stats.cycles = k;
        stats.starved_cycles = sampler.starved_cycles() - starved_before;
        stats.lost_returns = sampler.lost_returns() - lost_before;
        stats.compute_ns = self.compute.summary();
        stats.compute_cpu_ns = cpu_time.then(|| self.compute_cpu.summary());
        stats.latency_ns = self.latency.summary();
        stats
    }
}

/// Spawns a thread named `contour-rt` that runs the loop on `sampler` and `sink` and hands
/// everything back when it ends, so that the pieces still held are dropped off the real-time
/// thread. For a sink that is not `Send` (iceoryx2 ports), spawn a thread yourself, build the
/// sink in it and call [`Runner::run`] there.
pub fn spawn<S, H>(
    config: RtConfig,
    mut sampler: Sampler,
    mut sink: S,
    mut hook: H,
    stop: Arc<AtomicBool>,
) -> std::io::Result<JoinHandle<(Stats, Sampler, S)>>
where
    S: Sink + Send + 'static,
    H: Hook + Send + 'static,
{
    thread::Builder::new()
        .name("contour-rt".into())
        .spawn(move || {
            let mut runner = Runner::new(config);
            let stats = runner.run_with_hook(&mut sampler, &mut sink, &stop, &mut hook);
            (stats, sampler, sink)
        })
}
