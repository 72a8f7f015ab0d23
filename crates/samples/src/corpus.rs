//! Where the shared corpus of real G-code programs is, for the tests that run it.

use std::path::{Path, PathBuf};

/// The corpus directory: `$CONTOUR_CORPUS` if set (a relative path is taken from the workspace
/// root), else `shared/gcode-corpus` beside the repository. `None`, with a message on stderr,
/// when it is missing: the caller skips (`.ci/run` requires the corpus).
pub fn shared_corpus() -> Option<PathBuf> {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .expect("crates/samples lies two levels below the workspace root");
    let dir = match std::env::var_os("CONTOUR_CORPUS") {
        Some(dir) if !dir.is_empty() => workspace.join(dir),
        _ => workspace.parent()?.join("shared/gcode-corpus"),
    };
    if dir.is_dir() {
        return Some(dir);
    }
    eprintln!(
        "corpus: {} is missing (set CONTOUR_CORPUS): skipped",
        dir.display()
    );
    None
}
