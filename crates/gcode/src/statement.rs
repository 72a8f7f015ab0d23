//! Siemens control-flow statements: what a SINUMERIK line does to the program's flow
//! (`IF`, `WHILE`, `FOR`, `REPEAT`, `LOOP` and their closers, `GOTOF`/`GOTOB`/`GOTO`/`GOTOC`,
//! `PROC`, `RET` and subprogram calls). A statement stands alone on its line (a block number,
//! a label and comments may share it); its values live in the block's expression arena.

use crate::block::{ParamRef, Value};
use alloc::string::String;

/// Which way a `GOTO` looks for its target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Search {
    /// `GOTOF`: forward to the end of the program or subprogram.
    Forward,
    /// `GOTOB`: backward to its start.
    Backward,
    /// `GOTO`: forward, then backward.
    Both,
    /// `GOTOC`: like `GOTO`, and no error when the target is not found.
    Quiet,
}

impl Search {
    /// The keyword as written.
    pub fn name(self) -> &'static str {
        match self {
            Search::Forward => "GOTOF",
            Search::Backward => "GOTOB",
            Search::Both => "GOTO",
            Search::Quiet => "GOTOC",
        }
    }
}

/// A jump target: a label (`LOOP1:`) or a block number (`N100`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// A label, upper case.
    Label(String),
    /// A block number.
    Number(u32),
}

impl core::fmt::Display for Target {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Target::Label(l) => f.write_str(l),
            Target::Number(n) => write!(f, "N{n}"),
        }
    }
}

/// A jump: where to, and which way to look.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Jump {
    /// Which way.
    pub search: Search,
    /// The target.
    pub target: Target,
}

/// A Siemens control-flow statement.
#[derive(Debug, Clone, PartialEq)]
pub enum Flow {
    /// `IF cond`: a structured conditional.
    If(Value),
    /// `IF cond GOTOF label`: a conditional jump on one line.
    IfGoto(Value, Jump),
    /// `ELSE`.
    Else,
    /// `ENDIF`.
    EndIf,
    /// `WHILE cond`.
    While(Value),
    /// `ENDWHILE`.
    EndWhile,
    /// `FOR var=from TO to` (steps of 1).
    For {
        /// The counter: an R parameter or a `DEF` variable.
        var: ParamRef,
        /// The first value.
        from: Value,
        /// The last value.
        to: Value,
    },
    /// `ENDFOR`.
    EndFor,
    /// `REPEAT`.
    Repeat,
    /// `UNTIL cond`.
    Until(Value),
    /// `LOOP` (without end).
    Loop,
    /// `ENDLOOP`.
    EndLoop,
    /// `GOTOF`, `GOTOB`, `GOTO` or `GOTOC` without a condition.
    Goto(Jump),
    /// `PROC NAME`: the start of a subprogram.
    Proc(String),
    /// `RET`: return from the subprogram.
    Ret,
    /// `NAME [P n]` or `L100 [P n]`: a subprogram call (the name upper case), run `P` times.
    Call {
        /// The subprogram.
        name: String,
        /// `P`: how often it runs (once without).
        repeats: Option<Value>,
    },
}

impl Flow {
    /// The statement's keyword, for messages.
    pub fn keyword(&self) -> &'static str {
        match self {
            Flow::If(_) | Flow::IfGoto(..) => "IF",
            Flow::Else => "ELSE",
            Flow::EndIf => "ENDIF",
            Flow::While(_) => "WHILE",
            Flow::EndWhile => "ENDWHILE",
            Flow::For { .. } => "FOR",
            Flow::EndFor => "ENDFOR",
            Flow::Repeat => "REPEAT",
            Flow::Until(_) => "UNTIL",
            Flow::Loop => "LOOP",
            Flow::EndLoop => "ENDLOOP",
            Flow::Goto(j) => j.search.name(),
            Flow::Proc(_) => "PROC",
            Flow::Ret => "RET",
            Flow::Call { .. } => "call",
        }
    }

    /// +1 for a statement that opens a structure, -1 for one that closes it, else 0.
    pub fn nesting(&self) -> i32 {
        match self {
            Flow::If(_) | Flow::While(_) | Flow::For { .. } | Flow::Repeat | Flow::Loop => 1,
            Flow::EndIf | Flow::EndWhile | Flow::EndFor | Flow::Until(_) | Flow::EndLoop => -1,
            _ => 0,
        }
    }
}

/// A statement with its place on the line.
#[derive(Debug, Clone, PartialEq)]
pub struct Statement {
    /// What it does.
    pub flow: Flow,
    /// 0-based byte offset of its keyword (or the called name).
    pub offset: u32,
    /// Length in bytes of the keyword.
    pub len: u32,
}
