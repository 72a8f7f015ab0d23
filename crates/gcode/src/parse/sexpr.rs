//! Siemens expressions: numbers, `R<n>`, `DEF` variables, `( )`, `+ - * / MOD`, the
//! functions SIN COS TAN ASIN ACOS ATAN2 SQRT ABS POT TRUNC ROUND EXP LN (angles in degrees),
//! comparisons `== <> > < >= <=` and `NOT AND XOR OR`. They build the same expression nodes
//! as RS274 expressions, so one evaluator serves both.
//!
//! Precedence, tightest first: unary `- + NOT`; `* / MOD`; `+ -`; comparisons; `AND`;
//! `XOR`; `OR`. Blanks may stand between the parts.

use super::{Cursor, MAX_EXPR_DEPTH, ParseError, describe};
use crate::block::{BinOp, Block, Expr, ExprId, Func, Value};
use crate::diag::Code;
use crate::interp::R_PARAMS;
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

/// A whole expression at the cursor.
pub(crate) fn expression(c: &mut Cursor<'_>, block: &mut Block) -> Result<Value, ParseError> {
    level(c, block, 0, 0)
}

/// Operator classes: 0 `OR`, 1 `XOR`, 2 `AND`, 3 comparisons, 4 `+ -`, 5 (this) `* / MOD`.
const LEVELS: usize = 5;

/// The binary operator at the cursor (after blanks) of class `lvl`, with its length.
fn operator(s: &[u8], lvl: usize) -> Option<(BinOp, usize)> {
    let word = |w: &[u8]| keyword_at(s, w);
    let two = s.get(..2).unwrap_or_default();
    match lvl {
        0 if word(b"OR") => Some((BinOp::Or, 2)),
        1 if word(b"XOR") => Some((BinOp::Xor, 3)),
        2 if word(b"AND") => Some((BinOp::And, 3)),
        3 => match (two, s.first()) {
            (b"==", _) => Some((BinOp::Eq, 2)),
            (b"<>", _) => Some((BinOp::Ne, 2)),
            (b">=", _) => Some((BinOp::Ge, 2)),
            (b"<=", _) => Some((BinOp::Le, 2)),
            (_, Some(b'>')) => Some((BinOp::Gt, 1)),
            (_, Some(b'<')) => Some((BinOp::Lt, 1)),
            _ => None,
        },
        4 => match s.first() {
            Some(b'+') => Some((BinOp::Add, 1)),
            Some(b'-') => Some((BinOp::Sub, 1)),
            _ => None,
        },
        5 => match s.first() {
            Some(b'*') => Some((BinOp::Mul, 1)),
            Some(b'/') => Some((BinOp::Div, 1)),
            _ if word(b"MOD") => Some((BinOp::Mod, 3)),
            _ => None,
        },
        _ => None,
    }
}

fn too_deep(c: &Cursor<'_>) -> ParseError {
    ParseError::new(
        Code::ExprDepth,
        c.pos,
        format!("expression nested deeper than {MAX_EXPR_DEPTH} levels"),
    )
}

/// Operators of class `lvl` and tighter (class [`LEVELS`] is the multiplicative one).
fn level(
    c: &mut Cursor<'_>,
    block: &mut Block,
    lvl: usize,
    depth: usize,
) -> Result<Value, ParseError> {
    if depth > MAX_EXPR_DEPTH {
        return Err(too_deep(c));
    }
    let operand = |c: &mut Cursor<'_>, block: &mut Block| {
        if lvl == LEVELS {
            unary(c, block, depth + 1)
        } else {
            level(c, block, lvl + 1, depth + 1)
        }
    };
    let mut lhs = operand(c, block)?;
    loop {
        let before = c.pos;
        c.skip_blanks();
        let Some((op, len)) = operator(c.rest(), lvl) else {
            c.pos = before;
            return Ok(lhs);
        };
        c.pos += len;
        c.skip_blanks();
        let rhs = operand(c, block)?;
        let (a, b) = (as_expr(block, lhs), as_expr(block, rhs));
        lhs = Value::Expr(block.push_expr(Expr::Binary(op, a, b)));
        if lvl == 3 {
            // Comparisons do not chain.
            return Ok(lhs);
        }
    }
}

fn as_expr(block: &mut Block, v: Value) -> ExprId {
    match v {
        Value::Number(n) => block.push_expr(Expr::Number(n)),
        Value::Expr(id) => id,
    }
}

/// `-x`, `+x`, `NOT x` or a primary.
fn unary(c: &mut Cursor<'_>, block: &mut Block, depth: usize) -> Result<Value, ParseError> {
    if depth > MAX_EXPR_DEPTH {
        return Err(too_deep(c));
    }
    c.skip_blanks();
    let rest = c.rest();
    match rest.first() {
        Some(b'-' | b'+') if matches!(rest.get(1), Some(b'0'..=b'9' | b'.')) => {
            Ok(Value::Number(c.number()?))
        }
        Some(&sign @ (b'-' | b'+')) => {
            c.pos += 1;
            let v = unary(c, block, depth + 1)?;
            Ok(match (sign, v) {
                (b'+', v) => v,
                (_, Value::Number(n)) => Value::Number(-n),
                (_, Value::Expr(id)) => Value::Expr(block.push_expr(Expr::Neg(id))),
            })
        }
        _ if keyword_at(rest, b"NOT") => {
            c.pos += 3;
            let v = unary(c, block, depth + 1)?;
            let id = as_expr(block, v);
            Ok(Value::Expr(block.push_expr(Expr::Not(id))))
        }
        _ => primary(c, block, depth),
    }
}

/// True when `s` starts with the keyword `kw` (any case) not followed by a name character.
pub(crate) fn keyword_at(s: &[u8], kw: &[u8]) -> bool {
    s.len() >= kw.len()
        && s[..kw.len()].eq_ignore_ascii_case(kw)
        && !s
            .get(kw.len())
            .is_some_and(|b| b.is_ascii_alphanumeric() || *b == b'_')
}

/// A name at the cursor (letters, digits, `_`; starting with a letter or `_`), upper case.
pub(crate) fn name(c: &mut Cursor<'_>) -> Option<String> {
    let rest = c.rest();
    if !rest
        .first()
        .is_some_and(|b| b.is_ascii_alphabetic() || *b == b'_')
    {
        return None;
    }
    let n = rest
        .iter()
        .take_while(|b| b.is_ascii_alphanumeric() || **b == b'_')
        .count();
    c.pos += n;
    Some(String::from_utf8_lossy(&rest[..n]).to_ascii_uppercase())
}

/// `R<n>` as a name: its number, when `name` is R and digits.
pub(crate) fn r_number(name: &str, start: usize) -> Result<Option<u16>, ParseError> {
    let Some(digits) = name.strip_prefix('R') else {
        return Ok(None);
    };
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return Ok(None);
    }
    match digits.parse::<u16>() {
        Ok(n) if usize::from(n) < R_PARAMS => Ok(Some(n)),
        _ => Err(ParseError::new(
            Code::Unsupported,
            start,
            format!(
                "{name} is out of range: contour has the R parameters R0..R{}",
                R_PARAMS - 1
            ),
        )),
    }
}

/// A number, `( expr )`, `R<n>`, a function call or a variable.
fn primary(c: &mut Cursor<'_>, block: &mut Block, depth: usize) -> Result<Value, ParseError> {
    let start = c.pos;
    match c.peek() {
        Some(b'0'..=b'9' | b'.') => Ok(Value::Number(c.number()?)),
        Some(b'(') => {
            c.pos += 1;
            let v = level(c, block, 0, depth + 1)?;
            close(c, start)?;
            Ok(v)
        }
        Some(b'$') => Err(ParseError::new(
            Code::Unsupported,
            start,
            "Siemens system variables ($...) are not supported",
        )),
        Some(b) if b.is_ascii_alphabetic() || b == b'_' => {
            let Some(n) = name(c) else {
                return Err(expected(c, start));
            };
            if let Some(r) = r_number(&n, start)? {
                return Ok(Value::Expr(block.push_expr(Expr::R(r))));
            }
            c.skip_blanks();
            if c.peek() == Some(b'(') {
                return function(c, block, &n, start, depth);
            }
            if c.peek() == Some(b'[') {
                return Err(ParseError::new(
                    Code::Unsupported,
                    start,
                    format!("{n}[...]: arrays and indexed R parameters are not supported"),
                ));
            }
            Ok(Value::Expr(
                block.push_expr(Expr::Var(n.to_ascii_lowercase())),
            ))
        }
        _ => Err(expected(c, start)),
    }
}

fn expected(c: &Cursor<'_>, at: usize) -> ParseError {
    let found = describe(c.s.get(at).copied());
    let hint = if c.s.get(at) == Some(&b'=') {
        " (compare with ==)"
    } else {
        ""
    };
    ParseError::new(
        Code::MissingValue,
        at,
        format!("expected a value, found {found}{hint}"),
    )
}

/// The `)` that closes the `(` at `open`.
pub(super) fn close(c: &mut Cursor<'_>, open: usize) -> Result<(), ParseError> {
    c.skip_blanks();
    if c.peek() != Some(b')') {
        return Err(ParseError::new(
            Code::ExprSyntax,
            c.pos,
            format!(
                "expected ')' to close the '(' at column {}, found {}",
                open + 1,
                describe(c.peek())
            ),
        ));
    }
    c.pos += 1;
    Ok(())
}

/// `NAME(args)` for the functions contour knows.
fn function(
    c: &mut Cursor<'_>,
    block: &mut Block,
    name: &str,
    start: usize,
    depth: usize,
) -> Result<Value, ParseError> {
    let func = match name {
        "ABS" => Func::Abs,
        "ACOS" => Func::Acos,
        "ASIN" => Func::Asin,
        "COS" => Func::Cos,
        "EXP" => Func::Exp,
        "LN" => Func::Ln,
        "POT" => Func::Pot,
        "ROUND" => Func::Round,
        "SIN" => Func::Sin,
        "SQRT" => Func::Sqrt,
        "TAN" => Func::Tan,
        "TRUNC" => Func::Trunc,
        "ATAN2" => {
            let args = arguments(c, block, depth, 2, name)?;
            return Ok(Value::Expr(block.push_expr(Expr::Atan2(args[0], args[1]))));
        }
        _ => {
            return Err(ParseError::new(
                Code::Unsupported,
                start,
                format!("function {name}() is not supported"),
            ));
        }
    };
    let args = arguments(c, block, depth, 1, name)?;
    Ok(Value::Expr(block.push_expr(Expr::Unary(func, args[0]))))
}

/// `( a, b, ... )`: exactly `n` arguments of `name`.
fn arguments(
    c: &mut Cursor<'_>,
    block: &mut Block,
    depth: usize,
    n: usize,
    name: &str,
) -> Result<Vec<ExprId>, ParseError> {
    let open = c.pos;
    c.pos += 1;
    let mut args = Vec::with_capacity(n);
    loop {
        let v = level(c, block, 0, depth + 1)?;
        args.push(as_expr(block, v));
        c.skip_blanks();
        if c.peek() == Some(b',') && args.len() < n {
            c.pos += 1;
            continue;
        }
        break;
    }
    if args.len() != n {
        return Err(ParseError::new(
            Code::ExprSyntax,
            c.pos,
            format!("{name}() takes {n} argument(s)"),
        ));
    }
    close(c, open)?;
    Ok(args)
}
