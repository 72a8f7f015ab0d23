//! The engine's requests and answers: programs, control requests, what a program's session
//! sends and is told, and the machine the engine plans for.

use crate::lead::Effect;
use crate::publish::RtSpawnError;
use crate::report::{ProgramReport, Received, Status};
use contour_gcode::command::Axes;
use contour_plan::ceiling::MachineLimits;
use contour_plan::offline::Input;
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender};

/// A request to the motion thread.
pub(crate) enum Request {
    /// A program to run after those before it.
    Program(Job),
    /// A control request and where its reply goes.
    Control(Control, Sender<Result<Reply, ControlError>>),
}

/// A control request.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// Feed override, percent.
    Override(f64),
    /// Feed hold.
    Hold,
    /// Continue after a hold.
    Resume,
    /// Controlled stop, dropping the rest of the program.
    Abort,
    /// The engine's state.
    Status,
    /// A simulated input takes `value` from now on (for the running program at its
    /// present, for later programs from their start).
    Input {
        /// Which input.
        input: contour_gcode::command::Input,
        /// Its value.
        value: f64,
    },
}

/// The answer to a control request.
#[derive(Debug, Clone, PartialEq)]
pub enum Reply {
    /// The control is in force; `effect` tells when it acts on the running program (`None`
    /// when no program runs: it holds for the programs that follow).
    Applied {
        /// The control.
        control: Control,
        /// When it acts.
        effect: Option<Effect>,
    },
    /// A hold while held already: nothing changed.
    AlreadyHeld,
    /// The engine's state.
    Status(Box<Status>),
}

/// A control request refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControlError {
    /// No program is running.
    Idle,
    /// A resume, and the program is not held.
    NotHeld,
    /// A resume, and no consumer is subscribed.
    NoConsumer,
    /// The motion thread is gone.
    Gone,
}

impl std::fmt::Display for ControlError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ControlError::Idle => "no program is running",
            ControlError::NotHeld => "the program is not held",
            ControlError::NoConsumer => {
                "no consumer is subscribed: start the axis process, then resume"
            }
            ControlError::Gone => "the motion thread is gone",
        })
    }
}

/// A program as the motion thread sees it.
pub struct Job {
    /// Its name.
    pub name: String,
    /// Where the session learns its queue position and when to start.
    pub events: Sender<JobEvent>,
    /// The planner inputs, then [`Msg::End`].
    pub inputs: Receiver<Msg>,
    /// The completion report.
    pub done: Sender<ProgramReport>,
}

/// What the motion thread tells a program's session.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JobEvent {
    /// Accepted; this many programs run or wait before it.
    Queued(usize),
    /// Its turn: the machine stands at this position (machine coordinates, mm/degrees).
    Go(Axes),
}

/// What a session sends for its program.
#[allow(clippy::large_enum_variant)] // inputs are the stream; boxing them would cost more
pub enum Msg {
    /// The next planner input.
    Input(Input),
    /// The stream is over.
    End(Received),
}

/// The machine as the engine plans for it.
#[derive(Debug, Clone)]
pub struct Setup {
    /// Limits, dynamics, period and chord tolerance.
    pub limits: MachineLimits,
    /// Lookahead depth, segments.
    pub window_blocks: usize,
    /// Interpolation period, µs.
    pub period_us: u32,
    /// iceoryx2 service (machine) name.
    pub service: String,
    /// The simulated inputs M66 waits on (the machine's `[[io.input]]`).
    pub inputs: Arc<contour_plan::io::Inputs>,
    /// Where the engine's log lines go (programs started and ended, faults).
    pub log: fn(&str),
}

/// Why the engine did not start.
#[derive(Debug)]
pub enum StartError {
    /// The real-time thread or its publisher.
    RealTime(RtSpawnError),
    /// The consumer monitor could not be created: the transport's message.
    Monitor(String),
    /// The motion thread could not be created.
    MotionThread(std::io::Error),
    /// The motion thread ended at start-up.
    MotionEnded,
}

impl std::fmt::Display for StartError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StartError::RealTime(e) => e.fmt(f),
            StartError::Monitor(e) => f.write_str(e),
            StartError::MotionThread(e) => write!(f, "cannot start the motion thread: {e}"),
            StartError::MotionEnded => f.write_str("the motion thread ended at start-up"),
        }
    }
}

impl std::error::Error for StartError {}
