//! `contour plan` and `contour simulate`: plan a program offline, sample it at the machine
//! period, write the trace CSV and check it with the verifier.
//!
//! Both run the lookahead planner (`contour_plan::lookahead`) over the whole program with the
//! machine's window, exactly as the daemon feeds it, and sample the pieces at `t = k·T` with
//! the same rule as the real-time loop.

use crate::check::{machine, open};
use crate::plot::contour::Contour;
use crate::progress::{Bar, Unit};
use crate::{EXIT_FAILED, EXIT_USAGE, ProgramArgs};
use contour_gcode::Severity;
use contour_gcode::command::Command;
use contour_gcode::program::Output;
use contour_machine::Machine;
use contour_plan::compress::SmoothingStats;
use contour_plan::offline::{
    Builder, Input, Offline, io_events, plan_all_with_inputs, sample, sample_count,
};
use contour_plan::verify::verify_executed;
use contour_plan::{Limits, Path, blend, program_lower_bound};
use serde_json::json;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path as FsPath, PathBuf};

/// A planned program.
pub(crate) struct Planned {
    /// The path as programmed (what the trace is checked against).
    pub programmed: Path,
    /// The path as executed (corners blended).
    pub path: Path,
    /// The pieces and the planner's counters.
    pub plan: Offline,
    /// Move blocks read.
    pub moves: usize,
    /// The machine's axis limits.
    pub limits: Limits,
    /// Interpolation period, s.
    pub period_s: f64,
    /// The machine has rotary axes (traces carry six positions).
    pub rotary: bool,
    /// Lookahead window, segments.
    pub window: usize,
    /// What the smoothing of dense lines did.
    pub smoothing: SmoothingStats,
    /// The contour as programmed behind cutter-compensated moves.
    pub contour: Contour,
}

/// A program read and turned into planner inputs.
pub(crate) struct Read {
    /// The machine it runs on.
    pub machine: Machine,
    /// Move blocks read.
    pub blocks: usize,
    /// The path as programmed.
    pub programmed: Path,
    /// The planner's inputs (blended segments, stops, dwells).
    pub inputs: Vec<Input>,
    /// What the smoothing of dense lines did.
    pub smoothing: SmoothingStats,
    /// The contour as programmed behind cutter-compensated moves.
    pub contour: Contour,
}

/// Reads `file` on the machine of `args` into planner inputs, printing every diagnostic;
/// `Err` carries the exit code.
pub(crate) fn read_program(file: &FsPath, args: &ProgramArgs) -> Result<Read, u8> {
    let m = machine(args).map_err(|e| {
        eprintln!("contour: {e}");
        EXIT_USAGE
    })?;
    let (program, _) = open(file, args, &m).map_err(|e| {
        eprintln!("contour: {e}");
        EXIT_USAGE
    })?;
    let mut builder = Builder::for_machine(m.planner_limits());
    let mut blocks = 0;
    let mut failed = false;
    let mut contour = Contour::default();
    for item in program {
        match item {
            Output::Command(c) => {
                if let Command::Move(mv) = &c {
                    blocks += 1;
                    contour.push(mv, m.gcode.arc_radius_tolerance_mm);
                }
                if let Err(e) = builder.command(&c, m.gcode.arc_radius_tolerance_mm) {
                    eprintln!(
                        "{}:{}: error: cannot build the path: {}",
                        file.display(),
                        e.line,
                        e.error
                    );
                    failed = true;
                }
            }
            Output::Diagnostic(d) => {
                eprintln!("{}", crate::report::render(file, &d));
                failed |= d.severity == Severity::Error;
            }
        }
    }
    if failed {
        return Err(EXIT_FAILED);
    }
    let smoothing = builder.smoothing();
    let (programmed, inputs) = builder.finish();
    Ok(Read {
        machine: m,
        blocks,
        programmed,
        inputs,
        smoothing,
        contour,
    })
}

/// Reads, plans and reports errors; `Err` carries the exit code.
pub(crate) fn plan_file(file: &FsPath, args: &ProgramArgs) -> Result<Planned, u8> {
    plan_read(file, read_program(file, args)?)
}

/// Plans a program read from `file` and reports errors; `Err` carries the exit code.
fn plan_read(file: &FsPath, read: Read) -> Result<Planned, u8> {
    let Read {
        machine: m,
        blocks: moves,
        programmed,
        inputs,
        smoothing,
        contour,
    } = read;
    let path = Path {
        segments: inputs
            .iter()
            .filter_map(|i| match i {
                Input::Segment(s) => Some(s.clone()),
                _ => None,
            })
            .collect(),
    };
    let ml = m.planner_limits();
    let window = m.interpolator.lookahead_blocks as usize;
    let plan = {
        let _planning = crate::progress::busy("planning");
        plan_on_machine(file, inputs, &m)?
    };
    let rotary = m.has_rotary_axes();
    Ok(Planned {
        programmed,
        path,
        plan,
        moves,
        limits: ml.limits,
        period_s: ml.period_s,
        rotary,
        window,
        smoothing,
        contour,
    })
}

/// Plans `inputs` on machine `m` (its limits, lookahead window and simulated inputs) as
/// `contour simulate` plans them; a planning error is reported at its line of `file` and
/// becomes the exit code.
pub(crate) fn plan_on_machine(
    file: &FsPath,
    inputs: Vec<Input>,
    m: &Machine,
) -> Result<Offline, u8> {
    let window = m.interpolator.lookahead_blocks as usize;
    plan_all_with_inputs(
        inputs,
        m.planner_limits(),
        window,
        std::sync::Arc::new(m.sim_inputs()),
    )
    .map_err(|e| {
        eprintln!(
            "{}:{}: error: cannot plan: {}",
            file.display(),
            e.line,
            e.error
        );
        EXIT_FAILED
    })
}

/// `contour plan`: the summary; with `optimum`, the jerk-limited optimum and the ratio to it.
pub fn run_plan(file: &FsPath, args: &ProgramArgs, as_json: bool, optimum: bool) -> u8 {
    let read = match read_program(file, args) {
        Ok(r) => r,
        Err(code) => return code,
    };
    // The bound is taken on the planner's inputs: the path as executed (with its blends),
    // its exact stops and dwells, on the same machine, as the plan is.
    let bound = program_lower_bound(&read.inputs, &read.machine.planner_limits(), 0.05);
    let reference = if optimum {
        let _solving = crate::progress::busy("jerk-limited optimum");
        let m = read.machine.planner_limits();
        match contour_optimum::optimum(&read.inputs, &m, &contour_optimum::Settings::default()) {
            Ok(o) => Some(o),
            Err(e) => {
                eprintln!("{}: error: no optimum: {e}", file.display());
                return EXIT_FAILED;
            }
        }
    } else {
        None
    };
    let p = match plan_read(file, read) {
        Ok(p) => p,
        Err(code) => return code,
    };
    let st = &p.plan.stats;
    let b = &st.binding;
    let mut summary = json!({
        "blocks": p.moves,
        "segments": p.path.segments.len(),
        "path_length_mm": p.programmed.length(),
        "duration_s": p.plan.duration_s,
        "lower_bound_s": bound.duration_s,
        "ratio_to_bound": p.plan.duration_s / bound.duration_s,
        "stops": st.stops,
        "lookahead_blocks": p.window,
        "binding_s": {
            "accelerating_or_braking_freely": b.free_s,
            "programmed_feed": b.feed_s,
            "axis_or_curvature_limits": b.geometry_s,
            "junctions": b.junction_s,
            "exact_stops": b.stop_s,
            "lookahead_window": b.window_s,
        },
        "window_limited_lines": st.window_limited_lines,
        "recovery_steps": st.recovery_steps,
        "smoothing": {
            "lines_in": p.smoothing.lines_in,
            "curves_out": p.smoothing.curves_out,
            "max_deviation_mm": p.smoothing.max_deviation_mm,
        },
    });
    if let Some(o) = &reference {
        let stalls = o.stalls();
        summary["optimum_s"] = json!(o.duration_s);
        summary["ratio_to_optimum"] = json!(p.plan.duration_s / o.duration_s);
        summary["optimum_sections"] = json!(o.sections.len());
        summary["optimum_stalled_sections"] = json!(stalls.sections);
        summary["optimum_stalled_gain"] = json!(stalls.largest_gain);
    }
    if as_json {
        println!("{summary}");
    } else if !crate::progress::quiet() {
        println!(
            "{}: {} blocks, {:.3} mm, {:.3} s planned, {} exact stops; velocity/acceleration bound {:.3} s (ratio {:.3})",
            file.display(),
            p.moves,
            p.programmed.length(),
            p.plan.duration_s,
            st.stops,
            bound.duration_s,
            p.plan.duration_s / bound.duration_s
        );
        if let Some(o) = &reference {
            println!(
                "  jerk-limited optimum {:.3} s (planned/optimum {:.3})",
                o.duration_s,
                p.plan.duration_s / o.duration_s
            );
            let stalls = o.stalls();
            if stalls.sections > 0 {
                println!(
                    "  {} of {} sections of the optimum ended where the solver stalled (the step before gained {:.1e} of the time at most)",
                    stalls.sections,
                    o.sections.len(),
                    stalls.largest_gain
                );
            }
        }
        println!(
            "  time bound by: feed {:.3} s, axis/curvature {:.3} s, junctions {:.3} s, exact stops {:.3} s, lookahead window {:.3} s, free acceleration {:.3} s",
            b.feed_s, b.geometry_s, b.junction_s, b.stop_s, b.window_s, b.free_s
        );
        let sm = &p.smoothing;
        if sm.curves_out > 0 {
            println!(
                "  smoothing: {} lines into {} curves, largest deviation {:.4} mm",
                sm.lines_in, sm.curves_out, sm.max_deviation_mm
            );
        }
        if !st.window_limited_lines.is_empty() {
            let lines: Vec<String> = st
                .window_limited_lines
                .iter()
                .take(10)
                .map(|l| l.to_string())
                .collect();
            println!(
                "  the {}-block window limited the feed at lines {}{}",
                p.window,
                lines.join(", "),
                if st.window_limited_lines.len() > 10 {
                    ", ..."
                } else {
                    ""
                }
            );
        }
    }
    0
}

/// The files `contour simulate` writes.
pub struct Outputs<'a> {
    /// The trace CSV.
    pub trace: Option<&'a PathBuf>,
    /// The I/O events CSV.
    pub events: Option<&'a PathBuf>,
}

/// `contour simulate`: sample at the period, optionally write the trace and the I/O events,
/// optionally verify.
pub fn run_simulate(
    file: &FsPath,
    args: &ProgramArgs,
    outputs: Outputs<'_>,
    as_json: bool,
    check: bool,
) -> u8 {
    let p = match plan_file(file, args) {
        Ok(p) => p,
        Err(code) => return code,
    };
    let trace = outputs.trace;
    let io = io_events(&p.plan.pieces, p.period_s);
    if let Some(path) = outputs.events {
        let written = File::create(path)
            .and_then(|f| crate::events::write_all(&mut BufWriter::new(f), &io, p.period_s));
        if let Err(e) = written {
            eprintln!("contour: {}: {e}", path.display());
            return EXIT_USAGE;
        }
    }
    let steps = sample_count(p.plan.duration_s, p.period_s);
    let mut writer = match trace.map(File::create).transpose() {
        Ok(f) => f.map(BufWriter::new),
        Err(e) => {
            eprintln!(
                "contour: {}: {e}",
                trace.map(|t| t.display().to_string()).unwrap_or_default()
            );
            return EXIT_USAGE;
        }
    };
    let axes = if p.rotary { 6 } else { 3 };
    let mut samples = Vec::with_capacity(if check { steps as usize + 1 } else { 0 });
    // Whether each sample's piece ran under SOFT (the verifier checks jerk only there).
    let mut soft = Vec::with_capacity(samples.capacity());
    let mut cursor = 0;
    let write = |w: &mut BufWriter<File>, row: String| w.write_all(row.as_bytes());
    if let Some(w) = writer.as_mut() {
        let header = if p.rotary {
            "t,x,y,z,a,b,c,v,line\n"
        } else {
            "t,x,y,z,v,line\n"
        };
        if let Err(e) = w.write_all(header.as_bytes()) {
            eprintln!("contour: trace: {e}");
            return EXIT_USAGE;
        }
    }
    let mut bar = Bar::new(steps, "sampling", Unit::Samples);
    for k in 0..steps {
        let t = k as f64 * p.period_s;
        let Some(sp) = sample(&p.plan.pieces, k, p.period_s, &mut cursor) else {
            break;
        };
        bar.inc(1);
        let (pos, v) = (sp.position, sp.speed_mm_s);
        if let Some(w) = writer.as_mut() {
            let mut row = format!("{t}");
            for x in &pos[..axes] {
                row.push_str(&format!(",{x}"));
            }
            row.push_str(&format!(",{v},{}\n", sp.line));
            if let Err(e) = write(w, row) {
                eprintln!("contour: trace: {e}");
                return EXIT_USAGE;
            }
        }
        if check {
            samples.push(pos);
            let piece = p.plan.pieces.get(cursor).or(p.plan.pieces.last());
            soft.push(piece.is_none_or(|piece| piece.segment.modes.soft));
        }
    }
    drop(bar);
    if let Some(Err(e)) = writer.as_mut().map(|w| w.flush()) {
        eprintln!("contour: trace: {e}");
        return EXIT_USAGE;
    }
    let mut code = 0;
    let mut verdict = serde_json::Value::Null;
    if check {
        let verifying = crate::progress::busy("verifying");
        let report = verify_executed(&samples, &soft, p.period_s, &p.programmed, &p.limits);
        drop(verifying);
        let worst =
            |peaks: &[contour_plan::Peak; 6]| peaks.iter().map(|x| x.ratio).fold(0.0, f64::max);
        let tolerance = blend::max_tolerance(&p.programmed) + 1e-6;
        // A program without motion has no end point to reach: only the dynamics count.
        let end_tolerance = if p.programmed.segments.is_empty() {
            f64::INFINITY
        } else {
            1e-9
        };
        let result = report.within(1e-6, 1e-6, 0.01, tolerance, end_tolerance);
        verdict = json!({
            "max_velocity_ratio": worst(&report.velocity),
            "max_acceleration_ratio": worst(&report.acceleration),
            "max_jerk_ratio": worst(&report.jerk),
            "deviation_mm": report.deviation_mm,
            "end_error_mm": report.end_error_mm,
            "ok": result.is_ok(),
        });
        if let Err(v) = result {
            eprintln!("{}: verify failed: {v}", file.display());
            code = EXIT_FAILED;
        }
    }
    let summary = json!({
        "blocks": p.moves,
        "path_length_mm": p.programmed.length(),
        "duration_s": p.plan.duration_s,
        "samples": steps,
        "period_us": p.period_s * 1e6,
        "io_events": io.len(),
        "verify": verdict,
    });
    if as_json {
        println!("{summary}");
    } else if !crate::progress::quiet() {
        println!(
            "{}: {} blocks, {:.3} mm, {:.3} s, {} samples{}",
            file.display(),
            p.moves,
            p.programmed.length(),
            p.plan.duration_s,
            steps,
            if check {
                format!(", verify: {verdict}")
            } else {
                String::new()
            }
        );
    }
    code
}
