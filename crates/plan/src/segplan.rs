//! A segment planner: per-segment path limits (as in [`crate::stopgo`]), junction speeds by a
//! backward and a forward pass, and per segment a jerk-limited speed change, cruise and speed
//! change. It passes smooth junctions at speed (acceleration is zero there, which the
//! lookahead planner will improve on) and stops only where the path has a corner.
//!
//! At a tangent junction where the curvature jumps by `ΔK_i` on axis `i`, the junction speed
//! keeps the acceleration step `ΔK_i v²` within the jerk limit for one period:
//! `v² ≤ J_i T / (3 |ΔK_i|)`.

use crate::limits::Limits;
use crate::path::{Junction, Path};
use crate::scurve::{
    Phase, Profile, reachable_speed, rest_to_rest, speed_change, speed_change_distance,
};
use crate::stopgo::{Plan, PlanError, Stretch, stretch_kinematics};
use alloc::vec;
use alloc::vec::Vec;
use contour_gcode::command::PathControl;

/// Plans `path`: one stretch per segment, with speeds carried across smooth junctions.
pub fn plan(path: &Path, limits: &Limits, period_s: f64, chord_mm: f64) -> Result<Plan, PlanError> {
    let n = path.segments.len();
    let mut ks = Vec::with_capacity(n);
    for i in 0..n {
        ks.push(stretch_kinematics(
            path,
            i,
            i + 1,
            limits,
            period_s,
            chord_mm,
        )?);
    }
    // Junction speeds: v[i] at the start of segment i, v[n] at the end.
    let mut v = vec![0.0; n + 1];
    for i in 0..n.saturating_sub(1) {
        v[i + 1] = junction_cap(path, i, limits, period_s)
            .min(ks[i].v_max)
            .min(ks[i + 1].v_max);
    }
    let length = |i: usize| path.segments[i].curve.length();
    for i in (0..n).rev() {
        v[i] = v[i].min(reachable_speed(v[i + 1], length(i), &ks[i]));
    }
    for i in 0..n {
        v[i + 1] = v[i + 1].min(reachable_speed(v[i], length(i), &ks[i]));
    }
    let mut plan = Plan::default();
    for i in 0..n {
        let profile = segment_profile(v[i], v[i + 1], length(i), &ks[i]);
        let t0 = plan.duration_s;
        plan.duration_s += profile.duration();
        plan.stretches.push(Stretch {
            first: i,
            end: i + 1,
            t0,
            profile,
            starts: vec![0.0],
        });
    }
    Ok(plan)
}

/// Highest speed at the junction after segment `i` (0 where the motion must stop).
fn junction_cap(path: &Path, i: usize, limits: &Limits, period_s: f64) -> f64 {
    let (a, b) = (&path.segments[i], &path.segments[i + 1]);
    if path.junction(i) != Some(Junction::Tangent) || a.modes.exact_stop_here {
        return 0.0;
    }
    if matches!(a.modes.path, PathControl::ExactStop) {
        return 0.0;
    }
    let ka = a.curve.derivs_at_s(a.curve.length()).d2;
    let kb = b.curve.derivs_at_s(0.0).d2;
    let mut cap = f64::INFINITY;
    for j in 0..6 {
        let dk = (ka[j] - kb[j]).abs();
        if dk > 1e-9 {
            cap = cap.min(libm::sqrt(limits.jerk[j] * period_s / (3.0 * dk)));
        }
    }
    cap
}

/// From `v0` to `v1` over `length` mm: speed change up to the highest feasible peak, cruise,
/// speed change down.
fn segment_profile(v0: f64, v1: f64, length: f64, k: &crate::scurve::Kinematics) -> Profile {
    if v0 == 0.0 && v1 == 0.0 {
        return rest_to_rest(length, k);
    }
    let need = |vp: f64| speed_change_distance(v0, vp, k) + speed_change_distance(vp, v1, k);
    let lo0 = v0.max(v1);
    let peak = if need(k.v_max) <= length {
        k.v_max
    } else {
        let (mut lo, mut hi) = (lo0, k.v_max);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if need(mid) <= length {
                lo = mid
            } else {
                hi = mid
            }
        }
        lo
    };
    let cruise = (length - need(peak)).max(0.0);
    let mut phases: Vec<Phase> = Vec::with_capacity(7);
    phases.extend_from_slice(speed_change(v0, peak, k).phases());
    if peak > 0.0 && cruise > 0.0 {
        phases.push(Phase {
            duration: cruise / peak,
            jerk: 0.0,
        });
    }
    phases.extend_from_slice(speed_change(peak, v1, k).phases());
    Profile::new(v0, &phases)
}
