//! Per-axis bounds of `dC/ds` and `d²C/ds²` over an arc-length interval.

use crate::curve::Curve;
use crate::vector::{AXES, Point};

/// Samples per bound computation (intervals between samples).
pub const BOUND_SAMPLES: usize = 32;

/// Per-axis bounds over an interval: `|dC_i/ds| <= d1[i]`,
/// `|d²C_i/ds²| <= d2[i]`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisBounds {
    /// Bound of `|dC_i/ds|` (dimensionless for linear axes).
    pub d1: Point,
    /// Bound of `|d²C_i/ds²|` (1/mm for linear axes).
    pub d2: Point,
}

impl Curve {
    /// Per-axis bounds of the first and second arc-length derivatives over
    /// `[s0, s1]` (clamped into the curve; allocation-free).
    ///
    /// **Sampled, not rigorous.** `f = dC_i/ds` and `g = d²C_i/ds²` are
    /// sampled at `BOUND_SAMPLES + 1` equally spaced arc lengths; the bound is
    /// `max |f| + (h/2)·max |f'|` (likewise for `g`, with `g' = d³C_i/ds³`),
    /// `h` the sample spacing. This first-order Lipschitz margin covers the
    /// variation between samples as long as `f'` changes little from one
    /// sample to the next (true for intervals no longer than a knot span or
    /// a quarter turn). Exact for lines; for arcs and NURBS it exceeds the
    /// true maximum by about `(h/2)·max |f'|`. Jumps of `g` at knots of
    /// multiplicity `p - 1` are seen from whichever side a sample falls on.
    pub fn axis_bounds(&self, s0: f64, s1: f64) -> AxisBounds {
        let len = self.length();
        let (a, b) = (s0.clamp(0.0, len), s1.clamp(0.0, len));
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        let h = (b - a) / BOUND_SAMPLES as f64;
        let mut m1 = [0.0f64; AXES];
        let mut m2 = [0.0f64; AXES];
        let mut m3 = [0.0f64; AXES];
        let mut cursor = crate::arclength::Cursor::default();
        for k in 0..=BOUND_SAMPLES {
            let d = self.derivs_at_s_cursor(a + h * k as f64, &mut cursor);
            for i in 0..AXES {
                m1[i] = m1[i].max(libm::fabs(d.d1[i]));
                m2[i] = m2[i].max(libm::fabs(d.d2[i]));
                m3[i] = m3[i].max(libm::fabs(d.d3[i]));
            }
        }
        let half = 0.5 * h;
        AxisBounds {
            d1: core::array::from_fn(|i| m1[i] + half * m2[i]),
            d2: core::array::from_fn(|i| m2[i] + half * m3[i]),
        }
    }
}
