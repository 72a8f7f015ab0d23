//! The engine's answers as the protocol writes them: reply text of a control, refusals, the
//! completion report and the status as JSON.

use super::protocol::{Refusal, err, ok};
use crate::rt_stats::timing_json;
use contour_engine::{
    Control, ControlError, CutStats, Effect, Outcome, ProgramDiagnostic, ProgramReport, Reply,
    State, Status,
};
use serde_json::{Value, json};

/// The text after `OK` of an answered control.
pub fn reply_text(reply: &Reply) -> String {
    let (control, effect) = match reply {
        Reply::AlreadyHeld => return "hold: already held".into(),
        Reply::Status(s) => return status_json(s).to_string(),
        Reply::Applied { control, effect } => (control, effect),
    };
    let what = match control {
        Control::Override(percent) => format!("override {percent}%"),
        Control::Input { input, value } => format!("input {} {value}", input_name(*input)),
        Control::Hold => "hold".into(),
        Control::Resume => "resume".into(),
        Control::Abort => "abort".into(),
        Control::Status => "status".into(),
    };
    match effect {
        Some(e) => format!("{what} {}", effect_text(e)),
        None => what,
    }
}

/// When a control acts, for its reply.
fn effect_text(e: &Effect) -> String {
    format!(
        "at cycle {} (t = {:.6} s), requested at cycle {}",
        e.cycle, e.t_s, e.request_cycle
    )
}

/// `D3`, `A0`.
fn input_name(input: contour_gcode::command::Input) -> String {
    match input {
        contour_gcode::command::Input::Digital(n) => format!("D{n}"),
        contour_gcode::command::Input::Analog(n) => format!("A{n}"),
    }
}

/// A refused control as the protocol codes it.
pub fn refusal(e: ControlError) -> Refusal {
    let code = match e {
        ControlError::Idle => "idle",
        ControlError::NotHeld => "not-held",
        ControlError::NoConsumer => "no-consumer",
        ControlError::Gone => "internal",
    };
    Refusal::new(code, e.to_string())
}

/// A diagnostic as JSON (the client prints it as `PATH:LINE:COL: error[CODE]: message`).
pub fn diagnostic_json(d: &ProgramDiagnostic) -> Value {
    json!({
        "line": d.line,
        "col": d.col,
        "start": d.start,
        "end": d.end,
        "severity": d.severity.to_string(),
        "code": d.code,
        "message": d.message,
    })
}

/// The completion report as JSON.
pub fn report_json(r: &ProgramReport) -> Value {
    let received = r.received.as_ref();
    json!({
        "program": r.program,
        "outcome": r.outcome.as_str(),
        "blocks": received.map(|r| r.blocks),
        "path_length_mm": received.map(|r| r.path_length_mm),
        "duration_s": r.duration_s,
        "cycles": r.timing.map_or(0, |t| t.cycles),
        "timing": r.timing.as_ref().map(timing_json),
        "publish_errors": r.publish_errors,
        "faults": r.faults,
        "diagnostic": r.diagnostic.as_ref().map(diagnostic_json),
        "warnings": received.map_or(Vec::new(), |r| r.warnings.iter().map(diagnostic_json).collect()),
        "warnings_total": received.map_or(0, |r| r.warnings_total),
        "end_position_mm": r.end_position_mm,
    })
}

/// The reply line that ends a `PROGRAM` request: `OK done {report}` or `ERR <outcome>
/// {report}`.
pub fn report_line(r: &ProgramReport) -> String {
    let text = report_json(r).to_string();
    match r.outcome {
        Outcome::Completed => ok(&format!("done {text}")),
        Outcome::Error => err(&Refusal::new("program", text)),
        Outcome::Aborted => err(&Refusal::new("aborted", text)),
        Outcome::Disconnected => err(&Refusal::new("disconnected", text)),
    }
}

fn state_name(s: State) -> &'static str {
    match s {
        State::Idle => "idle",
        State::Aborting => "aborting",
        State::Planning => "planning",
        State::WaitingForConsumer => "waiting_for_consumer",
        State::Holding => "holding",
        State::Held => "held",
        State::Running => "running",
    }
}

fn cut_json(c: &CutStats) -> Value {
    json!({
        "cuts": c.cuts,
        "replayed_calls": c.replayed_calls,
        "control_us": c.control_us,
        "handover_ahead_s": c.handover_ahead_s,
        "refilled_ahead_s": c.refilled_ahead_s,
    })
}

/// The status as JSON.
pub fn status_json(s: &Status) -> Value {
    json!({
        "state": state_name(s.state),
        "program": s.program,
        "line": s.line,
        "feed_mm_s": s.feed_mm_s,
        "override_percent": s.override_percent,
        "queue_depth": s.queue_depth,
        "fault": s.fault,
        "faults": s.faults,
        "consumers": s.consumers,
        "cycles": s.cycles,
        "planned_ahead_s": s.planned_ahead_s,
        "planner_clones": s.planner_clones,
        "last_cut": s.last_cut.as_ref().map(cut_json),
        "position_mm": s.position_mm,
        "service": s.service,
        "period_us": s.period_us,
        "timing_us": s.timing.as_ref().map(timing_json),
        "last_program": s.last_program.as_ref().map(report_json),
    })
}
