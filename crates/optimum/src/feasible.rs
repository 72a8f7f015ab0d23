//! How far a profile can be scaled and stay within the discretised constraints: every
//! constraint is a positive power of a common factor `λ` on `b` (velocity `λ^½`,
//! acceleration `λ`, continuous jerk `λ^1.5`, curvature-step reserve `λ`), so the largest
//! feasible `λ` is found row by row. The iteration of [`crate::solve`] starts from a scaled
//! profile and pulls every iterate back inside with it (a cone solver's answer can lie
//! outside by its tolerance).

use crate::reserve::Term;
use crate::rows::{Rows, form};

/// Sum of the reserve terms of `terms` (sorted by node and axis) for `(node, axis)` at `b`,
/// mm/s³.
pub fn reserve_at(terms: &[Term], node: usize, axis: usize, b: &[f64]) -> f64 {
    let start = terms.partition_point(|t| (t.node, t.axis) < (node, axis));
    terms[start..]
        .iter()
        .take_while(|t| t.node == node && t.axis == axis)
        .map(|t| t.coef * b[t.on].max(0.0))
        .sum()
}

/// Largest `λ` in `[0, 1]` such that `λ·b` meets `rows` with the reserve `terms`.
pub fn max_scale(rows: &Rows, terms: &[Term], b: &[f64]) -> f64 {
    let mut lambda: f64 = 1.0;
    for (x, up) in b.iter().zip(&rows.upper) {
        if *x > *up {
            lambda = lambda.min(if *x > 0.0 { (up / x).max(0.0) } else { 0.0 });
        }
    }
    for r in &rows.accel {
        let a = form(&r.coefs, b).abs();
        if a > r.limit {
            lambda = lambda.min(r.limit / a);
        }
    }
    for r in &rows.jerk {
        let p = form(&r.at, b).max(0.0).sqrt() * form(&r.coefs, b).abs();
        let q: f64 = r
            .reserve
            .iter()
            .map(|c| c.value * reserve_at(terms, c.node, r.axis, b))
            .sum();
        if p + q > r.limit {
            lambda = lambda.min(jerk_scale(p, q, r.limit));
        }
    }
    lambda
}

/// Largest `λ` in `[0, 1]` with `λ^1.5 p + λ q ≤ limit` (`p, q ≥ 0`, `limit > 0`).
fn jerk_scale(p: f64, q: f64, limit: f64) -> f64 {
    // f(μ) = p μ³ + q μ² − limit is increasing on μ = √λ ≥ 0.
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if p * mid * mid * mid + q * mid * mid <= limit {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo * lo
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jerk_scale_meets_the_limit() {
        let l = jerk_scale(8.0, 4.0, 3.0);
        let mu = l.sqrt();
        assert!((8.0 * mu * mu * mu + 4.0 * mu * mu - 3.0).abs() < 1e-9);
        assert_eq!(jerk_scale(1.0, 1.0, 5.0), 1.0);
    }
}
