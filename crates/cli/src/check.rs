//! `contour check FILE...`: parse and validate, report every diagnostic.

use crate::program::ProgramArgs;
use crate::report::render;
use crate::{EXIT_FAILED, EXIT_USAGE};
use contour_gcode::Severity;
use contour_gcode::command::Command;
use contour_gcode::program::Output;
use serde_json::json;
use std::path::PathBuf;

/// Options of `contour check`.
#[derive(clap::Args)]
pub struct CheckArgs {
    /// Programs to check.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    #[command(flatten)]
    pub program: ProgramArgs,
    /// Print one JSON object with the counts and the diagnostics on stdout.
    #[arg(long)]
    pub json: bool,
    /// Print nothing but the diagnostics.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs the check and returns the exit code.
pub fn run(a: &CheckArgs) -> u8 {
    let (args, json, quiet) = (&a.program, a.json, a.quiet);
    let machine = match args.machine() {
        Ok(m) => m,
        Err(e) => {
            eprintln!("contour: {e}");
            return EXIT_USAGE;
        }
    };
    let (mut errors, mut warnings) = (0usize, 0usize);
    let mut reports = Vec::new();
    let mut io_failed = false;
    for path in &a.files {
        let (program, dialect) = match args.open(path, &machine) {
            Ok(p) => p,
            Err(e) => {
                eprintln!("contour: {e}");
                io_failed = true;
                continue;
            }
        };
        let (mut moves, mut events) = (0usize, 0usize);
        let mut list = Vec::new();
        let (mut file_errors, mut file_warnings) = (0usize, 0usize);
        for item in program {
            match item {
                Output::Command(Command::Move(_)) => moves += 1,
                Output::Command(_) => events += 1,
                Output::Diagnostic(d) => {
                    match d.severity {
                        Severity::Error => file_errors += 1,
                        Severity::Warning => file_warnings += 1,
                    }
                    if json {
                        list.push(json!({
                            "line": d.span.line, "col": d.span.col, "severity": d.severity.to_string(),
                            "code": d.code.as_str(), "message": d.message,
                        }));
                    } else {
                        eprintln!("{}", render(path, &d));
                    }
                }
            }
        }
        errors += file_errors;
        warnings += file_warnings;
        if json {
            reports.push(json!({
                "path": path.display().to_string(), "dialect": dialect.name(), "moves": moves,
                "events": events, "errors": file_errors, "warnings": file_warnings, "diagnostics": list,
            }));
        } else if !quiet {
            eprintln!(
                "{}: {} ({}): {moves} moves, {events} events, {file_errors} errors, {file_warnings} warnings",
                if file_errors > 0 { "failed" } else { "ok" },
                path.display(),
                dialect.name()
            );
        }
    }
    if json {
        println!(
            "{}",
            json!({ "errors": errors, "warnings": warnings, "files": reports })
        );
    }
    if io_failed {
        EXIT_USAGE
    } else if errors > 0 {
        EXIT_FAILED
    } else {
        0
    }
}
