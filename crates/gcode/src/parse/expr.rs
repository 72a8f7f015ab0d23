//! RS274/NGC values: numbers, `#` parameters, `[ ]` expressions and unary functions.

use super::{Cursor, MAX_EXPR_DEPTH, ParseError, alpha, describe};
use crate::block::{BinOp, Block, Expr, ExprId, Func, Value};
use crate::diag::Code;
use alloc::format;
use alloc::string::String;
use nom::bytes::complete::take_till;

/// A value: number, parameter, bracketed expression, unary function, or a signed one of them.
pub(crate) fn real_value(
    c: &mut Cursor<'_>,
    block: &mut Block,
    depth: usize,
) -> Result<Value, ParseError> {
    if depth > MAX_EXPR_DEPTH {
        return Err(ParseError::new(
            Code::ExprDepth,
            c.pos,
            format!("expression nested deeper than {MAX_EXPR_DEPTH} levels"),
        ));
    }
    c.skip_inner_blanks();
    let start = c.pos;
    match c.peek() {
        Some(b'0'..=b'9' | b'.') => Ok(Value::Number(c.number()?)),
        Some(sign @ (b'+' | b'-')) => {
            let rest = c.rest();
            let next = rest[1..]
                .iter()
                .find(|&&b| !(c.blanks && (b == b' ' || b == b'\t')));
            if matches!(next, Some(b'0'..=b'9' | b'.')) {
                return Ok(Value::Number(c.number()?));
            }
            c.pos += 1;
            let inner = real_value(c, block, depth + 1)?;
            if sign == b'+' {
                return Ok(inner);
            }
            Ok(Value::Expr(match inner {
                Value::Number(v) => block.push_expr(Expr::Number(-v)),
                Value::Expr(id) => block.push_expr(Expr::Neg(id)),
            }))
        }
        Some(b'[') => Ok(Value::Expr(bracketed(c, block, depth + 1)?)),
        Some(b'#') => Ok(Value::Expr(parameter(c, block, depth + 1)?)),
        Some(b) if b.is_ascii_alphabetic() => Ok(Value::Expr(function(c, block, depth + 1)?)),
        other => Err(ParseError::new(
            Code::MissingValue,
            start,
            format!("expected a value, found {}", describe(other)),
        )),
    }
}

fn as_expr(block: &mut Block, v: Value) -> ExprId {
    match v {
        Value::Number(n) => block.push_expr(Expr::Number(n)),
        Value::Expr(id) => id,
    }
}

/// `#<name>`, `#n`, `##n`, `#[expr]`.
fn parameter(c: &mut Cursor<'_>, block: &mut Block, depth: usize) -> Result<ExprId, ParseError> {
    c.pos += 1;
    c.skip_inner_blanks();
    if c.peek() == Some(b'<') {
        let name = param_name(c)?;
        return Ok(block.push_expr(Expr::Named(name)));
    }
    let index = real_value(c, block, depth)?;
    let index = as_expr(block, index);
    Ok(block.push_expr(Expr::Param(index)))
}

/// `<name>` after `#`: lower case, blanks removed.
pub(crate) fn param_name(c: &mut Cursor<'_>) -> Result<String, ParseError> {
    let start = c.pos;
    c.pos += 1;
    let body = c.run(take_till(|b| b == b'>')).unwrap_or_default();
    if c.peek() != Some(b'>') {
        return Err(ParseError::new(
            Code::ExprSyntax,
            start,
            "Named parameter not terminated",
        ));
    }
    c.pos += 1;
    let name: String = body
        .iter()
        .filter(|b| !b.is_ascii_whitespace())
        .map(|&b| (b as char).to_ascii_lowercase())
        .collect();
    if name.is_empty() {
        return Err(ParseError::new(
            Code::ExprSyntax,
            start,
            "empty parameter name",
        ));
    }
    Ok(name)
}

/// `[ expr ]` with RS274 precedence.
fn bracketed(c: &mut Cursor<'_>, block: &mut Block, depth: usize) -> Result<ExprId, ParseError> {
    if depth > MAX_EXPR_DEPTH {
        return Err(ParseError::new(
            Code::ExprDepth,
            c.pos,
            format!("expression nested deeper than {MAX_EXPR_DEPTH} levels"),
        ));
    }
    let open = c.pos;
    c.pos += 1;
    let e = binary(c, block, depth, 0)?;
    c.skip_inner_blanks();
    if c.peek() != Some(b']') {
        return Err(ParseError::new(
            Code::ExprSyntax,
            c.pos,
            format!(
                "expected ']' to close the '[' at column {}, found {}",
                open + 1,
                describe(c.peek())
            ),
        ));
    }
    c.pos += 1;
    Ok(e)
}

fn binary(
    c: &mut Cursor<'_>,
    block: &mut Block,
    depth: usize,
    min_prec: u8,
) -> Result<ExprId, ParseError> {
    let first = real_value(c, block, depth)?;
    let mut lhs = as_expr(block, first);
    loop {
        c.skip_inner_blanks();
        let Some((op, len)) = peek_op(c.rest()) else {
            break;
        };
        if op.precedence() < min_prec {
            break;
        }
        c.pos += len;
        let rhs = binary(c, block, depth + 1, op.precedence() + 1)?;
        lhs = block.push_expr(Expr::Binary(op, lhs, rhs));
    }
    Ok(lhs)
}

fn peek_op(s: &[u8]) -> Option<(BinOp, usize)> {
    let lower = |i: usize| s.get(i).map(u8::to_ascii_lowercase);
    let op = match (lower(0)?, lower(1), lower(2)) {
        (b'*', Some(b'*'), _) => (BinOp::Pow, 2),
        (b'*', ..) => (BinOp::Mul, 1),
        (b'/', ..) => (BinOp::Div, 1),
        (b'+', ..) => (BinOp::Add, 1),
        (b'-', ..) => (BinOp::Sub, 1),
        (b'm', Some(b'o'), Some(b'd')) => (BinOp::Mod, 3),
        (b'a', Some(b'n'), Some(b'd')) => (BinOp::And, 3),
        (b'x', Some(b'o'), Some(b'r')) => (BinOp::Xor, 3),
        (b'o', Some(b'r'), _) => (BinOp::Or, 2),
        (b'e', Some(b'q'), _) => (BinOp::Eq, 2),
        (b'n', Some(b'e'), _) => (BinOp::Ne, 2),
        (b'g', Some(b't'), _) => (BinOp::Gt, 2),
        (b'g', Some(b'e'), _) => (BinOp::Ge, 2),
        (b'l', Some(b't'), _) => (BinOp::Lt, 2),
        (b'l', Some(b'e'), _) => (BinOp::Le, 2),
        _ => return None,
    };
    Some(op)
}

/// `sin[...]`, `atan[y]/[x]`, `exists[#<name>]`.
fn function(c: &mut Cursor<'_>, block: &mut Block, depth: usize) -> Result<ExprId, ParseError> {
    let start = c.pos;
    let name = c.run(alpha).unwrap_or_default();
    let lower: alloc::vec::Vec<u8> = name.iter().map(u8::to_ascii_lowercase).collect();
    let func = match lower.as_slice() {
        b"abs" => Func::Abs,
        b"acos" => Func::Acos,
        b"asin" => Func::Asin,
        b"cos" => Func::Cos,
        b"exp" => Func::Exp,
        b"fix" => Func::Fix,
        b"fup" => Func::Fup,
        b"ln" => Func::Ln,
        b"round" => Func::Round,
        b"sin" => Func::Sin,
        b"sqrt" => Func::Sqrt,
        b"tan" => Func::Tan,
        b"atan" => return atan(c, block, depth),
        b"exists" => return exists(c, block),
        _ => {
            return Err(ParseError::new(
                Code::UnknownWord,
                start,
                format!(
                    "Unknown word starting with {}",
                    String::from_utf8_lossy(&lower[..1])
                ),
            ));
        }
    };
    c.skip_inner_blanks();
    if c.peek() != Some(b'[') {
        return Err(ParseError::new(
            Code::ExprSyntax,
            c.pos,
            format!("expected '[' after {}", String::from_utf8_lossy(&lower)),
        ));
    }
    let arg = bracketed(c, block, depth + 1)?;
    Ok(block.push_expr(Expr::Unary(func, arg)))
}

fn atan(c: &mut Cursor<'_>, block: &mut Block, depth: usize) -> Result<ExprId, ParseError> {
    c.skip_inner_blanks();
    if c.peek() != Some(b'[') {
        return Err(ParseError::new(
            Code::ExprSyntax,
            c.pos,
            "expected '[' after atan",
        ));
    }
    let y = bracketed(c, block, depth + 1)?;
    c.skip_inner_blanks();
    if c.peek() != Some(b'/') {
        return Err(ParseError::new(
            Code::ExprSyntax,
            c.pos,
            "Slash missing after first atan argument",
        ));
    }
    c.pos += 1;
    c.skip_inner_blanks();
    if c.peek() != Some(b'[') {
        return Err(ParseError::new(
            Code::ExprSyntax,
            c.pos,
            "Left bracket missing after slash with atan",
        ));
    }
    let x = bracketed(c, block, depth + 1)?;
    Ok(block.push_expr(Expr::Atan2(y, x)))
}

fn exists(c: &mut Cursor<'_>, block: &mut Block) -> Result<ExprId, ParseError> {
    c.skip_inner_blanks();
    if c.peek() != Some(b'[') {
        return Err(ParseError::new(
            Code::ExprSyntax,
            c.pos,
            "expected '[' after exists",
        ));
    }
    c.pos += 1;
    c.skip_inner_blanks();
    if c.peek() != Some(b'#') {
        return Err(ParseError::new(
            Code::ExprSyntax,
            c.pos,
            "Expected # reading parameter",
        ));
    }
    c.pos += 1;
    c.skip_inner_blanks();
    if c.peek() != Some(b'<') {
        return Err(ParseError::new(
            Code::ExprSyntax,
            c.pos,
            "exists[] takes a named parameter #<name>",
        ));
    }
    let name = param_name(c)?;
    c.skip_inner_blanks();
    if c.peek() != Some(b']') {
        return Err(ParseError::new(
            Code::ExprSyntax,
            c.pos,
            "Expected ] reading bracketed parameter",
        ));
    }
    c.pos += 1;
    Ok(block.push_expr(Expr::Exists(name)))
}
