//! Rational point and derivative evaluation on one knot span.
//!
//! The homogeneous curve `A(u) = Σ N_i(u) Pw_i` and its derivatives come from
//! the basis functions; the Cartesian derivatives follow from the quotient
//! rule applied to `C = A_xyz / w` (Piegl & Tiller A4.2, orders ≤ 3).
//!
//! `L` is the number of homogeneous lanes summed: 4 for curves in XYZ only
//! (`[wx, wy, wz, w]`), 8 for six axes (`[wx .. wc, w, 0]`).

#[cfg(test)]
use super::basis::basis_funs;
use super::basis::{MAX_DEGREE, SpanInv, basis_levels, idx};
use super::{Hpoint, weight_lane};
use crate::param::Derivs;
#[cfg(test)]
use crate::vector::Point;

#[inline(always)]
fn combine<const P: usize, const L: usize>(n: &[f64; 8], q: &[Hpoint]) -> Hpoint {
    let mut a = [0.0; 8];
    for j in 0..=P {
        for l in 0..L {
            a[l] += n[j] * q[j][l];
        }
    }
    a
}

/// Position on span `k` at `u` (`inv`: the span's reciprocal knot
/// differences) by the basis functions; `point` itself uses the power form
/// (`power`), this is its reference in the tests.
#[cfg(test)]
#[inline(always)]
pub(super) fn point<const P: usize, const L: usize>(
    knots: &[f64],
    pw: &[Hpoint],
    inv: &SpanInv,
    k: usize,
    u: f64,
) -> Point {
    let n = basis_funs::<P>(knots, inv, k, u);
    let q = &pw[k - P..=k];
    let a = combine::<P, L>(&n, q);
    let wl = weight_lane(L);
    let r = 1.0 / a[wl];
    let mut p = [0.0; 6];
    for i in 0..wl {
        p[i] = a[i] * r;
    }
    p
}

/// Derivative control points of the next order: for `m = 0..=deg`,
/// `dst[m] = (deg + 1) (src[m+1] - src[m]) / (U[k+m+1] - U[k+m-deg])`.
#[inline(always)]
fn diff_level<const L: usize>(
    src: &[Hpoint],
    dst: &mut [Hpoint; MAX_DEGREE + 1],
    inv: &SpanInv,
    deg: usize,
) {
    let f = (deg + 1) as f64;
    for m in 0..=deg {
        let c = f * inv[idx(deg + 1, m + 1)];
        for l in 0..L {
            dst[m][l] = c * (src[m + 1][l] - src[m][l]);
        }
    }
}

/// `Σ_{m <= deg} n[m] q[m]` over the first `L` lanes.
#[inline(always)]
fn accumulate<const L: usize>(n: &[f64; 8], q: &[Hpoint; MAX_DEGREE + 1], deg: usize) -> Hpoint {
    let mut a = [0.0; 8];
    for m in 0..=deg {
        for l in 0..L {
            a[l] += n[m] * q[m][l];
        }
    }
    a
}

/// Position and first three derivatives on span `k` at `u`.
///
/// Derivatives of the homogeneous curve come from derivative control points
/// (differences of neighbouring control points over knot differences, one
/// level per order) combined with the lower-degree basis functions, which
/// the basis recurrence produces on the way to degree `P`.
#[inline(always)]
pub(super) fn derivs<const P: usize, const L: usize>(
    knots: &[f64],
    pw: &[Hpoint],
    inv: &SpanInv,
    k: usize,
    u: f64,
) -> Derivs {
    let nb = basis_levels::<P>(knots, inv, k, u);
    let q0 = &pw[k - P..=k];
    let mut a = [[0.0; 8]; 4];
    a[0] = combine::<P, L>(&nb[0], q0);
    // Levels written out so that every loop bound is a constant after
    // monomorphisation (fully unrolled); degrees below 0 are skipped.
    let mut q1 = [[0.0; 8]; MAX_DEGREE + 1];
    let mut q2 = [[0.0; 8]; MAX_DEGREE + 1];
    if P >= 1 {
        diff_level::<L>(q0, &mut q1, inv, P - 1);
        a[1] = accumulate::<L>(&nb[1], &q1, P - 1);
    }
    if P >= 2 {
        diff_level::<L>(&q1, &mut q2, inv, P.saturating_sub(2));
        a[2] = accumulate::<L>(&nb[2], &q2, P.saturating_sub(2));
    }
    if P >= 3 {
        diff_level::<L>(&q2, &mut q1, inv, P.saturating_sub(3));
        a[3] = accumulate::<L>(&nb[3], &q1, P.saturating_sub(3));
    }
    let [a0, a1, a2, a3] = a;
    let wl = weight_lane(L);
    let (w, w1, w2, w3) = (a0[wl], a1[wl], a2[wl], a3[wl]);
    let r = 1.0 / w;
    let mut d = Derivs::default();
    for i in 0..wl {
        let c0 = a0[i] * r;
        let c1 = (a1[i] - w1 * c0) * r;
        let c2 = (a2[i] - 2.0 * w1 * c1 - w2 * c0) * r;
        let c3 = (a3[i] - 3.0 * w1 * c2 - 3.0 * w2 * c1 - w3 * c0) * r;
        d.p[i] = c0;
        d.d1[i] = c1;
        d.d2[i] = c2;
        d.d3[i] = c3;
    }
    d
}
