//! What the subcommands read a program with: the options that choose the machine and the
//! dialect, the machine file (or the built-in machine), and the program opened on it.

use crate::progress::{Bar, Tracked, Unit};
use contour_gcode::Dialect;
use contour_gcode::program::{DETECT_BYTES, Program, detect};
use contour_machine::Machine;
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

/// The dialect asked for on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DialectChoice {
    /// Detected from the program's first bytes.
    #[default]
    Auto,
    /// LinuxCNC (RS274/NGC).
    #[value(name = "linuxcnc", alias = "rs274", alias = "ngc")]
    LinuxCnc,
    /// Fanuc.
    Fanuc,
    /// Siemens SINUMERIK.
    #[value(alias = "sinumerik")]
    Siemens,
}

impl DialectChoice {
    /// The dialect, `None` for detection.
    pub fn dialect(self) -> Option<Dialect> {
        match self {
            DialectChoice::Auto => None,
            DialectChoice::LinuxCnc => Some(Dialect::LinuxCnc),
            DialectChoice::Fanuc => Some(Dialect::Fanuc),
            DialectChoice::Siemens => Some(Dialect::Siemens),
        }
    }

    /// The name on the command line (and in the daemon protocol).
    pub fn name(self) -> &'static str {
        self.dialect().map_or("auto", Dialect::name)
    }
}

/// `--dialect`, as every command that takes G-code has it.
#[derive(clap::Args, Clone, Copy)]
pub struct DialectArg {
    /// Dialect: auto, linuxcnc, fanuc or siemens.
    #[arg(
        long = "dialect",
        value_name = "DIALECT",
        value_enum,
        default_value_t,
        ignore_case = true,
        hide_possible_values = true
    )]
    pub choice: DialectChoice,
}

/// Options shared by commands that read programs.
#[derive(clap::Args, Clone)]
pub struct ProgramArgs {
    #[command(flatten)]
    pub dialect: DialectArg,
    /// Machine description (TOML); the built-in default machine when left out.
    #[arg(long)]
    pub machine: Option<PathBuf>,
    /// Treat words that no code uses as errors.
    #[arg(long)]
    pub strict: bool,
    /// Skip lines that start with `/` (block-delete switch on).
    #[arg(long)]
    pub block_delete: bool,
}

/// Loads the machine file, or the built-in machine when there is none.
pub fn load_machine(path: Option<&PathBuf>) -> Result<Machine, String> {
    match path {
        Some(p) => Machine::load(p).map_err(|e| e.to_string()),
        None => Ok(Machine::builtin()),
    }
}

/// A program read from a file.
pub type Source = Program<BufReader<Tracked<File>>>;

impl ProgramArgs {
    /// The machine given with `--machine`, or the built-in one.
    pub fn machine(&self) -> Result<Machine, String> {
        load_machine(self.machine.as_ref())
    }

    /// `reader`'s program in `dialect` on `machine`, with `--strict` and `--block-delete`.
    pub fn program<R: BufRead>(
        &self,
        reader: R,
        dialect: Dialect,
        machine: &Machine,
    ) -> Program<R> {
        Program::new(reader, dialect, machine.interp_config())
            .strict(self.strict)
            .block_delete(self.block_delete)
    }

    /// Opens the program at `path` with the dialect asked for or detected; reading it moves
    /// a progress bar (see [`crate::progress`]).
    pub fn open(&self, path: &Path, machine: &Machine) -> Result<(Source, Dialect), String> {
        let file = File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let len = file.metadata().map_or(0, |m| m.len());
        let file = Tracked::new(
            file,
            Bar::new(len, &path.display().to_string(), Unit::Bytes),
        );
        let mut reader = BufReader::with_capacity(DETECT_BYTES, file);
        let dialect = match self.dialect.choice.dialect() {
            Some(d) => d,
            None => detect(&mut reader).map_err(|e| format!("{}: {e}", path.display()))?,
        };
        Ok((self.program(reader, dialect, machine), dialect))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::ValueEnum;

    /// The command line takes every name and alias the dialect has (as the daemon protocol
    /// does), in any case, and nothing else.
    #[test]
    fn the_dialect_names_and_aliases_are_those_of_the_gcode_crate() {
        for name in [
            "linuxcnc",
            "LinuxCNC",
            "rs274",
            "ngc",
            "fanuc",
            "FANUC",
            "siemens",
            "Sinumerik",
        ] {
            let choice = DialectChoice::from_str(name, true).unwrap();
            assert_eq!(choice.dialect(), Dialect::from_name(name), "{name}");
            assert_eq!(
                Some(choice.name()),
                Dialect::from_name(name).map(Dialect::name)
            );
        }
        assert_eq!(
            DialectChoice::from_str("AUTO", true),
            Ok(DialectChoice::Auto)
        );
        assert_eq!(DialectChoice::Auto.name(), "auto");
        for bad in ["heidenhain", "", "linux cnc"] {
            assert!(DialectChoice::from_str(bad, true).is_err(), "{bad}");
        }
    }
}
