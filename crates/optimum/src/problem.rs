//! One convex subproblem of the iteration, a second-order cone program solved by Clarabel.
//!
//! Variables, scaled per node so that they are of order one: `b_i = β_i x_i`,
//! `v_i = sqrt(β_i) y_i` and the cell times `t_i = τ_i z_i` (`β_i` where `b_i` can go in
//! this step, `τ_i` the cell's time at those speeds). The objective is the section's time
//! `Σ t_i` with, for every cell, `t_i (v_i + v_{i+1}) ≥ 2 Δs_i` (next to rest `t v ≥ f Δs`,
//! [`crate::timing::RestCells`]) and for every node `v_i² ≤ b_i` (rotated cones): the exact
//! time of a profile with `b` linear on every cell, convex in `b` (Verscheure et al. 2009),
//! within a fraction of a per cent of the time of the Hermite profile the rows describe. The
//! velocity and acceleration rows are linear in `b`. A jerk row `sqrt(b_at)·|L(b)| + R(b) ≤ J`
//! (`b_at` a form in `b`, [`crate::rows::JerkRow`]) is not convex; it is replaced by its
//! inner approximation at the current profile `b⁰`: `J / sqrt(b_at)` is convex, so its
//! tangent at `b⁰_at` lies below it, and
//!
//! `(v⁰ / J)·|L(b)| + b_at / (2 b⁰_at) + R(b) / J ≤ 3/2`
//!
//! implies the jerk row (exactly when there is no reserve `R`, up to the reserve's change of
//! speed otherwise) and is tight at `b = b⁰`. So `b⁰` is feasible, every answer is a profile
//! within the limits, and each subproblem's time is at most the last one's.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use crate::reserve::Term;
use crate::rows::{Rows, form};

/// Smallest `b⁰` a tangent is taken at, as a share of the largest upper bound (an interior
/// node of a feasible profile is never at rest; this guards the division).
const MIN_B_RATIO: f64 = 1e-30;

/// An upper bound of `b` more than this many times its scale is left out (implied by the
/// jerk rows, which keep `b` within 3 b⁰ = its scale).
const IMPLIED_BOUND: f64 = 10.0;

/// A sparse matrix under construction, by triplets.
#[derive(Default)]
struct Triplets {
    rows: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
    /// Right-hand side per row.
    rhs: Vec<f64>,
}

impl Triplets {
    /// Starts a row with right-hand side `rhs` and returns its index.
    fn row(&mut self, rhs: f64) -> usize {
        self.rhs.push(rhs);
        self.rhs.len() - 1
    }

    fn add(&mut self, row: usize, col: usize, val: f64) {
        if val != 0.0 {
            self.rows.push(row);
            self.cols.push(col);
            self.vals.push(val);
        }
    }
}

/// What one subproblem returned.
#[derive(Debug, Clone)]
pub struct Answer {
    /// The new profile, `b` in mm²/s² per node.
    pub b: Vec<f64>,
    /// The solver's objective, the section's time in s.
    pub time_s: f64,
    /// Whether the solver reached its tolerances. When it stalls short of them (insufficient
    /// progress, iteration limit) its last iterate is returned: the caller pulls it inside
    /// the constraints before use, so it is still a profile within the limits, only perhaps
    /// not the subproblem's best.
    pub converged: bool,
}

/// Solves the subproblem at the profile `b0` (mm²/s², feasible) for nodes at `s_mm` with
/// `rows` and the reserve `terms`. `Err` carries the solver's status.
pub fn solve(s_mm: &[f64], rows: &Rows, terms: &[Term], b0: &[f64]) -> Result<Answer, String> {
    let n = s_mm.len();
    let cells = n - 1;
    let top = rows.upper.iter().copied().fold(0.0, f64::max);
    if !(top > 0.0 && top.is_finite()) {
        return Err("no speed allowed".into());
    }
    // Per-node scales: where the answer can go. A jerk row keeps `b` within 3 b⁰ (its
    // tangent term alone); elsewhere (BRISK) the upper bound is the scale. 1 at the ends
    // (fixed at rest).
    let mut jerk_limited = vec![false; n];
    for row in rows.jerk.iter().filter(|r| r.at.len() == 1) {
        jerk_limited[row.at[0].node] = true;
    }
    let beta: Vec<f64> = (0..n)
        .map(|i| {
            if i == 0 || i == n - 1 {
                1.0
            } else if jerk_limited[i] {
                rows.upper[i].min(3.0 * b0[i]).max(MIN_B_RATIO * top)
            } else {
                rows.upper[i]
            }
        })
        .collect();
    let gamma: Vec<f64> = (0..n)
        .map(|i| {
            if i == 0 || i == n - 1 {
                0.0
            } else {
                beta[i].sqrt()
            }
        })
        .collect();
    // Cell time scales: the time of the cell at the scaled speeds.
    let tau: Vec<f64> = (0..cells)
        .map(|i| rows.rest.factor(i, cells) * (s_mm[i + 1] - s_mm[i]) / (gamma[i] + gamma[i + 1]))
        .collect();
    if tau.iter().any(|t| !t.is_finite()) {
        return Err("a cell at rest".into());
    }
    let tau_total: f64 = tau.iter().sum();
    let (ib, iv, it) = (0, n, 2 * n);
    let vars = 2 * n + cells;
    let mut a = Triplets::default();
    let mut cones: Vec<SupportedConeT<f64>> = Vec::new();

    // Rest at both ends.
    for col in [ib, ib + n - 1, iv, iv + n - 1] {
        let r = a.row(0.0);
        a.add(r, col, 1.0);
    }
    cones.push(SupportedConeT::ZeroConeT(4));

    // Linear rows.
    let mut linear = 0;
    for (i, (&up, &scale)) in rows.upper.iter().zip(&beta).enumerate().take(n - 1).skip(1) {
        // Far above what the jerk rows allow, the bound is implied (and would only spoil the
        // solver's scaling).
        if up <= IMPLIED_BOUND * scale {
            let r = a.row(up / scale);
            a.add(r, ib + i, 1.0);
            linear += 1;
        }
    }
    for row in &rows.accel {
        for sign in [1.0, -1.0] {
            let r = a.row(1.0);
            for c in &row.coefs {
                a.add(r, ib + c.node, sign * c.value * beta[c.node] / row.limit);
            }
            linear += 1;
        }
    }
    for row in &rows.jerk {
        let b0i = form(&row.at, b0).max(MIN_B_RATIO * top);
        let v0 = b0i.sqrt();
        let reserve: Vec<(f64, &Term)> = row
            .reserve
            .iter()
            .flat_map(|w| {
                let start = terms.partition_point(|t| (t.node, t.axis) < (w.node, row.axis));
                terms[start..]
                    .iter()
                    .take_while(move |t| t.node == w.node && t.axis == row.axis)
                    .map(move |t| (w.value, t))
            })
            .collect();
        for sign in [1.0, -1.0] {
            let r = a.row(1.5);
            for c in &row.coefs {
                a.add(
                    r,
                    ib + c.node,
                    sign * v0 * c.value * beta[c.node] / row.limit,
                );
            }
            for c in &row.at {
                a.add(r, ib + c.node, 0.5 * c.value * beta[c.node] / b0i);
            }
            for (w, t) in &reserve {
                a.add(r, ib + t.on, w * t.coef * beta[t.on] / row.limit);
            }
            linear += 1;
        }
    }
    cones.push(SupportedConeT::NonnegativeConeT(linear));

    // v_i² ≤ b_i (with v = γ y, b = β x, γ² = β: y² ≤ x): (x + 1, x − 1, 2y) in the cone.
    for i in 1..n - 1 {
        let r = a.row(1.0);
        a.add(r, ib + i, -1.0);
        let r = a.row(-1.0);
        a.add(r, ib + i, -1.0);
        let r = a.row(0.0);
        a.add(r, iv + i, -2.0);
        cones.push(SupportedConeT::SecondOrderConeT(3));
    }
    // t_i (v_i + v_{i+1}) ≥ 2 Δs_i with t = τ z: z·u ≥ 1, u = (γ_i y_i + γ_{i+1} y_{i+1}) /
    // (γ_i + γ_{i+1}), as (z + u, z − u, 2) in the cone.
    for i in 0..cells {
        let g = gamma[i] + gamma[i + 1];
        let (wa, wb) = (gamma[i] / g, gamma[i + 1] / g);
        let r = a.row(0.0);
        a.add(r, it + i, -1.0);
        a.add(r, iv + i, -wa);
        a.add(r, iv + i + 1, -wb);
        let r = a.row(0.0);
        a.add(r, it + i, -1.0);
        a.add(r, iv + i, wa);
        a.add(r, iv + i + 1, wb);
        a.row(2.0);
        cones.push(SupportedConeT::SecondOrderConeT(3));
    }

    let m = a.rhs.len();
    let mat = CscMatrix::new_from_triplets(m, vars, a.rows, a.cols, a.vals);
    let p = CscMatrix::zeros((vars, vars));
    let mut q = vec![0.0; vars];
    for (x, t) in q[it..].iter_mut().zip(&tau) {
        *x = t / tau_total;
    }
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .build()
        .map_err(|e| e.to_string())?;
    let mut solver =
        DefaultSolver::new(&p, &q, &mat, &a.rhs, &cones, settings).map_err(|e| e.to_string())?;
    solver.solve();
    let sol = &solver.solution;
    let converged = match sol.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => true,
        SolverStatus::InsufficientProgress | SolverStatus::MaxIterations
            if sol.x.iter().all(|x| x.is_finite()) =>
        {
            false
        }
        status => return Err(format!("{status:?}")),
    };
    let b = (0..n)
        .map(|i| (sol.x[ib + i] * beta[i]).clamp(0.0, rows.upper[i]))
        .collect();
    Ok(Answer {
        b,
        time_s: sol.obj_val * tau_total,
        converged,
    })
}
