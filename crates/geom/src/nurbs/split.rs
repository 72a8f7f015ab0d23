//! Knot insertion (Piegl & Tiller A5.1) and splitting at a parameter.

use alloc::vec::Vec;

use super::{Hpoint, Nurbs};
use crate::error::GeomError;
use crate::param::Parametric;

/// Inserts `u` `r` times into span `k` (`U[k] <= u < U[k+1]`) where `u`
/// already has multiplicity `s`; returns the new knots and homogeneous points.
///
/// Each insertion replaces `p - s` consecutive control points by convex
/// combinations of their neighbours, with ratios taken from the knots that
/// straddle `u`.
fn insert_knot(
    p: usize,
    knots: &[f64],
    pw: &[Hpoint],
    u: f64,
    k: usize,
    s: usize,
    r: usize,
) -> (Vec<f64>, Vec<Hpoint>) {
    let np = pw.len();
    let mut uq = Vec::with_capacity(knots.len() + r);
    uq.extend_from_slice(&knots[..=k]);
    uq.extend(core::iter::repeat_n(u, r));
    uq.extend_from_slice(&knots[k + 1..]);

    let mut q = alloc::vec![[0.0; 8]; np + r];
    q[..=k - p].copy_from_slice(&pw[..=k - p]);
    q[k - s + r..].copy_from_slice(&pw[k - s..]);
    let mut tmp: Vec<Hpoint> = pw[k - p..=k - s].to_vec();
    let mut l = k - p;
    for j in 1..=r {
        l = k - p + j;
        for i in 0..=p - j - s {
            let alpha = (u - knots[l + i]) / (knots[i + k + 1] - knots[l + i]);
            let (a, b) = (tmp[i + 1], tmp[i]);
            tmp[i] = core::array::from_fn(|c| alpha * a[c] + (1.0 - alpha) * b[c]);
        }
        q[l] = tmp[0];
        q[k + r - j - s] = tmp[p - j - s];
    }
    if l + 1 < k - s {
        q[l + 1..k - s].copy_from_slice(&tmp[1..k - s - l]);
    }
    (uq, q)
}

/// Control data of a curve of degree `p`: knots and homogeneous points.
type Raw = (Vec<f64>, Vec<Hpoint>);

/// Splits the raw curve `(knots, pw)` of degree `p` at `u` (strictly inside its domain).
fn split_raw(p: usize, knots: &[f64], pw: &[Hpoint], u: f64) -> (Raw, Raw) {
    // Span k with U[k] <= u < U[k+1].
    let k = knots.partition_point(|&x| x <= u) - 1;
    let s = knots[..=k].iter().rev().take_while(|&&x| x == u).count();
    let r = p.saturating_sub(s);
    let (uq, q) = insert_knot(p, knots, pw, u, k, s, r);
    // First index of u in the refined knots; u now has multiplicity >= p.
    let f = k + 1 - s;
    let mut left_knots = uq[..f].to_vec();
    left_knots.extend(core::iter::repeat_n(u, p + 1));
    let left_pts = q[..f].to_vec();
    let mut right_knots = alloc::vec![u; p + 1];
    right_knots.extend_from_slice(&uq[f + p..]);
    let right_pts = q[f - 1..].to_vec();
    ((left_knots, left_pts), (right_knots, right_pts))
}

/// Splits `c` at `u` (strictly inside the domain).
pub(super) fn split(c: &Nurbs, u: f64) -> Result<(Nurbs, Nurbs), GeomError> {
    let (a, b) = c.domain();
    if !(u > a && u < b) {
        return Err(GeomError::SplitParameter);
    }
    let ((lk, lp), (rk, rp)) = split_raw(c.degree, &c.knots, c.homogeneous(), u);
    Ok((
        Nurbs::from_homogeneous(c.degree, lk, lp, c.lanes())?,
        Nurbs::from_homogeneous(c.degree, rk, rp, c.lanes())?,
    ))
}

/// Splits `c` at the increasing parameters `cuts` (each strictly inside the domain) into
/// `cuts.len() + 1` curves, each prepared for evaluation once.
pub(super) fn split_at(c: &Nurbs, cuts: &[f64]) -> Result<Vec<Nurbs>, GeomError> {
    let (a, b) = c.domain();
    let p = c.degree;
    let mut out = Vec::with_capacity(cuts.len() + 1);
    let (mut knots, mut pw) = (c.knots.clone(), c.homogeneous().to_vec());
    let mut last = a;
    for &u in cuts {
        if !(u > last && u < b) {
            return Err(GeomError::SplitParameter);
        }
        let ((lk, lp), rest) = split_raw(p, &knots, &pw, u);
        out.push(Nurbs::from_homogeneous(p, lk, lp, c.lanes())?);
        (knots, pw) = rest;
        last = u;
    }
    out.push(Nurbs::from_homogeneous(p, knots, pw, c.lanes())?);
    Ok(out)
}
