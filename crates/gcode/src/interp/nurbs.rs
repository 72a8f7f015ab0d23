//! NURBS assembly: multi-block curve constructs of every dialect become one validated
//! [`Nurbs`], or a diagnostic with its own code. The rules themselves are the geometry
//! kernel's ([`contour_geom::nurbs_rules`]); this module words their errors.

use crate::command::{Axes, Nurbs};
use crate::diag::Code;
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use contour_geom::NurbsError;
use contour_geom::nurbs_rules::{check, check_weight};

/// Highest degree contour accepts.
pub use contour_geom::MAX_DEGREE;

/// An assembly error: code and message.
pub type CurveError = (Code, String);

/// Checks a curve against the rules of [`contour_geom::nurbs_rules`], and its weights
/// against `max_weight`, and builds it.
pub fn validate(
    degree: usize,
    knots: Vec<f64>,
    points: Vec<Axes>,
    weights: Vec<f64>,
    max_weight: f64,
) -> Result<Nurbs, CurveError> {
    check(degree, &knots, &points, &weights)
        .map_err(|e| diagnose(e, degree, &knots, points.len(), &weights, max_weight))?;
    if let Some(index) = weights.iter().position(|&w| w > max_weight) {
        return Err(diagnose(
            NurbsError::Weight { index },
            degree,
            &knots,
            points.len(),
            &weights,
            max_weight,
        ));
    }
    Ok(Nurbs {
        degree,
        knots,
        points,
        weights,
    })
}

/// The diagnostic code and message of a broken rule (indices in messages count from 1).
fn diagnose(
    error: NurbsError,
    degree: usize,
    knots: &[f64],
    points: usize,
    weights: &[f64],
    max_weight: f64,
) -> CurveError {
    let order = degree + 1;
    match error {
        NurbsError::Degree { degree } => (
            Code::NurbsOrder,
            format!(
                "NURBS degree {degree} is outside 1..={MAX_DEGREE} (order 2..={})",
                MAX_DEGREE + 1
            ),
        ),
        NurbsError::TooFewPoints { points, needed } => (
            Code::NurbsTooFewPoints,
            format!(
                "You must specify a number of control points at least equal to the order L = {needed} (got {points})"
            ),
        ),
        NurbsError::KnotCount { knots, needed } => (
            Code::NurbsKnotCount,
            format!(
                "NURBS has {knots} knots but {points} control points of order {order} need {needed}"
            ),
        ),
        NurbsError::KnotNotFinite { index } => (
            Code::NurbsKnotDecreasing,
            format!("knot {} is not a finite number", index + 1),
        ),
        NurbsError::KnotDecreasing { index } => (
            Code::NurbsKnotDecreasing,
            format!(
                "knot {} ({}) is smaller than knot {index} ({})",
                index + 1,
                knots[index],
                knots[index - 1]
            ),
        ),
        NurbsError::NotClamped { index } if index < order || index >= knots.len() - order => (
            Code::NurbsUnclamped,
            format!(
                "the first and the last {order} knots must be equal (clamped ends) for order {order}"
            ),
        ),
        NurbsError::NotClamped { index } => (
            Code::NurbsUnclamped,
            format!(
                "knot {} repeats the end knot {}: an end knot must appear exactly {order} times (clamped ends) for order {order}",
                index + 1,
                knots[index]
            ),
        ),
        NurbsError::EmptyDomain => (
            Code::NurbsUnclamped,
            String::from("all knots are equal: the curve has no span"),
        ),
        NurbsError::KnotMultiplicity { index, count } => (
            Code::NurbsMultiplicity,
            format!(
                "interior knot {} is repeated {count} times, more than the degree {degree}",
                knots[index]
            ),
        ),
        NurbsError::WeightCount { weights, points } => (
            Code::NurbsWeight,
            format!("{weights} weights for {points} control points"),
        ),
        NurbsError::Weight { index } => (
            Code::NurbsWeight,
            format!(
                "weight {} of control point {} must be positive and at most {max_weight}",
                weights[index],
                index + 1
            ),
        ),
        NurbsError::PointNotFinite { index } => (
            Code::MathDomain,
            format!(
                "control point {} has a coordinate that is not a finite number",
                index + 1
            ),
        ),
    }
}

/// A control point's weight is finite, positive and at most `max_weight`.
pub fn weight_ok(weight: f64, max_weight: f64) -> bool {
    check_weight(0, weight).is_ok() && weight <= max_weight
}

/// LinuxCNC's G5.2 knot vector: clamped uniform integers for `count` points of `order`.
pub fn uniform_knots(count: usize, order: usize) -> Vec<f64> {
    let n = count as isize - 1;
    let k = order as isize;
    (0..=n + k)
        .map(|i| {
            if i < k {
                0.0
            } else if i <= n {
                (i - k + 1) as f64
            } else {
                (n - k + 2) as f64
            }
        })
        .collect()
}

/// Siemens BSPLINE knots from per-point `PL` interval lengths (NX 840D post convention):
/// point `i` carries the interval `t[i+2] − t[i+1]`, so the spans come from points
/// `degree − 1 ..= count − 2`; points without `PL` get interval 1 (uniform).
pub fn bspline_knots(pl: &[Option<f64>], degree: usize) -> Result<Vec<f64>, CurveError> {
    let count = pl.len();
    let mut knots = Vec::with_capacity(count + degree + 1);
    knots.resize(degree + 1, 0.0);
    let mut t = 0.0;
    for (i, interval) in pl
        .iter()
        .enumerate()
        .take(count - 1)
        .skip(degree.saturating_sub(1).max(1))
    {
        let dt = interval.unwrap_or(1.0);
        if !(dt.is_finite() && dt > 0.0) {
            return Err((
                Code::NurbsKnotDecreasing,
                format!(
                    "PL={dt} on control point {} must be a positive interval length",
                    i + 1
                ),
            ));
        }
        t += dt;
        knots.push(t);
    }
    // The last span closes the curve; the clamp repeats the end knot.
    let end = *knots.last().unwrap_or(&0.0);
    while knots.len() < count + degree + 1 {
        knots.push(end);
    }
    Ok(knots)
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    fn pts(n: usize) -> Vec<Axes> {
        (0..n)
            .map(|i| [i as f64, 0.0, 0.0, 0.0, 0.0, 0.0])
            .collect()
    }

    #[test]
    fn uniform_knots_match_linuxcnc() {
        assert_eq!(uniform_knots(4, 3), vec![0.0, 0.0, 0.0, 1.0, 2.0, 2.0, 2.0]);
        assert_eq!(uniform_knots(3, 3), vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
    }

    /// Degree, knots, control points (all weights 1 unless given) and the code expected.
    struct Case {
        degree: usize,
        knots: Vec<f64>,
        points: usize,
        weights: Option<Vec<f64>>,
        code: Code,
    }

    fn case(degree: usize, knots: &[f64], points: usize, code: Code) -> Case {
        Case {
            degree,
            knots: knots.to_vec(),
            points,
            weights: None,
            code,
        }
    }

    #[test]
    fn each_error_has_its_code() {
        let cubic = [0., 0., 0., 0., 1., 1., 1., 1.];
        assert!(validate(3, cubic.to_vec(), pts(4), vec![1.0; 4], 1e9).is_ok());
        let weighted = |weights: &[f64], code| Case {
            weights: Some(weights.to_vec()),
            ..case(3, &cubic, 4, code)
        };
        let cases = [
            case(3, &[0.0; 7], 4, Code::NurbsKnotCount),
            case(
                3,
                &[0., 0., 0., 0., 2., 1., 1., 1., 1.],
                5,
                Code::NurbsKnotDecreasing,
            ),
            case(
                3,
                &[0., 0., 0., 0.5, 1., 1., 1., 1.],
                4,
                Code::NurbsUnclamped,
            ),
            case(
                2,
                &[0., 0., 0., 0.5, 0.5, 0.5, 1., 1., 1.],
                6,
                Code::NurbsMultiplicity,
            ),
            weighted(&[1.0, 0.0, 1.0, 1.0], Code::NurbsWeight),
            weighted(&[1.0, 1.0, 2e9, 1.0], Code::NurbsWeight),
            case(3, &[0., 0., 0., 1., 1., 1.], 2, Code::NurbsTooFewPoints),
            case(9, &[], 2, Code::NurbsOrder),
        ];
        for c in cases {
            let weights = c.weights.unwrap_or_else(|| vec![1.0; c.points]);
            let r = validate(c.degree, c.knots, pts(c.points), weights, 1e9);
            assert_eq!(r.unwrap_err().0, c.code);
        }
    }

    #[test]
    fn messages_name_the_offending_knot_and_weight() {
        let msg = |degree, knots: &[f64], weights: Vec<f64>| {
            let n = weights.len();
            validate(degree, knots.to_vec(), pts(n), weights, 1e9)
                .unwrap_err()
                .1
        };
        assert_eq!(
            msg(2, &[0., 0., 0., 0.7, 0.5, 1., 1.], vec![1.0; 4]),
            "knot 5 (0.5) is smaller than knot 4 (0.7)"
        );
        assert_eq!(
            msg(2, &[0., 0., 0., 0.5, 1., 1., 1.], vec![1.0, 1.0, -1.0, 1.0]),
            "weight -1 of control point 3 must be positive and at most 1000000000"
        );
        assert_eq!(
            msg(2, &[0., 0., 0., 0., 1., 1., 1.], vec![1.0; 4]),
            "knot 4 repeats the end knot 0: an end knot must appear exactly 3 times (clamped ends) for order 3"
        );
        assert_eq!(
            msg(2, &[0.0; 7], vec![1.0; 4]),
            "all knots are equal: the curve has no span"
        );
    }

    #[test]
    fn interior_multiplicity_equal_to_degree_is_allowed() {
        let r = validate(
            2,
            vec![0., 0., 0., 0.5, 0.5, 1., 1., 1.],
            pts(5),
            vec![1.0; 5],
            1e9,
        );
        assert!(r.is_ok(), "{r:?}");
    }

    #[test]
    fn bspline_pl_mapping_follows_nx() {
        // Cubic, 6 points: spans on points 2..=4 (0-based), zeros elsewhere.
        let pl = [None, Some(0.0), Some(1.0), Some(2.0), Some(1.5), Some(0.0)];
        let k = bspline_knots(&pl, 3).unwrap();
        assert_eq!(k, vec![0., 0., 0., 0., 1., 3., 4.5, 4.5, 4.5, 4.5]);
        // Quadratic, 4 points: spans on points 1..=2.
        let k = bspline_knots(&[None, Some(2.0), Some(1.0), Some(0.0)], 2).unwrap();
        assert_eq!(k, vec![0., 0., 0., 2., 3., 3., 3.]);
    }
}
