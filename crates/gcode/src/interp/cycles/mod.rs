//! Canned cycles: G73, G74, G81-G86 and G89 (LinuxCNC and Fanuc forms, `gcode`) and Siemens
//! CYCLE81-CYCLE83 with `MCALL` (`siemens`), expanded to rapid and feed lines, dwells and
//! spindle events before the planner.
//!
//! A cycle block is checked completely when it executes, so every error is reported at its
//! line and a rejected block moves nothing. It becomes a [`Hole`] (the holes of the block in
//! machine millimetres, `hole`), which [`Expansion`] (`expand`) turns into commands one hole
//! or peck at a time while they are taken: a block with many repeats or pecks keeps constant
//! memory. Every move and event of the expansion carries the cycle block's line. Cycle moves
//! run in exact-path mode (LinuxCNC switches to G61 for the cycle).

mod expand;
mod gcode;
mod hole;
mod siemens;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_errors;
#[cfg(test)]
mod tests_siemens;

pub(crate) use expand::Expansion;
pub use siemens::SiemensCycle;

use super::state::{Motion, State};
use super::words::Words;
use super::{BlockResult, Ctx, Interpreter};
use crate::command::Command;
use crate::diag::Span;
use alloc::rc::Rc;

impl Interpreter {
    /// A block in cycle mode `code` (`before`: the motion mode before the block): the cycle
    /// runs when the block names it or has axis words; it continues (sticky words) when the
    /// same cycle was in effect and no G80 is on the line.
    pub(super) fn cycle_block(
        &mut self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &mut State,
        code: CycleCode,
        named: bool,
        before: Motion,
    ) -> BlockResult {
        if !named && !w.has_unused_axes() {
            return Ok(());
        }
        self.leave_sync(ctx, st);
        let continues = before == st.motion && !w.has_g(800);
        self.canned_cycle(ctx, w, st, code, continues)
    }

    /// The next command of the canned cycle being expanded. The expansion makes a hole (or a
    /// peck) at a time: when a block's commands are taken before the next block executes (as
    /// the runner does), a cycle of any size keeps constant memory.
    pub fn next_cycle_command(&mut self) -> Option<Command> {
        let c = self.cycle.as_mut()?.next_command();
        if c.is_none() {
            self.cycle = None;
        }
        c
    }

    /// Gives the commands of the canned cycle still being expanded `line` and `span`.
    pub fn relabel_cycle(&mut self, line: u32, span: Span) {
        if let Some(x) = self.cycle.as_mut() {
            x.relabel(line, span);
        }
    }

    /// Expands the rest of a pending canned cycle into the queue (before the next block).
    pub(super) fn flush_cycle(&mut self) {
        if let Some(mut x) = self.cycle.take() {
            while let Some(c) = x.next_command() {
                self.out.push_back(c);
            }
        }
    }

    /// The block committed: the commands it queued after its cycle follow the cycle.
    pub(super) fn commit_cycle(&mut self) {
        if let Some(x) = self.cycle.as_mut() {
            x.set_tail(self.out.split_off(x.mark));
        }
    }
}

/// The canned cycle a motion mode runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CycleCode {
    /// G73: peck drilling with chip breaking (a short retract between pecks).
    G73,
    /// G74: left-hand tapping (spindle counter-clockwise in, clockwise out).
    G74,
    /// G81: drilling.
    G81,
    /// G82: drilling with a dwell at the bottom.
    G82,
    /// G83: peck drilling, out to R after every peck.
    G83,
    /// G84: right-hand tapping (spindle clockwise in, counter-clockwise out).
    G84,
    /// G85: boring, feed out.
    G85,
    /// G86: boring, spindle stop at the bottom, rapid out.
    G86,
    /// G89: boring with a dwell at the bottom, feed out.
    G89,
}

impl CycleCode {
    /// The cycle of a group-1 G code (`10 × number`), if it is one contour runs.
    pub fn from_g(g: u16) -> Option<CycleCode> {
        Some(match g {
            730 => CycleCode::G73,
            740 => CycleCode::G74,
            810 => CycleCode::G81,
            820 => CycleCode::G82,
            830 => CycleCode::G83,
            840 => CycleCode::G84,
            850 => CycleCode::G85,
            860 => CycleCode::G86,
            890 => CycleCode::G89,
            _ => return None,
        })
    }

    /// The code as written, for messages.
    pub fn name(self) -> &'static str {
        match self {
            CycleCode::G73 => "G73",
            CycleCode::G74 => "G74",
            CycleCode::G81 => "G81",
            CycleCode::G82 => "G82",
            CycleCode::G83 => "G83",
            CycleCode::G84 => "G84",
            CycleCode::G85 => "G85",
            CycleCode::G86 => "G86",
            CycleCode::G89 => "G89",
        }
    }
}

/// The modal state of canned cycles.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CycleModes {
    /// G99 (retract to R between and after holes) when true; G98 (to the level the block
    /// started at, or R when that is lower) when false, the start-up mode.
    pub retract_to_r: bool,
    /// The words of the last cycle block, used by the blocks that continue the same cycle.
    pub sticky: Sticky,
    /// Siemens `MCALL CYCLE8x(...)`: the cycle run after every block with axis words.
    pub modal_call: Option<Rc<SiemensCycle>>,
}

/// Cycle words as written (program units, in the distance mode of their block), kept for the
/// blocks that continue the same cycle with axis words only (LinuxCNC `cycle_r`, `cycle_cc`,
/// `cycle_p`, `cycle_q`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Sticky {
    /// R: the approach level.
    pub r: f64,
    /// The drilling-axis word (Z under G17): the bottom.
    pub depth: f64,
    /// P: the dwell (seconds; milliseconds in Fanuc).
    pub p: f64,
    /// Q: the peck depth.
    pub q: f64,
}

/// Above the last depth where G73 stops its retract and G83 its return into the hole, mm
/// (LinuxCNC's `G83_RAPID_DELTA`, 0.010 in).
pub const PECK_CLEARANCE_MM: f64 = 0.254;
