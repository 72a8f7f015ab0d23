//! The `contour` command line: wires the kernel's crates to subcommands.
#![deny(clippy::undocumented_unsafe_blocks)]

mod axis_io;
mod axis_sim;
mod bench;
mod check;
mod daemon;
mod events;
mod plot;
mod progress;
mod report;
mod run;
mod simulate;
mod style;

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
        /// Also compute the jerk-limited time-optimal traversal (much slower than planning)
        /// and the ratio of the planned duration to it.
        #[arg(long)]
        optimum: bool,
        /// Print nothing but the diagnostics (no summary, no progress).
        #[arg(long, short)]
        quiet: bool,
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
        /// Write the I/O events (M62-M68, M100-M199) to this file:
        /// k,t_s,line,code,kind,channel,value,q.
        #[arg(long)]
        events: Option<PathBuf>,
        /// Check the trace against the machine limits, the path and the end point; exit 1 on
        /// a violation.
        #[arg(long)]
        verify: bool,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
        /// Print nothing but the diagnostics (no summary, no progress).
        #[arg(long, short)]
        quiet: bool,
    },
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
    Bench {
        /// The program (the built-in dense NURBS program when left out).
        file: Option<PathBuf>,
        #[command(flatten)]
        program: ProgramArgs,
        /// How long to run the loop, s.
        #[arg(long, default_value_t = 5.0)]
        seconds: f64,
        /// Print one JSON object on stdout (timings in microseconds).
        #[arg(long)]
        json: bool,
        /// Also measure each cycle's compute in thread CPU time, to tell work from time the
        /// thread was not running (adds a system call per cycle, which itself raises the
        /// wall-clock tail a little).
        #[arg(long)]
        cpu_time: bool,
        /// Also show the compute times by kind of cycle (plain, plain while prefetching a new
        /// segment, piece switch on the same segment or onto a new one, catch-up), to see
        /// what the tail is made of.
        #[arg(long)]
        breakdown: bool,
    },
    /// Plan the program, run it through the real-time loop at the machine period and
    /// publish the setpoints over iceoryx2 to a spawned `contour axis-sim`; print the timing
    /// statistics and the axis-sim's findings. Exit 1 on a gap or a limit violation.
    Run {
        /// The program.
        file: PathBuf,
        #[command(flatten)]
        program: ProgramArgs,
        /// Print one JSON object on stdout (timings in microseconds).
        #[arg(long)]
        json: bool,
        /// Do not spawn the axis simulator; publish on the machine's service to whoever
        /// subscribes.
        #[arg(long)]
        no_axis_sim: bool,
        /// Service (machine) name to publish on (tests).
        #[arg(long, hide = true)]
        service_name: Option<String>,
        /// Trace file for the spawned axis-sim (`axis-sim --trace`).
        #[arg(long, hide = true)]
        axis_sim_trace: Option<PathBuf>,
        /// With --no-axis-sim: wait this long for a subscriber before streaming, s.
        #[arg(long, hide = true, default_value_t = 0.0)]
        wait_for_consumer_s: f64,
        /// Test hook: sleep this many µs inside the real-time loop every --inject-every
        /// cycles, to force overruns.
        #[arg(long, hide = true, default_value_t = 0)]
        inject_delay_us: u64,
        /// Test hook: cycles between two --inject-delay-us sleeps (0: never).
        #[arg(long, hide = true, default_value_t = 0)]
        inject_every: u64,
    },
    /// The motion service: plans programs while they stream in over a Unix socket and runs
    /// them one after another through the real-time loop, publishing over iceoryx2 (start
    /// `contour axis-sim` beside it). Protocol: README, "Daemon protocol".
    Daemon {
        /// Machine description (TOML); the built-in default machine when left out.
        #[arg(long)]
        machine: Option<PathBuf>,
        /// Socket path (default $XDG_RUNTIME_DIR/contour.sock, else /tmp/contour-UID.sock).
        #[arg(long)]
        socket: Option<PathBuf>,
        /// Service (machine) name to publish on (tests).
        #[arg(long, hide = true)]
        service_name: Option<String>,
    },
    /// Stream a program (FILE, or - for stdin) into the daemon and wait until it has run.
    /// Exit 0 when it ran, 1 on a program error or an abort, 2 on a connection error.
    Send {
        /// The program, or - for stdin.
        file: PathBuf,
        /// The daemon's socket.
        #[arg(long)]
        socket: Option<PathBuf>,
        /// Dialect: auto, linuxcnc, fanuc or siemens.
        #[arg(long, default_value = "auto")]
        dialect: String,
        /// Print the completion report as one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Control the running program: override F (percent), hold, resume, abort, status.
    Ctl {
        #[command(subcommand)]
        action: daemon::CtlAction,
        /// The daemon's socket.
        #[arg(long, global = true)]
        socket: Option<PathBuf>,
    },
    /// The simulated axis process: subscribe to the machine's setpoints, run a servo model
    /// per axis, check the stream (gaps, duplicates, limits, late setpoints) and print the
    /// summary at the end of the program. Exit 1 on a gap or a limit violation.
    AxisSim {
        /// Machine description (TOML); the built-in default machine when left out.
        #[arg(long)]
        machine: Option<PathBuf>,
        /// Write what was received (t,x,y,z[,a,b,c],v,line as `simulate --trace`, then the
        /// following errors ex,ey,ez[,ea,eb,ec]).
        #[arg(long)]
        trace: Option<PathBuf>,
        /// Print one JSON object on stdout.
        #[arg(long)]
        json: bool,
        /// Service (machine) name to subscribe to instead of the machine's name (tests).
        #[arg(long, hide = true)]
        service_name: Option<String>,
        /// How long to wait for the publisher and between setpoints, s.
        #[arg(long, hide = true, default_value_t = 30.0)]
        timeout_s: f64,
        /// A setpoint arriving this much later than the earliest one (relative to its
        /// commanded time) counts as late, us.
        #[arg(long, hide = true, default_value_t = 2000.0)]
        late_after_us: f64,
        /// Programs to receive before exiting (from `contour daemon`, which runs them one
        /// after another); one summary per program.
        #[arg(long, default_value_t = 1)]
        programs: u32,
    },
}

impl Command {
    /// True when the command runs with `--quiet` or `--json`: no progress bars, and no human
    /// summary under `--quiet`.
    fn quiet(&self) -> bool {
        match self {
            Command::Check { quiet, json, .. }
            | Command::Plan { quiet, json, .. }
            | Command::Simulate { quiet, json, .. } => *quiet || *json,
            Command::Plot(args) => args.quiet || args.json,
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
            optimum,
            quiet: _,
        } => simulate::run_plan(&file, &program, json, optimum),
        Command::Simulate {
            file,
            program,
            trace,
            events,
            verify,
            json,
            quiet: _,
        } => simulate::run_simulate(
            &file,
            &program,
            simulate::Outputs {
                trace: trace.as_ref(),
                events: events.as_ref(),
            },
            json,
            verify,
        ),
        Command::Plot(args) => plot::run(&args),
        Command::Bench {
            file,
            program,
            seconds,
            json,
            cpu_time,
            breakdown,
        } => bench::run(
            file.as_deref(),
            &program,
            seconds,
            json,
            cpu_time,
            breakdown,
        ),
        Command::Run {
            file,
            program,
            json,
            no_axis_sim,
            service_name,
            axis_sim_trace,
            wait_for_consumer_s,
            inject_delay_us,
            inject_every,
        } => run::run(
            &file,
            &program,
            &run::RunArgs {
                json,
                no_axis_sim,
                service_name,
                axis_sim_trace,
                wait_for_consumer_s,
                inject_delay_us,
                inject_every,
            },
        ),
        Command::Daemon {
            machine,
            socket,
            service_name,
        } => daemon::run(&daemon::DaemonArgs {
            machine,
            socket,
            service_name,
        }),
        Command::Send {
            file,
            socket,
            dialect,
            json,
        } => daemon::send(&file, socket.as_deref(), &dialect, json),
        Command::Ctl { action, socket } => daemon::ctl(&action, socket.as_deref()),
        Command::AxisSim {
            machine,
            trace,
            json,
            service_name,
            timeout_s,
            late_after_us,
            programs,
        } => axis_sim::run(&axis_sim::AxisSimArgs {
            machine,
            trace,
            json,
            service_name,
            timeout_s,
            late_after_us,
            programs,
        }),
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
