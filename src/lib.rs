//! `contour`: a CNC motion kernel.
//!
//! This facade re-exports the parts so that a controller can embed them:
//! [`gcode`] (parser and modal interpreter), [`geom`] (curve evaluation),
//! [`machine`] (the machine description loaded from TOML) and [`plan`] (path building,
//! corner blending, the lookahead planner and the time-parameterised pieces it emits).
//! `examples/embed.rs` goes from G-code text to setpoints with them.

pub use contour_gcode as gcode;
pub use contour_geom as geom;
pub use contour_machine as machine;
pub use contour_plan as plan;
