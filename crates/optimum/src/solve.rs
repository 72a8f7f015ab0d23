//! One rest-to-rest section: grid, constraints, a feasible start, the sequence of convex
//! subproblems until the time stops improving, and the sampled check of the answer.

use contour_plan::ceiling::MachineLimits;

use crate::check::{Checked, check};
use crate::estimate::speed_estimate;
use crate::feasible::max_scale;
use crate::grid::places;
use crate::limits::{SegmentLimits, segment_limits};
use crate::node::{Evaluator, Node};
use crate::reserve::{Step, steps, terms};
use crate::rows::{Rows, rows};
use crate::section::Section;
use crate::start::start;
use crate::timing::{Motion, node_times};
use crate::{OptimumError, Settings, problem};

/// Fewest nodes the rows need (five-point slopes).
const MIN_NODES: usize = 6;

/// A point of the optimal profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePoint {
    /// Arc length from the section start, mm.
    pub s_mm: f64,
    /// Path speed, mm/s.
    pub v_mm_s: f64,
    /// Time from the section start, s.
    pub t_s: f64,
}

/// The optimum of one rest-to-rest section.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionOptimum {
    /// Source line of the section's first segment.
    pub line: u32,
    /// Path length, mm.
    pub length_mm: f64,
    /// Duration of the checked motion, s: the solved profile's time times
    /// [`Checked::scale`].
    pub duration_s: f64,
    /// Time of the solved profile on the grid, before the sampled check, s.
    pub solved_s: f64,
    /// Grid cells.
    pub cells: usize,
    /// Convex subproblems solved.
    pub iterations: usize,
    /// `Some` when the iteration ended on a subproblem the solver could not finish (its last
    /// iterate, pulled inside the constraints, gained less than the tolerance): the relative
    /// gain of the step before, which bounds how far from converged the section may be
    /// (infinite when the first subproblem stalled).
    pub stalled_gain: Option<f64>,
    /// What the sampled check found, and the slow-down it needed.
    pub checked: Checked,
    /// The profile at the grid nodes (slowed down by the check's factor).
    pub profile: Vec<ProfilePoint>,
}

/// The section's time with `b` on nodes `s`, s (infinite when a cell cannot be crossed).
fn time_of(s: &[f64], b: &[f64], rows: &Rows) -> f64 {
    node_times(s, b, &rows.rest).map_or(f64::INFINITY, |t| t[t.len() - 1])
}

/// `b` pulled inside the constraints with the reserves at its own node times.
fn pull_inside(s: &[f64], rows: &Rows, st: &[Step], b: &mut [f64], period_s: f64) {
    let Some(t) = node_times(s, b, &rows.rest) else {
        return;
    };
    let lambda = max_scale(rows, &terms(st, &t, period_s), b);
    if lambda < 1.0 {
        let f = lambda * (1.0 - 1e-9);
        for x in b.iter_mut() {
            *x *= f;
        }
    }
}

/// The optimum of `section` on machine `m`.
pub fn solve_section(
    section: &Section,
    m: &MachineLimits,
    settings: &Settings,
) -> Result<SectionOptimum, OptimumError> {
    let limits: Vec<SegmentLimits> = section
        .segments
        .iter()
        .map(|s| segment_limits(s, m))
        .collect::<Result<_, _>>()?;
    let period_s = m.period_s;
    let mut ev = Evaluator::new(section, &limits, m);
    let grid = places(
        &mut ev,
        section,
        &limits,
        settings.cells_per_section,
        period_s,
    )?;
    let nodes: Vec<Node> = grid
        .into_iter()
        .map(|p| ev.node(p))
        .collect::<Result<_, _>>()?;
    if nodes.len() < MIN_NODES {
        return Err(OptimumError::Solver {
            line: section.line(),
            status: "too few grid nodes".into(),
        });
    }
    let s: Vec<f64> = nodes.iter().map(|p| p.s_mm).collect();
    let mut rows = rows(&nodes, &limits);
    let b_est: Vec<f64> = nodes
        .iter()
        .map(|p| {
            let v = p
                .sides()
                .map(|side| speed_estimate(side, p.b_cap, &limits[side.seg]))
                .fold(f64::INFINITY, f64::min);
            v * v
        })
        .collect();
    let st = steps(&nodes, &limits, &b_est, period_s);
    let line = section.line();
    let solver_error = |status: String| OptimumError::Solver { line, status };

    let mut b = start(&nodes, &rows, &limits, &st, period_s);
    rows.add_inside(&nodes, &limits, &b);
    let mut iterations = 0;
    let mut last_gain = f64::INFINITY;
    let mut stalled_gain = None;
    for _ in 0..settings.max_iterations {
        pull_inside(&s, &rows, &st, &mut b, period_s);
        let before = time_of(&s, &b, &rows);
        let t =
            node_times(&s, &b, &rows.rest).ok_or_else(|| solver_error("a cell at rest".into()))?;
        let answer =
            problem::solve(&s, &rows, &terms(&st, &t, period_s), &b).map_err(solver_error)?;
        iterations += 1;
        let mut candidate = answer.b;
        if !answer.converged {
            pull_inside(&s, &rows, &st, &mut candidate, period_s);
        }
        let after = time_of(&s, &candidate, &rows);
        if after < before {
            b = candidate;
        }
        let gain = before - after;
        if gain.is_nan() || gain <= settings.tolerance * after {
            if !answer.converged {
                stalled_gain = Some(last_gain);
            }
            break;
        }
        last_gain = gain / after;
    }
    pull_inside(&s, &rows, &st, &mut b, period_s);
    let motion = Motion::new(&s, &b, &rows.slope_values(&b), rows.rest)
        .ok_or_else(|| solver_error("the profile leaves the positive speeds".into()))?;
    let t = motion.node_times().to_vec();
    let solved_s = motion.duration_s();
    let checked = check(section, &limits, &motion, period_s);
    let profile = s
        .iter()
        .zip(&b)
        .zip(&t)
        .map(|((&s_mm, &b), &t_s)| ProfilePoint {
            s_mm,
            v_mm_s: b.sqrt() / checked.scale,
            t_s: t_s * checked.scale,
        })
        .collect();
    Ok(SectionOptimum {
        line,
        length_mm: section.length_mm(),
        duration_s: solved_s * checked.scale,
        solved_s,
        cells: nodes.len() - 1,
        iterations,
        stalled_gain,
        checked,
        profile,
    })
}
