//! Shared by the planner's integration tests: the built-in machine and its limits, the sample
//! programs, and G-code to a path. (Not every test file uses every helper.)
#![allow(dead_code)]

use contour_gcode::command::Command;
use contour_gcode::config::InterpConfig;
use contour_gcode::{Output, Program};
use contour_plan::ceiling::{DynamicsTable, MachineLimits};
use contour_plan::lookahead::Planner;
use contour_plan::offline::{Builder, Input, sample};
use contour_plan::{Limits, Path, Piece};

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

/// The low-jerk machine's X, Y, Z limits: X, Y 250 mm/s, 2000 mm/s², 50 000 mm/s³; Z 150 mm/s,
/// 1500 mm/s², 30 000 mm/s³.
pub fn low_jerk_limits() -> Limits {
    let (xy, z) = ([250.0, 2000.0, 50_000.0], [150.0, 1500.0, 30_000.0]);
    let axes = |k: usize| [xy[k], xy[k], z[k], 0.0, 0.0, 0.0];
    Limits {
        velocity: axes(0),
        rapid: axes(0),
        acceleration: axes(1),
        jerk: axes(2),
    }
}

/// The low-jerk machine: [`low_jerk_limits`], no DYN factors, the built-in machine's period
/// and chord error.
pub fn low_jerk_machine() -> MachineLimits {
    MachineLimits {
        limits: low_jerk_limits(),
        ..machine()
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

/// The planner inputs of `text` (dialect detected; no error diagnostics allowed), every
/// corner the tolerance allows blended.
pub fn inputs(text: &[u8]) -> Vec<Input> {
    built(text, Builder::default())
}

/// The planner inputs of `text` as the commands build them for the built-in machine: corners
/// blended only where that is faster than stopping.
pub fn machine_inputs(text: &[u8]) -> Vec<Input> {
    built(text, Builder::for_machine(machine()))
}

/// [`machine_inputs`] with every move under BRISK (acceleration-limited), as if programmed so.
pub fn brisk_machine_inputs(text: &[u8]) -> Vec<Input> {
    let dialect = contour_gcode::dialect::detect(text);
    let mut b = Builder::for_machine(machine());
    for o in Program::new(text, dialect, InterpConfig::default()) {
        match o {
            Output::Command(mut c) => {
                if let Command::Move(m) = &mut c {
                    m.modes.soft = false;
                }
                b.command(&c, 0.028).unwrap()
            }
            Output::Diagnostic(d) => assert!(!d.is_error(), "{d}"),
        }
    }
    b.finish().1
}

fn built(text: &[u8], mut b: Builder) -> Vec<Input> {
    let dialect = contour_gcode::dialect::detect(text);
    for o in Program::new(text, dialect, InterpConfig::default()) {
        match o {
            Output::Command(c) => b.command(&c, 0.028).unwrap(),
            Output::Diagnostic(d) => assert!(!d.is_error(), "{d}"),
        }
    }
    b.finish().1
}

/// A planner loaded with `text`'s moves (one 1000-segment window, finished), and the path.
pub fn loaded(text: &[u8]) -> (Planner, Path) {
    let path = programmed(text);
    let mut p = Planner::new(machine(), 1000);
    for s in &path.segments {
        p.push_segment(s.clone()).unwrap();
    }
    p.finish();
    (p, path)
}

/// Pulls pieces until the plan reaches `t_s`; false when it ended before.
pub fn pull_until(p: &mut Planner, out: &mut Vec<Piece>, t_s: f64) -> bool {
    while out.last().is_none_or(|q| q.t1_s < t_s) {
        match p.next_piece() {
            Some(q) => out.push(q),
            None => return false,
        }
    }
    true
}

/// Pulls every piece left.
pub fn pull_all(p: &mut Planner, out: &mut Vec<Piece>) {
    while let Some(q) = p.next_piece() {
        out.push(q);
    }
}

/// Samples all pieces at k·T: (positions, speeds).
pub fn samples(pieces: &[Piece]) -> (Vec<[f64; 6]>, Vec<f64>) {
    let n = (pieces.last().unwrap().t1_s / PERIOD).ceil() as u64 + 1;
    let mut cursor = 0;
    (0..n)
        .map(|k| {
            let s = sample(pieces, k, PERIOD, &mut cursor).unwrap();
            (s.position, s.speed_mm_s)
        })
        .unzip()
}
