//! `contour plan`: plan a program offline and print the summary (duration, length, what
//! bound the time), optionally with the jerk-limited optimum.

use crate::EXIT_FAILED;
use crate::planned::{Origin, read_file};
use crate::program::ProgramArgs;
use contour_plan::program_lower_bound;
use serde_json::json;
use std::path::PathBuf;

/// Options of `contour plan`.
#[derive(clap::Args)]
pub struct PlanArgs {
    /// The program.
    pub file: PathBuf,
    #[command(flatten)]
    pub program: ProgramArgs,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Also compute the jerk-limited time-optimal traversal (much slower than planning)
    /// and the ratio of the planned duration to it.
    #[arg(long)]
    pub optimum: bool,
    /// Print nothing but the diagnostics (no summary, no progress).
    #[arg(long, short)]
    pub quiet: bool,
}

/// `contour plan`: the summary; with `--optimum`, the jerk-limited optimum and the ratio to
/// it.
pub fn run(a: &PlanArgs) -> u8 {
    let (file, as_json, optimum) = (a.file.as_path(), a.json, a.optimum);
    let read = match read_file(file, &a.program) {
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
    let p = match read.plan(Origin::File(file)) {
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
            "dwells": b.dwell_s,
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
            "  time bound by: feed {:.3} s, axis/curvature {:.3} s, junctions {:.3} s, exact stops {:.3} s, lookahead window {:.3} s, free acceleration {:.3} s, dwells {:.3} s",
            b.feed_s, b.geometry_s, b.junction_s, b.stop_s, b.window_s, b.free_s, b.dwell_s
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
