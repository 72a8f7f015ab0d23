//! `contour check FILE...`: parse and validate, report every diagnostic.

use crate::progress::{Bar, Tracked, Unit};
use crate::report::render;
use crate::{EXIT_FAILED, EXIT_USAGE, ProgramArgs};
use contour_gcode::command::Command;
use contour_gcode::program::{Output, Program, detect};
use contour_gcode::{Dialect, Severity};
use contour_machine::Machine;
use serde_json::json;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

/// Loads the machine given on the command line, or the built-in one.
pub fn machine(args: &ProgramArgs) -> Result<Machine, String> {
    match &args.machine {
        Some(p) => Machine::load(p).map_err(|e| e.to_string()),
        None => Ok(Machine::builtin()),
    }
}

/// A program read from a file.
pub type Source = Program<BufReader<Tracked<File>>>;

/// Opens a program with the dialect asked for or detected; reading it moves a progress bar
/// (see [`crate::progress`]).
pub fn open(
    path: &Path,
    args: &ProgramArgs,
    machine: &Machine,
) -> Result<(Source, Dialect), String> {
    let file = File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let len = file.metadata().map_or(0, |m| m.len());
    let file = Tracked::new(
        file,
        Bar::new(len, &path.display().to_string(), Unit::Bytes),
    );
    let mut reader = BufReader::with_capacity(contour_gcode::program::DETECT_BYTES, file);
    let dialect = match args.dialect.as_str() {
        "auto" => detect(&mut reader).map_err(|e| format!("{}: {e}", path.display()))?,
        name => Dialect::from_name(name)
            .ok_or_else(|| format!("unknown dialect '{name}' (auto, linuxcnc, fanuc, siemens)"))?,
    };
    let program = Program::new(reader, dialect, machine.interp_config())
        .strict(args.strict)
        .block_delete(args.block_delete);
    Ok((program, dialect))
}

/// Runs the check and returns the exit code.
pub fn run(files: &[PathBuf], args: &ProgramArgs, json: bool, quiet: bool) -> u8 {
    let machine = match machine(args) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("contour: {e}");
            return EXIT_USAGE;
        }
    };
    let (mut errors, mut warnings) = (0usize, 0usize);
    let mut reports = Vec::new();
    let mut io_failed = false;
    for path in files {
        let (program, dialect) = match open(path, args, &machine) {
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
