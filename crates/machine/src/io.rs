//! `[io]`: the simulated inputs that M66 waits on in `contour simulate`, `run` and `daemon`,
//! so that a program with waits plans the same way every time.
//!
//! ```toml
//! [[io.input]]
//! digital = 0      # or analog = <n>
//! value = 0        # from the start (digital: 0 or 1)
//! at_s = 0.5       # optional: from this time on (s since the program start) ...
//! then = 1         # ... the input has this value (required with at_s)
//! ```

use std::fmt::Write;

use contour_gcode::command::Input;
use serde::Deserialize;

use crate::path::KeyPath;
use crate::validate::{Problem, problem};

/// Highest input number.
const MAX_INPUT: i64 = 65_535;

/// A simulated input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulatedInput {
    /// Which input.
    pub input: Input,
    /// Its value from the start.
    pub value: f64,
    /// `(t_s, value)`: from `t_s` on it has `value`.
    pub change: Option<(f64, f64)>,
}

/// `[io]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawIo {
    pub input: Option<Vec<RawInput>>,
}

/// `[[io.input]]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawInput {
    pub digital: Option<i64>,
    pub analog: Option<i64>,
    pub value: Option<f64>,
    pub at_s: Option<f64>,
    pub then: Option<f64>,
}

/// The simulated inputs of `[io]`, checked.
pub(crate) fn inputs(path: &KeyPath, raw: RawIo) -> Result<Vec<SimulatedInput>, Problem> {
    let mut out: Vec<SimulatedInput> = Vec::new();
    for (i, r) in raw.input.unwrap_or_default().into_iter().enumerate() {
        let at = path.key("input").index(i);
        let number = |n: i64, key: &str| {
            if (0..=MAX_INPUT).contains(&n) {
                Ok(n as u32)
            } else {
                Err(problem(
                    &at.key(key),
                    format!("must be an input number from 0 to {MAX_INPUT}, got {n}"),
                ))
            }
        };
        let input = match (r.digital, r.analog) {
            (Some(n), None) => Input::Digital(number(n, "digital")?),
            (None, Some(n)) => Input::Analog(number(n, "analog")?),
            _ => {
                return Err(problem(
                    &at,
                    "needs exactly one of `digital` and `analog` (the input number)",
                ));
            }
        };
        let check = |v: f64, key: &str| {
            let digital_ok = !matches!(input, Input::Digital(_)) || v == 0.0 || v == 1.0;
            if v.is_finite() && digital_ok {
                Ok(v)
            } else {
                Err(problem(
                    &at.key(key),
                    format!("must be a finite number (0 or 1 for a digital input), got {v}"),
                ))
            }
        };
        let value = check(r.value.unwrap_or(0.0), "value")?;
        let change = match (r.at_s, r.then) {
            (None, None) => None,
            (Some(t), Some(v)) if t.is_finite() && t >= 0.0 => Some((t, check(v, "then")?)),
            (Some(t), Some(_)) => {
                return Err(problem(
                    &at.key("at_s"),
                    format!("must be a time of at least 0 s, got {t}"),
                ));
            }
            (Some(_), None) => {
                return Err(problem(
                    &at.key("then"),
                    "is required with `at_s`: the value from then on",
                ));
            }
            (None, Some(_)) => {
                return Err(problem(
                    &at.key("at_s"),
                    "is required with `then`: the time of the change",
                ));
            }
        };
        if let Some(j) = out.iter().position(|s| s.input == input) {
            return Err(problem(&at, format!("the same input as io.input[{j}]")));
        }
        out.push(SimulatedInput {
            input,
            value,
            change,
        });
    }
    Ok(out)
}

/// Writes `[[io.input]]` tables.
pub(crate) fn write(out: &mut String, inputs: &[SimulatedInput]) -> std::fmt::Result {
    for s in inputs {
        writeln!(out, "\n[[io.input]]")?;
        match s.input {
            Input::Digital(n) => writeln!(out, "digital = {n}")?,
            Input::Analog(n) => writeln!(out, "analog = {n}")?,
        }
        writeln!(out, "value = {:?}", s.value)?;
        if let Some((t, v)) = s.change {
            writeln!(out, "at_s = {t:?}\nthen = {v:?}")?;
        }
    }
    Ok(())
}
