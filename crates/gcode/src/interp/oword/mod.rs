//! O-word control flow (LinuxCNC subroutines, conditionals and loops) and Fanuc-style
//! numbered subprograms (`M98 P<n> [L<k>]` / `M99`).
//!
//! [`Flow`] decides where each line comes from and what an O word (or M98/M99/M73) does; the
//! [`Runner`](crate::runner::Runner) reads the lines it asks for and runs the others through the
//! [`Interpreter`]. Bodies are replayed from kept source lines, never re-read:
//! - a subroutine's lines are kept when its definition is read (`o<n> sub` to `o<n> endsub`,
//!   or a numbered program from `O<n>` to its `M99`), in the order read, wherever it stands;
//! - the main program's lines are kept from the start of the outermost open loop, from the
//!   `M98` whose program is searched for further on, and, up to [`RESTART_BYTES`], from the
//!   first line so that `M99` in the main program can restart it.
//!
//! So memory is bounded by the program's structure (bodies and loops), not by how often they
//! run, and a program without O words keeps constant memory. Lines read from kept text count
//! towards [`InterpConfig::max_replayed_blocks`](crate::config::InterpConfig), kept text towards
//! [`InterpConfig::max_kept_bytes`](crate::config::InterpConfig); beyond either the program stops
//! with a `flow-limit` error.

mod call;
mod control;
mod define;
mod fanuc;
mod jumps;
mod procs;
mod siemens;
mod skip;
mod store;
#[cfg(test)]
mod tests;

pub use define::SubFile;
pub use fanuc::{FanucCall, FlowRequest};
pub use procs::Wanted;
pub use store::{FileId, MAIN_FILE};

use super::params::CallScope;
use super::state::State;
use super::{Ctx, Interpreter, whole_number};
use crate::block::{Block, OKeyword, OLabel, OWord};
use crate::config::InterpConfig;
use crate::diag::{Code, Diagnostic, Span};
use crate::dialect::Dialect;
use crate::interp::words::At;
use alloc::boxed::Box;
use alloc::collections::BTreeMap;
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use core::ops::Range;
use store::{Lines, StoredLine, Window};

/// Deepest nesting of subroutine calls (LinuxCNC's limit): a call from the tenth level is an
/// error.
pub const MAX_CALL_DEPTH: usize = 10;

/// Most of the main program kept (text and line records, bytes) so that `M99` in the main
/// program can restart it from its first line; a longer main program cannot be restarted.
pub const RESTART_BYTES: usize = 1 << 20;

/// One source line as the runner hands it over.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineInfo {
    /// 1-based line number in its file.
    pub number: u32,
    /// Byte offset of its first byte in its file.
    pub start: u64,
    /// The file.
    pub file: FileId,
}

/// The line of the program's own file that stands for the lines of a subroutine file: the
/// outermost call from the program's file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Origin {
    /// The call's line number.
    pub line: u32,
    /// The call's place.
    pub span: Span,
}

/// Where the next line comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fetch {
    /// Read the next line of the input and hand it to [`Flow::route_live`].
    Live,
    /// A kept line.
    Kept(Kept),
    /// The running subroutine's body ended without a return: call [`Flow::body_end`].
    BodyEnd,
    /// The executed-blocks limit is reached at this kept line.
    Limit(Kept),
    /// The input is exhausted and nothing is left to run.
    End,
    /// The program was stopped by an error (a limit): nothing more runs.
    Halt,
}

/// A kept line to replay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kept {
    in_window: bool,
    index: u64,
}

/// What [`Flow::route_live`] made of a line read from the input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Route {
    /// The line belongs to a subroutine definition, or is read ahead: it is kept, not run.
    Kept,
    /// A main-program line to run now (through [`Flow::skip_line`] when skipping).
    Run,
}

/// Whether a subroutine is an O-word `sub` or a numbered (Fanuc-style) program.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Style {
    /// `o<n> sub` ... `o<n> endsub`, called with `o<n> call`: `#1`..`#30` and local names are
    /// its own.
    OSub,
    /// `O<n>` ... `M99`, called with `M98 P<n>`: it shares every parameter with its caller.
    Numbered,
    /// A Siemens subprogram (`PROC NAME` in the file, or `NAME.SPF`), called by name and
    /// ended by `M17` or `RET`: R parameters are shared, `DEF` variables are its own.
    Proc,
}

impl Style {
    /// How a subroutine of this style is named in messages.
    fn shown(self, name: &str) -> String {
        match self {
            Style::OSub => format!("o{name}"),
            Style::Numbered => format!("O{name}"),
            Style::Proc => String::from(name),
        }
    }
}

/// A defined subroutine.
#[derive(Debug, Clone)]
struct Sub {
    style: Style,
    /// Its lines in the store, the definition line excluded, the `endsub` or `M99` included.
    body: Range<u32>,
    /// Line of the definition, for messages.
    line: u32,
}

/// A running subroutine.
#[derive(Debug)]
struct Body {
    /// Index of the next line in the store.
    next: u32,
    /// Its lines in the store.
    lines: Range<u32>,
    name: String,
    style: Style,
    /// What the call put aside (`o-sub` only).
    scope: Option<CallScope>,
    /// Further runs of an `M98 ... L<k>` call.
    runs_left: u32,
    /// The modal state saved by M73, restored on return.
    saved_modes: Option<Box<State>>,
    /// Where lines of subroutine files are reported.
    origin: Option<Origin>,
}

/// A call level: the main program (no body) or a running subroutine.
#[derive(Debug, Default)]
struct Frame {
    body: Option<Body>,
    /// Open constructs, innermost last.
    open: Vec<Open>,
    /// The constructs this level has opened, by label.
    labels: BTreeMap<String, LabelUse>,
}

/// The kinds of control constructs: O-word ones and Siemens ones.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Construct {
    If,
    While,
    Do,
    Repeat,
    SiemensIf,
    SiemensWhile,
    SiemensFor,
    SiemensRepeat,
    SiemensLoop,
}

impl Construct {
    fn name(self) -> &'static str {
        match self {
            Construct::If => "if",
            Construct::While => "while",
            Construct::Do => "do",
            Construct::Repeat => "repeat",
            Construct::SiemensIf => "IF",
            Construct::SiemensWhile => "WHILE",
            Construct::SiemensFor => "FOR",
            Construct::SiemensRepeat => "REPEAT",
            Construct::SiemensLoop => "LOOP",
        }
    }

    /// The word that closes it.
    fn closer(self) -> &'static str {
        match self {
            Construct::If => "endif",
            Construct::While => "endwhile",
            Construct::Do => "while",
            Construct::Repeat => "endrepeat",
            Construct::SiemensIf => "ENDIF",
            Construct::SiemensWhile => "ENDWHILE",
            Construct::SiemensFor => "ENDFOR",
            Construct::SiemensRepeat => "UNTIL",
            Construct::SiemensLoop => "ENDLOOP",
        }
    }
}

/// An open construct.
#[derive(Debug, Clone)]
struct Open {
    label: String,
    construct: Construct,
    /// `if`: a branch has been taken. `repeat`: runs left.
    taken: bool,
    left: u64,
    /// Position of the opening line in its frame.
    opened: u64,
    /// The opening line's O word.
    span: Span,
    /// A Siemens `FOR` loop's counter and last value.
    counter: Option<siemens::Counter>,
}

impl Open {
    /// Where the loop starts again: the `while` line (which tests again), or the line after
    /// `do` or `repeat`.
    fn restart(&self) -> u64 {
        match self.construct {
            Construct::While | Construct::SiemensWhile => self.opened,
            _ => self.opened + 1,
        }
    }

    fn is_loop(&self) -> bool {
        !matches!(self.construct, Construct::If | Construct::SiemensIf)
    }
}

/// Where a label was first used in a call level.
#[derive(Debug, Clone, Copy)]
struct LabelUse {
    construct: Construct,
    opened: u64,
    line: u32,
}

/// A subroutine definition being read.
#[derive(Debug)]
struct Def {
    name: String,
    style: Style,
    /// Index of its first body line in the store.
    first: u32,
    line: u32,
    span: Span,
    /// Labels of constructs open inside a numbered program (an `M99` inside them does not end it).
    nest: Vec<String>,
    /// A second definition of a name: its lines are read and dropped.
    drop: bool,
}

/// An `M98` (or a Siemens call) whose program is searched for further on in the file.
#[derive(Debug)]
struct Scan {
    style: Style,
    program: String,
    runs: u32,
    site: Span,
    origin: Option<Origin>,
}

/// A call waiting for its subroutine file.
#[derive(Debug)]
struct Pending {
    style: Style,
    name: String,
    args: Vec<f64>,
    runs: u32,
    site: Span,
    origin: Option<Origin>,
}

/// The control-flow state of one program.
#[derive(Debug)]
pub struct Flow {
    max_replayed: u64,
    max_kept: usize,
    store: Lines,
    subs: BTreeMap<String, Sub>,
    /// Display names of loaded subroutine files; file `n` is `files[n - 1]`.
    files: Vec<String>,
    /// Subroutines looked up on the path in vain (not looked up again).
    missing: alloc::collections::BTreeSet<String>,
    window: Window,
    /// Sequence number of the next main-program line read from the input.
    next_live: u64,
    /// Sequence number of the next main-program line to run.
    main_pc: u64,
    /// The window keeps the main program from its first line (for an M99 restart).
    tape: bool,
    /// The interpreter's modal state and parameters at the last M99 restart of the main
    /// program: a pass that ends the same would repeat without end.
    restarted: Option<Box<fanuc::Pass>>,
    /// Sequence number of the main program's number line (`O1000`), a no-op when rerun.
    main_number: Option<u64>,
    /// A main-program block other than comments has been read.
    started: bool,
    frames: Vec<Frame>,
    skip: Option<skip::Skip>,
    /// A Siemens skip: to the end of a branch or loop, or to a jump's target.
    jump_skip: Option<jumps::JumpSkip>,
    def: Option<Def>,
    scan: Option<Scan>,
    pending: Option<Pending>,
    /// Position of the current line in the top frame.
    here: u64,
    /// The current line came from kept text.
    replaying: bool,
    replayed: u64,
    eof: bool,
    halted: bool,
}

impl Flow {
    /// The flow of a program with the limits of `config`.
    pub fn new(config: &InterpConfig) -> Flow {
        Flow {
            max_replayed: config.max_replayed_blocks,
            // Kept text is addressed with 32-bit offsets.
            max_kept: config.max_kept_bytes.min(u32::MAX as usize / 2),
            store: Lines::default(),
            subs: BTreeMap::new(),
            files: Vec::new(),
            missing: alloc::collections::BTreeSet::new(),
            window: Window::default(),
            next_live: 0,
            main_pc: 0,
            tape: true,
            restarted: None,
            main_number: None,
            started: false,
            frames: alloc::vec![Frame::default()],
            skip: None,
            jump_skip: None,
            def: None,
            scan: None,
            pending: None,
            here: 0,
            replaying: false,
            replayed: 0,
            eof: false,
            halted: false,
        }
    }

    /// Where the next line comes from.
    pub fn fetch(&mut self) -> Fetch {
        if self.halted {
            return Fetch::Halt;
        }
        if self.scan.is_some() || self.def.is_some() {
            self.replaying = false;
            return Fetch::Live;
        }
        let kept = match self.frames.last_mut().and_then(|f| f.body.as_mut()) {
            Some(b) if b.next < b.lines.end => {
                b.next += 1;
                Kept {
                    in_window: false,
                    index: u64::from(b.next - 1),
                }
            }
            Some(_) => return Fetch::BodyEnd,
            None if self.main_pc < self.next_live => {
                self.main_pc += 1;
                Kept {
                    in_window: true,
                    index: self.main_pc - 1,
                }
            }
            // A jump's search that reached the end of the main program ends like a body's.
            None if self.eof && self.jump_skip.is_some() => return Fetch::BodyEnd,
            None if self.eof => return Fetch::End,
            None => {
                self.replaying = false;
                return Fetch::Live;
            }
        };
        self.here = kept.index;
        self.replaying = true;
        self.replayed += 1;
        if self.replayed > self.max_replayed {
            self.halted = true;
            return Fetch::Limit(kept);
        }
        Fetch::Kept(kept)
    }

    /// The most blocks that may run from kept lines.
    pub fn replay_limit(&self) -> u64 {
        self.max_replayed
    }

    /// A kept line and its text.
    pub fn kept(&self, k: Kept) -> Option<(LineInfo, &[u8])> {
        let (line, text) = if k.in_window {
            self.window.get(k.index)?
        } else {
            self.store.get(usize::try_from(k.index).ok()?)?
        };
        Some((info_of(line), text))
    }

    /// The name of a subroutine file as shown in messages.
    pub fn file_name(&self, file: FileId) -> &str {
        self.files
            .get(usize::from(file).wrapping_sub(1))
            .map_or("", String::as_str)
    }

    /// Where the running subroutine's lines from subroutine files are reported.
    pub fn origin(&self) -> Option<Origin> {
        self.frames
            .last()
            .and_then(|f| f.body.as_ref())
            .and_then(|b| b.origin)
    }

    /// True when the current line runs again (it came from kept text, or it is inside an open
    /// loop of the main program): its diagnostics were most likely given before.
    pub fn repeats(&self) -> bool {
        self.replaying || self.frames.len() > 1 || self.frames[0].open.iter().any(Open::is_loop)
    }

    /// True when a line without an O word may go straight to the interpreter after
    /// [`Flow::plain_line`]: no definition, search or skip in progress, no subroutine running,
    /// no construct open.
    pub fn is_plain(&self) -> bool {
        self.def.is_none()
            && self.scan.is_none()
            && self.skip.is_none()
            && self.jump_skip.is_none()
            && self.frames.len() == 1
            && self.frames[0].open.is_empty()
    }

    /// True while lines are skipped to the end of a branch or loop.
    pub fn skipping(&self) -> bool {
        self.skip.is_some() || self.jump_skip.is_some()
    }

    /// The subroutine file a call waits for, if any; answer with [`Flow::provide`].
    pub fn wants_file(&self) -> Option<Wanted<'_>> {
        self.pending.as_ref().map(|p| match p.style {
            Style::Proc => Wanted::Siemens(&p.name),
            _ => Wanted::Ngc(file_stem(&p.name)),
        })
    }

    /// Routes a line read from the input: into a subroutine definition, ahead into the
    /// window while an `M98` searches its program, or to be run.
    #[allow(clippy::too_many_arguments)]
    pub fn route_live(
        &mut self,
        info: &LineInfo,
        text: &[u8],
        block: &Block,
        parsed: bool,
        skip_deleted: bool,
        interp: &mut Interpreter,
        out: &mut Vec<Diagnostic>,
    ) -> Route {
        if self.def.is_some() {
            self.def_line(info, text, block, parsed, skip_deleted, interp, out);
            return Route::Kept;
        }
        if parsed && self.starts_def(block) {
            self.begin_def(info, block, interp, out);
            return Route::Kept;
        }
        let seq = self.next_live;
        self.next_live += 1;
        if !self.started && parsed && !block.is_empty() {
            if self.scan.is_none()
                && block.oword.as_ref().map(|o| o.keyword) == Some(OKeyword::Program)
            {
                self.main_number = Some(seq);
            }
            self.started = true;
        }
        self.main_stream(seq, info, text, out)
    }

    /// A line without an O word read from the source while [`Flow::is_plain`]: counted, and
    /// kept while the main program can still be restarted.
    #[inline]
    pub fn plain_line(
        &mut self,
        info: &LineInfo,
        text: &[u8],
        empty: bool,
        out: &mut Vec<Diagnostic>,
    ) {
        let seq = self.next_live;
        self.next_live += 1;
        self.started |= !empty;
        if !self.tape && self.window.lines.len() == 0 {
            // Nothing is kept: only the numbers move on.
            self.window.base = seq + 1;
            self.main_pc = seq + 1;
            self.here = seq;
            return;
        }
        self.main_stream(seq, info, text, out);
    }

    /// Keeps main-program line `seq` in the window where needed; runs it unless it is read
    /// ahead.
    #[inline]
    fn main_stream(
        &mut self,
        seq: u64,
        info: &LineInfo,
        text: &[u8],
        out: &mut Vec<Diagnostic>,
    ) -> Route {
        if self.needs_window(seq) {
            if self.window.lines.len() == 0 {
                self.window.base = seq;
            }
            self.window
                .lines
                .push(info.number, info.start, info.file, text);
            self.check_window(info, out);
        } else if self.window.lines.len() > 0 {
            self.window.reset(seq + 1);
        } else {
            self.window.base = seq + 1;
        }
        if self.scan.is_some() {
            return Route::Kept;
        }
        self.main_pc = seq + 1;
        self.here = seq;
        Route::Run
    }

    /// True when the main-program line `seq` must be kept.
    fn needs_window(&self, seq: u64) -> bool {
        self.tape
            || self.scan.is_some()
            || self.main_pc < seq
            || self.frames[0].open.iter().any(Open::is_loop)
    }

    /// Enforces the window's limits after a line was added.
    fn check_window(&mut self, info: &LineInfo, out: &mut Vec<Diagnostic>) {
        if self.tape && self.window.lines.bytes() > RESTART_BYTES {
            self.tape = false;
            if self.main_pc == self.next_live && !self.frames[0].open.iter().any(Open::is_loop) {
                self.window.reset(self.next_live);
            }
        }
        if !self.tape {
            self.check_kept(info, out);
        }
    }

    /// Stops the program when kept lines exceed the limit.
    fn check_kept(&mut self, info: &LineInfo, out: &mut Vec<Diagnostic>) {
        let window = if self.tape {
            0
        } else {
            self.window.lines.bytes()
        };
        if window + self.store.bytes() > self.max_kept {
            out.push(Diagnostic::error(
                Code::FlowLimit,
                line_span(info, 0, 1),
                format!(
                    "the program's subroutines and loops need more than {} bytes of kept lines \
                     (the interpreter's limit max_kept_bytes)",
                    self.max_kept
                ),
            ));
            self.halted = true;
        }
    }

    /// Runs an O word (the line is not skipped).
    pub fn oword(
        &mut self,
        block: &Block,
        info: &LineInfo,
        live_text: Option<&[u8]>,
        interp: &mut Interpreter,
        out: &mut Vec<Diagnostic>,
    ) {
        let Some(o) = &block.oword else { return };
        let site = line_span(info, o.offset, o.len);
        let label = match self.label(o, block, interp) {
            Ok(l) => l,
            Err(e) => {
                out.push(e);
                return;
            }
        };
        let r = match o.keyword {
            OKeyword::Program if self.frames.len() == 1 && self.main_number == Some(self.here) => {
                Ok(())
            }
            OKeyword::Program | OKeyword::Sub => Err(Diagnostic::error(
                Code::ControlFlow,
                site,
                format!("o{label} cannot be defined inside a running subroutine"),
            )),
            OKeyword::Call => self.call(label, block, info, site, interp),
            OKeyword::Return | OKeyword::EndSub => {
                self.ret(&label, o.keyword, block, site, interp, out)
            }
            _ => self.control(&label, o.keyword, block, info, site, live_text, interp, out),
        };
        if let Err(e) = r {
            out.push(e);
        }
    }

    /// Resolves an O word's label as written after the `o`: `<name>`, or the number it
    /// evaluates to (`100` for `o100` and `o[99+1]`).
    fn label(&self, o: &OWord, block: &Block, interp: &Interpreter) -> Result<String, Diagnostic> {
        match &o.label {
            OLabel::Name(n) => Ok(format!("<{n}>")),
            OLabel::Number(v) => {
                let ctx = Ctx { block };
                let at = At {
                    offset: o.offset,
                    len: o.len,
                };
                let n = interp
                    .params
                    .eval(block, *v)
                    .map_err(|e| ctx.eval_error(at, e))?;
                let n = whole_number(n).ok_or_else(|| {
                    ctx.err(
                        Code::ControlFlow,
                        at,
                        format!("O-word number must be a non-negative integer, got {n}"),
                    )
                })?;
                Ok(format!("{n}"))
            }
        }
    }

    /// Evaluates the O word's `i`-th argument.
    fn arg(
        &self,
        block: &Block,
        i: usize,
        interp: &Interpreter,
    ) -> Result<Option<f64>, Diagnostic> {
        let Some(&v) = block.oargs.get(i) else {
            return Ok(None);
        };
        let ctx = Ctx { block };
        let at = block.oword.as_ref().map_or(ctx.whole(), |o| At {
            offset: o.offset,
            len: o.len,
        });
        interp
            .params
            .eval(block, v)
            .map(Some)
            .map_err(|e| ctx.eval_error(at, e))
    }

    /// Moves the top frame to position `pos` (a loop start it keeps).
    fn jump(&mut self, pos: u64) {
        match self.frames.last_mut().and_then(|f| f.body.as_mut()) {
            Some(b) => b.next = u32::try_from(pos).unwrap_or(b.lines.end),
            None => self.main_pc = pos.max(self.window.base),
        }
    }

    /// The input is exhausted (end of file, closing `%`): unfinished definitions, searches and
    /// skips are reported; what is left to run still runs.
    pub fn source_ended(&mut self, interp: &mut Interpreter, out: &mut Vec<Diagnostic>) {
        self.eof = true;
        self.end_def(interp, out);
        if let Some(scan) = self.scan.take() {
            let msg = match scan.style {
                Style::Proc => procs::undefined(&scan.program),
                _ => format!(
                    "M98 P{0}: the file has no program O{0} after this call",
                    scan.program
                ),
            };
            out.push(Diagnostic::error(
                procs::undefined_code(&scan),
                scan.site,
                msg,
            ));
        }
        self.skip_ended("the end of the file", out);
    }

    /// The end of the program: constructs the main program left open are reported.
    pub fn finish(&mut self, out: &mut Vec<Diagnostic>) {
        for o in core::mem::take(&mut self.frames[0].open) {
            out.push(unclosed(&o, "the end of the file"));
        }
    }
}

/// The file name (without `.ngc`) of a subroutine label: `square` for `<square>`.
fn file_stem(label: &str) -> &str {
    label
        .strip_prefix('<')
        .and_then(|l| l.strip_suffix('>'))
        .unwrap_or(label)
}

/// The place of a stored line.
fn info_of(l: StoredLine) -> LineInfo {
    LineInfo {
        number: l.number,
        start: l.start,
        file: l.file,
    }
}

/// The span of `len` bytes at `offset` in a line.
fn line_span(info: &LineInfo, offset: u32, len: u32) -> Span {
    let start = info.start + u64::from(offset);
    Span {
        line: info.number,
        col: offset + 1,
        start,
        end: start + u64::from(len.max(1)),
    }
}

/// The error for a construct that is still open at `when`.
fn unclosed(o: &Open, when: &str) -> Diagnostic {
    if o.label.is_empty() {
        return Diagnostic::error(
            Code::ControlFlow,
            o.span,
            format!(
                "{} has no {} before {when}",
                o.construct.name(),
                o.construct.closer()
            ),
        );
    }
    Diagnostic::error(
        Code::ControlFlow,
        o.span,
        format!(
            "o{} {} has no o{} {} before {when}",
            o.label,
            o.construct.name(),
            o.label,
            o.construct.closer()
        ),
    )
}

/// True for a block with `M99` (a literal M word).
fn has_m99(block: &Block) -> bool {
    block.words.iter().any(|w| {
        w.addr == crate::block::Address::Letter(b'M')
            && matches!(w.value, crate::block::Value::Number(v) if v == 99.0)
    })
}
