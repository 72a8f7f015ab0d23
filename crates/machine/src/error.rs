//! The error type of the loader.

use std::fmt;

/// What went wrong while loading a machine description.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The file could not be read.
    Io,
    /// The text is not valid TOML (includes duplicate keys).
    Syntax,
    /// A key that the schema does not know.
    UnknownKey,
    /// A value of the wrong TOML type, e.g. a string where a number belongs.
    WrongType,
    /// A value of the right type that breaks a range or consistency rule, or a missing
    /// required key.
    Invalid,
}

/// An error loading a machine description, naming the source, the key path and,
/// where known, the line and column of the offending key or value.
///
/// Displays as e.g.
/// `machine.toml:7:1: key 'axes.x.max_jerk_mm_s3': must be a positive finite number, got -5`
/// or `machine.toml:6:1: unknown key 'axes.x.max_acel' (did you mean 'max_acceleration_mm_s2'?)`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MachineError {
    source_name: String,
    line_col: Option<(usize, usize)>,
    kind: ErrorKind,
    key: Option<String>,
    detail: String,
}

impl MachineError {
    /// A new error; `detail` is the message without the source, location and key.
    pub(crate) fn new(
        source_name: &str,
        line_col: Option<(usize, usize)>,
        kind: ErrorKind,
        key: Option<String>,
        detail: String,
    ) -> MachineError {
        MachineError {
            source_name: source_name.to_owned(),
            line_col,
            kind,
            key,
            detail,
        }
    }

    /// The file name or other source label given to the loader.
    pub fn source_name(&self) -> &str {
        &self.source_name
    }

    /// 1-based line and column of the offending key or value, when known.
    pub fn line_col(&self) -> Option<(usize, usize)> {
        self.line_col
    }

    /// The kind of error.
    pub fn kind(&self) -> ErrorKind {
        self.kind
    }

    /// The dotted key path, e.g. `axes.x.max_jerk_mm_s3` or `tools[1].number`, when known.
    pub fn key(&self) -> Option<&str> {
        self.key.as_deref()
    }

    /// The message without source, location and key: for unknown keys the hint
    /// ("did you mean ...?" or the list of valid keys), otherwise what is wrong.
    pub fn detail(&self) -> &str {
        &self.detail
    }
}

impl fmt::Display for MachineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.source_name)?;
        if let Some((line, col)) = self.line_col {
            write!(f, ":{line}:{col}")?;
        }
        f.write_str(": ")?;
        match (&self.kind, &self.key) {
            (ErrorKind::UnknownKey, Some(key)) => {
                write!(f, "unknown key '{key}' ({})", self.detail)
            }
            (_, Some(key)) => write!(f, "key '{key}': {}", self.detail),
            (_, None) => f.write_str(&self.detail),
        }
    }
}

impl std::error::Error for MachineError {}
