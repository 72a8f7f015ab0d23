//! The feasible profile the iteration starts from: the smallest of the speed caps at every
//! node (feed, axis velocities, centripetal `A_i / |K_i|`, curvature-rate
//! `(J_i / |K'_i|)^(2/3)`, all in `b = v²`), eroded and averaged over a few neighbours so
//! that it has no kinks; under the time-optimal rest-to-rest S-curve over the section's
//! length with its smallest tangential acceleration and jerk limits
//! ([`contour_plan::scurve::rest_to_rest`]; the optimum itself on a line); under the
//! valleys of the curvature steps (the speed reachable from the step's cap
//! `J_i T / (0.75 |ΔK_i|)` within the distance from it, [`reachable_speed`]); scaled into
//! the constraints ([`crate::feasible::max_scale`]). A few iterations then suffice where
//! the profile is smooth; a dip that the start makes too steep costs one iteration per
//! factor 3 of `b` it lies too low.

use contour_geom::AXES;

use contour_plan::scurve::{Kinematics, Profile, reachable_speed, rest_to_rest};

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
fn caps(nodes: &[Node], limits: &[SegmentLimits]) -> Vec<f64> {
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
    c
}

/// The speed cap (mm/s) of the curvature step `st`.
fn step_cap(nodes: &[Node], limits: &[SegmentLimits], st: &Step, period_s: f64) -> f64 {
    let n = &nodes[st.node];
    let mut b = n.b_cap;
    for (a, &dk) in st.dk.iter().enumerate() {
        if dk > 0.0 {
            let j = limits[n.left.seg].jerk_mm_s3[a].min(limits[n.right.seg].jerk_mm_s3[a]);
            b = b.min(j * period_s / (STEP_WEIGHT * dk));
        }
    }
    b.sqrt()
}

/// The minimum over `r` neighbours of every interior value (ends excluded).
fn erode(x: &[f64], r: usize) -> Vec<f64> {
    over_neighbours(x, r, |w| w.iter().copied().fold(f64::INFINITY, f64::min))
}

/// The mean over `r` neighbours of every interior value (ends excluded).
fn average(x: &[f64], r: usize) -> Vec<f64> {
    over_neighbours(x, r, |w| w.iter().sum::<f64>() / w.len() as f64)
}

/// `reduce` of the interior values within `r` of every value (the ends themselves excluded;
/// a value with no interior neighbour is kept).
fn over_neighbours(x: &[f64], r: usize, reduce: impl Fn(&[f64]) -> f64) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(r).max(1), (i + r).min(n - 2));
            if lo > hi { x[i] } else { reduce(&x[lo..=hi]) }
        })
        .collect()
}

/// Under BRISK the S-curve's jerk is this many times its acceleration per second.
const BRISK_JERK_PER_S: f64 = 1e6;

/// The smallest tangential limits of the section's nodes and its highest speed cap.
fn kinematics(nodes: &[Node], rows: &Rows, limits: &[SegmentLimits]) -> Kinematics {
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
    Kinematics {
        v_max: rows.upper.iter().copied().fold(0.0, f64::max).sqrt(),
        a_max: a,
        j_max: j,
    }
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
        &average(&erode(&caps(nodes, limits), ERODE), AVERAGE),
        AVERAGE,
    );
    let kin = kinematics(nodes, rows, limits);
    let profile = rest_to_rest(nodes[n - 1].s_mm, &kin);
    let valleys: Vec<(f64, f64)> = steps
        .iter()
        .map(|st| (nodes[st.node].s_mm, step_cap(nodes, limits, st, period_s)))
        .collect();
    let mut b: Vec<f64> = (0..n)
        .map(|i| {
            let s = nodes[i].s_mm;
            let mut v = speed_at(&profile, s);
            for &(at, cap) in &valleys {
                v = v.min(reachable_speed(cap.min(kin.v_max), (s - at).abs(), &kin));
            }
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
