//! A whole program as a stream: bytes in, commands and diagnostics out, in constant memory.

use crate::block::{Block, OWordKind};
use crate::command::Command;
use crate::config::InterpConfig;
use crate::diag::{Code, Diagnostic, Span};
use crate::dialect::{self, Dialect};
use crate::interp::Interpreter;
use crate::parse::LineParser;
use crate::reader::LineReader;
use std::collections::VecDeque;
use std::format;
use std::io::{self, BufRead};
use std::vec::Vec;

/// Bytes looked at to detect the dialect.
pub const DETECT_BYTES: usize = 64 * 1024;

/// One item of a program's output, in source order.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    /// A move or an event.
    Command(Command),
    /// An error or warning; after an error the program goes on with the next block.
    Diagnostic(Diagnostic),
}

/// Reads, parses and interprets a program block by block.
#[derive(Debug)]
pub struct Program<R> {
    reader: LineReader<R>,
    parser: LineParser,
    interp: Interpreter,
    block: Block,
    /// Diagnostics to give before the interpreter's queued commands (parse errors, warnings).
    before: VecDeque<Diagnostic>,
    /// Diagnostics to give after them (the block's execution error).
    after: VecDeque<Diagnostic>,
    diags: Vec<Diagnostic>,
    skip_deleted: bool,
    in_subroutine: bool,
    closed_by_percent: bool,
    opened_with_percent: Option<bool>,
    last_line: u32,
    done: bool,
}

/// Detects the dialect from the start of `input` without consuming it.
///
/// Looks at what the reader has buffered (use a `BufReader` of at least
/// [`DETECT_BYTES`] capacity to see that much).
pub fn detect<R: BufRead>(input: &mut R) -> io::Result<Dialect> {
    let head = input.fill_buf()?;
    Ok(dialect::detect(&head[..head.len().min(DETECT_BYTES)]))
}

impl<R: BufRead> Program<R> {
    /// A program in `dialect` on a machine described by `config`.
    pub fn new(input: R, dialect: Dialect, config: InterpConfig) -> Self {
        Program {
            reader: LineReader::new(input),
            parser: LineParser::new(dialect),
            interp: Interpreter::new(dialect, config),
            block: Block::default(),
            before: VecDeque::new(),
            after: VecDeque::new(),
            diags: Vec::new(),
            skip_deleted: false,
            in_subroutine: false,
            closed_by_percent: false,
            opened_with_percent: None,
            last_line: 0,
            done: false,
        }
    }

    /// Unused words become errors.
    pub fn strict(mut self, strict: bool) -> Self {
        self.interp.set_strict(strict);
        self
    }

    /// Turns the interpreter's fast path for plain straight moves on or off (for tests).
    pub fn fast_path(mut self, on: bool) -> Self {
        self.interp.set_fast_path(on);
        self
    }

    /// With the block-delete switch on, lines starting with `/` are skipped.
    pub fn block_delete(mut self, on: bool) -> Self {
        self.skip_deleted = on;
        self
    }

    /// Starts at `pos` (machine coordinates) instead of the origin: where the machine stands
    /// when the program begins (the daemon runs programs one after another).
    pub fn start_at(mut self, pos: crate::command::Axes) -> Self {
        self.interp.set_position(pos);
        self
    }

    /// The interpreter (position, parameters).
    pub fn interpreter(&self) -> &Interpreter {
        &self.interp
    }

    fn read_block(&mut self) {
        let line = match self.reader.next_line() {
            Ok(Some(line)) => line,
            Ok(None) => {
                self.end_of_input();
                return;
            }
            Err(e) => {
                let span = Span {
                    line: self.last_line + 1,
                    col: 1,
                    start: 0,
                    end: 0,
                };
                self.before.push_back(Diagnostic::error(
                    Code::BadChar,
                    span,
                    format!("read error: {e}"),
                ));
                self.done = true;
                return;
            }
        };
        self.last_line = line.number;
        let span = Span {
            line: line.number,
            col: 1,
            start: line.start,
            end: line.start + line.text.len() as u64,
        };
        if let Some(total) = line.too_long {
            self.before.push_back(Diagnostic::error(
                Code::LineTooLong,
                span,
                format!(
                    "line is {total} bytes long; the limit is {} bytes",
                    crate::reader::MAX_LINE
                ),
            ));
            return;
        }
        let (number, start, text) = (line.number, line.start, line.text);
        if let Err(e) = self.parser.parse(text, &mut self.block) {
            let at = start + e.offset as u64;
            let span = Span {
                line: number,
                col: e.offset as u32 + 1,
                start: at,
                end: at + 1,
            };
            self.before
                .push_back(Diagnostic::error(e.code, span, e.message));
            return;
        }
        self.block.line = number;
        self.block.line_start = start;
        self.block.text_len = text.len() as u32;
        if self.block.percent {
            match self.opened_with_percent {
                None => self.opened_with_percent = Some(true),
                Some(true) => {
                    self.closed_by_percent = true;
                    self.end_of_input();
                }
                Some(false) => {}
            }
            return;
        }
        if self.opened_with_percent.is_none() && !self.block.is_empty() {
            self.opened_with_percent = Some(false);
        }
        if self.skip_deleted && self.block.delete_level.is_some() {
            return;
        }
        if self.in_subroutine {
            self.in_subroutine = self.block.oword.map(|o| o.kind) != Some(OWordKind::EndSub);
            return;
        }
        if let Some(o) = self.block.oword {
            let at = start + u64::from(o.offset);
            let span = Span {
                line: number,
                col: o.offset + 1,
                start: at,
                end: at + 1,
            };
            let msg = if o.kind == OWordKind::Sub {
                self.in_subroutine = true;
                "O-word subroutines are not supported (the definition is skipped to its endsub)"
            } else {
                "O-word control flow (calls, loops, conditionals) is not supported"
            };
            self.before
                .push_back(Diagnostic::error(Code::Unsupported, span, msg));
            return;
        }
        let r = self.interp.execute(&self.block, &mut self.diags);
        self.before.extend(self.diags.drain(..));
        if let Err(d) = r {
            self.after.push_back(d);
        }
        if self.interp.ended() {
            self.done = true;
        }
    }

    fn end_of_input(&mut self) {
        self.done = true;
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

impl<R: BufRead> Iterator for Program<R> {
    type Item = Output;

    fn next(&mut self) -> Option<Output> {
        loop {
            // Per block: its warnings, its commands, then its error, as in the source.
            if let Some(d) = self.before.pop_front() {
                return Some(Output::Diagnostic(d));
            }
            if let Some(c) = self.interp.pop_command() {
                return Some(Output::Command(c));
            }
            if let Some(d) = self.after.pop_front() {
                return Some(Output::Diagnostic(d));
            }
            if self.done {
                return None;
            }
            self.read_block();
        }
    }
}
