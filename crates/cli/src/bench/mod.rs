//! `contour bench`: run the real-time loop on a planned program and report its timing.
//!
//! The program (a file, or the built-in dense NURBS program of [`default_program`]) is planned
//! offline by [`crate::planned`], exactly as `contour simulate` plans it. A feeding thread keeps
//! the interpolator's piece ring topped up; the real-time loop ([`contour_interp::Runner`],
//! thread `contour-rt`, asking for `SCHED_FIFO` and `mlockall`) samples one setpoint per
//! machine period into a sink that only keeps the last setpoint. After `--seconds` the loop
//! is stopped and the compute-time and wake-up-latency histograms are reported.
//!
//! # Telling work from the machine
//!
//! A cycle's compute time (wall clock, what the target is about) includes whatever took the
//! CPU away inside it. Three figures separate that from the cycle's own work:
//!
//! - the involuntary context switches of the loop's thread during the loop (a preemption
//!   inside the guest; under `SCHED_FIFO` normally none);
//! - *machine noise*: after the loop, the loop's thread (same priority, same CPU set) spins
//!   for [`NOISE_PROBE`] reading the clock, and every gap of at least [`NOISE_GAP_NS`]
//!   between two reads is an interruption it did not cause (interrupts, the hypervisor
//!   running something else). Their rate above the target, times the loop's total compute
//!   time, is the number of cycles expected to exceed the target from noise alone, to compare
//!   with the number that did;
//! - with `--cpu-time`, each cycle's compute also in thread CPU time
//!   ([`Runner::measure_cpu_time`]), which stands still while the thread is descheduled or
//!   the VM's steal time is accounted. It costs a system call per cycle, which measurably
//!   raises the wall-clock tail, so it is off by default. Time the guest kernel does not
//!   know was taken (no steal time reported, interrupts) still counts as CPU time.
//!
//! With `--breakdown` the compute times are also shown by what the cycle did (a plain
//! cycle, one that also prefetches the next piece's new segment, a piece switch on the same
//! segment or onto a new one, a catch-up cycle; see [`breakdown`]).
//!
//! A program shorter than the run is looped: lap `n` is the same pieces with their times
//! shifted by `n` times the program's duration, so the loop never reaches the end of the
//! program and always runs for the requested time. Between laps the setpoints jump back to
//! the program's start (no axis is attached, nothing checks continuity here).

mod breakdown;

use crate::planned::{Origin, Planned, read, read_file};
use crate::program::ProgramArgs;
use crate::rt_stats::{alloc_json, micros, warn_alloc};
use crate::{EXIT_FAILED, EXIT_USAGE};
use breakdown::{Breakdown, CycleLog};
use contour_gcode::Dialect;
use contour_interp::rt::monotonic_ns;
use contour_interp::{
    Feeder, Histogram, LastSink, Piece, RtConfig, Runner, Stats, Summary, channel,
};
use serde_json::json;
use std::fmt::Write as _;
use std::io::Cursor;
use std::path::{Path as FsPath, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread;
use std::time::Duration;

/// Options of `contour bench`.
#[derive(clap::Args)]
pub struct BenchArgs {
    /// The program (the built-in dense NURBS program when left out).
    pub file: Option<PathBuf>,
    #[command(flatten)]
    pub program: ProgramArgs,
    /// How long to run the loop, s.
    #[arg(long, default_value_t = 5.0)]
    pub seconds: f64,
    /// Print one JSON object on stdout (timings in microseconds).
    #[arg(long)]
    pub json: bool,
    /// Also measure each cycle's compute in thread CPU time, to tell work from time the
    /// thread was not running (adds a system call per cycle, which itself raises the
    /// wall-clock tail a little).
    #[arg(long)]
    pub cpu_time: bool,
    /// Also show the compute times by kind of cycle (plain, plain while prefetching a new
    /// segment, piece switch on the same segment or onto a new one, catch-up), to see
    /// what the tail is made of.
    #[arg(long)]
    pub breakdown: bool,
}

/// Items the piece ring holds (the feeder tops it up every [`FEED_PAUSE`]).
const RING_ITEMS: usize = 8192;
/// How long the feeding thread sleeps when the ring is full.
const FEED_PAUSE: Duration = Duration::from_millis(1);
/// Curves in the built-in program.
const DEFAULT_CURVES: usize = 8;
/// Control points per curve of the built-in program (besides the start point).
const DEFAULT_POINTS: usize = 100;
/// The target of the issue: compute p99.99 at most this many µs (125 µs period, 3 axes).
const TARGET_COMPUTE_P99_99_US: f64 = 2.0;
/// The same target, ns.
const TARGET_NS: u64 = 2000;
/// How long the loop's thread spins after the loop to measure the machine's noise.
const NOISE_PROBE: Duration = Duration::from_millis(250);
/// Shortest gap between two clock reads of the noise probe counted as an interruption, ns
/// (a read takes about 25 ns).
const NOISE_GAP_NS: u64 = 1000;

/// The built-in program: a helical ring in XYZ, traced as 8 rational cubic NURBS
/// (LinuxCNC `G5.2 P1 L4` … `G5.3`), each with 100 control points about 2 mm apart
/// (weights alternating 1 and 0.85, radius 40 ± 5 mm, Z waving ±2 mm), at F6000: about
/// 1600 mm of curve, so every cycle evaluates a NURBS (de Boor, rational, arc-length
/// inversion) and never a line.
pub fn default_program() -> String {
    let mut g = String::from(
        "(contour bench: built-in dense NURBS program, 8 rational cubic G5.2 curves in XYZ)\n\
         G21 G90 G17 G64\n",
    );
    let point = |theta: f64| {
        let r = 40.0 + 5.0 * (theta / 2.0).sin();
        (r * theta.cos(), r * theta.sin(), 2.0 * (3.0 * theta).sin())
    };
    let (x, y, z) = point(0.0);
    let _ = writeln!(g, "G0 X{x:.4} Y{y:.4} Z{z:.4}");
    g.push_str("G1 F6000\n");
    let step = 2.0 / 40.0; // rad: about 2 mm between control points
    let mut i = 0usize;
    for _ in 0..DEFAULT_CURVES {
        g.push_str("G5.2 P1 L4\n");
        for _ in 0..DEFAULT_POINTS {
            i += 1;
            let (x, y, z) = point(i as f64 * step);
            let w = if i.is_multiple_of(2) { 1.0 } else { 0.85 };
            let _ = writeln!(g, "X{x:.4} Y{y:.4} Z{z:.4} P{w}");
        }
        g.push_str("G5.3\n");
    }
    g.push_str("M2\n");
    g
}

/// Reads and plans the program, `file` or the built-in one; `Err` carries the exit code.
fn plan(file: Option<&FsPath>, args: &ProgramArgs) -> Result<Planned, u8> {
    let (read, origin) = match file {
        Some(f) => (read_file(f, args)?, Origin::File(f)),
        None => {
            let m = args.machine().map_err(|e| {
                eprintln!("contour: {e}");
                EXIT_USAGE
            })?;
            let text = Cursor::new(default_program().into_bytes());
            let program = args.program(text, Dialect::LinuxCnc, &m);
            (read(program, Origin::BuiltIn, m)?, Origin::BuiltIn)
        }
    };
    let p = read.plan(origin)?;
    if p.plan.pieces.is_empty() || p.plan.duration_s <= 0.0 {
        eprintln!("{}: error: the program has no motion to run", origin.name());
        return Err(EXIT_FAILED);
    }
    Ok(p)
}

/// Hands out the program's pieces forever, lap after lap, times shifted by whole laps.
struct Looper {
    pieces: Vec<Piece>,
    duration_s: f64,
    next: usize,
    lap: u64,
    /// A piece the ring had no room for.
    pending: Option<Piece>,
}

impl Looper {
    fn next_piece(&mut self) -> Piece {
        let mut p = self.pieces[self.next].clone();
        if self.lap > 0 {
            let offset = self.lap as f64 * self.duration_s;
            p.t0_s += offset;
            p.t1_s += offset;
        }
        self.next += 1;
        if self.next == self.pieces.len() {
            self.next = 0;
            self.lap += 1;
        }
        p
    }

    /// Pushes pieces until the ring is full; returns how many went in.
    fn fill(&mut self, feeder: &mut Feeder) -> usize {
        let mut n = 0;
        loop {
            let p = match self.pending.take() {
                Some(p) => p,
                None => self.next_piece(),
            };
            match feeder.push(p) {
                Ok(()) => n += 1,
                Err(p) => {
                    self.pending = Some(p);
                    return n;
                }
            }
        }
    }
}

/// Interruptions of a spinning thread.
struct Noise {
    /// How long it spun, ns.
    spin_ns: u64,
    /// Gaps of at least [`NOISE_GAP_NS`] between two clock reads, ns.
    gaps: Box<Histogram>,
}

impl Noise {
    /// Spins on the calling thread for `duration`, recording every gap of at least
    /// [`NOISE_GAP_NS`] between two consecutive reads of the monotonic clock.
    fn probe(duration: Duration) -> Noise {
        let mut gaps = Box::new(Histogram::new());
        let start = monotonic_ns();
        let end = start + duration.as_nanos() as u64;
        let mut last = start;
        while last < end {
            let now = monotonic_ns();
            if now - last >= NOISE_GAP_NS {
                gaps.record(now - last);
            }
            last = now;
        }
        Noise {
            spin_ns: last - start,
            gaps,
        }
    }

    fn spin_s(&self) -> f64 {
        self.spin_ns as f64 * 1e-9
    }

    /// Interruptions longer than the target.
    fn over_target(&self) -> u64 {
        self.gaps.count_above(TARGET_NS)
    }

    /// Interruptions longer than the target, per second.
    fn over_target_per_s(&self) -> f64 {
        self.over_target() as f64 / self.spin_s()
    }

    /// Share of the spin lost to interruptions.
    fn lost_share(&self) -> f64 {
        self.gaps.mean() * self.gaps.count() as f64 / self.spin_ns as f64
    }

    /// Cycles expected to exceed the target from noise alone: the rate of interruptions
    /// longer than the target times the loop's total compute time.
    fn expected_hits(&self, compute: &Summary) -> f64 {
        self.over_target_per_s() * compute.mean_ns * compute.count as f64 * 1e-9
    }
}

/// What the real-time thread hands back besides the sampler and the sink.
struct RtResult {
    stats: Stats,
    /// Cycles whose compute exceeded the target, wall clock.
    over_target: u64,
    noise: Noise,
    /// Every cycle's compute time (empty without `--breakdown`).
    log: CycleLog,
}

fn us(ns: u64) -> f64 {
    ns as f64 / 1000.0
}

fn row(name: &str, s: &Summary) -> String {
    format!(
        "{name:<18} {:>10.3} {:>10.3} {:>10.3} {:>10.3} {:>10.3}",
        us(s.p50_ns),
        us(s.p99_ns),
        us(s.p99_9_ns),
        us(s.p99_99_ns),
        us(s.max_ns)
    )
}

/// Cycles the `--breakdown` log has room for: the run, and a second more for the time the
/// loop takes to notice the stop.
fn breakdown_capacity(seconds: f64, period_s: f64) -> usize {
    ((seconds + 1.0) / period_s).ceil() as usize
}

/// `contour bench`: returns the exit code. With `--cpu-time`, each cycle is also measured
/// in thread CPU time; with `--breakdown`, the compute times are also reported by kind of
/// cycle.
pub fn run(a: &BenchArgs) -> u8 {
    let (file, seconds, breakdown) = (a.file.as_deref(), a.seconds, a.breakdown);
    let cpu_time = a.cpu_time;
    if !(seconds.is_finite() && seconds > 0.0) {
        eprintln!("contour: --seconds must be a positive number of seconds, got {seconds}");
        return EXIT_USAGE;
    }
    let p = match plan(file, &a.program) {
        Ok(p) => p,
        Err(code) => return code,
    };
    let period_s = p.period_s;
    let m = &p.machine;
    let axes = 3 + [m.axes.a, m.axes.b, m.axes.c]
        .iter()
        .filter(|a| a.is_some())
        .count();
    let (moves, length_mm, program_s) = (p.moves, p.programmed.length(), p.plan.duration_s);
    let pieces = p.plan.pieces;
    let piece_count = pieces.len();

    let start = pieces[0].sample(pieces[0].t0_s).position;
    let (mut feeder, sampler) = channel(RING_ITEMS, period_s, start);
    let kept_pieces = breakdown.then(|| pieces.clone());
    let log_cycles = if breakdown {
        breakdown_capacity(seconds, period_s)
    } else {
        0
    };
    let mut looper = Looper {
        pieces,
        duration_s: program_s,
        next: 0,
        lap: 0,
        pending: None,
    };
    looper.fill(&mut feeder);

    let stop = Arc::new(AtomicBool::new(false));
    let feeding = {
        let stop = Arc::clone(&stop);
        thread::Builder::new()
            .name("contour-feed".into())
            .spawn(move || {
                while !stop.load(Ordering::Relaxed) && !feeder.is_abandoned() {
                    looper.fill(&mut feeder);
                    thread::sleep(FEED_PAUSE);
                }
                feeder.reclaim();
            })
    };
    let feeding = match feeding {
        Ok(h) => h,
        Err(e) => {
            eprintln!("contour: cannot start the feeding thread: {e}");
            return EXIT_USAGE;
        }
    };
    let rt = {
        let stop = Arc::clone(&stop);
        let mut sampler = sampler;
        thread::Builder::new()
            .name("contour-rt".into())
            .spawn(move || {
                contour_interp::rt_alloc::mark_current_thread();
                let mut sink = LastSink::default();
                let mut runner = Runner::new(RtConfig::default()).measure_cpu_time(cpu_time);
                let mut log = CycleLog::with_capacity(log_cycles);
                let stats = if breakdown {
                    runner.run_with_hook(&mut sampler, &mut sink, &stop, &mut log)
                } else {
                    runner.run(&mut sampler, &mut sink, &stop)
                };
                let result = RtResult {
                    stats,
                    over_target: runner.compute_histogram().count_above(TARGET_NS),
                    noise: Noise::probe(NOISE_PROBE),
                    log,
                };
                (result, sampler, sink)
            })
    };
    let rt = match rt {
        Ok(h) => h,
        Err(e) => {
            stop.store(true, Ordering::Relaxed);
            let _ = feeding.join();
            eprintln!("contour: cannot start the real-time thread: {e}");
            return EXIT_USAGE;
        }
    };
    thread::sleep(Duration::from_secs_f64(seconds));
    stop.store(true, Ordering::Relaxed);
    let Ok((result, sampler, sink)) = rt.join() else {
        let _ = feeding.join();
        eprintln!("contour: the real-time thread panicked");
        return EXIT_FAILED;
    };
    let _ = feeding.join();
    // Pieces still in the ring go with the sampler, here, off the real-time thread.
    drop(sampler);
    let sink = std::hint::black_box(sink);

    let breakdown =
        kept_pieces.map(|pieces| Breakdown::new(&result.log, &pieces, program_s, period_s));
    let report = Report {
        stats: result.stats,
        breakdown,
        over_target: result.over_target,
        noise: result.noise,
        period_s,
        axes,
        moves,
        length_mm,
        program_s,
        pieces: piece_count,
        file,
        last_k: sink.last.k,
    };
    warn_alloc(&report.stats.alloc);
    if a.json {
        println!("{}", report.json());
    } else {
        print!("{}", report.table());
    }
    0
}

/// What is printed.
struct Report<'a> {
    stats: Stats,
    breakdown: Option<Breakdown>,
    over_target: u64,
    noise: Noise,
    period_s: f64,
    axes: usize,
    moves: usize,
    length_mm: f64,
    program_s: f64,
    pieces: usize,
    file: Option<&'a FsPath>,
    last_k: u64,
}

impl Report<'_> {
    fn run_s(&self) -> f64 {
        self.stats.cycles as f64 * self.period_s
    }

    fn share(&self, ns: u64) -> f64 {
        ns as f64 / self.stats.period_ns as f64
    }

    fn program_name(&self) -> String {
        self.file.map_or_else(
            || "built-in dense NURBS (8 rational cubic G5.2 curves, XYZ)".to_owned(),
            |f| f.display().to_string(),
        )
    }

    fn json(&self) -> serde_json::Value {
        let s = &self.stats;
        json!({
            "program": self.program_name(),
            "blocks": self.moves,
            "pieces": self.pieces,
            "path_length_mm": self.length_mm,
            "program_duration_s": self.program_s,
            "duration_s": self.run_s(),
            "laps": self.run_s() / self.program_s,
            "axes": self.axes,
            "period_us": s.period_ns as f64 / 1000.0,
            "cycles": s.cycles,
            "wakeups": s.wakeups,
            "overruns": s.overruns,
            "late_cycles": s.late_cycles,
            "starved_cycles": s.starved_cycles,
            "max_burst": s.max_burst,
            "lost_returns": s.lost_returns,
            "compute_us": micros(&s.compute_ns),
            "compute_cpu_us": s.compute_cpu_ns.as_ref().map(micros),
            "latency_us": micros(&s.latency_ns),
            "breakdown": self.breakdown.as_ref().map(Breakdown::json),
            "context_switches": {
                "voluntary": s.context_switches.voluntary,
                "involuntary": s.context_switches.involuntary,
            },
            "alloc": alloc_json(&s.alloc),
            "period_share": {
                "compute_p99_99": self.share(s.compute_ns.p99_99_ns),
                "compute_max": self.share(s.compute_ns.max_ns),
            },
            "target": {
                "compute_p99_99_us": TARGET_COMPUTE_P99_99_US,
                "met": us(s.compute_ns.p99_99_ns) <= TARGET_COMPUTE_P99_99_US,
                "cycles_over": self.over_target,
            },
            "noise": {
                "spin_s": self.noise.spin_s(),
                "gap_threshold_us": us(NOISE_GAP_NS),
                "interruption_us": micros(&self.noise.gaps.summary()),
                "over_target": self.noise.over_target(),
                "over_target_per_s": self.noise.over_target_per_s(),
                "lost_share": self.noise.lost_share(),
                "expected_cycles_over_target": self.noise.expected_hits(&s.compute_ns),
            },
            "rt": {
                "sched_fifo_priority": s.rt.fifo_priority,
                "memory_locked": s.rt.memory_locked,
                "cpu": s.rt.cpu,
                "timer_slack_1ns": s.rt.timer_slack_1ns,
                "degraded": s.rt.degraded,
            },
            "last_cycle": self.last_k,
        })
    }

    fn table(&self) -> String {
        let s = &self.stats;
        let mut t = String::new();
        let _ = writeln!(
            t,
            "program: {}: {} blocks, {} pieces, {:.3} mm, {:.3} s per lap",
            self.program_name(),
            self.moves,
            self.pieces,
            self.length_mm,
            self.program_s
        );
        let _ = writeln!(
            t,
            "ran {:.3} s ({:.2} laps) at {:.3} µs, {} axes: {} cycles, {} wake-ups",
            self.run_s(),
            self.run_s() / self.program_s,
            s.period_ns as f64 / 1000.0,
            self.axes,
            s.cycles,
            s.wakeups
        );
        let _ = writeln!(t);
        let _ = writeln!(
            t,
            "{:<18} {:>10} {:>10} {:>10} {:>10} {:>10}",
            "µs", "p50", "p99", "p99.9", "p99.99", "max"
        );
        let _ = writeln!(t, "{}", row("compute", &s.compute_ns));
        if let Some(cpu) = &s.compute_cpu_ns {
            let _ = writeln!(t, "{}", row("compute, CPU time", cpu));
        }
        let _ = writeln!(t, "{}", row("wake-up latency", &s.latency_ns));
        if s.compute_cpu_ns.is_some() {
            let _ = writeln!(
                t,
                "(CPU time includes reading the CPU clock, a system call: about the difference \
                 of the two p50s)"
            );
        }
        if let Some(b) = &self.breakdown {
            let _ = writeln!(t);
            let _ = writeln!(
                t,
                "{:<22} {:>7} {:>8} {:>8} {:>8} {:>8} {:>8}",
                "compute by cycle, µs", "cycles", "p50", "p99", "p99.9", "max", ">target"
            );
            for r in b.table_rows() {
                let _ = writeln!(t, "{r}");
            }
        }
        let _ = writeln!(t);
        let _ = writeln!(
            t,
            "overruns {}, late cycles {}, starved cycles {}, longest catch-up burst {} cycles",
            s.overruns, s.late_cycles, s.starved_cycles, s.max_burst
        );
        let _ = writeln!(
            t,
            "context switches of the loop's thread: {} involuntary, {} voluntary",
            s.context_switches.involuntary, s.context_switches.voluntary
        );
        let _ = writeln!(
            t,
            "allocations in the loop: {} from the real-time pool, {} reached the system allocator{}",
            s.alloc.pool_allocations,
            s.alloc.fallbacks,
            if s.alloc.rt_alloc {
                ""
            } else {
                " (real-time allocator not installed)"
            }
        );
        let _ = writeln!(
            t,
            "period used by compute: {:.3} % at p99.99, {:.3} % at max",
            100.0 * self.share(s.compute_ns.p99_99_ns),
            100.0 * self.share(s.compute_ns.max_ns)
        );
        let p9999 = us(s.compute_ns.p99_99_ns);
        let _ = writeln!(
            t,
            "target compute p99.99 <= {TARGET_COMPUTE_P99_99_US:.3} µs: {} ({p9999:.3} µs); {} \
             cycles over {TARGET_COMPUTE_P99_99_US:.3} µs",
            if p9999 <= TARGET_COMPUTE_P99_99_US {
                "met"
            } else {
                "NOT met"
            },
            self.over_target
        );
        let n = &self.noise;
        let _ = writeln!(
            t,
            "machine noise: spinning {:.3} s, the loop's thread was interrupted {} times for \
             more than {TARGET_COMPUTE_P99_99_US:.3} µs ({:.0} per s, longest {:.3} µs, {:.2} % \
             of the time), so {:.1} cycles over {TARGET_COMPUTE_P99_99_US:.3} µs are expected \
             from noise alone",
            n.spin_s(),
            n.over_target(),
            n.over_target_per_s(),
            us(n.gaps.max()),
            100.0 * n.lost_share(),
            n.expected_hits(&s.compute_ns)
        );
        let fifo = s.rt.fifo_priority.map_or_else(
            || "no (normal scheduler)".to_owned(),
            |p| format!("yes, priority {p}"),
        );
        let _ = writeln!(
            t,
            "real-time setup: SCHED_FIFO {fifo}; mlockall {}; timer slack 1 ns {}{}",
            if s.rt.memory_locked { "yes" } else { "no" },
            if s.rt.timer_slack_1ns { "yes" } else { "no" },
            if s.rt.degraded {
                " (degraded: latency figures are not those of an RT system)"
            } else {
                ""
            }
        );
        t
    }
}
