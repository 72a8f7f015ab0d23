//! The sampled convention at curvature steps.
//!
//! Where the curvature vector jumps (a knot of a degree-2 NURBS, a line-arc junction), axis
//! `i`'s acceleration steps by `Δa_i = |ΔK_i| v²` as the path passes. The continuous jerk
//! is then unbounded, so the limit is the one the verifier checks
//! ([`contour_plan::verify()`]): the third difference of the setpoints over one period `T`,
//! which is the jerk averaged under a quadratic B-spline `B` three periods wide. A step at
//! time `τ` adds `Δa_i · B((τ − c)/T) / T` to the stencil centred at `c`, at most
//! [`STEP_WEIGHT`]` · Δa_i / T`, and the continuous jerk adds its `B`-weighted mean over
//! `[c − 1.5T, c + 1.5T]`. So the sampled jerk stays within `J_i` whatever the phase of the
//! samples when, at every time `t`,
//!
//! `|j_i(t)| + Σ_steps |ΔK_i| v_step² · w(|t − τ|) / T ≤ J_i`,
//!
//! with `w(d)` = the largest `B((τ − c)/T)` over the stencils whose support holds `t`:
//! `B(max(0, d/T − 1.5))`, which is `STEP_WEIGHT` within 1.5 periods of the step and falls
//! to zero at 3 periods. This is what the optimum keeps at every node (the reserve is linear
//! in `b = v²` at the step's node); the step alone is then within `STEP_WEIGHT · Δa ≤ J T`,
//! the acceleration jump between two setpoints the jerk limit allows in one period.

use contour_geom::AXES;

use crate::limits::SegmentLimits;
use crate::node::{Node, TINY};

/// Largest weight of an acceleration step `Δa` in the sampled jerk, in units of `Δa / T`.
pub const STEP_WEIGHT: f64 = 0.75;
/// A step whose sampled jerk stays below this share of every axis's limit at the estimated
/// speed has no reserve (the rounding-sized steps at the knots of a fitted cubic spline).
pub const NEGLIGIBLE_SHARE: f64 = 1e-4;
/// Periods on either side of a step within which its reserve applies.
pub const ZONE_PERIODS: f64 = 3.0;

/// True when a curvature step of `dk` (1/mm) crossed at `b` (mm²/s²) takes more than
/// [`NEGLIGIBLE_SHARE`] of a jerk limit `jerk` (mm/s³) in the sampled jerk at period
/// `period_s`.
pub fn significant_step(dk: f64, b: f64, jerk: f64, period_s: f64) -> bool {
    STEP_WEIGHT * dk * b > NEGLIGIBLE_SHARE * jerk * period_s
}

/// The quadratic B-spline of width 3 centred at 0 (peak [`STEP_WEIGHT`] at 0).
fn bspline2(u: f64) -> f64 {
    let u = u.abs();
    if u <= 0.5 {
        STEP_WEIGHT - u * u
    } else if u < 1.5 {
        0.5 * (1.5 - u) * (1.5 - u)
    } else {
        0.0
    }
}

/// Weight `w(d)` of a step at a time distance `d_s` (s) in the jerk budget, in units of
/// `Δa / T`, at period `period_s`.
pub fn weight(d_s: f64, period_s: f64) -> f64 {
    bspline2((d_s.abs() / period_s - 1.5).max(0.0))
}

/// A curvature step at a node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// The node index.
    pub node: usize,
    /// Per axis, the jump of the curvature component, 1/mm (0 where negligible).
    pub dk: [f64; AXES],
}

/// The significant curvature steps among `nodes` under SOFT on both sides, judged at the
/// nodes' speed caps `b_est` (mm²/s²).
pub fn steps(nodes: &[Node], limits: &[SegmentLimits], b_est: &[f64], period_s: f64) -> Vec<Step> {
    let mut out = Vec::new();
    for (i, n) in nodes.iter().enumerate() {
        if n.left == n.right {
            continue;
        }
        let (l, r) = (&limits[n.left.seg], &limits[n.right.seg]);
        if !(l.soft && r.soft) {
            continue;
        }
        let mut dk = [0.0; AXES];
        let mut any = false;
        for (a, d) in dk.iter_mut().enumerate() {
            let jump = n.curvature_jump(a);
            let jerk = l.jerk_mm_s3[a].min(r.jerk_mm_s3[a]);
            if jump > TINY && significant_step(jump, b_est[i], jerk, period_s) {
                *d = jump;
                any = true;
            }
        }
        if any {
            out.push(Step { node: i, dk });
        }
    }
    out
}

/// One reserve term: in the jerk budget of axis `axis` at node `node`, `coef · b[on]`
/// (mm/s³ with `b` in mm²/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Term {
    /// Node whose jerk budget is reduced.
    pub node: usize,
    /// Axis.
    pub axis: usize,
    /// Node of the step (whose `b` the reserve grows with).
    pub on: usize,
    /// Coefficient, 1/(mm·s): `w · |ΔK| / T`.
    pub coef: f64,
}

/// The reserve terms of `steps` with node times `t_s` (s) of the current profile, sorted by
/// node.
pub fn terms(steps: &[Step], t_s: &[f64], period_s: f64) -> Vec<Term> {
    let reach = ZONE_PERIODS * period_s;
    let mut out = Vec::new();
    for st in steps {
        let t0 = t_s[st.node];
        let mut lo = st.node;
        while lo > 0 && t0 - t_s[lo - 1] < reach {
            lo -= 1;
        }
        let mut hi = st.node;
        while hi + 1 < t_s.len() && t_s[hi + 1] - t0 < reach {
            hi += 1;
        }
        for (node, &t) in t_s.iter().enumerate().take(hi + 1).skip(lo) {
            let w = weight(t - t0, period_s);
            if w <= 0.0 {
                continue;
            }
            for (axis, &dk) in st.dk.iter().enumerate() {
                if dk > 0.0 {
                    out.push(Term {
                        node,
                        axis,
                        on: st.node,
                        coef: w * dk / period_s,
                    });
                }
            }
        }
    }
    out.sort_by_key(|t| (t.node, t.axis));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weight_is_the_peak_near_the_step_and_vanishes_after_three_periods() {
        let t = 1e-3;
        assert_eq!(weight(0.0, t), STEP_WEIGHT);
        assert_eq!(weight(1.5 * t, t), STEP_WEIGHT);
        assert!((weight(2.0 * t, t) - 0.5).abs() < 1e-12);
        assert!(weight(2.9 * t, t) > 0.0);
        assert_eq!(weight(3.0 * t, t), 0.0);
        // Continuous where the two pieces of the B-spline meet.
        assert!((bspline2(0.5) - bspline2(0.5 + 1e-12)).abs() < 1e-9);
    }
}
