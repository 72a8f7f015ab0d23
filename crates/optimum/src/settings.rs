//! How finely and how far the optimum is computed.

use crate::OptimumError;

/// Grid and convergence settings of [`crate::optimum`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Fewest grid cells per rest-to-rest section. More are used where the section's
    /// segments, knots and turning need them (see [`crate::grid`]).
    pub cells_per_section: usize,
    /// The iteration stops when one step shortens a section's time by less than this
    /// fraction of it.
    pub tolerance: f64,
    /// Most convex subproblems solved per section.
    pub max_iterations: usize,
}

/// Fewest cells per section [`Settings::validate`] accepts.
pub const MIN_CELLS: usize = 16;

impl Default for Settings {
    /// 2000 cells, a relative tolerance of 1e-5, at most 60 iterations.
    fn default() -> Settings {
        Settings {
            cells_per_section: 2000,
            tolerance: 1e-5,
            max_iterations: 60,
        }
    }
}

impl Settings {
    /// `Ok` when the settings can give an answer: at least [`MIN_CELLS`] cells, a positive
    /// finite tolerance and at least one iteration.
    pub fn validate(&self) -> Result<(), OptimumError> {
        if self.cells_per_section < MIN_CELLS {
            return Err(OptimumError::BadSettings("fewer than 16 cells per section"));
        }
        if !(self.tolerance > 0.0 && self.tolerance.is_finite()) {
            return Err(OptimumError::BadSettings("the tolerance must be positive"));
        }
        if self.max_iterations == 0 {
            return Err(OptimumError::BadSettings("no iterations allowed"));
        }
        Ok(())
    }
}
