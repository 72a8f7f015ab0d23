//! Shared by the planner's integration tests: the built-in machine's limits and G-code to a
//! path.

use contour_gcode::command::Command;
use contour_gcode::config::InterpConfig;
use contour_gcode::{Output, Program};
use contour_plan::{Limits, Path};

/// The interpolation period of the built-in machine, s.
pub const PERIOD: f64 = 125e-6;

/// The built-in machine's X, Y, Z limits (no rotary axes).
pub fn limits() -> Limits {
    Limits {
        velocity: [500.0, 500.0, 500.0, 0.0, 0.0, 0.0],
        rapid: [500.0, 500.0, 500.0, 0.0, 0.0, 0.0],
        acceleration: [5000.0, 5000.0, 5000.0, 0.0, 0.0, 0.0],
        jerk: [100_000.0, 100_000.0, 100_000.0, 0.0, 0.0, 0.0],
    }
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
