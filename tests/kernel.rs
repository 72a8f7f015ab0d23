//! The embedding kernel plans exactly as `contour simulate`: its trace, written with
//! `write_trace_row` over `Kernel::motion_cycles`, equals `contour simulate --trace` byte for
//! byte on every program of `gcode-samples/`, on the built-in machine and on
//! `small-router.toml`; and a program with an error stops with the error's line.

mod common;

use common::programs_in;
use contour::machine::Machine;
use contour::{Kernel, KernelError, trace_header, write_trace_row};
use std::path::{Path, PathBuf};
use std::process::Command;

fn samples() -> Vec<PathBuf> {
    let files = programs_in(Path::new("gcode-samples"));
    assert!(files.len() >= 10, "the samples are there");
    files
}

/// The trace through the kernel, its ring holding `capacity` pieces.
fn kernel_trace(file: &Path, machine: &Machine, capacity: usize) -> Result<String, KernelError> {
    let (mut kernel, mut cycle) = Kernel::new(machine, capacity)?;
    kernel.push_program(std::fs::read(file).unwrap(), None)?;
    kernel.finish();
    let rotary = kernel.has_rotary_axes();
    let mut trace = String::from(trace_header(rotary));
    let mut k = 0;
    loop {
        kernel.plan_ahead()?;
        if kernel.motion_cycles().is_some_and(|n| k >= n) {
            return Ok(trace);
        }
        let out = cycle.step(k);
        write_trace_row(&mut trace, k as f64 * cycle.period_s(), &out.sample, rotary).unwrap();
        k += 1;
    }
}

fn simulate_trace(file: &Path, machine: Option<&str>) -> String {
    let out = std::env::temp_dir().join(format!(
        "contour-kernel-{}-{}.csv",
        std::process::id(),
        file.file_name().unwrap().to_string_lossy()
    ));
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_contour"));
    cmd.args(["simulate", "--quiet", "--trace"])
        .arg(&out)
        .arg(file);
    if let Some(m) = machine {
        cmd.args(["--machine", m]);
    }
    let status = cmd.status().unwrap();
    assert!(status.success(), "simulate {}", file.display());
    let text = std::fs::read_to_string(&out).unwrap();
    let _ = std::fs::remove_file(&out);
    text
}

#[test]
fn the_kernel_traces_every_sample_as_contour_simulate_does() {
    let router = "gcode-samples/machines/small-router.toml";
    for (machine, name) in [
        (Machine::builtin(), None),
        (Machine::load(router).unwrap(), Some(router)),
    ] {
        for file in samples() {
            let want = simulate_trace(&file, name);
            let got = kernel_trace(&file, &machine, 64).unwrap();
            assert!(want.lines().count() > 100, "{} has motion", file.display());
            if got != want {
                let line = got.lines().zip(want.lines()).position(|(a, b)| a != b);
                panic!(
                    "{} on {name:?}: traces differ (kernel {} lines, simulate {}), first at {line:?}",
                    file.display(),
                    got.lines().count(),
                    want.lines().count()
                );
            }
        }
    }
}

#[test]
fn a_small_ring_plans_the_same() {
    // A cycle may pass several pieces shorter than a period: a ring of 4 is enough when it
    // is topped up every cycle.
    let file = Path::new("gcode-samples/pocket-arcs.ngc");
    let m = Machine::builtin();
    let small = kernel_trace(file, &m, 4).unwrap();
    assert!(
        small == kernel_trace(file, &m, 512).unwrap(),
        "the traces differ"
    );
}

#[test]
fn a_bad_program_stops_with_the_line_of_its_error() {
    let m = Machine::builtin();
    let err = kernel_trace(Path::new("gcode-samples/bad/arc-radius.ngc"), &m, 16).unwrap_err();
    let KernelError::Program(d) = &err else {
        panic!("{err}");
    };
    assert!(
        err.to_string()
            .starts_with(&format!("program: {}:", d.span.line))
    );
}
