//! Closest point on a curve to a given point.

use crate::arc::Arc;
use crate::curve::{Curve, Geometry};
use crate::line::Line;
use crate::param::Parametric;
use crate::vector::{Point, axpy, distance, dot, sub};

/// Sample intervals per piece when searching for candidates.
const SAMPLES_PER_PIECE: usize = 64;
const NEWTON_ITER: u32 = 30;
/// The global search halves a stretch between two samples whose arc length exceeds its chord
/// by more than this fraction (the curve turns back or loops between them).
const SPLIT_EXCESS: f64 = 1e-3;
/// Stretches shorter than this (mm of arc) are never halved: no point of one is farther than
/// this from its end samples.
const MIN_SPLIT_ARC_MM: f64 = 1e-9;
/// Most halvings of one stretch between two grid samples.
const MAX_SPLIT_DEPTH: u32 = 30;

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

/// One sample of the global search: parameter, arc length (mm), point, `g = C'·(C − q)`
/// (its sign along the curve where the parametric speed vanishes, see [`stationarity`])
/// and distance to the query point (mm).
#[derive(Debug, Clone, Copy)]
struct Probe {
    u: f64,
    s: f64,
    p: Point,
    g: f64,
    d: f64,
}

impl Curve {
    /// Closest point on the curve to `q` (allocation-free).
    ///
    /// A line is solved in closed form: the foot of the perpendicular, clamped to the
    /// segment (its parameter is its arc length); so is a circular arc (constant radius, no
    /// axial travel, A B C fixed): the radial projection, or the nearer end when that falls
    /// outside the sweep. On other curves every piece (knot span) is sampled at 65 equally
    /// spaced parameters; a stretch between two samples whose arc length exceeds the chord by
    /// more than 0.1 % (the curve turns back or loops in it, as near a vanishing parametric
    /// speed) is halved until it does not, or until it is shorter than 1e-9 mm. Every
    /// stretch on which `g(u) = C'(u)·(C(u) − q)` goes from negative to positive holds a
    /// local minimum of the distance, refined by bracketed Newton (bisection when a step
    /// leaves the bracket; where the parametric speed vanishes, as at a NURBS end whose last
    /// control points coincide, `g` is replaced by the rate of the distance along the curve,
    /// see `stationarity`); the nearest refined point or sample wins. Stretches that cannot
    /// hold a nearer point (the distance changes by at most the arc length along the curve)
    /// are skipped.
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
            let u_at = |k: usize| {
                if k == SAMPLES_PER_PIECE {
                    b
                } else {
                    a + h * k as f64
                }
            };
            // The grid's distances first: a stretch whose ends are farther than the best
            // distance by more than half its arc length cannot hold a nearer point, and no
            // stretch is longer than the piece.
            let mut d = [0.0; SAMPLES_PER_PIECE + 1];
            for (k, dk) in d.iter_mut().enumerate() {
                *dk = distance(&g.point_in(piece, u_at(k)), q);
                if *dk < best.1 {
                    best = (u_at(k), *dk);
                }
            }
            let (sa, sb) = self.piece_s_range(piece);
            let mut left: Option<Probe> = None;
            for k in 1..=SAMPLES_PER_PIECE {
                if 0.5 * (d[k - 1] + d[k] - (sb - sa)) >= best.1 {
                    left = None;
                    continue;
                }
                let l = left.unwrap_or_else(|| self.probe(piece, u_at(k - 1), q));
                let r = self.probe(piece, u_at(k), q);
                self.search_between(piece, q, &l, &r, 0, &mut best);
                left = Some(r);
            }
        }
        self.closest_at(best)
    }

    /// The sample of the global search at parameter `u` of `piece`.
    fn probe(&self, piece: usize, u: f64, q: &Point) -> Probe {
        let (p, _, _, rate) = stationarity(self.geometry(), piece, q, u);
        Probe {
            u,
            s: self.s_at_u(u),
            p,
            g: rate,
            d: distance(&p, q),
        }
    }

    /// Lowers `best` (parameter, distance) to the nearest point of the stretch of `piece`
    /// between the samples `l` and `r` (see [`Curve::closest_point`]).
    fn search_between(
        &self,
        piece: usize,
        q: &Point,
        l: &Probe,
        r: &Probe,
        depth: u32,
        best: &mut (f64, f64),
    ) {
        for p in [l, r] {
            if p.d < best.1 {
                *best = (p.u, p.d);
            }
        }
        let arc = r.s - l.s;
        // No point of the stretch is nearer than this.
        if 0.5 * (l.d + r.d - arc) >= best.1 {
            return;
        }
        if depth < MAX_SPLIT_DEPTH
            && arc > MIN_SPLIT_ARC_MM
            && arc > (1.0 + SPLIT_EXCESS) * distance(&l.p, &r.p)
        {
            let m = self.probe(piece, 0.5 * (l.u + r.u), q);
            self.search_between(piece, q, l, &m, depth + 1, best);
            self.search_between(piece, q, &m, r, depth + 1, best);
            return;
        }
        if l.g < 0.0 && r.g > 0.0 {
            let g = self.geometry();
            let start = if l.d <= r.d { l.u } else { r.u };
            let u = bracketed_newton(g, piece, q, start, l.u, r.u);
            let d = distance(&g.point_in(piece, u), q);
            if d < best.1 {
                *best = (u, d);
            }
        }
    }

    /// A closest point near the parameter `u0`, for queries that move along the curve (a
    /// local search: its distance is that of a point of the curve, so it is never below the
    /// true distance, and equals it when the nearest point is the local minimum reached).
    ///
    /// Lines and circular arcs are solved in closed form as by [`Curve::closest_point`]. On other curves, from
    /// the point of [`Curve::closest_point`]'s sample grid nearest to `u0` the distance is
    /// followed downhill along the grid (across pieces) to a discrete local minimum, which is
    /// refined by the same bracketed Newton in the piece on either side of it. Where the curve
    /// turns back or loops between two grid points of that walk or next to it (arc length
    /// more than 0.1 % above the chord), those stretches are searched as
    /// [`Curve::closest_point`] searches them.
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
        let start = (piece0 * SAMPLES_PER_PIECE + k0).min(last);
        let mut i = start;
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
        // Where the curve turns back or loops between two grid points of the walk (near a
        // vanishing parametric speed), the grid cannot tell its branches apart: then every
        // stretch of the walk, and one more on each side, is searched as the global search
        // does.
        let stretch = |j: usize| {
            let piece = (j / SAMPLES_PER_PIECE).min(pieces - 1);
            let ub = if (j + 1).is_multiple_of(SAMPLES_PER_PIECE) {
                g.piece_range(piece).1
            } else {
                at(j + 1).1
            };
            (piece, at(j).1, ub)
        };
        let (j0, j1) = (start.min(i).saturating_sub(1), start.max(i).min(last - 1));
        let tangled = (j0..=j1).any(|j| {
            let (piece, ua, ub) = stretch(j);
            let arc = self.s_at_u(ub) - self.s_at_u(ua);
            let chord = distance(&g.point_in(piece, ua), &g.point_in(piece, ub));
            arc > MIN_SPLIT_ARC_MM && arc > (1.0 + SPLIT_EXCESS) * chord
        });
        if tangled {
            for j in j0..=j1 {
                let (piece, ua, ub) = stretch(j);
                let (l, r) = (self.probe(piece, ua, q), self.probe(piece, ub, q));
                self.search_between(piece, q, &l, &r, 0, &mut best);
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

/// Below this fraction of `|C''|`, `|C'|` counts as zero in [`stationarity`] (far above the
/// rounding of an exact zero, far below any speed that matters over the grid's steps).
const ZERO_SPEED: f64 = 1e-12;

/// The point `C(u)` of `piece`, `g(u) = C'(u)·(C(u) − q)`, its derivative `g'(u)`, and the
/// rate whose sign says whether the distance to `q` grows along the curve at `u`: `g` itself,
/// except where the
/// parametric speed vanishes (`|C'| ≤ ZERO_SPEED·|C''|`, as at a NURBS end whose last control
/// points coincide), where `g` is zero although the distance is not stationary there. The
/// tangent then is the limit of `C'/|C'|`: `−C''` arriving at the point (in the upper half of
/// the piece), `+C''` leaving it (in the lower half), and the rate is `∓C''·(C − q)`.
#[inline]
fn stationarity<G: Parametric>(g: &G, piece: usize, q: &Point, u: f64) -> (Point, f64, f64, f64) {
    let d = g.derivs_in(piece, u);
    let r = sub(&d.p, q);
    let f = dot(&d.d1, &r);
    let fp = dot(&d.d2, &r) + dot(&d.d1, &d.d1);
    let speed2 = dot(&d.d1, &d.d1);
    let bend2 = dot(&d.d2, &d.d2);
    if speed2 > ZERO_SPEED * ZERO_SPEED * bend2 || bend2 == 0.0 {
        return (d.p, f, fp, f);
    }
    let (a, b) = g.piece_range(piece);
    let side = if u - a < b - u { 1.0 } else { -1.0 };
    (d.p, f, fp, side * dot(&d.d2, &r))
}

/// Bracketed Newton for a local minimum of the distance next to the grid point `u0`, whose
/// grid neighbours are `lo` and `hi`.
///
/// A minimum is where `g(u) = C'(u)·(C(u) − q)` goes from negative to positive: in
/// `[lo, u0]` when `g(u0) > 0`, in `[u0, hi]` when `g(u0) < 0`. The bracket is that half, not
/// `[lo, hi]`: where the curve turns back within two grid steps (a hairpin or a small loop),
/// `[lo, hi]` also holds a maximum of the distance, `g` has the same sign at both of its
/// ends, and the minimum would be lost.
fn refine<G: Parametric>(g: &G, piece: usize, q: &Point, u0: f64, lo: f64, hi: f64) -> f64 {
    let rate = |u: f64| stationarity(g, piece, q, u).3;
    let g0 = rate(u0);
    if g0 == 0.0 {
        return u0;
    }
    let (lo, hi) = if g0 > 0.0 { (lo, u0) } else { (u0, hi) };
    if !(lo < hi && rate(lo) < 0.0 && rate(hi) > 0.0) {
        // No sign change: the minimum sits at the grid point.
        return u0;
    }
    bracketed_newton(g, piece, q, u0, lo, hi)
}

/// Newton from `u0` for the root of `g(u) = C'(u)·(C(u) − q)` in `[lo, hi]`, where
/// `g(lo) < 0 < g(hi)`; a step leaving the bracket is replaced by bisection.
fn bracketed_newton<G: Parametric>(
    g: &G,
    piece: usize,
    q: &Point,
    u0: f64,
    mut lo: f64,
    mut hi: f64,
) -> f64 {
    let mut u = u0;
    for _ in 0..NEWTON_ITER {
        let (_, f, fp, rate) = stationarity(g, piece, q, u);
        if rate == 0.0 {
            // Exactly stationary (Newton lands here in one step on a line).
            return u;
        }
        if rate > 0.0 {
            hi = u;
        } else {
            lo = u;
        }
        // Where the parametric speed vanishes `f` does too, but the distance still changes
        // along the curve: bisect.
        let mut next = if f != 0.0 {
            u - f / fp
        } else {
            0.5 * (lo + hi)
        };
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

    /// The G5 cubic of `closed_spline_loop` (crates/plan/tests/random_programs.rs): it
    /// starts and ends at the origin, and its parametric speed nearly vanishes twice, so it
    /// turns back within a grid step near u = 0.09 and has a near-cusp of radius 0.15 µm at
    /// u = 0.702, whose branches pass within micrometres of each other.
    fn hairpin() -> Curve {
        let p = |x: f64, y: f64| [x, y, 0.0, 0.0, 0.0, 0.0];
        Curve::from(
            crate::Nurbs::new(
                3,
                alloc::vec![0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0],
                alloc::vec![
                    p(0.0, 0.0),
                    p(1.3058, -0.1981),
                    p(-5.6965, 1.2062),
                    p(0.0, 0.0)
                ],
                alloc::vec![1.0; 4],
            )
            .unwrap(),
        )
    }

    #[test]
    fn points_of_a_curve_that_turns_back_are_found_on_it() {
        let c = hairpin();
        assert!(c.curvature_at_s(c.s_at_u(0.702)) > 5000.0);
        // Points of the curve, densest around the places where it turns back.
        let us = (0..=2000)
            .map(|k| k as f64 / 2000.0)
            .chain((0..=400).map(|k| 0.06 + 0.05 * k as f64 / 400.0))
            .chain((0..=400).map(|k| 0.68 + 0.05 * k as f64 / 400.0));
        for u in us {
            let q = c.geometry().point(u);
            let global = c.closest_point(&q);
            assert!(global.distance <= 1e-12, "u = {u}: {global:?}");
            // From the foot of a nearby point, as the verifier tracks a trace.
            for near in [u - 1e-3, u + 1e-3] {
                let local = c.closest_point_near(&q, near.clamp(0.0, 1.0));
                assert!(local.distance <= 1e-12, "u = {u} from {near}: {local:?}");
            }
        }
        // Off the curve the search still matches a dense one.
        for q in queries().take(50) {
            let q = [0.02 * q[0], 0.02 * q[1], 0.0, 0.0, 0.0, 0.0];
            let shifted = [q[0] - 2.2646, q[1] + 0.7, 0.0, 0.0, 0.0, 0.0];
            for q in [q, shifted] {
                let cp = c.closest_point(&q);
                let d = dense(&c, &q);
                assert!(cp.distance <= d + 1e-12, "{cp:?} vs {d}");
            }
        }
    }

    /// A quartic whose first two and last two control points coincide: its parametric speed
    /// vanishes at both ends, where `C'·(C − q)` is zero although the distance is not
    /// stationary. Points just off the curve near either end are found at their feet, not
    /// at the end points (the search used to stop there: 1.8e-3 mm for a point 4.4e-8 mm
    /// off the curve 4e-3 mm before the end).
    #[test]
    fn points_near_a_zero_speed_end_are_found_at_their_feet() {
        let p = |x: f64, y: f64| [x, y, 0.0, 0.0, 0.0, 0.0];
        let c = Curve::from(
            crate::Nurbs::new(
                4,
                alloc::vec![0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0],
                alloc::vec![
                    p(0.0, 0.0),
                    p(0.0, 0.0),
                    p(5.0, 6.0),
                    p(10.0, 0.0),
                    p(10.0, 0.0)
                ],
                alloc::vec![1.0; 5],
            )
            .unwrap(),
        );
        let len = c.length();
        for s in [
            1e-5,
            1e-4,
            1e-3,
            4e-3,
            2e-2,
            len - 2e-2,
            len - 4e-3,
            len - 1e-3,
            len - 1e-5,
        ] {
            let on = c.derivs_at_s(s);
            let off = 4.4e-8;
            let q = [
                on.p[0] - off * on.d1[1],
                on.p[1] + off * on.d1[0],
                0.0,
                0.0,
                0.0,
                0.0,
            ];
            let global = c.closest_point(&q);
            assert!(
                (global.distance - off).abs() <= 1e-12,
                "s = {s}: {global:?}"
            );
            assert!((global.s - s).abs() <= 1e-9, "s = {s}: {global:?}");
            for from in [0.0, 1.0, c.u_at_s(s)] {
                let local = c.closest_point_near(&q, from);
                assert!(
                    (local.distance - off).abs() <= 1e-12,
                    "s = {s} from {from}: {local:?}"
                );
            }
        }
    }
}
