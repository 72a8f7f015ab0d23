//! A first, conservative planner: it stops at every junction that is not smooth and runs each
//! smooth stretch between stops as one time-optimal rest-to-rest S-curve under constant
//! path limits that keep every axis within its limits everywhere on the stretch.
//!
//! It is correct by construction but slow on dense CAM code (it stops at every corner): the
//! lookahead planner of issue 4 replaces it. Per-axis budgets along a curve with unit tangent
//! `T`, curvature vector `K = d²C/ds²` and `K' = d³C/ds³` (axis accelerations
//! `a_i = T_i s̈ + K_i ṡ²`, jerks `j_i = T_i s⃛ + 3 K_i ṡ s̈ + K'_i ṡ³`):
//! - speed: `ṡ ≤ F`, `|T_i| ṡ ≤ V_i`, `|K_i| ṡ² ≤ A_i/2`, `|K'_i| ṡ³ ≤ J_i/3`, the chord error
//!   at the interpolation period, and `ṡ² |ΔK_i| ≤ J_i T/3` at curvature steps inside a curve;
//! - acceleration: `|T_i| s̈ ≤ A_i/2` and `3 |K_i| ṡ s̈ ≤ J_i/3`;
//! - jerk: `|T_i| s⃛ ≤ J_i/3`.
//!
//! Summed, each axis stays within `V_i`, `A_i` and `J_i`. A straight stretch (no curvature)
//! gives the full `A_i` and `J_i` to the path, so a line runs the time-optimal S-curve.

use crate::limits::Limits;
use crate::path::{Junction, Path};
use crate::scurve::{Kinematics, Profile, rest_to_rest};
use alloc::vec::Vec;
use contour_gcode::command::{Feed, PathControl};
use contour_geom::Point;

/// Largest distance between the samples that the stretch limits are taken from, mm.
pub const SAMPLE_MM: f64 = 0.25;
/// Fewest samples per segment.
pub const MIN_SAMPLES: usize = 8;

/// A stretch of smooth path run as one S-curve.
#[derive(Debug, Clone)]
pub struct Stretch {
    /// First segment (index into the path).
    pub first: usize,
    /// One past the last segment.
    pub end: usize,
    /// Start time of the stretch, s.
    pub t0: f64,
    /// The profile along the stretch's arc length.
    pub profile: Profile,
    /// Arc length at the start of each of its segments, relative to the stretch start, mm.
    pub starts: Vec<f64>,
}

/// The plan: stretches one after another.
#[derive(Debug, Clone, Default)]
pub struct Plan {
    /// The stretches in time order.
    pub stretches: Vec<Stretch>,
    /// Total duration, s.
    pub duration_s: f64,
}

/// What stops planning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlanError {
    /// A curve has a corner inside it (a NURBS knot of full multiplicity); the source line.
    CornerInsideCurve(u32),
    /// An axis that the machine does not have must move; the source line.
    MissingAxis(u32),
    /// The limits of a segment leave no motion (a zero or non-finite speed, acceleration or
    /// jerk limit); the source line.
    NoMotion(u32),
}

/// Plans `path` on a machine with `limits`, interpolated at `period_s` with chord error at
/// most `chord_mm`.
pub fn plan(path: &Path, limits: &Limits, period_s: f64, chord_mm: f64) -> Result<Plan, PlanError> {
    let mut plan = Plan::default();
    let mut first = 0;
    let n = path.segments.len();
    for i in 0..n {
        let stop_here = i + 1 == n || !smooth(path, i);
        if !stop_here {
            continue;
        }
        let k = stretch_kinematics(path, first, i + 1, limits, period_s, chord_mm)?;
        let mut starts = Vec::with_capacity(i + 1 - first);
        let mut length = 0.0;
        for seg in &path.segments[first..=i] {
            starts.push(length);
            length += seg.curve.length();
        }
        let profile = rest_to_rest(length, &k);
        let t0 = plan.duration_s;
        plan.duration_s += profile.duration();
        plan.stretches.push(Stretch {
            first,
            end: i + 1,
            t0,
            profile,
            starts,
        });
        first = i + 1;
    }
    Ok(plan)
}

/// True when the path may be run through the end of segment `i` without stopping: tangent,
/// same curvature, same feed, no exact stop.
fn smooth(path: &Path, i: usize) -> bool {
    let (a, b) = (&path.segments[i], &path.segments[i + 1]);
    if path.junction(i) != Some(Junction::Tangent) || a.feed != b.feed {
        return false;
    }
    if a.modes.exact_stop_here || matches!(a.modes.path, PathControl::ExactStop) {
        return false;
    }
    let ka = a.curve.derivs_at_s(a.curve.length()).d2;
    let kb = b.curve.derivs_at_s(0.0).d2;
    // Curvatures agree to 1e-9 relative, or 1e-9 /mm absolute near zero.
    let scale = norm(&ka).max(norm(&kb)).max(1.0);
    ka.iter()
        .zip(&kb)
        .all(|(x, y)| (x - y).abs() <= 1e-9 * scale)
}

fn norm(p: &Point) -> f64 {
    libm::sqrt(p.iter().map(|x| x * x).sum())
}

/// The constant path limits of the stretch `[first, end)`.
pub(crate) fn stretch_kinematics(
    path: &Path,
    first: usize,
    end: usize,
    limits: &Limits,
    period_s: f64,
    chord_mm: f64,
) -> Result<Kinematics, PlanError> {
    let mut v = f64::INFINITY;
    let mut samples: Vec<(Point, Point, Point)> = Vec::new();
    for seg in &path.segments[first..end] {
        let len = seg.curve.length();
        let rapid = seg.feed == Feed::Rapid;
        let vel = if rapid { limits.rapid } else { limits.velocity };
        v = v.min(match seg.feed {
            Feed::Velocity(f) => f,
            Feed::Duration(t) => len / t,
            Feed::Rapid => f64::INFINITY,
        });
        let count = MIN_SAMPLES.max(libm::ceil(len / SAMPLE_MM) as usize);
        for k in 0..=count {
            let d = seg.curve.derivs_at_s(len * k as f64 / count as f64);
            for (i, &vel_i) in vel.iter().enumerate() {
                if d.d1[i].abs() > 1e-12 || d.d2[i].abs() > 1e-12 {
                    if vel_i <= 0.0 || limits.acceleration[i] <= 0.0 || limits.jerk[i] <= 0.0 {
                        return Err(PlanError::MissingAxis(seg.line));
                    }
                    v = v.min(vel_i / d.d1[i].abs());
                }
            }
            samples.push((d.d1, d.d2, d.d3));
        }
        // Curvature steps and corners at knots inside the curve.
        for piece in 1..seg.curve.piece_count() {
            let (s, _) = seg.curve.piece_s_range(piece);
            let h = 1e-9 * len.max(1.0);
            let (l, r) = (seg.curve.derivs_at_s(s - h), seg.curve.derivs_at_s(s + h));
            let turn: f64 = l.d1.iter().zip(&r.d1).map(|(x, y)| x * y).sum();
            if turn < 1.0 - 1e-9 {
                return Err(PlanError::CornerInsideCurve(seg.line));
            }
            for i in 0..6 {
                let dk = (l.d2[i] - r.d2[i]).abs();
                if dk > 1e-9 {
                    v = v.min(libm::sqrt(limits.jerk[i] * period_s / (3.0 * dk)));
                }
            }
        }
    }
    // Straight stretches (no curvature anywhere) need no share of the budgets for the
    // curvature terms: the path gets the full per-axis acceleration and jerk.
    let straight = samples
        .iter()
        .all(|(_, k, dk)| k.iter().chain(dk.iter()).all(|x| x.abs() <= 1e-12));
    let (share_a, share_j) = if straight { (1.0, 1.0) } else { (2.0, 3.0) };
    let (mut a, mut j) = (f64::INFINITY, f64::INFINITY);
    for (t, k, dk) in &samples {
        let kappa = norm(k);
        // Where the radius is below the chord tolerance every chord is within it.
        if kappa > 0.0 && chord_mm > 0.0 && 1.0 / kappa > chord_mm {
            let rho = 1.0 / kappa;
            let half_chord = libm::sqrt((2.0 * rho * chord_mm - chord_mm * chord_mm).max(0.0));
            v = v.min(2.0 * half_chord / period_s);
        }
        for i in 0..6 {
            let (ai, ji) = (limits.acceleration[i], limits.jerk[i]);
            if k[i].abs() > 0.0 {
                v = v.min(libm::sqrt(ai / (2.0 * k[i].abs())));
            }
            if dk[i].abs() > 0.0 {
                v = v.min(libm::cbrt(ji / (3.0 * dk[i].abs())));
            }
            if t[i].abs() > 1e-12 {
                a = a.min(ai / (share_a * t[i].abs()));
                j = j.min(ji / (share_j * t[i].abs()));
            }
        }
    }
    for (_, k, _) in &samples {
        for (ki, ji) in k.iter().zip(&limits.jerk) {
            if ki.abs() > 0.0 && v.is_finite() {
                a = a.min(ji / (9.0 * ki.abs() * v));
            }
        }
    }
    let k = Kinematics {
        v_max: v,
        a_max: a,
        j_max: j,
    };
    let usable = |x: f64| x.is_finite() && x > 0.0;
    if !(usable(k.v_max) && usable(k.a_max) && usable(k.j_max)) {
        return Err(PlanError::NoMotion(path.segments[first].line));
    }
    Ok(k)
}

impl Plan {
    /// The commanded position at time `t` (clamped to the plan), its path speed and the index
    /// of the segment being run. `cursor` (start at 0) speeds up monotone queries.
    pub fn sample(&self, path: &Path, t: f64, cursor: &mut usize) -> (Point, f64, usize) {
        let Some(last) = self.stretches.len().checked_sub(1) else {
            return ([0.0; 6], 0.0, 0);
        };
        let mut i = (*cursor).min(last);
        while i > 0 && t < self.stretches[i].t0 {
            i -= 1;
        }
        while i < last && t >= self.stretches[i + 1].t0 {
            i += 1;
        }
        *cursor = i;
        let st = &self.stretches[i];
        if i == last && t >= self.duration_s {
            // The last setpoint is the programmed end point, bit for bit.
            return (path.segments[st.end - 1].end, 0.0, st.end - 1);
        }
        let state = st.profile.state_at(t - st.t0);
        let k = st
            .starts
            .partition_point(|&s0| s0 <= state.s)
            .saturating_sub(1);
        let seg = &path.segments[st.first + k];
        let s = (state.s - st.starts[k]).clamp(0.0, seg.curve.length());
        (seg.curve.point_at_s(s), state.v, st.first + k)
    }
}
