//! Shared by the optimum's tests: the machines, G-code to planner inputs, rest-to-rest
//! durations. (Not every test file uses every helper.)
#![allow(dead_code)]

use contour_gcode::config::InterpConfig;
use contour_gcode::{Output, Program};
use contour_plan::Limits;
use contour_plan::ceiling::{DynamicsTable, MachineLimits};
use contour_plan::offline::{Builder, Input};

/// The interpolation period of both machines, s.
pub const PERIOD: f64 = 125e-6;

/// The low-jerk machine: X, Y 250 mm/s, 2000 mm/s², 50 000 mm/s³; Z 150, 1500, 30 000.
pub fn low_jerk() -> MachineLimits {
    machine(Limits {
        velocity: [250.0, 250.0, 150.0, 0.0, 0.0, 0.0],
        rapid: [250.0, 250.0, 150.0, 0.0, 0.0, 0.0],
        acceleration: [2000.0, 2000.0, 1500.0, 0.0, 0.0, 0.0],
        jerk: [50_000.0, 50_000.0, 30_000.0, 0.0, 0.0, 0.0],
    })
}

/// The built-in machine: X, Y, Z 500 mm/s, 5000 mm/s², 100 000 mm/s³.
pub fn builtin() -> MachineLimits {
    machine(Limits {
        velocity: [500.0, 500.0, 500.0, 0.0, 0.0, 0.0],
        rapid: [500.0, 500.0, 500.0, 0.0, 0.0, 0.0],
        acceleration: [5000.0, 5000.0, 5000.0, 0.0, 0.0, 0.0],
        jerk: [100_000.0, 100_000.0, 100_000.0, 0.0, 0.0, 0.0],
    })
}

/// `m` with the jerk limit of every axis set to `jerk` (mm/s³).
pub fn with_jerk(mut m: MachineLimits, jerk: f64) -> MachineLimits {
    for j in m.limits.jerk.iter_mut().take(3) {
        *j = jerk;
    }
    m
}

fn machine(limits: Limits) -> MachineLimits {
    MachineLimits {
        limits,
        dynamics: DynamicsTable::default(),
        period_s: PERIOD,
        chord_mm: 0.001,
    }
}

/// The planner inputs of `text` as `contour plan` builds them for `m` (dialect detected; no
/// error diagnostics allowed).
pub fn inputs(text: &str, m: &MachineLimits) -> Vec<Input> {
    let bytes = text.as_bytes();
    let dialect = contour_gcode::dialect::detect(bytes);
    let mut b = Builder::for_machine(*m);
    for o in Program::new(bytes, dialect, InterpConfig::default()) {
        match o {
            Output::Command(c) => b.command(&c, 0.028).unwrap(),
            Output::Diagnostic(d) => assert!(!d.is_error(), "{d}"),
        }
    }
    b.finish().1
}
