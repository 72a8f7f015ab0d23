//! One convex subproblem of the iteration, a second-order cone program solved by Clarabel.
//!
//! Variables (scaled so that they are of order one): `b_i / b_ref`, `v_i / v_ref` and the
//! cell times `t_i · v_ref / L` (`v_ref² = b_ref` the largest upper bound, `L` the section's
//! length). The objective is the section's time `Σ t_i` with, for every cell,
//! `t_i (v_i + v_{i+1}) ≥ 2 Δs_i` and for every node `v_i² ≤ b_i` (rotated cones): the
//! exact time of a profile with `b` linear on every cell, convex in `b` (Verscheure et al.
//! 2009). The velocity and acceleration rows are linear in `b`. A jerk row
//! `sqrt(b_i)·|L(b)| + R(b) ≤ J` is not convex; it is replaced by its inner approximation at
//! the current profile `b⁰`: `J / sqrt(b_i)` is convex, so its tangent at `b⁰_i` lies below
//! it, and
//!
//! `(v⁰_i / J)·|L(b)| + b_i / (2 b⁰_i) + R(b) / J ≤ 3/2`
//!
//! implies the jerk row (exactly when there is no reserve `R`, up to the reserve's change of
//! speed otherwise) and is tight at `b = b⁰`. So `b⁰` is feasible, every answer is a profile
//! within the limits, and each subproblem's time is at most the last one's.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use crate::reserve::Term;
use crate::rows::Rows;

/// Smallest `b⁰ / b_ref` a tangent is taken at (an interior node of a feasible profile is
/// never at rest; this guards the division).
const MIN_B_RATIO: f64 = 1e-14;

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
}

/// Solves the subproblem at the profile `b0` (mm²/s², feasible) for nodes at `s_mm` with
/// `rows` and the reserve `terms`. `Err` carries the solver's status.
pub fn solve(s_mm: &[f64], rows: &Rows, terms: &[Term], b0: &[f64]) -> Result<Answer, String> {
    let n = s_mm.len();
    let cells = n - 1;
    let length = s_mm[n - 1] - s_mm[0];
    let b_ref = rows.upper.iter().copied().fold(0.0, f64::max);
    if !(b_ref > 0.0 && b_ref.is_finite() && length > 0.0) {
        return Err("no speed allowed".into());
    }
    let v_ref = b_ref.sqrt();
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
    for i in 1..n - 1 {
        let r = a.row(rows.upper[i] / b_ref);
        a.add(r, ib + i, 1.0);
        linear += 1;
    }
    for row in &rows.accel {
        for sign in [1.0, -1.0] {
            let r = a.row(1.0);
            for c in &row.coefs {
                a.add(r, ib + c.node, sign * c.value * b_ref / row.limit);
            }
            linear += 1;
        }
    }
    for row in &rows.jerk {
        let i = row.node;
        let b0i = b0[i].max(MIN_B_RATIO * b_ref);
        let v0 = b0i.sqrt();
        let start = terms.partition_point(|t| (t.node, t.axis) < (i, row.axis));
        let reserve = terms[start..]
            .iter()
            .take_while(|t| t.node == i && t.axis == row.axis);
        for sign in [1.0, -1.0] {
            let r = a.row(1.5);
            for c in &row.coefs {
                a.add(r, ib + c.node, sign * v0 * c.value * b_ref / row.limit);
            }
            a.add(r, ib + i, 0.5 * b_ref / b0i);
            for t in reserve.clone() {
                a.add(r, ib + t.on, t.coef * b_ref / row.limit);
            }
            linear += 1;
        }
    }
    cones.push(SupportedConeT::NonnegativeConeT(linear));

    // v_i² ≤ b_i: (b + 1, b − 1, 2v) in the second-order cone.
    for i in 1..n - 1 {
        let r = a.row(1.0);
        a.add(r, ib + i, -1.0);
        let r = a.row(-1.0);
        a.add(r, ib + i, -1.0);
        let r = a.row(0.0);
        a.add(r, iv + i, -2.0);
        cones.push(SupportedConeT::SecondOrderConeT(3));
    }
    // t_i (v_i + v_{i+1}) ≥ 2 Δs_i: (t + u, t − u, 2 sqrt(2 Δs)) with u = v_i + v_{i+1}.
    for i in 0..cells {
        let ds = (s_mm[i + 1] - s_mm[i]) / length;
        let r = a.row(0.0);
        a.add(r, it + i, -1.0);
        a.add(r, iv + i, -1.0);
        a.add(r, iv + i + 1, -1.0);
        let r = a.row(0.0);
        a.add(r, it + i, -1.0);
        a.add(r, iv + i, 1.0);
        a.add(r, iv + i + 1, 1.0);
        a.row(2.0 * (2.0 * ds.max(0.0)).sqrt());
        cones.push(SupportedConeT::SecondOrderConeT(3));
    }

    let m = a.rhs.len();
    let mat = CscMatrix::new_from_triplets(m, vars, a.rows, a.cols, a.vals);
    let p = CscMatrix::zeros((vars, vars));
    let mut q = vec![0.0; vars];
    for x in &mut q[it..] {
        *x = 1.0;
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
    if !matches!(
        sol.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    ) {
        return Err(format!("{:?}", sol.status));
    }
    let b = (0..n)
        .map(|i| (sol.x[ib + i] * b_ref).clamp(0.0, rows.upper[i]))
        .collect();
    Ok(Answer {
        b,
        time_s: sol.obj_val * length / v_ref,
    })
}
