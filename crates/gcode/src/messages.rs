//! `Display` and `Error` for the parser's public errors ([`NumberError`], [`ParseError`]) and
//! `Error` for [`Diagnostic`] (its `Display` is in `diag`).

use crate::diag::Diagnostic;
use crate::number::NumberError;
use crate::parse::ParseError;
use core::fmt;

impl fmt::Display for NumberError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            NumberError::NoDigits => "expected a number",
            NumberError::OutOfRange => "the number is out of range",
        })
    }
}

impl core::error::Error for NumberError {}

impl fmt::Display for ParseError {
    /// `col N: error[CODE]: message` (1-based column of the byte offset).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "col {}: error[{}]: {}",
            self.offset + 1,
            self.code.as_str(),
            self.message
        )
    }
}

impl core::error::Error for ParseError {}

impl core::error::Error for Diagnostic {}
