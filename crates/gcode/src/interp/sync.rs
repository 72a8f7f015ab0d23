//! LinuxCNC G33 (spindle-synchronised motion) and G33.1 (rigid tapping) without a spindle
//! encoder: the feed is the pitch K (program units per revolution) times the programmed
//! spindle speed S (rpm), so the motion follows the commanded speed, not a measured spindle.
//!
//! As in LinuxCNC, synchronised motion starts and ends at rest (LinuxCNC waits for the
//! spindle's index there): an empty dwell stops the planner before the first G33 move of a
//! run and before the first other move after it; consecutive G33 moves blend. G33.1 feeds to
//! the end point, reverses the spindle, feeds back to its start at the same speed (times the
//! optional I), and restores the spindle's direction; both strokes end at rest.

use super::state::{Motion, State};
use super::words::Words;
use super::{Ctx, Interpreter};
use crate::block::Address;
use crate::command::{Axes, Event, Feed, Geometry, Move, SpindleDir};
use crate::diag::{Code, Diagnostic};
use crate::interp::BlockResult;
use alloc::format;

/// Which spindle-synchronised move a G33-family motion mode makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SyncKind {
    /// G33: a straight feed move at K × S.
    Thread,
    /// G33.1: rigid tapping, in to the end point and back out to the start.
    RigidTap,
}

impl SyncKind {
    fn name(self) -> &'static str {
        match self {
            SyncKind::Thread => "G33",
            SyncKind::RigidTap => "G33.1",
        }
    }
}

impl Interpreter {
    /// A block in a motion mode that makes its own moves: a canned cycle, G33 or G33.1.
    pub(super) fn own_moves_block(
        &mut self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &mut State,
        named: bool,
        before: Motion,
        g53: bool,
    ) -> BlockResult {
        match st.motion {
            Motion::Sync(kind) => self.sync_block(ctx, w, st, kind, named, g53),
            Motion::Cycle(code) => self.cycle_block(ctx, w, st, code, named, before),
            _ => Ok(()),
        }
    }

    /// A block in a G33 or G33.1 motion mode (`named`: the code is on the block).
    fn sync_block(
        &mut self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &mut State,
        kind: SyncKind,
        named: bool,
        g53: bool,
    ) -> BlockResult {
        if !w.has_unused_axes() {
            if !named {
                return Ok(());
            }
            return Err(ctx.err(
                Code::MissingWord,
                ctx.whole(),
                "All axes missing with motion code",
            ));
        }
        let name = kind.name();
        let pitch = w.take(b'K');
        let err = |code: Code, letter: Option<u8>, msg: &str| -> Diagnostic {
            let at = letter.and_then(|l| w.at(Address::Letter(l)));
            ctx.err(code, at.unwrap_or(ctx.whole()), msg)
        };
        let pitch =
            pitch.ok_or_else(|| err(Code::MissingWord, None, "K word missing with g33/g33.1"))?;
        if w.has(b'F') {
            return Err(err(
                Code::MissingWord,
                Some(b'F'),
                "F word used with a g33/g33.1",
            ));
        }
        if pitch <= 0.0 {
            let msg = format!("{name} needs a positive pitch K (distance per revolution)");
            return Err(err(Code::NumberRange, Some(b'K'), &msg));
        }
        if st.spindle == SpindleDir::Off {
            let msg = format!("Spindle not turning in {name}");
            return Err(err(Code::NoFeed, None, &msg));
        }
        if st.spindle_rpm <= 0.0 {
            let msg = format!("{name} needs a spindle speed: S is 0");
            return Err(err(Code::NoFeed, None, &msg));
        }
        if g53 {
            return Err(err(Code::ModalConflict, None, "Must use g0 or g1 with g53"));
        }
        if st.comp.is_some() {
            let msg = format!("{name} cannot be used with cutter radius compensation");
            return Err(err(Code::CutterComp, None, &msg));
        }
        let scale = st.lin_scale();
        let speed_mm_s = pitch * scale * st.spindle_rpm / 60.0;
        match kind {
            SyncKind::Thread => {
                let end = self.target(ctx, w, st, false)?;
                if !core::mem::replace(&mut st.synced, false) {
                    self.event(ctx, Event::Dwell(0.0));
                }
                let mv = self.sync_move(ctx, st, end, speed_mm_s, false);
                self.push_move(ctx, st, mv)?;
                st.synced = true;
                Ok(())
            }
            SyncKind::RigidTap => self.rigid_tap(ctx, w, st, speed_mm_s),
        }
    }

    /// G33.1: in at `speed_mm_s`, spindle reversed, out at `speed_mm_s` × I, spindle restored.
    fn rigid_tap(
        &mut self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &mut State,
        speed_mm_s: f64,
    ) -> BlockResult {
        if let Some(l) = [b'A', b'B', b'C'].into_iter().find(|&l| w.has(l)) {
            let at = w.at(Address::Letter(l)).unwrap_or(ctx.whole());
            return Err(ctx.err(Code::Unsupported, at, "G33.1 moves X, Y and Z only"));
        }
        let at_i = w.at(Address::Letter(b'I')).unwrap_or(ctx.whole());
        let multiplier = w.take(b'I').unwrap_or(1.0);
        if multiplier <= 0.0 {
            let msg = "G33.1 needs a positive I (spindle speed multiplier of the way out)";
            return Err(ctx.err(Code::NumberRange, at_i, msg));
        }
        let (start, end) = (st.pos, self.target(ctx, w, st, false)?);
        let (forward, rpm) = (st.spindle, st.spindle_rpm);
        let reverse = match forward {
            SpindleDir::Clockwise => SpindleDir::CounterClockwise,
            _ => SpindleDir::Clockwise,
        };
        self.event(ctx, Event::Dwell(0.0));
        st.synced = false;
        let tap_in = self.sync_move(ctx, st, end, speed_mm_s, true);
        self.push_move(ctx, st, tap_in)?;
        self.event(ctx, Event::Spindle(reverse));
        if multiplier != 1.0 {
            self.event(ctx, Event::SpindleSpeed(rpm * multiplier));
        }
        let tap_out = self.sync_move(ctx, st, start, speed_mm_s * multiplier, true);
        self.push_move(ctx, st, tap_out)?;
        self.event(ctx, Event::Spindle(forward));
        if multiplier != 1.0 {
            self.event(ctx, Event::SpindleSpeed(rpm));
        }
        Ok(())
    }

    /// A straight feed move from the current position to `end` at `speed_mm_s`.
    fn sync_move(&self, ctx: &Ctx<'_>, st: &State, end: Axes, speed_mm_s: f64, stop: bool) -> Move {
        let mut modes = st.move_modes(&self.config, false);
        modes.exact_stop_here |= stop;
        Move {
            line: ctx.block.line,
            start: st.pos,
            end,
            geometry: Geometry::Line,
            feed: Feed::Velocity(speed_mm_s),
            modes,
            programmed: None,
        }
    }

    /// Before a move that is not G33: the planner stops where a G33 run ends.
    pub(super) fn leave_sync(&mut self, ctx: &Ctx<'_>, st: &mut State) {
        if st.synced {
            st.synced = false;
            self.event(ctx, Event::Dwell(0.0));
        }
    }
}

#[cfg(test)]
mod tests;
