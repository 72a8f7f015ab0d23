//! Why an optimum cannot be computed.

use core::fmt;

/// Why [`crate::optimum`] failed.
#[derive(Debug, Clone, PartialEq)]
pub enum OptimumError {
    /// A segment moves an axis that has a zero (missing) velocity, acceleration or jerk limit.
    MissingAxis {
        /// Source line of the segment.
        line: u32,
        /// The axis, 0..6 = X Y Z A B C.
        axis: usize,
    },
    /// A segment's feed or limits leave no motion (a feed that is not positive, limits that
    /// are not finite).
    NoMotion {
        /// Source line of the segment.
        line: u32,
    },
    /// The machine's interpolation period is not positive and finite (the sampled check and
    /// the curvature-step convention need it).
    BadPeriod,
    /// The settings cannot give an answer (too few cells, a tolerance that is not positive).
    BadSettings(&'static str),
    /// The cone solver gave up on a section.
    Solver {
        /// Source line of the section's first segment.
        line: u32,
        /// What the solver reported.
        status: String,
    },
}

impl fmt::Display for OptimumError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OptimumError::MissingAxis { line, axis } => write!(
                f,
                "line {line}: axis {} moves but has no limits",
                ["X", "Y", "Z", "A", "B", "C"].get(*axis).unwrap_or(&"?")
            ),
            OptimumError::NoMotion { line } => {
                write!(f, "line {line}: the feed or the limits leave no motion")
            }
            OptimumError::BadPeriod => write!(f, "the interpolation period is not positive"),
            OptimumError::BadSettings(why) => write!(f, "bad settings: {why}"),
            OptimumError::Solver { line, status } => {
                write!(f, "line {line}: the cone solver failed ({status})")
            }
        }
    }
}

impl std::error::Error for OptimumError {}
