//! The machine description: a TOML file with the interpolator timing, tolerances, axis
//! limits, dynamics modes, work offsets, tool table, G-code settings and simulated servo
//! parameters (`[servo]`, see [`ServoParams`]) of one machine.
//!
//! ```
//! use contour_machine::Machine;
//!
//! let machine = Machine::from_toml_str(
//!     "[axes.x]\nmax_velocity_mm_s = 200\n",
//!     "machine.toml",
//! )
//! .unwrap();
//! assert_eq!(machine.axes.x.max_velocity_mm_s, 200.0);
//! assert_eq!(machine.axes.x.max_rapid_mm_s, 200.0); // defaults to max_velocity_mm_s
//! assert_eq!(machine.axes.y, Machine::builtin().axes.y); // missing axes take the defaults
//!
//! let err = Machine::from_toml_str("[axes.x]\nmax_acel = 1\n", "machine.toml").unwrap_err();
//! assert_eq!(
//!     err.to_string(),
//!     "machine.toml:2:1: unknown key 'axes.x.max_acel' (did you mean 'max_acceleration_mm_s2'?)"
//! );
//! ```
//!
//! Every key, with its unit, default and range, is listed in the machine-file reference of
//! the repository's `README.md`.
#![forbid(unsafe_code)]

mod error;
mod io;
mod load;
mod locate;
mod machine;
mod path;
#[cfg(feature = "plan")]
mod planner;
mod raw;
mod servo;
mod suggest;
mod validate;
mod write;

pub use contour_gcode::config::Tool;
pub use error::{ErrorKind, MachineError};
pub use io::SimulatedInput;
pub use machine::{
    Axes, AxisLimits, Dynamics, DynamicsFactors, DynamicsMode, GcodeSettings, Interpolator,
    Machine, Tolerance,
};
pub use servo::ServoParams;
