//! The motion engine of `contour daemon`: programs streamed in, planned ahead of the
//! real-time loop, cut and replanned for control requests a few milliseconds after the
//! loop's present, and sampled by the loop, which publishes every setpoint.
//!
//! ```text
//!  inputs (bounded) ─▶ motion thread ─pieces (SPSC)─▶ real-time thread ─iceoryx2─▶ consumer
//!                      (planner, program queue,       (Runner, publisher)
//!                       controls, consumer watch)
//! ```
//!
//! - [`Engine`]: the handle: programs ([`Job`]) and control requests ([`Control`]);
//! - `api`: requests and answers; `motion`: the planner thread; `rt`: the real-time thread
//!   and `Live`, what the two share; [`publish`]: the real-time thread owning a publisher
//!   and its sink (also used by `contour run`);
//! - `lead`: the motion queued ahead of the loop, and how a control request cuts it
//!   ([`CUT_MARGIN_S`] after the loop's present); `timeline`: a planner with its ring,
//!   journal and snapshots; `switch`: handing the loop a replacement tail at a cycle;
//! - [`report`]: what the engine reports (completion, status, timing).

#![forbid(unsafe_code)]

mod api;
mod lead;
mod motion;
pub mod publish;
pub mod report;
mod rt;
mod switch;
#[cfg(test)]
mod tests;
mod timeline;

pub use api::{Control, ControlError, Job, JobEvent, Msg, Reply, Setup, StartError};
pub use lead::{CUT_MARGIN_S, CutStats, Effect};
pub use motion::{LEAD_MIN_S, LEAD_TARGET_S, PLANNER_PRIORITY, START_STALL};
pub use report::{
    Outcome, ProgramDiagnostic, ProgramReport, Received, State, Status, StreamEnd, Timing,
};
use rt::Live;

use api::Request;
use std::sync::Arc;
use std::sync::mpsc::{self, Sender};

/// The running engine: its motion and real-time threads, reached through this handle (clone
/// it for each user).
#[derive(Debug, Clone)]
pub struct Engine {
    requests: Sender<Request>,
}

/// The engine's threads are gone: a program or request can no longer be taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EngineGone;

impl std::fmt::Display for EngineGone {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the motion thread is gone")
    }
}

impl std::error::Error for EngineGone {}

impl Engine {
    /// Starts the real-time thread (publishing on `setup.service`) and the motion thread.
    /// Fails when the publisher cannot be created (another process publishes for this
    /// machine) or a thread cannot start. `on_terminate` runs on the motion thread once a
    /// termination request (SIGTERM, SIGINT) has aborted the running program; the thread
    /// ends after it.
    pub fn start(
        setup: Setup,
        on_terminate: Box<dyn FnOnce() + Send>,
    ) -> Result<Engine, StartError> {
        let live = Arc::new(Live::default());
        let period_ns = u64::from(setup.period_us) * 1000;
        let rt = rt::spawn(setup.service.clone(), period_ns, live.clone())
            .map_err(StartError::RealTime)?;
        let requests = motion::spawn(setup, rt, live, on_terminate)?;
        Ok(Engine { requests })
    }

    /// Queues a program after those before it; its [`Job::events`] tell its position and
    /// when it starts, [`Job::done`] its report.
    pub fn submit(&self, job: Job) -> Result<(), EngineGone> {
        self.requests
            .send(Request::Program(job))
            .map_err(|_| EngineGone)
    }

    /// Applies a control request and waits for the answer.
    pub fn control(&self, control: Control) -> Result<Reply, ControlError> {
        let (tx, rx) = mpsc::channel();
        self.requests
            .send(Request::Control(control, tx))
            .map_err(|_| ControlError::Gone)?;
        rx.recv().unwrap_or(Err(ControlError::Gone))
    }
}
