//! The daemon's line protocol: requests, their limits, and reply lines.
//!
//! Every request is one line. `PROGRAM <name> [DIALECT]` is followed by the program's lines
//! and a line `END`; a program line that starts with `.` or reads `END` is sent with one
//! more `.` in front, and the daemon removes one leading `.` from every program line. Each
//! request gets a reply line `OK ...` or `ERR <code> <message>`; `PROGRAM` gets two: `OK
//! queued <position>` at once, and the completion report when the program has run.

use contour_engine::Control;
use contour_gcode::Dialect;
use contour_gcode::command::Input;

/// Longest request or program line, bytes (without the newline).
pub const MAX_LINE_BYTES: usize = 64 * 1024;
/// Longest program name, bytes.
pub const MAX_NAME_BYTES: usize = 128;
/// The line that ends a program.
pub const END: &str = "END";
/// Largest feed override, percent.
pub const MAX_OVERRIDE_PERCENT: f64 = 200.0;

/// One request.
#[derive(Debug, Clone, PartialEq)]
pub enum Request {
    /// Stream a program; its lines follow.
    Program {
        /// Name shown in status and logs.
        name: String,
        /// Dialect; detected from the first 64 KiB when `None`.
        dialect: Option<Dialect>,
    },
    /// A control request for the engine (an override in percent, 0 to 200; an input's value:
    /// 0 or 1 for a digital input).
    Control(Control),
}

/// A refused request: an error code and a message, sent as `ERR <code> <message>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Refusal {
    /// Stable code (`malformed`, `unknown-command`, `bad-value`, `line-too-long`, ...).
    pub code: &'static str,
    /// What was wrong.
    pub message: String,
}

impl Refusal {
    /// A refusal with `code` and `message`.
    pub fn new(code: &'static str, message: impl Into<String>) -> Refusal {
        Refusal {
            code,
            message: message.into(),
        }
    }
}

/// Parses one request line (without its newline).
pub fn parse(line: &str) -> Result<Request, Refusal> {
    let mut words = line.split_ascii_whitespace();
    let Some(verb) = words.next() else {
        return Err(Refusal::new("malformed", "empty request line"));
    };
    let args: Vec<&str> = words.collect();
    let no_args = |r: Request| {
        if args.is_empty() {
            Ok(r)
        } else {
            Err(Refusal::new(
                "malformed",
                format!("{} takes no argument", verb.to_ascii_uppercase()),
            ))
        }
    };
    match verb.to_ascii_uppercase().as_str() {
        "PROGRAM" => program(&args),
        "OVERRIDE" => match args.as_slice() {
            [value] => override_percent(value).map(|p| Request::Control(Control::Override(p))),
            _ => Err(Refusal::new(
                "malformed",
                "usage: OVERRIDE <percent 0..200>",
            )),
        },
        "HOLD" => no_args(Request::Control(Control::Hold)),
        "RESUME" => no_args(Request::Control(Control::Resume)),
        "ABORT" => no_args(Request::Control(Control::Abort)),
        "STATUS" => no_args(Request::Control(Control::Status)),
        "INPUT" => input(&args),
        _ => Err(Refusal::new(
            "unknown-command",
            format!(
                "unknown request '{}' (PROGRAM, OVERRIDE, HOLD, RESUME, ABORT, STATUS, INPUT)",
                shown(verb)
            ),
        )),
    }
}

/// `INPUT D<n>|A<n> <value>`.
fn input(args: &[&str]) -> Result<Request, Refusal> {
    let usage = || {
        Refusal::new(
            "malformed",
            "usage: INPUT D<n>|A<n> <value> (digital 0 or 1)",
        )
    };
    let [which, value] = args else {
        return Err(usage());
    };
    let number = |s: &str| s.parse::<u32>().ok().filter(|&n| n <= 65_535);
    let input = match which.split_at_checked(1) {
        Some(("D" | "d", n)) => number(n).map(Input::Digital),
        Some(("A" | "a", n)) => number(n).map(Input::Analog),
        _ => None,
    }
    .ok_or_else(usage)?;
    let value: f64 = value.parse().map_err(|_| usage())?;
    let digital_ok = !matches!(input, Input::Digital(_)) || value == 0.0 || value == 1.0;
    if !value.is_finite() || !digital_ok {
        return Err(Refusal::new(
            "bad-value",
            "an input value is finite, and 0 or 1 for a digital input",
        ));
    }
    Ok(Request::Control(Control::Input { input, value }))
}

fn program(args: &[&str]) -> Result<Request, Refusal> {
    let (name, dialect) = match args {
        [name] => (*name, None),
        [name, dialect] => (*name, Some(*dialect)),
        _ => {
            return Err(Refusal::new(
                "malformed",
                "usage: PROGRAM <name> [auto|linuxcnc|fanuc|siemens]",
            ));
        }
    };
    if name.len() > MAX_NAME_BYTES || !name.bytes().all(|b| b.is_ascii_graphic()) {
        return Err(Refusal::new(
            "bad-value",
            format!("a program name is 1 to {MAX_NAME_BYTES} printable ASCII characters"),
        ));
    }
    let dialect = match dialect {
        None | Some("auto") => None,
        Some(d) => Some(Dialect::from_name(d).ok_or_else(|| {
            Refusal::new(
                "bad-value",
                format!(
                    "unknown dialect '{}' (auto, linuxcnc, fanuc, siemens)",
                    shown(d)
                ),
            )
        })?),
    };
    Ok(Request::Program {
        name: name.to_owned(),
        dialect,
    })
}

/// An override in percent: a finite number from 0 to 200.
fn override_percent(text: &str) -> Result<f64, Refusal> {
    let bad = || {
        Refusal::new(
            "bad-value",
            format!(
                "override '{}' is not a number from 0 to {MAX_OVERRIDE_PERCENT} (percent)",
                shown(text)
            ),
        )
    };
    let is_number = !text.is_empty()
        && text.bytes().all(|b| b.is_ascii_digit() || b == b'.')
        && text.bytes().any(|b| b.is_ascii_digit());
    let value: f64 = if is_number {
        text.parse().map_err(|_| bad())?
    } else {
        return Err(bad());
    };
    if value.is_finite() && (0.0..=MAX_OVERRIDE_PERCENT).contains(&value) {
        Ok(value)
    } else {
        Err(bad())
    }
}

/// At most 40 characters of untrusted text, for messages.
fn shown(text: &str) -> String {
    let mut s: String = text.chars().take(40).collect();
    if s.len() < text.len() {
        s.push_str("...");
    }
    s
}

/// The reply line `OK <text>` (newline included; newlines inside become blanks).
pub fn ok(text: &str) -> String {
    format!("OK {}\n", one_line(text))
}

/// The reply line `ERR <code> <message>`.
pub fn err(r: &Refusal) -> String {
    format!("ERR {} {}\n", r.code, one_line(&r.message))
}

fn one_line(text: &str) -> String {
    text.replace(['\n', '\r'], " ")
}

/// Whether a program line must be sent with a `.` in front (see the module docs).
pub fn needs_dot(line: &[u8]) -> bool {
    let text = line.strip_suffix(b"\n").unwrap_or(line);
    let text = text.strip_suffix(b"\r").unwrap_or(text);
    line.first() == Some(&b'.') || text == END.as_bytes()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn requests_parse_case_insensitively() {
        assert_eq!(parse("status"), Ok(Request::Control(Control::Status)));
        assert_eq!(parse("  HOLD "), Ok(Request::Control(Control::Hold)));
        assert_eq!(
            parse("override 50"),
            Ok(Request::Control(Control::Override(50.0)))
        );
        assert_eq!(
            parse("INPUT D3 1"),
            Ok(Request::Control(Control::Input {
                input: Input::Digital(3),
                value: 1.0
            }))
        );
        assert_eq!(
            parse("input a0 -2.5"),
            Ok(Request::Control(Control::Input {
                input: Input::Analog(0),
                value: -2.5
            }))
        );
        for bad in [
            "INPUT D3 2",
            "INPUT X1 0",
            "INPUT D70000 1",
            "INPUT D1",
            "INPUT A1 nan",
        ] {
            assert!(parse(bad).is_err(), "{bad}");
        }
        assert_eq!(
            parse("OVERRIDE 200"),
            Ok(Request::Control(Control::Override(200.0)))
        );
        assert_eq!(
            parse("OVERRIDE 0.5"),
            Ok(Request::Control(Control::Override(0.5)))
        );
        assert_eq!(
            parse("PROGRAM part-1 fanuc"),
            Ok(Request::Program {
                name: "part-1".into(),
                dialect: Some(Dialect::Fanuc)
            })
        );
    }

    #[test]
    fn absurd_and_malformed_requests_are_refused() {
        for (line, code) in [
            ("OVERRIDE 201", "bad-value"),
            ("OVERRIDE -1", "bad-value"),
            ("OVERRIDE NaN", "bad-value"),
            ("OVERRIDE inf", "bad-value"),
            ("OVERRIDE 1e2", "bad-value"),
            ("OVERRIDE", "malformed"),
            ("HOLD now", "malformed"),
            ("", "malformed"),
            ("FLY", "unknown-command"),
            ("PROGRAM", "malformed"),
            ("PROGRAM a b c", "malformed"),
            ("PROGRAM x klingon", "bad-value"),
        ] {
            assert_eq!(parse(line).map_err(|r| r.code), Err(code), "{line}");
        }
        let long = "x".repeat(MAX_NAME_BYTES + 1);
        assert!(parse(&format!("PROGRAM {long}")).is_err());
    }

    #[test]
    fn replies_are_one_line() {
        assert_eq!(ok("a\nb"), "OK a b\n");
        assert_eq!(err(&Refusal::new("malformed", "x")), "ERR malformed x\n");
        assert!(needs_dot(b"END\n") && needs_dot(b"END\r\n") && needs_dot(b".5\n"));
        assert!(!needs_dot(b"ENDX\n") && !needs_dot(b"G1 X1\n"));
    }
}
