//! `contour bench`: run the real-time loop on a planned program and report its timing.
//!
//! The program (a file, or the built-in dense NURBS program of [`default_program`]) is planned
//! offline with [`plan_all`] exactly as `contour simulate` plans it. A feeding thread keeps
//! the interpolator's piece ring topped up; the real-time loop ([`contour_interp::Runner`],
//! thread `contour-rt`, asking for `SCHED_FIFO` and `mlockall`) samples one setpoint per
//! machine period into a sink that only keeps the last setpoint. After `--seconds` the loop
//! is stopped and the compute-time and wake-up-latency histograms are reported.
//!
//! A program shorter than the run is looped: lap `n` is the same pieces with their times
//! shifted by `n` times the program's duration, so the loop never reaches the end of the
//! program and always runs for the requested time. Between laps the setpoints jump back to
//! the program's start (no axis is attached, nothing checks continuity here).

use crate::check::{machine, open};
use crate::report::render;
use crate::simulate::machine_limits;
use crate::{EXIT_FAILED, EXIT_USAGE, ProgramArgs};
use contour_gcode::program::{Output, Program};
use contour_gcode::{Dialect, Severity};
use contour_interp::{Feeder, NoHook, Piece, RtConfig, Sample, Sink, Stats, Summary, channel};
use contour_machine::Machine;
use contour_plan::offline::{Builder, plan_all};
use serde_json::json;
use std::fmt::Write as _;
use std::io::{BufRead, Cursor};
use std::path::Path as FsPath;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread;
use std::time::Duration;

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

/// The program turned into pieces.
struct Planned {
    pieces: Vec<Piece>,
    duration_s: f64,
    moves: usize,
    length_mm: f64,
}

/// Builds the planner inputs of `program` and plans them; `Err` carries the exit code.
fn plan<R: BufRead>(
    program: Program<R>,
    file: Option<&FsPath>,
    m: &Machine,
) -> Result<Planned, u8> {
    let name = file.map_or_else(|| "<built-in>".to_owned(), |f| f.display().to_string());
    let mut builder = Builder::default();
    let mut moves = 0;
    let mut failed = false;
    for item in program {
        match item {
            Output::Command(c) => {
                moves += usize::from(matches!(c, contour_gcode::command::Command::Move(_)));
                if let Err(e) = builder.command(&c, m.gcode.arc_radius_tolerance_mm) {
                    eprintln!(
                        "{name}:{}: error: cannot build the path: {:?}",
                        e.line, e.error
                    );
                    failed = true;
                }
            }
            Output::Diagnostic(d) => {
                match file {
                    Some(f) => eprintln!("{}", render(f, &d)),
                    None => eprintln!("{name}:{d}"),
                }
                failed |= d.severity == Severity::Error;
            }
        }
    }
    if failed {
        return Err(EXIT_FAILED);
    }
    let (programmed, inputs) = builder.finish();
    let window = m.interpolator.lookahead_blocks as usize;
    let plan = plan_all(inputs, machine_limits(m), window).map_err(|e| {
        eprintln!("{name}:{}: error: cannot plan: {:?}", e.line, e.error);
        EXIT_FAILED
    })?;
    if plan.pieces.is_empty() || plan.duration_s <= 0.0 {
        eprintln!("{name}: error: the program has no motion to run");
        return Err(EXIT_FAILED);
    }
    Ok(Planned {
        pieces: plan.pieces,
        duration_s: plan.duration_s,
        moves,
        length_mm: programmed.length(),
    })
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

/// The benchmark's sink: keeps the last setpoint only (read after the run, so the sampling
/// cannot be optimised away), as a transport copies a setpoint out and returns.
#[derive(Debug, Default, Clone, Copy)]
struct LastSink {
    last: Sample,
    k: u64,
    flags: u32,
}

impl Sink for LastSink {
    #[inline]
    fn publish(&mut self, k: u64, sample: &Sample, flags: u32) {
        self.last = *sample;
        self.k = k;
        self.flags = flags;
    }
}

fn us(ns: u64) -> f64 {
    ns as f64 / 1000.0
}

fn summary_json(s: &Summary) -> serde_json::Value {
    json!({
        "p50": us(s.p50_ns),
        "p99": us(s.p99_ns),
        "p99_9": us(s.p99_9_ns),
        "p99_99": us(s.p99_99_ns),
        "max": us(s.max_ns),
        "mean": s.mean_ns / 1000.0,
        "min": us(s.min_ns),
        "count": s.count,
    })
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

/// `contour bench`: returns the exit code.
pub fn run(file: Option<&FsPath>, args: &ProgramArgs, seconds: f64, as_json: bool) -> u8 {
    if !(seconds.is_finite() && seconds > 0.0) {
        eprintln!("contour: --seconds must be a positive number of seconds, got {seconds}");
        return EXIT_USAGE;
    }
    let m = match machine(args) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("contour: {e}");
            return EXIT_USAGE;
        }
    };
    let planned = match file {
        Some(f) => match open(f, args, &m) {
            Ok((program, _)) => plan(program, Some(f), &m),
            Err(e) => {
                eprintln!("contour: {e}");
                return EXIT_USAGE;
            }
        },
        None => {
            let text = Cursor::new(default_program().into_bytes());
            let program = Program::new(text, Dialect::LinuxCnc, m.interp_config())
                .strict(args.strict)
                .block_delete(args.block_delete);
            plan(program, None, &m)
        }
    };
    let p = match planned {
        Ok(p) => p,
        Err(code) => return code,
    };
    let period_s = machine_limits(&m).period_s;
    let axes = 3 + [m.axes.a, m.axes.b, m.axes.c]
        .iter()
        .filter(|a| a.is_some())
        .count();
    let (moves, length_mm, program_s, pieces) =
        (p.moves, p.length_mm, p.duration_s, p.pieces.len());

    let start = p.pieces[0].sample(p.pieces[0].t0_s).position;
    let (mut feeder, sampler) = channel(RING_ITEMS, period_s, start);
    let mut looper = Looper {
        pieces: p.pieces,
        duration_s: p.duration_s,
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
    let rt = contour_interp::spawn(
        RtConfig::default(),
        sampler,
        LastSink::default(),
        NoHook,
        Arc::clone(&stop),
    );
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
    let Ok((stats, sampler, sink)) = rt.join() else {
        let _ = feeding.join();
        eprintln!("contour: the real-time thread panicked");
        return EXIT_FAILED;
    };
    let _ = feeding.join();
    // Pieces still in the ring go with the sampler, here, off the real-time thread.
    drop(sampler);
    let sink = std::hint::black_box(sink);

    let report = Report {
        stats,
        period_s,
        axes,
        moves,
        length_mm,
        program_s,
        pieces,
        file,
        last_k: sink.k,
    };
    if as_json {
        println!("{}", report.json());
    } else {
        print!("{}", report.table());
    }
    0
}

/// What is printed.
struct Report<'a> {
    stats: Stats,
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
            "compute_us": summary_json(&s.compute_ns),
            "latency_us": summary_json(&s.latency_ns),
            "period_share": {
                "compute_p99_99": self.share(s.compute_ns.p99_99_ns),
                "compute_max": self.share(s.compute_ns.max_ns),
            },
            "target": {
                "compute_p99_99_us": TARGET_COMPUTE_P99_99_US,
                "met": us(s.compute_ns.p99_99_ns) <= TARGET_COMPUTE_P99_99_US,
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
        let _ = writeln!(t, "{}", row("wake-up latency", &s.latency_ns));
        let _ = writeln!(t);
        let _ = writeln!(
            t,
            "overruns {}, late cycles {}, starved cycles {}, longest catch-up burst {} cycles",
            s.overruns, s.late_cycles, s.starved_cycles, s.max_burst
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
            "target compute p99.99 <= {TARGET_COMPUTE_P99_99_US:.3} µs: {} ({p9999:.3} µs)",
            if p9999 <= TARGET_COMPUTE_P99_99_US {
                "met"
            } else {
                "NOT met"
            }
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
