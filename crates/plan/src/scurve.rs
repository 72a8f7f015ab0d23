//! Jerk-limited 1-D motion profiles along a path coordinate `s` (algorithms.md §1.4).
//!
//! A [`Profile`] is a short list of [`Phase`]s of constant jerk. Integrating the jerk gives a
//! piecewise-cubic position, piecewise-quadratic speed and piecewise-linear acceleration; the
//! state at every phase start is computed once when the profile is built and
//! [`Profile::state_at`] evaluates the cubic of one phase from its start, so repeated calls are
//! deterministic and do not accumulate error.
//!
//! Builders:
//! * [`rest_to_rest`]: the time-optimal 7-phase S-curve (jerk `+J, 0, −J`, cruise,
//!   `−J, 0, +J`) from rest to rest, with the constant-acceleration and cruise phases
//!   collapsing when `a_max` or `v_max` is not reached;
//! * [`speed_change`]: the shortest change from `v0` to `v1` with zero acceleration at both
//!   ends (3 phases, 2 when `a_max` is not reached), with [`speed_change_distance`] its length
//!   and [`reachable_speed`] its inverse (the bidirectional scan's `v_reach`).
//!
//! Limits are the caller's: `v_max`, `a_max`, `j_max` must be finite and positive.

use libm::{cbrt, sqrt};

/// Most phases a [`Profile`] holds (the full S-curve).
pub const MAX_PHASES: usize = 7;

/// Kinematic limits along the path coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Speed limit, mm/s (> 0).
    pub v_max: f64,
    /// Acceleration limit, mm/s² (> 0).
    pub a_max: f64,
    /// Jerk limit, mm/s³ (> 0).
    pub j_max: f64,
}

impl Kinematics {
    /// The speed change above which `a_max` is reached: `a_max² / j_max`.
    fn dv_knee(&self) -> f64 {
        self.a_max * self.a_max / self.j_max
    }

    fn check(&self) {
        debug_assert!(
            self.v_max > 0.0 && self.a_max > 0.0 && self.j_max > 0.0,
            "kinematic limits must be positive: {self:?}"
        );
    }
}

/// One phase of constant jerk.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Phase {
    /// Duration, s (≥ 0).
    pub duration: f64,
    /// Jerk during the phase, mm/s³.
    pub jerk: f64,
}

/// The kinematic state at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// Position along the path, mm.
    pub s: f64,
    /// Speed, mm/s.
    pub v: f64,
    /// Acceleration, mm/s².
    pub a: f64,
    /// Jerk, mm/s³ (that of the phase the instant lies in; 0 outside the profile).
    pub j: f64,
}

impl State {
    /// The state `tau` seconds later under constant jerk `jerk`.
    fn advance(&self, tau: f64, jerk: f64) -> State {
        let t2 = tau * tau;
        State {
            s: self.s + self.v * tau + self.a * t2 / 2.0 + jerk * t2 * tau / 6.0,
            v: self.v + self.a * tau + jerk * t2 / 2.0,
            a: self.a + jerk * tau,
            j: jerk,
        }
    }
}

/// A piecewise-constant-jerk motion starting at `s = 0`, speed `v0`, acceleration 0.
///
/// Fixed size, no allocation. Phase start times and states are precomputed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Profile {
    phases: [Phase; MAX_PHASES],
    len: usize,
    /// `starts[i]`: start time of phase `i`; `starts[len]`: the duration.
    starts: [f64; MAX_PHASES + 1],
    /// `states[i]`: state at the start of phase `i` (its `j` is the phase's jerk);
    /// `states[len]`: the end state (`j = 0`).
    states: [State; MAX_PHASES + 1],
}

impl Profile {
    /// A profile starting at `s = 0`, speed `v0`, acceleration 0, through `phases` in order.
    ///
    /// Phases of zero duration are dropped.
    ///
    /// # Panics
    /// If more than [`MAX_PHASES`] phases have a positive duration, or a duration is negative
    /// or not finite.
    pub fn new(v0: f64, phases: &[Phase]) -> Profile {
        let mut p = Profile {
            phases: [Phase::default(); MAX_PHASES],
            len: 0,
            starts: [0.0; MAX_PHASES + 1],
            states: [State::default(); MAX_PHASES + 1],
        };
        p.states[0].v = v0;
        for ph in phases {
            assert!(
                ph.duration.is_finite() && ph.duration >= 0.0,
                "bad phase duration {}",
                ph.duration
            );
            if ph.duration == 0.0 {
                continue;
            }
            assert!(p.len < MAX_PHASES, "more than {MAX_PHASES} phases");
            let i = p.len;
            p.phases[i] = *ph;
            p.states[i].j = ph.jerk;
            p.states[i + 1] = p.states[i].advance(ph.duration, ph.jerk);
            p.states[i + 1].j = 0.0;
            p.starts[i + 1] = p.starts[i] + ph.duration;
            p.len += 1;
        }
        p
    }

    /// The phases of positive duration, in order.
    pub fn phases(&self) -> &[Phase] {
        &self.phases[..self.len]
    }

    /// Start times of the phases followed by the duration (`phases().len() + 1` values).
    pub fn phase_starts(&self) -> &[f64] {
        &self.starts[..=self.len]
    }

    /// Total duration, s.
    pub fn duration(&self) -> f64 {
        self.starts[self.len]
    }

    /// The start state (`s = 0`, `v0`, `a = 0`, jerk of the first phase).
    pub fn start_state(&self) -> State {
        self.states[0]
    }

    /// The state at the end of the last phase (`j = 0`).
    pub fn end_state(&self) -> State {
        self.states[self.len]
    }

    /// The state at time `t` (s) from the start.
    ///
    /// Inside `[0, duration]` it is the exact cubic of the phase containing `t`, evaluated
    /// from that phase's precomputed start. Outside, the start or end state is extrapolated
    /// with zero jerk (constant speed when the end acceleration is 0).
    pub fn state_at(&self, t: f64) -> State {
        if t <= 0.0 {
            let s0 = State {
                j: 0.0,
                ..self.states[0]
            };
            return s0.advance(t, 0.0);
        }
        let end = self.duration();
        if t >= end {
            return self.states[self.len].advance(t - end, 0.0);
        }
        // Last phase whose start is <= t (at most 7: linear scan).
        let mut i = 0;
        while i + 1 < self.len && self.starts[i + 1] <= t {
            i += 1;
        }
        self.states[i].advance(t - self.starts[i], self.phases[i].jerk)
    }
}

/// Jerk-phase and constant-acceleration-phase durations `(tj, ta)` of a speed change by
/// `|dv|` with zero acceleration at both ends.
fn change_times(dv: f64, k: &Kinematics) -> (f64, f64) {
    let dv = dv.abs();
    if dv <= k.dv_knee() {
        (sqrt(dv / k.j_max), 0.0)
    } else {
        let tj = k.a_max / k.j_max;
        (tj, (dv / k.a_max - tj).max(0.0))
    }
}

/// Duration of a speed change by `|dv|`: `2 sqrt(|dv|/J)` if `|dv| ≤ A²/J`, else
/// `|dv|/A + A/J`.
fn change_duration(dv: f64, k: &Kinematics) -> f64 {
    let dv = dv.abs();
    if dv <= k.dv_knee() {
        2.0 * sqrt(dv / k.j_max)
    } else {
        dv / k.a_max + k.a_max / k.j_max
    }
}

/// The three phases (jerk `±J`, 0, `∓J`) of a speed change by `dv`.
fn change_phases(dv: f64, k: &Kinematics) -> [Phase; 3] {
    let (tj, ta) = change_times(dv, k);
    let j = if dv < 0.0 { -k.j_max } else { k.j_max };
    [
        Phase {
            duration: tj,
            jerk: j,
        },
        Phase {
            duration: ta,
            jerk: 0.0,
        },
        Phase {
            duration: tj,
            jerk: -j,
        },
    ]
}

/// The shortest jerk-limited change from speed `v0` to `v1` (mm/s) with zero acceleration at
/// both ends: jerk `±J` until `a_max` (or the half-way speed), constant acceleration, jerk
/// `∓J` back to 0 (3 phases, 2 when `|v1 − v0| ≤ a_max²/j_max`, none when `v0 == v1`).
///
/// The speed moves monotonically from `v0` to `v1`; `v_max` is not consulted.
pub fn speed_change(v0: f64, v1: f64, k: &Kinematics) -> Profile {
    k.check();
    Profile::new(v0, &change_phases(v1 - v0, k))
}

/// The distance (mm) the [`speed_change`] from `v0` to `v1` covers: `(v0 + v1)/2 · T` with
/// `T = 2 sqrt(|Δv|/J)` if `|Δv| ≤ A²/J`, else `|Δv|/A + A/J`.
pub fn speed_change_distance(v0: f64, v1: f64, k: &Kinematics) -> f64 {
    k.check();
    (v0 + v1) / 2.0 * change_duration(v1 - v0, k)
}

/// The highest speed `v1 ≥ v0` (mm/s) a [`speed_change`] from `v0` reaches within
/// `distance_mm`, capped at `v_max` (algorithms.md §1.4, `v_reach`).
///
/// Closed forms, evaluated without cancellation: above the knee `Δv > A²/J` the quadratic
/// `v1² + v1 A²/J − v0² + v0 A²/J − 2AL = 0`; below it, with `x = sqrt(v1 − v0)`, the cubic
/// `x³ + 2 v0 x − L sqrt(J) = 0` (Cardano). Returns `v0` when `distance_mm ≤ 0` or
/// `v0 ≥ v_max`. Expects `v0 ≥ 0`.
pub fn reachable_speed(v0: f64, distance_mm: f64, k: &Kinematics) -> f64 {
    k.check();
    if distance_mm <= 0.0 || v0 >= k.v_max {
        return v0;
    }
    if speed_change_distance(v0, k.v_max, k) <= distance_mm {
        return k.v_max;
    }
    let l = distance_mm;
    let knee = k.dv_knee();
    let v1 = if l >= speed_change_distance(v0, v0 + knee, k) {
        // v1² + b v1 − c = 0 with c = v0² − v0 b + 2AL > 0 (since v1 > v0 + b):
        // v1 = 2c / (b + sqrt(b² + 4c)).
        let c = v0 * v0 - v0 * knee + 2.0 * k.a_max * l;
        2.0 * c / (knee + sqrt(knee * knee + 4.0 * c))
    } else {
        // x³ + p x − q = 0, p = 2 v0 ≥ 0, q = L sqrt(J) > 0: one real root
        // x = u + w, u = cbrt(q/2 + sqrt(q²/4 + p³/27)), u w = −p/3, u³ + w³ = q, so
        // x = q / (u² − u w + w²) = q / (u² + p/3 + p²/(9u²)), all terms positive.
        let p = 2.0 * v0;
        let q = l * sqrt(k.j_max);
        let u = cbrt(q / 2.0 + sqrt(q * q / 4.0 + p * p * p / 27.0));
        let u2 = u * u;
        let x = q / (u2 + p / 3.0 + p * p / (9.0 * u2));
        v0 + x * x
    };
    v1.clamp(v0, k.v_max)
}

/// The time-optimal jerk-limited profile from rest to rest over `distance_mm` (negative
/// distances run backwards): jerk `+J, 0, −J`, cruise at the peak speed, `−J, 0, +J`.
///
/// Closed form. The peak speed `v_p` solves `v_p · T_acc(v_p) = |d|` with `T_acc` as in
/// [`speed_change_distance`], capped at `v_max` (then the cruise phase takes the rest):
/// `v_p = (d sqrt(J)/2)^(2/3)` when `a_max` is not reached (`|d| < 2A³/J²`), else the root of
/// `v_p²/A + v_p A/J = |d|`. Phases that do not occur are omitted.
pub fn rest_to_rest(distance_mm: f64, k: &Kinematics) -> Profile {
    k.check();
    let d = distance_mm.abs();
    if d == 0.0 || d.is_nan() {
        return Profile::new(0.0, &[]);
    }
    let (vp, cruise) = if speed_change_distance(0.0, k.v_max, k) * 2.0 <= d {
        let acc = change_duration(k.v_max, k);
        (k.v_max, (d - k.v_max * acc) / k.v_max)
    } else {
        let knee = k.dv_knee();
        let vp = if d >= 2.0 * knee * k.a_max / k.j_max {
            // vp² + knee·vp − A d = 0.
            let c = k.a_max * d;
            2.0 * c / (knee + sqrt(knee * knee + 4.0 * c))
        } else {
            let r = cbrt(d * sqrt(k.j_max) / 2.0);
            r * r
        };
        (vp.min(k.v_max), 0.0)
    };
    let sign = if distance_mm < 0.0 { -1.0 } else { 1.0 };
    let up = change_phases(sign * vp, k);
    let down = change_phases(-sign * vp, k);
    Profile::new(
        0.0,
        &[
            up[0],
            up[1],
            up[2],
            Phase {
                duration: cruise.max(0.0),
                jerk: 0.0,
            },
            down[0],
            down[1],
            down[2],
        ],
    )
}
