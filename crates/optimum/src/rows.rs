//! The discretised constraints of a section's grid, linear in the squared path speed
//! `b = v²` at the nodes.
//!
//! At node `i` with one-sided derivatives `T = C'`, `K = C''`, `K' = C'''` (per side where
//! the curvature jumps), and `b'`, `b''` from three-point finite differences on the
//! non-uniform grid, axis `a` sees
//! - velocity `T_a v` (in the upper bound of `b`, [`crate::node::Node::b_cap`]);
//! - acceleration `K_a b + T_a b'/2`, within `±A_a`: an [`AccelRow`];
//! - jerk `v (K'_a b + 1.5 K_a b' + 0.5 T_a b'')` under SOFT, within `±J_a` less the
//!   curvature-step reserve ([`crate::reserve`]): a [`JerkRow`];
//! - and across every cell under SOFT, the change of the acceleration within the jerk limit
//!   times the cell's time: a [`CellRow`].
//!
//! At the section's ends `b = 0`. The first and last [`REST_NODES`] nodes are bounded by the
//! fastest start from rest along the end tangent, at their distance `d` from the end:
//! `b ≤ (J²/4)·(6d/J)^(4/3)` (jerk `J` from zero acceleration) and `b ≤ 2 A d` (`A`, `J` the
//! tangential limits, [`tangential_limits`]). This keeps the acceleration at rest zero (under
//! SOFT) however short the cells, and holds the profile to the jerk-limited start where the
//! three-point differences of `b ∝ s^(4/3)` misjudge `b''` (by a third at the first node, a
//! tenth at the second, as `1/k²`).

use contour_geom::AXES;

use crate::estimate::{TangentialLimits, tangential_limits};
use crate::limits::SegmentLimits;
use crate::node::{Node, TINY};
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

/// `|Σ coef·b| ≤ (J − reserve)·Δt(b)`: the change of an axis acceleration across a cell
/// within what the jerk limit allows in the cell's time `Δt = f Δs / (v_i + v_{i+1})`
/// ([`crate::timing::RestCells`]). The mean of the jerk over the cell, a time-domain form of
/// the jerk row that holds where the speed vanishes (where `v·b''` would let the
/// acceleration step at a node passed at almost no speed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellRow {
    /// The cell, between nodes `cell` and `cell + 1`.
    pub cell: usize,
    /// Axis.
    pub axis: usize,
    /// The form: acceleration at the cell's end minus at its start (one-sided), on nodes
    /// `cell − 1 ..= cell + 2`, 1/mm.
    pub coefs: [Coef; 4],
    /// The jerk limit, mm/s³.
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
    /// Acceleration rows.
    pub accel: Vec<AccelRow>,
    /// Jerk rows (SOFT sides only).
    pub jerk: Vec<JerkRow>,
    /// Cell jerk rows (SOFT cells only).
    pub cells: Vec<CellRow>,
    /// How the cells next to rest are crossed (SOFT or BRISK start and end).
    pub rest: RestCells,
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

/// The rows of `nodes` (at least three) whose sides run under `limits` (by segment).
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

    let law = |soft: bool| if soft { RestCells::SOFT } else { RestCells::BRISK };
    let mut out = Rows {
        upper,
        accel: Vec::new(),
        jerk: Vec::new(),
        cells: Vec::new(),
        rest: RestCells {
            first: law(limits[first.seg].soft),
            last: law(limits[last.seg].soft),
        },
    };
    // Per node and axis, the acceleration form on the left and on the right side (`None`
    // where the axis does not move; zero at the ends, at rest).
    let mut acc_left: Vec<[Option<[Coef; 3]>; AXES]> = vec![[None; AXES]; n];
    let mut acc_right = acc_left.clone();
    for i in 1..n - 1 {
        let w = weights(
            nodes[i].s_mm - nodes[i - 1].s_mm,
            nodes[i + 1].s_mm - nodes[i].s_mm,
        );
        let at = |k: usize, value: f64| Coef {
            node: i + k - 1,
            value,
        };
        let centre = |m: usize| if m == 1 { 1.0 } else { 0.0 };
        for (is_right, side) in [(false, &nodes[i].left), (true, &nodes[i].right)] {
            let lim = &limits[side.seg];
            let distinct = !is_right || nodes[i].left != nodes[i].right;
            for a in 0..AXES {
                let (t, k, k3) = (side.d1[a], side.d2[a], side.d3[a]);
                if t.abs() <= TINY && k.abs() <= TINY && k3.abs() <= TINY {
                    continue;
                }
                let acc: [Coef; 3] =
                    core::array::from_fn(|m| at(m, k * centre(m) + 0.5 * t * w.d1[m]));
                if is_right {
                    acc_right[i][a] = Some(acc);
                } else {
                    acc_left[i][a] = Some(acc);
                }
                if !distinct {
                    continue;
                }
                out.accel.push(AccelRow {
                    coefs: acc,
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
    for i in 0..n - 1 {
        // The cell lies on the segment of node i's right side (and node i+1's left side).
        let seg = if i == 0 {
            nodes[1].left.seg
        } else {
            nodes[i].right.seg
        };
        let lim = &limits[seg];
        if !lim.soft {
            continue;
        }
        for a in 0..AXES {
            let (from, to) = (acc_right[i][a], acc_left[i + 1][a]);
            if from.is_none() && to.is_none() {
                continue;
            }
            let mut coefs = [Coef {
                node: 0,
                value: 0.0,
            }; 4];
            for (m, c) in coefs.iter_mut().enumerate() {
                c.node = (i + m).saturating_sub(1).min(n - 1);
            }
            let mut put = |form: Option<[Coef; 3]>, sign: f64| {
                for c in form.into_iter().flatten() {
                    let slot = c.node + 1 - i;
                    coefs[slot].value += sign * c.value;
                }
            };
            put(to, 1.0);
            put(from, -1.0);
            out.cells.push(CellRow {
                cell: i,
                axis: a,
                coefs,
                limit: lim.jerk_mm_s3[a],
            });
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
