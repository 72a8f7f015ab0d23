//! One client connection: reads requests, streams programs into the motion thread, writes
//! the replies.
//!
//! A program is parsed and turned into planner inputs while its lines arrive
//! ([`StreamBuilder`]); the inputs go to the motion thread over a bounded channel, so a
//! client that sends faster than the machine runs simply waits. The program stops at its
//! first error (the blocks before it run), and the rest of its lines up to `END` are read
//! and dropped, so the connection stays usable.

use super::protocol::{self, MAX_LINE_BYTES, Refusal, err, ok};
use super::render::{refusal, reply_text, report_line};
use super::wire::{BodyEnd, Line, Wire};
use contour_engine::{
    Control, ControlError, Engine, Job, JobEvent, Msg, ProgramDiagnostic, Received, StreamEnd,
};
use contour_gcode::command::{Axes, Command};
use contour_gcode::config::InterpConfig;
use contour_gcode::program::{Output, Program};
use contour_gcode::{Diagnostic, Dialect, Severity};
use contour_plan::ceiling::MachineLimits;
use contour_plan::stream::StreamBuilder;
use std::io::{self, Read, Write};
use std::sync::mpsc::{self, SyncSender};

/// Planner inputs buffered between a session and the motion thread.
const INPUT_QUEUE: usize = 64;
/// Warnings kept per program for the report.
const MAX_WARNINGS: usize = 20;

/// What every session needs.
#[derive(Debug, Clone)]
pub struct Context {
    /// The motion engine.
    pub engine: Engine,
    /// The machine's interpreter settings.
    pub interp: InterpConfig,
    /// Arc radius tolerance for path building, mm.
    pub arc_radius_tolerance_mm: f64,
    /// The machine's limits, for the choice between blending a corner and stopping at it.
    pub limits: MachineLimits,
}

/// Serves one connection until the client closes it.
pub fn serve<S: Read + Write>(stream: S, mut out: impl Write, ctx: &Context) {
    let mut wire = Wire::new(stream);
    while let Ok(Some(line)) = wire.read_line() {
        let reply = match line {
            Line::TooLong(n) => err(&Refusal::new(
                "line-too-long",
                format!("request line of {n} bytes; the limit is {MAX_LINE_BYTES} bytes"),
            )),
            Line::NotUtf8 => err(&Refusal::new("malformed", "request line is not UTF-8")),
            Line::Text(text) => match protocol::parse(&text) {
                Err(r) => err(&r),
                Ok(protocol::Request::Program { name, dialect }) => {
                    match program(&mut wire, &mut out, ctx, name, dialect) {
                        Ok(()) => continue,
                        Err(_) => return,
                    }
                }
                Ok(protocol::Request::Control(c)) => control(ctx, c),
            },
        };
        if out.write_all(reply.as_bytes()).is_err() {
            return;
        }
    }
}

fn gone() -> String {
    err(&refusal(ControlError::Gone))
}

fn control(ctx: &Context, c: Control) -> String {
    match ctx.engine.control(c) {
        Ok(reply) => ok(&reply_text(&reply)),
        Err(e) => err(&refusal(e)),
    }
}

/// Runs one `PROGRAM` request: queue, wait for the turn, stream, report.
fn program<R: Read>(
    wire: &mut Wire<R>,
    out: &mut impl Write,
    ctx: &Context,
    name: String,
    dialect: Option<Dialect>,
) -> io::Result<()> {
    let (events_tx, events) = mpsc::channel();
    let (inputs_tx, inputs) = mpsc::sync_channel(INPUT_QUEUE);
    let (done_tx, done) = mpsc::channel();
    let job = Job {
        name,
        events: events_tx,
        inputs,
        done: done_tx,
    };
    if ctx.engine.submit(job).is_err() {
        io::copy(&mut wire.body(), &mut io::sink())?;
        return out.write_all(gone().as_bytes());
    }
    match events.recv() {
        Ok(JobEvent::Queued(ahead)) => out.write_all(ok(&format!("queued {ahead}")).as_bytes())?,
        _ => return out.write_all(gone().as_bytes()),
    }
    let Ok(JobEvent::Go(start)) = events.recv() else {
        return out.write_all(gone().as_bytes());
    };
    let received = stream(wire, ctx, dialect, start, &inputs_tx)?;
    // The motion thread may have stopped listening (abort): nothing more to say then.
    let _ = inputs_tx.send(Msg::End(received));
    drop(inputs_tx);
    let reply = done.recv().map_or_else(|_| gone(), |r| report_line(&r));
    out.write_all(reply.as_bytes())
}

/// Parses the body and sends its planner inputs; reads the body to its end in any case.
fn stream<R: Read>(
    wire: &mut Wire<R>,
    ctx: &Context,
    dialect: Option<Dialect>,
    start: Axes,
    tx: &SyncSender<Msg>,
) -> io::Result<Received> {
    let dialect = match dialect {
        Some(d) => d,
        None => contour_gcode::dialect::detect(wire.peek_body()?),
    };
    let body_end = wire.body_end_handle();
    let mut builder = StreamBuilder::for_machine(ctx.limits);
    let (mut blocks, mut warnings, mut warnings_total) = (0, Vec::new(), 0);
    let mut error = None;
    let mut listened = true;
    {
        let program = Program::new(wire.body(), dialect, ctx.interp.clone()).start_at(start);
        'read: for item in program {
            if body_end.get() == BodyEnd::Disconnected {
                // What follows comes from the end of the input, not from a received block.
                break;
            }
            match item {
                Output::Command(c) => {
                    blocks += usize::from(matches!(c, Command::Move(_)));
                    if let Err(e) = builder.command(&c, ctx.arc_radius_tolerance_mm) {
                        error = Some(ProgramDiagnostic::error_at_line(
                            e.line,
                            "path",
                            format!("cannot build the path: {}", e.error),
                        ));
                        break;
                    }
                    while let Some(input) = builder.pop() {
                        if tx.send(Msg::Input(input)).is_err() {
                            listened = false;
                            break 'read;
                        }
                    }
                }
                Output::Diagnostic(d) if d.severity == Severity::Error => {
                    error = Some(diagnostic(&d));
                    break;
                }
                Output::Diagnostic(d) => {
                    warnings_total += 1;
                    if warnings.len() < MAX_WARNINGS {
                        warnings.push(diagnostic(&d));
                    }
                }
            }
        }
    }
    if listened {
        // The last move before an error, a disconnect or the end is final now.
        builder.finish();
        while let Some(input) = builder.pop() {
            if tx.send(Msg::Input(input)).is_err() {
                break;
            }
        }
    }
    wire.drain_body()?;
    let end = match error {
        Some(d) => StreamEnd::Error(d),
        None if wire.body_end() == BodyEnd::Disconnected => StreamEnd::Disconnected,
        None => StreamEnd::Complete,
    };
    Ok(Received {
        blocks,
        path_length_mm: builder.programmed_length_mm(),
        end,
        warnings,
        warnings_total,
    })
}

/// An interpreter diagnostic as the engine carries it to the report.
fn diagnostic(d: &Diagnostic) -> ProgramDiagnostic {
    ProgramDiagnostic {
        line: d.span.line,
        col: d.span.col,
        start: d.span.start,
        end: d.span.end,
        severity: d.severity,
        code: d.code.as_str().to_owned(),
        message: d.message.clone(),
    }
}
