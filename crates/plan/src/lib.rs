//! The lookahead planner of contour.
//!
//! Data flow: [`path`] turns the interpreter's moves into geometry-kernel curves with their
//! feeds, modes and junctions; [`blend`] rounds line-line corners inside the blend tolerance;
//! [`ceiling`] cuts the path into intervals with speed ceilings and tangential acceleration
//! and jerk budgets from the machine's per-axis [`limits`] and the curvature; [`window`]
//! keeps the intervals of the lookahead window with the chains that find the binding
//! constraints fast; [`lookahead`] plans the jerk-limited feed one period at a time, always
//! able to stop at the end of the window, and emits [`piece`]s; [`brake`] has the closed-form
//! brakings it relies on; [`offline`] runs a whole program and samples it as the real-time
//! loop does; [`mod@verify`] checks a sampled trace against the limits and the path; [`bound`] is
//! the velocity- and acceleration-limited lower bound that plans are compared with;
//! [`scurve`] holds closed-form rest-to-rest S-curves (the reference for a straight line).
#![forbid(unsafe_code)]
#![no_std]

extern crate alloc;

mod banded;
pub mod blend;
pub mod bound;
pub mod brake;
pub mod ceiling;
pub mod compress;
pub mod corner;
mod fit;
pub mod io;
mod io_order;
pub mod limits;
pub mod lookahead;
mod messages;
pub mod offline;
pub mod path;
pub mod piece;
mod point;
mod root;
mod run_end;
mod run_spline;
pub mod scurve;
pub mod stream;
pub mod verify;
pub mod window;

pub use bound::{Bound, lower_bound, program_lower_bound};
pub use limits::Limits;
pub use path::{Junction, Path, PathError, Segment};
pub use piece::{Piece, Sample};
pub use scurve::{
    Kinematics, Profile, reachable_speed, rest_to_rest, speed_change, speed_change_distance,
};
pub use verify::{Check, Peak, Report, Violation, verify};
