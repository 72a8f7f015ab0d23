//! The lookahead planner of contour (under construction: issue 4).
//!
//! What exists: [`blend`] rounds line-line corners inside the blend tolerance; [`segplan`]
//! carries speed across smooth junctions; [`path`] turns the interpreter's moves into geometry-kernel curves with their
//! feeds, modes and junctions; [`limits`] describes the machine's per-axis limits; [`bound`]
//! computes the velocity- and acceleration-limited time-optimal traversal that jerk-limited
//! plans are compared with; [`stopgo`] is a first, conservative planner that stops at every
//! non-smooth junction; [`verify`] checks a sampled trace against the limits and the path.
#![no_std]

extern crate alloc;

pub mod blend;
pub mod bound;
pub mod limits;
pub mod path;
pub mod piece;
pub mod scurve;
pub mod segplan;
pub mod stopgo;
pub mod verify;

pub use bound::{Bound, lower_bound};
pub use limits::Limits;
pub use path::{Junction, Path, PathError, Segment};
pub use piece::{Piece, Sample};
pub use scurve::{
    Kinematics, Profile, reachable_speed, rest_to_rest, speed_change, speed_change_distance,
};
pub use verify::{Check, Peak, Report, Violation, verify};
