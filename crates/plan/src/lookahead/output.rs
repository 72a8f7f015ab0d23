//! Piece output: runs a jerk for a duration as pieces split at segment ends and at
//! [`MAX_PIECE_S`], takes the motion's state from the pieces' ends, and ships them.

use super::bisect::{Until, bisect};
use super::{MAX_PIECE_S, Planner};
use crate::piece::Piece;
use alloc::sync::Arc;

/// Halvings of a step for the time it reaches a segment end.
const SEGMENT_END_STEPS: usize = 64;

impl Planner {
    /// Runs jerk `j` for `dur` seconds from the current state, emitting pieces split at
    /// segment ends, and updates the state from the pieces. With `landing`, an overshoot of
    /// a segment end by less than 1e-9 mm at the very end does not start the next segment.
    pub(super) fn advance(&mut self, j: f64, dur: f64, landing: bool) {
        let mut left = dur;
        while left > 0.0 {
            let k = self.cur_seg - self.seg_base;
            let seg_end = self.segs[k].s0 + self.segs[k].seg.curve.length();
            let last_seg = k + 1 == self.segs.len();
            let (s, v, a) = (self.s, self.v, self.a);
            let at = |tau: f64| s + tau * (v + tau * (a / 2.0 + tau * j / 6.0));
            let slack = if landing { 1e-9 } else { 0.0 };
            if last_seg || at(left) < seg_end + slack {
                self.extend_piece(k, j, left);
                return;
            }
            let mut span = 0.0;
            if s < seg_end {
                // Time at which the segment end is reached.
                span = bisect(0.0, left, Until::Steps(SEGMENT_END_STEPS), |t| {
                    at(t) < seg_end
                })
                .1;
                self.extend_piece(k, j, span);
            }
            left -= span;
            self.flush_open();
            self.s = seg_end;
            self.cur_seg += 1;
        }
    }

    /// Extends (or opens) the piece on segment slot `k` by `span` seconds of jerk `j`, then
    /// takes the state from the piece's end.
    fn extend_piece(&mut self, k: usize, j: f64, span: f64) {
        let (seg, seg_s0) = (self.segs[k].seg.clone(), self.segs[k].s0);
        let reached = self.seg_base + k;
        let can_extend = self.open.as_ref().is_some_and(|p| {
            p.jerk_mm_s3 == j
                && Arc::ptr_eq(&p.segment, &seg)
                && p.t1_s == self.t
                && p.t1_s + span - p.t0_s <= MAX_PIECE_S
        }) && !self.io_due(reached);
        if can_extend {
            let p = self.open.as_mut().expect("checked");
            p.t1_s = self.t + span;
        } else {
            self.flush_open();
            self.open = Some(Piece {
                segment: seg,
                t0_s: self.t,
                t1_s: self.t + span,
                s0_mm: self.s - seg_s0,
                v0_mm_s: self.v,
                a0_mm_s2: self.a,
                jerk_mm_s3: j,
                stops_at_end: false,
                io: self.take_io(reached),
            });
        }
        let p = self.open.as_ref().expect("open");
        let (s, v, a) = p.state_at(p.t1_s);
        self.t = p.t1_s;
        self.s = seg_s0 + s;
        self.v = v;
        self.a = a;
    }

    /// Comes to rest where the motion is (speed and acceleration zero): marks the open piece
    /// as ending at rest and ships it.
    pub(super) fn close_at_rest(&mut self) {
        (self.v, self.a) = (0.0, 0.0);
        if let Some(mut p) = self.open.take() {
            let held = self.segs.iter().find(|h| Arc::ptr_eq(&h.seg, &p.segment));
            p.stops_at_end =
                held.is_some_and(|h| (self.s - h.s0 - p.segment.curve.length()).abs() <= 1e-9);
            self.out.push_back(p);
        }
    }

    /// Ships the open piece: the next one starts from the exact state.
    pub(super) fn flush_open(&mut self) {
        if let Some(p) = self.open.take() {
            self.out.push_back(p);
        }
    }

    /// A piece at rest for `dur` seconds.
    pub(super) fn rest_for(&mut self, dur: f64) {
        self.flush_open();
        if self.segs.is_empty() {
            // Nothing has moved yet and nothing will (no segment ahead): no setpoint to
            // rest on, only time passes.
            self.t += dur;
            return;
        }
        let k = self.cur_seg_at_rest();
        let held = &self.segs[k - self.seg_base];
        let local = (self.s - held.s0).clamp(0.0, held.seg.curve.length());
        let segment = held.seg.clone();
        let stops_at_end = (local - held.seg.curve.length()).abs() <= 1e-9;
        let io = self.take_io(k + usize::from(stops_at_end));
        self.out.push_back(Piece {
            segment,
            t0_s: self.t,
            t1_s: self.t + dur,
            s0_mm: local,
            v0_mm_s: 0.0,
            a0_mm_s2: 0.0,
            jerk_mm_s3: 0.0,
            stops_at_end,
            io,
        });
        self.t += dur;
    }

    /// The segment holding the rest position (the one ending there, at a junction).
    fn cur_seg_at_rest(&self) -> usize {
        let mut k = self.cur_seg.min(self.seg_base + self.segs.len() - 1);
        while k > self.seg_base && self.s <= self.segs[k - self.seg_base].s0 {
            k -= 1;
        }
        k
    }
}
