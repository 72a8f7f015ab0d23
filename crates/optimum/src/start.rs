//! The feasible profile the iteration starts from: the smallest of the speed caps at every
//! node (upper bound, centripetal `A_i / |K_i|`, curvature-rate `(J_i / |K'_i|)^(2/3)`,
//! curvature-step caps `J_i T / (0.75 |ΔK_i|)`, all in `b = v²`), eroded and averaged over a
//! few neighbours so that it has no kinks, then under the time-optimal rest-to-rest S-curve
//! over the section's length with its smallest tangential acceleration and jerk limits
//! ([`contour_plan::scurve::rest_to_rest`]; the optimum itself on a line), and scaled into
//! the constraints ([`crate::feasible::max_scale`]).

use contour_geom::AXES;

use contour_plan::scurve::{Kinematics, Profile, rest_to_rest};

use crate::estimate::tangential_limits;
use crate::feasible::max_scale;
use crate::limits::SegmentLimits;
use crate::node::{Node, TINY};
use crate::reserve::{STEP_WEIGHT, Step, terms};
use crate::rows::Rows;
use crate::timing::node_times;

/// Nodes on each side over which the caps are eroded (their minimum taken).
const ERODE: usize = 6;
/// Nodes on each side of the two moving averages after the erosion.
const AVERAGE: usize = 3;
/// Margin kept inside the constraints.
const MARGIN: f64 = 1e-6;

/// The smallest cap at every node, `b` in mm²/s².
fn caps(nodes: &[Node], limits: &[SegmentLimits], steps: &[Step], period_s: f64) -> Vec<f64> {
    // The nodes' own caps: the rest caps of `rows.upper` would spread into the neighbours
    // of the ends under the erosion (the S-curve keeps the start from rest).
    let mut c: Vec<f64> = nodes.iter().map(|p| p.b_cap).collect();
    for (i, n) in nodes.iter().enumerate() {
        for side in n.sides() {
            let lim = &limits[side.seg];
            for a in 0..AXES {
                let (k, k3) = (side.d2[a].abs(), side.d3[a].abs());
                if k > TINY {
                    c[i] = c[i].min(lim.acceleration_mm_s2[a] / k);
                }
                if lim.soft && k3 > TINY {
                    c[i] = c[i].min((lim.jerk_mm_s3[a] / k3).powf(2.0 / 3.0));
                }
            }
        }
    }
    for st in steps {
        let n = &nodes[st.node];
        for (a, &dk) in st.dk.iter().enumerate() {
            if dk > 0.0 {
                let j = limits[n.left.seg].jerk_mm_s3[a].min(limits[n.right.seg].jerk_mm_s3[a]);
                c[st.node] = c[st.node].min(j * period_s / (STEP_WEIGHT * dk));
            }
        }
    }
    c
}

/// The minimum over `r` neighbours of every interior value (ends excluded).
fn erode(x: &[f64], r: usize) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(r).max(1), (i + r).min(n - 2));
            if lo > hi {
                x[i]
            } else {
                x[lo..=hi].iter().copied().fold(f64::INFINITY, f64::min)
            }
        })
        .collect()
}

/// The mean over `r` neighbours of every interior value (ends excluded).
fn average(x: &[f64], r: usize) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(r).max(1), (i + r).min(n - 2));
            if lo > hi {
                x[i]
            } else {
                x[lo..=hi].iter().sum::<f64>() / (hi - lo + 1) as f64
            }
        })
        .collect()
}

/// Under BRISK the S-curve's jerk is this many times its acceleration per second.
const BRISK_JERK_PER_S: f64 = 1e6;

/// The rest-to-rest S-curve over the section with the smallest tangential limits of its
/// nodes and the highest speed cap.
fn scurve(nodes: &[Node], rows: &Rows, limits: &[SegmentLimits]) -> Profile {
    let (mut a, mut j) = (f64::INFINITY, f64::INFINITY);
    for n in nodes {
        for side in n.sides() {
            let t = tangential_limits(side, &limits[side.seg]);
            a = a.min(t.acceleration_mm_s2);
            j = j.min(t.jerk_mm_s3);
        }
    }
    if !j.is_finite() {
        j = a * BRISK_JERK_PER_S;
    }
    let v = rows.upper.iter().copied().fold(0.0, f64::max).sqrt();
    rest_to_rest(
        nodes[nodes.len() - 1].s_mm,
        &Kinematics {
            v_max: v,
            a_max: a,
            j_max: j,
        },
    )
}

/// Speed (mm/s) of `profile` where it has covered `s_mm`.
fn speed_at(profile: &Profile, s_mm: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, profile.duration());
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if profile.state_at(mid).s < s_mm {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    profile.state_at(0.5 * (lo + hi)).v.max(0.0)
}

/// A feasible start on `nodes` for `rows`, with the curvature-step reserves of `steps`.
pub fn start(
    nodes: &[Node],
    rows: &Rows,
    limits: &[SegmentLimits],
    steps: &[Step],
    period_s: f64,
) -> Vec<f64> {
    let n = nodes.len();
    let smooth = average(
        &average(
            &erode(&caps(nodes, limits, steps, period_s), ERODE),
            AVERAGE,
        ),
        AVERAGE,
    );
    let profile = scurve(nodes, rows, limits);
    let mut b: Vec<f64> = (0..n)
        .map(|i| {
            let v = speed_at(&profile, nodes[i].s_mm);
            smooth[i].min(v * v).min(rows.upper[i])
        })
        .collect();
    b[0] = 0.0;
    b[n - 1] = 0.0;
    let s: Vec<f64> = nodes.iter().map(|p| p.s_mm).collect();
    // The reserves depend on the node times, which the scale changes: twice is enough.
    for _ in 0..2 {
        let t = node_times(&s, &b, &rows.rest).unwrap_or_else(|| vec![0.0; n]);
        let lambda = max_scale(rows, &terms(steps, &t, period_s), &b) * (1.0 - MARGIN);
        for x in &mut b {
            *x *= lambda;
        }
    }
    b
}
