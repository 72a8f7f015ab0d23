//! The interpreter's hooks into the stage: events in order with held moves, line tags.

use crate::command::{Command, Event};
use crate::diag::Span;
use crate::interp::Interpreter;

impl Interpreter {
    /// An event in order with the moves: behind a move that cutter compensation holds back,
    /// except program stops and the end, which let it go out first.
    pub(in crate::interp) fn push_event(&mut self, c: Command) {
        match &c {
            Command::Event {
                event: Event::End, ..
            } => self.comp.end(&mut self.out),
            Command::Event {
                event: Event::Stop | Event::OptionalStop,
                ..
            } => self.comp.flush(&mut self.out),
            _ => {}
        }
        self.comp.pass(c, &mut self.out);
    }

    /// Gives the commands that cutter compensation holds back the line `line` and place
    /// `span` (those of the call of the subroutine file whose lines made them).
    pub(crate) fn relabel_waiting(&mut self, line: u32, span: Span) {
        self.comp.relabel(line, span);
    }
}
