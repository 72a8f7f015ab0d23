//! Arc length `s(u)` and its inverse `u(s)`.
//!
//! Building: every smooth piece (knot span) is integrated by adaptive
//! Gauss–Legendre (8 points; an interval is accepted when the rule and the
//! sum over its halves agree to 1e-14 of the piece length). Each piece is cut
//! into *leaves* on which `s(u)` is a degree-12 Chebyshev series interpolating
//! the quadrature values at Chebyshev–Lobatto nodes (exact at the leaf ends,
//! so `s` is continuous); a leaf is halved (at most 10 times) until the node
//! values agree with the adaptive integral over the leaf and the series
//! matches independent quadrature values between the nodes, both to 1e-13 of
//! the piece length. So `s(u)` is accurate to about 1e-13 relative to the piece
//! and the total length, well inside the 1e-12 goal.
//!
//! Query: `u(s)` finds the leaf (binary search, or O(1) with a monotone
//! [`Cursor`]), takes the initial guess from a second series fitted to the
//! inverse `u(s)` on the leaf, and runs safeguarded Newton on the `s(u)`
//! series (bracketed; a step leaving the bracket is replaced by bisection),
//! at most [`MAX_ITER`] iterations, so the cost is bounded and nothing
//! allocates. One Newton step is usual, two at most on smooth curves.

use alloc::vec::Vec;

use crate::chebyshev::{self, DEG};
use crate::param::Parametric;
use crate::quadrature::GaussLegendre;

/// Maximum Newton/bisection iterations of one `u(s)` inversion.
pub const MAX_ITER: u32 = 8;

const QUAD_TOL: f64 = 1e-14;
const FIT_TOL: f64 = 1e-13;
const MAX_SPLIT_DEPTH: u32 = 10;
const STEP_TOL: f64 = 1e-9;

#[derive(Debug, Clone, Copy)]
struct Leaf {
    u0: f64,
    u1: f64,
    s0: f64,
    len: f64,
    /// Piece (knot span) of the curve this leaf lies in.
    piece: usize,
    /// Series of `u` in `τ = 2 (s - s0) / len - 1` (initial guess of u(s)).
    ci: [f64; DEG + 1],
    /// Series of `s - s0` in `t = (2u - u0 - u1) / (u1 - u0)`.
    c: [f64; DEG + 1],
    /// Series of `d(s - s0)/dt`.
    dc: [f64; DEG + 1],
}

impl Leaf {
    /// The leaf of a piece `[u0, u1]` along which arc length grows linearly, by `len` (mm),
    /// from `s0`: the series are exact.
    fn linear(piece: usize, u0: f64, u1: f64, s0: f64, len: f64) -> Leaf {
        let mut c = [0.0; DEG + 1];
        (c[0], c[1]) = (0.5 * len, 0.5 * len);
        let mut ci = [0.0; DEG + 1];
        (ci[0], ci[1]) = (0.5 * (u0 + u1), 0.5 * (u1 - u0));
        Leaf {
            u0,
            u1,
            s0,
            len,
            piece,
            ci,
            c,
            dc: chebyshev::derivative(&c),
        }
    }

    #[inline(always)]
    fn t_of(&self, u: f64) -> f64 {
        (2.0 * u - self.u0 - self.u1) / (self.u1 - self.u0)
    }
}

/// Position in a table remembered between monotone queries (the leaf of the
/// last query). Any value is valid; a stale one only costs a search.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Cursor {
    leaf: usize,
}

/// Result of an inversion `u(s)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inverse {
    /// Curve parameter.
    pub u: f64,
    /// Piece (knot span) of the curve containing `u`.
    pub piece: usize,
    /// Iterations used (1..=[`MAX_ITER`]).
    pub iterations: u32,
}

/// Piecewise arc-length table of one curve: `s(u)`, `u(s)`, total length.
#[derive(Debug, Clone)]
pub struct ArcLengthTable {
    leaves: Vec<Leaf>,
    length: f64,
}

impl ArcLengthTable {
    /// Builds the table of `curve` (allocates; not for the real-time path).
    pub fn new<C: Parametric + ?Sized>(curve: &C) -> ArcLengthTable {
        let mut leaves = Vec::new();
        let mut s = 0.0;
        if let Some(speed) = curve.constant_speed() {
            // Lines: one exact linear leaf per piece, no quadrature.
            leaves.reserve_exact(curve.piece_count());
            for piece in 0..curve.piece_count() {
                let (a, b) = curve.piece_range(piece);
                leaves.push(Leaf::linear(piece, a, b, s, speed * (b - a)));
                s += speed * (b - a);
            }
            return ArcLengthTable { leaves, length: s };
        }
        let gl = GaussLegendre::new();
        for piece in 0..curve.piece_count() {
            let (a, b) = curve.piece_range(piece);
            let speed = |u: f64| curve.speed_in(piece, u);
            let piece_len = gl.adaptive(&speed, a, b, QUAD_TOL, 0.0);
            let mut out = Leaves {
                s: &mut s,
                out: &mut leaves,
            };
            build_leaves(
                &gl,
                &speed,
                piece,
                (a, b),
                piece_len,
                Some(piece_len),
                &mut out,
                0,
            );
        }
        ArcLengthTable { leaves, length: s }
    }

    /// Total arc length (mm).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The table of the pieces `first..first + count` alone, as a curve made of just those
    /// pieces (renumbered from 0) has it: the same leaves, arc length counted from the first
    /// piece's start. `None` when the range is empty or beyond the table.
    pub fn pieces(&self, first: usize, count: usize) -> Option<ArcLengthTable> {
        let begin = self.leaves.partition_point(|l| l.piece < first);
        let end = self.leaves.partition_point(|l| l.piece < first + count);
        let leaves = self.leaves.get(begin..end).filter(|l| !l.is_empty())?;
        if leaves[0].piece != first || leaves[leaves.len() - 1].piece != first + count - 1 {
            return None;
        }
        let mut length = 0.0;
        let leaves = leaves
            .iter()
            .map(|l| {
                let leaf = Leaf {
                    piece: l.piece - first,
                    s0: length,
                    ..*l
                };
                length += l.len;
                leaf
            })
            .collect();
        Some(ArcLengthTable { leaves, length })
    }

    /// Prefetches the first `leaves` entries of the table (a hint; see
    /// [`crate::prefetch`]).
    #[inline]
    pub fn prefetch_start(&self, leaves: usize) {
        crate::prefetch::prefetch(&self.leaves[..leaves.min(self.leaves.len())]);
    }

    /// Number of leaves (table entries).
    pub fn leaf_count(&self) -> usize {
        self.leaves.len()
    }

    /// Arc length from the start to parameter `u` (clamped into the domain).
    pub fn s_at_u(&self, u: f64) -> f64 {
        let i = self.leaves.partition_point(|l| l.u0 <= u).saturating_sub(1);
        let l = &self.leaves[i];
        let t = l.t_of(u.clamp(l.u0, l.u1));
        l.s0 + chebyshev::eval(&l.c, t)
    }

    /// Parameter at arc length `s` (clamped into `[0, length]`).
    pub fn u_at_s(&self, s: f64) -> Inverse {
        let i = self.find(s);
        self.solve(i, s)
    }

    /// [`ArcLengthTable::u_at_s`] (the same result, bit for bit), starting the leaf search at
    /// `cursor` (O(1) for monotone `s`), and updating it.
    #[inline]
    pub fn u_at_s_cursor(&self, s: f64, cursor: &mut Cursor) -> Inverse {
        let i = self.find_from(cursor.leaf, s);
        cursor.leaf = i;
        self.solve(i, s)
    }

    /// The leaf holding `s`: the last one starting at or before it (the first leaf when none
    /// does, or for NaN).
    fn find(&self, s: f64) -> usize {
        self.leaves.partition_point(|l| l.s0 <= s).saturating_sub(1)
    }

    /// [`ArcLengthTable::find`], trying leaf `from` and the two after it first: the leaf
    /// starts decide alone, exactly as in the binary search, so both agree.
    #[inline]
    fn find_from(&self, from: usize, s: f64) -> usize {
        let n = self.leaves.len();
        let starts_by = |j: usize| j < n && self.leaves[j].s0 <= s;
        let i = from.min(n - 1);
        if starts_by(i) {
            if !starts_by(i + 1) {
                return i;
            }
            if !starts_by(i + 2) {
                return i + 1;
            }
        }
        self.find(s)
    }

    #[inline]
    fn solve(&self, i: usize, s: f64) -> Inverse {
        let l = &self.leaves[i];
        let target = (s - l.s0).clamp(0.0, l.len);
        let guess = if l.len > 0.0 {
            chebyshev::eval(&l.ci, 2.0 * target / l.len - 1.0).clamp(l.u0, l.u1)
        } else {
            l.u0
        };
        let (u, iterations) = newton(l, target, guess, MAX_ITER);
        Inverse {
            u,
            piece: l.piece,
            iterations,
        }
    }
}

/// Safeguarded Newton for `s_leaf(u) = target` on `[u0, u1]`: a step that
/// leaves the current bracket is replaced by bisection. Stops when a step is
/// below `STEP_TOL` of the leaf width (quadratic convergence then leaves an
/// error below rounding) or after `max_iter` iterations.
#[inline(always)]
fn newton(l: &Leaf, target: f64, guess: f64, max_iter: u32) -> (f64, u32) {
    let du = l.u1 - l.u0;
    let dt_du = 2.0 / du;
    let tol = STEP_TOL * du;
    let (mut lo, mut hi) = (l.u0, l.u1);
    let mut u = guess;
    let mut it = 0;
    while it < max_iter {
        it += 1;
        let t = l.t_of(u);
        let f = chebyshev::eval(&l.c, t) - target;
        if f > 0.0 {
            hi = u;
        } else {
            lo = u;
        }
        let fp = chebyshev::eval(&l.dc, t) * dt_du;
        let mut next = u - f / fp;
        if !(next >= lo && next <= hi) {
            next = 0.5 * (lo + hi);
        }
        let step = libm::fabs(next - u);
        u = next;
        if step <= tol || f == 0.0 {
            break;
        }
    }
    (u, it)
}

/// Where [`build_leaves`] appends: the leaves so far and the arc length they cover (mm).
struct Leaves<'a> {
    s: &'a mut f64,
    out: &'a mut Vec<Leaf>,
}

/// Fits the series on `[a, b]` (a part of `piece`, whose length is `scale`)
/// and appends leaves, halving the interval while the fit misses its
/// tolerance `FIT_TOL * scale` (at most `MAX_SPLIT_DEPTH` times). `integral`
/// is the adaptive integral over `[a, b]` when already known.
#[allow(clippy::too_many_arguments)]
fn build_leaves(
    gl: &GaussLegendre,
    speed: &impl Fn(f64) -> f64,
    piece: usize,
    (a, b): (f64, f64),
    scale: f64,
    integral: Option<f64>,
    out: &mut Leaves,
    depth: u32,
) {
    let t_nodes = chebyshev::nodes();
    let u_of = |t: f64| 0.5 * (a + b) + 0.5 * (b - a) * t;
    // Nodes descend in t; accumulate from t = -1 (index DEG) upwards. The
    // node intervals are short, so one 8-point rule each suffices; the sum
    // is checked against the adaptive integral over the whole leaf.
    let mut vals = [0.0; DEG + 1];
    for j in (0..DEG).rev() {
        let (ua, ub) = (u_of(t_nodes[j + 1]), u_of(t_nodes[j]));
        vals[j] = vals[j + 1] + gl.rule(speed, ua, ub);
    }
    let len = vals[0];
    let integral = integral.unwrap_or_else(|| gl.adaptive(speed, a, b, QUAD_TOL, scale));
    let mut worst = libm::fabs(len - integral);
    let c = chebyshev::fit(&vals);
    // Check between the nodes against independent quadrature.
    for j in 0..DEG {
        let tm = 0.5 * (t_nodes[j] + t_nodes[j + 1]);
        let exact = vals[j + 1] + gl.rule(speed, u_of(t_nodes[j + 1]), u_of(tm));
        worst = worst.max(libm::fabs(chebyshev::eval(&c, tm) - exact));
    }
    let ok = worst <= FIT_TOL * scale.max(f64::MIN_POSITIVE);
    if !ok && depth < MAX_SPLIT_DEPTH && b - a > 1e-12 * (libm::fabs(a) + libm::fabs(b)) {
        let m = 0.5 * (a + b);
        build_leaves(gl, speed, piece, (a, m), scale, None, out, depth + 1);
        build_leaves(gl, speed, piece, (m, b), scale, None, out, depth + 1);
        return;
    }
    let mut leaf = Leaf {
        u0: a,
        u1: b,
        s0: *out.s,
        len,
        piece,
        c,
        dc: chebyshev::derivative(&c),
        ci: [0.0; DEG + 1],
    };
    // Inverse series: u at the Lobatto nodes in s, by Newton on the forward
    // series (build time, generous iteration limit).
    let u_nodes: [f64; DEG + 1] = core::array::from_fn(|j| {
        let target = 0.5 * len * (1.0 + t_nodes[j]);
        let guess = a + (b - a) * 0.5 * (1.0 + t_nodes[j]);
        newton(&leaf, target, guess, 200).0
    });
    leaf.ci = chebyshev::fit(&u_nodes);
    out.out.push(leaf);
    *out.s += len;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nurbs::Nurbs;
    use alloc::vec;

    #[test]
    fn the_cursor_finds_what_the_search_finds() {
        let points = vec![
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [10.0, 8.0, 0.0, 0.0, 0.0, 0.0],
            [20.0, -6.0, 1.0, 0.0, 0.0, 0.0],
            [30.0, 9.0, -1.0, 0.0, 0.0, 0.0],
            [40.0, -4.0, 2.0, 0.0, 0.0, 0.0],
            [50.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ];
        let knots = vec![0.0, 0.0, 0.0, 0.0, 0.3, 0.6, 1.0, 1.0, 1.0, 1.0];
        let weights = vec![1.0, 0.7, 1.0, 0.8, 1.0, 1.0];
        let curve = Nurbs::new(3, knots, points, weights).unwrap();
        let table = ArcLengthTable::new(&curve);
        assert!(table.leaf_count() > 3);
        let mut probes = vec![-1.0, f64::NAN, table.length(), table.length() + 1.0];
        for l in &table.leaves {
            probes.extend([l.s0, l.s0.next_down(), l.s0.next_up(), l.s0 + 0.5 * l.len]);
        }
        for from in 0..table.leaf_count() + 2 {
            for &s in &probes {
                let mut cursor = Cursor { leaf: from };
                let (found, searched) = (table.u_at_s_cursor(s, &mut cursor), table.u_at_s(s));
                assert_eq!(found.u.to_bits(), searched.u.to_bits(), "s {s} from {from}");
                assert_eq!(found.piece, searched.piece);
                assert_eq!(cursor.leaf, table.find(s));
            }
        }
    }
}
