//! Shared by the workspace tests: the `contour` binary and its runs, scratch files, traces,
//! and the sample programs. (Not every test file uses every helper.)
#![allow(dead_code)]

use contour::trace::{Trace, read_trace};
use std::io::BufReader;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `contour` binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_contour");

/// What a run of `contour` printed, and its exit code (-1 when a signal ended it).
pub struct Ran {
    /// The exit code.
    pub code: i32,
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
}

impl From<Output> for Ran {
    fn from(out: Output) -> Ran {
        Ran {
            code: out.status.code().unwrap_or(-1),
            stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
            stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        }
    }
}

/// Runs `contour ARGS...` in the workspace root and waits for it.
pub fn contour(args: &[&str]) -> Ran {
    Command::new(BIN)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run contour")
        .into()
}

/// A path for the scratch file `name`, in a directory of this test process.
pub fn temp(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("contour-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name).to_string_lossy().into_owned()
}

/// Writes the scratch file `name` (see [`temp`]) and returns its path.
pub fn write(name: &str, text: &[u8]) -> String {
    let p = temp(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The one JSON object `text` holds.
pub fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text.trim()).unwrap_or_else(|e| panic!("{e}: {text}"))
}

/// The trace CSV at `path` (`contour simulate --trace`, `contour axis-sim --trace`).
pub fn trace(path: &str) -> Trace {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    read_trace(BufReader::new(file)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The G-code programs (`.ngc`, `.nc`, `.mpf`) directly in `dir`, sorted.
pub fn programs_in(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.is_file()
                && matches!(
                    p.extension().and_then(|e| e.to_str()),
                    Some("ngc" | "nc" | "mpf")
                )
        })
        .collect();
    files.sort();
    files
}
