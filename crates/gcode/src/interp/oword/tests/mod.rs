//! Tests of O-word control flow and Fanuc subprograms, through whole programs.

mod control;
mod errors;
mod fanuc;
mod siemens;
mod siemens_errors;
mod sub;

use crate::command::{Command, Move};
use crate::config::InterpConfig;
use crate::diag::{Code, Diagnostic};
use crate::dialect::Dialect;
use crate::program::{Output, Program};
use std::string::String;
use std::string::ToString;
use std::vec::Vec;

/// A program's commands and diagnostics (program-end warnings left out).
pub(super) struct Run {
    pub(super) commands: Vec<Command>,
    pub(super) diags: Vec<Diagnostic>,
}

impl Run {
    /// The moves' end X values.
    pub(super) fn xs(&self) -> Vec<f64> {
        self.moves().iter().map(|m| m.end[0]).collect()
    }

    /// The moves' source lines.
    pub(super) fn lines(&self) -> Vec<u32> {
        self.moves().iter().map(|m| m.line).collect()
    }

    pub(super) fn moves(&self) -> Vec<&Move> {
        self.commands
            .iter()
            .filter_map(|c| match c {
                Command::Move(m) => Some(m),
                _ => None,
            })
            .collect()
    }

    /// The errors as `(line, code)`.
    pub(super) fn errors(&self) -> Vec<(u32, Code)> {
        self.diags
            .iter()
            .filter(|d| d.is_error())
            .map(|d| (d.span.line, d.code))
            .collect()
    }
}

pub(super) fn run_with(d: Dialect, src: &str, config: InterpConfig) -> Run {
    let mut r = Run {
        commands: Vec::new(),
        diags: Vec::new(),
    };
    for o in Program::new(src.as_bytes(), d, config) {
        match o {
            Output::Command(c) => r.commands.push(c),
            Output::Diagnostic(x) if x.code == Code::ProgramEnd => {}
            Output::Diagnostic(x) => r.diags.push(x),
        }
    }
    r
}

/// Runs a LinuxCNC program.
pub(super) fn run(src: &str) -> Run {
    run_with(Dialect::LinuxCnc, src, InterpConfig::default())
}

/// Runs a Siemens program that must give no diagnostics.
pub(super) fn siemens_ok(src: &str) -> Run {
    let r = run_with(Dialect::Siemens, src, InterpConfig::default());
    let text: Vec<String> = r.diags.iter().map(ToString::to_string).collect();
    assert!(r.diags.is_empty(), "{text:#?}");
    r
}

/// The errors of a Siemens program as `(line, column, code)`.
pub(super) fn siemens_errors(src: &str) -> Vec<(u32, u32, Code)> {
    run_with(Dialect::Siemens, src, InterpConfig::default())
        .diags
        .iter()
        .filter(|d| d.is_error())
        .map(|d| (d.span.line, d.span.col, d.code))
        .collect()
}

/// Runs a LinuxCNC program that must give no diagnostics.
pub(super) fn ok(src: &str) -> Run {
    let r = run(src);
    let text: Vec<String> = r.diags.iter().map(ToString::to_string).collect();
    assert!(r.diags.is_empty(), "{text:#?}");
    r
}

/// The first error of a LinuxCNC program as `(line, code)`, with its message.
pub(super) fn first_error(src: &str) -> (u32, Code, String) {
    let r = run(src);
    let d = r
        .diags
        .iter()
        .find(|d| d.is_error())
        .unwrap_or_else(|| panic!("no error in {src}"));
    (d.span.line, d.code, d.message.clone())
}
