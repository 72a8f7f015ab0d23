//! Closest point on a curve to a given point.

use crate::curve::Curve;
use crate::param::Parametric;
use crate::vector::{Point, distance, dot, sub};

/// Sample intervals per piece when searching for candidates.
const SAMPLES_PER_PIECE: usize = 64;
const NEWTON_ITER: u32 = 30;

/// Result of [`Curve::closest_point`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closest {
    /// Curve parameter of the closest point.
    pub u: f64,
    /// Arc length of the closest point (mm).
    pub s: f64,
    /// The closest point.
    pub point: Point,
    /// Its distance to the query point (mm).
    pub distance: f64,
}

impl Curve {
    /// Closest point on the curve to `q` (allocation-free).
    ///
    /// Every piece (knot span) is sampled at 65 equally spaced parameters; each
    /// discrete local minimum of the distance is refined by bracketed Newton
    /// on `g(u) = C'(u)·(C(u) − q)` (bisection when a step leaves the
    /// bracket); the best refined point or curve end wins. A minimum narrower
    /// than the sample spacing can be missed.
    pub fn closest_point(&self, q: &Point) -> Closest {
        let g = self.geometry();
        let (ua, ub) = g.domain();
        let mut best = (ua, distance(&g.point(ua), q));
        let end = distance(&g.point(ub), q);
        if end < best.1 {
            best = (ub, end);
        }
        for piece in 0..g.piece_count() {
            let (a, b) = g.piece_range(piece);
            let h = (b - a) / SAMPLES_PER_PIECE as f64;
            let dist = |k: usize| distance(&g.point_in(piece, a + h * k as f64), q);
            let (mut d_prev, mut d_cur) = (f64::INFINITY, dist(0));
            for k in 0..=SAMPLES_PER_PIECE {
                let d_next = if k < SAMPLES_PER_PIECE {
                    dist(k + 1)
                } else {
                    f64::INFINITY
                };
                if d_cur <= d_prev && d_cur <= d_next {
                    let lo = a + h * k.saturating_sub(1) as f64;
                    let hi = (a + h * (k + 1) as f64).min(b);
                    let u = refine(g, piece, q, a + h * k as f64, lo, hi);
                    let d = distance(&g.point_in(piece, u), q);
                    if d < best.1 {
                        best = (u, d);
                    }
                }
                d_prev = d_cur;
                d_cur = d_next;
            }
        }
        let (u, d) = best;
        Closest {
            u,
            s: self.s_at_u(u),
            point: g.point(u),
            distance: d,
        }
    }
}

/// Bracketed Newton for a stationary point of the distance on `[lo, hi]`.
fn refine<G: Parametric>(g: &G, piece: usize, q: &Point, u0: f64, mut lo: f64, mut hi: f64) -> f64 {
    let gfun = |u: f64| {
        let d = g.derivs_in(piece, u);
        let r = sub(&d.p, q);
        (dot(&d.d1, &r), dot(&d.d2, &r) + dot(&d.d1, &d.d1))
    };
    let (glo, ghi) = (gfun(lo).0, gfun(hi).0);
    if !(glo < 0.0 && ghi > 0.0) {
        // No sign change: the minimum sits at a bracket end.
        return u0;
    }
    let mut u = u0;
    for _ in 0..NEWTON_ITER {
        let (f, fp) = gfun(u);
        if f == 0.0 {
            // Exactly stationary (Newton lands here in one step on a line).
            return u;
        }
        if f > 0.0 {
            hi = u;
        } else {
            lo = u;
        }
        let mut next = u - f / fp;
        if !(next >= lo && next <= hi) {
            next = 0.5 * (lo + hi);
        }
        if libm::fabs(next - u) <= 4.0 * f64::EPSILON * (libm::fabs(u) + 1.0) {
            return next;
        }
        u = next;
    }
    u
}
