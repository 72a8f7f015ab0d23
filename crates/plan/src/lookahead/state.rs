//! The named states the planner's modules pass each other: the motion's kinematic state and
//! where a step takes it, tangential budgets, and the brakings the planner follows.

use crate::brake::Brake;

/// Path position (mm), speed (mm/s) and acceleration (mm/s²) of the motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct State {
    /// Path position, mm.
    pub(super) s: f64,
    /// Speed, mm/s.
    pub(super) v: f64,
    /// Acceleration, mm/s².
    pub(super) a: f64,
}

/// Where a step of constant jerk ends, and the highest speed during it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct StepEnd {
    /// Path position, mm.
    pub(super) s: f64,
    /// Speed, mm/s.
    pub(super) v: f64,
    /// Acceleration, mm/s².
    pub(super) a: f64,
    /// Highest speed during the step, mm/s.
    pub(super) v_hi: f64,
}

impl State {
    /// The state after a step of jerk `j` (mm/s³) for `h` seconds.
    pub(super) fn after(self, j: f64, h: f64) -> StepEnd {
        let State {
            s: s0,
            v: v0,
            a: a0,
        } = self;
        let s = s0 + h * (v0 + h * (a0 / 2.0 + h * j / 6.0));
        let v = v0 + h * (a0 + h * j / 2.0);
        let a = a0 + h * j;
        let mut v_hi = v0.max(v);
        if a0 * a < 0.0 && j != 0.0 {
            let tau = -a0 / j;
            v_hi = v_hi.max(v0 + tau * (a0 + tau * j / 2.0));
        }
        StepEnd { s, v, a, v_hi }
    }
}

/// Tangential budgets of a braking or a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Budget {
    /// Acceleration, mm/s².
    pub(super) accel: f64,
    /// Jerk, mm/s³.
    pub(super) jerk: f64,
}

impl Budget {
    /// No budget: nothing limits.
    pub(super) const UNLIMITED: Budget = Budget {
        accel: f64::INFINITY,
        jerk: f64::INFINITY,
    };

    /// Both budgets finite.
    pub(super) fn is_finite(self) -> bool {
        self.accel.is_finite() && self.jerk.is_finite()
    }
}

impl From<(f64, f64)> for Budget {
    /// From `(acceleration, jerk)`, as the window reports them.
    fn from((accel, jerk): (f64, f64)) -> Budget {
        Budget { accel, jerk }
    }
}

/// A braking the planner follows to its end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Landing {
    /// The phases left.
    pub(super) brake: Brake,
    /// Where it ends, mm.
    pub(super) at: f64,
    /// The speed there, mm/s.
    pub(super) speed: f64,
    /// It ends at rest on a stop (counted in the statistics).
    pub(super) stop: bool,
}

/// A path position and the speed the motion has there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Arrival {
    /// Path position, mm.
    pub(super) at: f64,
    /// Speed, mm/s.
    pub(super) speed: f64,
}

/// The feed hold's braking.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct HoldBrake {
    /// The phases left.
    pub(super) brake: Brake,
    /// Where it lands exactly, if it does (on a ceiling it would cross too fast).
    pub(super) lands: Option<Arrival>,
}

impl HoldBrake {
    /// The braking left, from path position `s` (mm) at speed `v` (mm/s) and acceleration
    /// `a` (mm/s²), as a landing: on its arrival, else at rest where it ends.
    pub(super) fn as_landing(&self, s: f64, v: f64, a: f64) -> Landing {
        let (at, speed) = match self.lands {
            Some(arrival) => (arrival.at, arrival.speed),
            None => (s + self.brake.distance(v, a), 0.0),
        };
        Landing {
            brake: self.brake,
            at,
            speed,
            stop: self.lands.is_some() && speed == 0.0,
        }
    }
}

/// A dwell waiting at a path position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Dwell {
    /// Path position, mm.
    pub(super) at: f64,
    /// Duration, s (0 for a wait).
    pub(super) seconds: f64,
    /// An M66 wait, resolved when the motion reaches it.
    pub(super) wait: Option<crate::io::Wait>,
}
