//! Shared helpers for the integration tests: a deterministic random source
//! and random NURBS curves.
#![allow(dead_code)]

use contour_geom::{Nurbs, Point};

/// xorshift64* generator (deterministic, seedable).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
    pub fn int(&mut self, a: usize, b: usize) -> usize {
        a + (self.next_u64() % (b - a + 1) as u64) as usize
    }
}

/// Random clamped rational NURBS: degree in `degrees`, `dim` active axes,
/// interior knots with occasional repeats (multiplicity up to the degree),
/// weights in [0.3, 3], coordinates in [-50, 50], domain [u0, u0 + span].
pub fn random_nurbs(rng: &mut Rng, degrees: (usize, usize), dim: usize, rational: bool) -> Nurbs {
    let p = rng.int(degrees.0, degrees.1);
    let n_pts = rng.int(p + 1, p + 8);
    let u0 = rng.range(-2.0, 2.0);
    let span = rng.range(0.5, 5.0);
    let n_int = n_pts - p - 1;
    let mut interior = Vec::with_capacity(n_int);
    while interior.len() < n_int {
        let v = rng.range(0.05, 0.95);
        let rep = if rng.unit() < 0.2 {
            rng.int(1, p).min(n_int - interior.len())
        } else {
            1
        };
        for _ in 0..rep {
            interior.push(v);
        }
    }
    interior.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let mut knots = vec![u0; p + 1];
    knots.extend(interior.iter().map(|t| u0 + span * t));
    knots.extend(std::iter::repeat_n(u0 + span, p + 1));
    let points: Vec<Point> = (0..n_pts)
        .map(|_| {
            let mut q = [0.0; 6];
            for c in q.iter_mut().take(dim) {
                *c = rng.range(-50.0, 50.0);
            }
            q
        })
        .collect();
    let weights = (0..n_pts)
        .map(|_| if rational { rng.range(0.3, 3.0) } else { 1.0 })
        .collect();
    Nurbs::new(p, knots, points, weights).expect("valid random curve")
}

/// Full circle of radius `r` about the origin in XY as a rational quadratic
/// NURBS with 9 control points.
pub fn circle(r: f64) -> Nurbs {
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let pts = [
        [r, 0.0],
        [r, r],
        [0.0, r],
        [-r, r],
        [-r, 0.0],
        [-r, -r],
        [0.0, -r],
        [r, -r],
        [r, 0.0],
    ];
    let points = pts
        .iter()
        .map(|q| [q[0], q[1], 0.0, 0.0, 0.0, 0.0])
        .collect();
    let weights = (0..9).map(|i| if i % 2 == 1 { h } else { 1.0 }).collect();
    let knots = vec![
        0.0, 0.0, 0.0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1.0, 1.0, 1.0,
    ];
    Nurbs::new(2, knots, points, weights).unwrap()
}

/// Largest component-wise absolute difference.
pub fn max_diff(a: &Point, b: &Point) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Euclidean norm.
pub fn norm(a: &Point) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}
