//! Rational B-spline (NURBS) curves of degree 1 to 7 with clamped knots.

mod basis;
mod eval;
mod power;
pub mod rules;
mod search;
mod split;

use alloc::vec::Vec;

pub use basis::MAX_DEGREE;

use crate::error::GeomError;
use crate::param::{Derivs, Parametric};
use crate::vector::Point;
pub use rules::NurbsError;

/// Homogeneous control point, eight lanes so that the weighted sums
/// vectorise: `[wx, wy, wz, wa, wb, wc, w, 0]` for six-axis curves, or the
/// compact `[wx, wy, wz, w, 0, 0, 0, 0]` when A, B, C are all zero (half the
/// work per evaluation).
pub(crate) type Hpoint = [f64; 8];

/// Lane holding the weight for `lanes` summed lanes (4 or 8).
#[inline(always)]
pub(crate) const fn weight_lane(lanes: usize) -> usize {
    if lanes == 4 { 3 } else { 6 }
}

type PointFn = fn(&[f64], &[power::Local], usize, f64) -> Point;
#[cfg(test)]
type BasisPointFn = fn(&[f64], &[Hpoint], &basis::SpanInv, usize, f64) -> Point;
type DerivsFn = fn(&[f64], &[Hpoint], &basis::SpanInv, usize, f64) -> Derivs;
type SpeedFn = fn(&[f64], &[power::Local], usize, f64) -> f64;

/// A clamped rational B-spline curve in up to six axes.
///
/// The parameter domain is `[U[p], U[n+1]]` as given by the knots (no
/// renormalisation). Evaluation is allocation-free; the storage (knots,
/// homogeneous control points, span table) is allocated once here.
#[derive(Clone)]
pub struct Nurbs {
    degree: usize,
    knots: Vec<f64>,
    pw: Vec<Hpoint>,
    /// Knot index `k` of each non-empty span `[U[k], U[k+1])`.
    spans: Vec<usize>,
    /// Span search over the starts `U[k]` of the non-empty spans.
    search: search::SpanSearch,
    /// Per span, the reciprocal knot differences (see `basis`).
    inv: Vec<basis::SpanInv>,
    /// Per span, `(degree + 1) * lanes` power-basis coefficients of the
    /// homogeneous lanes (see `power`), for the position fast path.
    coef: Vec<f64>,
    /// Per span, the map to the local parameter of `coef`.
    local: Vec<power::Local>,
    /// Homogeneous lanes in use: 4 (XYZ only) or 8.
    lanes: usize,
    point_fn: PointFn,
    derivs_fn: DerivsFn,
    speed_fn: SpeedFn,
}

impl core::fmt::Debug for Nurbs {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Nurbs")
            .field("degree", &self.degree)
            .field("knots", &self.knots)
            .field("pw", &self.pw)
            .finish()
    }
}

macro_rules! fn_for_degree {
    ($m:ident, $p:expr, $lanes:expr, $f:ident) => {
        match ($p, $lanes == 4) {
            (1, true) => $m::$f::<1, 4>,
            (2, true) => $m::$f::<2, 4>,
            (3, true) => $m::$f::<3, 4>,
            (4, true) => $m::$f::<4, 4>,
            (5, true) => $m::$f::<5, 4>,
            (6, true) => $m::$f::<6, 4>,
            (_, true) => $m::$f::<7, 4>,
            (1, false) => $m::$f::<1, 8>,
            (2, false) => $m::$f::<2, 8>,
            (3, false) => $m::$f::<3, 8>,
            (4, false) => $m::$f::<4, 8>,
            (5, false) => $m::$f::<5, 8>,
            (6, false) => $m::$f::<6, 8>,
            (_, false) => $m::$f::<7, 8>,
        }
    };
}

impl Nurbs {
    /// Builds a NURBS curve from its degree (1..=7), clamped knot vector
    /// (`points.len() + degree + 1` knots), control points and weights.
    ///
    /// Rejects a curve that breaks one of the rules of [`rules`] (the first one broken,
    /// in their order).
    pub fn new(
        degree: usize,
        knots: Vec<f64>,
        points: Vec<Point>,
        weights: Vec<f64>,
    ) -> Result<Nurbs, GeomError> {
        rules::check(degree, &knots, &points, &weights)?;
        let lanes = if points.iter().all(|p| p[3..].iter().all(|&c| c == 0.0)) {
            4
        } else {
            8
        };
        let axes = weight_lane(lanes);
        let pw = points
            .iter()
            .zip(&weights)
            .map(|(p, &w)| {
                let mut h = [0.0; 8];
                for i in 0..axes {
                    h[i] = w * p[i];
                }
                h[axes] = w;
                h
            })
            .collect();
        Ok(Nurbs::build(degree, knots, pw, lanes))
    }

    /// Builds a non-rational B-spline (all weights 1); see [`Nurbs::new`].
    pub fn non_rational(
        degree: usize,
        knots: Vec<f64>,
        points: Vec<Point>,
    ) -> Result<Nurbs, GeomError> {
        let w = alloc::vec![1.0; points.len()];
        Nurbs::new(degree, knots, points, w)
    }

    /// A rational Bézier segment of degree `points.len() - 1` on `u ∈ [0, 1]`
    /// (G5 cubic and G5.1 quadratic splines pass their four or three control
    /// points here with unit weights).
    pub fn bezier(points: Vec<Point>, weights: Vec<f64>) -> Result<Nurbs, GeomError> {
        if points.len() < 2 {
            return Err(NurbsError::TooFewPoints {
                points: points.len(),
                needed: 2,
            }
            .into());
        }
        let p = points.len() - 1;
        let mut knots = alloc::vec![0.0; p + 1];
        knots.extend(core::iter::repeat_n(1.0, p + 1));
        Nurbs::new(p, knots, points, weights)
    }

    /// A curve from homogeneous control points whose knots are still to be checked.
    pub(crate) fn from_homogeneous(
        degree: usize,
        knots: Vec<f64>,
        pw: Vec<Hpoint>,
        lanes: usize,
    ) -> Result<Nurbs, GeomError> {
        rules::check_knots(degree, &knots, pw.len())?;
        Ok(Nurbs::build(degree, knots, pw, lanes))
    }

    /// The curve and its evaluation tables; the knots keep the rules of [`rules`].
    fn build(degree: usize, knots: Vec<f64>, pw: Vec<Hpoint>, lanes: usize) -> Nurbs {
        let n = pw.len() - 1;
        let spans: Vec<usize> = (degree..=n).filter(|&k| knots[k] < knots[k + 1]).collect();
        let inv: Vec<basis::SpanInv> = spans
            .iter()
            .map(|&k| basis::span_reciprocals(degree, &knots, k))
            .collect();
        let starts: Vec<f64> = spans.iter().map(|&k| knots[k]).collect();
        let search = search::SpanSearch::new(&starts, knots[n + 1]);
        let mut coef = Vec::with_capacity(2 * spans.len() * (degree + 1) * lanes);
        let local = spans
            .iter()
            .zip(&inv)
            .map(|(&k, inv)| power::span_taylor(degree, lanes, &knots, &pw, inv, k, &mut coef))
            .collect();
        Nurbs {
            degree,
            knots,
            pw,
            spans,
            search,
            inv,
            coef,
            local,
            lanes,
            point_fn: fn_for_degree!(power, degree, lanes, point),
            derivs_fn: fn_for_degree!(eval, degree, lanes, derivs),
            speed_fn: fn_for_degree!(power, degree, lanes, speed),
        }
    }

    /// Degree `p`.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The knot vector.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// Number of control points.
    pub fn control_point_count(&self) -> usize {
        self.pw.len()
    }

    /// Control point `i` (Cartesian, weight divided out); panics if
    /// `i >= control_point_count()`.
    pub fn control_point(&self, i: usize) -> Point {
        let h = &self.pw[i];
        let wl = weight_lane(self.lanes);
        core::array::from_fn(|a| if a < wl { h[a] / h[wl] } else { 0.0 })
    }

    /// Weight of control point `i`; panics if `i >= control_point_count()`.
    pub fn weight(&self, i: usize) -> f64 {
        self.pw[i][weight_lane(self.lanes)]
    }

    /// Position at `u` (clamped into the domain); allocation-free.
    #[inline]
    pub fn eval(&self, u: f64) -> Point {
        self.point(u)
    }

    /// Position and first three derivatives with respect to `u` at `u`
    /// (clamped into the domain); allocation-free.
    #[inline]
    pub fn eval_derivs(&self, u: f64) -> Derivs {
        self.derivs(u)
    }

    /// Splits the curve at `u` (strictly inside the domain) by knot
    /// insertion; the two halves keep the original parametrisation, on
    /// `[u_start, u]` and `[u, u_end]`.
    pub fn split(&self, u: f64) -> Result<(Nurbs, Nurbs), GeomError> {
        split::split(self, u)
    }

    /// Splits the curve at the increasing parameters `cuts` (each strictly inside the
    /// domain) into `cuts.len() + 1` curves, keeping the parametrisation; cheaper than
    /// splitting off one piece after the other.
    pub fn split_at(&self, cuts: &[f64]) -> Result<Vec<Nurbs>, GeomError> {
        split::split_at(self, cuts)
    }

    /// Prefetches what evaluating the first span reads: its knots, control points, span
    /// index and reciprocals (a hint; see [`crate::prefetch`]).
    #[inline]
    pub(crate) fn prefetch_start(&self) {
        let p = self.degree;
        crate::prefetch::prefetch(&self.knots[..2 * p + 2]);
        crate::prefetch::prefetch(&self.pw[..p + 1]);
        crate::prefetch::prefetch(&self.spans[..1]);
        crate::prefetch::prefetch(&self.inv[..1]);
    }

    #[inline(always)]
    fn span_inv(&self, i: usize) -> &basis::SpanInv {
        &self.inv[i]
    }

    /// Position by the basis functions (the reference for the power form).
    #[cfg(test)]
    fn point_by_basis(&self, u: f64) -> Point {
        let u = clamp_domain(self, u);
        let i = self.piece_of(u);
        let f: BasisPointFn = fn_for_degree!(eval, self.degree, self.lanes, point);
        f(&self.knots, &self.pw, self.span_inv(i), self.spans[i], u)
    }

    pub(crate) fn homogeneous(&self) -> &[Hpoint] {
        &self.pw
    }

    pub(crate) fn lanes(&self) -> usize {
        self.lanes
    }
}

impl Parametric for Nurbs {
    fn domain(&self) -> (f64, f64) {
        (self.knots[self.degree], self.knots[self.pw.len()])
    }

    fn piece_count(&self) -> usize {
        self.spans.len()
    }

    fn piece_range(&self, i: usize) -> (f64, f64) {
        let k = self.spans[i];
        (self.knots[k], self.knots[k + 1])
    }

    #[inline]
    fn piece_of(&self, u: f64) -> usize {
        // Number of spans starting at or before u, minus one.
        self.search.find(u)
    }

    #[inline]
    fn point_in(&self, i: usize, u: f64) -> Point {
        (self.point_fn)(&self.coef, &self.local, i, u)
    }

    #[inline]
    fn derivs_in(&self, i: usize, u: f64) -> Derivs {
        (self.derivs_fn)(&self.knots, &self.pw, self.span_inv(i), self.spans[i], u)
    }

    #[inline]
    fn speed_in(&self, i: usize, u: f64) -> f64 {
        (self.speed_fn)(&self.coef, &self.local, i, u)
    }

    #[inline]
    fn point(&self, u: f64) -> Point {
        let u = clamp_domain(self, u);
        self.point_in(self.piece_of(u), u)
    }

    #[inline]
    fn derivs(&self, u: f64) -> Derivs {
        let u = clamp_domain(self, u);
        self.derivs_in(self.piece_of(u), u)
    }
}

#[inline(always)]
fn clamp_domain(c: &Nurbs, u: f64) -> f64 {
    let (a, b) = c.domain();
    u.clamp(a, b)
}

#[cfg(test)]
mod tests {
    extern crate std;

    use super::*;

    /// xorshift64 in [0, 1).
    struct Rng(u64);
    impl Rng {
        fn unit(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, a: f64, b: f64) -> f64 {
            a + (b - a) * self.unit()
        }
        fn int(&mut self, a: usize, b: usize) -> usize {
            a + ((b - a + 1) as f64 * self.unit()) as usize
        }
    }

    /// Random clamped rational curve: repeated interior knots, weights in
    /// [0.3, 3], coordinates in [-50, 50], domain [u0, u0 + width].
    fn random_curve(rng: &mut Rng, p: usize, axes: usize) -> Nurbs {
        let n_pts = rng.int(p + 1, p + 12);
        let u0 = rng.range(-3.0, 3.0);
        let width = rng.range(0.01, 20.0);
        let mut interior = Vec::new();
        while interior.len() < n_pts - p - 1 {
            let v = rng.range(0.02, 0.98);
            let rep = if rng.unit() < 0.25 { rng.int(1, p) } else { 1 };
            for _ in 0..rep.min(n_pts - p - 1 - interior.len()) {
                interior.push(v);
            }
        }
        interior.sort_by(f64::total_cmp);
        let mut knots = alloc::vec![u0; p + 1];
        knots.extend(interior.iter().map(|t| u0 + width * t));
        knots.extend(core::iter::repeat_n(u0 + width, p + 1));
        let points = (0..n_pts)
            .map(|_| {
                core::array::from_fn(|a| {
                    if a < axes {
                        rng.range(-50.0, 50.0)
                    } else {
                        0.0
                    }
                })
            })
            .collect();
        let weights = (0..n_pts).map(|_| rng.range(0.3, 3.0)).collect();
        Nurbs::new(p, knots, points, weights).unwrap()
    }

    fn norm(a: &[f64]) -> f64 {
        a.iter().map(|x| x * x).sum::<f64>().sqrt()
    }

    #[test]
    #[allow(clippy::needless_range_loop)]
    fn power_form_matches_basis_functions() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut worst = [0.0f64; MAX_DEGREE + 1];
        for p in 1..=MAX_DEGREE {
            for trial in 0..300 {
                let axes = if trial % 2 == 0 { 3 } else { 6 };
                let c = random_curve(&mut rng, p, axes);
                let (a, b) = c.domain();
                for k in 0..200 {
                    // Knots (span ends, both sides) and random parameters.
                    let u = if k % 5 == 0 {
                        c.knots[(k / 5) % c.knots.len()]
                    } else {
                        rng.range(a, b)
                    };
                    let fast = c.point(u);
                    let exact = c.point_by_basis(u);
                    let d: [f64; 6] = core::array::from_fn(|i| fast[i] - exact[i]);
                    let e = norm(&d) / norm(&exact).max(1.0);
                    worst[p] = worst[p].max(e);
                    assert!(
                        e <= 1e-13,
                        "degree {p}, u = {u}: {fast:?} vs {exact:?} ({e:e})"
                    );
                }
            }
        }
        std::println!("worst relative difference by degree: {worst:?}");
    }

    #[test]
    fn power_form_speed_matches_the_derivative() {
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        for p in 1..=MAX_DEGREE {
            for trial in 0..200 {
                let axes = if trial % 2 == 0 { 3 } else { 6 };
                let c = random_curve(&mut rng, p, axes);
                for i in 0..c.piece_count() {
                    let (a, b) = c.piece_range(i);
                    for k in 0..=20 {
                        let u = a + (b - a) * k as f64 / 20.0;
                        let fast = c.speed_in(i, u);
                        let exact = norm(&c.derivs_in(i, u).d1);
                        // Relative to the span's parametric scale: speeds near zero on
                        // random curves are compared with the typical speed there.
                        let scale = exact.max(norm(&c.derivs_in(i, 0.5 * (a + b)).d1));
                        let e = (fast - exact).abs() / scale.max(1e-300);
                        assert!(e <= 1e-11, "degree {p}, u = {u}: {fast} vs {exact} ({e:e})");
                    }
                }
            }
        }
    }
}
