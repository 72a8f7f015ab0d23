//! `contour`: a CNC motion kernel.
//!
//! For a controller, [`Kernel`] is the whole pipeline in one value: G-code text (or lines,
//! arcs and NURBS pushed directly) in, time-parameterised pieces into a wait-free ring, and
//! its [`Cycle`] hands out one setpoint per interpolation period on the real-time thread,
//! planned exactly as `contour simulate` and `contour run` plan (the same builder,
//! `for_machine`, the same window). [`Controls`] apply feed override, hold, resume and abort
//! from any thread. The machine comes from [`machine::Machine`] (TOML or built-in);
//! [`machine::Machine::planner_limits`] is the planner's view of it.
//!
//! The parts are re-exported too: [`gcode`] (parser and modal interpreter), [`geom`] (curve
//! evaluation), [`machine`] (the machine description), [`plan`] (path building, corner
//! blending, the lookahead planner and its pieces) and [`interp`] (the real-time channel:
//! [`channel`], [`Feeder`], [`Sampler`]). `examples/embed.rs` runs a program with them.
#![forbid(unsafe_code)]

pub use contour_gcode as gcode;
pub use contour_geom as geom;
pub use contour_interp as interp;
pub use contour_interp::{Feeder, Sampler, channel};
pub use contour_kernel::trace;
pub use contour_kernel::{
    ArcMove, Controls, Cycle, FLAG_END, FLAG_IO, FLAG_STARVED, IoEvent, IoKind, Kernel,
    KernelError, NurbsMove, Output, trace_header, write_trace_row,
};
pub use contour_machine as machine;
pub use contour_plan as plan;
