//! The discretised constraints of a section's grid, linear in the squared path speed
//! `b = v²` at the nodes.
//!
//! At node `i` with one-sided derivatives `T = C'`, `K = C''`, `K' = C'''` (per side where
//! the curvature jumps), and `b'`, `b''` from three-point finite differences on the
//! non-uniform grid, axis `a` sees
//! - velocity `T_a v` (in the upper bound of `b`, [`crate::node::Node::b_cap`]);
//! - acceleration `K_a b + T_a b'/2`, within `±A_a`: an [`AccelRow`];
//! - jerk `v (K'_a b + 1.5 K_a b' + 0.5 T_a b'')` under SOFT, within `±J_a` less the
//!   curvature-step reserve ([`crate::reserve`]): a [`JerkRow`].
//!
//! At the section's ends `b = 0`. The first and last cells are bounded by the fastest start
//! from rest along the end tangent: `b ≤ (J²/4)·(6h/J)^(4/3)` (jerk `J` from zero
//! acceleration) and `b ≤ 2 A h` (`A`, `J` the tangential limits, [`tangential_limits`]);
//! this keeps the acceleration at rest zero (under SOFT) as the cells shrink.

use contour_geom::AXES;

use crate::estimate::{TangentialLimits, tangential_limits};
use crate::limits::SegmentLimits;
use crate::node::{Node, TINY};

/// One coefficient of a linear form in `b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coef {
    /// Node index.
    pub node: usize,
    /// Coefficient (unit depends on the row).
    pub value: f64,
}

/// `|Σ coef·b| ≤ limit`: an axis acceleration at a node, mm/s².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AccelRow {
    /// The form, 1/mm (acceleration in mm/s² for `b` in mm²/s²).
    pub coefs: [Coef; 3],
    /// The limit, mm/s².
    pub limit: f64,
}

/// `sqrt(b[node]) · |Σ coef·b| + reserve ≤ limit`: an axis jerk at a node, mm/s³.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JerkRow {
    /// Node index.
    pub node: usize,
    /// Axis.
    pub axis: usize,
    /// The form `L(b)`, 1/mm² (`v·L` in mm/s³).
    pub coefs: [Coef; 3],
    /// The limit, mm/s³.
    pub limit: f64,
}

/// Evaluates a linear form at `b`.
pub fn form(coefs: &[Coef; 3], b: &[f64]) -> f64 {
    coefs.iter().map(|c| c.value * b[c.node]).sum()
}

/// All constraints of one section.
#[derive(Debug, Clone, Default)]
pub struct Rows {
    /// Upper bound of `b` per node, mm²/s² (0 at the ends).
    pub upper: Vec<f64>,
    /// Acceleration rows.
    pub accel: Vec<AccelRow>,
    /// Jerk rows (SOFT sides only).
    pub jerk: Vec<JerkRow>,
}

/// Three-point weights of the first and second derivative at the middle of nodes spaced
/// `h0` and `h1` (mm).
struct Weights {
    d1: [f64; 3],
    d2: [f64; 3],
}

fn weights(h0: f64, h1: f64) -> Weights {
    let sum = h0 + h1;
    Weights {
        d1: [-h1 / (h0 * sum), (h1 - h0) / (h0 * h1), h0 / (h1 * sum)],
        d2: [2.0 / (h0 * sum), -2.0 / (h0 * h1), 2.0 / (h1 * sum)],
    }
}

/// Largest `b` (mm²/s²) a cell of `h_mm` next to a rest allows under `lim`.
pub fn rest_cap(h_mm: f64, lim: &TangentialLimits) -> f64 {
    let (a, j) = (lim.acceleration_mm_s2, lim.jerk_mm_s3);
    let mut b = 2.0 * a * h_mm;
    if j.is_finite() {
        b = b.min(0.25 * j * j * (6.0 * h_mm / j).powf(4.0 / 3.0));
    }
    b
}

/// The rows of `nodes` (at least three) whose sides run under `limits` (by segment).
pub fn rows(nodes: &[Node], limits: &[SegmentLimits]) -> Rows {
    let n = nodes.len();
    let mut upper: Vec<f64> = nodes.iter().map(|p| p.b_cap).collect();
    upper[0] = 0.0;
    upper[n - 1] = 0.0;
    let h_first = nodes[1].s_mm - nodes[0].s_mm;
    let h_last = nodes[n - 1].s_mm - nodes[n - 2].s_mm;
    let first = &nodes[0].right;
    let last = &nodes[n - 1].left;
    upper[1] = upper[1].min(rest_cap(
        h_first,
        &tangential_limits(first, &limits[first.seg]),
    ));
    upper[n - 2] = upper[n - 2].min(rest_cap(
        h_last,
        &tangential_limits(last, &limits[last.seg]),
    ));

    let mut out = Rows {
        upper,
        ..Rows::default()
    };
    for i in 1..n - 1 {
        let w = weights(
            nodes[i].s_mm - nodes[i - 1].s_mm,
            nodes[i + 1].s_mm - nodes[i].s_mm,
        );
        let at = |k: usize, value: f64| Coef {
            node: i + k - 1,
            value,
        };
        for side in nodes[i].sides() {
            let lim = &limits[side.seg];
            for a in 0..AXES {
                let (t, k, k3) = (side.d1[a], side.d2[a], side.d3[a]);
                if t.abs() <= TINY && k.abs() <= TINY && k3.abs() <= TINY {
                    continue;
                }
                let centre = |m: usize| if m == 1 { 1.0 } else { 0.0 };
                out.accel.push(AccelRow {
                    coefs: core::array::from_fn(|m| at(m, k * centre(m) + 0.5 * t * w.d1[m])),
                    limit: lim.acceleration_mm_s2[a],
                });
                if lim.soft {
                    out.jerk.push(JerkRow {
                        node: i,
                        axis: a,
                        coefs: core::array::from_fn(|m| {
                            at(m, k3 * centre(m) + 1.5 * k * w.d1[m] + 0.5 * t * w.d2[m])
                        }),
                        limit: lim.jerk_mm_s3[a],
                    });
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_are_exact_on_quadratics() {
        let (h0, h1) = (0.3, 0.7);
        let f = |x: f64| 2.0 + 3.0 * x + 5.0 * x * x;
        let vals = [f(-h0), f(0.0), f(h1)];
        let w = weights(h0, h1);
        let d1: f64 = w.d1.iter().zip(&vals).map(|(a, b)| a * b).sum();
        let d2: f64 = w.d2.iter().zip(&vals).map(|(a, b)| a * b).sum();
        assert!((d1 - 3.0).abs() < 1e-12, "{d1}");
        assert!((d2 - 10.0).abs() < 1e-12, "{d2}");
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
