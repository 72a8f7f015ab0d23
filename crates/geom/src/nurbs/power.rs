//! Per-span power-basis (Taylor) form of the homogeneous curve, for the
//! position-only fast path.
//!
//! On span `k` the homogeneous curve `A(u) = Σ N_i(u) Pw_i` is a polynomial
//! of degree `P` in every lane. It is stored, once at construction, as its
//! Taylor expansions about the midpoints of the span's two halves, each in a
//! local parameter `t = (u - mid) / h ∈ [-1, 1]` (`h` = a quarter of the span
//! width): `A = Σ_j c_j t^j`, `c_j = A^(j)(mid) h^j / j!`. Evaluation is then
//! `P` multiply-adds per lane (grouped by Estrin's scheme, so the dependency
//! chain is 2–3 steps long) and the one division, instead of the
//! `P (P + 1) / 2` steps of the basis triangle.
//!
//! The coefficients come from the exact B-spline derivative machinery
//! (derivative control points of every order, combined with the basis
//! functions of the matching lower degree at `mid`). Rounding in the power
//! form grows with `Σ |c_j|`, which is largest for a wildly oscillating
//! control polygon at high degree; the high-order coefficients shrink like
//! `h^j`, so centring the expansions and halving the span keeps it small (observed ≤ 5e-14 relative to the basis-function position
//! at degree 7 on random rational curves, ~1e-14 at degree ≤ 6: see the test
//! in `nurbs/mod.rs`). Smooth CAM curves are far better conditioned.

use alloc::vec::Vec;

use super::basis::{MAX_DEGREE, SpanInv, idx};
use super::{Hpoint, weight_lane};
use crate::vector::Point;

/// Local map of a span, split at its midpoint `mid` into two halves with
/// midpoints `lo`, `hi` and reciprocal half width `scale` (a quarter of the
/// span width): `[mid, lo, hi, scale]`, `t = (u - lo or hi) * scale`.
pub(crate) type Local = [f64; 4];

/// Appends the Taylor coefficients of both halves of span `k` (for each half
/// `(p + 1) * lanes` values, coefficient `j`'s lanes contiguous) to `out`
/// and returns the span's local map.
pub(crate) fn span_taylor(
    p: usize,
    lanes: usize,
    knots: &[f64],
    pw: &[Hpoint],
    inv: &SpanInv,
    k: usize,
    out: &mut Vec<f64>,
) -> Local {
    let (a, b) = (knots[k], knots[k + 1]);
    let mid = 0.5 * (a + b);
    let (lo, hi) = (0.5 * (a + mid), 0.5 * (mid + b));
    let h = 0.25 * (b - a);
    taylor(p, lanes, knots, pw, inv, k, lo, h, out);
    taylor(p, lanes, knots, pw, inv, k, hi, h, out);
    [mid, lo, hi, 1.0 / h]
}

/// Appends the Taylor coefficients of span `k`'s polynomial about `mid` in
/// `t = (u - mid) / h`.
#[allow(clippy::too_many_arguments)]
fn taylor(
    p: usize,
    lanes: usize,
    knots: &[f64],
    pw: &[Hpoint],
    inv: &SpanInv,
    k: usize,
    mid: f64,
    h: f64,
    out: &mut Vec<f64>,
) {
    // All rows of the basis triangle at `mid`: rows[j][m] = N_{k-j+m, j}.
    let mut rows = [[0.0; MAX_DEGREE + 1]; MAX_DEGREE + 1];
    let mut left = [0.0; MAX_DEGREE + 1];
    let mut right = [0.0; MAX_DEGREE + 1];
    rows[0][0] = 1.0;
    for j in 1..=p {
        left[j] = mid - knots[k + 1 - j];
        right[j] = knots[k + j] - mid;
        let mut saved = 0.0;
        for r in 0..j {
            let t = rows[j - 1][r] * inv[idx(j, r + 1)];
            rows[j][r] = saved + right[r + 1] * t;
            saved = left[j - r] * t;
        }
        rows[j][j] = saved;
    }

    // Scaled derivative control points: level j holds p - j + 1 points
    // q[m] = Q^(j)_m h^j / j!, so that c_j = Σ_m N_{., p-j}(mid) q[m].
    let mut q = [[0.0; 8]; MAX_DEGREE + 1];
    q[..=p].copy_from_slice(&pw[k - p..=k]);
    for j in 0..=p {
        let deg = p - j;
        let mut c = [0.0; 8];
        for m in 0..=deg {
            for l in 0..lanes {
                c[l] += rows[deg][m] * q[m][l];
            }
        }
        out.extend_from_slice(&c[..lanes]);
        if deg > 0 {
            let f = deg as f64 / (j + 1) as f64 * h;
            for m in 0..deg {
                let s = f * inv[idx(deg, m + 1)];
                let next = q[m + 1];
                for (x, y) in q[m][..lanes].iter_mut().zip(next) {
                    *x = s * (y - *x);
                }
            }
        }
    }
}

/// The Taylor coefficients of the half of span `i` that holds `u`, the local parameter `t`
/// of `u` there, and `dt/du`.
#[inline(always)]
fn half_span<'a, const P: usize, const L: usize>(
    coef: &'a [f64],
    local: &[Local],
    i: usize,
    u: f64,
) -> (&'a [f64], f64, f64) {
    let n = (P + 1) * L;
    let [mid, lo, hi, scale] = local[i];
    let upper = u >= mid;
    let b = (2 * i + upper as usize) * n;
    let t = (u - if upper { hi } else { lo }) * scale;
    (&coef[b..b + n], t, scale)
}

/// Position on span `i` at `u` from the span's Taylor coefficients.
#[inline(always)]
pub(super) fn point<const P: usize, const L: usize>(
    coef: &[f64],
    local: &[Local],
    i: usize,
    u: f64,
) -> Point {
    let (c, t, _) = half_span::<P, L>(coef, local, i, u);
    let t2 = t * t;
    let t4 = t2 * t2;
    let mut a = [0.0; 8];
    for l in 0..L {
        a[l] = estrin::<P>(|j| c[j * L + l], t, t2, t4);
    }
    let wl = weight_lane(L);
    let r = 1.0 / a[wl];
    let mut p = [0.0; 6];
    for x in 0..wl {
        p[x] = a[x] * r;
    }
    p
}

/// Parametric speed `|dC/du|` on span `i` at `u` from the span's Taylor coefficients: the
/// homogeneous curve and its derivative (`d/du = scale · d/dt`), then the quotient rule.
#[inline(always)]
pub(super) fn speed<const P: usize, const L: usize>(
    coef: &[f64],
    local: &[Local],
    i: usize,
    u: f64,
) -> f64 {
    let (c, t, scale) = half_span::<P, L>(coef, local, i, u);
    let t2 = t * t;
    let t4 = t2 * t2;
    let mut a = [0.0; 8];
    let mut da = [0.0; 8];
    for l in 0..L {
        a[l] = estrin::<P>(|j| c[j * L + l], t, t2, t4);
        // The derivative's coefficients: (j + 1) c_{j+1}, degree P - 1.
        da[l] = derivative::<P>(|j| (j + 1) as f64 * c[(j + 1) * L + l], t, t2, t4) * scale;
    }
    let wl = weight_lane(L);
    let r = 1.0 / a[wl];
    let mut sum = 0.0;
    for x in 0..wl {
        let d = (da[x] - a[x] * r * da[wl]) * r;
        sum += d * d;
    }
    libm::sqrt(sum)
}

/// `Σ_{j<P} c(j) t^j`: [`estrin`] one degree lower (the derivative of a degree-`P` lane).
#[inline(always)]
fn derivative<const P: usize>(c: impl Fn(usize) -> f64, t: f64, t2: f64, t4: f64) -> f64 {
    match P {
        1 => c(0),
        2 => estrin::<1>(c, t, t2, t4),
        3 => estrin::<2>(c, t, t2, t4),
        4 => estrin::<3>(c, t, t2, t4),
        5 => estrin::<4>(c, t, t2, t4),
        6 => estrin::<5>(c, t, t2, t4),
        _ => estrin::<6>(c, t, t2, t4),
    }
}

/// `Σ_{j<=P} c(j) t^j` by Estrin's scheme (`t2 = t²`, `t4 = t⁴`): the
/// multiply-adds of Horner's rule grouped as a tree, so the dependency chain
/// is 2 or 3 multiply-adds long instead of `P`.
#[inline(always)]
fn estrin<const P: usize>(c: impl Fn(usize) -> f64, t: f64, t2: f64, t4: f64) -> f64 {
    let pair = |j: usize| c(j) + c(j + 1) * t;
    match P {
        1 => pair(0),
        2 => pair(0) + c(2) * t2,
        3 => pair(0) + pair(2) * t2,
        4 => pair(0) + (pair(2) + c(4) * t2) * t2,
        5 => pair(0) + (pair(2) + pair(4) * t2) * t2,
        6 => (pair(0) + pair(2) * t2) + (pair(4) + c(6) * t2) * t4,
        _ => (pair(0) + pair(2) * t2) + (pair(4) + pair(6) * t2) * t4,
    }
}
