//! The validity rules of a NURBS curve, stated once: [`Nurbs::new`](super::Nurbs::new)
//! enforces them, and a front end that collects a curve piece by piece checks the same rules
//! with these functions and maps the [`NurbsError`] to its own messages.
//!
//! The rules, in the order they are checked: the degree is in `1..=MAX_DEGREE`; there are at
//! least `degree + 1` control points and exactly `points + degree + 1` knots; every knot is
//! finite and not smaller than the one before it; the first `degree + 1` knots are equal, so
//! are the last `degree + 1`, and no other knot equals either end (clamped ends); the ends
//! differ (the curve has a span); no interior knot is repeated more than `degree` times;
//! there is one weight per control point, each finite and positive; every coordinate is
//! finite.

use core::fmt;

use super::MAX_DEGREE;
use crate::vector::{Point, is_finite};

/// A NURBS rule a curve breaks. Indices are 0-based: `index` of a knot counts in the knot
/// vector, of a weight or control point in point order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NurbsError {
    /// The degree is outside `1..=MAX_DEGREE`.
    Degree {
        /// The degree given.
        degree: usize,
    },
    /// Fewer control points than `degree + 1`.
    TooFewPoints {
        /// Control points given.
        points: usize,
        /// Control points needed: `degree + 1`.
        needed: usize,
    },
    /// The knot count is not `points + degree + 1`.
    KnotCount {
        /// Knots given.
        knots: usize,
        /// Knots needed.
        needed: usize,
    },
    /// A knot is NaN or infinite.
    KnotNotFinite {
        /// The knot.
        index: usize,
    },
    /// A knot is smaller than the knot before it.
    KnotDecreasing {
        /// The smaller knot (the one before it is `index - 1`).
        index: usize,
    },
    /// A knot breaks the clamped ends: it differs from its end's knot within the first or
    /// the last `degree + 1`, or it repeats an end's knot outside them.
    NotClamped {
        /// The knot.
        index: usize,
    },
    /// All knots are equal: the parameter domain is empty.
    EmptyDomain,
    /// An interior knot is repeated more often than the degree.
    KnotMultiplicity {
        /// The first knot of the run.
        index: usize,
        /// How many times it appears.
        count: usize,
    },
    /// The number of weights is not the number of control points.
    WeightCount {
        /// Weights given.
        weights: usize,
        /// Control points given.
        points: usize,
    },
    /// A weight is not finite or not positive.
    Weight {
        /// The weight's control point.
        index: usize,
    },
    /// A control point has a coordinate that is NaN or infinite.
    PointNotFinite {
        /// The control point.
        index: usize,
    },
}

impl fmt::Display for NurbsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            NurbsError::Degree { degree } => {
                write!(f, "degree {degree} is outside 1..={MAX_DEGREE}")
            }
            NurbsError::TooFewPoints { points, needed } => {
                write!(f, "{points} control points, at least {needed} needed")
            }
            NurbsError::KnotCount { knots, needed } => {
                write!(f, "{knots} knots, {needed} needed (points + degree + 1)")
            }
            NurbsError::KnotNotFinite { index } => write!(f, "knots[{index}] is not finite"),
            NurbsError::KnotDecreasing { index } => {
                write!(f, "knots[{index}] is smaller than knots[{}]", index - 1)
            }
            NurbsError::NotClamped { index } => {
                write!(f, "knots[{index}] breaks the clamped ends")
            }
            NurbsError::EmptyDomain => f.write_str("all knots are equal: the domain is empty"),
            NurbsError::KnotMultiplicity { index, count } => {
                write!(
                    f,
                    "interior knots[{index}] appears {count} times, above the degree"
                )
            }
            NurbsError::WeightCount { weights, points } => {
                write!(f, "{weights} weights for {points} control points")
            }
            NurbsError::Weight { index } => {
                write!(f, "weights[{index}] is not finite and positive")
            }
            NurbsError::PointNotFinite { index } => {
                write!(
                    f,
                    "control point {index} has a coordinate that is not finite"
                )
            }
        }
    }
}

impl core::error::Error for NurbsError {}

/// The degree is in `1..=MAX_DEGREE`.
pub fn check_degree(degree: usize) -> Result<(), NurbsError> {
    if (1..=MAX_DEGREE).contains(&degree) {
        Ok(())
    } else {
        Err(NurbsError::Degree { degree })
    }
}

/// Knot `index` is finite and not smaller than the knot before it (`previous`, `None` for
/// the first).
pub fn check_knot(index: usize, knot: f64, previous: Option<f64>) -> Result<(), NurbsError> {
    if !knot.is_finite() {
        return Err(NurbsError::KnotNotFinite { index });
    }
    match previous {
        Some(p) if knot < p => Err(NurbsError::KnotDecreasing { index }),
        _ => Ok(()),
    }
}

/// The weight of control point `index` is finite and positive.
pub fn check_weight(index: usize, weight: f64) -> Result<(), NurbsError> {
    if weight.is_finite() && weight > 0.0 {
        Ok(())
    } else {
        Err(NurbsError::Weight { index })
    }
}

/// The degree, the counts and the knot vector of a curve with `points` control points.
pub fn check_knots(degree: usize, knots: &[f64], points: usize) -> Result<(), NurbsError> {
    check_degree(degree)?;
    let order = degree + 1;
    if points < order {
        return Err(NurbsError::TooFewPoints {
            points,
            needed: order,
        });
    }
    let n = knots.len();
    if n != points + order {
        return Err(NurbsError::KnotCount {
            knots: n,
            needed: points + order,
        });
    }
    let mut previous = None;
    for (index, &knot) in knots.iter().enumerate() {
        check_knot(index, knot, previous)?;
        previous = Some(knot);
    }
    let (first, last) = (knots[0], knots[n - 1]);
    if let Some(i) = knots[..order].iter().position(|&k| k != first) {
        return Err(NurbsError::NotClamped { index: i });
    }
    if let Some(i) = knots[n - order..].iter().position(|&k| k != last) {
        return Err(NurbsError::NotClamped {
            index: n - order + i,
        });
    }
    if first == last {
        return Err(NurbsError::EmptyDomain);
    }
    // n >= 2 * order, so these are the knots just inside the end runs.
    if knots[order] == first {
        return Err(NurbsError::NotClamped { index: order });
    }
    if knots[n - order - 1] == last {
        return Err(NurbsError::NotClamped {
            index: n - order - 1,
        });
    }
    let mut index = order;
    while index < n - order {
        let count = knots[index..n - order]
            .iter()
            .take_while(|&&k| k == knots[index])
            .count();
        if count > degree {
            return Err(NurbsError::KnotMultiplicity { index, count });
        }
        index += count;
    }
    Ok(())
}

/// Every rule: [`check_knots`], then one weight per control point, each
/// [`check_weight`], then finite coordinates.
pub fn check(
    degree: usize,
    knots: &[f64],
    points: &[Point],
    weights: &[f64],
) -> Result<(), NurbsError> {
    check_knots(degree, knots, points.len())?;
    if weights.len() != points.len() {
        return Err(NurbsError::WeightCount {
            weights: weights.len(),
            points: points.len(),
        });
    }
    for (index, &w) in weights.iter().enumerate() {
        check_weight(index, w)?;
    }
    match points.iter().position(|p| !is_finite(p)) {
        Some(index) => Err(NurbsError::PointNotFinite { index }),
        None => Ok(()),
    }
}
