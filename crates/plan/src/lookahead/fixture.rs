//! Planners over small programs for the module tests, placed at a chosen state.

use super::Planner;
use super::safety::Verdict;
use super::state::Budget;
use crate::Limits;
use crate::ceiling::{DynamicsTable, MachineLimits};
use crate::offline::{Builder, Input};
use alloc::vec::Vec;
use contour_gcode::Dialect;
use contour_gcode::config::InterpConfig;
use contour_gcode::program::{Output, Program};

/// The interpolation period of the built-in machine, s.
pub(super) const PERIOD: f64 = 125e-6;

/// The built-in machine: X, Y, Z at 500 mm/s, 5000 mm/s², 1e5 mm/s³; a 1 µm chord error.
pub(super) fn machine() -> MachineLimits {
    let xyz = |x: f64| [x, x, x, 0.0, 0.0, 0.0];
    MachineLimits {
        limits: Limits {
            velocity: xyz(500.0),
            rapid: xyz(500.0),
            acceleration: xyz(5000.0),
            jerk: xyz(100_000.0),
        },
        dynamics: DynamicsTable::default(),
        period_s: PERIOD,
        chord_mm: 0.001,
    }
}

/// The planner inputs of `text` (LinuxCNC).
pub(super) fn inputs(text: &str) -> Vec<Input> {
    let mut b = Builder::default();
    for o in Program::new(text.as_bytes(), Dialect::LinuxCnc, InterpConfig::default()) {
        match o {
            Output::Command(c) => b.command(&c, 0.028).unwrap(),
            Output::Diagnostic(d) => assert!(d.severity < contour_gcode::Severity::Error, "{d}"),
        }
    }
    b.finish().1
}

/// A planner holding all of `text` (LinuxCNC), finished when `finished` (else the end of
/// the window is the end of the program so far).
pub(super) fn planner(text: &str, finished: bool) -> Planner {
    let mut p = Planner::new(machine(), 10_000);
    for input in inputs(text) {
        p.push_input(input).unwrap();
    }
    if finished {
        p.finish();
    }
    p
}

/// Puts the motion of `p` at path position `s` (mm), speed `v` (mm/s), acceleration `a`
/// (mm/s²).
pub(super) fn place(p: &mut Planner, s: f64, v: f64, a: f64) {
    (p.s, p.v, p.a) = (s, v, a);
    p.cur_iv = p.locate(s, 0);
}

/// The jerk range of a step from the current state, as the step takes it, and the window's
/// smallest budgets.
pub(super) fn range(p: &Planner) -> (f64, f64, Budget) {
    let range = p.jerk_range(PERIOD);
    (range.lo, range.hi, p.win.min_budget().into())
}

/// Whether a step of jerk `j` from the current state is safe.
pub(super) fn safe(p: &Planner, j: f64) -> bool {
    let (_, _, floor) = range(p);
    p.check(j, PERIOD, floor) == Verdict::Safe
}

/// Windows with a constraint binding ahead: a program, the speed (mm/s) and acceleration
/// (mm/s²) to place the motion at, and the stretch of path (mm) to place it on.
pub(super) const BINDING: [(&str, f64, f64, f64, f64); 5] = [
    // Braking for the end of the program.
    ("G21 G90 G1 X10 F6000\nM2\n", 90.0, 0.0, 0.0, 9.9),
    // The same while still accelerating.
    ("G21 G90 G1 X10 F6000\nM2\n", 60.0, 1500.0, 0.0, 9.9),
    // A lower feed ahead, already braking.
    (
        "G21 G90 G1 X10 F6000\nG1 X20 F600\nM2\n",
        100.0,
        -500.0,
        0.0,
        9.9,
    ),
    // A tight arc after a fast line: the cap of the curvature step into it.
    (
        "G21 G90 G1 X40 F30000\nG2 X42 Y-2 I0 J-2\nG1 Y-20\nM2\n",
        150.0,
        0.0,
        0.0,
        39.9,
    ),
    // Accelerating into the feed ceiling from below.
    ("G21 G90 G1 X50 F6000\nM2\n", 79.8, 2000.0, 5.0, 5.0),
];

/// Places the motion of `p` at speed `v` and acceleration `a` at the first path position in
/// `[from, to]` (steps of 1 µm) where the highest jerk of the range is not safe and the lowest
/// is; false when there is none.
pub(super) fn place_at_boundary(p: &mut Planner, v: f64, a: f64, from: f64, to: f64) -> bool {
    let mut s = from;
    while s <= to {
        place(p, s, v, a);
        let (lo, hi, _) = range(p);
        if !safe(p, hi) && safe(p, lo) {
            return true;
        }
        s += 1e-3;
    }
    false
}
