//! Siemens items of a line: letter words (`X10`, `X=R1+5`, `X=AC(10)`), `NAME=value`
//! addresses, R parameter and variable settings (`R1=10`, `DEPTH=R1*2`), keywords,
//! procedure calls (`CYCLE81(...)`) and, alone on a line, control-flow statements and
//! subprogram calls (see [`super::statement`]).

use super::sexpr::{self, keyword_at, r_number};
use super::{Cursor, LineParser, ParseError, describe, is_word_letter};
use crate::block::{
    Address, Arg, Assign, Block, Call, Coord, Keyword, NamedAddress, ParamRef, Procedure, Value,
    Word,
};
use crate::diag::Code;
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use nom::bytes::complete::take_till;

/// Siemens words that are built-in instructions contour does not carry out: alone on a line
/// they are reported as unsupported, not looked up as subprograms.
const BUILTINS: &[&str] = &[
    "TRAORI", "TRAFOOF", "TRANSMIT", "TRACYL", "TRAANG", "ORIWKS", "ORIMKS", "ORIAXES", "ORIVECT",
    "ORIEULER", "ORIRPY", "ORICONO", "ORIPLANE", "STOPRE", "WAITM", "WAITS", "UPATH", "SPATH",
    "CFC", "CFTCP", "CFIN", "CDON", "CDOF", "CDOF2", "CUT2D", "CUT2DF", "CUT3DC", "CUT3DF",
    "ASPLINE", "CSPLINE", "POLY", "FNORM", "FLIN", "FCUB", "PTP", "CP", "TOFFON", "TOFFOF",
    "TRANS", "ATRANS", "ROT", "AROT", "SCALE", "ASCALE", "MIRROR", "AMIRROR", "SUPA", "DIAMON",
    "DIAMOF", "SPOS", "SETMS", "ENDPROC", "SAVE", "TCARR", "TCOABS", "TCOFR", "CALL", "PCALL",
    "EXTCALL", "ORISON", "ORISOF", "FGROUP", "GOTOS",
];

/// The place of a line's block number and label, read without parsing the rest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LineHead<'a> {
    /// `N123` (or `:123`).
    pub number: Option<u32>,
    /// `NAME:` (as written).
    pub label: Option<&'a [u8]>,
}

/// The block number and label of a Siemens line.
pub fn line_head(line: &[u8]) -> LineHead<'_> {
    let mut c = Cursor {
        s: line,
        pos: 0,
        blanks: false,
    };
    c.skip_blanks();
    if c.peek() == Some(b'/') {
        c.pos += 1;
        if c.peek().is_some_and(|b| b.is_ascii_digit()) {
            c.pos += 1;
        }
        c.skip_blanks();
    }
    let mut head = LineHead::default();
    if matches!(c.peek(), Some(b'N' | b'n' | b':')) {
        let digits = c.rest()[1..]
            .iter()
            .take_while(|b| b.is_ascii_digit())
            .count();
        if digits > 0 {
            head.number = core::str::from_utf8(&c.rest()[1..=digits])
                .ok()
                .and_then(|d| d.parse().ok());
            c.pos += 1 + digits;
            c.skip_blanks();
        }
    }
    let start = c.pos;
    if sexpr::name(&mut c).is_some() && c.peek() == Some(b':') {
        head.label = Some(&line[start..c.pos]);
    }
    head
}

/// `NAME:` at the cursor: the line's label.
pub(super) fn label(c: &mut Cursor<'_>, block: &mut Block) {
    let start = c.pos;
    match sexpr::name(c) {
        Some(n) if c.peek() == Some(b':') => {
            c.pos += 1;
            block.label = Some(n);
        }
        _ => c.pos = start,
    }
}

/// True when nothing but a block number and a label came before on the line.
pub(super) fn first_item(block: &Block) -> bool {
    block.words.is_empty()
        && block.keywords.is_empty()
        && block.calls.is_empty()
        && block.assigns.is_empty()
        && block.statement.is_none()
}

impl LineParser {
    /// A Siemens item: letter word, `NAME=value`, keyword, procedure call or statement.
    pub(super) fn siemens_item(
        &self,
        c: &mut Cursor<'_>,
        block: &mut Block,
    ) -> Result<(), ParseError> {
        let start = c.pos;
        let letter = c.peek().unwrap_or(0).to_ascii_uppercase();
        let next = c.s.get(c.pos + 1).copied();
        let single = !next.is_some_and(|b| b.is_ascii_alphabetic() || b == b'_');
        if single && is_word_letter(self.dialect, letter) {
            c.pos += 1;
            return self.letter_word(c, block, letter, start);
        }
        let name = sexpr::name(c).unwrap_or_default();
        c.skip_blanks();
        if let Some(r) = r_number(&name, start)? {
            return self.setting(c, block, ParamRef::R(r), start, &name);
        }
        if name.len() > 1 && name.starts_with('L') && name[1..].bytes().all(|b| b.is_ascii_digit())
        {
            return self.statement(c, block, &name, start);
        }
        if name.len() == 1 {
            let what = if letter == b'R' {
                "an R parameter needs its number (R0..R99)"
            } else {
                "unknown address"
            };
            return Err(ParseError::new(
                Code::UnknownWord,
                start,
                format!("{what} '{}'", letter as char),
            ));
        }
        if super::statement::is_flow_keyword(&name) {
            return self.statement(c, block, &name, start);
        }
        match c.peek() {
            Some(b'=') => match NamedAddress::from_upper(name.as_bytes()) {
                Some(addr) => {
                    c.pos += 1;
                    c.skip_blanks();
                    let value = sexpr::expression(c, block)?;
                    block.words.push(Word {
                        addr: Address::Named(addr),
                        value,
                        coord: Coord::Modal,
                        offset: start as u32,
                        len: (c.pos - start) as u32,
                    });
                    Ok(())
                }
                None => {
                    let var = ParamRef::Named(name.to_ascii_lowercase());
                    self.setting(c, block, var, start, &name)
                }
            },
            Some(b'(') => self.procedure(c, block, &name, start),
            _ => match Keyword::from_upper(name.as_bytes()) {
                Some(kw) => {
                    block.keywords.push((kw, start as u32));
                    Ok(())
                }
                None if BUILTINS.contains(&name.as_str()) => Err(ParseError::new(
                    Code::Unsupported,
                    start,
                    format!("Siemens keyword '{name}' is not supported"),
                )),
                None => self.statement(c, block, &name, start),
            },
        }
    }

    /// A letter word after its letter: `X10`, or `X=expression`, `X=AC(...)`, `X=IC(...)`.
    fn letter_word(
        &self,
        c: &mut Cursor<'_>,
        block: &mut Block,
        letter: u8,
        start: usize,
    ) -> Result<(), ParseError> {
        c.skip_blanks();
        let mut coord = Coord::Modal;
        let value = if c.peek() == Some(b'=') {
            c.pos += 1;
            c.skip_blanks();
            let rest = c.rest();
            let mode = [(b"AC", Coord::Absolute), (b"IC", Coord::Incremental)]
                .into_iter()
                .find(|(kw, _)| keyword_at(rest, *kw) && rest.get(2) == Some(&b'('));
            match mode {
                Some((_, mode)) if b"XYZABC".contains(&letter) => {
                    coord = mode;
                    c.pos += 2;
                    let open = c.pos;
                    c.pos += 1;
                    let v = sexpr::expression(c, block)?;
                    sexpr::close(c, open)?;
                    v
                }
                Some(_) => {
                    return Err(ParseError::new(
                        Code::Unsupported,
                        c.pos,
                        format!(
                            "AC() and IC() are supported on axis words X Y Z A B C, not on {}",
                            letter as char
                        ),
                    ));
                }
                None => sexpr::expression(c, block)?,
            }
        } else if c.peek().is_some_and(|b| b.is_ascii_alphabetic()) {
            return Err(ParseError::new(
                Code::ExprSyntax,
                c.pos,
                format!(
                    "a value that is not a number needs '=': {}=...",
                    letter as char
                ),
            ));
        } else {
            Value::Number(c.number()?)
        };
        block.words.push(Word {
            addr: Address::Letter(letter),
            value,
            coord,
            offset: start as u32,
            len: (c.pos - start) as u32,
        });
        Ok(())
    }

    /// `R1=value` or `NAME=value` (a `DEF` variable).
    fn setting(
        &self,
        c: &mut Cursor<'_>,
        block: &mut Block,
        target: ParamRef,
        start: usize,
        name: &str,
    ) -> Result<(), ParseError> {
        if c.peek() != Some(b'=') {
            return Err(ParseError::new(
                Code::ExprSyntax,
                c.pos,
                format!("expected '=' after {name}, found {}", describe(c.peek())),
            ));
        }
        c.pos += 1;
        c.skip_blanks();
        let value = sexpr::expression(c, block)?;
        block.assigns.push(Assign {
            target,
            value,
            offset: start as u32,
        });
        Ok(())
    }

    /// `NAME(args)`: the procedures contour understands.
    fn procedure(
        &self,
        c: &mut Cursor<'_>,
        block: &mut Block,
        name: &str,
        start: usize,
    ) -> Result<(), ParseError> {
        let procedure = match name {
            "CYCLE832" => Procedure::Cycle832,
            "MSG" => Procedure::Msg,
            "CYCLE81" => Procedure::Cycle81,
            "CYCLE82" => Procedure::Cycle82,
            "CYCLE83" => Procedure::Cycle83,
            _ => {
                return Err(ParseError::new(
                    Code::Unsupported,
                    start,
                    format!(
                        "procedure '{name}' is not supported (subprogram calls with \
                         arguments are not either)"
                    ),
                ));
            }
        };
        let args = self.call_args(c)?;
        block.calls.push(Call {
            procedure,
            args,
            offset: start as u32,
        });
        Ok(())
    }

    /// `( arg, arg, ... )` with numbers, strings and symbols.
    fn call_args(&self, c: &mut Cursor<'_>) -> Result<Vec<Arg>, ParseError> {
        let open = c.pos;
        c.pos += 1;
        let mut args = Vec::new();
        loop {
            c.skip_blanks();
            let arg = match c.peek() {
                Some(b'"') => {
                    c.pos += 1;
                    let text = c.run(take_till(|b| b == b'"')).unwrap_or_default();
                    if c.peek() != Some(b'"') {
                        return Err(ParseError::new(
                            Code::UnterminatedComment,
                            open,
                            "unterminated string",
                        ));
                    }
                    c.pos += 1;
                    Arg::Str(String::from_utf8_lossy(text).into_owned())
                }
                Some(b',' | b')') => Arg::Empty,
                Some(b) if b.is_ascii_alphabetic() || b == b'_' => {
                    let s = c
                        .run(nom::bytes::complete::take_while1(|b: u8| {
                            b.is_ascii_alphanumeric() || b == b'_' || b == b'+'
                        }))
                        .unwrap_or_default();
                    Arg::Symbol(String::from_utf8_lossy(s).to_ascii_uppercase())
                }
                _ => Arg::Number(c.number()?),
            };
            c.skip_blanks();
            match c.peek() {
                Some(b',') => {
                    c.pos += 1;
                    args.push(arg);
                }
                Some(b')') => {
                    c.pos += 1;
                    if !(arg == Arg::Empty && args.is_empty()) {
                        args.push(arg);
                    }
                    return Ok(args);
                }
                other => {
                    return Err(ParseError::new(
                        Code::ExprSyntax,
                        c.pos,
                        format!("expected ',' or ')' in call, found {}", describe(other)),
                    ));
                }
            }
        }
    }
}
