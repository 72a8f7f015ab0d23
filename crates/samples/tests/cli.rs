//! The `contour-samples` command line: a report read by a reader that stops early does not
//! fail the command, and an unwritable output file is an I/O error (exit 1, no usage), not a
//! usage error (exit 2).

use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_contour-samples");

#[test]
fn a_closed_stdout_leaves_the_files_written_and_the_exit_clean() {
    let dir = std::env::temp_dir().join(format!("contour-samples-cli-{}", std::process::id()));
    let out = dir.join("case.ngc");
    let mut child = Command::new(BIN)
        .args(["campaign", out.to_str().unwrap(), "--seed", "1"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The reader goes before a line is read.
    drop(child.stdout.take());
    let result = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(result.status.success(), "{:?}: {stderr}", result.status);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(std::fs::metadata(&out).unwrap().len() > 0);
    assert!(std::fs::metadata(dir.join("case.toml")).unwrap().len() > 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unwritable_output_is_an_io_error() {
    let result = Command::new(BIN)
        .args([
            "dense",
            "/proc/contour-samples-cannot-write/d.ngc",
            "--blocks",
            "10",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(1), "{stderr}");
    assert!(stderr.starts_with("contour-samples: /proc/"), "{stderr}");
    assert!(!stderr.contains("usage:"), "{stderr}");
}
