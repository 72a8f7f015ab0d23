//! The limits one segment runs under: its feed, and the machine's per-axis limits with the
//! segment's dynamics mode (DYNNORM ... DYNFINISH) applied, as the planner applies them.

use contour_gcode::command::Feed;
use contour_geom::AXES;
use contour_plan::Segment;
use contour_plan::ceiling::MachineLimits;

use crate::OptimumError;

/// Feed and per-axis limits of one segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentLimits {
    /// Cap on the path speed from the programmed feed, mm/s (infinite for rapids and for an
    /// inverse-time feed that is not positive, as in [`contour_plan::program_lower_bound`]).
    pub feed_mm_s: f64,
    /// Per-axis velocity limits, mm/s: the rapid limits for G0, the feed limits otherwise.
    pub velocity_mm_s: [f64; AXES],
    /// Per-axis acceleration limits with the dynamics factor applied, mm/s².
    pub acceleration_mm_s2: [f64; AXES],
    /// Per-axis jerk limits with the dynamics factor applied, mm/s³.
    pub jerk_mm_s3: [f64; AXES],
    /// SOFT (jerk-limited) when true; under BRISK only velocity and acceleration bind.
    pub soft: bool,
}

/// The limits `seg` runs under on machine `m`. A velocity feed that is not positive is an
/// error ([`OptimumError::NoMotion`]).
pub fn segment_limits(seg: &Segment, m: &MachineLimits) -> Result<SegmentLimits, OptimumError> {
    let len = seg.curve.length();
    let l = &m.limits;
    let (feed_mm_s, velocity_mm_s) = match seg.feed {
        Feed::Rapid => (f64::INFINITY, l.rapid),
        Feed::Velocity(v) if v > 0.0 => (v, l.velocity),
        Feed::Velocity(_) => return Err(OptimumError::NoMotion { line: seg.line }),
        Feed::Duration(t) if t > 0.0 => (len / t, l.velocity),
        Feed::Duration(_) => (f64::INFINITY, l.velocity),
    };
    let (fa, fj) = m.dynamics.of(seg.modes.dynamics);
    Ok(SegmentLimits {
        feed_mm_s,
        velocity_mm_s,
        acceleration_mm_s2: l.acceleration.map(|a| a * fa),
        jerk_mm_s3: l.jerk.map(|j| j * fj),
        soft: seg.modes.soft,
    })
}
