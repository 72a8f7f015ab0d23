//! Closest point on a curve to a given point.

use crate::arc::Arc;
use crate::curve::{Curve, Geometry};
use crate::line::Line;
use crate::param::Parametric;
use crate::vector::{Point, axpy, distance, dot, sub};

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
    /// A line is solved in closed form: the foot of the perpendicular, clamped to the
    /// segment (its parameter is its arc length); so is a circular arc (constant radius, no
    /// axial travel, A B C fixed): the radial projection, or the nearer end when that falls
    /// outside the sweep. On other curves every piece (knot span) is
    /// sampled at 65 equally spaced parameters; each discrete local minimum of the distance is refined by bracketed Newton
    /// on `g(u) = C'(u)·(C(u) − q)` (bisection when a step leaves the
    /// bracket); the best refined point or curve end wins. A minimum narrower
    /// than the sample spacing can be missed.
    pub fn closest_point(&self, q: &Point) -> Closest {
        let g = self.geometry();
        if let Some(c) = self.closest_closed_form(q) {
            return c;
        }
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
        self.closest_at(best)
    }

    /// A closest point near the parameter `u0`, for queries that move along the curve (a
    /// local search: its distance is that of a point of the curve, so it is never below the
    /// true distance, and equals it when the nearest point is the local minimum reached).
    ///
    /// Lines and circular arcs are solved in closed form as by [`Curve::closest_point`]. On other curves, from
    /// the point of [`Curve::closest_point`]'s sample grid nearest to `u0` the distance is
    /// followed downhill along the grid (across pieces) to a discrete local minimum, which is
    /// refined by the same bracketed Newton in the piece on either side of it.
    pub fn closest_point_near(&self, q: &Point, u0: f64) -> Closest {
        let g = self.geometry();
        if let Some(c) = self.closest_closed_form(q) {
            return c;
        }
        let pieces = g.piece_count();
        let last = pieces * SAMPLES_PER_PIECE;
        // Grid point `i` is sample `i % SAMPLES_PER_PIECE` of piece `i / SAMPLES_PER_PIECE`;
        // the end of a piece is the start of the next one.
        let at = |i: usize| -> (usize, f64) {
            let piece = (i / SAMPLES_PER_PIECE).min(pieces - 1);
            let (a, b) = g.piece_range(piece);
            let k = i - piece * SAMPLES_PER_PIECE;
            (piece, a + (b - a) * k as f64 / SAMPLES_PER_PIECE as f64)
        };
        let dist = |i: usize| {
            let (piece, u) = at(i);
            distance(&g.point_in(piece, u), q)
        };
        let piece0 = g.piece_of(u0);
        let (a, b) = g.piece_range(piece0);
        let k0 = libm::round((u0.clamp(a, b) - a) / (b - a) * SAMPLES_PER_PIECE as f64) as usize;
        let mut i = (piece0 * SAMPLES_PER_PIECE + k0).min(last);
        let mut d = dist(i);
        for step in [1usize, usize::MAX] {
            // Downhill forward, then backward.
            loop {
                let j = if step == 1 {
                    if i == last {
                        break;
                    }
                    i + 1
                } else {
                    if i == 0 {
                        break;
                    }
                    i - 1
                };
                let dj = dist(j);
                if dj >= d {
                    break;
                }
                (i, d) = (j, dj);
            }
        }
        let mut best = (at(i).1, d);
        // Refine in the piece the grid point ends and in the one it starts.
        let (piece, u) = at(i);
        let sides = [
            (piece, u),
            if i.is_multiple_of(SAMPLES_PER_PIECE) && i > 0 && i < last {
                (piece - 1, g.piece_range(piece - 1).1)
            } else {
                (piece, u)
            },
        ];
        for (piece, u) in sides {
            let (a, b) = g.piece_range(piece);
            let h = (b - a) / SAMPLES_PER_PIECE as f64;
            let r = refine(g, piece, q, u, (u - h).max(a), (u + h).min(b));
            let dr = distance(&g.point_in(piece, r), q);
            if dr < best.1 {
                best = (r, dr);
            }
        }
        self.closest_at(best)
    }

    /// The closest point of a line or a circular arc, `None` for other curves.
    #[inline]
    fn closest_closed_form(&self, q: &Point) -> Option<Closest> {
        match self.geometry() {
            Geometry::Line(l) => Some(closest_on_line(l, q)),
            Geometry::Arc(a) => {
                let u = closest_on_circle(a, q)?;
                let point = a.point(u);
                Some(Closest {
                    u,
                    s: self.s_at_u(u),
                    point,
                    distance: distance(&point, q),
                })
            }
            Geometry::Nurbs(_) => None,
        }
    }

    /// The [`Closest`] of parameter and distance `(u, d)`.
    fn closest_at(&self, (u, d): (f64, f64)) -> Closest {
        Closest {
            u,
            s: self.s_at_u(u),
            point: self.geometry().point(u),
            distance: d,
        }
    }
}

/// The foot of the perpendicular from `q` on `l`, clamped to the segment.
#[inline]
fn closest_on_line(l: &Line, q: &Point) -> Closest {
    let start = l.start();
    let dir = l.derivs_in(0, 0.0).d1;
    let u = dot(&sub(q, &start), &dir).clamp(0.0, l.length());
    let point = axpy(&start, u, &dir);
    Closest {
        u,
        s: u,
        point,
        distance: distance(&point, q),
    }
}

/// The parameter (angle) of the point of `a` nearest to `q` when `a` is a circular arc
/// (`None` for helices, spirals and arcs that move A, B or C).
///
/// With `C(θ) = c + r (cos θ e1 + sin θ e2)`, `|C(θ) − q|²` falls with the angle between `θ`
/// and the direction of `q − c` in the plane, so the foot is that direction when the sweep
/// holds it, else the nearer end.
fn closest_on_circle(a: &Arc, q: &Point) -> Option<f64> {
    let (r0, r1) = a.radii();
    let sweep = a.sweep();
    if r0 != r1 || a.axial_travel() != 0.0 {
        return None;
    }
    let d = a.derivs_in(0, 0.0);
    if d.d1[3..] != [0.0; 3] {
        return None;
    }
    // C'(0) = r e2, C''(0) = −r e1, so the centre (at the arc's height) is C(0) + C''(0).
    let v = sub(q, &axpy(&d.p, 1.0, &d.d2));
    let (x, y) = (-dot(&v, &d.d2), dot(&v, &d.d1));
    let mut theta = libm::atan2(y, x);
    if theta < 0.0 {
        theta += core::f64::consts::TAU;
    }
    if theta <= sweep {
        return Some(theta);
    }
    let (d0, d1) = (distance(&a.point(0.0), q), distance(&a.point(sweep), q));
    Some(if d0 <= d1 { 0.0 } else { sweep })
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The smallest distance from `q` to 20 001 points of `c`, equally spaced in arc length.
    fn dense(c: &Curve, q: &Point) -> f64 {
        (0..=20_000)
            .map(|k| distance(&c.point_at_s(c.length() * k as f64 / 20_000.0), q))
            .fold(f64::INFINITY, f64::min)
    }

    /// Query points around the XY plane, a fixed pseudo-random sequence.
    fn queries() -> impl Iterator<Item = Point> {
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..200).map(move |_| {
            [
                30.0 * next() - 15.0,
                30.0 * next() - 15.0,
                4.0 * next() - 2.0,
                0.0,
                0.0,
                0.0,
            ]
        })
    }

    #[test]
    fn circular_arcs_are_solved_in_closed_form() {
        // Three quarters of a circle of radius 5 about (1, 2, 0.5), and a full turn and a half.
        for (end, turns) in [([1.0, -3.0], 0), ([-4.0, 2.0], 1)] {
            let arc = Arc::new(
                [6.0, 2.0, 0.5, 0.0, 0.0, 0.0],
                [end[0], end[1], 0.5, 0.0, 0.0, 0.0],
                [1.0, 2.0, 0.0],
                [0.0, 0.0, 1.0],
                turns,
                1e-9,
            )
            .unwrap();
            assert!(closest_on_circle(&arc, &[0.0; 6]).is_some());
            let c = Curve::from(arc);
            for q in queries() {
                let cp = c.closest_point(&q);
                let d = dense(&c, &q);
                // The dense points are at most 1.2e-3 mm apart: within 1e-6 of the foot.
                assert!(
                    cp.distance <= d + 1e-12 && cp.distance >= d - 1e-6,
                    "{cp:?} vs {d}"
                );
                assert!((distance(&cp.point, &q) - cp.distance).abs() <= 1e-12);
                assert!(distance(&c.point_at_s(cp.s), &cp.point) <= 1e-9);
            }
        }
        // A helix is not circular: the generic search.
        let helix = Arc::new(
            [5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [5.0, 0.0, 3.0, 0.0, 0.0, 0.0],
            [0.0; 3],
            [0.0, 0.0, 1.0],
            1,
            1e-9,
        )
        .unwrap();
        assert!(closest_on_circle(&helix, &[0.0; 6]).is_none());
    }

    #[test]
    fn the_search_near_a_parameter_finds_the_local_foot() {
        // A two-turn helix: from the right turn the local search is exact, from the other
        // turn it finds a farther point, never a nearer one than the global search.
        let helix = Curve::from(
            Arc::new(
                [5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                [5.0, 0.0, 8.0, 0.0, 0.0, 0.0],
                [0.0; 3],
                [0.0, 0.0, 1.0],
                1,
                1e-9,
            )
            .unwrap(),
        );
        let g = helix.geometry();
        for k in 1..40 {
            let u = 4.0 * core::f64::consts::PI * k as f64 / 40.0;
            let on = g.point(u);
            let q = [on[0] * 1.05, on[1] * 1.05, on[2] + 0.01, 0.0, 0.0, 0.0];
            let global = helix.closest_point(&q);
            let near = helix.closest_point_near(&q, u + 0.05);
            assert!(
                (near.distance - global.distance).abs() <= 1e-12,
                "{near:?} {global:?}"
            );
            assert!((near.u - u).abs() < 0.01, "{} vs {u}", near.u);
            let other = u + if u < core::f64::consts::TAU {
                1.0
            } else {
                -1.0
            } * core::f64::consts::TAU;
            let far = helix.closest_point_near(&q, other);
            assert!(far.distance >= global.distance - 1e-12);
            assert!(far.distance > global.distance + 1.0, "{far:?}");
        }
    }
}
