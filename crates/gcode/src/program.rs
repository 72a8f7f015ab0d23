//! A whole program read from a `BufRead`: the [`Runner`] over a [`LineReader`], with
//! subroutine files found on the configured subroutine path.

use crate::command::Axes;
use crate::config::InterpConfig;
use crate::dialect::{self, Dialect};
use crate::interp::Interpreter;
use crate::reader::LineReader;
use crate::runner::{LineSource, Runner, SourceLine, SubFile};
use std::format;
use std::io::{self, BufRead, Read};
use std::path::PathBuf;
use std::string::{String, ToString};
use std::vec::Vec;

pub use crate::runner::Output;

/// Bytes looked at to detect the dialect.
pub const DETECT_BYTES: usize = 64 * 1024;

/// Largest subroutine file read, bytes.
pub const MAX_SUBROUTINE_FILE: u64 = 64 << 20;

/// Detects the dialect from the start of `input` without consuming it.
///
/// Looks at what the reader has buffered (use a `BufReader` of at least
/// [`DETECT_BYTES`] capacity to see that much).
pub fn detect<R: BufRead>(input: &mut R) -> io::Result<Dialect> {
    let head = input.fill_buf()?;
    Ok(dialect::detect(&head[..head.len().min(DETECT_BYTES)]))
}

/// Reads, parses and interprets a program block by block.
#[derive(Debug)]
pub struct Program<R> {
    runner: Runner<Input<R>>,
}

/// The program's lines and the subroutine path.
#[derive(Debug)]
struct Input<R> {
    reader: LineReader<R>,
    path: Vec<PathBuf>,
}

impl<R: BufRead> LineSource for Input<R> {
    fn next_line(&mut self) -> Result<Option<SourceLine<'_>>, String> {
        match self.reader.next_line() {
            Ok(Some(l)) => Ok(Some(SourceLine {
                text: l.text,
                number: l.number,
                start: l.start,
                too_long: l.too_long,
            })),
            Ok(None) => Ok(None),
            Err(e) => Err(format!("read error: {e}")),
        }
    }

    /// `name.ngc` in the first directory of the path that has it; a name with anything but
    /// lower-case letters, digits, `-` and `_` has no file.
    fn subroutine_file(&mut self, name: &str) -> Result<Option<SubFile>, String> {
        let valid = !name.is_empty()
            && name
                .bytes()
                .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-' || b == b'_');
        if !valid {
            return Ok(None);
        }
        for dir in &self.path {
            let path = dir.join(format!("{name}.ngc"));
            match read_sub(&path) {
                Ok(file) => return Ok(Some(file)),
                Err(e) if e.kind() == io::ErrorKind::NotFound => continue,
                Err(e) => return Err(format!("{}: {e}", path.display())),
            }
        }
        Ok(None)
    }

    /// `NAME.SPF`, else `NAME.MPF`, the file name in any case, in the first directory of the
    /// path that has one; a name with anything but letters, digits and `_` has no file.
    fn subprogram_file(&mut self, name: &str) -> Result<Option<SubFile>, String> {
        let valid =
            !name.is_empty() && name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_');
        if !valid {
            return Ok(None);
        }
        for dir in &self.path {
            let Ok(entries) = std::fs::read_dir(dir) else {
                continue;
            };
            let mut names: Vec<PathBuf> =
                entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
            names.sort();
            for ext in ["SPF", "MPF"] {
                let wanted = format!("{name}.{ext}");
                let hit = names.iter().find(|p| {
                    p.file_name()
                        .and_then(|n| n.to_str())
                        .is_some_and(|n| n.eq_ignore_ascii_case(&wanted))
                });
                if let Some(path) = hit {
                    return read_sub(path)
                        .map(Some)
                        .map_err(|e| format!("{}: {e}", path.display()));
                }
            }
        }
        Ok(None)
    }
}

/// Reads a subroutine file of at most [`MAX_SUBROUTINE_FILE`] bytes.
fn read_sub(path: &std::path::Path) -> io::Result<SubFile> {
    let file = std::fs::File::open(path)?;
    let mut text = Vec::new();
    file.take(MAX_SUBROUTINE_FILE + 1).read_to_end(&mut text)?;
    if text.len() as u64 > MAX_SUBROUTINE_FILE {
        return Err(io::Error::other(format!(
            "longer than {MAX_SUBROUTINE_FILE} bytes"
        )));
    }
    Ok(SubFile {
        path: path.display().to_string(),
        text,
    })
}

impl<R: BufRead> Program<R> {
    /// A program in `dialect` on a machine described by `config`; subroutine files are looked
    /// up in `config.subroutine_path`.
    pub fn new(input: R, dialect: Dialect, config: InterpConfig) -> Self {
        let path = config.subroutine_path.iter().map(PathBuf::from).collect();
        let input = Input {
            reader: LineReader::new(input),
            path,
        };
        Program {
            runner: Runner::new(input, dialect, config),
        }
    }

    /// Unused words become errors.
    pub fn strict(mut self, strict: bool) -> Self {
        self.runner = self.runner.strict(strict);
        self
    }

    /// Turns the interpreter's fast path for plain straight moves on or off (for tests).
    pub fn fast_path(mut self, on: bool) -> Self {
        self.runner = self.runner.fast_path(on);
        self
    }

    /// With the block-delete switch on, lines starting with `/` are skipped.
    pub fn block_delete(mut self, on: bool) -> Self {
        self.runner = self.runner.block_delete(on);
        self
    }

    /// Starts at `pos` (machine coordinates) instead of the origin: where the machine stands
    /// when the program begins (the daemon runs programs one after another).
    pub fn start_at(mut self, pos: Axes) -> Self {
        self.runner = self.runner.start_at(pos);
        self
    }

    /// The interpreter (position, parameters).
    pub fn interpreter(&self) -> &Interpreter {
        self.runner.interpreter()
    }
}

impl<R: BufRead> Iterator for Program<R> {
    type Item = Output;

    fn next(&mut self) -> Option<Output> {
        self.runner.next()
    }
}
