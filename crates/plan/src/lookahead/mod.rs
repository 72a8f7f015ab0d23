//! The lookahead planner: a jerk-limited feed profile over a window of segments, produced one
//! interpolation period at a time, always able to stop at the end of what it has received.
//!
//! Each step chooses the path jerk for the next period: the largest one after which the
//! motion is still *safe*, i.e. for every constraint ahead (an interval's ceiling, a junction
//! cap, an exact stop, the end of the window) the shortest jerk-limited braking from the new
//! state (speed and acceleration) fits in the distance left ([`crate::brake`]). Speed,
//! acceleration and jerk limits of the intervals crossed in the step hold too. The safe set
//! shrinks as the jerk grows, so the chosen jerk is the boundary of an interval: found by
//! solving the binding constraint alone and confirming with the full check, else by
//! bisection. Acceleration is never forced to zero at block boundaries: it is only limited by
//! what is ahead. Exact stops are landed on with [`crate::brake::landing`], which covers the
//! remaining distance exactly.
//!
//! Runtime control: [`Planner::set_override`] changes the feed ceiling of the whole window;
//! when the current speed is above the new ceiling the step brakes at the jerk limit until the
//! motion is safe again, so the transition is jerk-limited. [`Planner::hold`] brakes to a stop
//! along the path as fast as the limits allow; [`Planner::resume`] continues from there.
//! [`Planner::abort`] holds and forgets everything not yet executed.
//!
//! The modules, one job each: this one the public API, the input and the window's release;
//! `step` one planning step; `safety` the check of a candidate step; `search` the largest
//! safe jerk; `landing` brakings followed exactly onto a stop or a ceiling; `braking` the
//! brakings a recovery commits to; `recovery` the step when no jerk is safe; `hold` the feed
//! hold's braking; `output` the pieces; `stats` the counters; `scan` queries over the window
//! ahead; `state` the named states passed between them; `bisect` bisection on a predicate.

mod bisect;
mod braking;
mod cut;
#[cfg(test)]
mod fixture;
mod hold;
mod io;
mod junction;
mod landing;
mod output;
mod recovery;
mod safety;
mod scan;
mod search;
mod state;
mod stats;
mod step;

pub use stats::{Binding, MAX_WINDOW_LIMITED_LINES, PlanStats};

use crate::ceiling::{
    Interval, JunctionStep, LimitError, MachineLimits, Part, Reach, SegmentEnds, point_cap,
    segment_intervals,
};
use crate::io::Inputs;
use crate::offline::Input;
use crate::path::Segment;
use crate::piece::Piece;
use crate::window::Window;
use alloc::collections::VecDeque;
use alloc::sync::Arc;
use alloc::vec::Vec;
use contour_gcode::command::PathControl;
use cut::FreshCut;
use state::{Dwell, HoldBrake, Landing};
use stats::Bound;

/// Relative slack on speed comparisons.
const REL_EPS: f64 = 1e-9;
/// Longest piece, s: the planner hands out what it planned piece by piece, so this bounds how
/// far it runs ahead inside one long stretch of constant jerk (a cruise), and with it how
/// late an override, hold or abort can act on motion not yet handed out.
const MAX_PIECE_S: f64 = 0.002;

/// A segment the planner cannot take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanError {
    /// Source line of the segment.
    pub line: u32,
    /// Why.
    pub error: LimitError,
}

#[derive(Clone)]
struct Held {
    seg: Arc<Segment>,
    /// Path position of the segment start, mm.
    s0: f64,
    /// The curvature step at its junction with the segment before, if any.
    entry: Option<JunctionStep>,
    /// Global window index of the first interval of its tail ([`crate::ceiling::Tail`]).
    tail_iv: usize,
    /// The speed the motion can reach on it.
    reach: Reach,
}

/// The jerk-limited lookahead planner (see the module docs).
///
/// A clone shares the segments and copies the window: the daemon keeps clones at piece
/// boundaries of the motion it has queued, to replan from there when a control request comes.
#[derive(Clone)]
pub struct Planner {
    m: MachineLimits,
    window_blocks: usize,
    segs: VecDeque<Held>,
    seg_base: usize,
    win: Window,
    path_end: f64,
    /// A stop is required at the current path end (M0, G9, exact-stop mode, dwell).
    stop_at_end: bool,
    /// Path position of the last stop the path requires (its start at first), mm.
    last_stop_mm: f64,
    dwells: VecDeque<Dwell>,
    finished: bool,
    // State of the motion at time t.
    t: f64,
    s: f64,
    v: f64,
    a: f64,
    cur_iv: usize,
    cur_seg: usize,
    open: Option<Piece>,
    out: VecDeque<Piece>,
    hold: bool,
    aborted: bool,
    earliest_start: f64,
    stats: PlanStats,
    window_limited: bool,
    /// A braking being followed to its end.
    landing: Option<Landing>,
    /// What bound the step that started it: its later periods are counted to the same.
    landing_binding: Bound,
    /// The jerk the last search chose, mm/s³: where the next search starts.
    last_jerk: f64,
    /// The feed hold's braking being followed (see [`Planner::hold`]).
    hold_brake: Option<HoldBrake>,
    /// The hold's braking a resume gave up: the first step after the resume goes on with it
    /// where no other step is safe.
    resumed_brake: Option<Landing>,
    /// I/O events waiting for their piece, in order.
    marks: VecDeque<io::Mark>,
    /// Dwells and waits received; those the motion has passed.
    dwells_pushed: usize,
    dwells_done: usize,
    /// The simulated inputs M66 waits on.
    inputs: Arc<Inputs>,
    /// A cut no step has followed yet: the factor before it and the braking it dropped.
    fresh_cut: Option<FreshCut>,
    /// An override cut deferred because no braking could follow it safely when it came
    /// ([`Planner::retry_deferred_cut`]): its factor.
    deferred_cut: Option<f64>,
    /// The M66 wait the motion rests at.
    waiting: Option<io::Waiting>,
}

impl Planner {
    /// A planner for a machine; `window_blocks` is the lookahead depth in segments.
    pub fn new(m: MachineLimits, window_blocks: usize) -> Planner {
        Planner {
            m,
            window_blocks: window_blocks.max(1),
            segs: VecDeque::new(),
            seg_base: 0,
            win: Window::new(1.0, m.period_s),
            path_end: 0.0,
            stop_at_end: false,
            last_stop_mm: 0.0,
            dwells: VecDeque::new(),
            finished: false,
            t: 0.0,
            s: 0.0,
            v: 0.0,
            a: 0.0,
            cur_iv: 0,
            cur_seg: 0,
            open: None,
            out: VecDeque::new(),
            hold: false,
            aborted: false,
            earliest_start: 0.0,
            stats: PlanStats::default(),
            window_limited: false,
            landing: None,
            landing_binding: Bound::Free,
            last_jerk: 0.0,
            hold_brake: None,
            resumed_brake: None,
            marks: VecDeque::new(),
            dwells_pushed: 0,
            dwells_done: 0,
            inputs: Arc::default(),
            waiting: None,
            fresh_cut: None,
            deferred_cut: None,
        }
    }

    /// True while the window has room for more segments.
    pub fn wants_input(&self) -> bool {
        !self.finished && self.segs.len() - (self.cur_seg - self.seg_base) < self.window_blocks
    }

    /// Appends a segment at the end of the received path.
    pub fn push_segment(&mut self, seg: Segment) -> Result<(), PlanError> {
        self.push_shared_segment(Arc::new(seg))
    }

    /// [`Planner::push_segment`] for a segment that is shared (the daemon keeps the segments
    /// it has pushed, to push them again into a planner it restarts from a clone).
    pub fn push_shared_segment(&mut self, seg: Arc<Segment>) -> Result<(), PlanError> {
        let err = |error| PlanError {
            line: seg.line,
            error,
        };
        let s0 = self.path_end;
        let mut ivs = Vec::new();
        let mut ends = SegmentEnds::default();
        if let Some(prev) = self.segs.back() {
            let junction = self.junction(&prev.seg, &seg);
            if junction.cap_mm_s.is_finite() {
                ivs.push(point_cap(s0, junction.cap_mm_s));
            }
            ends.entry = junction.step;
        } else if self.stop_at_end {
            ivs.push(point_cap(s0, 0.0));
        }
        if ivs.first().is_some_and(Interval::is_stop) {
            self.last_stop_mm = s0;
        }
        let reach = Reach::after_stop(self.last_stop_mm, &self.m);
        let tail = segment_intervals(&seg, s0, &self.m, &ends, &reach, Part::Whole, &mut ivs)
            .map_err(err)?;
        self.stop_at_end = false;
        if let Some(step) = ends.entry {
            self.rewrite_tail(step);
        }
        self.win.clear_checkpoint();
        let tail_iv = self.win.end() + tail.index;
        for (k, iv) in ivs.into_iter().enumerate() {
            if k == tail.index {
                self.win.checkpoint();
            }
            self.win.push(iv);
        }
        self.path_end = s0 + seg.curve.length();
        if seg.modes.exact_stop_here || matches!(seg.modes.path, PathControl::ExactStop) {
            self.stop_at_end = true;
        }
        self.segs.push_back(Held {
            seg,
            s0,
            entry: ends.entry,
            tail_iv,
            reach,
        });
        Ok(())
    }

    /// Requires an exact stop at the end of the path received so far (M0, M1, M6, M2, M30).
    pub fn push_stop(&mut self) {
        self.stop_at_end = true;
    }

    /// A dwell (G4) of `seconds` at the end of the path received so far, after an exact stop.
    pub fn push_dwell(&mut self, seconds: f64) {
        self.stop_at_end = true;
        if seconds > 0.0 && seconds.is_finite() {
            self.dwells.push_back(Dwell {
                at: self.path_end,
                seconds,
                wait: None,
            });
            self.dwells_pushed += 1;
        }
    }

    /// Takes one input of the builders.
    pub fn push_input(&mut self, input: Input) -> Result<(), PlanError> {
        match input {
            Input::Segment(s) => self.push_segment(s)?,
            Input::Stop => self.push_stop(),
            Input::Dwell(d) => self.push_dwell(d),
            Input::Io(e) => self.push_io(e),
            Input::Wait(w) => self.push_wait(w),
        }
        Ok(())
    }

    /// No more input: the program ends at the end of the received path.
    pub fn finish(&mut self) {
        self.finished = true;
    }

    /// Sets the feed override (0 to 2; 1 = 100 %). Rapids are not affected. A raise keeps the
    /// braking being followed, which stays safe under higher ceilings (dropped, a landing on
    /// a stop could no longer be rebuilt within the budgets at the stop). A cut drops it, but
    /// keeps it for as long as no step has followed the cut: a cut that is deferred, or undone
    /// by a raise, goes on with it.
    pub fn set_override(&mut self, factor: f64) {
        let f = if factor.is_finite() {
            factor.clamp(0.0, crate::ceiling::MAX_OVERRIDE)
        } else {
            1.0
        };
        let before = self.win.factor();
        let earlier = self.fresh_cut.take();
        self.deferred_cut = None;
        self.win.set_factor(f);
        if f < before {
            self.fresh_cut = Some(FreshCut::after(earlier, before, self.landing.take()));
        } else if let Some(cut) = earlier.filter(|c| f >= c.before) {
            // Back to the factor before a cut no step followed: its braking is safe again.
            self.landing = self.landing.or(cut.dropped);
        }
    }

    /// Feed hold: stop along the path as fast as the limits allow.
    pub fn hold(&mut self) {
        self.hold = true;
        self.fresh_cut = None;
        self.resumed_brake = None;
        self.landing = None;
    }

    /// Continues after a hold (from where the motion stands: during the hold's braking, the
    /// braking is given up from there, unless no step from there is safe; then it goes on).
    pub fn resume(&mut self) {
        self.hold = false;
        self.resumed_brake = self
            .hold_brake
            .take()
            .map(|b| b.as_landing(self.s, self.v, self.a));
    }

    /// Controlled stop; everything not executed yet is dropped and the planner finishes.
    pub fn abort(&mut self) {
        self.hold = true;
        self.aborted = true;
        self.landing = None;
        self.finished = true;
        self.dwells.clear();
        self.marks.clear();
        self.waiting = None;
    }

    /// Pieces after a standstill start no earlier than `t_s` (the real-time clock).
    pub fn set_earliest_start(&mut self, t_s: f64) {
        self.earliest_start = t_s;
    }

    /// Time planned so far, s.
    pub fn time_s(&self) -> f64 {
        self.t
    }

    /// The counters.
    pub fn stats(&self) -> &PlanStats {
        &self.stats
    }

    /// True when everything received has been planned and the motion is at rest at its end.
    pub fn idle(&self) -> bool {
        self.v == 0.0 && self.a == 0.0 && (self.s >= self.path_end || self.hold)
    }

    /// True when the input is finished and the motion has come to rest at its end (after an
    /// abort: where it stopped).
    pub fn done(&self) -> bool {
        let at_rest = self.v == 0.0 && self.a == 0.0;
        self.finished
            && at_rest
            && self.s >= self.path_end
            && self.open.is_none()
            && self.out.is_empty()
    }

    /// The next piece, or `None` when the planner is idle (waiting for input or resumed).
    pub fn next_piece(&mut self) -> Option<Piece> {
        while self.out.is_empty() {
            if !self.step() {
                if let Some(p) = self.open.take() {
                    self.out.push_back(p);
                }
                break;
            }
        }
        if self.out.is_empty() {
            self.trailing_io();
        }
        self.out.pop_front()
    }

    /// Drops segments and intervals behind the executing position.
    fn release(&mut self) {
        let keep_iv = self.cur_iv.saturating_sub(1);
        if keep_iv > self.win.base() + 256 {
            self.win.release_before(keep_iv);
        }
        while self.cur_seg > self.seg_base + 1 {
            self.segs.pop_front();
            self.seg_base += 1;
        }
    }
}
