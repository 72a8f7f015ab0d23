use super::solve::{basis, combine, find_span, values};
use super::*;
use contour_geom::Parametric;

fn p(x: f64, y: f64) -> Point {
    [x, y, 0.0, 0.0, 0.0, 0.0]
}

/// The basis functions and their derivatives agree with the geometry kernel's NURBS.
#[test]
fn basis_matches_the_kernel() {
    let knots = alloc::vec![0.0, 0.0, 0.0, 0.0, 0.7, 1.5, 2.0, 3.1, 3.1, 3.1, 3.1];
    let points: Vec<Point> = (0..7).map(|i| p(i as f64, (i * i % 5) as f64)).collect();
    let nurbs = Nurbs::non_rational(3, knots.clone(), points.clone()).unwrap();
    for k in 0..=40 {
        let t = 3.1 * k as f64 / 40.0;
        let span = find_span(&knots, DEGREE, t);
        let b = basis(&knots, span, t);
        assert_eq!(values(&knots, span, t), b[0]);
        let d = nurbs.derivs(t);
        for (order, want) in [(0, d.p), (1, d.d1), (2, d.d2), (3, d.d3)] {
            let got = combine(&b[order], &points[span - DEGREE..]);
            for a in 0..2 {
                assert!(
                    (got[a] - want[a]).abs() < 1e-9,
                    "t {t} order {order}: {got:?} vs {want:?}"
                );
            }
        }
    }
}

/// Noisy points along a gentle arc: the fit keeps the band and averages the noise (its
/// curvature stays near the arc's, where interpolating the points would not).
#[test]
fn a_fit_averages_rounding_noise_inside_the_band() {
    let radius = 50.0;
    let vertices: Vec<Point> = (0..=400)
        .map(|i| {
            let a = 0.05 * i as f64 / radius;
            let round = |v: f64| libm::round(v * 1000.0) / 1000.0;
            p(
                round(radius * libm::sin(a)),
                round(radius * (1.0 - libm::cos(a))),
            )
        })
        .collect();
    let last = vertices.len() - 1;
    let end = 0.05 * last as f64 / radius;
    let params = chord_params(&vertices);
    let problem = Problem {
        vertices: &vertices,
        params: &params,
        start: &Start::Tangent(p(1.0, 0.0)),
        end_direction: p(libm::cos(end), libm::sin(end)),
        band_mm: 0.005,
        span_mm: 2.0,
        min_span_mm: 0.05,
        ends: [OffLines::default(); 2],
        end_curvatures_per_mm: [0.0; 2],
    };
    let fitted = fit(&problem).expect("fits");
    assert!(fitted.deviation_mm <= 0.005);
    // Every vertex within the band, checked directly on a fine sampling.
    let n = &fitted.nurbs;
    for (t, v) in params.iter().zip(&vertices) {
        let e = norm(&crate::point::sub(&n.eval(*t), v));
        assert!(e <= fitted.deviation_mm + 1e-12, "vertex off by {e}");
    }
    // Curvature within 10 % of the arc's away from the ends.
    let curve = contour_geom::Curve::from(n.clone());
    let len = curve.length();
    for k in 1..100 {
        let s = len * (0.2 + 0.6 * k as f64 / 100.0);
        let kappa = curve.curvature_at_s(s);
        assert!(
            (kappa * radius - 1.0).abs() < 0.1,
            "curvature {kappa} at {s}"
        );
    }
}

/// A band used up by the straight ends (zero or less, on every line or on the lines of
/// both ends together) fits nothing, and says so.
#[test]
fn no_band_no_fit() {
    let vertices: Vec<Point> = (0..=40).map(|i| p(0.05 * i as f64, 0.0)).collect();
    let params = chord_params(&vertices);
    let off = |deviation_mm| OffLines {
        lines: 40,
        deviation_mm,
    };
    for (band_mm, ends) in [
        (0.0, [OffLines::default(); 2]),
        (-0.001, [OffLines::default(); 2]),
        (f64::NAN, [OffLines::default(); 2]),
        (0.01, [off(0.006), off(0.004)]),
    ] {
        let problem = Problem {
            vertices: &vertices,
            params: &params,
            start: &Start::Tangent(p(1.0, 0.0)),
            end_direction: p(1.0, 0.0),
            band_mm,
            span_mm: 2.0,
            min_span_mm: 0.05,
            ends,
            end_curvatures_per_mm: [0.0; 2],
        };
        assert!(fit(&problem).is_none(), "band {band_mm}");
    }
}

/// A straight end's deviation lowers the band of the lines at its own end only.
#[test]
fn an_end_lowers_the_band_of_its_own_lines() {
    let vertices: Vec<Point> = (0..=40).map(|i| p(0.05 * i as f64, 0.0)).collect();
    let params = chord_params(&vertices);
    let problem = Problem {
        vertices: &vertices,
        params: &params,
        start: &Start::Tangent(p(1.0, 0.0)),
        end_direction: p(1.0, 0.0),
        band_mm: 0.01,
        span_mm: 2.0,
        min_span_mm: 0.05,
        ends: [
            OffLines {
                lines: 3,
                deviation_mm: 0.002,
            },
            OffLines {
                lines: 2,
                deviation_mm: 0.001,
            },
        ],
        end_curvatures_per_mm: [0.0; 2],
    };
    let bands: Vec<f64> = (0..40).map(|i| problem.band_of(i)).collect();
    assert!(
        bands[..3].iter().all(|&b| (b - 0.008).abs() < 1e-15),
        "{bands:?}"
    );
    assert!(bands[3..38].iter().all(|&b| b == 0.01), "{bands:?}");
    assert!(
        bands[38..].iter().all(|&b| (b - 0.009).abs() < 1e-15),
        "{bands:?}"
    );
}
