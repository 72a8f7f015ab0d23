//! `contour plan` and `contour simulate`: plan a program offline, sample it at the machine
//! period, write the trace CSV and check it with the verifier.
//!
//! The planner behind them blends line-line corners within the blend tolerance and carries
//! speed across smooth junctions with zero acceleration there (`contour_plan::segplan`); the
//! lookahead planner of issue 4 will replace it.

use crate::check::{machine, open};
use crate::{EXIT_FAILED, EXIT_USAGE, ProgramArgs};
use contour_gcode::Severity;
use contour_gcode::command::Command;
use contour_gcode::program::Output;
use contour_machine::Machine;
use contour_plan::{Limits, Path, blend, lower_bound, segplan, stopgo, verify};
use serde_json::json;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path as FsPath, PathBuf};

/// The planner's view of the machine's axis limits.
pub fn limits_of(m: &Machine) -> Limits {
    let mut l = Limits {
        velocity: [0.0; 6],
        rapid: [0.0; 6],
        acceleration: [0.0; 6],
        jerk: [0.0; 6],
    };
    let axes = [
        Some(m.axes.x),
        Some(m.axes.y),
        Some(m.axes.z),
        m.axes.a,
        m.axes.b,
        m.axes.c,
    ];
    for (i, a) in axes.iter().enumerate() {
        if let Some(a) = a {
            l.velocity[i] = a.max_velocity_mm_s;
            l.rapid[i] = a.max_rapid_mm_s;
            l.acceleration[i] = a.max_acceleration_mm_s2;
            l.jerk[i] = a.max_jerk_mm_s3;
        }
    }
    l
}

/// A planned program.
struct Planned {
    /// The path as programmed (what the trace is checked against).
    programmed: Path,
    /// The path as executed (corners blended).
    path: Path,
    plan: stopgo::Plan,
    moves: usize,
    limits: Limits,
    period_s: f64,
    rotary: bool,
}

/// Reads, plans and reports errors; `Err` carries the exit code.
fn plan_file(file: &FsPath, args: &ProgramArgs) -> Result<Planned, u8> {
    let m = machine(args).map_err(|e| {
        eprintln!("contour: {e}");
        EXIT_USAGE
    })?;
    let (program, _) = open(file, args, &m).map_err(|e| {
        eprintln!("contour: {e}");
        EXIT_USAGE
    })?;
    let mut path = Path::default();
    let mut moves = 0;
    let mut failed = false;
    for item in program {
        match item {
            Output::Command(Command::Move(mv)) => {
                moves += 1;
                if let Err(e) = path.push(&mv, m.gcode.arc_radius_tolerance_mm) {
                    eprintln!(
                        "{}:{}: error: cannot build the path: {:?}",
                        file.display(),
                        e.line,
                        e.error
                    );
                    failed = true;
                }
            }
            Output::Command(_) => {}
            Output::Diagnostic(d) => {
                eprintln!("{}", crate::report::render(file, &d));
                failed |= d.severity == Severity::Error;
            }
        }
    }
    if failed {
        return Err(EXIT_FAILED);
    }
    let limits = limits_of(&m);
    let period_s = f64::from(m.interpolator.period_us) * 1e-6;
    let programmed = path;
    let path = blend::split_curves(&blend::blend_corners(&programmed));
    let plan = segplan::plan(&path, &limits, period_s, m.tolerance.chord_mm).map_err(|e| {
        eprintln!("{}: error: cannot plan: {e:?}", file.display());
        EXIT_FAILED
    })?;
    let rotary = m.axes.a.is_some() || m.axes.b.is_some() || m.axes.c.is_some();
    Ok(Planned {
        programmed,
        path,
        plan,
        moves,
        limits,
        period_s,
        rotary,
    })
}

/// `contour plan`: the summary.
pub fn run_plan(file: &FsPath, args: &ProgramArgs, as_json: bool) -> u8 {
    let p = match plan_file(file, args) {
        Ok(p) => p,
        Err(code) => return code,
    };
    // The bound is taken on the path as executed (with its blends), as the plan is.
    let bound = lower_bound(&p.path, &p.limits, 0.05);
    let stops = stops(&p.plan);
    let summary = json!({
        "blocks": p.moves,
        "segments": p.path.segments.len(),
        "stops": stops,
        "path_length_mm": p.programmed.length(),
        "duration_s": p.plan.duration_s,
        "lower_bound_s": bound.duration_s,
        "planner": "segment planner: blended corners, zero acceleration at junctions",
    });
    if as_json {
        println!("{summary}");
    } else {
        println!(
            "{}: {} blocks, {:.3} mm, {:.3} s planned ({} stops; velocity/acceleration bound {:.3} s, ratio {:.2})",
            file.display(),
            p.moves,
            p.programmed.length(),
            p.plan.duration_s,
            stops,
            bound.duration_s,
            p.plan.duration_s / bound.duration_s
        );
    }
    0
}

/// `contour simulate`: sample at the period, optionally write the trace, optionally verify.
pub fn run_simulate(
    file: &FsPath,
    args: &ProgramArgs,
    trace: Option<&PathBuf>,
    as_json: bool,
    check: bool,
) -> u8 {
    let p = match plan_file(file, args) {
        Ok(p) => p,
        Err(code) => return code,
    };
    let steps = (p.plan.duration_s / p.period_s).ceil() as u64;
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
    for k in 0..=steps {
        let t = k as f64 * p.period_s;
        let (pos, v, seg) = p.plan.sample(&p.path, t, &mut cursor);
        if let Some(w) = writer.as_mut() {
            let mut row = format!("{t}");
            for x in &pos[..axes] {
                row.push_str(&format!(",{x}"));
            }
            row.push_str(&format!(",{v},{}\n", p.path.segments[seg].line));
            if let Err(e) = write(w, row) {
                eprintln!("contour: trace: {e}");
                return EXIT_USAGE;
            }
        }
        if check {
            samples.push(pos);
        }
    }
    if let Some(Err(e)) = writer.as_mut().map(|w| w.flush()) {
        eprintln!("contour: trace: {e}");
        return EXIT_USAGE;
    }
    let mut code = 0;
    let mut verdict = serde_json::Value::Null;
    if check {
        let report = verify(&samples, p.period_s, &p.programmed, &p.limits);
        let worst =
            |peaks: &[contour_plan::Peak; 6]| peaks.iter().map(|x| x.ratio).fold(0.0, f64::max);
        let tolerance = blend::max_tolerance(&p.programmed) + 1e-6;
        let result = report.within(1e-6, 1e-6, 0.01, tolerance, 1e-9);
        verdict = json!({
            "max_velocity_ratio": worst(&report.velocity),
            "max_acceleration_ratio": worst(&report.acceleration),
            "max_jerk_ratio": worst(&report.jerk),
            "deviation_mm": report.deviation_mm,
            "end_error_mm": report.end_error_mm,
            "ok": result.is_ok(),
        });
        if let Err(v) = result {
            eprintln!("{}: verify failed: {v:?}", file.display());
            code = EXIT_FAILED;
        }
    }
    let summary = json!({
        "blocks": p.moves,
        "path_length_mm": p.programmed.length(),
        "duration_s": p.plan.duration_s,
        "samples": steps + 1,
        "period_us": p.period_s * 1e6,
        "verify": verdict,
    });
    if as_json {
        println!("{summary}");
    } else {
        println!(
            "{}: {} blocks, {:.3} mm, {:.3} s, {} samples{}",
            file.display(),
            p.moves,
            p.programmed.length(),
            p.plan.duration_s,
            steps + 1,
            if check {
                format!(", verify: {verdict}")
            } else {
                String::new()
            }
        );
    }
    code
}

/// Points where the plan comes to rest between its first and last segment.
fn stops(plan: &stopgo::Plan) -> usize {
    let n = plan.stretches.len();
    plan.stretches
        .iter()
        .take(n.saturating_sub(1))
        .filter(|s| s.profile.end_state().v == 0.0)
        .count()
}
