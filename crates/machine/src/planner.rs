//! The planner's view of a machine (feature `plan`): the one conversion from [`Machine`] to
//! `contour_plan`'s limits, used by the CLI, the embedding kernel and the tests.

use crate::machine::{DynamicsMode, Machine};
use contour_plan::Limits;
use contour_plan::ceiling::{DynamicsTable, MachineLimits};

impl Machine {
    /// The axis limits in X Y Z A B C order, mm/s, mm/s², mm/s³ (degrees for A, B, C); zero
    /// for a rotary axis the machine lacks (the planner refuses to move it).
    pub fn axis_limits(&self) -> Limits {
        let mut l = Limits {
            velocity: [0.0; 6],
            rapid: [0.0; 6],
            acceleration: [0.0; 6],
            jerk: [0.0; 6],
        };
        let a = &self.axes;
        let axes = [Some(a.x), Some(a.y), Some(a.z), a.a, a.b, a.c];
        for (i, axis) in axes.iter().enumerate() {
            if let Some(axis) = axis {
                l.velocity[i] = axis.max_velocity_mm_s;
                l.rapid[i] = axis.max_rapid_mm_s;
                l.acceleration[i] = axis.max_acceleration_mm_s2;
                l.jerk[i] = axis.max_jerk_mm_s3;
            }
        }
        l
    }

    /// The planner's view of the machine: [`Machine::axis_limits`], the DYN factors in
    /// [`DynamicsMode::ALL`] order, the period (`period_us · 1e-6` s) and the chord
    /// tolerance, mm.
    pub fn planner_limits(&self) -> MachineLimits {
        let mut dynamics = DynamicsTable::default();
        for (slot, mode) in dynamics.factors.iter_mut().zip(DynamicsMode::ALL) {
            let f = self.dynamics.factors(mode);
            *slot = (f.acceleration, f.jerk);
        }
        MachineLimits {
            limits: self.axis_limits(),
            dynamics,
            period_s: f64::from(self.interpolator.period_us) * 1e-6,
            chord_mm: self.tolerance.chord_mm,
        }
    }

    /// The simulated inputs of `[io]` as the planner resolves M66 waits against them.
    pub fn sim_inputs(&self) -> contour_plan::io::Inputs {
        contour_plan::io::Inputs {
            list: self
                .inputs
                .iter()
                .map(|s| contour_plan::io::SimInput {
                    input: s.input,
                    value: s.value,
                    changes: s.change.into_iter().collect(),
                })
                .collect(),
        }
    }

    /// True when the machine has a rotary axis (traces then carry six positions).
    pub fn has_rotary_axes(&self) -> bool {
        self.axes.a.is_some() || self.axes.b.is_some() || self.axes.c.is_some()
    }
}
