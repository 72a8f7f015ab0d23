//! Shared by the workspace tests that walk the sample programs.

use std::path::{Path, PathBuf};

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
