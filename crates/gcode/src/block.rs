//! The dialect-neutral block: one line of G-code as words, assignments, calls and comments.
//!
//! A [`Block`] is reused from line to line (its vectors keep their capacity), so reading a
//! long program allocates nothing per line in the common case.

pub use crate::statement::Statement;
use alloc::string::String;
use alloc::vec::Vec;

/// Index of an expression node in [`Block::exprs`].
pub type ExprId = u32;

/// A word's value: a literal or an expression that the interpreter evaluates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A literal number.
    Number(f64),
    /// An expression or parameter reference, evaluated with the parameters of the moment.
    Expr(ExprId),
}

/// Multi-letter Siemens addresses written `NAME=value`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NamedAddress {
    /// `SD=` spline degree.
    Sd,
    /// `PL=` parameter interval length (knot spacing).
    Pl,
    /// `PW=` point weight.
    Pw,
    /// `ADIS=` rounding distance for G641 feed moves, mm.
    Adis,
    /// `ADISPOS=` rounding distance for G641 rapids, mm.
    AdisPos,
    /// `CTOL=` contour tolerance, mm.
    Ctol,
    /// `OTOL=` orientation tolerance, degrees.
    Otol,
    /// `ATOL=` axis tolerance.
    Atol,
    /// `CR=` circle radius.
    Cr,
}

impl NamedAddress {
    /// Looks an upper-case name up.
    pub fn from_upper(name: &[u8]) -> Option<NamedAddress> {
        Some(match name {
            b"SD" => NamedAddress::Sd,
            b"PL" => NamedAddress::Pl,
            b"PW" => NamedAddress::Pw,
            b"ADIS" => NamedAddress::Adis,
            b"ADISPOS" => NamedAddress::AdisPos,
            b"CTOL" => NamedAddress::Ctol,
            b"OTOL" => NamedAddress::Otol,
            b"ATOL" => NamedAddress::Atol,
            b"CR" => NamedAddress::Cr,
            _ => return None,
        })
    }

    /// The name as written in programs.
    pub fn name(self) -> &'static str {
        match self {
            NamedAddress::Sd => "SD",
            NamedAddress::Pl => "PL",
            NamedAddress::Pw => "PW",
            NamedAddress::Adis => "ADIS",
            NamedAddress::AdisPos => "ADISPOS",
            NamedAddress::Ctol => "CTOL",
            NamedAddress::Otol => "OTOL",
            NamedAddress::Atol => "ATOL",
            NamedAddress::Cr => "CR",
        }
    }
}

/// Where a word is addressed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Address {
    /// A single letter, upper case (`b'X'`, `b'G'`...).
    Letter(u8),
    /// A Siemens multi-letter address.
    Named(NamedAddress),
}

/// How an axis word's value is meant: as the modal G90/G91 says, or Siemens `AC()`/`IC()`
/// for this word only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Coord {
    /// As G90/G91 say.
    #[default]
    Modal,
    /// `X=AC(...)`: absolute.
    Absolute,
    /// `X=IC(...)`: incremental.
    Incremental,
}

/// One word: address and value, with its column range on the line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Word {
    /// The address.
    pub addr: Address,
    /// The value.
    pub value: Value,
    /// Absolute or incremental for this word only (Siemens `AC()`/`IC()`).
    pub coord: Coord,
    /// 0-based byte offset of the word's first byte in the line.
    pub offset: u32,
    /// Length of the word in bytes.
    pub len: u32,
}

/// Siemens keywords without a value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Keyword {
    /// B-spline interpolation (modal, motion group).
    Bspline,
    /// Jerk-limited path acceleration.
    Soft,
    /// Acceleration-limited (no jerk limit) path acceleration.
    Brisk,
    /// Feed-forward control on.
    Ffwon,
    /// Feed-forward control off.
    Ffwof,
    /// Dynamic response: normal.
    Dynnorm,
    /// Dynamic response: positioning / tapping.
    Dynpos,
    /// Dynamic response: roughing.
    Dynrough,
    /// Dynamic response: semi-finishing.
    Dynsemifin,
    /// Dynamic response: smooth finishing.
    Dynfinish,
    /// Compressor: 3rd-order polynomials through G1 blocks.
    Compon,
    /// Compressor: 5th-order, curvature continuous.
    Compcurv,
    /// Compressor: CAD-quality smoothing of G1 and circles.
    Compcad,
    /// Compressor off.
    Compof,
    /// `MCALL`: with a cycle call on the line, call it after every later block with axis
    /// words; alone, end the modal call.
    Mcall,
}

impl Keyword {
    /// Looks an upper-case name up.
    pub fn from_upper(name: &[u8]) -> Option<Keyword> {
        Some(match name {
            b"BSPLINE" => Keyword::Bspline,
            b"SOFT" => Keyword::Soft,
            b"BRISK" => Keyword::Brisk,
            b"FFWON" => Keyword::Ffwon,
            b"FFWOF" => Keyword::Ffwof,
            b"DYNNORM" => Keyword::Dynnorm,
            b"DYNPOS" => Keyword::Dynpos,
            b"DYNROUGH" => Keyword::Dynrough,
            b"DYNSEMIFIN" => Keyword::Dynsemifin,
            b"DYNFINISH" => Keyword::Dynfinish,
            b"COMPON" => Keyword::Compon,
            b"COMPCURV" => Keyword::Compcurv,
            b"COMPCAD" => Keyword::Compcad,
            b"COMPOF" => Keyword::Compof,
            b"MCALL" => Keyword::Mcall,
            _ => return None,
        })
    }
}

/// A procedure call argument.
#[derive(Debug, Clone, PartialEq)]
pub enum Arg {
    /// A number.
    Number(f64),
    /// A quoted string.
    Str(String),
    /// A symbolic constant such as `_FINISH`, possibly a sum such as `_ORI_FINISH+_TOP`.
    Symbol(String),
    /// An omitted argument (`CYCLE832(0.01,,1)`).
    Empty,
}

/// Siemens procedures that contour understands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Procedure {
    /// `CYCLE832(tolerance, mode, orientation tolerance)` high-speed settings.
    Cycle832,
    /// `MSG("text")` operator message.
    Msg,
    /// `CYCLE81(RTP, RFP, SDIS, DP, DPR)` drilling.
    Cycle81,
    /// `CYCLE82(RTP, RFP, SDIS, DP, DPR, DTB)` drilling with a dwell at the bottom.
    Cycle82,
    /// `CYCLE83(RTP, RFP, SDIS, DP, DPR, FDEP, FDPR, DAM, DTB, DTS, FRF, VARI, _AXN, _MDEP,
    /// _VRT, _DTD, _DIS1)` deep-hole drilling.
    Cycle83,
}

/// A procedure call with its arguments.
#[derive(Debug, Clone, PartialEq)]
pub struct Call {
    /// Which procedure.
    pub procedure: Procedure,
    /// Positional arguments.
    pub args: Vec<Arg>,
    /// 0-based byte offset in the line.
    pub offset: u32,
}

/// A parameter reference on the left of `=`.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamRef {
    /// `#n`, the index possibly an expression.
    Numbered(Value),
    /// `#<name>` (stored lower case, blanks removed); in Siemens programs a `DEF` variable.
    Named(String),
    /// A Siemens R parameter `R<n>`.
    R(u16),
}

/// A parameter setting `#n=value`; it takes effect after the whole line is read.
#[derive(Debug, Clone, PartialEq)]
pub struct Assign {
    /// The parameter.
    pub target: ParamRef,
    /// The new value.
    pub value: Value,
    /// 0-based byte offset in the line.
    pub offset: u32,
}

/// Unary functions of RS274/NGC expressions (angles in degrees).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Func {
    /// Absolute value.
    Abs,
    /// Arc cosine, degrees.
    Acos,
    /// Arc sine, degrees.
    Asin,
    /// Cosine of degrees.
    Cos,
    /// e to the power.
    Exp,
    /// Round toward minus infinity.
    Fix,
    /// Round toward plus infinity.
    Fup,
    /// Natural logarithm.
    Ln,
    /// Round to nearest.
    Round,
    /// Sine of degrees.
    Sin,
    /// Square root.
    Sqrt,
    /// Tangent of degrees.
    Tan,
    /// Siemens `TRUNC`: the integer part (toward zero).
    Trunc,
    /// Siemens `POT`: the square.
    Pot,
}

/// Binary operators, in RS274/NGC and LinuxCNC precedence classes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    /// `**`
    Pow,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `mod`
    Mod,
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `eq`
    Eq,
    /// `ne`
    Ne,
    /// `gt`
    Gt,
    /// `ge`
    Ge,
    /// `lt`
    Lt,
    /// `le`
    Le,
    /// `and`
    And,
    /// `or`
    Or,
    /// `xor`
    Xor,
}

impl BinOp {
    /// Binding strength: higher binds tighter.
    pub fn precedence(self) -> u8 {
        match self {
            BinOp::Pow => 4,
            BinOp::Mul | BinOp::Div | BinOp::Mod => 3,
            BinOp::Add | BinOp::Sub => 2,
            BinOp::Eq | BinOp::Ne | BinOp::Gt | BinOp::Ge | BinOp::Lt | BinOp::Le => 1,
            BinOp::And | BinOp::Or | BinOp::Xor => 0,
        }
    }
}

/// An expression node.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// A literal.
    Number(f64),
    /// `#index`.
    Param(ExprId),
    /// `#<name>`.
    Named(String),
    /// `exists[#<name>]`.
    Exists(String),
    /// Unary minus.
    Neg(ExprId),
    /// `func[arg]`.
    Unary(Func, ExprId),
    /// `atan[y]/[x]`, degrees.
    Atan2(ExprId, ExprId),
    /// `a op b`.
    Binary(BinOp, ExprId, ExprId),
    /// A Siemens R parameter `R<n>`.
    R(u16),
    /// A Siemens `DEF` variable (stored lower case).
    Var(String),
    /// Siemens `NOT`: 1 for zero, else 0.
    Not(ExprId),
}

/// The keyword of an O word: what the line does to the program's control flow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OKeyword {
    /// No keyword: `O100` alone starts a numbered (Fanuc-style) program, ended by `M99`; the
    /// first one before any other block is the main program's number.
    Program,
    /// `sub`: the start of a subroutine definition.
    Sub,
    /// `endsub [value]`: its end, returning.
    EndSub,
    /// `call [arg]...`.
    Call,
    /// `return [value]`.
    Return,
    /// `if [condition]`.
    If,
    /// `elseif [condition]`.
    ElseIf,
    /// `else`.
    Else,
    /// `endif`.
    EndIf,
    /// `while [condition]`: starts a loop, or ends a `do` loop of the same label.
    While,
    /// `endwhile`.
    EndWhile,
    /// `do`.
    Do,
    /// `repeat [count]`.
    Repeat,
    /// `endrepeat`.
    EndRepeat,
    /// `break`.
    Break,
    /// `continue`.
    Continue,
}

impl OKeyword {
    /// Looks a lower-case keyword up.
    pub fn from_lower(name: &[u8]) -> Option<OKeyword> {
        Some(match name {
            b"sub" => OKeyword::Sub,
            b"endsub" => OKeyword::EndSub,
            b"call" => OKeyword::Call,
            b"return" => OKeyword::Return,
            b"if" => OKeyword::If,
            b"elseif" => OKeyword::ElseIf,
            b"else" => OKeyword::Else,
            b"endif" => OKeyword::EndIf,
            b"while" => OKeyword::While,
            b"endwhile" => OKeyword::EndWhile,
            b"do" => OKeyword::Do,
            b"repeat" => OKeyword::Repeat,
            b"endrepeat" => OKeyword::EndRepeat,
            b"break" => OKeyword::Break,
            b"continue" => OKeyword::Continue,
            _ => return None,
        })
    }

    /// The keyword as written in programs (`""` for a program number line).
    pub fn name(self) -> &'static str {
        match self {
            OKeyword::Program => "",
            OKeyword::Sub => "sub",
            OKeyword::EndSub => "endsub",
            OKeyword::Call => "call",
            OKeyword::Return => "return",
            OKeyword::If => "if",
            OKeyword::ElseIf => "elseif",
            OKeyword::Else => "else",
            OKeyword::EndIf => "endif",
            OKeyword::While => "while",
            OKeyword::EndWhile => "endwhile",
            OKeyword::Do => "do",
            OKeyword::Repeat => "repeat",
            OKeyword::EndRepeat => "endrepeat",
            OKeyword::Break => "break",
            OKeyword::Continue => "continue",
        }
    }
}

/// The label of an O word.
#[derive(Debug, Clone, PartialEq)]
pub enum OLabel {
    /// `o100`, `o[#1+2]`, `o#5`: a number, evaluated when the line runs.
    Number(Value),
    /// `o<name>` (stored lower case, blanks removed).
    Name(String),
}

/// An O word: label and keyword, with its place in the line. Its arguments (conditions, the
/// repeat count, call arguments, return values) are in [`Block::oargs`].
#[derive(Debug, Clone, PartialEq)]
pub struct OWord {
    /// The label.
    pub label: OLabel,
    /// The keyword.
    pub keyword: OKeyword,
    /// 0-based byte offset of the `O`.
    pub offset: u32,
    /// Length in bytes of the O word with its keyword.
    pub len: u32,
}

/// One line of G-code, parsed.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Block {
    /// 1-based line number in the file.
    pub line: u32,
    /// Byte offset of the line's first byte in the file.
    pub line_start: u64,
    /// Length of the line in bytes, without its terminator.
    pub text_len: u32,
    /// Block-delete level (`/` = 1, `/n` = n) when the line starts with a slash.
    pub delete_level: Option<u8>,
    /// `N` number.
    pub number: Option<u32>,
    /// The words, in source order.
    pub words: Vec<Word>,
    /// Siemens keywords with their byte offsets.
    pub keywords: Vec<(Keyword, u32)>,
    /// Procedure calls.
    pub calls: Vec<Call>,
    /// Parameter settings.
    pub assigns: Vec<Assign>,
    /// Expression nodes referenced by [`Value::Expr`].
    pub exprs: Vec<Expr>,
    /// The last comment on the line, without its delimiters.
    pub comment: Option<String>,
    /// The line is a `%` program delimiter.
    pub percent: bool,
    /// An O word; nothing but comments may share its line.
    pub oword: Option<OWord>,
    /// Arguments of the O word: the condition of `if`/`elseif`/`while`, the count of `repeat`,
    /// the value of `return`/`endsub`, the arguments of `call`.
    pub oargs: Vec<Value>,
    /// A Siemens label (`LOOP1:`, upper case) at the start of the line.
    pub label: Option<String>,
    /// A Siemens control-flow statement; nothing but a block number, a label and comments
    /// may share its line.
    pub statement: Option<Statement>,
    /// The assignments come from Siemens `DEF`: they create variables.
    pub defines: bool,
}

impl Block {
    /// Empties the block, keeping allocated capacity.
    pub fn clear(&mut self) {
        self.delete_level = None;
        self.number = None;
        self.words.clear();
        self.keywords.clear();
        self.calls.clear();
        self.assigns.clear();
        self.exprs.clear();
        self.comment = None;
        self.percent = false;
        self.oword = None;
        self.oargs.clear();
        self.label = None;
        self.statement = None;
        self.defines = false;
    }

    /// True when the line holds nothing to execute (blank or comment only).
    pub fn is_empty(&self) -> bool {
        self.words.is_empty()
            && self.keywords.is_empty()
            && self.calls.is_empty()
            && self.assigns.is_empty()
            && self.oword.is_none()
            && self.statement.is_none()
    }

    /// Adds an expression node and returns its id.
    pub fn push_expr(&mut self, e: Expr) -> ExprId {
        self.exprs.push(e);
        (self.exprs.len() - 1) as ExprId
    }
}
