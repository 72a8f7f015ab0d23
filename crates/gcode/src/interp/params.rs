//! Parameters (`#1`..`#5399`, `#<name>`, `#<_global>`) and expression evaluation.

use crate::block::{BinOp, Block, Expr, ExprId, Func, Value};
use alloc::collections::BTreeMap;
use alloc::format;
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;

/// Highest numbered parameter (RS274/NGC).
pub const MAX_PARAM: usize = 5399;

/// Number of Siemens R parameters (`R0`..`R99`).
pub const R_PARAMS: usize = 100;

/// Equality tolerance of `eq`/`ne` (LinuxCNC).
const EQ_TOLERANCE: f64 = 1e-6;

/// Why an expression could not be evaluated.
#[derive(Debug, Clone, PartialEq)]
pub enum EvalError {
    /// A parameter read before it was set.
    Undefined(String),
    /// A parameter number out of range or not an integer.
    Range(String),
    /// Division by zero or a function outside its domain.
    Domain(String),
    /// A parameter contour knows but does not provide (LinuxCNC `#<_hal[...]>`, `#<_ini[...]>`).
    Unsupported(String),
}

/// Numbered parameters that a subroutine call sets from its arguments and restores on return.
pub const CALL_PARAMS: usize = 30;

/// The parameter store. Numbered parameters start at 0; named ones are undefined until set.
/// `#<_name>` (leading underscore) is global; `#<name>` is local to the call level that sets
/// it: a subroutine starts without the caller's local names and they are back on return.
/// Siemens R parameters are global and start at 0; Siemens `DEF` variables are local names.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    numbered: Vec<f64>,
    r: Vec<f64>,
    globals: BTreeMap<String, f64>,
    locals: BTreeMap<String, f64>,
}

/// What a subroutine call puts aside and its return restores: `#1`..`#30` and the caller's
/// local named parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct CallScope {
    numbered: [f64; CALL_PARAMS],
    locals: BTreeMap<String, f64>,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            numbered: vec![0.0; MAX_PARAM + 1],
            r: vec![0.0; R_PARAMS],
            globals: BTreeMap::new(),
            locals: BTreeMap::new(),
        }
    }
}

impl Params {
    /// Value of `#n`.
    pub fn get(&self, n: usize) -> Option<f64> {
        self.numbered.get(n).copied()
    }

    /// Value of Siemens `R<n>` (`None` beyond R99).
    pub fn get_r(&self, n: usize) -> Option<f64> {
        self.r.get(n).copied()
    }

    /// Sets Siemens `R<n>`; `n` must be below [`R_PARAMS`].
    pub fn set_r(&mut self, n: usize, v: f64) {
        if let Some(slot) = self.r.get_mut(n) {
            *slot = v;
        }
    }

    /// Value of `#<name>` at the current call level.
    pub fn get_named(&self, name: &str) -> Option<f64> {
        self.scope(name).get(name).copied()
    }

    /// Sets `#n`; `n` must be in 1..=5399.
    pub fn set(&mut self, n: usize, v: f64) {
        if (1..=MAX_PARAM).contains(&n) {
            self.numbered[n] = v;
        }
    }

    /// Sets `#<name>` (global for a leading underscore, else at the current call level).
    pub fn set_named(&mut self, name: &str, v: f64) {
        let map = if name.starts_with('_') {
            &mut self.globals
        } else {
            &mut self.locals
        };
        match map.get_mut(name) {
            Some(slot) => *slot = v,
            None => {
                map.insert(String::from(name), v);
            }
        }
    }

    /// Forgets `#<name>` (a Siemens `DEF` undone).
    pub fn remove_named(&mut self, name: &str) {
        if name.starts_with('_') {
            self.globals.remove(name);
        } else {
            self.locals.remove(name);
        }
    }

    fn scope(&self, name: &str) -> &BTreeMap<String, f64> {
        if name.starts_with('_') {
            &self.globals
        } else {
            &self.locals
        }
    }

    /// Enters a subroutine: puts `#1`..`#30` and the local names aside, then sets `#1`..`#n`
    /// from `args` (`#n+1`..`#30` keep their values).
    pub fn enter_call(&mut self, args: &[f64]) -> CallScope {
        let mut numbered = [0.0; CALL_PARAMS];
        numbered.copy_from_slice(&self.numbered[1..=CALL_PARAMS]);
        for (slot, &a) in self.numbered[1..]
            .iter_mut()
            .zip(args.iter().take(CALL_PARAMS))
        {
            *slot = a;
        }
        CallScope {
            numbered,
            locals: core::mem::take(&mut self.locals),
        }
    }

    /// Leaves a subroutine: restores what [`Params::enter_call`] put aside.
    pub fn leave_call(&mut self, scope: CallScope) {
        self.numbered[1..=CALL_PARAMS].copy_from_slice(&scope.numbered);
        self.locals = scope.locals;
    }

    /// Checks a parameter index value and returns it as an integer.
    pub fn index(v: f64) -> Result<usize, EvalError> {
        let r = libm::round(v);
        if (v - r).abs() > 1e-4 || !(1.0..=MAX_PARAM as f64).contains(&r) {
            return Err(EvalError::Range(format!(
                "Parameter number out of range: #{v} (must be an integer 1..{MAX_PARAM})"
            )));
        }
        Ok(r as usize)
    }

    /// Evaluates a value of `block`.
    pub fn eval(&self, block: &Block, v: Value) -> Result<f64, EvalError> {
        match v {
            Value::Number(n) => Ok(n),
            Value::Expr(id) => self.eval_expr(block, id, 0),
        }
    }

    fn eval_expr(&self, block: &Block, id: ExprId, depth: usize) -> Result<f64, EvalError> {
        // The parser bounds nesting, but a malformed arena must not recurse without end.
        if depth > 4 * crate::parse::MAX_EXPR_DEPTH {
            return Err(EvalError::Domain(String::from("expression too deep")));
        }
        let Some(e) = block.exprs.get(id as usize) else {
            return Err(EvalError::Domain(String::from("invalid expression")));
        };
        let sub = |i: ExprId| self.eval_expr(block, i, depth + 1);
        let v = match e {
            Expr::Number(n) => *n,
            Expr::Param(i) => {
                let n = Params::index(sub(*i)?)?;
                self.numbered[n]
            }
            Expr::Named(name) => self.get_named(name).ok_or_else(|| unknown_named(name))?,
            Expr::Exists(name) => f64::from(u8::from(self.scope(name).contains_key(name))),
            Expr::Neg(i) => -sub(*i)?,
            Expr::Unary(f, i) => unary(*f, sub(*i)?)?,
            Expr::Atan2(y, x) => libm::atan2(sub(*y)?, sub(*x)?).to_degrees(),
            Expr::Binary(op, a, b) => binary(*op, sub(*a)?, sub(*b)?)?,
            Expr::R(n) => self.get_r(usize::from(*n)).ok_or_else(|| r_range(*n))?,
            Expr::Var(name) => self.get_named(name).ok_or_else(|| {
                EvalError::Undefined(format!(
                    "variable {} is not defined (DEF REAL {0} defines it)",
                    name.to_ascii_uppercase()
                ))
            })?,
            Expr::Not(i) => f64::from(u8::from(sub(*i)? == 0.0)),
        };
        if v.is_finite() {
            Ok(v)
        } else {
            Err(EvalError::Domain(String::from(
                "expression result is not a finite number",
            )))
        }
    }
}

/// The error of an R parameter beyond R99.
pub(crate) fn r_range(n: u16) -> EvalError {
    EvalError::Range(format!(
        "R{n} is out of range: contour has R0..R{}",
        R_PARAMS - 1
    ))
}

/// The error of reading `#<name>` that was never set: `unsupported` for LinuxCNC's HAL pin and
/// INI file parameters, undefined otherwise.
fn unknown_named(name: &str) -> EvalError {
    if name.starts_with("_hal[") || name.starts_with("_ini[") {
        EvalError::Unsupported(format!(
            "#<{name}>: HAL pins and INI file values (#<_hal[...]>, #<_ini[...]>) are not supported"
        ))
    } else {
        EvalError::Undefined(format!("Named parameter #<{name}> not defined"))
    }
}

fn unary(f: Func, x: f64) -> Result<f64, EvalError> {
    let domain = |what: &str| {
        Err(EvalError::Domain(format!(
            "{what}: argument {x} out of range"
        )))
    };
    Ok(match f {
        Func::Abs => x.abs(),
        Func::Acos if !(-1.0..=1.0).contains(&x) => return domain("Argument to acos out of range"),
        Func::Acos => libm::acos(x).to_degrees(),
        Func::Asin if !(-1.0..=1.0).contains(&x) => return domain("Argument to asin out of range"),
        Func::Asin => libm::asin(x).to_degrees(),
        Func::Cos => libm::cos(x.to_radians()),
        Func::Exp => libm::exp(x),
        Func::Fix => libm::floor(x),
        Func::Fup => libm::ceil(x),
        Func::Ln if x <= 0.0 => return domain("Zero or negative argument to ln"),
        Func::Ln => libm::log(x),
        Func::Round => libm::round(x),
        Func::Sin => libm::sin(x.to_radians()),
        Func::Sqrt if x < 0.0 => return domain("Negative argument to sqrt"),
        Func::Sqrt => libm::sqrt(x),
        Func::Tan => libm::tan(x.to_radians()),
        Func::Trunc => libm::trunc(x),
        Func::Pot => x * x,
    })
}

fn binary(op: BinOp, a: f64, b: f64) -> Result<f64, EvalError> {
    let truth = |c: bool| f64::from(u8::from(c));
    Ok(match op {
        BinOp::Pow => libm::pow(a, b),
        BinOp::Mul => a * b,
        BinOp::Div if b == 0.0 => {
            return Err(EvalError::Domain(String::from("Attempt to divide by zero")));
        }
        BinOp::Div => a / b,
        BinOp::Mod if b == 0.0 => {
            return Err(EvalError::Domain(String::from("Attempt to divide by zero")));
        }
        BinOp::Mod => {
            let r = a % b;
            if r < 0.0 { r + b.abs() } else { r }
        }
        BinOp::Add => a + b,
        BinOp::Sub => a - b,
        BinOp::Eq => truth((a - b).abs() < EQ_TOLERANCE),
        BinOp::Ne => truth((a - b).abs() >= EQ_TOLERANCE),
        BinOp::Gt => truth(a > b),
        BinOp::Ge => truth(a >= b),
        BinOp::Lt => truth(a < b),
        BinOp::Le => truth(a <= b),
        BinOp::And => truth(a != 0.0 && b != 0.0),
        BinOp::Or => truth(a != 0.0 || b != 0.0),
        BinOp::Xor => truth((a != 0.0) != (b != 0.0)),
    })
}
