//! Construction errors. Evaluation never fails: invalid geometry is
//! rejected when a curve is built.

use core::fmt;

use crate::nurbs::NurbsError;

/// Why a curve could not be built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GeomError {
    /// A NURBS rule is broken (see [`crate::nurbs_rules`]).
    Nurbs(NurbsError),
    /// A coordinate is NaN or infinite.
    NonFinite,
    /// The curve has (near) zero length.
    ZeroLength,
    /// Arc start and end radii differ by more than the accepted tolerance,
    /// or a radius is zero.
    Radius,
    /// Arc axis is zero or not finite.
    Axis,
    /// Split parameter not strictly inside the parameter domain.
    SplitParameter,
}

impl From<NurbsError> for GeomError {
    fn from(e: NurbsError) -> Self {
        GeomError::Nurbs(e)
    }
}

impl fmt::Display for GeomError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let msg = match self {
            GeomError::Nurbs(e) => return write!(f, "NURBS: {e}"),
            GeomError::NonFinite => "coordinates must be finite",
            GeomError::ZeroLength => "curve has zero length",
            GeomError::Radius => "arc radius is zero or start/end radii differ beyond tolerance",
            GeomError::Axis => "arc axis must be a finite non-zero vector",
            GeomError::SplitParameter => "split parameter must lie strictly inside the domain",
        };
        f.write_str(msg)
    }
}

impl core::error::Error for GeomError {}
