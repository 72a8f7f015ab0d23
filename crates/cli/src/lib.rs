//! The `contour` command line: wires the kernel's crates to subcommands.
#![deny(clippy::undocumented_unsafe_blocks)]

mod axis_io;
mod axis_sim;
mod bench;
mod check;
mod daemon;
mod events;
mod plan;
mod planned;
mod plot;
mod program;
mod progress;
mod remote;
mod report;
mod rt_stats;
mod run;
mod simulate;
mod style;

use clap::{Parser, Subcommand};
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

#[derive(Subcommand)]
enum Command {
    /// Parse and validate programs; print diagnostics as PATH:LINE:COL: error[CODE]: message.
    Check(check::CheckArgs),
    /// Plan programs offline and print the summary (duration, length, blocks, stops).
    Plan(plan::PlanArgs),
    /// Plan and interpolate offline at the machine period; write the trace CSV, verify it.
    Simulate(simulate::SimulateArgs),
    /// Draw a program's plan, or a recorded trace, as SVG or PNG.
    ///
    /// The toolpath in XY and isometric views coloured by path speed; the path speed and the
    /// per-axis velocity, acceleration and jerk against time with the machine's limits, and
    /// markers where an axis reaches a limit or the lookahead window limited the feed.
    Plot(plot::PlotArgs),
    /// Run the real-time loop at the machine period and report compute time and wake-up
    /// latency (p50, p99, p99.9, p99.99, max), overruns and the share of the period used.
    ///
    /// Without FILE the program is built in: a helical ring in XYZ traced as 8 rational
    /// cubic NURBS (LinuxCNC G5.2 P1 L4 ... G5.3), 100 control points each about 2 mm apart,
    /// at F6000, so every cycle evaluates a NURBS. A program shorter than --seconds is
    /// looped (each lap shifted in time by the program's duration); the run always lasts
    /// --seconds. The loop asks for SCHED_FIFO 80 and mlockall and reports what it got.
    /// Afterwards its thread spins for 0.25 s to measure the machine's own interruptions
    /// (noise), which tells how many cycles over the target the machine alone explains.
    Bench(bench::BenchArgs),
    /// Plan the program, run it through the real-time loop at the machine period and
    /// publish the setpoints over iceoryx2 to a spawned `contour axis-sim`; print the timing
    /// statistics and the axis-sim's findings. Exit 1 on a gap or a limit violation.
    Run(run::RunArgs),
    /// The motion service: plans programs while they stream in over a Unix socket and runs
    /// them one after another through the real-time loop, publishing over iceoryx2 (start
    /// `contour axis-sim` beside it). Protocol: README, "Daemon protocol".
    Daemon(daemon::DaemonArgs),
    /// Stream a program (FILE, or - for stdin) into the daemon and wait until it has run.
    /// Exit 0 when it ran, 1 on a program error or an abort, 2 on a connection error.
    Send(remote::SendArgs),
    /// Control the running program: override F (percent), hold, resume, abort, status.
    Ctl(remote::CtlArgs),
    /// The simulated axis process: subscribe to the machine's setpoints, run a servo model
    /// per axis, check the stream (gaps, duplicates, limits, late setpoints) and print the
    /// summary at the end of the program. Exit 1 on a gap or a limit violation.
    AxisSim(axis_sim::AxisSimArgs),
}

impl Command {
    /// True when the command runs with `--quiet` or `--json`: no progress bars, and no human
    /// summary under `--quiet`.
    fn quiet(&self) -> bool {
        match self {
            Command::Check(a) => a.quiet || a.json,
            Command::Plan(a) => a.quiet || a.json,
            Command::Simulate(a) => a.quiet || a.json,
            Command::Plot(a) => a.quiet || a.json,
            _ => false,
        }
    }
}

/// Runs the command line and returns the process exit code.
pub fn main() -> ExitCode {
    restore_default_sigpipe();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { EXIT_USAGE } else { 0 });
        }
    };
    progress::init(cli.command.quiet());
    let code = match &cli.command {
        Command::Check(a) => check::run(a),
        Command::Plan(a) => plan::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Plot(a) => plot::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Run(a) => run::run(a),
        Command::Daemon(a) => daemon::run(a),
        Command::Send(a) => remote::send(a),
        Command::Ctl(a) => remote::ctl(a),
        Command::AxisSim(a) => axis_sim::run(a),
    };
    ExitCode::from(code)
}

/// Output piped into a reader that stops early (`contour plan F | head -1`) ends the process
/// quietly, as for other command-line tools, instead of a panic in `println!`: Rust ignores
/// SIGPIPE by default, so a write to a closed pipe fails with EPIPE.
fn restore_default_sigpipe() {
    // SAFETY: setting a signal's disposition to the default has no preconditions; it runs
    // first in `main`, before any thread is spawned.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
