//! Circular arcs, helices and Archimedean spirals in any plane.

use crate::error::GeomError;
use crate::param::{Derivs, Parametric};
use crate::vector::{Point, is_finite};

type V3 = [f64; 3];

fn dot3(a: &V3, b: &V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross3(a: &V3, b: &V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Arc, helix or spiral about an arbitrary axis through `centre`.
///
/// Parameter `θ ∈ [0, sweep]` (radians, positive in the right-hand sense
/// about the axis). With `λ = θ / sweep` the curve is
/// `C(θ) = centre + r(θ) (cos θ e1 + sin θ e2) + (h0 + λ·travel) n` in XYZ
/// and `abc0 + λ·Δabc` in A, B, C, where `r(θ) = r0 + λ (r1 - r0)`: the
/// radius varies linearly with angle when start and end radii differ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arc {
    centre: V3,
    e1: V3,
    e2: V3,
    n: V3,
    r0: f64,
    r1: f64,
    sweep: f64,
    h0: f64,
    travel: f64,
    abc0: V3,
    dabc: V3,
    /// Number of quarter-turn pieces (at least 1).
    pieces: usize,
}

impl Arc {
    /// Arc from `start` to `end` about `axis` through `centre` (XYZ, mm).
    ///
    /// The motion turns positively about `axis` by the right-hand rule
    /// (G17: `G3` is `axis = +Z`, `G2` is `axis = -Z`), through the angle from
    /// start to end (a full circle when they coincide in angle) plus
    /// `extra_turns` full turns (G-code `P` minus 1). Axial travel is the
    /// component of `end - start` along the axis; A, B, C move linearly.
    /// Start and end radii (distance from the axis) may differ by at most
    /// `radius_tol` (mm): the result is then a spiral.
    pub fn new(
        start: Point,
        end: Point,
        centre: V3,
        axis: V3,
        extra_turns: u32,
        radius_tol: f64,
    ) -> Result<Arc, GeomError> {
        if !is_finite(&start) || !is_finite(&end) || !centre.iter().all(|c| c.is_finite()) {
            return Err(GeomError::NonFinite);
        }
        let an = libm::sqrt(dot3(&axis, &axis));
        if !(an.is_finite() && an > 0.0) {
            return Err(GeomError::Axis);
        }
        let n = [axis[0] / an, axis[1] / an, axis[2] / an];
        let rel = |p: &Point| -> (V3, f64) {
            let v = [p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]];
            let h = dot3(&v, &n);
            ([v[0] - h * n[0], v[1] - h * n[1], v[2] - h * n[2]], h)
        };
        let (v0, h0) = rel(&start);
        let (v1, h1) = rel(&end);
        let r0 = libm::sqrt(dot3(&v0, &v0));
        let r1 = libm::sqrt(dot3(&v1, &v1));
        if !(r0 > 1e-9 && r1 > 1e-9 && libm::fabs(r1 - r0) <= radius_tol) {
            return Err(GeomError::Radius);
        }
        let e1 = [v0[0] / r0, v0[1] / r0, v0[2] / r0];
        let e2 = cross3(&n, &e1);
        let mut phi = libm::atan2(dot3(&v1, &e2), dot3(&v1, &e1));
        if phi <= 1e-12 {
            phi += core::f64::consts::TAU;
        }
        let sweep = phi + core::f64::consts::TAU * f64::from(extra_turns);
        Ok(Arc {
            centre,
            e1,
            e2,
            n,
            r0,
            r1,
            sweep,
            h0,
            travel: h1 - h0,
            abc0: [start[3], start[4], start[5]],
            dabc: [end[3] - start[3], end[4] - start[4], end[5] - start[5]],
            pieces: (libm::ceil(sweep / core::f64::consts::FRAC_PI_2 - 1e-9) as usize).max(1),
        })
    }

    /// Total swept angle (radians, > 0).
    pub fn sweep(&self) -> f64 {
        self.sweep
    }

    /// Start and end radius (mm).
    pub fn radii(&self) -> (f64, f64) {
        (self.r0, self.r1)
    }

    /// Travel along the axis from start to end (mm).
    pub fn axial_travel(&self) -> f64 {
        self.travel
    }

    #[inline]
    fn eval(&self, t: f64, with_derivs: bool) -> Derivs {
        let lam = t / self.sweep;
        let r = self.r0 + lam * (self.r1 - self.r0);
        let dr = (self.r1 - self.r0) / self.sweep;
        let (s, c) = libm::sincos(t);
        let mut d = Derivs::default();
        let ax = self.h0 + lam * self.travel;
        let dax = self.travel / self.sweep;
        for i in 0..3 {
            let dir = c * self.e1[i] + s * self.e2[i];
            let perp = -s * self.e1[i] + c * self.e2[i];
            d.p[i] = self.centre[i] + r * dir + ax * self.n[i];
            d.p[i + 3] = self.abc0[i] + lam * self.dabc[i];
            if with_derivs {
                d.d1[i] = dr * dir + r * perp + dax * self.n[i];
                d.d2[i] = 2.0 * dr * perp - r * dir;
                d.d3[i] = -3.0 * dr * dir - r * perp;
                d.d1[i + 3] = self.dabc[i] / self.sweep;
            }
        }
        d
    }
}

/// Pieces are quarter turns (or less): the arc is smooth everywhere, but
/// short pieces keep sampling-based searches (closest point, bounds) and the
/// arc-length leaves well resolved.
impl Parametric for Arc {
    fn domain(&self) -> (f64, f64) {
        (0.0, self.sweep)
    }
    fn piece_count(&self) -> usize {
        self.pieces
    }
    fn piece_range(&self, i: usize) -> (f64, f64) {
        let h = self.sweep / self.pieces as f64;
        (
            h * i as f64,
            if i + 1 == self.pieces {
                self.sweep
            } else {
                h * (i + 1) as f64
            },
        )
    }
    fn piece_of(&self, u: f64) -> usize {
        let i = u * self.pieces as f64 / self.sweep;
        // Saturating float-to-int conversion: NaN and negatives give 0.
        (i as usize).min(self.pieces - 1)
    }
    #[inline]
    fn point_in(&self, _i: usize, u: f64) -> Point {
        self.eval(u, false).p
    }
    #[inline]
    fn derivs_in(&self, _i: usize, u: f64) -> Derivs {
        self.eval(u, true)
    }
    fn point(&self, u: f64) -> Point {
        self.eval(u.clamp(0.0, self.sweep), false).p
    }
    fn derivs(&self, u: f64) -> Derivs {
        self.eval(u.clamp(0.0, self.sweep), true)
    }
    fn constant_speed(&self) -> Option<f64> {
        // A spiral's radius changes along it; rise and rotary travel are linear in u.
        (self.r0 == self.r1).then(|| crate::vector::norm(&self.eval(0.0, true).d1))
    }
}
