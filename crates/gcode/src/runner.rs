//! A whole program as a stream: lines from a [`LineSource`] in, commands and diagnostics out.
//!
//! Each line is parsed and either run by the [`Interpreter`] or handed to the control flow
//! ([`Flow`]: O words, M98/M99, subroutine and loop bodies). A program without O words keeps
//! constant memory; one with them keeps what its subroutines and loops need (see
//! [`crate::interp::oword`]).
//!
//! Diagnostics of a line that runs again (in a loop or a subroutine) are given the first time
//! only. Lines of subroutine files are reported at the call in the program's file: their
//! commands carry the call's line, their diagnostics the call's place with the file's
//! `path:line:col` before the message.

use crate::block::Block;
use crate::command::Command;
use crate::config::InterpConfig;
use crate::diag::{Code, Diagnostic, Span};
use crate::dialect::Dialect;
use crate::interp::Interpreter;
use crate::interp::oword::{Fetch, Flow, Kept, LineInfo, MAIN_FILE, Route, Wanted};
use crate::parse::{LineParser, ParseError};
use alloc::collections::{BTreeSet, VecDeque};
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

pub use crate::interp::oword::SubFile;

/// One item of a program's output, in source order.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    /// A move or an event.
    Command(Command),
    /// An error or warning; after an error the program goes on with the next block.
    Diagnostic(Diagnostic),
}

/// One line of input.
#[derive(Debug, Clone, Copy)]
pub struct SourceLine<'a> {
    /// The bytes, without `\n`.
    pub text: &'a [u8],
    /// 1-based line number.
    pub number: u32,
    /// Byte offset of the line's start in the input.
    pub start: u64,
    /// Full length of the line in bytes when it was cut at the source's limit.
    pub too_long: Option<u64>,
}

/// Where a program's lines and subroutine files come from.
pub trait LineSource {
    /// The next line, `Ok(None)` at the end, or why reading failed (the program ends there).
    fn next_line(&mut self) -> Result<Option<SourceLine<'_>>, String>;

    /// The file `name.ngc` for a call of a subroutine the program does not define (`name` is
    /// lower case): `Ok(None)` when there is none, `Err` when it could not be read.
    fn subroutine_file(&mut self, name: &str) -> Result<Option<SubFile>, String>;

    /// The Siemens subprogram file `NAME.SPF` (or `NAME.MPF`, the name in any case) for a call
    /// of a subprogram the program does not define (`NAME` is upper case); none by default.
    fn subprogram_file(&mut self, name: &str) -> Result<Option<SubFile>, String> {
        let _ = name;
        Ok(None)
    }
}

/// Reads, parses and interprets a program block by block.
#[derive(Debug)]
pub struct Runner<S> {
    source: S,
    core: Core,
}

/// Everything but the source (so that a line borrowed from the source can be processed).
#[derive(Debug)]
struct Core {
    parser: LineParser,
    interp: Interpreter,
    flow: Flow,
    block: Block,
    /// A block for parsing subroutine files.
    scratch: Block,
    /// Diagnostics to give before the interpreter's queued commands (parse errors, warnings).
    before: VecDeque<Diagnostic>,
    /// Diagnostics to give after them (the block's execution error).
    after: VecDeque<Diagnostic>,
    diags: Vec<Diagnostic>,
    /// Places of diagnostics given for lines that run again.
    seen: BTreeSet<Seen>,
    skip_deleted: bool,
    closed_by_percent: bool,
    opened_with_percent: Option<bool>,
    last_line: u32,
    done: bool,
    /// The line that ran last, until its diagnostics are given.
    line: Option<LineEnd>,
}

/// A line that ran, waiting for its diagnostics to be given (after a subroutine file it
/// called for was read).
#[derive(Debug)]
struct LineEnd {
    info: LineInfo,
    repeats: bool,
    remap: Option<crate::interp::oword::Origin>,
    error: Option<Diagnostic>,
}

/// A diagnostic's place and code, to give it once for lines that run again.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Seen {
    file: u16,
    line: u32,
    col: u32,
    code: &'static str,
}

impl<S: LineSource> Runner<S> {
    /// A program read from `source`, in `dialect`, on a machine described by `config`.
    pub fn new(source: S, dialect: Dialect, config: InterpConfig) -> Self {
        Runner {
            source,
            core: Core {
                parser: LineParser::new(dialect),
                flow: Flow::new(&config),
                interp: Interpreter::new(dialect, config),
                block: Block::default(),
                scratch: Block::default(),
                before: VecDeque::new(),
                after: VecDeque::new(),
                diags: Vec::new(),
                seen: BTreeSet::new(),
                skip_deleted: false,
                closed_by_percent: false,
                opened_with_percent: None,
                last_line: 0,
                done: false,
                line: None,
            },
        }
    }

    /// Unused words become errors.
    pub fn strict(mut self, strict: bool) -> Self {
        self.core.interp.set_strict(strict);
        self
    }

    /// Turns the interpreter's fast path for plain straight moves on or off (for tests).
    pub fn fast_path(mut self, on: bool) -> Self {
        self.core.interp.set_fast_path(on);
        self
    }

    /// With the block-delete switch on, lines starting with `/` are skipped.
    pub fn block_delete(mut self, on: bool) -> Self {
        self.core.skip_deleted = on;
        self
    }

    /// Starts at `pos` (machine coordinates) instead of the origin.
    pub fn start_at(mut self, pos: crate::command::Axes) -> Self {
        self.core.interp.set_position(pos);
        self
    }

    /// The interpreter (position, parameters).
    pub fn interpreter(&self) -> &Interpreter {
        &self.core.interp
    }

    /// Reads and runs the next line (or finishes the program).
    fn step(&mut self) {
        match self.core.flow.fetch() {
            Fetch::Live => match self.source.next_line() {
                Ok(Some(line)) => self.core.live(line),
                Ok(None) => self.core.source_ended(),
                Err(e) => {
                    let span = Span {
                        line: self.core.last_line + 1,
                        col: 1,
                        start: 0,
                        end: 0,
                    };
                    self.core
                        .before
                        .push_back(Diagnostic::error(Code::BadChar, span, e));
                    self.core.done = true;
                }
            },
            Fetch::Kept(k) => self.core.kept(k),
            Fetch::BodyEnd => {
                let core = &mut self.core;
                core.flow.body_end(&mut core.interp, &mut core.diags);
                core.before.extend(core.diags.drain(..));
            }
            Fetch::Limit(k) => self.core.limit(k),
            Fetch::End => self.core.end_of_input(),
            Fetch::Halt => self.core.done = true,
        }
        if let Some(wanted) = self.core.flow.wants_file() {
            let found = match wanted {
                Wanted::Ngc(name) => self.source.subroutine_file(name),
                Wanted::Siemens(name) => self.source.subprogram_file(name),
            };
            let core = &mut self.core;
            core.flow.provide(
                found,
                &core.parser,
                &mut core.scratch,
                &mut core.interp,
                &mut core.diags,
            );
            core.end_line();
        }
    }
}

impl Core {
    /// A line read from the source.
    fn live(&mut self, line: SourceLine<'_>) {
        self.last_line = line.number;
        if let Some(total) = line.too_long {
            let span = Span {
                line: line.number,
                col: 1,
                start: line.start,
                end: line.start + line.text.len() as u64,
            };
            self.before.push_back(Diagnostic::error(
                Code::LineTooLong,
                span,
                format!(
                    "line is {total} bytes long; the limit is {} bytes",
                    line.text.len()
                ),
            ));
            return;
        }
        let parsed = self.parse(line.text, line.number, line.start);
        if parsed.is_ok() && self.block.percent {
            match self.opened_with_percent {
                None => self.opened_with_percent = Some(true),
                Some(true) => {
                    self.closed_by_percent = true;
                    self.source_ended();
                }
                Some(false) => {}
            }
            return;
        }
        if parsed.is_ok() && self.opened_with_percent.is_none() && !self.block.is_empty() {
            self.opened_with_percent = Some(false);
        }
        let info = LineInfo {
            number: line.number,
            start: line.start,
            file: MAIN_FILE,
        };
        if parsed.is_ok()
            && self.block.oword.is_none()
            && self.block.statement.is_none()
            && self.flow.is_plain()
        {
            self.flow
                .plain_line(&info, line.text, self.block.is_empty(), &mut self.diags);
            self.run_plain(&info);
            return;
        }
        let route = self.flow.route_live(
            &info,
            line.text,
            &self.block,
            parsed.is_ok(),
            self.skip_deleted,
            &mut self.interp,
            &mut self.diags,
        );
        self.before.extend(self.diags.drain(..));
        if route == Route::Run {
            self.run(&info, parsed, Some(line.text));
        }
    }

    /// Runs a block of the main program outside any O-word construct (the common case: the
    /// same as [`Core::run`] without skips, O words and repeated lines).
    fn run_plain(&mut self, info: &LineInfo) {
        if self.skip_deleted && self.block.delete_level.is_some() {
            return;
        }
        let r = self.interp.execute(&self.block, &mut self.diags);
        if let Some(req) = self.interp.take_flow() {
            self.flow
                .request(req, info, &mut self.interp, &mut self.diags);
        }
        if !self.diags.is_empty() {
            self.before.extend(self.diags.drain(..));
        }
        if let Err(d) = r {
            self.after.push_back(d);
        }
        if self.interp.ended() {
            self.done = true;
        }
    }

    /// A kept line (loop or subroutine body).
    fn kept(&mut self, k: Kept) {
        let Some((info, text)) = self.flow.kept(k) else {
            return;
        };
        let parsed = self.parser.parse(text, &mut self.block);
        self.block.line = info.number;
        self.block.line_start = info.start;
        self.block.text_len = text.len() as u32;
        self.run(&info, parsed, None);
    }

    /// Parses a line into the block.
    fn parse(&mut self, text: &[u8], number: u32, start: u64) -> Result<(), ParseError> {
        let r = self.parser.parse(text, &mut self.block);
        self.block.line = number;
        self.block.line_start = start;
        self.block.text_len = text.len() as u32;
        r
    }

    /// Runs a parsed line: skipped, an O word, or a block for the interpreter.
    fn run(&mut self, info: &LineInfo, parsed: Result<(), ParseError>, live_text: Option<&[u8]>) {
        let repeats = self.flow.repeats();
        let remap = if info.file == MAIN_FILE {
            None
        } else {
            self.flow.origin()
        };
        let mut error = None;
        // A skip passes over the line, or ends at it and lets it run.
        let passed = self.flow.skipping()
            && !self.flow.skip_line(
                &self.block,
                parsed.is_ok(),
                info,
                live_text,
                self.skip_deleted,
                &mut self.interp,
                &mut self.diags,
            );
        if passed {
        } else if let Err(e) = parsed {
            let at = info.start + e.offset as u64;
            let span = Span {
                line: info.number,
                col: e.offset as u32 + 1,
                start: at,
                end: at + 1,
            };
            self.diags.push(Diagnostic::error(e.code, span, e.message));
        } else if self.skip_deleted && self.block.delete_level.is_some() {
        } else if self.block.statement.is_some() {
            self.flow.statement(
                &self.block,
                info,
                live_text,
                &mut self.interp,
                &mut self.diags,
            );
        } else if self.block.oword.is_some() {
            self.flow.oword(
                &self.block,
                info,
                live_text,
                &mut self.interp,
                &mut self.diags,
            );
        } else {
            error = self.interp.execute(&self.block, &mut self.diags).err();
            if let Some(req) = self.interp.take_flow() {
                self.flow
                    .request(req, info, &mut self.interp, &mut self.diags);
            }
            if self.interp.ended() {
                self.done = true;
            }
        }
        if self.diags.is_empty()
            && error.is_none()
            && remap.is_none()
            && self.flow.wants_file().is_none()
        {
            return;
        }
        self.line = Some(LineEnd {
            info: *info,
            repeats,
            remap,
            error,
        });
        if self.flow.wants_file().is_none() {
            self.end_line();
        }
    }

    /// Gives the diagnostics of the line that ran (once for a line that runs again), and
    /// reports the lines of a subroutine file at their call.
    fn end_line(&mut self) {
        let Some(LineEnd {
            info,
            repeats,
            remap,
            error,
        }) = self.line.take()
        else {
            return;
        };
        if self.diags.is_empty() && error.is_none() && remap.is_none() {
            return;
        }
        let mut fresh = |d: &Diagnostic| {
            !repeats
                || self.seen.insert(Seen {
                    file: info.file,
                    line: d.span.line,
                    col: d.span.col,
                    code: d.code.as_str(),
                })
        };
        let mut given: Vec<Diagnostic> = self.diags.drain(..).filter(|d| fresh(d)).collect();
        let mut error = error.filter(|d| fresh(d));
        if let Some(origin) = remap {
            let file = self.flow.file_name(info.file);
            for d in given.iter_mut().chain(error.as_mut()) {
                d.message = format!("{file}:{}:{}: {}", d.span.line, d.span.col, d.message);
                d.span = origin.span;
            }
            self.interp.relabel_cycle(origin.line, origin.span);
            for c in self.interp.commands().iter_mut() {
                match c {
                    Command::Move(m) => m.line = origin.line,
                    Command::Event { line, span, .. } => {
                        *line = origin.line;
                        *span = origin.span;
                    }
                }
            }
            self.interp.relabel_waiting(origin.line, origin.span);
        }
        self.before.extend(given);
        self.after.extend(error);
    }

    /// The executed-blocks limit is reached at a kept line.
    fn limit(&mut self, k: Kept) {
        let span = self
            .flow
            .kept(k)
            .map_or(Span::default(), |(info, text)| Span {
                line: info.number,
                col: 1,
                start: info.start,
                end: info.start + text.len().max(1) as u64,
            });
        self.after.push_back(Diagnostic::error(
            Code::FlowLimit,
            span,
            format!(
                "more than {} blocks ran from loop and subroutine bodies (the limit \
                 max_replayed_blocks, [gcode] in the machine file): the program looks like it \
                 never ends",
                self.flow.replay_limit()
            ),
        ));
        self.done = true;
    }

    /// The source is exhausted: the control flow reports what it left unfinished and runs
    /// what is left.
    fn source_ended(&mut self) {
        self.flow.source_ended(&mut self.interp, &mut self.diags);
        self.before.extend(self.diags.drain(..));
    }

    /// The end of the program.
    fn end_of_input(&mut self) {
        self.done = true;
        self.flow.finish(&mut self.diags);
        self.before.extend(self.diags.drain(..));
        if let Err(d) = self.interp.finish(self.last_line) {
            self.after.push_back(d);
        }
        if !self.interp.ended() && !self.closed_by_percent {
            let span = Span {
                line: self.last_line.max(1),
                col: 1,
                start: 0,
                end: 0,
            };
            let msg = if self.opened_with_percent == Some(true) {
                "File ended with no percent sign"
            } else {
                "File ended with no percent sign or program end (M2/M30)"
            };
            self.after
                .push_back(Diagnostic::warning(Code::ProgramEnd, span, msg));
        }
    }
}

impl<S: LineSource> Iterator for Runner<S> {
    type Item = Output;

    fn next(&mut self) -> Option<Output> {
        loop {
            // Per block: its warnings, its commands, then its error, as in the source.
            if let Some(d) = self.core.before.pop_front() {
                return Some(Output::Diagnostic(d));
            }
            if let Some(c) = self.core.interp.pop_command() {
                return Some(Output::Command(c));
            }
            if let Some(d) = self.core.after.pop_front() {
                return Some(Output::Diagnostic(d));
            }
            if self.core.done {
                return None;
            }
            self.step();
        }
    }
}
