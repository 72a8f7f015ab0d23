//! Per-axis machine limits as the planner uses them (no file format here: the machine crate
//! converts its TOML into this).

/// Limits of the six axes X Y Z A B C. Units: mm/s, mm/s², mm/s³ (degrees for A B C). An axis
/// the machine does not have gets zero limits and must not move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Largest feed velocity per axis.
    pub velocity: [f64; 6],
    /// Largest rapid (G0) velocity per axis.
    pub rapid: [f64; 6],
    /// Largest acceleration per axis.
    pub acceleration: [f64; 6],
    /// Largest jerk per axis.
    pub jerk: [f64; 6],
}

impl Limits {
    /// True when axis `i` exists (has a positive velocity limit).
    pub fn has_axis(&self, i: usize) -> bool {
        self.velocity.get(i).is_some_and(|&v| v > 0.0)
    }
}
