//! `examples/c` (the C example over contour's C ABI, built and run by `examples/c/run.sh`)
//! writes exactly the trace of `contour simulate --trace`, byte for byte, for every program
//! of `gcode-samples/` on the built-in machine and on `small-router.toml`, in order or at the
//! machine period (`--realtime`); and fails, leaving no trace, where `simulate` fails.
//! Skipped, with a message, when there is no C compiler (`cc`, or `CC`).

mod common;

use common::programs_in;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const ROUTER: &str = "gcode-samples/machines/small-router.toml";

fn have_cc() -> bool {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let found = Command::new(&cc).arg("--version").output().is_ok();
    if !found {
        eprintln!("c_example: skipped: no C compiler ({cc}) to build examples/c");
    }
    found
}

/// The target directory of this build (`run.sh` builds the library there).
fn target_dir() -> PathBuf {
    let exe = Path::new(env!("CARGO_BIN_EXE_contour"));
    exe.parent().unwrap().parent().unwrap().to_path_buf()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("contour-c-example-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn c_example(file: &Path, out: &Path, extra: &[&str]) -> Output {
    Command::new("sh")
        .arg("examples/c/run.sh")
        .arg(file)
        .arg(out)
        .args(extra)
        .env("CARGO_TARGET_DIR", target_dir())
        .output()
        .unwrap()
}

fn simulate(file: &Path, out: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_contour"))
        .args(["simulate", "--quiet", "--trace"])
        .arg(out)
        .arg(file)
        .args(extra)
        .output()
        .unwrap()
}

/// Runs both on `file` and compares the traces; `false` when the C example reported starved
/// cycles (a loaded machine in `--realtime`), which makes the traces differ legitimately.
fn assert_same_trace(file: &Path, extra: &[&str], realtime: bool) -> bool {
    let name = file.file_name().unwrap().to_string_lossy();
    let (c_out, sim_out) = (
        scratch(&format!("{name}.c.csv")),
        scratch(&format!("{name}.sim.csv")),
    );
    let mut c_args = extra.to_vec();
    if realtime {
        c_args.push("--realtime");
    }
    let c = c_example(file, &c_out, &c_args);
    let stderr = String::from_utf8_lossy(&c.stderr);
    assert!(
        c.status.success(),
        "{name} {extra:?}: the C example failed: {stderr}"
    );
    assert!(
        simulate(file, &sim_out, extra).status.success(),
        "{name}: simulate failed"
    );
    if realtime && stderr.contains("starved") {
        eprintln!("c_example: {name}: the planning thread fell behind ({stderr}); not compared");
        return false;
    }
    let (got, want) = (
        std::fs::read(&c_out).unwrap(),
        std::fs::read(&sim_out).unwrap(),
    );
    assert!(want.len() > 1000, "{name} has motion");
    if got != want {
        let (g, w) = (
            String::from_utf8_lossy(&got),
            String::from_utf8_lossy(&want),
        );
        let line = g.lines().zip(w.lines()).position(|(a, b)| a != b);
        panic!(
            "{name} {extra:?}: traces differ ({} and {} lines), first at line {line:?}",
            g.lines().count(),
            w.lines().count()
        );
    }
    true
}

#[test]
fn the_c_example_writes_the_trace_of_contour_simulate_on_every_sample() {
    if !have_cc() {
        return;
    }
    let files = programs_in(Path::new("gcode-samples"));
    assert!(files.len() >= 10);
    for file in &files {
        assert_same_trace(file, &[], false);
        assert_same_trace(file, &["--machine", ROUTER], false);
    }
}

#[test]
fn the_c_example_fails_where_simulate_fails_and_leaves_no_trace() {
    if !have_cc() {
        return;
    }
    let mut failures = 0;
    for file in programs_in(Path::new("gcode-samples/bad")) {
        let name = file.display();
        if simulate(&file, &scratch("bad.sim.csv"), &[])
            .status
            .success()
        {
            // An error only under --strict (an unused word): a warning here.
            assert_same_trace(&file, &[], false);
            continue;
        }
        failures += 1;
        let out = scratch("bad.csv");
        let _ = std::fs::remove_file(&out);
        let c = c_example(&file, &out, &[]);
        let stderr = String::from_utf8_lossy(&c.stderr);
        assert_eq!(c.status.code(), Some(1), "{name}: {stderr}");
        assert!(!out.exists(), "{name}: no trace is left");
        assert!(stderr.contains(": error: "), "{name}: {stderr}");
    }
    assert!(failures > 40, "{failures} programs fail");
}

#[test]
fn the_c_example_at_the_machine_period_writes_the_same_trace() {
    if !have_cc() {
        return;
    }
    let file = scratch("short.ngc");
    std::fs::write(
        &file,
        "G21 G90 G17 G64 P0.01 F6000\nG1 X20\nG2 X30 Y10 I0 J10\nG1 Y25\nM2\n",
    )
    .unwrap();
    assert_same_trace(&file, &[], true);
}
