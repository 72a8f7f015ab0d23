//! Random rational NURBS against an independent implementation (curvo 0.3).
mod common;

use common::{Rng, random_nurbs};
use contour_geom::{Curve, Nurbs, Parametric};
use curvo::prelude::NurbsCurve3D;
use nalgebra::Point4;

fn to_curvo(c: &Nurbs) -> NurbsCurve3D<f64> {
    let pts = (0..c.control_point_count())
        .map(|i| {
            let p = c.control_point(i);
            let w = c.weight(i);
            Point4::new(p[0] * w, p[1] * w, p[2] * w, w)
        })
        .collect();
    NurbsCurve3D::try_new(c.degree(), pts, c.knots().to_vec()).unwrap()
}

/// `|a - b| <= tol * max(1, |b|)` on the XYZ components.
fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    let nb = b.iter().map(|x| x * x).sum::<f64>().sqrt();
    let d = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt();
    d <= tol * nb.max(1.0)
}

#[test]
fn random_rational_nurbs_agree_with_curvo() {
    let mut rng = Rng::new(42);
    let mut worst = [0.0f64; 4];
    for _ in 0..150 {
        let c = random_nurbs(&mut rng, (1, 7), 3, true);
        let o = to_curvo(&c);
        let (a, b) = c.domain();
        for k in 0..=40 {
            // Include the domain ends and the knots themselves.
            let u = if k % 4 == 0 {
                c.knots()[(k / 4).min(c.knots().len() - 1)]
            } else {
                rng.range(a, b)
            };
            let d = c.eval_derivs(u);
            let p = o.point_at(u);
            let od = o.rational_derivatives(u, 3);
            let ours = [d.p, d.d1, d.d2, d.d3];
            let theirs = [
                [p.x, p.y, p.z],
                [od[1].x, od[1].y, od[1].z],
                [od[2].x, od[2].y, od[2].z],
                [od[3].x, od[3].y, od[3].z],
            ];
            for order in 0..4 {
                if order > c.degree() && c.degree() == 1 {
                    continue;
                }
                let x = &ours[order][..3];
                let y = &theirs[order];
                let nb = y.iter().map(|v| v * v).sum::<f64>().sqrt().max(1.0);
                let e = x
                    .iter()
                    .zip(y)
                    .map(|(p, q)| (p - q).powi(2))
                    .sum::<f64>()
                    .sqrt()
                    / nb;
                worst[order] = worst[order].max(e);
                assert!(
                    close(x, y, 1e-12),
                    "degree {} order {order} at u = {u}: {x:?} vs {y:?}",
                    c.degree()
                );
            }
            assert!(close(&c.eval(u)[..3], &theirs[0], 1e-12));
        }
    }
    println!("worst relative differences (p, d1, d2, d3): {worst:?}");
}

#[test]
fn length_agrees_with_quadrature_of_curvo_speed() {
    let mut rng = Rng::new(43);
    for _ in 0..20 {
        let c = random_nurbs(&mut rng, (1, 7), 3, true);
        let o = to_curvo(&c);
        let speed = |u: f64| o.rational_derivatives(u, 1)[1].norm();
        // Composite 3-point Gauss-Legendre on every knot span (interior
        // nodes only, so derivative jumps at knots do not matter).
        let (x3, w3) = ((0.6f64).sqrt(), [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0]);
        let mut reference = 0.0;
        for i in 0..c.piece_count() {
            let (a, b) = c.piece_range(i);
            let n = 2000;
            let h = (b - a) / n as f64;
            for k in 0..n {
                let m = a + h * (k as f64 + 0.5);
                for (j, x) in [-x3, 0.0, x3].iter().enumerate() {
                    reference += 0.5 * h * w3[j] * speed(m + 0.5 * h * x);
                }
            }
        }
        let ours = Curve::from(c.clone()).length();
        assert!(
            (ours - reference).abs() <= 1e-12 * reference,
            "{ours} vs {reference}"
        );
        // curvo's own `try_length` is not used as the reference: it applies
        // a fixed (16 + p)-point rule per Bézier segment and differs by up to
        // ~4e-4 relative on these strongly rational curves.
    }
}
