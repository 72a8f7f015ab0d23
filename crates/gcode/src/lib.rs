//! G-code front end of contour: a streaming lexer/parser built with nom, dialect detection
//! (LinuxCNC, Fanuc, Siemens), a modal interpreter that turns blocks into moves in absolute
//! machine millimetres, NURBS assembly, and diagnostics with exact source locations.
//!
//! ```
//! use contour_gcode::{Dialect, Program, Output, command::Command};
//! let src = b"G21 G90 G1 X10 Y5 F600\nG2 X20 Y5 I5 J0\nM2\n";
//! let mut moves = 0;
//! for item in Program::new(&src[..], Dialect::LinuxCnc, Default::default()) {
//!     match item {
//!         Output::Command(Command::Move(_)) => moves += 1,
//!         Output::Command(_) => {}
//!         Output::Diagnostic(d) => panic!("{d}"),
//!     }
//! }
//! assert_eq!(moves, 2);
//! ```
#![forbid(unsafe_code)]
#![no_std]

extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

pub mod block;
pub mod command;
pub mod config;
pub mod diag;
pub mod dialect;
pub mod interp;
mod messages;
pub mod number;
pub mod parse;
#[cfg(feature = "std")]
pub mod program;
#[cfg(feature = "std")]
pub mod reader;
pub mod runner;
pub mod statement;

pub use diag::{Code, Diagnostic, Severity, Span};
pub use dialect::Dialect;
pub use interp::Interpreter;
#[cfg(feature = "std")]
pub use program::Program;
pub use runner::{Output, Runner};
