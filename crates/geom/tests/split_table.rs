//! `Curve::split_at_knots`: the parts keep slices of the parent's arc-length table, and
//! agree with parts whose tables are built from scratch.

use contour_geom::{Curve, Geometry, Nurbs, Parametric};

/// A cubic B-spline through a wavy control polygon (what the dense-line fitter makes),
/// with rational weights on every third point when `rational`.
fn spline(spans: usize, rational: bool) -> Nurbs {
    let p = 3;
    let n = spans + p;
    let mut knots = vec![0.0; p + 1];
    knots.extend((1..spans).map(|k| k as f64 * 0.7));
    knots.extend(vec![spans as f64 * 0.7; p + 1]);
    let points = (0..n)
        .map(|i| {
            let x = i as f64 * 0.05;
            [x, 0.02 * (x * 9.0).sin(), 0.01 * x, 0.0, 0.0, 0.0]
        })
        .collect();
    let weights = (0..n)
        .map(|i| if rational && i % 3 == 1 { 1.7 } else { 1.0 })
        .collect();
    Nurbs::new(p, knots, points, weights).unwrap()
}

#[test]
fn parts_agree_with_freshly_built_tables() {
    for rational in [false, true] {
        let n = spline(40, rational);
        let whole = Curve::from(n.clone());
        let cuts: Vec<f64> = [7, 8, 20, 33].iter().map(|&k| k as f64 * 0.7).collect();
        let parts = whole.split_at_knots(&cuts).expect("cuts at knots");
        let fresh: Vec<Curve> = n
            .split_at(&cuts)
            .unwrap()
            .into_iter()
            .map(Curve::from)
            .collect();
        assert_eq!(parts.len(), fresh.len());
        let total: f64 = parts.iter().map(Curve::length).sum();
        assert!((total - whole.length()).abs() <= 1e-12 * whole.length());
        for (a, b) in parts.iter().zip(&fresh) {
            assert!((a.length() - b.length()).abs() <= 1e-12 * b.length());
            assert_eq!(a.piece_count(), b.piece_count());
            for k in 0..=50 {
                let s = a.length() * k as f64 / 50.0;
                let (pa, pb) = (a.point_at_s(s), b.point_at_s(s));
                let d = (0..3).map(|i| (pa[i] - pb[i]).powi(2)).sum::<f64>().sqrt();
                assert!(d <= 1e-11, "{rational}: {d} mm apart at s = {s}");
                let (ua, ub) = (a.u_at_s(s), b.u_at_s(s));
                assert!((ua - ub).abs() <= 1e-11, "{ua} vs {ub}");
            }
        }
    }
}

#[test]
fn refuses_cuts_off_the_knots_and_other_geometry() {
    let whole = Curve::from(spline(10, false));
    assert!(whole.split_at_knots(&[0.7 * 3.5]).is_none());
    let line = Curve::new(Geometry::Line(
        contour_geom::Line::new([0.0; 6], [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]).unwrap(),
    ));
    assert!(line.split_at_knots(&[0.5]).is_none());
    // No cuts: the curve itself, table and all.
    let same = whole.split_at_knots(&[]).unwrap();
    assert_eq!(same.len(), 1);
    assert_eq!(same[0].length(), whole.length());
    assert_eq!(same[0].geometry().domain(), whole.geometry().domain());
}
