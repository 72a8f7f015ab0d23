//! Property tests on random rational NURBS.
mod common;

use common::{Rng, max_diff, norm, random_nurbs};
use contour_geom::{Nurbs, Parametric};
use proptest::prelude::*;

fn curve(seed: u64) -> Nurbs {
    random_nurbs(&mut Rng::new(seed), (1, 7), 6, true)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// A clamped curve starts at its first and ends at its last control point.
    #[test]
    fn end_points_interpolate(seed in any::<u64>()) {
        let c = curve(seed);
        let (a, b) = c.domain();
        let first = c.control_point(0);
        let last = c.control_point(c.control_point_count() - 1);
        prop_assert!(max_diff(&c.eval(a), &first) <= 1e-12 * (1.0 + norm(&first)));
        prop_assert!(max_diff(&c.eval(b), &last) <= 1e-12 * (1.0 + norm(&last)));
    }

    /// With positive weights, a point on span k is a convex combination of
    /// the p + 1 control points of that span: it lies in their bounding box.
    #[test]
    fn strong_convex_hull(seed in any::<u64>(), t in 0.0f64..=1.0) {
        let c = curve(seed);
        let (a, b) = c.domain();
        let u = a + (b - a) * t;
        let i = c.piece_of(u);
        let (ka, _) = c.piece_range(i);
        // The span's knot index k is the last index with U[k] = ka.
        let k = c.knots().iter().rposition(|&x| x == ka).unwrap();
        let p = c.eval(u);
        for (axis, &pa) in p.iter().enumerate() {
            let vals = (k - c.degree()..=k).map(|j| c.control_point(j)[axis]);
            let lo = vals.clone().fold(f64::INFINITY, f64::min);
            let hi = vals.fold(f64::NEG_INFINITY, f64::max);
            let slack = 1e-12 * (1.0 + lo.abs().max(hi.abs()));
            prop_assert!(pa >= lo - slack && pa <= hi + slack, "axis {} {} not in [{}, {}]", axis, pa, lo, hi);
        }
    }

    /// Partition of unity seen through the public API: if every control point
    /// is the same point Q, the curve is Q everywhere (for any weights) and
    /// all derivatives vanish.
    #[test]
    fn partition_of_unity(seed in any::<u64>(), t in 0.0f64..=1.0) {
        let c = curve(seed);
        let q = [1.5, -2.0, 3.25, 7.0, -0.5, 100.0];
        let n = c.control_point_count();
        let w = (0..n).map(|i| c.weight(i)).collect();
        let flat = Nurbs::new(c.degree(), c.knots().to_vec(), vec![q; n], w).unwrap();
        let (a, b) = flat.domain();
        let d = flat.eval_derivs(a + (b - a) * t);
        prop_assert!(max_diff(&d.p, &q) <= 1e-12 * 100.0);
        prop_assert!(norm(&d.d1) <= 1e-9 && norm(&d.d2) <= 1e-6 && norm(&d.d3) <= 1e-3);
    }

    /// Splitting at u and evaluating either half gives the original curve
    /// (points and derivatives up to third order).
    #[test]
    fn split_then_evaluate_equals_evaluate(seed in any::<u64>(), ts in 0.01f64..0.99, tq in 0.0f64..=1.0) {
        let c = curve(seed);
        let (a, b) = c.domain();
        // Split sometimes exactly at an existing interior knot.
        let us = if seed % 4 == 0 && c.knots().len() > 2 * c.degree() + 2 {
            c.knots()[c.degree() + 1]
        } else {
            a + (b - a) * ts
        };
        prop_assume!(us > a && us < b);
        let (left, right) = c.split(us).unwrap();
        prop_assert_eq!(left.domain(), (a, us));
        prop_assert_eq!(right.domain(), (us, b));
        let u = a + (b - a) * tq;
        let half = if u <= us { &left } else { &right };
        let (x, y) = (c.eval_derivs(u), half.eval_derivs(u));
        let scale = |v: &[f64; 6]| 1.0 + norm(v);
        prop_assert!(max_diff(&x.p, &y.p) <= 1e-11 * scale(&x.p), "{:?} vs {:?}", x.p, y.p);
        // Derivatives are compared on the side of the split that owns u.
        if u != us {
            prop_assert!(max_diff(&x.d1, &y.d1) <= 1e-9 * scale(&x.d1));
            prop_assert!(max_diff(&x.d2, &y.d2) <= 1e-8 * scale(&x.d2));
            prop_assert!(max_diff(&x.d3, &y.d3) <= 1e-7 * scale(&x.d3));
        }
        // The halves join at the split point.
        prop_assert!(max_diff(&left.eval(us), &right.eval(us)) <= 1e-11 * scale(&x.p));
    }
    /// Cutting at many parameters at once gives the curve back piece by piece (points and
    /// first derivatives), each piece on its part of the domain.
    #[test]
    fn split_at_many_equals_evaluate(seed in any::<u64>(), cuts in proptest::collection::vec(0.02f64..0.98, 1..6), tq in 0.0f64..=1.0) {
        let c = curve(seed);
        let (a, b) = c.domain();
        let mut us: Vec<f64> = cuts.iter().map(|t| a + (b - a) * t).collect();
        us.sort_by(f64::total_cmp);
        us.dedup_by(|x, y| (*x - *y).abs() < 1e-6 * (b - a));
        let parts = c.split_at(&us).unwrap();
        prop_assert_eq!(parts.len(), us.len() + 1);
        let mut lo = a;
        for (i, part) in parts.iter().enumerate() {
            let hi = if i < us.len() { us[i] } else { b };
            prop_assert_eq!(part.domain(), (lo, hi));
            let u = lo + (hi - lo) * tq;
            let (x, y) = (c.eval_derivs(u), part.eval_derivs(u));
            let scale = |v: &[f64; 6]| 1.0 + norm(v);
            prop_assert!(max_diff(&x.p, &y.p) <= 1e-11 * scale(&x.p), "{:?} vs {:?}", x.p, y.p);
            if u != lo && u != hi {
                prop_assert!(max_diff(&x.d1, &y.d1) <= 1e-9 * scale(&x.d1));
            }
            lo = hi;
        }
    }
}
