//! Siemens lines that stand alone: control-flow statements (`IF cond`, `IF cond GOTOF L`,
//! `ELSE`, `ENDIF`, `WHILE`, `FOR R1=1 TO 10`, `REPEAT`/`UNTIL`, `LOOP`, `GOTOF`, `GOTOB`,
//! `GOTO`, `GOTOC`, `PROC`, `RET`), subprogram calls (`NAME [P n]`, `L100 [P n]`) and `DEF`
//! variable definitions. Only a block number, a label and a comment may share their line.

use super::sexpr::{self, keyword_at, r_number};
use super::siemens::first_item;
use super::{Cursor, LineParser, ParseError, describe};
use crate::block::{Assign, Block, ParamRef, Value};
use crate::diag::Code;
use crate::statement::{Flow, Jump, Search, Statement, Target};
use alloc::format;
use alloc::string::String;

/// `PROC` attributes that only concern the control's display: read and ignored.
const DISPLAY_ATTRIBUTES: &[&str] = &["DISPLOF", "DISPLON", "SBLOF", "SBLON", "ACTBLOCNO"];

impl LineParser {
    /// The statement, call or `DEF` named `name` (upper case) at `start`; the cursor is after
    /// the name and blanks.
    pub(super) fn statement(
        &self,
        c: &mut Cursor<'_>,
        block: &mut Block,
        name: &str,
        start: usize,
    ) -> Result<(), ParseError> {
        let flow_keyword = is_flow_keyword(name);
        if !first_item(block) {
            return Err(if flow_keyword {
                ParseError::new(
                    Code::ControlFlow,
                    start,
                    format!(
                        "{name} must begin its block (only a block number or a label may come first)"
                    ),
                )
            } else {
                not_a_call(name, start)
            });
        }
        let flow = match name {
            "IF" => {
                let cond = sexpr::expression(c, block)?;
                c.skip_blanks();
                let rest = c.rest();
                match [b"GOTOF" as &[u8], b"GOTOB", b"GOTOC", b"GOTO"]
                    .iter()
                    .find(|kw| keyword_at(rest, kw))
                {
                    Some(kw) => {
                        c.pos += kw.len();
                        Flow::IfGoto(cond, jump(c, kw)?)
                    }
                    None => Flow::If(cond),
                }
            }
            "ELSE" => Flow::Else,
            "ENDIF" => Flow::EndIf,
            "WHILE" => Flow::While(sexpr::expression(c, block)?),
            "ENDWHILE" => Flow::EndWhile,
            "FOR" => self.for_head(c, block)?,
            "ENDFOR" => Flow::EndFor,
            "REPEAT" => Flow::Repeat,
            "UNTIL" => Flow::Until(sexpr::expression(c, block)?),
            "LOOP" => Flow::Loop,
            "ENDLOOP" => Flow::EndLoop,
            "GOTOF" | "GOTOB" | "GOTO" | "GOTOC" => Flow::Goto(jump(c, name.as_bytes())?),
            "PROC" => proc_head(c)?,
            "RET" => Flow::Ret,
            "DEF" => return self.def(c, block),
            _ => {
                let repeats = match c.peek().map(|b| b.to_ascii_uppercase()) {
                    Some(b'P') => {
                        c.pos += 1;
                        c.skip_blanks();
                        if c.peek() == Some(b'=') {
                            c.pos += 1;
                            c.skip_blanks();
                            Some(sexpr::expression(c, block)?)
                        } else {
                            Some(Value::Number(c.number()?))
                        }
                    }
                    _ => None,
                };
                c.skip_blanks();
                if !matches!(c.peek(), None | Some(b';')) {
                    return Err(not_a_call(name, start));
                }
                Flow::Call {
                    name: String::from(name),
                    repeats,
                }
            }
        };
        block.statement = Some(Statement {
            flow,
            offset: start as u32,
            len: name.len() as u32,
        });
        rest(c, block, name)
    }

    /// `FOR var=from TO to` after `FOR`.
    fn for_head(&self, c: &mut Cursor<'_>, block: &mut Block) -> Result<Flow, ParseError> {
        let at = c.pos;
        let Some(var) = sexpr::name(c) else {
            return Err(ParseError::new(
                Code::ControlFlow,
                at,
                format!(
                    "FOR needs a counter (an R parameter or a DEF variable), found {}",
                    describe(c.peek())
                ),
            ));
        };
        let var = match r_number(&var, at)? {
            Some(r) => ParamRef::R(r),
            None => ParamRef::Named(var.to_ascii_lowercase()),
        };
        c.skip_blanks();
        if c.peek() != Some(b'=') {
            return Err(ParseError::new(
                Code::ControlFlow,
                c.pos,
                format!(
                    "expected '=' after the FOR counter, found {}",
                    describe(c.peek())
                ),
            ));
        }
        c.pos += 1;
        let from = sexpr::expression(c, block)?;
        c.skip_blanks();
        if !keyword_at(c.rest(), b"TO") {
            return Err(ParseError::new(
                Code::ControlFlow,
                c.pos,
                format!("expected TO in FOR, found {}", describe(c.peek())),
            ));
        }
        c.pos += 2;
        let to = sexpr::expression(c, block)?;
        Ok(Flow::For { var, from, to })
    }

    /// `DEF REAL a, b=2` after `DEF`: the variables with their first values (0 without).
    fn def(&self, c: &mut Cursor<'_>, block: &mut Block) -> Result<(), ParseError> {
        let at = c.pos;
        let ty = sexpr::name(c).unwrap_or_default();
        if !matches!(ty.as_str(), "REAL" | "INT" | "BOOL") {
            return Err(ParseError::new(
                Code::Unsupported,
                at,
                format!("DEF {ty}: only REAL, INT and BOOL variables are supported"),
            ));
        }
        loop {
            c.skip_blanks();
            let start = c.pos;
            let Some(name) = sexpr::name(c) else {
                return Err(ParseError::new(
                    Code::ExprSyntax,
                    start,
                    format!(
                        "expected a variable name after DEF {ty}, found {}",
                        describe(c.peek())
                    ),
                ));
            };
            if r_number(&name, start)?.is_some() {
                return Err(ParseError::new(
                    Code::ExprSyntax,
                    start,
                    format!("{name} is an R parameter: DEF defines new names"),
                ));
            }
            if !name
                .bytes()
                .take(2)
                .all(|b| b.is_ascii_alphabetic() || b == b'_')
                || name.len() < 2
            {
                return Err(ParseError::new(
                    Code::ExprSyntax,
                    start,
                    format!(
                        "DEF {name}: a name starts with two letters or underscores (X, X1 are \
                         addresses)"
                    ),
                ));
            }
            c.skip_blanks();
            if c.peek() == Some(b'[') {
                return Err(ParseError::new(
                    Code::Unsupported,
                    c.pos,
                    format!("{name}[...]: arrays are not supported"),
                ));
            }
            let value = if c.peek() == Some(b'=') {
                c.pos += 1;
                let v = sexpr::expression(c, block)?;
                c.skip_blanks();
                v
            } else {
                Value::Number(0.0)
            };
            block.assigns.push(Assign {
                target: ParamRef::Named(name.to_ascii_lowercase()),
                value,
                offset: start as u32,
            });
            if c.peek() != Some(b',') {
                break;
            }
            c.pos += 1;
        }
        block.defines = true;
        rest(c, block, "DEF")
    }
}

/// True for the keywords of statements and `DEF`.
pub(super) fn is_flow_keyword(name: &str) -> bool {
    matches!(
        name,
        "IF" | "ELSE"
            | "ENDIF"
            | "WHILE"
            | "ENDWHILE"
            | "FOR"
            | "ENDFOR"
            | "REPEAT"
            | "UNTIL"
            | "LOOP"
            | "ENDLOOP"
            | "GOTOF"
            | "GOTOB"
            | "GOTO"
            | "GOTOC"
            | "PROC"
            | "RET"
            | "DEF"
    )
}

/// A jump's target after its keyword.
fn jump(c: &mut Cursor<'_>, kw: &[u8]) -> Result<Jump, ParseError> {
    let search = match kw {
        b"GOTOF" => Search::Forward,
        b"GOTOB" => Search::Backward,
        b"GOTOC" => Search::Quiet,
        _ => Search::Both,
    };
    c.skip_blanks();
    let at = c.pos;
    let Some(name) = sexpr::name(c) else {
        return Err(ParseError::new(
            Code::ControlFlow,
            at,
            format!(
                "{} needs a label or a block number, found {}",
                search.name(),
                describe(c.peek())
            ),
        ));
    };
    let number = name
        .strip_prefix('N')
        .filter(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()))
        .and_then(|d| d.parse().ok());
    let target = match number {
        Some(n) => Target::Number(n),
        None => Target::Label(name),
    };
    Ok(Jump { search, target })
}

/// `PROC NAME [attributes]` after `PROC`.
fn proc_head(c: &mut Cursor<'_>) -> Result<Flow, ParseError> {
    let at = c.pos;
    let Some(name) = sexpr::name(c) else {
        return Err(ParseError::new(
            Code::ControlFlow,
            at,
            format!("PROC needs a name, found {}", describe(c.peek())),
        ));
    };
    loop {
        c.skip_blanks();
        if c.peek() == Some(b'(') {
            return Err(ParseError::new(
                Code::Unsupported,
                c.pos,
                format!("PROC {name}(...): subprogram parameters are not supported"),
            ));
        }
        let at = c.pos;
        match sexpr::name(c) {
            Some(a) if DISPLAY_ATTRIBUTES.contains(&a.as_str()) => {}
            Some(a) => {
                return Err(ParseError::new(
                    Code::Unsupported,
                    at,
                    format!("PROC attribute {a} is not supported"),
                ));
            }
            None => return Ok(Flow::Proc(name)),
        }
    }
}

/// After a statement: a comment at most.
fn rest(c: &mut Cursor<'_>, block: &mut Block, what: &str) -> Result<(), ParseError> {
    c.skip_blanks();
    match c.peek() {
        None => Ok(()),
        Some(b'=') => Err(ParseError::new(
            Code::ExprSyntax,
            c.pos,
            format!("'=' after {what}: compare with =="),
        )),
        Some(b';') => {
            let text = &c.rest()[1..];
            block.comment = Some(String::from_utf8_lossy(text).trim().into());
            c.pos = c.s.len();
            Ok(())
        }
        other => Err(ParseError::new(
            Code::ControlFlow,
            c.pos,
            format!(
                "only a comment may follow {what} on its line, found {}",
                describe(other)
            ),
        )),
    }
}

/// The error for a name that is neither a keyword nor a call standing alone.
fn not_a_call(name: &str, start: usize) -> ParseError {
    ParseError::new(
        Code::Unsupported,
        start,
        format!(
            "Siemens keyword '{name}' is not supported (a subprogram call stands alone on its \
             block, with P repeats at most)"
        ),
    )
}
