//! Accuracy against closed forms and finite differences.
mod common;

use common::{Rng, circle, max_diff, norm, random_nurbs};
use contour_geom::{Arc, Curve, GeomError, Line, Nurbs, Parametric, distance, frame};
use std::f64::consts::{FRAC_1_SQRT_2, PI, TAU};

#[test]
fn circle_radius_error_below_1e12_everywhere() {
    for r in [0.5, 10.0, 250.0] {
        let c = circle(r);
        let mut worst: f64 = 0.0;
        let mut rng = Rng::new(1);
        for i in 0..=20_000 {
            let u = if i % 2 == 0 {
                i as f64 / 20_000.0
            } else {
                rng.unit()
            };
            let p = c.eval(u);
            worst = worst.max(((p[0] * p[0] + p[1] * p[1]).sqrt() - r).abs());
        }
        assert!(worst <= 1e-12, "r = {r}: radius error {worst:e}");
        let curve = Curve::from(c);
        assert!(
            (curve.length() - TAU * r).abs() <= 1e-12 * TAU * r,
            "length {}",
            curve.length()
        );
        // Curvature 1/r everywhere, zero torsion.
        for k in 0..=50 {
            let f = curve.frame_at_s(curve.length() * k as f64 / 50.0);
            assert!(
                (f.curvature - 1.0 / r).abs() <= 1e-9 / r,
                "kappa {}",
                f.curvature
            );
            assert!(f.torsion.abs() <= 1e-9 / r && f.curvature_rate.abs() <= 1e-8 / (r * r));
        }
    }
}

/// Fourth-order central difference of `f` at `u` with step `h`.
fn fd(f: impl Fn(f64) -> [f64; 6], u: f64, h: f64) -> [f64; 6] {
    let (a, b, c, d) = (f(u - 2.0 * h), f(u - h), f(u + h), f(u + 2.0 * h));
    std::array::from_fn(|i| (a[i] - 8.0 * b[i] + 8.0 * c[i] - d[i]) / (12.0 * h))
}

#[test]
fn nurbs_derivatives_match_finite_differences() {
    let mut rng = Rng::new(2);
    for _ in 0..200 {
        let c = random_nurbs(&mut rng, (1, 7), 6, true);
        let piece = rng.int(0, c.piece_count() - 1);
        let (a, b) = c.piece_range(piece);
        let u = rng.range(a, b);
        let h = 1e-3 * (b - a);
        // The piece's polynomial extrapolates smoothly, so differences never
        // straddle a knot.
        let d = c.derivs_in(piece, u);
        assert!(max_diff(&d.p, &c.point_in(piece, u)) <= 1e-12 * (1.0 + norm(&d.p)));
        let checks = [
            (fd(|x| c.derivs_in(piece, x).p, u, h), d.d1),
            (fd(|x| c.derivs_in(piece, x).d1, u, h), d.d2),
            (fd(|x| c.derivs_in(piece, x).d2, u, h), d.d3),
        ];
        for (k, (num, exact)) in checks.iter().enumerate() {
            let scale = 1.0 + norm(exact) + norm(num);
            assert!(
                max_diff(num, exact) <= 1e-6 * scale,
                "order {}: fd {num:?} vs {exact:?} (degree {})",
                k + 1,
                c.degree()
            );
        }
    }
}

fn helix(r: f64, turns: u32, travel: f64) -> Arc {
    let start = [r, 0.0, 0.0, 0.0, 0.0, 0.0];
    let end = [r, 0.0, travel, 0.0, 0.0, 0.0];
    Arc::new(
        start,
        end,
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        turns - 1,
        1e-9,
    )
    .unwrap()
}

#[test]
fn helix_length_curvature_torsion_match_closed_form() {
    for (r, turns, travel) in [
        (5.0, 1, 0.0),
        (5.0, 3, 12.0),
        (0.7, 10, -4.0),
        (40.0, 2, 300.0),
    ] {
        let arc = helix(r, turns, travel);
        let phi = TAU * turns as f64;
        let exact = ((r * phi).powi(2) + travel * travel).sqrt();
        let curve = Curve::from(arc);
        let rel = (curve.length() - exact).abs() / exact;
        assert!(rel <= 1e-12, "helix length rel error {rel:e}");
        let c = travel / phi;
        let kappa = r / (r * r + c * c);
        let tau = c / (r * r + c * c);
        for k in 0..=20 {
            let s = curve.length() * k as f64 / 20.0;
            let f = curve.frame_at_s(s);
            assert!((f.curvature - kappa).abs() <= 1e-10 * kappa);
            assert!(
                (f.torsion - tau).abs() <= 1e-10 * kappa,
                "tau {} vs {tau}",
                f.torsion
            );
            assert!(f.curvature_rate.abs() <= 1e-9 * kappa * kappa);
            assert!((norm(&f.tangent) - 1.0).abs() <= 1e-12);
            // Arc length is proportional to angle on a helix.
            let u = curve.u_at_s(s);
            assert!((u - phi * s / curve.length()).abs() <= 1e-11 * phi);
        }
    }
}

#[test]
fn spiral_length_matches_closed_form_and_ends_match() {
    // Radius 10 -> 10.02 over 1.25 turns with 3 mm travel.
    let start = [10.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let end = [0.0, 10.02, 3.0, 0.0, 0.0, 0.0];
    let arc = Arc::new(start, end, [0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 1, 0.05).unwrap();
    let phi = arc.sweep();
    assert!((phi - (TAU + PI / 2.0)).abs() < 1e-12);
    let k = 0.02 / phi;
    let c = 3.0 / phi;
    let a2 = k * k + c * c;
    let prim = |x: f64| 0.5 * (x * (x * x + a2).sqrt() + a2 * (x / a2.sqrt()).asinh());
    let exact = (prim(10.02) - prim(10.0)) / k;
    let curve = Curve::from(arc);
    assert!((curve.length() - exact).abs() <= 1e-12 * exact);
    assert!(distance(&curve.point_at_s(curve.length()), &end) <= 1e-12);
    assert!(distance(&curve.point_at_s(0.0), &start) <= 1e-12);
    // Radius grows linearly with angle.
    let p = arc.point(phi / 2.0);
    assert!(((p[0] * p[0] + p[1] * p[1]).sqrt() - 10.01).abs() <= 1e-12);
    // Outside the tolerance it is rejected.
    assert_eq!(
        Arc::new(start, end, [0.0; 3], [0.0, 0.0, 1.0], 0, 0.01).unwrap_err(),
        GeomError::Radius
    );
}

#[test]
fn arc_in_any_plane_with_rotary_axes() {
    // G18-like plane (axis -Y, i.e. G2 in XZ) with an A-axis move.
    let start = [0.0, 1.0, 0.0, 0.0, 0.0, 0.0];
    let end = [5.0, 1.0, 5.0, 90.0, 0.0, 0.0];
    let arc = Arc::new(start, end, [5.0, 1.0, 0.0], [0.0, -1.0, 0.0], 0, 1e-9).unwrap();
    assert!((arc.sweep() - PI / 2.0).abs() < 1e-12 || (arc.sweep() - 1.5 * PI).abs() < 1e-12);
    let p = arc.point(arc.sweep());
    assert!(max_diff(&p, &end) <= 1e-12, "{p:?}");
    let mid = arc.point(arc.sweep() / 2.0);
    assert!((mid[1] - 1.0).abs() < 1e-12 && (mid[3] - 45.0).abs() < 1e-12);
    let r = ((mid[0] - 5.0).powi(2) + mid[2].powi(2)).sqrt();
    assert!((r - 5.0).abs() < 1e-12);
    // Derivatives by finite differences.
    let d = arc.derivs(0.4);
    let num = fd(|x| arc.derivs(x).p, 0.4, 1e-3);
    assert!(max_diff(&num, &d.d1) <= 1e-9);
    let num2 = fd(|x| arc.derivs(x).d2, 0.4, 1e-3);
    assert!(max_diff(&num2, &d.d3) <= 1e-9);
}

#[test]
fn arc_length_inverse_round_trips_and_converges_fast() {
    let mut rng = Rng::new(3);
    for _ in 0..6 {
        let c = Curve::from(random_nurbs(&mut rng, (2, 7), 3, true));
        let mut cursor = Default::default();
        let mut two_or_less = 0;
        let n = 2000;
        for i in 0..=n {
            let s = c.length() * i as f64 / n as f64;
            let inv = c.table().u_at_s_cursor(s, &mut cursor);
            assert_eq!(inv, c.table().u_at_s(s));
            if inv.iterations <= 2 {
                two_or_less += 1;
            }
            assert!((c.s_at_u(inv.u) - s).abs() <= 1e-12 * c.length());
        }
        assert_eq!(two_or_less, n + 1, "inversion needed more than two steps");
        // s(u) agrees with chord sums, Richardson-extrapolated (chord error
        // is O(1/m²)): an independent check of the quadrature.
        let g = c.geometry();
        let (a, b) = g.domain();
        let chords = |m: usize| -> f64 {
            (0..m)
                .map(|k| {
                    let u0 = a + (b - a) * k as f64 / m as f64;
                    let u1 = a + (b - a) * (k + 1) as f64 / m as f64;
                    distance(&g.point(u0), &g.point(u1))
                })
                .sum()
        };
        let rich = (4.0 * chords(40_000) - chords(20_000)) / 3.0;
        assert!(
            (rich - c.length()).abs() <= 1e-9 * c.length(),
            "{rich} vs {}",
            c.length()
        );
    }
}

#[test]
fn derivatives_with_respect_to_s_are_consistent() {
    let mut rng = Rng::new(4);
    for _ in 0..10 {
        let c = Curve::from(random_nurbs(&mut rng, (3, 5), 6, true));
        for k in 1..20 {
            let s = c.length() * k as f64 / 20.0;
            let d = c.derivs_at_s(s);
            assert!((norm(&d.d1) - 1.0).abs() <= 1e-12);
            let h = 1e-4 * c.length();
            let num1 = fd(|x| c.point_at_s(x), s, h);
            let num2 = fd(|x| c.derivs_at_s(x).d1, s, h);
            let num3 = fd(|x| c.derivs_at_s(x).d2, s, h);
            assert!(max_diff(&num1, &d.d1) <= 1e-7, "{num1:?} {:?}", d.d1);
            assert!(max_diff(&num2, &d.d2) <= 1e-6 * (1.0 + norm(&d.d2)));
            assert!(max_diff(&num3, &d.d3) <= 1e-5 * (1.0 + norm(&d.d3)));
            // dκ/ds against a difference of κ.
            let f = frame(&d);
            let dk = (c.curvature_at_s(s + h) - c.curvature_at_s(s - h)) / (2.0 * h);
            assert!((dk - f.curvature_rate).abs() <= 1e-4 * (1.0 + f.curvature_rate.abs()));
        }
    }
}

#[test]
fn axis_bounds_cover_dense_samples() {
    let mut rng = Rng::new(5);
    let mut curves: Vec<Curve> = (0..6)
        .map(|_| Curve::from(random_nurbs(&mut rng, (3, 5), 6, true)))
        .collect();
    curves.push(Curve::from(helix(3.0, 2, 5.0)));
    for c in &curves {
        for i in 0..c.piece_count() {
            let (s0, s1) = c.piece_s_range(i);
            let b = c.axis_bounds(s0, s1);
            for k in 0..=500 {
                let d = c.derivs_at_s(s0 + (s1 - s0) * k as f64 / 500.0);
                for a in 0..6 {
                    assert!(
                        d.d1[a].abs() <= b.d1[a] + 1e-12,
                        "axis {a}: {} > {}",
                        d.d1[a],
                        b.d1[a]
                    );
                    assert!(
                        d.d2[a].abs() <= b.d2[a] + 1e-12,
                        "axis {a}: {} > {}",
                        d.d2[a],
                        b.d2[a]
                    );
                }
            }
        }
    }
}

#[test]
fn closest_point_finds_the_foot_of_the_perpendicular() {
    // Circle: the closest point to any off-centre point is radial.
    let c = Curve::from(circle(10.0));
    let mut rng = Rng::new(6);
    for _ in 0..100 {
        let ang = rng.range(0.0, TAU);
        let rad = rng.range(1.0, 30.0);
        let q = [
            rad * ang.cos(),
            rad * ang.sin(),
            rng.range(-3.0, 3.0),
            0.0,
            0.0,
            0.0,
        ];
        let cp = c.closest_point(&q);
        let expected = (((rad - 10.0).powi(2)) + q[2] * q[2]).sqrt();
        assert!(
            (cp.distance - expected).abs() <= 1e-9,
            "{} vs {expected}",
            cp.distance
        );
        assert!(distance(&c.point_at_s(cp.s), &cp.point) <= 1e-9);
    }
    // Multi-turn helix: a point pushed radially off turn 7 finds that turn.
    let h = Curve::from(helix(5.0, 10, 20.0));
    let theta = 7.3 * TAU;
    let on = h.geometry().point(theta);
    let q = [on[0] * 5.3 / 5.0, on[1] * 5.3 / 5.0, on[2], 0.0, 0.0, 0.0];
    let cp = h.closest_point(&q);
    assert!(
        (cp.distance - 0.3).abs() <= 1e-9 && (cp.u - theta).abs() <= 1e-7,
        "{cp:?}"
    );
    // Random curves: no dense sample is closer than the answer.
    for _ in 0..10 {
        let c = Curve::from(random_nurbs(&mut rng, (2, 5), 3, true));
        let q = [
            rng.range(-60.0, 60.0),
            rng.range(-60.0, 60.0),
            rng.range(-60.0, 60.0),
            0.0,
            0.0,
            0.0,
        ];
        let cp = c.closest_point(&q);
        let dense = (0..=5_000)
            .map(|k| distance(&c.point_at_s(c.length() * k as f64 / 5_000.0), &q))
            .fold(f64::INFINITY, f64::min);
        assert!(cp.distance <= dense + 1e-9, "{} > {dense}", cp.distance);
    }
}

#[test]
fn line_is_exact() {
    let a = [1.0, 2.0, 3.0, 10.0, 0.0, 0.0];
    let b = [4.0, 6.0, 3.0, 10.0, 0.0, 0.0];
    let c = Curve::from(Line::new(a, b).unwrap());
    assert!((c.length() - 5.0).abs() <= 1e-13);
    assert!(max_diff(&c.point_at_s(2.5), &[2.5, 4.0, 3.0, 10.0, 0.0, 0.0]) <= 1e-13);
    let f = c.frame_at_s(1.0);
    assert_eq!(f.curvature, 0.0);
    assert!(max_diff(&f.tangent, &[0.6, 0.8, 0.0, 0.0, 0.0, 0.0]) <= 1e-15);
    let bnd = c.axis_bounds(0.0, 5.0);
    assert!(max_diff(&bnd.d1, &[0.6, 0.8, 0.0, 0.0, 0.0, 0.0]) <= 1e-15 && bnd.d2 == [0.0; 6]);
    assert_eq!(Line::new(a, a).unwrap_err(), GeomError::ZeroLength);
}

#[test]
fn bezier_segments_are_nurbs() {
    // Quadratic Bézier (G5.1) equals its closed form.
    let p = [[0.0, 0.0], [1.0, 2.0], [3.0, 0.5]].map(|q| [q[0], q[1], 0.0, 0.0, 0.0, 0.0]);
    let b = Nurbs::bezier(p.to_vec(), vec![1.0; 3]).unwrap();
    for k in 0..=10 {
        let t = k as f64 / 10.0;
        let e: [f64; 6] = std::array::from_fn(|i| {
            (1.0 - t).powi(2) * p[0][i] + 2.0 * t * (1.0 - t) * p[1][i] + t * t * p[2][i]
        });
        assert!(max_diff(&b.eval(t), &e) <= 1e-14);
    }
    // A rational quadratic quarter circle.
    let q = [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0]].map(|q| [q[0], q[1], 0.0, 0.0, 0.0, 0.0]);
    let arc = Nurbs::bezier(q.to_vec(), vec![1.0, FRAC_1_SQRT_2, 1.0]).unwrap();
    let p = arc.eval(0.37);
    assert!(((p[0] * p[0] + p[1] * p[1]).sqrt() - 1.0).abs() <= 1e-15);
}

#[test]
fn closest_point_on_a_line_is_exact_at_and_near_its_samples() {
    // Query points exactly on the line, at the search's sample parameters and close to them:
    // the foot must be the point itself (Newton lands exactly; it must not bisect away).
    let c = Curve::from(Line::new([0.0; 6], [20.0, 0.0, 0.0, 0.0, 0.0, 0.0]).unwrap());
    for x in [
        0.0,
        2.5,
        2.5000001,
        12.3456,
        17.5,
        17.5005485677,
        19.9999,
        20.0,
    ] {
        let cp = c.closest_point(&[x, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(cp.distance <= 1e-12, "x = {x}: distance {:e}", cp.distance);
        assert!((cp.s - x).abs() <= 1e-12, "x = {x}: s = {}", cp.s);
    }
}
