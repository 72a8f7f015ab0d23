//! Construction errors. Evaluation never fails: invalid geometry is
//! rejected when a curve is built.

use core::fmt;

/// Why a curve could not be built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GeomError {
    /// NURBS degree outside `1..=7`.
    Degree,
    /// Fewer than `degree + 1` control points.
    TooFewPoints,
    /// Knot count differs from `points + degree + 1`.
    KnotCount,
    /// Knots not finite or not non-decreasing.
    KnotOrder,
    /// First or last `degree + 1` knots are not equal (not clamped).
    NotClamped,
    /// An interior knot has multiplicity greater than the degree.
    KnotMultiplicity,
    /// The parameter domain `[u_p, u_{n+1}]` is empty.
    EmptyDomain,
    /// The number of weights differs from the number of control points.
    WeightCount,
    /// A weight is not finite or not strictly positive.
    Weight,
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

impl fmt::Display for GeomError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let msg = match self {
            GeomError::Degree => "degree must be in 1..=7",
            GeomError::TooFewPoints => "need at least degree + 1 control points",
            GeomError::KnotCount => "knot count must equal points + degree + 1",
            GeomError::KnotOrder => "knots must be finite and non-decreasing",
            GeomError::NotClamped => "knot vector must be clamped",
            GeomError::KnotMultiplicity => "interior knot multiplicity exceeds degree",
            GeomError::EmptyDomain => "parameter domain is empty",
            GeomError::WeightCount => "weight count must equal point count",
            GeomError::Weight => "weights must be finite and > 0",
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
