//! The line parser: bytes of one line to a [`Block`], per dialect.
//!
//! Built from small nom parsers over `&[u8]` (identifiers, line numbers, comments, names) and
//! a strict number scanner. The parser reads a line and fills a reused [`Block`]; it never
//! panics and reports the first syntax error of the line with its byte offset.

mod expr;
mod oword;
mod sexpr;
mod siemens;
mod statement;

pub use oword::MAX_CALL_ARGS;
pub use siemens::{LineHead, line_head};

use crate::block::{Address, Assign, Block, Coord, OKeyword, OLabel, OWord, ParamRef, Value, Word};
use crate::diag::Code;
use crate::dialect::Dialect;
use crate::number::{NumberError, scan_number};
use alloc::format;
use alloc::string::{String, ToString};
use nom::IResult;
use nom::bytes::complete::{take_till, take_while1};
use nom::character::complete::digit1;

/// A syntax error: what and where in the line.
#[derive(Debug, Clone, PartialEq)]
pub struct ParseError {
    /// Diagnostic code.
    pub code: Code,
    /// 0-based byte offset in the line.
    pub offset: usize,
    /// Message.
    pub message: String,
}

impl ParseError {
    fn new(code: Code, offset: usize, message: impl Into<String>) -> Self {
        ParseError {
            code,
            offset,
            message: message.into(),
        }
    }
}

/// Maximum nesting depth of `[ ]` expressions.
pub const MAX_EXPR_DEPTH: usize = 64;

/// Parses lines of one dialect.
#[derive(Debug, Clone, Copy)]
pub struct LineParser {
    dialect: Dialect,
    blanks: bool,
}

/// Cursor over one line.
pub(crate) struct Cursor<'a> {
    pub(crate) s: &'a [u8],
    pub(crate) pos: usize,
    pub(crate) blanks: bool,
}

impl<'a> Cursor<'a> {
    pub(crate) fn peek(&self) -> Option<u8> {
        self.s.get(self.pos).copied()
    }

    pub(crate) fn rest(&self) -> &'a [u8] {
        &self.s[self.pos.min(self.s.len())..]
    }

    /// Skips spaces, tabs and carriage returns.
    pub(crate) fn skip_blanks(&mut self) {
        while let Some(b' ' | b'\t' | b'\r') = self.peek() {
            self.pos += 1;
        }
    }

    /// Skips blanks only where the dialect allows them inside words (RS274).
    pub(crate) fn skip_inner_blanks(&mut self) {
        if self.blanks {
            self.skip_blanks();
        }
    }

    /// Runs a nom parser at the cursor and advances past what it consumed.
    pub(crate) fn run<T>(
        &mut self,
        mut p: impl FnMut(&'a [u8]) -> IResult<&'a [u8], T>,
    ) -> Option<T> {
        let rest = self.rest();
        match p(rest) {
            Ok((after, v)) => {
                self.pos += rest.len() - after.len();
                Some(v)
            }
            Err(_) => None,
        }
    }

    pub(crate) fn number(&mut self) -> Result<f64, ParseError> {
        let start = self.pos;
        match scan_number(self.rest(), self.blanks) {
            Ok(n) => {
                self.pos += n.len;
                Ok(n.value)
            }
            Err(NumberError::NoDigits) => Err(ParseError::new(
                Code::BadNumber,
                start,
                format!("expected a number, found {}", describe(self.peek())),
            )),
            Err(NumberError::OutOfRange) => Err(ParseError::new(
                Code::NumberRange,
                start,
                "number out of range (too many digits before the decimal point)",
            )),
        }
    }
}

/// Describes a byte for messages.
pub(crate) fn describe(b: Option<u8>) -> String {
    match b {
        None => "end of line".to_string(),
        Some(c) if c.is_ascii_graphic() => format!("'{}'", c as char),
        Some(0) => "a NUL byte".to_string(),
        Some(c) => format!("byte 0x{c:02X}"),
    }
}

fn alpha(i: &[u8]) -> IResult<&[u8], &[u8]> {
    take_while1(|b: u8| b.is_ascii_alphabetic() || b == b'_')(i)
}

impl LineParser {
    /// A parser for `dialect`.
    pub fn new(dialect: Dialect) -> Self {
        LineParser {
            dialect,
            blanks: dialect.blanks_in_numbers(),
        }
    }

    /// The dialect this parser reads.
    pub fn dialect(&self) -> Dialect {
        self.dialect
    }

    /// Parses one line (without its line terminator) into `block` (cleared first).
    pub fn parse(&self, line: &[u8], block: &mut Block) -> Result<(), ParseError> {
        block.clear();
        let mut c = Cursor {
            s: line,
            pos: 0,
            blanks: self.blanks,
        };
        c.skip_blanks();
        if c.peek() == Some(b'%') {
            block.percent = true;
            return Ok(());
        }
        if c.peek() == Some(b'/') {
            c.pos += 1;
            let level = match c.peek() {
                Some(d @ b'0'..=b'9') if self.dialect != Dialect::LinuxCnc => {
                    c.pos += 1;
                    d - b'0'
                }
                _ => 1,
            };
            block.delete_level = Some(level);
            c.skip_blanks();
        }
        self.line_number(&mut c, block)?;
        if self.dialect == Dialect::Siemens {
            c.skip_blanks();
            siemens::label(&mut c, block);
        }
        loop {
            c.skip_blanks();
            let Some(b) = c.peek() else { break };
            match b {
                b'(' if self.dialect != Dialect::Siemens => self.paren_comment(&mut c, block)?,
                b';' => {
                    let text = &c.rest()[1..];
                    block.comment = Some(String::from_utf8_lossy(text).trim().to_string());
                    break;
                }
                b'#' if self.dialect != Dialect::Siemens => self.assignment(&mut c, block)?,
                b'@' | b'^' if self.dialect == Dialect::LinuxCnc => self.word(&mut c, block)?,
                b if b.is_ascii_alphabetic() => {
                    if self.dialect == Dialect::Siemens {
                        self.siemens_item(&mut c, block)?;
                    } else {
                        self.word(&mut c, block)?;
                    }
                }
                _ => {
                    return Err(ParseError::new(
                        Code::BadChar,
                        c.pos,
                        format!("unexpected {}", describe(Some(b))),
                    ));
                }
            }
        }
        Ok(())
    }

    /// `N123` (LinuxCNC also `N123.4`), Fanuc `O1234` program numbers, Siemens `:123`.
    fn line_number(&self, c: &mut Cursor<'_>, block: &mut Block) -> Result<(), ParseError> {
        let start = c.pos;
        match c.peek().map(|b| b.to_ascii_uppercase()) {
            Some(b'N') => {
                c.pos += 1;
                c.skip_inner_blanks();
                let Some(digits) = c.run(digit1) else {
                    return Err(ParseError::new(
                        Code::BadNumber,
                        c.pos,
                        "expected digits after N",
                    ));
                };
                let n = parse_u32(digits).ok_or_else(|| {
                    ParseError::new(Code::NumberRange, start, "line number too large")
                })?;
                if c.peek() == Some(b'.') {
                    c.pos += 1;
                    c.run(digit1);
                }
                block.number = Some(n);
            }
            Some(b':') if self.dialect == Dialect::Siemens => {
                c.pos += 1;
                let digits = c.run(digit1).unwrap_or_default();
                block.number = parse_u32(digits);
            }
            Some(b'O') if self.dialect == Dialect::Fanuc => {
                c.pos += 1;
                if let Some(digits) = c.run(digit1) {
                    // A program number: the rest of the line is the program's name or comment.
                    let n = parse_u32(digits).ok_or_else(|| {
                        ParseError::new(Code::NumberRange, start, "program number too large")
                    })?;
                    block.oword = Some(OWord {
                        label: OLabel::Number(Value::Number(f64::from(n))),
                        keyword: OKeyword::Program,
                        offset: start as u32,
                        len: (c.pos - start) as u32,
                    });
                    c.pos = c.s.len();
                    return Ok(());
                }
                return Err(ParseError::new(
                    Code::Unsupported,
                    start,
                    "Fanuc macro control flow (O words other than program numbers) is not supported",
                ));
            }
            _ => {}
        }
        Ok(())
    }

    fn paren_comment(&self, c: &mut Cursor<'_>, block: &mut Block) -> Result<(), ParseError> {
        let start = c.pos;
        c.pos += 1;
        let body = c
            .run(take_till(|b| {
                b == b')' || (b == b'(' && self.dialect == Dialect::LinuxCnc)
            }))
            .unwrap_or_default();
        match c.peek() {
            Some(b')') => {
                c.pos += 1;
                block.comment = Some(String::from_utf8_lossy(body).into_owned());
                Ok(())
            }
            Some(_) => Err(ParseError::new(
                Code::NestedComment,
                c.pos,
                "Nested comment found",
            )),
            None => Err(ParseError::new(
                Code::UnterminatedComment,
                start,
                "Unclosed comment found",
            )),
        }
    }

    /// `#n=value` or `#<name>=value`.
    fn assignment(&self, c: &mut Cursor<'_>, block: &mut Block) -> Result<(), ParseError> {
        let start = c.pos;
        c.pos += 1;
        c.skip_inner_blanks();
        let target = if c.peek() == Some(b'<') {
            ParamRef::Named(expr::param_name(c)?)
        } else {
            ParamRef::Numbered(expr::real_value(c, block, 0)?)
        };
        c.skip_blanks();
        if c.peek() != Some(b'=') {
            return Err(ParseError::new(
                Code::ExprSyntax,
                c.pos,
                format!(
                    "expected '=' in parameter setting, found {}",
                    describe(c.peek())
                ),
            ));
        }
        c.pos += 1;
        c.skip_blanks();
        let value = expr::real_value(c, block, 0)?;
        block.assigns.push(Assign {
            target,
            value,
            offset: start as u32,
        });
        Ok(())
    }

    /// A letter word of LinuxCNC or Fanuc: `X1.5`, `G1`, `X[#1+2]`, `Y#<y>`.
    fn word(&self, c: &mut Cursor<'_>, block: &mut Block) -> Result<(), ParseError> {
        let start = c.pos;
        let letter = c.peek().unwrap_or(0).to_ascii_uppercase();
        match letter {
            l if is_word_letter(self.dialect, l) => {}
            b'O' => return self.oword(c, block),
            b'N' => {
                return Err(ParseError::new(
                    Code::UnknownWord,
                    start,
                    "a line number (N word) must begin the block",
                ));
            }
            _ => {
                return Err(ParseError::new(
                    Code::UnknownWord,
                    start,
                    format!(
                        "Unknown word starting with {}",
                        (letter as char).to_ascii_lowercase()
                    ),
                ));
            }
        }
        c.pos += 1;
        c.skip_inner_blanks();
        let value_start = c.pos;
        let value = match c.peek() {
            Some(b'0'..=b'9' | b'.' | b'+' | b'-') if !self.signed_expr_follows(c) => {
                let v = c.number()?;
                self.reject_exponent(c, value_start)?;
                Value::Number(v)
            }
            Some(b'+' | b'-') if !self.sign_starts_value(c) => {
                return Err(ParseError::new(
                    Code::BadNumber,
                    value_start,
                    format!(
                        "expected digits after the sign of word '{}'",
                        letter as char
                    ),
                ));
            }
            Some(b) if !b.is_ascii() || b.is_ascii_control() => {
                return Err(ParseError::new(
                    Code::BadChar,
                    c.pos,
                    format!("unexpected {}", describe(Some(b))),
                ));
            }
            None => {
                return Err(ParseError::new(
                    Code::MissingValue,
                    start,
                    format!("word '{}' has no value", letter as char),
                ));
            }
            _ => expr::real_value(c, block, 0)?,
        };
        block.words.push(Word {
            addr: Address::Letter(letter),
            value,
            coord: Coord::Modal,
            offset: start as u32,
            len: (c.pos - start) as u32,
        });
        Ok(())
    }

    /// After a number: `1e5` is exponent notation, which G-code does not have (and no dialect
    /// contour reads has an E word).
    fn reject_exponent(&self, c: &Cursor<'_>, start: usize) -> Result<(), ParseError> {
        let rest = c.rest();
        let exponent = matches!(rest.first(), Some(b'e' | b'E'))
            && match rest.get(1) {
                Some(b'0'..=b'9') => true,
                Some(b'+' | b'-') => rest.get(2).is_some_and(u8::is_ascii_digit),
                _ => false,
            };
        if exponent {
            return Err(ParseError::new(
                Code::BadNumber,
                start,
                "exponent notation (like 1e5) is not allowed in G-code numbers",
            ));
        }
        Ok(())
    }

    /// True when what follows a sign can start a value (`-[...]`, `-#1`, `-sin[...]`).
    fn sign_starts_value(&self, c: &Cursor<'_>) -> bool {
        let after = c.rest()[1..]
            .iter()
            .find(|&&b| !(self.blanks && (b == b' ' || b == b'\t')));
        matches!(after, Some(b'[' | b'#')) || after.is_some_and(u8::is_ascii_alphabetic)
    }

    /// True at a sign followed by something other than a digit or point (`-[...]`, `-#1`).
    fn signed_expr_follows(&self, c: &Cursor<'_>) -> bool {
        let rest = c.rest();
        if !matches!(rest.first(), Some(b'+' | b'-')) {
            return false;
        }
        let after = rest[1..]
            .iter()
            .find(|&&b| !(self.blanks && (b == b' ' || b == b'\t')));
        !matches!(after, Some(b'0'..=b'9' | b'.'))
    }
}

/// Letters that start a word. R (Siemens R parameters) and L (Siemens subprogram calls) are
/// read apart in Siemens programs, and U V W are not Siemens addresses; in the other dialects
/// U V W parse and are rejected as axes later, and E (of G76 and M66-M68) is rejected with
/// its code.
fn is_word_letter(dialect: Dialect, l: u8) -> bool {
    match l {
        b'A'..=b'D' | b'F'..=b'K' | b'M' | b'P' | b'Q' | b'S' | b'T' | b'X'..=b'Z' => true,
        b'L' => dialect != Dialect::Siemens,
        b'E' | b'R' | b'U'..=b'W' => dialect != Dialect::Siemens,
        // LinuxCNC's polar words: radius and angle of the XY point.
        b'@' | b'^' => dialect == Dialect::LinuxCnc,
        _ => false,
    }
}

fn parse_u32(digits: &[u8]) -> Option<u32> {
    let mut n: u32 = 0;
    for &d in digits {
        n = n.checked_mul(10)?.checked_add(u32::from(d - b'0'))?;
    }
    Some(n)
}

#[cfg(test)]
mod tests;
