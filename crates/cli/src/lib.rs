//! The `contour` command line: wires the kernel's crates to subcommands.

mod check;
mod report;
mod simulate;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Exit code: the program has errors or a run failed a check.
pub const EXIT_FAILED: u8 = 1;
/// Exit code: usage, configuration or I/O error.
pub const EXIT_USAGE: u8 = 2;

#[derive(Parser)]
#[command(
    name = "contour",
    version,
    about = "CNC motion kernel: G-code/NURBS parser, lookahead planner, real-time interpolator"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Options shared by commands that read programs.
#[derive(clap::Args, Clone)]
pub struct ProgramArgs {
    /// Dialect: auto, linuxcnc, fanuc or siemens.
    #[arg(long, default_value = "auto")]
    pub dialect: String,
    /// Machine description (TOML); the built-in default machine when left out.
    #[arg(long)]
    pub machine: Option<PathBuf>,
    /// Treat words that no code uses as errors.
    #[arg(long)]
    pub strict: bool,
    /// Skip lines that start with `/` (block-delete switch on).
    #[arg(long)]
    pub block_delete: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Parse and validate programs; print diagnostics as PATH:LINE:COL: error[CODE]: message.
    Check {
        /// Programs to check.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        #[command(flatten)]
        program: ProgramArgs,
        /// Print one JSON object with the counts and the diagnostics on stdout.
        #[arg(long)]
        json: bool,
        /// Print nothing but the diagnostics.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Plan programs offline and print the summary (duration, length, blocks, stops).
    Plan {
        /// The program.
        file: PathBuf,
        #[command(flatten)]
        program: ProgramArgs,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Plan and interpolate offline at the machine period; write the trace CSV, verify it.
    Simulate {
        /// The program.
        file: PathBuf,
        #[command(flatten)]
        program: ProgramArgs,
        /// Write the trace (t,x,y,z[,a,b,c],v,line, full-precision floats) to this file.
        #[arg(long)]
        trace: Option<PathBuf>,
        /// Check the trace against the machine limits, the path and the end point; exit 1 on
        /// a violation.
        #[arg(long)]
        verify: bool,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
    },
}

/// Runs the command line and returns the process exit code.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { EXIT_USAGE } else { 0 });
        }
    };
    let code = match cli.command {
        Command::Check {
            files,
            program,
            json,
            quiet,
        } => check::run(&files, &program, json, quiet),
        Command::Plan {
            file,
            program,
            json,
        } => simulate::run_plan(&file, &program, json),
        Command::Simulate {
            file,
            program,
            trace,
            verify,
            json,
        } => simulate::run_simulate(&file, &program, trace.as_ref(), json, verify),
    };
    ExitCode::from(code)
}
