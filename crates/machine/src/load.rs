//! Reading a machine file: TOML parse, schema check, validation, and error reporting.

use std::path::Path;

use serde::Deserialize;
use toml::de::DeTable;

use crate::error::{ErrorKind, MachineError};
use crate::locate::{Locator, line_col};
use crate::machine::Machine;
use crate::raw::RawMachine;
use crate::suggest::nearest;
use crate::validate;

impl Machine {
    /// Parses and validates a machine description.
    ///
    /// `source_name` labels the text in error messages (usually the file name).
    /// Keys left out take the documented defaults (the machine-file reference in the
    /// repository's README); unknown keys, wrong types and out-of-range values are errors
    /// naming the key path.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Machine, MachineError> {
        let document = DeTable::parse(text).map_err(|e| syntax_error(text, source_name, &e))?;
        let locator = Locator::new(document.get_ref());
        let raw = RawMachine::deserialize(toml::de::Deserializer::from(document.clone()))
            .map_err(|e| schema_error(text, source_name, &locator, &e))?;
        validate::machine(raw).map_err(|problem| {
            let at = locator
                .span_of(&problem.path)
                .map(|s| line_col(text, s.start));
            MachineError::new(
                source_name,
                at,
                ErrorKind::Invalid,
                Some(problem.path.to_string()),
                problem.detail,
            )
        })
    }

    /// Reads, parses and validates a machine file; errors are labelled with the path.
    /// Relative `gcode.subroutine_path` entries are taken relative to the file's directory.
    pub fn load(path: impl AsRef<Path>) -> Result<Machine, MachineError> {
        let path = path.as_ref();
        let source_name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| {
            MachineError::new(
                &source_name,
                None,
                ErrorKind::Io,
                None,
                format!("cannot read file: {e}"),
            )
        })?;
        let mut machine = Machine::from_toml_str(&text, &source_name)?;
        let dir = path.parent().unwrap_or(Path::new(""));
        for p in &mut machine.gcode.subroutine_path {
            if p.is_relative() {
                *p = dir.join(&*p);
            }
        }
        Ok(machine)
    }
}

/// A TOML syntax error; a duplicate key is named (the document has no paths yet).
fn syntax_error(text: &str, source_name: &str, error: &toml::de::Error) -> MachineError {
    let span = error.span();
    let at = span.as_ref().map(|s| line_col(text, s.start));
    let mut detail = first_line(error.message());
    let snippet = span
        .and_then(|s| text.get(s))
        .map(str::trim)
        .unwrap_or_default();
    if detail == "duplicate key" && !snippet.is_empty() {
        detail = format!("duplicate key '{snippet}'");
    }
    MachineError::new(source_name, at, ErrorKind::Syntax, None, detail)
}

/// Turns a serde error (unknown key, wrong type) into a [`MachineError`] with the key path.
fn schema_error(
    text: &str,
    source_name: &str,
    locator: &Locator<'_>,
    error: &toml::de::Error,
) -> MachineError {
    let message = first_line(error.message());
    let span = error.span();
    let at = span.as_ref().map(|s| line_col(text, s.start));
    let path = span.as_ref().and_then(|s| locator.path_at(s));
    let key = path.as_ref().map(ToString::to_string);

    if let Some(rest) = message.strip_prefix("unknown field ") {
        let mut names = backticked(rest);
        let unknown = if names.is_empty() {
            String::new()
        } else {
            names.remove(0)
        };
        let known: Vec<&str> = names.iter().map(String::as_str).collect();
        let hint = match nearest(&unknown, &known) {
            Some(best) => format!("did you mean '{best}'?"),
            None if known.is_empty() => "this table takes no keys".to_owned(),
            None => format!("expected one of {}", quoted_list(&known)),
        };
        let key = key.or(Some(unknown));
        return MachineError::new(source_name, at, ErrorKind::UnknownKey, key, hint);
    }
    if let Some(rest) = message.strip_prefix("invalid type: ") {
        let detail = match rest.rsplit_once(", expected ") {
            Some((found, expected)) => {
                let found = match found {
                    "map" => "a table",
                    "sequence" => "an array",
                    other => other,
                };
                format!(
                    "wrong type: expected {}, got {found}",
                    describe_expected(expected)
                )
            }
            None => format!("wrong type: {rest}"),
        };
        return MachineError::new(source_name, at, ErrorKind::WrongType, key, detail);
    }
    MachineError::new(source_name, at, ErrorKind::Invalid, key, message)
}

/// Serde's name for the expected type, in the file's terms.
fn describe_expected(expected: &str) -> String {
    match expected {
        "f64" => "a number".to_owned(),
        "i64" => "an integer".to_owned(),
        "a sequence" => "an array".to_owned(),
        other if other.starts_with("struct ") => "a table".to_owned(),
        other => other.to_owned(),
    }
}

/// The `` `quoted` `` words of a serde message, in order.
fn backticked(text: &str) -> Vec<String> {
    text.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_owned)
        .collect()
}

fn quoted_list(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("'{n}'"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn first_line(message: &str) -> String {
    message.lines().next().unwrap_or_default().trim().to_owned()
}
