//! What the planner hands to the interpolator: time-parameterised pieces of the feed profile,
//! each on one segment, and the sampling rule that turns a piece into axis setpoints.
//!
//! A [`Piece`] holds the arc length along its segment as a cubic in time,
//! `s(τ) = s0 + v0 τ + a0 τ²/2 + j τ³/6` with `τ = t − t0`, for `t0 ≤ t < t1`. Offline
//! simulation and the real-time loop both call [`Piece::sample`] with `t = k·T` computed from
//! the integer cycle `k`, so both produce the same setpoints bit for bit.

use crate::io::IoEvent;
use crate::path::Segment;
use alloc::sync::Arc;
use contour_geom::{Cursor, Point};

/// A stretch of the feed profile with constant path jerk on one segment.
#[derive(Debug, Clone)]
pub struct Piece {
    /// The segment the piece runs on (shared with the planner's window).
    pub segment: Arc<Segment>,
    /// Start time, s (since the start of the program).
    pub t0_s: f64,
    /// End time, s (> `t0_s`).
    pub t1_s: f64,
    /// Arc length along the segment at `t0_s`, mm.
    pub s0_mm: f64,
    /// Path speed at `t0_s`, mm/s.
    pub v0_mm_s: f64,
    /// Path acceleration at `t0_s`, mm/s².
    pub a0_mm_s2: f64,
    /// Path jerk over the piece, mm/s³.
    pub jerk_mm_s3: f64,
    /// True when the motion comes to rest at the segment's programmed end when the piece ends
    /// (an exact stop, the program end, or the end of what the planner has received).
    pub stops_at_end: bool,
    /// I/O events that take effect at the piece's first setpoint (`None` for most pieces).
    pub io: Option<Arc<[IoEvent]>>,
}

/// One interpolated setpoint.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// Axis positions X Y Z A B C, mm (degrees for rotary axes).
    pub position: Point,
    /// Axis velocities (feed-forward), mm/s.
    pub velocity: Point,
    /// Axis accelerations (feed-forward), mm/s².
    pub acceleration: Point,
    /// Path speed, mm/s.
    pub speed_mm_s: f64,
    /// Source line of the block being executed.
    pub line: u32,
}

impl Piece {
    /// Path state (arc length along the segment, speed, acceleration) at time `t_s`, clamped
    /// to the piece's time span.
    pub fn state_at(&self, t_s: f64) -> (f64, f64, f64) {
        let tau = (t_s - self.t0_s).clamp(0.0, self.t1_s - self.t0_s);
        let (j, a0, v0) = (self.jerk_mm_s3, self.a0_mm_s2, self.v0_mm_s);
        let s = self.s0_mm + tau * (v0 + tau * (a0 / 2.0 + tau * j / 6.0));
        let v = v0 + tau * (a0 + tau * j / 2.0);
        let a = a0 + tau * j;
        (s, v, a)
    }

    /// The setpoint at time `t_s`. At or after the end of a piece that stops at its segment's
    /// end, the position is the programmed end point exactly.
    pub fn sample(&self, t_s: f64) -> Sample {
        self.sample_with(t_s, &mut Cursor::default())
    }

    /// [`Piece::sample`] (the same setpoint, bit for bit), finding the arc-length leaf from
    /// `cursor` and updating it: O(1) when the times increase along one segment. A cursor
    /// belongs to one segment; on another segment it is merely a poor first guess.
    #[inline]
    pub fn sample_with(&self, t_s: f64, cursor: &mut Cursor) -> Sample {
        let seg = &self.segment;
        if self.stops_at_end && t_s >= self.t1_s {
            return Sample {
                position: seg.end,
                line: seg.line,
                ..Sample::default()
            };
        }
        let (s, v, a) = self.state_at(t_s);
        let s = s.clamp(0.0, seg.curve.length());
        let d = seg.curve.derivs_at_s_cursor(s, cursor);
        let v = v.max(0.0);
        let mut out = Sample {
            position: d.p,
            speed_mm_s: v,
            line: seg.line,
            ..Sample::default()
        };
        for i in 0..6 {
            out.velocity[i] = d.d1[i] * v;
            out.acceleration[i] = d.d1[i] * a + d.d2[i] * v * v;
        }
        out
    }
}
