//! Diagnostics: what went wrong, where, and how bad it is.

use alloc::string::String;
use core::fmt;

/// A place in the source: 1-based line and column (in bytes) plus the byte range in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Span {
    /// 1-based line number.
    pub line: u32,
    /// 1-based column, counted in bytes from the start of the line.
    pub col: u32,
    /// Byte offset of the first byte in the file.
    pub start: u64,
    /// Byte offset one past the last byte in the file.
    pub end: u64,
}

/// How serious a diagnostic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// The program is still accepted.
    Warning,
    /// The block is rejected; nothing of it reaches the planner.
    Error,
}

macro_rules! codes {
    ($($(#[$doc:meta])* $variant:ident => $text:literal,)*) => {
        /// Stable diagnostic codes, printed as `error[CODE]`.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum Code {
            $($(#[$doc])* $variant,)*
        }

        impl Code {
            /// Every code, in declaration order.
            pub const ALL: &'static [Code] = &[$(Code::$variant,)*];

            /// The stable text of the code, e.g. `arc-radius`.
            pub fn as_str(self) -> &'static str {
                match self {
                    $(Code::$variant => $text,)*
                }
            }
        }
    };
}

codes! {
    /// A byte that may not appear outside comments (NUL, control, non-ASCII).
    BadChar => "bad-char",
    /// A line longer than the reader's limit.
    LineTooLong => "line-too-long",
    /// A malformed number (no digits, a sign without digits, an exponent).
    BadNumber => "bad-number",
    /// A number that is out of range (infinite, or an integer word too large).
    NumberRange => "number-range",
    /// A comment opened but not closed on its line.
    UnterminatedComment => "unterminated-comment",
    /// A `(` inside a comment (LinuxCNC forbids nesting).
    NestedComment => "nested-comment",
    /// A word letter or address name that the dialect does not know.
    UnknownWord => "unknown-word",
    /// A word letter without a value after it.
    MissingValue => "missing-value",
    /// A malformed `[ ]` expression.
    ExprSyntax => "expr-syntax",
    /// Expressions nested deeper than the limit.
    ExprDepth => "expr-depth",
    /// A G or M number that is not a valid code (`G1.23`, `G-1`, `M1000`).
    BadCode => "bad-code",
    /// A well-formed G or M code that no dialect defines.
    UnknownCode => "unknown-code",
    /// Reading a parameter that was never set.
    ParamUndefined => "param-undefined",
    /// A parameter number outside 1..5399.
    ParamRange => "param-range",
    /// Division by zero or a function outside its domain in an expression.
    MathDomain => "math-domain",
    /// A construct that contour does not implement yet.
    Unsupported => "unsupported",
    /// Two G codes of one modal group, or two M codes of one group, on a line.
    ModalConflict => "modal-conflict",
    /// A letter other than G or M given twice on a line.
    RepeatedWord => "repeated-word",
    /// More than four M words on a line.
    TooManyM => "too-many-m",
    /// Axis words claimed by both a group-0 and a group-1 code.
    AxisConflict => "axis-conflict",
    /// A word that no code on the line uses (warning; error under `--strict`).
    UnusedWord => "unused-word",
    /// A word that the code requires is missing or has an invalid value.
    MissingWord => "missing-word",
    /// Axis words with no motion mode in effect.
    NoMotionMode => "no-motion-mode",
    /// A feed move with zero feed rate.
    NoFeed => "no-feed",
    /// Centre-format arc whose end radius differs from its start radius.
    ArcRadius => "arc-radius",
    /// Any other impossible arc (zero radius, R too small, mixed format, wrong plane...).
    ArcGeometry => "arc-geometry",
    /// Cutter radius compensation: a path the offset tool cannot follow without gouging (a
    /// concave corner it does not fit in, an arc not larger than the tool, an entry move not
    /// longer than the radius), or a code it does not allow while on (G41 when on, a plane or
    /// work offset change, G53, G28, M6, splines, an arc right after G40...).
    CutterComp => "cutter-comp",
    /// NURBS: number of knots does not match control points and order.
    NurbsKnotCount => "nurbs-knot-count",
    /// NURBS: a knot smaller than the one before it.
    NurbsKnotDecreasing => "nurbs-knot-decreasing",
    /// NURBS: the first or last `order` knots are not equal (unclamped end).
    NurbsUnclamped => "nurbs-unclamped",
    /// NURBS: an interior knot repeated more often than the degree.
    NurbsMultiplicity => "nurbs-multiplicity",
    /// NURBS: a weight that is not positive or out of the dialect's range.
    NurbsWeight => "nurbs-weight",
    /// NURBS: fewer control points than the order.
    NurbsTooFewPoints => "nurbs-too-few-points",
    /// NURBS: the first control point is not the current position (Fanuc PS1009).
    NurbsStart => "nurbs-start",
    /// NURBS: another motion code ended the curve before it was complete.
    NurbsInterrupted => "nurbs-interrupted",
    /// NURBS: G5.3 without an open G5.2 curve.
    NurbsNotStarted => "nurbs-not-started",
    /// NURBS: an invalid order or degree, or a mode incompatible with NURBS.
    NurbsOrder => "nurbs-order",
    /// A program end marker problem (`%` missing, text after end).
    ProgramEnd => "program-end",
    /// An O word used against the rules of its construct: a closing word without its opening
    /// one (`endif` without `if`), a label that does not match the open construct, `break` or
    /// `continue` outside a loop, `return` or `endsub` outside a subroutine, a construct left
    /// open, a label or subroutine defined twice, words other than comments on an O-word line,
    /// an `o-sub` subroutine called with `M98` or a numbered program with `call`.
    ControlFlow => "control-flow",
    /// A call of a subroutine that is not defined before the call and has no file on the
    /// subroutine path, or `M98` of a program that the file does not hold.
    UndefinedSub => "undefined-sub",
    /// Subroutine calls nested too deep, or loops and subroutines that execute more blocks or
    /// need more stored lines than the interpreter's limits allow; a canned cycle that would
    /// make more moves than that limit.
    FlowLimit => "flow-limit",
    /// A canned cycle that cannot run: R below the bottom, a Q that is not positive, a repeat
    /// count that is not a positive integer, rotary-axis words, inverse-time feed, a spindle
    /// not turning as the cycle needs, a Siemens cycle's planes in the wrong order.
    CannedCycle => "canned-cycle",
}

/// One finding about the program, with its place.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// Stable code.
    pub code: Code,
    /// Human-readable message.
    pub message: String,
    /// Where it is.
    pub span: Span,
}

impl Diagnostic {
    /// An error with the given code and message at `span`.
    pub fn error(code: Code, span: Span, message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Error,
            code,
            message: message.into(),
            span,
        }
    }

    /// A warning with the given code and message at `span`.
    pub fn warning(code: Code, span: Span, message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Warning,
            code,
            message: message.into(),
            span,
        }
    }

    /// True for errors.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

impl fmt::Display for Severity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Severity::Warning => "warning",
            Severity::Error => "error",
        })
    }
}

impl fmt::Display for Diagnostic {
    /// `LINE:COL: error[CODE]: message` (the caller prefixes the path).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}: {}[{}]: {}",
            self.span.line,
            self.span.col,
            self.severity,
            self.code.as_str(),
            self.message
        )
    }
}
