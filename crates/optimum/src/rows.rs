//! The discretised constraints of a section's grid, linear in the squared path speed
//! `b = v²` at the nodes.
//!
//! **The profile between the nodes** is the one the sampled check follows
//! ([`crate::timing::Motion`]): on every cell `b(s)` is the cubic Hermite interpolant of the
//! node values and the node slopes `b'_k`, so the path acceleration `b'/2` is continuous.
//! The slope at a node is the five-point difference on the non-uniform grid, except at the
//! [`REST_NODES`] nodes nearest to either rest, where it is the slope of the law of a start
//! from rest (`b ∝ d^(4/3)` under SOFT, a jerk-limited start from zero acceleration; `b ∝ d`
//! under BRISK; `d` the distance from rest): `f·b/d` with `f` = 4/3 or 1. Differences of
//! `b ∝ d^(4/3)` misjudge its slope there (by a seventh at the first node of a grid uniform
//! in time), and the Hermite `b''` four times that. A slope is a linear form in `b`
//! ([`Rows::slopes`]).
//!
//! With one-sided derivatives `T = C'`, `K = C''`, `K' = C'''` of the path (per side where
//! the curvature jumps), axis `a` sees
//! - velocity `T_a v` (in the upper bound of `b`, [`crate::node::Node::b_cap`]);
//! - acceleration `K_a b + T_a b'/2` at every node, within `±A_a`: an [`AccelRow`];
//! - jerk `v (K'_a b + 1.5 K_a b' + 0.5 T_a b'')` under SOFT at both ends of every cell
//!   between the two next to rest, with the Hermite interpolant's `b''` there, within `±J_a`
//!   less the curvature-step reserve ([`crate::reserve`]): a [`JerkRow`]. The interpolant's
//!   `b''` is linear along the cell, so on a line the jerk is bounded between the ends;
//! - and inside the cells ([`Rows::add_inside`]) the acceleration at the quarter points and,
//!   where the speed changes fast along a cell, the jerk at its middle.
//!
//! At the section's ends `b = 0`. The first and last [`REST_NODES`] nodes are bounded by the
//! fastest start from rest along the end tangent, at their distance `d` from the end:
//! `b ≤ (J²/4)·(6d/J)^(4/3)` (jerk `J` from zero acceleration) and `b ≤ 2 A d` (`A`, `J` the
//! tangential limits, [`tangential_limits`]). On the first and last cell this is the jerk
//! limit of their law; beyond, it holds the profile to the jerk-limited start where
//! differences of `b ∝ s^(4/3)` misjudge its derivatives.

use contour_geom::AXES;

use crate::estimate::{TangentialLimits, tangential_limits};
use crate::limits::SegmentLimits;
use crate::node::{Node, Side, TINY};
use crate::timing::RestCells;

/// Nodes at either end bounded by the jerk-limited start from rest.
pub const REST_NODES: usize = 8;

/// One coefficient of a linear form in `b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coef {
    /// Node index.
    pub node: usize,
    /// Coefficient (unit depends on the row).
    pub value: f64,
}

/// Points of the finite-difference stencil of a node slope.
pub const SLOPE_POINTS: usize = 5;
/// A cell whose `b` changes by more than this factor gets a jerk row at its middle
/// ([`Rows::add_inside`]).
pub const MIDPOINT_RATIO: f64 = 1.2;
/// Shares of a cell at which [`Rows::add_inside`] bounds the acceleration.
pub const INSIDE_POINTS: [f64; 3] = [0.25, 0.5, 0.75];

/// `|Σ coef·b| ≤ limit`: an axis acceleration at a node, mm/s².
#[derive(Debug, Clone, PartialEq)]
pub struct AccelRow {
    /// The form, 1/mm (acceleration in mm/s² for `b` in mm²/s²).
    pub coefs: Vec<Coef>,
    /// The limit, mm/s².
    pub limit: f64,
}

/// `sqrt(b_at) · |Σ coef·b| + reserve ≤ limit`: an axis jerk at one end of a cell or at its
/// middle, mm/s³.
#[derive(Debug, Clone, PartialEq)]
pub struct JerkRow {
    /// `b` where the jerk is taken, as a form: the node's own at a cell's end, the Hermite
    /// value at its middle.
    pub at: Vec<Coef>,
    /// The nodes whose curvature-step reserve applies, with their weights.
    pub reserve: Vec<Coef>,
    /// Axis.
    pub axis: usize,
    /// The form `L(b)` on the cell's nodes and their neighbours, 1/mm² (`v·L` in mm/s³).
    pub coefs: Vec<Coef>,
    /// The limit, mm/s³.
    pub limit: f64,
}

/// Evaluates a linear form at `b`.
pub fn form(coefs: &[Coef], b: &[f64]) -> f64 {
    coefs.iter().map(|c| c.value * b[c.node]).sum()
}

/// All constraints of one section.
#[derive(Debug, Clone)]
pub struct Rows {
    /// Upper bound of `b` per node, mm²/s² (0 at the ends).
    pub upper: Vec<f64>,
    /// The slope `b'` at every node as a form in `b`, 1/mm (zero at the ends).
    pub slopes: Vec<Vec<Coef>>,
    /// Acceleration rows.
    pub accel: Vec<AccelRow>,
    /// Jerk rows (SOFT sides only).
    pub jerk: Vec<JerkRow>,
    /// How the cells next to rest are crossed (SOFT or BRISK start and end).
    pub rest: RestCells,
}

impl Rows {
    /// The Hermite interpolant's value, slope and second derivative at the share `u` of
    /// cell `i` (of length `h` mm), as forms in `b`.
    fn hermite_forms(&self, i: usize, h: f64, u: f64) -> [Vec<Coef>; 3] {
        let pair = |x: f64, y: f64| {
            vec![
                Coef { node: i, value: x },
                Coef {
                    node: i + 1,
                    value: y,
                },
            ]
        };
        let (u2, u3) = (u * u, u * u * u);
        let mut at = pair(2.0 * u3 - 3.0 * u2 + 1.0, -2.0 * u3 + 3.0 * u2);
        accumulate(&mut at, &self.slopes[i], (u3 - 2.0 * u2 + u) * h);
        accumulate(&mut at, &self.slopes[i + 1], (u3 - u2) * h);
        let mut slope = pair((6.0 * u2 - 6.0 * u) / h, (-6.0 * u2 + 6.0 * u) / h);
        accumulate(&mut slope, &self.slopes[i], 3.0 * u2 - 4.0 * u + 1.0);
        accumulate(&mut slope, &self.slopes[i + 1], 3.0 * u2 - 2.0 * u);
        let mut curve = pair((12.0 * u - 6.0) / (h * h), (-12.0 * u + 6.0) / (h * h));
        accumulate(&mut curve, &self.slopes[i], (6.0 * u - 4.0) / h);
        accumulate(&mut curve, &self.slopes[i + 1], (6.0 * u - 2.0) / h);
        [at, slope, curve]
    }

    /// Adds rows inside every cell (the two next to rest excepted): the acceleration at
    /// [`INSIDE_POINTS`] (the interpolant's slope is quadratic along a cell and exceeds its
    /// ends' where the profile turns, at the kinks of a profile limited by acceleration),
    /// and, under SOFT where the profile `b` (mm²/s²) changes along the cell by more than
    /// [`MIDPOINT_RATIO`], the jerk at the middle (there the speed changes as much as
    /// `b''`, and their product can exceed the values at the ends, near rest where
    /// `b ∝ d^(4/3)`). The path's derivatives inside are interpolated linearly between the
    /// cell's two ends'.
    pub fn add_inside(&mut self, nodes: &[Node], limits: &[SegmentLimits], b: &[f64]) {
        let n = nodes.len();
        for i in 1..n.saturating_sub(2) {
            let (lo, hi) = (b[i].min(b[i + 1]), b[i].max(b[i + 1]));
            let (l, r) = (&nodes[i].right, &nodes[i + 1].left);
            let lim = &limits[l.seg];
            let h = nodes[i + 1].s_mm - nodes[i].s_mm;
            let jerk_too = lim.soft && hi > MIDPOINT_RATIO * lo;
            for u in INSIDE_POINTS {
                let [at, slope, curve] = self.hermite_forms(i, h, u);
                let mid = |x: &[f64; AXES], y: &[f64; AXES], a: usize| (1.0 - u) * x[a] + u * y[a];
                for a in (0..AXES).filter(|&a| moves(l, a) || moves(r, a)) {
                    let (t, k, k3) = (
                        mid(&l.d1, &r.d1, a),
                        mid(&l.d2, &r.d2, a),
                        mid(&l.d3, &r.d3, a),
                    );
                    let mut coefs = Vec::new();
                    accumulate(&mut coefs, &at, k);
                    accumulate(&mut coefs, &slope, 0.5 * t);
                    self.accel.push(AccelRow {
                        coefs,
                        limit: lim.acceleration_mm_s2[a].min(limits[r.seg].acceleration_mm_s2[a]),
                    });
                    if !(jerk_too && u == 0.5) {
                        continue;
                    }
                    let mut coefs = Vec::new();
                    accumulate(&mut coefs, &at, k3);
                    accumulate(&mut coefs, &slope, 1.5 * k);
                    accumulate(&mut coefs, &curve, 0.5 * t);
                    self.jerk.push(JerkRow {
                        at: at.clone(),
                        reserve: vec![
                            Coef {
                                node: i,
                                value: 1.0 - u,
                            },
                            Coef {
                                node: i + 1,
                                value: u,
                            },
                        ],
                        axis: a,
                        coefs,
                        limit: lim.jerk_mm_s3[a],
                    });
                }
            }
        }
    }

    /// The node slopes of `b`, mm/s² (`b'` in (mm²/s²)/mm).
    pub fn slope_values(&self, b: &[f64]) -> Vec<f64> {
        self.slopes.iter().map(|f| form(f, b)).collect()
    }
}

/// Weights of the first derivative at `x0` of the polynomial through the points `xs`
/// (distinct): the derivatives of the Lagrange basis at `x0`.
fn slope_weights(xs: &[f64], x0: f64) -> Vec<f64> {
    (0..xs.len())
        .map(|j| {
            let mut w = 0.0;
            for m in (0..xs.len()).filter(|&m| m != j) {
                let mut term = 1.0 / (xs[j] - xs[m]);
                for l in (0..xs.len()).filter(|&l| l != j && l != m) {
                    term *= (x0 - xs[l]) / (xs[j] - xs[l]);
                }
                w += term;
            }
            w
        })
        .collect()
}

/// Largest `b` (mm²/s²) a start from rest (at zero acceleration under a finite jerk limit)
/// reaches within `d_mm` under `lim`.
pub fn rest_cap(d_mm: f64, lim: &TangentialLimits) -> f64 {
    let (a, j) = (lim.acceleration_mm_s2, lim.jerk_mm_s3);
    let mut b = 2.0 * a * d_mm;
    if j.is_finite() {
        b = b.min(0.25 * j * j * (6.0 * d_mm / j).powf(4.0 / 3.0));
    }
    b
}

/// True when `side` loads axis `a`.
fn moves(side: &Side, a: usize) -> bool {
    side.d1[a].abs() > TINY || side.d2[a].abs() > TINY || side.d3[a].abs() > TINY
}

/// Adds `scale · f` into the form `out`.
fn accumulate(out: &mut Vec<Coef>, f: &[Coef], scale: f64) {
    for c in f {
        if c.value == 0.0 {
            continue;
        }
        match out.iter_mut().find(|o| o.node == c.node) {
            Some(o) => o.value += scale * c.value,
            None => out.push(Coef {
                node: c.node,
                value: scale * c.value,
            }),
        }
    }
}

/// A single-coefficient form on `node`.
fn single(node: usize, value: f64) -> Vec<Coef> {
    vec![Coef { node, value }]
}

/// The slope factor `f` of a rest law (`b' = f b / h` at the cell's moving end): 4/3 for the
/// jerk-limited start (`b ∝ s^(4/3)`), 1 for constant acceleration.
pub fn slope_law(factor: f64) -> f64 {
    if factor == RestCells::SOFT {
        4.0 / 3.0
    } else {
        1.0
    }
}

/// The rows of `nodes` (at least five) whose sides run under `limits` (by segment).
pub fn rows(nodes: &[Node], limits: &[SegmentLimits]) -> Rows {
    let n = nodes.len();
    let mut upper: Vec<f64> = nodes.iter().map(|p| p.b_cap).collect();
    upper[0] = 0.0;
    upper[n - 1] = 0.0;
    let first = &nodes[0].right;
    let last = &nodes[n - 1].left;
    let (lim_first, lim_last) = (
        tangential_limits(first, &limits[first.seg]),
        tangential_limits(last, &limits[last.seg]),
    );
    let (s0, s1) = (nodes[0].s_mm, nodes[n - 1].s_mm);
    for k in 1..=REST_NODES.min(n - 2) {
        upper[k] = upper[k].min(rest_cap(nodes[k].s_mm - s0, &lim_first));
        let j = n - 1 - k;
        upper[j] = upper[j].min(rest_cap(s1 - nodes[j].s_mm, &lim_last));
    }
    let law = |soft: bool| {
        if soft {
            RestCells::SOFT
        } else {
            RestCells::BRISK
        }
    };
    let rest = RestCells {
        first: law(limits[first.seg].soft),
        last: law(limits[last.seg].soft),
    };
    let h = |i: usize| nodes[i + 1].s_mm - nodes[i].s_mm;

    // Slopes: the rest laws near the ends, differences on five points elsewhere.
    let mut slopes = vec![Vec::new(); n];
    for (k, slope) in slopes.iter_mut().enumerate().take(n - 1).skip(1) {
        *slope = if k <= REST_NODES.min(n / 2 - 1) {
            single(k, slope_law(rest.first) / (nodes[k].s_mm - s0))
        } else if k >= n - 1 - REST_NODES.min(n / 2 - 1) {
            single(k, -slope_law(rest.last) / (s1 - nodes[k].s_mm))
        } else {
            let first = k.saturating_sub(SLOPE_POINTS / 2).min(n - SLOPE_POINTS);
            let xs: Vec<f64> = (first..first + SLOPE_POINTS)
                .map(|j| nodes[j].s_mm)
                .collect();
            slope_weights(&xs, nodes[k].s_mm)
                .into_iter()
                .enumerate()
                .map(|(m, value)| Coef {
                    node: first + m,
                    value,
                })
                .collect()
        };
    }

    let mut accel = Vec::new();
    for k in 1..n - 1 {
        for side in nodes[k].sides() {
            for a in (0..AXES).filter(|&a| moves(side, a)) {
                let mut coefs = Vec::new();
                accumulate(&mut coefs, &slopes[k], 0.5 * side.d1[a]);
                accumulate(&mut coefs, &single(k, side.d2[a]), 1.0);
                accel.push(AccelRow {
                    coefs,
                    limit: limits[side.seg].acceleration_mm_s2[a],
                });
            }
        }
    }

    let mut jerk = Vec::new();
    for i in 1..n.saturating_sub(2) {
        let hi = h(i);
        let lim = &limits[nodes[i].right.seg];
        if !lim.soft {
            continue;
        }
        let diff = [
            Coef {
                node: i,
                value: -1.0,
            },
            Coef {
                node: i + 1,
                value: 1.0,
            },
        ];
        for (node, far, side, sign) in [
            (i, i + 1, &nodes[i].right, 1.0),
            (i + 1, i, &nodes[i + 1].left, -1.0),
        ] {
            for a in (0..AXES).filter(|&a| moves(side, a)) {
                let (t, k, k3) = (side.d1[a], side.d2[a], side.d3[a]);
                let mut coefs = Vec::with_capacity(SLOPE_POINTS + 1);
                // 0.5 T b'' with the Hermite b'' = sign (6 Δb / h² − (4 d_node + 2 d_far) / h).
                accumulate(&mut coefs, &diff, 0.5 * t * sign * 6.0 / (hi * hi));
                accumulate(&mut coefs, &slopes[node], -0.5 * t * sign * 4.0 / hi);
                accumulate(&mut coefs, &slopes[far], -0.5 * t * sign * 2.0 / hi);
                // 1.5 K b' + K' b at the end.
                accumulate(&mut coefs, &slopes[node], 1.5 * k);
                accumulate(&mut coefs, &single(node, k3), 1.0);
                jerk.push(JerkRow {
                    at: single(node, 1.0),
                    reserve: single(node, 1.0),
                    axis: a,
                    coefs,
                    limit: lim.jerk_mm_s3[a],
                });
            }
        }
    }
    Rows {
        upper,
        slopes,
        accel,
        jerk,
        rest,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_weights_are_exact_on_quartics() {
        let xs = [-0.9, -0.3, 0.0, 0.7, 1.6];
        let f = |x: f64| 2.0 + 3.0 * x + 5.0 * x * x - x * x * x + 0.5 * x * x * x * x;
        let vals: Vec<f64> = xs.iter().map(|&x| f(x)).collect();
        let d1: f64 = slope_weights(&xs, 0.0)
            .iter()
            .zip(&vals)
            .map(|(a, b)| a * b)
            .sum();
        assert!((d1 - 3.0).abs() < 1e-12, "{d1}");
    }

    #[test]
    fn rest_cap_is_the_pure_jerk_start_on_short_cells() {
        let lim = TangentialLimits {
            acceleration_mm_s2: 2000.0,
            jerk_mm_s3: 50_000.0,
        };
        // From rest with jerk J: s = J t³/6, v = J t²/2.
        let t = 1e-3;
        let s = 50_000.0 * t * t * t / 6.0;
        let v = 50_000.0 * t * t / 2.0;
        assert!((rest_cap(s, &lim) - v * v).abs() < 1e-9 * v * v);
        // Long cells: the constant-acceleration start.
        assert_eq!(rest_cap(10.0, &lim), 2.0 * 2000.0 * 10.0);
    }
}
