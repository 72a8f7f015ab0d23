//! NURBS assembly: multi-block curve constructs of every dialect become one validated
//! [`Nurbs`], or a diagnostic with its own code.

use crate::command::{Axes, Nurbs};
use crate::diag::Code;
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

/// Highest degree contour accepts.
pub const MAX_DEGREE: usize = 7;

/// An assembly error: code and message.
pub type CurveError = (Code, String);

/// Checks a curve and builds it. Knots must number `points + degree + 1`, be finite and
/// non-decreasing, equal `degree + 1` times at both ends (clamped), with no interior knot
/// repeated more than `degree` times; weights must be finite and positive (and at most
/// `max_weight`); there must be at least `degree + 1` points.
pub fn validate(
    degree: usize,
    knots: Vec<f64>,
    points: Vec<Axes>,
    weights: Vec<f64>,
    max_weight: f64,
) -> Result<Nurbs, CurveError> {
    if degree == 0 || degree > MAX_DEGREE {
        return Err((
            Code::NurbsOrder,
            format!(
                "NURBS degree {degree} is outside 1..={MAX_DEGREE} (order 2..={})",
                MAX_DEGREE + 1
            ),
        ));
    }
    let order = degree + 1;
    if points.len() < order {
        return Err((
            Code::NurbsTooFewPoints,
            format!(
                "You must specify a number of control points at least equal to the order L = {order} (got {})",
                points.len()
            ),
        ));
    }
    if knots.len() != points.len() + order {
        return Err((
            Code::NurbsKnotCount,
            format!(
                "NURBS has {} knots but {} control points of order {order} need {}",
                knots.len(),
                points.len(),
                points.len() + order
            ),
        ));
    }
    if let Some(i) = knots.iter().position(|k| !k.is_finite()) {
        return Err((
            Code::NurbsKnotDecreasing,
            format!("knot {} is not a finite number", i + 1),
        ));
    }
    if let Some(i) = knots.windows(2).position(|w| w[1] < w[0]) {
        return Err((
            Code::NurbsKnotDecreasing,
            format!(
                "knot {} ({}) is smaller than knot {} ({})",
                i + 2,
                knots[i + 1],
                i + 1,
                knots[i]
            ),
        ));
    }
    let n = knots.len();
    if knots[..order].iter().any(|&k| k != knots[0])
        || knots[n - order..].iter().any(|&k| k != knots[n - 1])
    {
        return Err((
            Code::NurbsUnclamped,
            format!(
                "the first and the last {order} knots must be equal (clamped ends) for order {order}"
            ),
        ));
    }
    if knots[0] == knots[n - 1] {
        return Err((
            Code::NurbsUnclamped,
            String::from("all knots are equal: the curve has no span"),
        ));
    }
    let mut run = 1;
    for i in order..n - order {
        run = if knots[i] == knots[i - 1] && i > order {
            run + 1
        } else {
            1
        };
        if run > degree {
            return Err((
                Code::NurbsMultiplicity,
                format!(
                    "interior knot {} is repeated {run} times, more than the degree {degree}",
                    knots[i]
                ),
            ));
        }
    }
    if let Some(i) = weights.iter().position(|&w| !weight_ok(w, max_weight)) {
        return Err((
            Code::NurbsWeight,
            format!(
                "weight {} of control point {} must be positive and at most {max_weight}",
                weights[i],
                i + 1
            ),
        ));
    }
    Ok(Nurbs {
        degree,
        knots,
        points,
        weights,
    })
}

/// A control point's weight is finite, positive and at most `max_weight`.
pub fn weight_ok(weight: f64, max_weight: f64) -> bool {
    weight.is_finite() && weight > 0.0 && weight <= max_weight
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

    #[test]
    fn each_error_has_its_code() {
        let ok = validate(
            3,
            vec![0., 0., 0., 0., 1., 1., 1., 1.],
            pts(4),
            vec![1.0; 4],
            1e9,
        );
        assert!(ok.is_ok());
        let code = |r: Result<Nurbs, CurveError>| r.unwrap_err().0;
        assert_eq!(
            code(validate(3, vec![0.0; 7], pts(4), vec![1.0; 4], 1e9)),
            Code::NurbsKnotCount
        );
        assert_eq!(
            code(validate(
                3,
                vec![0., 0., 0., 0., 2., 1., 1., 1., 1.],
                pts(5),
                vec![1.0; 5],
                1e9
            )),
            Code::NurbsKnotDecreasing
        );
        assert_eq!(
            code(validate(
                3,
                vec![0., 0., 0., 0.5, 1., 1., 1., 1.],
                pts(4),
                vec![1.0; 4],
                1e9
            )),
            Code::NurbsUnclamped
        );
        assert_eq!(
            code(validate(
                2,
                vec![0., 0., 0., 0.5, 0.5, 0.5, 1., 1., 1.],
                pts(6),
                vec![1.0; 6],
                1e9
            )),
            Code::NurbsMultiplicity
        );
        assert_eq!(
            code(validate(
                3,
                vec![0., 0., 0., 0., 1., 1., 1., 1.],
                pts(4),
                vec![1.0, 0.0, 1.0, 1.0],
                1e9
            )),
            Code::NurbsWeight
        );
        assert_eq!(
            code(validate(
                3,
                vec![0., 0., 0., 1., 1., 1.],
                pts(2),
                vec![1.0; 2],
                1e9
            )),
            Code::NurbsTooFewPoints
        );
        assert_eq!(
            code(validate(9, vec![], pts(2), vec![], 1e9)),
            Code::NurbsOrder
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
