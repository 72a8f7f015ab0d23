//! Cutter radius compensation (G40, G41, G42, G41.1, G42.1) as LinuxCNC does it, in the XY
//! (G17) and XZ (G18) planes, in machine millimetres.
//!
//! The stage sits between the moves the interpreter makes and its output queue. With
//! compensation on it holds one offset move back, the *pending* move: the corner between it
//! and the next move decides where it ends (trimmed back at an inside corner, rounded by an
//! arc round the programmed corner at an outside one). Events and moves without motion in
//! the plane (Z-only moves) that come while a move is pending wait behind it, in order, and
//! go out with it. G40, a program stop (M0, M1, M60), the program end and the end of the
//! input let the pending move go out where it stands (perpendicular to its end).
//!
//! The stage is part of the block's transaction: the interpreter copies it before a block
//! and puts the copy back when the block fails. So a gouge found when the next block
//! arrives is that block's error, at its line: nothing of it happens, the pending move
//! still waits (for the next block that is accepted), and what went out stays as it was.
//! LinuxCNC stops the program at such an error; `contour check` goes on to report the
//! rest, and `plan`, `simulate` and `run` do not plan a program with errors.

mod corner;
mod hooks;
mod moves;
mod plane;
mod rules;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_props;

pub use corner::Side;

use crate::command::{Axes, Command, Move};
use crate::diag::Span;
use alloc::collections::VecDeque;
use alloc::vec::Vec;
use plane::V2;

/// Compensation in force (modal group 7), part of the modal state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// The tool's side of the path.
    pub side: Side,
    /// Tool radius, mm; 0 keeps the path as programmed (LinuxCNC's zero diameter) while
    /// the rules of compensation still apply.
    pub radius_mm: f64,
}

/// Most commands that wait behind a pending move; one more lets the pending move go out
/// where it stands (after which an inside corner cannot be trimmed: an error).
pub const MAX_HELD: usize = 1000;

/// The compensation stage: at most one pending move and what waits behind it.
#[derive(Debug, Clone, Default)]
pub struct Stage {
    /// The last offset move, its end not yet decided.
    pending: Option<Pending>,
    /// Events and moves without motion in the plane after `pending`, in program order.
    held: Vec<Command>,
    /// Where the tool is while it is off the programmed point: from the first offset move
    /// until the move after G40.
    tool: Option<Axes>,
    /// The entry move was made since G41/G42.
    entered: bool,
    /// G40 ended an offset path and no straight move followed yet: no arc may follow.
    exiting: bool,
}

/// An offset move whose end waits for the next corner.
#[derive(Debug, Clone)]
struct Pending {
    mv: Move,
    /// Its start in the plane, where LinuxCNC's checks measure from.
    start: V2,
    check: Check,
}

/// What trimming the end of a pending move must not do.
#[derive(Debug, Clone, Copy)]
enum Check {
    /// A line must not turn back against `dir` (its programmed direction).
    Line {
        /// Programmed direction, not normalised.
        dir: V2,
        /// A rapid (G0).
        rapid: bool,
    },
    /// An arc must not sweep more than it did when made.
    Arc {
        /// Centre, mm.
        center: V2,
        /// Counter-clockwise.
        ccw: bool,
        /// Full turns beyond the first.
        extra_turns: u32,
        /// Its sweep when made, rad.
        sweep: f64,
    },
}

impl Stage {
    /// Nothing pending, held or offset: moves pass unchanged.
    pub fn is_idle(&self) -> bool {
        self.pending.is_none() && self.held.is_empty() && self.tool.is_none()
    }

    /// Gives the commands waiting in the stage the source line `line` and place `span` (the
    /// call of a subroutine file whose lines made them).
    pub fn relabel(&mut self, line: u32, span: Span) {
        if let Some(p) = &mut self.pending {
            p.mv.line = line;
        }
        for c in &mut self.held {
            match c {
                Command::Move(m) => m.line = line,
                Command::Event {
                    line: l, span: s, ..
                } => (*l, *s) = (line, span),
            }
        }
    }

    /// `c` goes out, or waits behind the pending move.
    pub fn pass(&mut self, c: Command, out: &mut VecDeque<Command>) {
        if self.pending.is_none() {
            out.push_back(c);
            return;
        }
        if self.held.len() >= MAX_HELD {
            self.flush(out);
            out.push_back(c);
            return;
        }
        self.held.push(c);
    }

    /// The pending move goes out where it stands, then what waits behind it.
    pub fn flush(&mut self, out: &mut VecDeque<Command>) {
        if let Some(p) = self.pending.take() {
            out.push_back(Command::Move(p.mv));
        }
        out.extend(self.held.drain(..));
    }

    /// G41/G42: the next move is the entry move.
    pub fn on(&mut self) {
        self.entered = false;
    }

    /// G40: the pending move goes out; the next move leaves the offset path.
    pub fn off(&mut self, out: &mut VecDeque<Command>) {
        self.flush(out);
        self.entered = false;
        self.exiting = self.tool.is_some();
    }

    /// M2/M30: everything goes out and compensation ends.
    pub fn end(&mut self, out: &mut VecDeque<Command>) {
        self.flush(out);
        *self = Stage::default();
    }
}
