//! Shared by the planner's integration tests: the built-in machine and its limits, the sample
//! programs, and G-code to a path. (Not every test file uses every helper.)
#![allow(dead_code)]

use contour_gcode::command::Command;
use contour_gcode::config::InterpConfig;
use contour_gcode::{Output, Program};
use contour_plan::ceiling::{DynamicsTable, MachineLimits};
use contour_plan::{Limits, Path};

/// The interpolation period of the built-in machine, s.
pub const PERIOD: f64 = 125e-6;

/// The built-in machine: its limits, no DYN factors, its period, a 1 µm chord error.
pub fn machine() -> MachineLimits {
    MachineLimits {
        limits: limits(),
        dynamics: DynamicsTable::default(),
        period_s: PERIOD,
        chord_mm: 0.001,
    }
}

/// The built-in machine's X, Y, Z limits (no rotary axes).
pub fn limits() -> Limits {
    Limits {
        velocity: [500.0, 500.0, 500.0, 0.0, 0.0, 0.0],
        rapid: [500.0, 500.0, 500.0, 0.0, 0.0, 0.0],
        acceleration: [5000.0, 5000.0, 5000.0, 0.0, 0.0, 0.0],
        jerk: [100_000.0, 100_000.0, 100_000.0, 0.0, 0.0, 0.0],
    }
}

/// The checked-in sample programs (`gcode-samples/`, without the README and subfolders).
pub fn sample_programs() -> Vec<std::path::PathBuf> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../gcode-samples");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|e| e != "md"))
        .collect();
    files.sort();
    assert!(files.len() >= 11, "samples missing in {dir}");
    files
}

/// The program's moves as a path (dialect detected).
pub fn programmed(text: &[u8]) -> Path {
    let dialect = contour_gcode::dialect::detect(text);
    let mut path = Path::default();
    for o in Program::new(text, dialect, InterpConfig::default()) {
        if let Output::Command(Command::Move(m)) = o {
            path.push(&m, 0.028).unwrap();
        }
    }
    path
}
