//! What the engine tells its user: how a program's stream went, a program's completion
//! report, the loop's timing and the engine's status. Plain data; the CLI prints it.

use crate::lead::CutStats;
use contour_gcode::Severity;
use contour_gcode::command::Axes;
use contour_interp::rt_alloc::LoopAlloc;
use contour_interp::{Stats, Summary};

/// A program diagnostic as the engine carries it to the report (the CLI prints it as
/// `PATH:LINE:COL: error[CODE]: message`).
#[derive(Debug, Clone, PartialEq)]
pub struct ProgramDiagnostic {
    /// Source line (1-based).
    pub line: u32,
    /// Column (1-based).
    pub col: u32,
    /// Byte offset of its start in the program (0 when only the line is known).
    pub start: u64,
    /// Byte offset of its end in the program (0 when only the line is known).
    pub end: u64,
    /// Error or warning.
    pub severity: Severity,
    /// Stable code (`path`, `plan`, or the interpreter's).
    pub code: String,
    /// What was wrong.
    pub message: String,
}

impl ProgramDiagnostic {
    /// An error at `line` (column 1) with `code` and `message`.
    pub fn error_at_line(line: u32, code: &str, message: String) -> ProgramDiagnostic {
        ProgramDiagnostic {
            line,
            col: 1,
            start: 0,
            end: 0,
            severity: Severity::Error,
            code: code.to_owned(),
            message,
        }
    }
}

/// How a program's stream went (what the session sends at its end).
#[derive(Debug, Clone, PartialEq)]
pub struct Received {
    /// Move blocks read.
    pub blocks: usize,
    /// Length of the path as programmed, mm.
    pub path_length_mm: f64,
    /// How it ended.
    pub end: StreamEnd,
    /// The first warnings.
    pub warnings: Vec<ProgramDiagnostic>,
    /// Warnings in all.
    pub warnings_total: usize,
}

/// How a program's stream ended.
#[derive(Debug, Clone, PartialEq)]
pub enum StreamEnd {
    /// Its end arrived.
    Complete,
    /// A program error: the program stops after the last valid block.
    Error(ProgramDiagnostic),
    /// The client went away before the end: the program stops after the last block received.
    Disconnected,
}

/// The real-time loop's timing statistics of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Cycles published.
    pub cycles: u64,
    /// Times the loop fell more than one period behind.
    pub overruns: u64,
    /// Cycles started more than one period after their deadline.
    pub late_cycles: u64,
    /// Most cycles computed in one wake-up.
    pub max_burst: u64,
    /// Starved cycles (no piece; position held).
    pub starved_cycles: u64,
    /// Compute time per cycle, ns.
    pub compute_ns: Summary,
    /// Wake-up latency, ns.
    pub latency_ns: Summary,
    /// The loop's allocations (known once a run is over).
    pub alloc: Option<LoopAlloc>,
}

impl From<&Stats> for Timing {
    fn from(st: &Stats) -> Timing {
        Timing {
            cycles: st.cycles,
            overruns: st.overruns,
            late_cycles: st.late_cycles,
            max_burst: st.max_burst,
            starved_cycles: st.starved_cycles,
            compute_ns: st.compute_ns,
            latency_ns: st.latency_ns,
            alloc: Some(st.alloc),
        }
    }
}

/// How a program ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// It ran to its end.
    Completed,
    /// A program or planning error stopped it after the last valid block.
    Error,
    /// An abort stopped it.
    Aborted,
    /// Its client went away before the end of the program.
    Disconnected,
}

impl Outcome {
    /// `completed`, `error`, `aborted`, `disconnected`.
    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::Completed => "completed",
            Outcome::Error => "error",
            Outcome::Aborted => "aborted",
            Outcome::Disconnected => "disconnected",
        }
    }
}

/// A program's completion report.
#[derive(Debug, Clone, PartialEq)]
pub struct ProgramReport {
    /// The program's name.
    pub program: String,
    /// How it ended.
    pub outcome: Outcome,
    /// How its stream went (`None` when the stream never ended: an abort).
    pub received: Option<Received>,
    /// The error that stopped it (stream or planner), if any.
    pub diagnostic: Option<ProgramDiagnostic>,
    /// End of the motion planned, s.
    pub duration_s: f64,
    /// The loop's timing (`None` when the loop never ran it).
    pub timing: Option<Timing>,
    /// Setpoints the transport failed to publish.
    pub publish_errors: u64,
    /// Faults that held it (a consumer lost).
    pub faults: Vec<String>,
    /// Where the machine stands at its end (machine coordinates, mm/degrees).
    pub end_position_mm: Axes,
}

/// What the engine is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    /// No program.
    Idle,
    /// The running program was aborted and is stopping.
    Aborting,
    /// The program is planned ahead; the loop has not started.
    Planning,
    /// The loop waits for a consumer to subscribe.
    WaitingForConsumer,
    /// A hold is braking the motion.
    Holding,
    /// Held at rest.
    Held,
    /// The loop runs the program.
    Running,
}

/// The engine's state (the answer to a status request).
#[derive(Debug, Clone, PartialEq)]
pub struct Status {
    /// What it is doing.
    pub state: State,
    /// The running program's name.
    pub program: Option<String>,
    /// Source line of the last setpoint.
    pub line: u32,
    /// Path speed of the last setpoint, mm/s.
    pub feed_mm_s: f64,
    /// Feed override, percent.
    pub override_percent: f64,
    /// Programs waiting behind the running one.
    pub queue_depth: usize,
    /// The fault holding the running program.
    pub fault: Option<String>,
    /// The running program's faults so far.
    pub faults: Vec<String>,
    /// Consumers subscribed.
    pub consumers: usize,
    /// Cycles published in the current run.
    pub cycles: u64,
    /// Motion queued ahead of the loop's present, s (a program running).
    pub planned_ahead_s: Option<f64>,
    /// Planner clones kept for cuts (a program running).
    pub planner_clones: Option<usize>,
    /// What the last cut did (a program running).
    pub last_cut: Option<CutStats>,
    /// Where the machine stands, mm/degrees.
    pub position_mm: Axes,
    /// iceoryx2 service (machine) name.
    pub service: String,
    /// Interpolation period, µs.
    pub period_us: u32,
    /// The running loop's timing, else the last run's.
    pub timing: Option<Timing>,
    /// The last program's report.
    pub last_program: Option<ProgramReport>,
}
