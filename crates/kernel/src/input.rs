//! The kernel's input: program text read on demand and moves pushed directly, through the
//! streaming path builder (`StreamBuilder::for_machine`, the inputs `contour simulate` plans
//! bit for bit), to planner inputs.

use crate::error::KernelError;
use contour_gcode::command::{Axes, Command};
use contour_gcode::config::InterpConfig;
use contour_gcode::program::DETECT_BYTES;
use contour_gcode::{Dialect, Output, Program, Severity};
use contour_plan::ceiling::MachineLimits;
use contour_plan::offline::Input;
use contour_plan::stream::StreamBuilder;
use std::collections::VecDeque;
use std::io::Cursor;

/// Warnings kept until taken; older ones are dropped beyond this.
const MAX_WARNINGS: usize = 64;
/// How far a move's start may lie from the end of the input so far, mm.
const START_TOLERANCE_MM: f64 = 1e-9;

/// True when every coordinate of `a` lies within `tol_mm` of `b`'s (NaN never does).
pub(crate) fn within(a: &Axes, b: &Axes, tol_mm: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol_mm)
}

/// `(x, y, z, a, b, c)`.
pub(crate) fn axes_text(p: &Axes) -> String {
    let parts: Vec<String> = p.iter().map(|x| x.to_string()).collect();
    format!("({})", parts.join(", "))
}

/// Program text and moves in, planner inputs out.
pub(crate) struct InputStage {
    limits: MachineLimits,
    config: InterpConfig,
    arc_radius_tolerance_mm: f64,
    builder: StreamBuilder,
    program: Option<Program<Cursor<Vec<u8>>>>,
    /// The end of the last move received, machine coordinates.
    position: Axes,
    /// No input follows what was received.
    finished: bool,
    warnings: VecDeque<String>,
}

impl InputStage {
    pub fn new(limits: MachineLimits, config: InterpConfig, arc_tol_mm: f64, start: Axes) -> Self {
        InputStage {
            limits,
            config,
            arc_radius_tolerance_mm: arc_tol_mm,
            builder: StreamBuilder::for_machine(limits),
            program: None,
            position: start,
            finished: false,
            warnings: VecDeque::new(),
        }
    }

    /// Queues a program; it starts where the input so far ends. `None` detects the dialect
    /// from the first 64 KiB, as `contour simulate` does.
    pub fn push_program(
        &mut self,
        text: Vec<u8>,
        dialect: Option<Dialect>,
    ) -> Result<(), KernelError> {
        self.accepting()?;
        let dialect = dialect.unwrap_or_else(|| {
            contour_gcode::dialect::detect(&text[..text.len().min(DETECT_BYTES)])
        });
        let program = Program::new(Cursor::new(text), dialect, self.config.clone());
        self.program = Some(program.start_at(self.position));
        Ok(())
    }

    /// Takes one command directly; a move must start where the input so far ends.
    pub fn push_command(&mut self, c: &Command) -> Result<(), KernelError> {
        self.accepting()?;
        if let Command::Move(m) = c
            && !within(&m.start, &self.position, START_TOLERANCE_MM)
        {
            return Err(KernelError::Argument(format!(
                "line {}: the move starts at {}, not where the input so far ends, {}",
                m.line,
                axes_text(&m.start),
                axes_text(&self.position)
            )));
        }
        self.command(c)
    }

    fn command(&mut self, c: &Command) -> Result<(), KernelError> {
        self.builder.command(c, self.arc_radius_tolerance_mm)?;
        if let Command::Move(m) = c {
            self.position = m.end;
        }
        Ok(())
    }

    fn accepting(&self) -> Result<(), KernelError> {
        if self.finished {
            Err(KernelError::State("the input was finished"))
        } else if self.program.is_some() {
            Err(KernelError::State("a program text is still being read"))
        } else {
            Ok(())
        }
    }

    /// Ends the moves received with an exact stop: the last one no longer waits for the
    /// next, and the motion lands exactly on its end.
    pub fn flush(&mut self) -> Result<(), KernelError> {
        let span = contour_gcode::Span::default();
        let stop = contour_gcode::command::Event::Stop;
        self.push_command(&Command::Event {
            line: 0,
            span,
            event: stop,
        })
    }

    /// No input follows: the program ends once what was received has run.
    pub fn finish(&mut self) {
        self.finished = true;
    }

    /// True after [`InputStage::finish`].
    pub fn is_finished(&self) -> bool {
        self.finished
    }

    /// The machine's arc radius tolerance, mm.
    pub fn arc_radius_tolerance_mm(&self) -> f64 {
        self.arc_radius_tolerance_mm
    }

    /// The end of the input so far.
    pub fn position(&self) -> Axes {
        self.position
    }

    /// The next planner input, `Ok(None)` when none is available now. On an error in the
    /// program the rest of its text is dropped; the blocks before the error stay.
    pub fn next(&mut self) -> Result<Option<Input>, KernelError> {
        loop {
            if let Some(input) = self.builder.pop() {
                return Ok(Some(input));
            }
            let Some(program) = self.program.as_mut() else {
                if self.finished {
                    // No more input: the last move is final.
                    self.builder.finish();
                    return Ok(self.builder.pop());
                }
                return Ok(None);
            };
            match program.next() {
                Some(Output::Command(c)) => {
                    if let Err(e) = self.command(&c) {
                        self.end_program();
                        return Err(e);
                    }
                }
                Some(Output::Diagnostic(d)) if d.severity == Severity::Error => {
                    self.end_program();
                    return Err(KernelError::Program(d));
                }
                Some(Output::Diagnostic(w)) => {
                    if self.warnings.len() == MAX_WARNINGS {
                        self.warnings.pop_front();
                    }
                    self.warnings.push_back(w.to_string());
                }
                None => self.end_program(),
            }
        }
    }

    /// The end of a program is the end of a run, as for `contour simulate`.
    fn end_program(&mut self) {
        self.program = None;
        self.builder.finish();
    }

    /// Drops everything not yet taken and starts again at `position`, finished or not.
    pub fn restart_at(&mut self, position: Axes, finished: bool) {
        self.program = None;
        self.builder = StreamBuilder::for_machine(self.limits);
        self.position = position;
        self.finished = finished;
    }

    /// The oldest warning not yet taken.
    pub fn take_warning(&mut self) -> Option<String> {
        self.warnings.pop_front()
    }
}
