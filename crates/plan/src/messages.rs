//! The messages of the planner's errors: `Display` and `Error` for [`PathError`],
//! [`PlanError`], [`LimitError`] and the verifier's [`Violation`] (the line number is part of
//! the message where the error carries one).

use crate::ceiling::LimitError;
use crate::lookahead::PlanError;
use crate::path::PathError;
use crate::verify::{Check, Violation};
use core::fmt;

/// Axis names by index.
const AXIS_NAMES: [&str; 6] = ["X", "Y", "Z", "A", "B", "C"];

impl fmt::Display for LimitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            LimitError::MissingAxis => "an axis the machine does not have would move",
            LimitError::NoMotion => {
                "the machine's limits leave no motion (a zero or non-finite speed, acceleration or jerk)"
            }
            LimitError::CornerInsideCurve => "the curve has a corner inside it (a full knot)",
        })
    }
}

impl core::error::Error for LimitError {}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: cannot plan: {}", self.line, self.error)
    }
}

impl core::error::Error for PlanError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        Some(&self.error)
    }
}

impl fmt::Display for PathError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "line {}: cannot build the path: {}",
            self.line, self.error
        )
    }
}

impl core::error::Error for PathError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        Some(&self.error)
    }
}

impl fmt::Display for Check {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Check::Velocity => "velocity",
            Check::Acceleration => "acceleration",
            Check::Jerk => "jerk",
            Check::Deviation => "deviation from the path",
            Check::EndPoint => "distance of the end from the path's end",
        })
    }
}

impl fmt::Display for Violation {
    /// `X velocity 1.2 times the limit, allowed 1.000001, at sample 31` for the kinematic
    /// checks, `deviation from the path 0.02 mm, allowed 0.01 mm, at sample 9` otherwise.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.axis {
            Some(axis) => write!(
                f,
                "{} {} {} times the limit, allowed {}, at sample {}",
                AXIS_NAMES.get(axis).copied().unwrap_or("?"),
                self.check,
                self.value,
                self.allowed,
                self.sample
            ),
            None => write!(
                f,
                "{} {} mm, allowed {} mm, at sample {}",
                self.check, self.value, self.allowed, self.sample
            ),
        }
    }
}

impl core::error::Error for Violation {}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::string::ToString;
    use contour_geom::GeomError;

    #[test]
    fn messages_name_the_line_and_the_reason() {
        let e = PlanError {
            line: 12,
            error: LimitError::MissingAxis,
        };
        assert_eq!(
            e.to_string(),
            "line 12: cannot plan: an axis the machine does not have would move"
        );
        let e = PathError {
            line: 3,
            error: GeomError::Radius,
        };
        assert!(
            e.to_string()
                .starts_with("line 3: cannot build the path: arc radius")
        );
        let v = Violation {
            check: Check::Jerk,
            axis: Some(1),
            value: 1.5,
            allowed: 1.01,
            sample: 7,
        };
        assert_eq!(
            v.to_string(),
            "Y jerk 1.5 times the limit, allowed 1.01, at sample 7"
        );
    }
}
