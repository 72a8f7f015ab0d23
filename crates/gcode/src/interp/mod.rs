//! The modal interpreter: blocks in, moves in absolute machine millimetres and events out.
//!
//! A block either executes completely or not at all: the interpreter works on a copy of its
//! modal state and commits it, with the block's commands and parameter settings, only when the
//! whole block is valid. So an error never corrupts what was already accepted.

mod arc;
mod arc_move;
mod cfmt;
mod codes;
mod comp;
mod curve;
mod cycles;
mod fast;
mod frame;
mod modal;
mod nurbs;
mod offsets;
pub mod oword;
mod params;
mod polar;
mod rules;
mod settings;
mod state;
mod sync;
mod sync_io;
mod tools;
mod words;

pub use codes::{GCode, Group, g_key};
pub use nurbs::{MAX_DEGREE, uniform_knots, validate as validate_nurbs};
pub use params::{CALL_PARAMS, CallScope, Params, R_PARAMS};

use crate::block::{Address, Arg, Block, Keyword, NamedAddress, ParamRef, Procedure};
use crate::command::{
    Arc, Axes, BlendKind, Command, Compressor, Dynamics, Event, Feed, Geometry, Move, Plane,
    SpindleDir,
};
use crate::config::InterpConfig;
use crate::diag::{Code, Diagnostic, Span};
use crate::dialect::Dialect;
use alloc::boxed::Box;
use alloc::collections::VecDeque;
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use codes::{MGroup, fmt_code, g_group, g_unsupported, m_group, m_key};
use curve::Curve;
use params::EvalError;
use settings::ParamTarget;
use state::{FeedMode, Motion, PathMode, State};
use words::{At, Slot, Words, message_of, whole_number};

const AXIS_LETTERS: [u8; 6] = *b"XYZABC";

/// Largest magnitude of a word value (mm, inch, degrees, knots, weights...): far beyond any
/// machine, small enough that unit scaling and offsets stay finite.
pub const MAX_VALUE: f64 = 1e9;

/// Largest magnitude of a position, mm or degrees (reachable only by incremental moves).
pub const MAX_POSITION: f64 = 1e12;

/// Result of one block: an error, or nothing (warnings go to the diagnostics sink).
type BlockResult = Result<(), Diagnostic>;

/// The G-code interpreter for one program.
#[derive(Debug)]
pub struct Interpreter {
    dialect: Dialect,
    config: InterpConfig,
    strict: bool,
    state: State,
    params: Params,
    curve: Option<Box<Curve>>,
    words: Option<Box<Words>>,
    out: VecDeque<Command>,
    /// Cutter radius compensation between the moves made and `out`.
    comp: comp::Stage,
    warnings: Vec<Diagnostic>,
    ended: bool,
    fast_path: bool,
    /// What the last block asked of the control flow (M73, M98, M99).
    request: Option<oword::FlowRequest>,
    /// The canned cycle of the last block, expanded while its commands are taken.
    cycle: Option<Box<cycles::Expansion>>,
    /// Siemens settings the block has made, undone when it fails.
    undo: Vec<settings::Undo>,
    /// A Siemens subprogram is running (M17 returns instead of ending the program).
    in_subprogram: bool,
}

impl Interpreter {
    /// A fresh interpreter at the machine origin with the dialect's start-up modes.
    pub fn new(dialect: Dialect, config: InterpConfig) -> Self {
        let state = State::initial(&config, dialect);
        Interpreter {
            dialect,
            config,
            strict: false,
            state,
            params: Params::default(),
            curve: None,
            words: Some(Box::default()),
            out: VecDeque::new(),
            comp: comp::Stage::default(),
            warnings: Vec::new(),
            ended: false,
            fast_path: true,
            request: None,
            cycle: None,
            undo: Vec::new(),
            in_subprogram: false,
        }
    }

    /// Under strict mode, words that no code uses are errors instead of warnings.
    pub fn set_strict(&mut self, strict: bool) {
        self.strict = strict;
    }

    /// Turns the fast path for plain `G0`/`G1` blocks off (on by default); the general path
    /// gives the same commands, which tests check by comparing both.
    pub fn set_fast_path(&mut self, on: bool) {
        self.fast_path = on;
    }

    /// The dialect being interpreted.
    pub fn dialect(&self) -> Dialect {
        self.dialect
    }

    /// Current position in machine coordinates (mm, degrees).
    pub fn position(&self) -> Axes {
        self.state.pos
    }

    /// Starts the program at `pos` (machine coordinates) instead of the origin, for a
    /// program that continues where the machine stands.
    pub fn set_position(&mut self, pos: Axes) {
        self.state.pos = pos;
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// True after M2/M30 (later blocks are ignored).
    pub fn ended(&self) -> bool {
        self.ended
    }

    /// Executes one block. Its commands are queued (take them with [`Interpreter::pop_command`]
    /// or [`Interpreter::commands`]); warnings go to `diags`. On error the block has no effect:
    /// nothing is queued and the error is returned.
    pub fn execute(&mut self, block: &Block, diags: &mut Vec<Diagnostic>) -> BlockResult {
        self.flush_cycle();
        if self.ended || block.percent || self.try_fast(block) {
            return Ok(());
        }
        let mut st = self.state.clone();
        // A curve is never rolled back: an error breaks it as a whole, so it is taken, not copied.
        let mut curve = self.curve.take();
        let mark = self.out.len();
        let comp = self.comp.clone();
        let mut result = self.run_block(block, &mut st, &mut curve, diags);
        if result.is_ok() && st.pos.iter().any(|p| p.abs() > MAX_POSITION) {
            let ctx = Ctx { block };
            result = Err(ctx.err(
                Code::NumberRange,
                ctx.whole(),
                format!("the position would leave the range of {MAX_POSITION:e} mm"),
            ));
        }
        match result {
            Ok(assigns) => {
                for (target, value) in assigns {
                    self.set_param(&target, value);
                }
                self.undo.clear();
                st.exact_stop_here = false;
                self.state = st;
                self.curve = curve;
                self.commit_cycle();
                Ok(())
            }
            Err(e) => {
                self.undo_settings();
                self.out.truncate(mark);
                self.comp = comp;
                self.request = None;
                self.cycle = None;
                // A broken curve is dropped as a whole; its remaining blocks are skipped.
                if let Some(mut c) = curve {
                    c.poison();
                    self.curve = Some(c);
                }
                Err(e)
            }
        }
    }

    /// What the last executed block asked of the control flow (M73, M98, M99), taken.
    pub(crate) fn take_flow(&mut self) -> Option<oword::FlowRequest> {
        self.request.take()
    }

    /// The next queued command, in program order (a canned cycle is expanded here: see
    /// [`Interpreter::next_cycle_command`]).
    pub fn pop_command(&mut self) -> Option<Command> {
        self.out.pop_front().or_else(|| self.next_cycle_command())
    }

    /// The queue of executed commands not yet taken, without the rest of a canned cycle
    /// still being expanded.
    pub fn commands(&mut self) -> &mut VecDeque<Command> {
        &mut self.out
    }

    /// Ends the program: closes an open BSPLINE, reports an unfinished G5.2/G6.2 curve, lets
    /// the move that cutter compensation holds back go out.
    pub fn finish(&mut self, last_line: u32) -> BlockResult {
        self.flush_cycle();
        self.comp.flush(&mut self.out);
        let Some(curve) = self.curve.take() else {
            return Ok(());
        };
        let span = Span {
            line: last_line,
            col: 1,
            start: 0,
            end: 0,
        };
        match curve.close_at_end() {
            Ok(Some(mv)) => {
                self.state.pos = mv.end;
                self.out.push_back(Command::Move(*mv));
                Ok(())
            }
            Ok(None) => Ok(()),
            Err((code, msg)) => Err(Diagnostic::error(code, span, msg)),
        }
    }

    fn run_block(
        &mut self,
        block: &Block,
        st: &mut State,
        curve: &mut Option<Box<Curve>>,
        diags: &mut Vec<Diagnostic>,
    ) -> Result<Vec<(ParamTarget, f64)>, Diagnostic> {
        let ctx = Ctx { block };
        self.warnings.clear();
        let mut w = self.words.take().unwrap_or_default();
        let r = self.run_words(block, &ctx, &mut w, st, curve, diags);
        self.words = Some(w);
        r
    }

    fn run_words(
        &mut self,
        block: &Block,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &mut State,
        curve: &mut Option<Box<Curve>>,
        diags: &mut Vec<Diagnostic>,
    ) -> Result<Vec<(ParamTarget, f64)>, Diagnostic> {
        let assigns = self.collect(block, ctx, w)?;
        self.check_rules(ctx, w)?;
        let r = self.apply(ctx, w, st, curve);
        let mut r = r.map(|()| assigns);
        if r.is_ok() {
            diags.append(&mut self.warnings);
            for (addr, slot) in w.unused() {
                let name = match addr {
                    Address::Letter(l) => String::from(l as char),
                    Address::Named(n) => String::from(n.name()),
                };
                let msg = format!("{name} word is not used by any code on this line");
                let span = ctx.span(At {
                    offset: slot.offset,
                    len: slot.len,
                });
                if self.strict {
                    r = Err(Diagnostic::error(Code::UnusedWord, span, msg));
                    break;
                }
                diags.push(Diagnostic::warning(Code::UnusedWord, span, msg));
            }
        }
        r
    }

    /// Executes the block's codes in RS274 order on `st`, writing commands to `self.out`.
    fn apply(
        &mut self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &mut State,
        curve: &mut Option<Box<Curve>>,
    ) -> BlockResult {
        for &(g, at) in &w.g {
            if let Some(why) = g_unsupported(self.dialect, g) {
                return Err(ctx.err(Code::Unsupported, at, format!("G{}: {why}", fmt_code(g))));
            }
        }
        self.comp_rules(ctx, w, st)?;
        let block = ctx.block;
        st.exact_stop_here = w.has_g(90);
        // A Siemens B-spline ends before any block that is not one of its points.
        let explicit =
            w.g.iter()
                .find(|(g, _)| g_group(self.dialect, *g) == Some(Group::Motion) && *g != 800)
                .map(|e| e.0);
        let bspline_point = block.keywords.iter().any(|k| k.0 == Keyword::Bspline);
        if curve
            .as_ref()
            .is_some_and(|c| c.is_ended_by(w, explicit) && !bspline_point)
            && let Some(c) = curve.take()
        {
            self.close_curve(ctx, st, *c)?;
        }
        // Comments and messages.
        if let Some(c) = &block.comment
            && let Some(text) = message_of(c)
        {
            self.event(ctx, Event::Message(text));
        }
        for call in &block.calls {
            match call.procedure {
                Procedure::Msg => {
                    let text = call.args.iter().find_map(|a| match a {
                        Arg::Str(s) => Some(s.clone()),
                        _ => None,
                    });
                    self.event(ctx, Event::Message(text.unwrap_or_default()));
                }
                Procedure::Cycle81 | Procedure::Cycle82 | Procedure::Cycle83 => {} // after motion
                Procedure::Cycle832 => state::cycle832(st, &call.args).map_err(|m| {
                    ctx.err(
                        Code::MissingWord,
                        At {
                            offset: call.offset,
                            len: 8,
                        },
                        m,
                    )
                })?,
            }
        }
        // Feed mode, F, S, T.
        for &(g, _) in &w.g {
            match g {
                930 => st.feed_mode = FeedMode::InverseTime,
                940 => st.feed_mode = FeedMode::PerMinute,
                950 => st.feed_mode = FeedMode::PerRevolution,
                _ => {}
            }
        }
        let siemens_dwell = self.dialect == Dialect::Siemens && w.has_g(40);
        if !siemens_dwell && let Some(f) = w.take(b'F') {
            if f < 0.0 {
                return Err(ctx.err(
                    Code::MissingWord,
                    w.at(Address::Letter(b'F')).unwrap_or(ctx.whole()),
                    "Negative F word found",
                ));
            }
            st.feed = f;
        }
        if let Some(s) = w.take(b'S').filter(|_| !siemens_dwell || w.has(b'F')) {
            if s < 0.0 {
                return Err(ctx.err(
                    Code::MissingWord,
                    w.at(Address::Letter(b'S')).unwrap_or(ctx.whole()),
                    "Negative spindle speed found",
                ));
            }
            if s != st.spindle_rpm {
                st.spindle_rpm = s;
                self.event(ctx, Event::SpindleSpeed(s));
            }
        }
        if self.dialect == Dialect::Siemens {
            // D selects the cutting edge of the active tool; contour has no edge data, and
            // without radius compensation the edge does not change the path.
            w.take(b'D');
        }
        if let Some(t) = w.take(b'T') {
            let at = w.at(Address::Letter(b'T')).unwrap_or(ctx.whole());
            let n = whole_number(t).ok_or_else(|| {
                ctx.err(
                    Code::MissingWord,
                    at,
                    "T word must be a non-negative integer",
                )
            })?;
            st.tool_selected = n;
            self.event(ctx, Event::ToolSelect(n));
        }
        self.io_codes(ctx, w)?;
        // M6, spindle, coolant.
        if w.has_m(6) {
            st.tool_loaded = st.tool_selected;
            self.event(ctx, Event::ToolChange(st.tool_selected));
        }
        for i in 0..w.m.len() {
            let m = w.m[i].0;
            match m {
                3..=5 => {
                    st.spindle = match m {
                        3 => SpindleDir::Clockwise,
                        4 => SpindleDir::CounterClockwise,
                        _ => SpindleDir::Off,
                    };
                    self.event(ctx, Event::Spindle(st.spindle));
                }
                7..=9 => {
                    match m {
                        7 => st.mist = true,
                        8 => st.flood = true,
                        _ => (st.mist, st.flood) = (false, false),
                    }
                    self.event(
                        ctx,
                        Event::Coolant {
                            mist: st.mist,
                            flood: st.flood,
                        },
                    );
                }
                _ => {}
            }
        }
        self.user_codes(ctx, w);
        if w.has_m(73) {
            // M73 saves the state as it is here in the order of execution (LinuxCNC).
            self.request_mut(ctx).save = Some(Box::new(st.clone()));
        }
        // Siemens keywords.
        let mut bspline_kw = false;
        for &(kw, _) in &block.keywords {
            match kw {
                Keyword::Bspline => bspline_kw = true,
                Keyword::Soft => st.modes.soft = true,
                Keyword::Brisk => st.modes.soft = false,
                Keyword::Ffwon => st.modes.feed_forward = true,
                Keyword::Ffwof => st.modes.feed_forward = false,
                Keyword::Dynnorm => st.modes.dynamics = Dynamics::Norm,
                Keyword::Dynpos => st.modes.dynamics = Dynamics::Pos,
                Keyword::Dynrough => st.modes.dynamics = Dynamics::Rough,
                Keyword::Dynsemifin => st.modes.dynamics = Dynamics::SemiFinish,
                Keyword::Dynfinish => st.modes.dynamics = Dynamics::Finish,
                Keyword::Compon => st.compressor = Compressor::On,
                Keyword::Compcurv => st.compressor = Compressor::Curvature,
                Keyword::Compcad => st.compressor = Compressor::Cad,
                Keyword::Compof => st.compressor = Compressor::Off,
                Keyword::Mcall => {}
            }
        }
        // Dwell.
        if w.has_g(40) {
            let seconds = self.dwell_seconds(ctx, w, st)?;
            self.event(ctx, Event::Dwell(seconds));
        }
        // Modal settings.
        self.apply_modal_codes(ctx, w, st)?;
        // Group 0 codes that move or set offsets, then motion.
        let g53 = w.has_g(530);
        let axes_given = w.has_axes();
        if let Some(&(g, _)) = w.g.iter().find(|(g, _)| matches!(g, 280 | 300)) {
            self.home(ctx, w, st, g)?;
        } else if let Some(&(_, at)) = w.g.iter().find(|(g, _)| *g == 100) {
            self.g10(ctx, w, st, at)?;
        } else if let Some(&(g, at)) = w.g.iter().find(|(g, _)| matches!(g, 920..=922)) {
            self.set_g92(ctx, w, st, g, at)?;
        } else {
            self.motion(ctx, w, st, curve, g53, bspline_kw)?;
        }
        self.siemens_cycles(ctx, w, st, axes_given)?;
        // Stops, program end, subprogram call and return.
        for i in 0..w.m.len() {
            match w.m[i].0 {
                0 | 60 => self.event(ctx, Event::Stop),
                1 => self.event(ctx, Event::OptionalStop),
                17 if self.in_subprogram => self.request_mut(ctx).ret = true,
                2 | 30 | 17 => {
                    if let Some(c) = curve.take() {
                        self.close_curve(ctx, st, *c)?;
                    }
                    st.program_end_reset(&self.config);
                    self.ended = true;
                    self.event(ctx, Event::End);
                }
                98 => self.m98(ctx, w)?,
                99 => {
                    if let Some(at) = w.at(Address::Letter(b'P')) {
                        return Err(ctx.err(
                            Code::Unsupported,
                            at,
                            "M99 P (a return to a sequence number) is not supported",
                        ));
                    }
                    self.request_mut(ctx).ret = true;
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// `M98 P<program> [L<count>]`.
    fn m98(&mut self, ctx: &Ctx<'_>, w: &mut Words) -> BlockResult {
        let m98 = w.m.iter().find(|m| m.0 == 98).map_or(ctx.whole(), |m| m.1);
        let number = |w: &mut Words, l: u8, what: &str| -> Result<Option<u32>, Diagnostic> {
            let at = w.at(Address::Letter(l)).unwrap_or(m98);
            w.take(l)
                .map(|v| {
                    whole_number(v).ok_or_else(|| {
                        ctx.err(
                            Code::MissingWord,
                            at,
                            format!("{what} of M98 must be a non-negative integer"),
                        )
                    })
                })
                .transpose()
        };
        let p = number(w, b'P', "the P word (program number)")?.ok_or_else(|| {
            ctx.err(
                Code::MissingWord,
                m98,
                "M98 needs a P word: the program number",
            )
        })?;
        let l = number(w, b'L', "the L word (repeat count)")?;
        self.request_mut(ctx).call = Some(oword::FanucCall::new(self.dialect, p, l));
        Ok(())
    }

    /// The block's request to the control flow, created at the block's first M73/M98/M99.
    fn request_mut(&mut self, ctx: &Ctx<'_>) -> &mut oword::FlowRequest {
        self.request.get_or_insert_with(|| oword::FlowRequest {
            site: ctx.span(ctx.whole()),
            ..Default::default()
        })
    }

    fn motion(
        &mut self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &mut State,
        curve: &mut Option<Box<Curve>>,
        g53: bool,
        bspline_kw: bool,
    ) -> BlockResult {
        let before = st.motion;
        let explicit =
            w.g.iter()
                .find(|(g, _)| g_group(self.dialect, *g) == Some(Group::Motion) && *g != 800)
                .copied();
        let g5_3 =
            w.g.iter()
                .find(|(g, _)| *g == 53 && self.dialect == Dialect::LinuxCnc)
                .copied();
        if w.has_g(800) && explicit.is_none() {
            st.motion = Motion::None;
        }
        // Open multi-block curves decide first what this block means to them.
        let cue = curve::Cue {
            explicit: explicit.map(|e| e.0),
            g5_3: g5_3.is_some(),
            bspline_kw,
        };
        if let Some(c) = curve.as_mut()
            && c.is_poisoned()
        {
            match c.skip_poisoned(&cue, w) {
                curve::Skip::Inside => return Ok(()),
                curve::Skip::Ended => {
                    *curve = None;
                    return Ok(());
                }
                curve::Skip::EndedBefore => *curve = None,
            }
        }
        if let Some(c) = curve.as_mut().filter(|c| !c.is_poisoned()) {
            match c.accept(ctx, w, st, &self.config, &cue)? {
                curve::Step::Consumed => return Ok(()),
                curve::Step::Finished(mv) => {
                    *curve = None;
                    self.push_move(ctx, st, *mv)?;
                    return Ok(());
                }
                curve::Step::Closed(mv) => {
                    *curve = None;
                    if let Some(mv) = mv {
                        self.push_move(ctx, st, *mv)?;
                    }
                }
            }
        }
        if let Some((_, at)) = g5_3 {
            if curve.is_none() {
                return Err(ctx.err(
                    Code::NurbsNotStarted,
                    at,
                    "Cannot use G5.3 without G5.2 first",
                ));
            }
            return Ok(());
        }
        if let Some((g, _)) = explicit {
            st.motion = Motion::from_code(g, self.dialect);
        }
        if bspline_kw {
            st.motion = Motion::Bspline;
        }
        if explicit.is_some() || w.has_axes() {
            frame::check_supported(ctx, w, st, explicit.map_or(ctx.whole(), |e| e.1))?;
        }
        if let Motion::Cycle(_) | Motion::Sync(_) = st.motion {
            return self.own_moves_block(ctx, w, st, explicit.is_some(), before, g53);
        }
        let has_axes = w.has_unused_axes();
        let starts_curve = matches!(st.motion, Motion::Nurbs52 | Motion::Nurbs62)
            && (explicit.is_some() || has_axes || w.has(b'K'));
        if !has_axes && !starts_curve && (st.motion != Motion::Bspline || !bspline_kw) {
            let full_circle = matches!(st.motion, Motion::Arc { .. })
                && explicit.is_some()
                && (b"IJK".iter().any(|&l| w.has(l)));
            if !full_circle {
                return Ok(());
            }
        }
        let at = explicit.map(|e| e.1).unwrap_or(ctx.whole());
        match st.motion {
            Motion::None => Err(ctx.err(
                Code::NoMotionMode,
                ctx.whole(),
                "Cannot use axis values without a g code that uses them",
            )),
            Motion::Rapid => {
                let t = self.target(ctx, w, st, g53)?;
                self.straight(ctx, st, t, Feed::Rapid)
            }
            Motion::Linear => {
                let t = self.target(ctx, w, st, g53)?;
                let feed = self.feed(
                    ctx,
                    w,
                    st,
                    "Cannot do g1 with zero feed rate",
                    "F word missing with inverse time g1 move",
                )?;
                self.straight(ctx, st, t, feed)
            }
            Motion::Arc { clockwise } => self.arc(ctx, w, st, clockwise, at),
            Motion::Cubic | Motion::Quadratic => {
                let mv = curve::bezier(ctx, w, st, &self.config, st.motion == Motion::Cubic)?;
                let feed = self.feed(
                    ctx,
                    w,
                    st,
                    "Cannot make a spline with zero feed rate",
                    "F word missing with inverse time spline move",
                )?;
                self.push_move(ctx, st, Move { feed, ..mv })?;
                Ok(())
            }
            Motion::Cycle(_) | Motion::Sync(_) => Ok(()), // run above
            Motion::Nurbs52 | Motion::Nurbs62 | Motion::Bspline => {
                if st.feed_mode != FeedMode::PerMinute
                    && (self.dialect == Dialect::Fanuc || st.motion == Motion::Nurbs62)
                {
                    return Err(ctx.err(Code::NurbsOrder, at, "MODE INCOMPATIBLE WITH NURBS INTERPOLATION: G06.2 needs G94 feed per minute"));
                }
                let feed = self.feed(
                    ctx,
                    w,
                    st,
                    "Cannot make a NURBS with 0 feedrate",
                    "F word missing with inverse time NURBS move",
                )?;
                let mut c = Curve::start(ctx, w, st, &self.config, feed)?;
                match c.accept(
                    ctx,
                    w,
                    st,
                    &self.config,
                    &curve::Cue {
                        explicit: None,
                        g5_3: false,
                        bspline_kw,
                    },
                )? {
                    curve::Step::Finished(mv) => self.push_move(ctx, st, *mv)?,
                    _ => *curve = Some(Box::new(c)),
                }
                Ok(())
            }
        }
    }

    fn close_curve(&mut self, ctx: &Ctx<'_>, st: &mut State, c: Curve) -> BlockResult {
        match c.close_at_end() {
            Ok(Some(mv)) => self.push_move(ctx, st, *mv),
            Ok(None) => Ok(()),
            Err((code, msg)) => Err(ctx.err(code, ctx.whole(), msg)),
        }
    }

    fn straight(&mut self, ctx: &Ctx<'_>, st: &mut State, to: Axes, feed: Feed) -> BlockResult {
        let mv = Move {
            line: ctx.block.line,
            start: st.pos,
            end: to,
            geometry: Geometry::Line,
            feed,
            modes: st.move_modes(&self.config, matches!(feed, Feed::Rapid)),
            programmed: None,
        };
        self.push_move(ctx, st, mv)
    }

    /// A move made by the block: out, or through cutter radius compensation.
    fn push_move(&mut self, ctx: &Ctx<'_>, st: &mut State, mv: Move) -> BlockResult {
        self.leave_sync(ctx, st);
        let end = mv.end;
        if st.comp.is_none() && self.comp.is_idle() {
            self.out.push_back(Command::Move(mv));
        } else {
            self.comp
                .take(st.comp, st.plane, st.pos, mv, &mut self.out)
                .map_err(|msg| ctx.err(Code::CutterComp, ctx.whole(), msg))?;
        }
        st.pos = end;
        Ok(())
    }

    fn event(&mut self, ctx: &Ctx<'_>, event: Event) {
        self.push_event(Command::Event {
            line: ctx.block.line,
            span: ctx.span(ctx.whole()),
            event,
        });
    }
}

/// Per-block context for building diagnostics.
pub(crate) struct Ctx<'a> {
    pub(crate) block: &'a Block,
}

impl Ctx<'_> {
    pub(crate) fn span(&self, at: At) -> Span {
        let start = self.block.line_start + u64::from(at.offset);
        Span {
            line: self.block.line,
            col: at.offset + 1,
            start,
            end: start + u64::from(at.len.max(1)),
        }
    }

    pub(crate) fn whole(&self) -> At {
        let first = self.block.words.first().map_or(0, |w| w.offset);
        At {
            offset: first,
            len: self.block.text_len.saturating_sub(first).max(1),
        }
    }

    pub(crate) fn err(&self, code: Code, at: At, msg: impl Into<String>) -> Diagnostic {
        Diagnostic::error(code, self.span(at), msg)
    }

    fn eval_error(&self, at: At, e: EvalError) -> Diagnostic {
        match e {
            EvalError::Undefined(m) => self.err(Code::ParamUndefined, at, m),
            EvalError::Range(m) => self.err(Code::ParamRange, at, m),
            EvalError::Domain(m) => self.err(Code::MathDomain, at, m),
            EvalError::Unsupported(m) => self.err(Code::Unsupported, at, m),
        }
    }
}

#[cfg(test)]
mod tests;
