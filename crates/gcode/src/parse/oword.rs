//! LinuxCNC O-word lines: `o<label> keyword [arguments]`, with nothing but comments after.
//!
//! The label is a number (`o100`), a computed number (`o[#1+2]`, `o#5`) or a name
//! (`o<name>`, lower case, blanks removed). `if`, `elseif`, `while` and `repeat` take one
//! value, `return` and `endsub` at most one, `call` up to [`MAX_CALL_ARGS`]; the values go to
//! [`Block::oargs`]. `o100` alone (or with a comment) is a numbered Fanuc-style program.

use super::{Cursor, LineParser, ParseError, describe, expr};
use crate::block::{Block, OKeyword, OLabel, OWord};
use crate::diag::Code;
use alloc::format;
use alloc::string::String;
use nom::bytes::complete::take_while1;

/// Most arguments a `call` takes (`#1`..`#30`).
pub const MAX_CALL_ARGS: usize = 30;

impl LineParser {
    /// Parses an O word at the cursor and the rest of its line.
    pub(super) fn oword(&self, c: &mut Cursor<'_>, block: &mut Block) -> Result<(), ParseError> {
        let start = c.pos;
        if !block.words.is_empty() || !block.assigns.is_empty() {
            return Err(ParseError::new(
                Code::ControlFlow,
                start,
                "an O word must begin its line (only a line number or a comment may come first)",
            ));
        }
        c.pos += 1;
        c.skip_inner_blanks();
        let label = match c.peek() {
            Some(b'<') => OLabel::Name(expr::param_name(c)?),
            Some(b'0'..=b'9' | b'.' | b'[' | b'#') => {
                OLabel::Number(expr::real_value(c, block, 0)?)
            }
            other => {
                return Err(ParseError::new(
                    Code::ControlFlow,
                    c.pos,
                    format!(
                        "expected an O-word number, [expression] or <name> after O, found {}",
                        describe(other)
                    ),
                ));
            }
        };
        c.skip_blanks();
        let kw_start = c.pos;
        let name = c
            .run(take_while1(|b: u8| b.is_ascii_alphabetic()))
            .unwrap_or_default();
        let keyword = if name.is_empty() {
            OKeyword::Program
        } else {
            let lower: alloc::vec::Vec<u8> = name.iter().map(u8::to_ascii_lowercase).collect();
            OKeyword::from_lower(&lower).ok_or_else(|| {
                ParseError::new(
                    Code::UnknownWord,
                    kw_start,
                    format!(
                        "unknown O-word keyword '{}'",
                        String::from_utf8_lossy(&lower)
                    ),
                )
            })?
        };
        if keyword == OKeyword::Program && matches!(label, OLabel::Name(_)) {
            return Err(ParseError::new(
                Code::ControlFlow,
                kw_start,
                "an O word with a <name> needs a keyword (sub, call, if, while, ...)",
            ));
        }
        let len = (c.pos - start) as u32;
        self.oword_args(c, block, keyword)?;
        block.oword = Some(OWord {
            label,
            keyword,
            offset: start as u32,
            len,
        });
        self.oword_rest(c, block)
    }

    /// The arguments that `keyword` takes.
    fn oword_args(
        &self,
        c: &mut Cursor<'_>,
        block: &mut Block,
        keyword: OKeyword,
    ) -> Result<(), ParseError> {
        let (least, most) = match keyword {
            OKeyword::If | OKeyword::ElseIf | OKeyword::While | OKeyword::Repeat => (1, 1),
            OKeyword::Return | OKeyword::EndSub => (0, 1),
            OKeyword::Call => (0, MAX_CALL_ARGS),
            _ => (0, 0),
        };
        loop {
            c.skip_blanks();
            let starts_value = matches!(
                c.peek(),
                Some(b'[' | b'#' | b'0'..=b'9' | b'.' | b'+' | b'-')
            );
            if !starts_value {
                break;
            }
            if block.oargs.len() == most {
                let what = if most == 0 {
                    format!("'{}' takes no value", keyword.name())
                } else {
                    format!("'{}' takes at most {most} values", keyword.name())
                };
                return Err(ParseError::new(Code::ControlFlow, c.pos, what));
            }
            let v = expr::real_value(c, block, 0)?;
            block.oargs.push(v);
        }
        if block.oargs.len() < least {
            return Err(ParseError::new(
                Code::MissingValue,
                c.pos,
                format!(
                    "'{}' needs a [value], found {}",
                    keyword.name(),
                    describe(c.peek())
                ),
            ));
        }
        Ok(())
    }

    /// After an O word and its arguments: comments only.
    fn oword_rest(&self, c: &mut Cursor<'_>, block: &mut Block) -> Result<(), ParseError> {
        loop {
            c.skip_blanks();
            match c.peek() {
                None => return Ok(()),
                Some(b'(') => self.paren_comment(c, block)?,
                Some(b';') => {
                    c.pos = c.s.len();
                    return Ok(());
                }
                other => {
                    return Err(ParseError::new(
                        Code::ControlFlow,
                        c.pos,
                        format!(
                            "only comments may follow an O word, found {}",
                            describe(other)
                        ),
                    ));
                }
            }
        }
    }
}
