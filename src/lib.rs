//! `contour`: a CNC motion kernel.
//!
//! This facade re-exports the parts so that a controller can embed them:
//! [`gcode`] (parser and modal interpreter), [`geom`] (curve evaluation) and
//! [`machine`] (the machine description loaded from TOML).

pub use contour_gcode as gcode;
pub use contour_geom as geom;
pub use contour_machine as machine;
