//! `contour simulate`: plan a program offline, sample it at the machine period, write the
//! trace CSV (`contour_kernel::trace`) and the I/O events, and check the samples with the
//! verifier.
//!
//! The program is planned as [`crate::planned`] plans it, exactly as the daemon feeds the
//! lookahead planner, and the pieces are sampled at `t = k·T` with the same rule as the
//! real-time loop.

use crate::planned::plan_file;
use crate::program::ProgramArgs;
use crate::progress::{Bar, Unit};
use crate::{EXIT_FAILED, EXIT_USAGE};
use contour_kernel::trace::{TraceLayout, TraceRow};
use contour_plan::blend;
use contour_plan::offline::io_events;
use contour_plan::verify::verify_executed;
use serde_json::json;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;

/// Options of `contour simulate`.
#[derive(clap::Args)]
pub struct SimulateArgs {
    /// The program.
    pub file: PathBuf,
    #[command(flatten)]
    pub program: ProgramArgs,
    /// Write the trace (t,x,y,z[,a,b,c],v,line, full-precision floats) to this file.
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// Write the I/O events (M62-M68, M100-M199) to this file:
    /// k,t_s,line,code,kind,channel,value,q.
    #[arg(long)]
    pub events: Option<PathBuf>,
    /// Check the trace against the machine limits, the path and the end point; exit 1 on
    /// a violation.
    #[arg(long)]
    pub verify: bool,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Print nothing but the diagnostics (no summary, no progress).
    #[arg(long, short)]
    pub quiet: bool,
}

/// `contour simulate`: sample at the period, optionally write the trace and the I/O events,
/// optionally verify.
pub fn run(a: &SimulateArgs) -> u8 {
    let (file, check) = (a.file.as_path(), a.verify);
    let p = match plan_file(file, &a.program) {
        Ok(p) => p,
        Err(code) => return code,
    };
    let io = io_events(&p.plan.pieces, p.period_s);
    if let Some(path) = &a.events {
        let written = File::create(path)
            .and_then(|f| crate::events::write_all(&mut BufWriter::new(f), &io, p.period_s));
        if let Err(e) = written {
            eprintln!("contour: {}: {e}", path.display());
            return EXIT_USAGE;
        }
    }
    let steps = p.steps();
    let mut writer = match a.trace.as_ref().map(File::create).transpose() {
        Ok(f) => f.map(BufWriter::new),
        Err(e) => {
            let path = a.trace.as_ref().map(|t| t.display().to_string());
            eprintln!("contour: {}: {e}", path.unwrap_or_default());
            return EXIT_USAGE;
        }
    };
    let layout = TraceLayout::new(p.rotary, false);
    let mut samples = Vec::with_capacity(if check { steps as usize + 1 } else { 0 });
    // Whether each sample's piece ran under SOFT (the verifier checks jerk only there).
    let mut soft = Vec::with_capacity(samples.capacity());
    if let Some(w) = writer.as_mut()
        && let Err(e) = w.write_all(layout.header().as_bytes())
    {
        eprintln!("contour: trace: {e}");
        return EXIT_USAGE;
    }
    let mut row = String::new();
    let mut bar = Bar::new(steps, "sampling", Unit::Samples);
    for s in p.samples() {
        bar.inc(1);
        if let Some(w) = writer.as_mut() {
            row.clear();
            let written = TraceRow::of_sample(s.t_s, &s.sample)
                .write(&mut row, layout)
                .map_err(std::io::Error::other)
                .and_then(|()| w.write_all(row.as_bytes()));
            if let Err(e) = written {
                eprintln!("contour: trace: {e}");
                return EXIT_USAGE;
            }
        }
        if check {
            samples.push(s.sample.position);
            let piece = p.plan.pieces.get(s.piece).or(p.plan.pieces.last());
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
    if a.json {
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
