//! The lookahead planner: a jerk-limited feed profile over a window of segments, produced one
//! interpolation period at a time, always able to stop at the end of what it has received.
//!
//! Each step chooses the path jerk for the next period: the largest one after which the
//! motion is still *safe*, i.e. for every constraint ahead (an interval's ceiling, a junction
//! cap, an exact stop, the end of the window) the shortest jerk-limited braking from the new
//! state (speed and acceleration) fits in the distance left ([`crate::brake`]). Speed,
//! acceleration and jerk limits of the intervals crossed in the step hold too. The chosen
//! jerk is found by bisection (the safe set shrinks as the jerk grows). Acceleration is never
//! forced to zero at block boundaries: it is only limited by what is ahead. Exact stops are
//! landed on with [`crate::brake::landing`], which covers the remaining distance exactly.
//!
//! Runtime control: [`Planner::set_override`] changes the feed ceiling of the whole window;
//! when the current speed is above the new ceiling the step brakes at the jerk limit until the
//! motion is safe again, so the transition is jerk-limited. [`Planner::hold`] brakes to a stop
//! along the path as fast as the limits allow; [`Planner::resume`] continues from there.
//! [`Planner::abort`] holds and forgets everything not yet executed.

use crate::brake::{Brake, brake_distance, landing, longest_braking, shortest};
use crate::ceiling::{
    Interval, LimitError, MachineLimits, curvature_step_cap, point_cap, segment_intervals,
};
use crate::path::{Segment, TANGENT_ANGLE_RAD};
use crate::piece::Piece;
use crate::window::{END, Window};
use alloc::collections::VecDeque;
use alloc::sync::Arc;
use alloc::vec::Vec;
use contour_gcode::command::PathControl;

/// Bisection steps for the jerk of one period: the resolution is the jerk range over 2^this.
const BISECTION_STEPS: usize = 18;
/// First bracketing step of the warm-started jerk search, in units of the resolution.
const WARM_START_STEPS: f64 = 4.0;
/// Bisection steps for the speed a recovery's braking brakes to when arriving at its target
/// would not be safe ([`Planner::safe_braking`]): to 1/1024 of the target, as more only
/// costs planning time (recoveries are frequent on dense programs).
const SAFE_TARGET_STEPS: usize = 10;
/// Binding constraints tried one after another by the jerk search before it bisects.
const MAX_ROOT_TRIES: usize = 3;
/// Relative slack on speed comparisons.
const REL_EPS: f64 = 1e-9;
/// Speed (mm/s) and acceleration (mm/s²) at or below which a state outside a landing is at
/// rest: a step from rest at any jerk limit reaches far more (the built-in machine: 8e-4 mm/s).
const CREEP_MM_S: f64 = 1e-9;
/// See [`CREEP_MM_S`].
const CREEP_MM_S2: f64 = 1e-6;
/// Lower ceilings an override cut's braking retargets to at most, one after the other.
const MAX_CUT_TARGETS: usize = 4;
/// Rounds in which a braking's budgets are lowered to those of what it crosses before the
/// window's smallest are taken ([`Planner::settled_braking`]).
const SETTLE_ROUNDS: usize = 8;
/// Longest piece, s: the planner hands out what it planned piece by piece, so this bounds how
/// far it runs ahead inside one long stretch of constant jerk (a cruise), and with it how
/// late an override, hold or abort can act on motion not yet handed out.
const MAX_PIECE_S: f64 = 0.002;
/// From rest, a stop at most this far ahead (mm) is reached by one closed-form rest-to-rest
/// move at the jerk limit ([`Planner::short_move`]): the period-by-period steps keep a margin
/// of 1e-9 mm before a stop, so they cannot start a move shorter than that.
const SHORT_MOVE_MM: f64 = 1e-6;

/// A speed (mm/s) and an acceleration (mm/s²) this small are set to zero where the motion
/// must be at rest (past the end of the window): the step they leave in the trace is far
/// below a period's worth of jerk.
const HAIRLINE_MM_S: f64 = 1e-6;
/// See [`HAIRLINE_MM_S`].
const HAIRLINE_MM_S2: f64 = 1e-3;

/// Most source lines kept in [`PlanStats::window_limited_lines`].
pub const MAX_WINDOW_LIMITED_LINES: usize = 10_000;

/// A segment the planner cannot take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanError {
    /// Source line of the segment.
    pub line: u32,
    /// Why.
    pub error: LimitError,
}

/// What limited the feed, per kind, in seconds of motion.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Binding {
    /// Moving at the jerk or acceleration limit with nothing ahead binding.
    pub free_s: f64,
    /// The programmed feed (with override) binds.
    pub feed_s: f64,
    /// Axis velocity, curvature (acceleration, jerk) or chord error binds.
    pub geometry_s: f64,
    /// A junction cap (curvature step) binds.
    pub junction_s: f64,
    /// Braking for an exact stop.
    pub stop_s: f64,
    /// The end of the lookahead window binds although the program goes on.
    pub window_s: f64,
}

/// Counters of the planner.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlanStats {
    /// Steps planned.
    pub steps: u64,
    /// Steps where no jerk was safe (after an override cut or a hold): braking at the limit.
    pub recovery_steps: u64,
    /// Times (s) of the first few recovery steps, for diagnosis.
    pub recovery_times_s: Vec<f64>,
    /// Seconds of motion per binding kind.
    pub binding: Binding,
    /// Source lines where the window end limited the feed (first occurrence of each run; the
    /// first [`MAX_WINDOW_LIMITED_LINES`], so that memory stays constant on endless streams).
    pub window_limited_lines: Vec<u32>,
    /// Exact stops made.
    pub stops: u64,
}

#[derive(Clone)]
struct Held {
    seg: Arc<Segment>,
    /// Path position of the segment start, mm.
    s0: f64,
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
    dwells: VecDeque<(f64, f64)>,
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
    /// A braking being followed to its end: phases left, where it ends, the speed there,
    /// and whether it is a stop.
    landing: Option<(Brake, f64, f64, bool)>,
    /// The jerk the last search chose, mm/s³: where the next search starts.
    last_jerk: f64,
    /// The feed hold's braking being followed: the phases left, and where it lands exactly
    /// (path position, speed there), if it does (see [`Planner::brake_to_rest`]).
    hold_brake: Option<(Brake, Option<(f64, f64)>)>,
}

/// A braking a recovery commits to: the braking, where it ends (mm), the speed there (mm/s).
type Committed = (Brake, f64, f64);

/// A constraint the jerk search solves for before it bisects.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Target {
    /// A braking that must end at `at` (mm) at `speed` (mm/s) within the budgets `ra`
    /// (mm/s²) and `rj` (mm/s³).
    Braking {
        at: f64,
        speed: f64,
        ra: f64,
        rj: f64,
    },
    /// The highest speed (mm/s, slack included) allowed during the step and after ramping its
    /// acceleration out: the ceiling of an interval it crosses or ends in.
    Ceiling(f64),
}

/// Outcome of checking one candidate step.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Verdict {
    Safe,
    /// A stop at path position `s` binds (an exact stop, or the end of the window when the
    /// flag is set), with the braking budgets (acceleration, jerk) up to it.
    Stop(f64, bool, (f64, f64)),
    /// A ceiling binds: interval index and the braking budgets up to it (infinite when the
    /// interval is already being crossed).
    Ceiling(usize, (f64, f64)),
    /// A limit of the crossed intervals (acceleration, jerk, reversal).
    Limit,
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
            last_jerk: 0.0,
            hold_brake: None,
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
        if let Some(prev) = self.segs.back() {
            let cap = if self.stop_at_end {
                0.0
            } else {
                self.junction_cap(&prev.seg, &seg)
            };
            if cap.is_finite() {
                ivs.push(point_cap(s0, cap));
            }
        } else if self.stop_at_end {
            ivs.push(point_cap(s0, 0.0));
        }
        self.stop_at_end = false;
        segment_intervals(&seg, s0, &self.m, &mut ivs).map_err(err)?;
        for iv in ivs {
            self.win.push(iv);
        }
        self.path_end = s0 + seg.curve.length();
        if seg.modes.exact_stop_here || matches!(seg.modes.path, PathControl::ExactStop) {
            self.stop_at_end = true;
        }
        self.segs.push_back(Held { seg, s0 });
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
            self.dwells.push_back((self.path_end, seconds));
        }
    }

    /// No more input: the program ends at the end of the received path.
    pub fn finish(&mut self) {
        self.finished = true;
    }

    /// Sets the feed override (0 to 2; 1 = 100 %). Rapids are not affected.
    pub fn set_override(&mut self, factor: f64) {
        let f = if factor.is_finite() {
            factor.clamp(0.0, crate::ceiling::MAX_OVERRIDE)
        } else {
            1.0
        };
        self.win.set_factor(f);
        self.landing = None;
    }

    /// Feed hold: stop along the path as fast as the limits allow.
    pub fn hold(&mut self) {
        self.hold = true;
        self.landing = None;
    }

    /// Continues after a hold (from where the motion stands: during the hold's braking, the
    /// braking is given up from there).
    pub fn resume(&mut self) {
        self.hold = false;
        self.hold_brake = None;
    }

    /// Controlled stop; everything not executed yet is dropped and the planner finishes.
    pub fn abort(&mut self) {
        self.hold = true;
        self.aborted = true;
        self.landing = None;
        self.finished = true;
        self.dwells.clear();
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
        self.out.pop_front()
    }

    fn junction_cap(&self, a: &Segment, b: &Segment) -> f64 {
        let da = a.curve.derivs_at_s(a.curve.length());
        let db = b.curve.derivs_at_s(0.0);
        let dot: f64 = da.d1.iter().zip(&db.d1).map(|(x, y)| x * y).sum();
        if libm::acos(dot.clamp(-1.0, 1.0)) >= TANGENT_ANGLE_RAD {
            return 0.0;
        }
        let jerk = self.m.limits.jerk;
        let acc = self.m.limits.acceleration;
        curvature_step_cap(
            &da,
            &db,
            &jerk,
            &acc,
            a.modes.soft && b.modes.soft,
            self.m.period_s,
        )
    }

    /// Index of the interval containing `s`, searching forward from `from`.
    fn locate(&self, s: f64, from: usize) -> usize {
        let mut i = from.max(self.win.base());
        let end = self.win.end();
        while i < end {
            let iv = self.win.get(i);
            if s < iv.s1 {
                break;
            }
            i += 1;
        }
        i
    }

    /// One step; false when nothing can be planned now.
    fn step(&mut self) -> bool {
        // A landing on a stop within a rounding error of it, or no landing.
        let settles = self
            .landing
            .is_none_or(|(_, at, target, _)| target == 0.0 && (at - self.s).abs() <= 1e-9);
        if settles
            && (self.v != 0.0 || self.a != 0.0)
            && self.v.abs() <= CREEP_MM_S
            && self.a.abs() <= CREEP_MM_S2
        {
            // A braking that ended a rounding error off rest (picometres before a reversal
            // on nanometre moves: 1e-14 mm/s, 1e-10 mm/s² left, or a landing there whose
            // gentlest profile holds that for hours) is at rest: left moving, the steps keep
            // that acceleration and creep on without end.
            if let Some((_, at, _, _)) = self.landing.take() {
                self.s = at;
            }
            self.hold_brake = None;
            self.close_at_rest();
        }
        if self.hold {
            if self.v > 0.0 || self.a != 0.0 {
                self.brake_to_rest();
                return true;
            }
            if self.aborted {
                self.dwells.clear();
                self.path_end = self.s;
            }
            return false;
        }
        if self.v == 0.0 && self.a == 0.0 {
            let dwell = self.dwells.front().filter(|&&(at, _)| at <= self.s + 1e-9);
            let dwell = dwell.map(|&(_, dur)| dur);
            if dwell.is_none() && self.s >= self.path_end {
                return false;
            }
            // A dwell after a standstill starts no earlier than the motion would.
            if self.t < self.earliest_start {
                self.flush_open();
                self.t = self.earliest_start;
            }
            if let Some(dur) = dwell {
                self.dwells.pop_front();
                self.rest_for(dur);
                return true;
            }
        }
        self.cur_iv = self.locate(self.s, self.cur_iv);
        if self.cur_iv >= self.win.end() {
            let moving = self.v != 0.0 || self.a != 0.0;
            if self.win.end() == self.win.base() || !(moving || self.landing.is_some()) {
                return false;
            }
            self.cur_iv = self.win.end() - 1;
            if self.landing.is_none() {
                // At the end of the window and still moving: a control dropped the landing
                // on it after the position had reached it by a rounding error (or a braking
                // overran it). Come to rest there.
                self.settle_past_end();
                self.release();
                return true;
            }
            // A landing on the end passes it by a rounding error before its last phase has
            // run: follow it to its end, where it is snapped onto the end at rest.
        }
        if self.v == 0.0 && self.a == 0.0 && self.short_move() {
            self.release();
            return true;
        }
        self.greedy_step();
        self.release();
        true
    }

    fn greedy_step(&mut self) {
        let h = self.m.period_s;
        if let Some(active) = self.landing.take() {
            self.stats.steps += 1;
            self.continue_landing(active, h);
            return;
        }
        let i0 = self.cur_iv;
        let (a_lim, j_lim) = self.step_limits(h);
        let j_hi = j_lim.min((a_lim - self.a) / h);
        let j_lo = (-j_lim).max((-a_lim - self.a) / h).min(j_hi);
        self.stats.steps += 1;
        let floor = self.win.min_budget();
        let top = self.check(j_hi, h, floor);
        let cruising = self.a == 0.0 && self.v >= self.win.ceiling(i0) * (1.0 - 1e-12);
        let mut cruise = false;
        let (j, binding) = if top == Verdict::Safe {
            (j_hi, Verdict::Safe)
        } else if cruising && j_lo <= 0.0 && self.check(0.0, h, floor) == Verdict::Safe {
            // At the ceiling with nothing ahead binding: hold the speed.
            cruise = true;
            (0.0, top)
        } else if let Some(found) = self.highest_safe(j_lo, j_hi, top, h, floor) {
            found
        } else if self.land_on_stop(i0, h) {
            self.account(top, h);
            return;
        } else {
            self.stats.recovery_steps += 1;
            if self.stats.recovery_times_s.len() < 16 {
                self.stats.recovery_times_s.push(self.t);
            }
            let ahead = match top {
                Verdict::Ceiling(q, b) => Some((self.win.ceiling(q), b)),
                Verdict::Stop(_, _, b) => Some((0.0, b)),
                _ => None,
            };
            self.recover(h, ahead);
            return;
        };
        if j < j_hi
            && (self.follow_landing(i0, binding, h, floor)
                || self.follow_approach(i0, binding, h, floor))
        {
            self.account(binding, h);
            return;
        }
        let periods = if cruise {
            self.cruise_periods(h, floor)
        } else {
            1
        };
        self.stats.steps += periods - 1;
        let span = h * periods as f64;
        self.account(binding, span);
        self.advance(j, span, false);
    }

    /// Periods (at least 1, at most one piece's worth) for which holding the current speed
    /// stays safe and nothing better is possible, given that one period is: each period
    /// starts on intervals whose ceiling is the speed held, and the state after the last one
    /// is checked with every interval crossed on the way (a cruise that ends safe is safe
    /// throughout: the same ceilings at the same speed, no acceleration to take out).
    fn cruise_periods(&self, h: f64, floor: (f64, f64)) -> u64 {
        let most = (MAX_PIECE_S / h) as u64;
        // Every period must start where the ceiling is still the one held: a higher one lets
        // a step accelerate again.
        let reach = self.s + most as f64 * h * self.v;
        let mut i = self.cur_iv;
        while i < self.win.end()
            && self.win.get(i).s0 < reach
            && self.win.ceiling(i) <= self.v * (1.0 + REL_EPS)
        {
            i += 1;
        }
        let flat_end = if i < self.win.end() {
            self.win.get(i).s0.min(reach)
        } else {
            reach
        };
        let mut n = 1;
        while 2 * n <= most {
            let before_last = self.s + (2 * n - 1) as f64 * h * self.v;
            if before_last >= flat_end
                || before_last >= self.path_end
                || self.check_from((before_last, self.v, 0.0), self.cur_iv, 0.0, h, floor)
                    != Verdict::Safe
            {
                break;
            }
            n *= 2;
        }
        n
    }

    /// On the boundary of a braking constraint, follows the braking that meets it exactly
    /// (with its phase switches at their exact times) for one period, or to its end when it
    /// ends within the period. False when there is nothing to follow.
    fn follow_landing(&mut self, i0: usize, binding: Verdict, h: f64, floor: (f64, f64)) -> bool {
        let (at, target, (ra, rj), stop) = match binding {
            Verdict::Stop(at, false, b) => (at, 0.0, b, true),
            // Arriving at q's ceiling with zero acceleration must leave everything after q
            // reachable: q dominates its next lower interval, or the arrival state is safe.
            Verdict::Ceiling(q, b)
                if b.0.is_finite()
                    && b.1.is_finite()
                    && (self.win.dominates_next(q) || self.arrival_is_safe(q, h, floor)) =>
            {
                (self.win.get(q).s0, self.win.ceiling(q), b, false)
            }
            _ => return false,
        };
        if !(ra.is_finite() && rj.is_finite()) {
            return false;
        }
        let peak = if self.a > 0.0 {
            self.v + self.a * self.a / (2.0 * rj)
        } else {
            self.v
        };
        if self.lowest_ceiling_until(i0, at) < peak * (1.0 - REL_EPS) {
            return false;
        }
        let Some(b) = landing(self.v, self.a, target, at - self.s, ra, rj) else {
            return false;
        };
        self.continue_landing((b, at, target, stop), h);
        true
    }

    /// Accelerating into a ceiling from below: follows the fastest profile that reaches it
    /// exactly with zero acceleration (ramp up, hold, ramp down at the limits), so the speed
    /// settles on the ceiling instead of hunting around it one period at a time. False when
    /// the binding constraint is not such a ceiling, or the approach would cross a lower
    /// ceiling or arrive where holding the speed is not safe.
    fn follow_approach(&mut self, i0: usize, binding: Verdict, h: f64, floor: (f64, f64)) -> bool {
        let Verdict::Ceiling(q, _) = binding else {
            return false;
        };
        let c = self.win.ceiling(q);
        if !(self.v < c && self.a >= 0.0) {
            return false;
        }
        let iv = self.win.get(i0);
        let (mut amax, mut jmax) = (iv.accel_mm_s2, iv.jerk_mm_s3);
        for _ in 0..2 {
            if self.v + self.a * self.a / (2.0 * jmax) >= c {
                return false;
            }
            // The approach is a braking from −v to −c mirrored.
            let mut b = shortest(-self.v, -self.a, -c, amax, jmax);
            for phase in b.phases.iter_mut() {
                phase.1 = -phase.1;
            }
            let at = self.s + b.distance(self.v, self.a);
            let (mut a_in, mut j_in, mut lowest) = (amax, jmax, f64::INFINITY);
            let mut i = i0;
            while i < self.win.end() && self.win.get(i).s0 <= at {
                let x = self.win.get(i);
                a_in = a_in.min(x.accel_mm_s2);
                j_in = j_in.min(x.jerk_mm_s3);
                lowest = lowest.min(self.win.ceiling(i));
                i += 1;
            }
            // Only a ceiling met by the end of the approach: reaching a later one early and
            // cruising to it would be slower than the braking boundary the greedy rides.
            if lowest < c * (1.0 - REL_EPS) || at >= self.path_end || self.win.get(q).s0 > at {
                return false;
            }
            if a_in < amax || j_in < jmax {
                (amax, jmax) = (a_in, j_in);
                continue;
            }
            // Where the ceiling keeps rising (out of a curve), settling on it would waste the
            // acceleration the greedy steps keep: only flat ceilings are approached.
            let here = self.locate(at, i0);
            if here >= self.win.end()
                || self.win.ceiling(here) > c * (1.0 + REL_EPS)
                || self.check_from((at, c, 0.0), here, 0.0, h, floor) != Verdict::Safe
            {
                return false;
            }
            self.continue_landing((b, at, c, false), h);
            return true;
        }
        false
    }

    /// Whether arriving at the start of interval `q` at its ceiling with zero acceleration
    /// leaves a safe step (holding the speed, or braking at the interval's jerk limit).
    fn arrival_is_safe(&self, q: usize, h: f64, floor: (f64, f64)) -> bool {
        let iv = self.win.get(q);
        let state = (iv.s0, self.win.ceiling(q), 0.0);
        [0.0, -iv.jerk_mm_s3]
            .into_iter()
            .any(|j| self.check_from(state, q, j, h, floor) == Verdict::Safe)
    }

    /// Motion left at or past the end of the window without a landing to follow: a hairline
    /// (at most [`HAIRLINE_MM_S`] and [`HAIRLINE_MM_S2`]) ends at rest where it is; anything
    /// more brakes to rest as fast as the limits allow (as a hold does).
    fn settle_past_end(&mut self) {
        self.stats.steps += 1;
        if self.v.abs() <= HAIRLINE_MM_S && self.a.abs() <= HAIRLINE_MM_S2 {
            self.close_at_rest();
        } else {
            self.brake_to_rest();
        }
    }

    /// At rest with a stop (a stop junction, or the end of a finished program or before a
    /// stop) at most [`SHORT_MOVE_MM`] ahead: moves there at once with the time-optimal
    /// rest-to-rest profile under the jerk limit (jerk `+J, −J, −J, +J` for `τ` each, covering
    /// `2Jτ³`), landing on the stop exactly. False when there is no such stop, or the profile
    /// would break a ceiling or an acceleration limit on the way (then the steps take it).
    fn short_move(&mut self) -> bool {
        let reach = self.s + SHORT_MOVE_MM;
        let mut at = None;
        let (mut amin, mut jmin, mut cmin) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        let mut i = self.cur_iv;
        while i < self.win.end() && self.win.get(i).s0 <= reach {
            let iv = self.win.get(i);
            if iv.s0 > self.s && iv.is_stop() {
                at = Some(iv.s0);
                break;
            }
            amin = amin.min(iv.accel_mm_s2);
            jmin = jmin.min(iv.jerk_mm_s3);
            cmin = cmin.min(self.win.ceiling(i));
            i += 1;
        }
        let stop_at_end = self.finished || self.stop_at_end;
        let at = match at {
            Some(at) => at,
            None if stop_at_end && self.path_end <= reach => self.path_end,
            None => return false,
        };
        let d = at - self.s;
        if !(d > 0.0 && jmin.is_finite() && jmin > 0.0) {
            return false;
        }
        let tau = libm::cbrt(d / (2.0 * jmin));
        if jmin * tau > amin || jmin * tau * tau > cmin {
            return false;
        }
        self.stats.steps += 1;
        self.stats.binding.stop_s += 4.0 * tau;
        for (j, dur) in [(jmin, tau), (-jmin, 2.0 * tau), (jmin, tau)] {
            self.advance(j, dur, true);
        }
        self.s = at;
        self.close_at_rest();
        self.stats.stops += 1;
        true
    }

    /// No jerk is safe and the next stop ahead (a stop junction, or the end of a finished
    /// program or before a stop) leaves no room for a recovery to the current ceiling first
    /// (the braking to the ceiling and from there to rest needs more than the distance left,
    /// as after an override cut during the braking for the stop, or when the braking to the
    /// stop ends within the period): follows the braking that lands on the stop exactly. The
    /// stop is a position the path must not pass; the ceiling is met on the way down. False
    /// when there is no such stop, the landing is not feasible, or it would pass a geometric
    /// ceiling faster than it allows (then [`Planner::recover`] takes the step).
    fn land_on_stop(&mut self, i0: usize, h: f64) -> bool {
        let (v, a) = (self.v, self.a);
        let c = self.win.ceiling(i0).min(v);
        // Distance of the braking to the ceiling and from there to rest, within budgets.
        let via_ceiling = |ra: f64, rj: f64| {
            brake_distance(v, a, c, ra, rj) + brake_distance(c, 0.0, 0.0, ra, rj)
        };
        let (mut ra, mut rj, mut geometric) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        let mut at = None;
        let mut i = i0;
        while i < self.win.end() {
            let iv = self.win.get(i);
            if iv.s0 > self.s && iv.is_stop() {
                at = Some(iv.s0);
                break;
            }
            // A stop beyond the braking to the ceiling and on to rest leaves that room.
            if ra.is_finite()
                && rj.is_finite()
                && iv.s0 - self.s > via_ceiling(ra, rj) + c * h + 1e-9
            {
                return false;
            }
            ra = ra.min(iv.accel_mm_s2);
            rj = rj.min(iv.jerk_mm_s3);
            geometric = geometric.min(iv.geometric_mm_s);
            i += 1;
        }
        let at = match at {
            Some(at) => at,
            None if self.finished || self.stop_at_end => self.path_end,
            None => return false,
        };
        if !(ra.is_finite() && rj.is_finite()) {
            return false;
        }
        let d = at - self.s;
        if via_ceiling(ra, rj) <= d - (c * h + 1e-9) {
            return false;
        }
        let peak = if a > 0.0 { v + a * a / (2.0 * rj) } else { v };
        if geometric < peak * (1.0 - REL_EPS) {
            return false;
        }
        let Some(b) = landing(v, a, 0.0, d, ra, rj) else {
            return false;
        };
        self.continue_landing((b, at, 0.0, true), h);
        true
    }

    /// Follows an active braking for one period (to its end when it ends within it).
    fn continue_landing(&mut self, active: (Brake, f64, f64, bool), h: f64) {
        let (mut b, at, target, stop) = active;
        if b.duration() <= h {
            self.run_brake(&b, Some(at), target, stop);
            if stop {
                self.stats.stops += 1;
            }
            return;
        }
        let mut left = h;
        for phase in b.phases.iter_mut() {
            let run = phase.0.min(left);
            if run > 0.0 {
                self.advance(phase.1, run, false);
                left -= run;
                phase.0 -= run;
            }
        }
        self.landing = Some((b, at, target, stop));
    }

    /// No jerk is safe (the override was cut, the window changed under a running plan, or the
    /// discrete steps fell off a braking boundary by a hair): brake towards the current
    /// ceiling at the limits, or, below it with a braking constraint ahead (`ahead`: its
    /// target speed and braking budgets), follow the shortest braking to that speed, never
    /// reversing.
    fn recover(&mut self, h: f64, ahead: Option<(f64, (f64, f64))>) {
        let iv = *self.win.get(self.cur_iv);
        let c = self.win.ceiling(self.cur_iv);
        let (amax, jmax) = (iv.accel_mm_s2, iv.jerk_mm_s3);
        if self.a.abs() <= jmax * h * 1e-9 {
            self.a = 0.0;
        }
        let overspeed = self.v > c * (1.0 + 1e-6);
        let braking = overspeed && brake_distance(self.v, self.a, c, amax, jmax) > 0.0;
        if braking && self.v > c * (1.0 + 1e-3) {
            // Well above the ceiling (an override cut): commit to the shortest braking to it
            // (or below it, see `cut_braking`), followed exactly.
            if let Some((b, at, target)) = self.cut_braking(c, (amax, jmax), h) {
                self.continue_landing((b, at, target, false), h);
                return;
            }
        }
        if let (false, Some((target, (ra, rj)))) = (braking, ahead) {
            // Missed by a hair: the shortest braking to the constraint's speed overshoots its
            // position by as little as possible and ends with zero acceleration, where giving
            // up the deceleration would overshoot by far more. Where arriving at that speed
            // would leave no safe step (the first interval of a corner blend, whose next
            // ceilings fall faster than a braking can follow), the braking goes on to the
            // highest lower speed whose arrival is safe, within the budgets of all it crosses.
            // (A stop keeps its braking: it must not be passed.)
            let (ra, rj) = (ra.min(amax), rj.min(jmax));
            if brake_distance(self.v, self.a, target, ra, rj) > 0.0 {
                let safe = (target > 0.0)
                    .then(|| self.safe_braking(target, (ra, rj), h, |_, _| true))
                    .flatten()
                    .and_then(|(_, safe)| safe);
                let (b, at, target) = safe.unwrap_or_else(|| {
                    let b = shortest(self.v, self.a, target, ra, rj);
                    (b, self.s + b.distance(self.v, self.a), target)
                });
                self.continue_landing((b, at, target, target == 0.0), h);
                return;
            }
        }
        let (j, dur) = if braking {
            let b = shortest(self.v, self.a, c, amax, jmax);
            let first = b
                .phases
                .iter()
                .find(|p| p.0 > 0.0)
                .copied()
                .unwrap_or((h, 0.0));
            (first.1, first.0.clamp(h / 64.0, h))
        } else if self.a != 0.0 {
            // Take the acceleration out, as fast as the jerk limit allows.
            let j = -self.a.signum() * jmax;
            (j, (self.a.abs() / jmax).clamp(h / 64.0, h))
        } else {
            (-jmax, h)
        };
        // Never reverse: stop the step where the speed would reach zero.
        let (v, a) = (self.v, self.a);
        let speed = |t: f64| v + t * (a + t * j / 2.0);
        let dur = if speed(dur) < 0.0 {
            let (mut lo, mut hi) = (0.0, dur);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if speed(mid) < 0.0 { hi = mid } else { lo = mid }
            }
            lo
        } else {
            dur
        };
        if dur > 0.0 {
            self.advance(j, dur, false);
        }
        if self.v <= 1e-9 && self.a <= 0.0 {
            self.close_at_rest();
        }
    }

    /// After an override cut to ceiling `c` (mm/s): the braking to commit to within the
    /// budgets `(ra, rj)` and those of all it crosses, with where it ends (mm) and the speed
    /// there (mm/s). That is the shortest braking to `c`, or, where arriving at `c` with zero
    /// acceleration would leave no safe step (a corner blend just after: its lower ceilings
    /// could no longer be met), the one to the highest lower speed whose arrival is safe. A
    /// braking that would pass a ceiling below `c` on the way is not committed to (`None`).
    fn cut_braking(&self, c: f64, budgets: (f64, f64), h: f64) -> Option<Committed> {
        let clear = |_: &Brake, at: f64| self.lowest_ceiling_until(self.cur_iv + 1, at) >= c;
        if let Some((_, Some(safe))) = self.safe_braking(c, budgets, h, clear) {
            return Some(safe);
        }
        // A lower ceiling comes first (a corner blend just after the cut, whose ceiling the
        // cut left as it was): brake for the lowest one the braking would pass instead, as
        // the plan before the cut could, within the budgets of all it crosses.
        let mut target = c;
        for _ in 0..MAX_CUT_TARGETS {
            let b = self.braking_within(target, budgets);
            let lower =
                self.lowest_ceiling_until(self.cur_iv + 1, self.s + b.distance(self.v, self.a));
            if lower >= target {
                break;
            }
            target = lower;
            let clear =
                |_: &Brake, at: f64| self.lowest_ceiling_until(self.cur_iv + 1, at) >= target;
            if let Some((_, Some(safe))) = self.safe_braking(target, budgets, h, clear) {
                return Some(safe);
            }
        }
        // No braking within all the budgets arrives safe: the shortest one at the budgets
        // where the cut came.
        let b = shortest(self.v, self.a, c, budgets.0, budgets.1);
        let at = self.s + b.distance(self.v, self.a);
        clear(&b, at).then_some((b, at, c))
    }

    /// The braking to `target` (mm/s) within the budgets `(ra, rj)` and those of all it
    /// crosses, with where it ends (mm) and `target`, if it does end there and `clear` accepts
    /// it (given where it ends); and the braking to the highest speed at most `target`
    /// (bisection) that does, and whose arrival, with zero acceleration, is safe, if any (the
    /// first one when its arrival is).
    fn safe_braking(
        &self,
        target: f64,
        budgets: (f64, f64),
        h: f64,
        clear: impl Fn(&Brake, f64) -> bool,
    ) -> Option<(Committed, Option<Committed>)> {
        let braking = |speed: f64| {
            let b = self.braking_within(speed, budgets);
            let at = self.s + b.distance(self.v, self.a);
            (b.ends_at(self.v, self.a, speed) && clear(&b, at)).then_some((b, at, speed))
        };
        let first = braking(target)?;
        if self.arrival_at_is_safe(first.1, target, h) {
            return Some((first, Some(first)));
        }
        let (mut lo, mut hi, mut best) = (0.0, target, None);
        for _ in 0..SAFE_TARGET_STEPS {
            let mid = 0.5 * (lo + hi);
            match braking(mid) {
                Some(found) if self.arrival_at_is_safe(found.1, mid, h) => {
                    best = Some(found);
                    lo = mid;
                }
                _ => hi = mid,
            }
        }
        Some((first, best))
    }

    /// Whether arriving at path position `at` (mm) at `speed` (mm/s) with zero acceleration
    /// leaves a safe step (holding the speed, or braking at the interval's jerk limit).
    fn arrival_at_is_safe(&self, at: f64, speed: f64, h: f64) -> bool {
        let i = self.locate(at, self.cur_iv);
        if i >= self.win.end() {
            return false;
        }
        let floor = self.win.min_budget();
        [0.0, -self.win.get(i).jerk_mm_s3]
            .into_iter()
            .any(|j| self.check_from((at, speed, 0.0), i, j, h, floor) == Verdict::Safe)
    }

    /// The shortest braking from the current state to `target` (mm/s) within the budgets
    /// `(ra, rj)` (mm/s², mm/s³) and those of every interval it crosses (the smallest of the
    /// window where that does not settle), for a braking that is followed to its end.
    fn braking_within(&self, target: f64, budgets: (f64, f64)) -> Brake {
        let (v, a) = (self.v, self.a);
        self.settled_braking(
            budgets,
            |end| self.budgets_until(end),
            |ra, rj| shortest(v, a, target, ra, rj),
        )
    }

    /// The braking `make(acceleration mm/s², jerk mm/s³)` builds from the current state within
    /// the smallest budgets of what it crosses: from `start`, lowered to `crossed(end)` (the
    /// budgets of the path up to where the braking ends, mm) until they hold, for at most
    /// [`SETTLE_ROUNDS`] rounds, else with the window's smallest budgets too.
    fn settled_braking(
        &self,
        start: (f64, f64),
        crossed: impl Fn(f64) -> (f64, f64),
        make: impl Fn(f64, f64) -> Brake,
    ) -> Brake {
        let (mut ra, mut rj) = start;
        for _ in 0..SETTLE_ROUNDS {
            let b = make(ra, rj);
            let (ca, cj) = crossed(self.s + b.distance(self.v, self.a));
            if ca >= ra && cj >= rj {
                return b;
            }
            (ra, rj) = (ra.min(ca), rj.min(cj));
        }
        let (wa, wj) = self.win.min_budget();
        make(ra.min(wa), rj.min(wj))
    }

    /// Smallest tangential budgets (acceleration mm/s², jerk mm/s³) of the intervals from the
    /// current one up to path position `end` (mm).
    fn budgets_until(&self, end: f64) -> (f64, f64) {
        let (mut ra, mut rj) = (f64::INFINITY, f64::INFINITY);
        let mut i = self.cur_iv;
        while i < self.win.end() && self.win.get(i).s0 <= end {
            let iv = self.win.get(i);
            ra = ra.min(iv.accel_mm_s2);
            rj = rj.min(iv.jerk_mm_s3);
            i += 1;
        }
        (ra, rj)
    }

    /// The highest safe jerk in `[lo, hi]` to the resolution `(hi − lo)·2^-BISECTION_STEPS`,
    /// with the verdict just above it (`top`, the verdict at `hi`, when nothing between
    /// fails); `None` when no jerk in the range is safe. The search starts from the jerk the
    /// previous step chose, which the boundary rarely leaves by much: it brackets the boundary
    /// by steps growing from the resolution times [`WARM_START_STEPS`], then bisects.
    fn highest_safe(
        &mut self,
        lo: f64,
        hi: f64,
        top: Verdict,
        h: f64,
        floor: (f64, f64),
    ) -> Option<(f64, Verdict)> {
        let resolution = (hi - lo) * libm::ldexp(1.0, -(BISECTION_STEPS as i32));
        // The constraint that binds at the top usually binds at the answer too: find where
        // it stops holding (cheap: one constraint, few evaluations), then confirm with full
        // checks. Another constraint binding first narrows the range.
        let (mut hi, mut top) = (hi, top);
        for _ in 0..MAX_ROOT_TRIES {
            let Some(target) = self.search_target(top) else {
                break;
            };
            let overrun = |j: f64| -self.target_slack(target, j, h);
            let Some((jl, ju)) = crate::root::sign_change(overrun, lo, hi, resolution) else {
                break;
            };
            // One resolution below the boundary, as bisection lands on average half of one:
            // a step exactly on a braking boundary leaves rounding no room, and the next
            // step finds no safe jerk (thirty times more recovery steps on the dense sample).
            let jl = jl.min(ju - resolution).max(lo);
            match self.check(jl, h, floor) {
                Verdict::Safe => {
                    let why = if ju == hi {
                        top
                    } else {
                        self.check(ju, h, floor)
                    };
                    if why != Verdict::Safe {
                        self.last_jerk = jl;
                        return Some((jl, why));
                    }
                    // The full check disagrees with the constraint alone (the chain differs
                    // between the two): search from the safe end.
                    self.last_jerk = ju;
                    break;
                }
                v => (hi, top) = (jl, v),
            }
        }
        let guess = if hi - lo > 2.0 * resolution {
            self.last_jerk.clamp(lo + resolution, hi - resolution)
        } else {
            lo
        };
        let (mut safe, mut unsafe_, mut why) = (lo, hi, top);
        let mut bracketed = false;
        if guess > lo && guess < hi {
            let mut step = resolution * WARM_START_STEPS;
            match self.check(guess, h, floor) {
                Verdict::Safe => {
                    safe = guess;
                    loop {
                        let probe = safe + step;
                        if probe >= hi {
                            break;
                        }
                        match self.check(probe, h, floor) {
                            Verdict::Safe => safe = probe,
                            v => {
                                (unsafe_, why) = (probe, v);
                                break;
                            }
                        }
                        step *= 2.0;
                    }
                    bracketed = true;
                }
                v => {
                    (unsafe_, why) = (guess, v);
                    loop {
                        let probe = (unsafe_ - step).max(lo);
                        match self.check(probe, h, floor) {
                            Verdict::Safe => {
                                safe = probe;
                                bracketed = true;
                                break;
                            }
                            v if probe > lo => (unsafe_, why) = (probe, v),
                            _ => break,
                        }
                        step *= 2.0;
                    }
                    // Braking as hard as the range allows is common: settle it at once.
                    if bracketed && safe == lo && unsafe_ - lo > resolution {
                        match self.check(lo + resolution, h, floor) {
                            Verdict::Safe => safe = lo + resolution,
                            v => (unsafe_, why) = (lo + resolution, v),
                        }
                    }
                }
            }
        }
        if !bracketed {
            // Nothing safe at or below the guess: the safe set, if any, lies above it.
            (unsafe_, why) = (hi, top);
            safe = self.lowest_safe(lo, hi, h, floor)?;
        }
        while unsafe_ - safe > resolution {
            let mid = 0.5 * (safe + unsafe_);
            match self.check(mid, h, floor) {
                Verdict::Safe => safe = mid,
                v => (unsafe_, why) = (mid, v),
            }
        }
        self.last_jerk = safe;
        Some((safe, why))
    }

    /// What a verdict reports as binding, for the jerk search to solve; `None` for verdicts
    /// without a continuous measure (limits, a crossed stop).
    fn search_target(&self, v: Verdict) -> Option<Target> {
        let (speed, (ra, rj), at) = match v {
            Verdict::Ceiling(q, b) => (self.win.ceiling(q), b, self.win.get(q).s0),
            Verdict::Stop(at, _, b) => (0.0, b, at),
            _ => return None,
        };
        if ra.is_finite() && rj.is_finite() {
            Some(Target::Braking { at, speed, ra, rj })
        } else if speed > 0.0 {
            Some(Target::Ceiling(speed * (1.0 + REL_EPS) + 1e-12))
        } else {
            None
        }
    }

    /// How far (mm for a braking, mm/s for a ceiling) a step of jerk `j` for `h` seconds stays
    /// inside `target`, by the same rules as [`Planner::check_from`]: negative outside.
    fn target_slack(&self, target: Target, j: f64, h: f64) -> f64 {
        let (s1, v1, a1, v_hi) = step_end((self.s, self.v, self.a), j, h);
        let (room, need) = match target {
            Target::Braking { at, speed, ra, rj } => (
                (at - s1 - (speed * h + 1e-9)).max(0.0),
                brake_distance(v1, a1, speed, ra, rj),
            ),
            Target::Ceiling(limit) if a1 > 0.0 => {
                let i = self.locate(s1, self.cur_iv);
                let jr = if i < self.win.end() {
                    self.ramp_jerk(i)
                } else {
                    f64::INFINITY
                };
                (limit, v_hi.max(v1 + a1 * a1 / (2.0 * jr)))
            }
            Target::Ceiling(limit) => (limit, v_hi),
        };
        if need > room {
            -(need - room).max(f64::MIN_POSITIVE)
        } else {
            room - need
        }
    }

    /// A safe jerk in `[lo, hi]` to bisect up from: `lo` itself, else the highest safe one of
    /// a few probes (the safe set is an interval, but not always at the bottom of the range).
    fn lowest_safe(&self, lo: f64, hi: f64, h: f64, floor: (f64, f64)) -> Option<f64> {
        if self.check(lo, h, floor) == Verdict::Safe {
            return Some(lo);
        }
        const PROBES: usize = 16;
        (1..PROBES)
            .rev()
            .map(|k| lo + (hi - lo) * k as f64 / PROBES as f64)
            .find(|&j| self.check(j, h, floor) == Verdict::Safe)
    }

    /// Tangential acceleration and jerk limits for a step from the current state.
    fn step_limits(&self, h: f64) -> (f64, f64) {
        let reach = self.s + h * (self.v + h * (self.a.abs() + h * 1e7));
        let mut i = self.cur_iv;
        let mut a = f64::INFINITY;
        let mut j = f64::INFINITY;
        while i < self.win.end() {
            let iv = self.win.get(i);
            a = a.min(iv.accel_mm_s2);
            j = j.min(iv.jerk_mm_s3);
            if iv.s1 > reach {
                break;
            }
            i += 1;
        }
        (a, j)
    }

    /// Whether the state after a step of jerk `j` for `h` seconds is safe.
    fn check(&self, j: f64, h: f64, floor: (f64, f64)) -> Verdict {
        self.check_from((self.s, self.v, self.a), self.cur_iv, j, h, floor)
    }

    /// Whether the state after a step of jerk `j` for `h` seconds from `(s0, v0, a0)` (path
    /// position mm, speed mm/s, acceleration mm/s², in interval `from`) is safe.
    fn check_from(
        &self,
        (s0, v0, a0): (f64, f64, f64),
        from: usize,
        j: f64,
        h: f64,
        floor: (f64, f64),
    ) -> Verdict {
        let (s1, v1, a1, v_hi) = step_end((s0, v0, a0), j, h);
        if v1 < -1e-9 {
            return Verdict::Limit;
        }
        let end = self.win.end();
        let mut i = from;
        loop {
            if i >= end {
                return Verdict::Stop(
                    self.path_end,
                    !self.finished,
                    (f64::INFINITY, f64::INFINITY),
                );
            }
            let iv = self.win.get(i);
            if iv.s0 > s1 {
                break;
            }
            let c = self.win.ceiling(i);
            if v_hi > c * (1.0 + REL_EPS) + 1e-12 {
                return if c == 0.0 {
                    Verdict::Stop(iv.s0, false, (f64::INFINITY, f64::INFINITY))
                } else {
                    Verdict::Ceiling(i, (f64::INFINITY, f64::INFINITY))
                };
            }
            if j.abs() > iv.jerk_mm_s3 * (1.0 + REL_EPS)
                || a0.abs().max(a1.abs()) > iv.accel_mm_s2 * (1.0 + REL_EPS)
            {
                return Verdict::Limit;
            }
            if s1 < iv.s1 {
                break;
            }
            i += 1;
        }
        // Interval i holds s1.
        let jr = self.ramp_jerk(i);
        if !self.accel_can_drop(i, s1, v1, a1, jr, h) {
            return Verdict::Limit;
        }
        if a1 > 0.0 && v1 + a1 * a1 / (2.0 * jr) > self.win.ceiling(i) * (1.0 + REL_EPS) + 1e-12 {
            return Verdict::Ceiling(i, (f64::INFINITY, f64::INFINITY));
        }
        if a1 < 0.0 && v1 < a1 * a1 / (2.0 * jr) * (1.0 - REL_EPS) - 1e-12 {
            return Verdict::Limit;
        }
        // Beyond this distance nothing can bind: no braking to any target takes longer with
        // the smallest budgets of the window.
        let prune = stop_bound(v1, a1, floor);
        // Braking must fit one period at the target speed early: the steps are discrete, and
        // the last moments of a continuous braking can be shorter than a period.
        let margin = |c: f64| c * h + 1e-9;
        let (mut ra, mut rj) = self.win.range_budget(i);
        let mut q = self.win.next_lower(i);
        // Whether the member before q (when q is not the first) dominates q.
        let mut skip = false;
        let mut prev = i;
        // The end's dominance by the last member assumes that member is reached with zero
        // acceleration: true when the acceleration `a1` can be ramped out (at the jerk limit
        // up to the member) before it. (Accelerating out of a near-cusp into a member whose
        // range ends in a lower jerk budget, the braking for the end overran it by 0.39 mm.)
        let ramp_out = |j: f64| {
            if a1 <= 0.0 || !j.is_finite() {
                return 0.0;
            }
            let tau = a1 / j;
            tau * (v1 + tau * (a1 / 2.0 - tau * j / 6.0))
        };
        // The ramp-out jerk at `prev`.
        let mut prev_rj = f64::INFINITY;
        // The chain holds only the intervals not above interval i's ceiling, but a braking
        // first ramps `a1` out at the smallest jerk on the way to its target, and the speed
        // keeps rising meanwhile: it must stay under the lowest ceiling it reaches, which is
        // the lowest one between i and the first member until it reaches that member, then
        // the ceiling of the last member it reaches ([`Planner::ramp_overshoot`]; `ramp`: its
        // state). The ramp-out at jerk `rj` tops out at `v1 + half_a2 / rj`, mm/s.
        let mut ramp = (f64::NAN, END, q);
        let half_a2 = 0.5 * a1 * a1;
        let above = |c: f64| c * (1.0 + REL_EPS) + 1e-12;
        // Below the ceiling of the member before the one checked (of i for the first), that
        // lowest ceiling never falls: `lowest` (with the slack) settles most checks at once.
        let mut lowest = above(self.win.ceiling(i));
        while q != END {
            let qi = self.win.get(q);
            let d = qi.s0 - s1;
            if d - v1 * h - 1e-9 >= prune {
                return Verdict::Safe;
            }
            let c = self.win.ceiling(q);
            // The ramp-out may reach into q: its jerk limit counts too.
            let rjq = rj.min(qi.jerk_mm_s3);
            if !skip
                && a1 > 0.0
                && half_a2 > (lowest - v1) * rjq
                && let Some(verdict) = self.ramp_overshoot(i, (s1, v1, a1), rjq, q, &mut ramp)
            {
                return verdict;
            }
            if !skip && brake_distance(v1, a1, c, ra, rjq) > (d - margin(c)).max(0.0) {
                return if c == 0.0 {
                    Verdict::Stop(qi.s0, false, (ra, rjq))
                } else {
                    Verdict::Ceiling(q, (ra, rjq))
                };
            }
            let (qa, qj) = self.win.range_budget(q);
            ra = ra.min(qa);
            rj = rj.min(qj);
            prev_rj = rjq;
            skip = self.win.dominates_next(q);
            prev = q;
            lowest = above(c);
            q = self.win.next_lower(q);
        }
        if a1 > 0.0
            && half_a2 > (lowest - v1) * rj
            && let Some(verdict) = self.ramp_overshoot(i, (s1, v1, a1), rj, END, &mut ramp)
        {
            return verdict;
        }
        let d = self.path_end - s1;
        let prev_flat = || {
            let c = self.win.ceiling(prev);
            ramp_out(prev_rj) <= (self.win.get(prev).s0 - s1 - margin(c)).max(0.0)
        };
        if prev != i && prev_flat() {
            // The last member dominates the end of the window when braking from its ceiling
            // fits in the distance to the end.
            let pi = self.win.get(prev);
            let (pa, pj) = self.win.range_budget(prev);
            let gap = self.path_end - pi.s0;
            if brake_distance(self.win.ceiling(prev), 0.0, 0.0, pa, pj) <= gap {
                return Verdict::Safe;
            }
        }
        if brake_distance(v1, a1, 0.0, ra, rj) > (d - margin(0.0)).max(0.0) {
            return Verdict::Stop(self.path_end, !self.finished, (ra, rj));
        }
        Verdict::Safe
    }

    /// The rare part of [`Planner::check_from`]'s ramp-out check, kept out of its loop: from
    /// `(s1, v1, a1)` in interval `i`, the verdict when ramping `a1` out at jerk `rj` rises
    /// above the lowest ceiling it reaches before member `until`; `ramp` carries (the lowest
    /// ceiling reached so far, NaN before the first call; the member it belongs to, END for
    /// the lowest one between i and the first member; the first member not reached yet).
    #[cold]
    #[inline(never)]
    fn ramp_overshoot(
        &self,
        i: usize,
        (s1, v1, a1): (f64, f64, f64),
        rj: f64,
        until: usize,
        ramp: &mut (f64, usize, usize),
    ) -> Option<Verdict> {
        let (cap, cap_member, reached) = ramp;
        if cap.is_nan() {
            *cap = self.win.between_ceiling(i);
        }
        let top = v1 + 0.5 * a1 * a1 / rj;
        let reach = s1 + a1 / rj * top;
        while *reached != until && *reached != END && self.win.get(*reached).s0 < reach {
            *cap = cap.min(self.win.ceiling(*reached));
            *cap_member = *reached;
            *reached = self.win.next_lower(*reached);
        }
        if top <= *cap * (1.0 + REL_EPS) + 1e-12 {
            None
        } else if *cap_member == END {
            Some(Verdict::Limit)
        } else {
            Some(Verdict::Ceiling(
                *cap_member,
                (f64::INFINITY, f64::INFINITY),
            ))
        }
    }

    /// The jerk (mm/s³) an acceleration left at the end of a step in interval `i` is ramped
    /// out with: the smaller budget of `i` and the interval after it.
    fn ramp_jerk(&self, i: usize) -> f64 {
        let mut jr = self.win.get(i).jerk_mm_s3;
        if i + 1 < self.win.end() {
            jr = jr.min(self.win.get(i + 1).jerk_mm_s3);
        }
        jr
    }

    /// Whether |acceleration| `a1` at `s1` (speed `v1`, interval `i`) can be ramped down with
    /// the jerk of interval `i` to what the next interval can be entered with.
    fn accel_can_drop(&self, i: usize, s1: f64, v1: f64, a1: f64, jerk: f64, h: f64) -> bool {
        let mag = a1.abs();
        // The next step starts with `a1` and crosses every interval it reaches within one
        // period (intervals can be shorter than a period's travel, in tight blends): each
        // must admit |a1|, since a step's acceleration is checked at both of its ends.
        let reach = s1 + h * (v1 + h * (mag + h * jerk));
        let mut k = i + 1;
        while k < self.win.end() && self.win.get(k).s0 <= reach {
            if mag > self.win.get(k).accel_mm_s2 * (1.0 + REL_EPS) {
                return false;
            }
            k += 1;
        }
        let next = i + 1;
        if next >= self.win.end() {
            return true;
        }
        let allowed = self.win.accel_entry(next);
        if mag <= allowed {
            return true;
        }
        let gap = self.win.get(next).s0 - s1 - self.win.ceiling(next) * h;
        let tau = (mag - allowed) / jerk;
        let j = if a1 > 0.0 { -jerk } else { jerk };
        let dist = tau * (v1 + tau * (a1 / 2.0 + tau * j / 6.0));
        // One period of travel early (the steps are discrete), at the speed the next step can
        // reach: the next interval's ceiling can be far above it, and a margin at that speed
        // could pass one step and fail the next, with nothing safe left.
        let step_speed = (v1 + mag * h).min(self.win.ceiling(next));
        if dist <= self.win.get(next).s0 - s1 - step_speed * h {
            return true;
        }
        // Or brake to the next interval's ceiling, arriving with zero acceleration.
        let iv = self.win.get(i);
        let need = brake_distance(v1, a1, self.win.ceiling(next), iv.accel_mm_s2, jerk);
        need > 0.0 && need <= gap
    }

    /// Lowest ceiling from interval `i0` up to (not including) path position `at`.
    fn lowest_ceiling_until(&self, i0: usize, at: f64) -> f64 {
        let mut c = f64::INFINITY;
        let mut i = i0;
        while i < self.win.end() && self.win.get(i).s0 < at {
            c = c.min(self.win.ceiling(i));
            i += 1;
        }
        c
    }

    /// Brakes to rest as fast as the limits allow (feed hold), [`MAX_PIECE_S`] of the braking
    /// per step, so that a control request during the braking (resume, abort, override) acts
    /// as soon as elsewhere. The braking is chosen at its first step and followed to its end
    /// (an abort during it keeps it); the pieces are those of the braking in one go, split.
    fn brake_to_rest(&mut self) {
        let (mut b, lands) = match self.hold_brake.take() {
            Some(b) => b,
            None => self.hold_braking(),
        };
        if let Some(phase) = b.phases.iter_mut().find(|p| p.0 > 0.0) {
            // No sliver of a phase is left for a step of its own.
            let run = if phase.0 <= MAX_PIECE_S * (1.0 + 1e-9) {
                phase.0
            } else {
                MAX_PIECE_S
            };
            self.advance(phase.1, run, lands.is_some());
            phase.0 -= run;
        }
        if b.phases.iter().any(|p| p.0 > 0.0) {
            self.hold_brake = Some((b, lands));
            return;
        }
        self.a = 0.0;
        match lands {
            Some((at, speed)) if speed > 0.0 => {
                // On a lower ceiling: the braking to rest goes on from there, next step.
                (self.s, self.v) = (at, speed);
                self.flush_open();
            }
            _ => {
                if let Some((at, _)) = lands {
                    self.s = at;
                }
                self.close_at_rest();
            }
        }
    }

    /// The shortest braking to rest from the current state within the budgets of the
    /// intervals it crosses (the axis limits where they are infinite), or of the whole window
    /// should that not settle. When it would cross a ceiling too fast (an exact stop or a
    /// sharp corner: a point of ceiling 0; the end of the path; a junction cap, a curve), the
    /// braking that lands on the first such ceiling within the budgets up to it (the one the
    /// planner was following or would have followed), with where it lands.
    fn hold_braking(&self) -> (Brake, Option<(f64, f64)>) {
        let axis_min = |x: &[f64; 6]| {
            x.iter()
                .copied()
                .filter(|&v| v > 0.0)
                .fold(f64::INFINITY, f64::min)
        };
        let (axis_a, axis_j) = (
            axis_min(&self.m.limits.acceleration),
            axis_min(&self.m.limits.jerk),
        );
        let (s, v, a) = (self.s, self.v, self.a);
        let braking = |amin: f64, jmin: f64| {
            if a < 0.0 && v <= a * a / (2.0 * jmin) {
                // Already braking hard enough: ramp the deceleration out over the speed left.
                let tau = 2.0 * v / -a;
                Brake {
                    phases: [(tau, -a / tau.max(1e-300)), (0.0, 0.0), (0.0, 0.0)],
                }
            } else {
                shortest(v, a, 0.0, amin, jmin)
            }
        };
        let here = self.locate(s, self.cur_iv).max(self.win.base());
        // The budgets of the intervals from where the motion is up to path position `end`;
        // with a braking `b`, only up to the first ceiling it would cross too fast, and that
        // ceiling (position, speed).
        let budgets = |end: f64, b: Option<&Brake>| {
            let (mut ra, mut rj, mut hit) = (f64::INFINITY, f64::INFINITY, None);
            let mut i = here;
            while i < self.win.end() && self.win.get(i).s0 <= end {
                let iv = self.win.get(i);
                let c = self.win.ceiling(i);
                let too_fast = |b: &Brake| {
                    c < v
                        && iv.s0 >= s
                        && b.speed_after(v, a, iv.s0 - s) > c * (1.0 + REL_EPS) + 1e-9
                };
                if b.is_some_and(too_fast) {
                    hit = Some((iv.s0, c));
                    break;
                }
                ra = ra.min(iv.accel_mm_s2);
                rj = rj.min(iv.jerk_mm_s3);
                i += 1;
            }
            let finite = |x: f64, axis: f64| if x.is_finite() { x } else { axis };
            (finite(ra, axis_a), finite(rj, axis_j), hit)
        };
        // The braking never asks more deceleration than the weakest axis has.
        let crossed = |end: f64| {
            let (ra, rj, _) = budgets(end, None);
            (ra.min(axis_a), rj)
        };
        let b = self.settled_braking(crossed(s), crossed, braking);
        let end = s + b.distance(v, a);
        let (ra, rj, mut hit) = budgets(end, Some(&b));
        if hit.is_none() && end > self.path_end + 1e-9 {
            hit = Some((self.path_end, 0.0));
        }
        let Some((at, c)) = hit else {
            return (b, None);
        };
        match landing(v, a, c, at - s, ra, rj) {
            Some(l) => (l, Some((at, c))),
            None => (b, None),
        }
    }

    /// Runs a braking to its end; with `snap_to`, the end state is set exactly to that path
    /// position at speed `target` (a stop when `stop`) when the braking does end there (up to
    /// rounding: 1e-9 mm, 1e-6 relative speed). A braking that does not (a recovery can
    /// build one from a state whose deceleration overshoots its target while being ramped
    /// out) leaves the state where its pieces end, at rest if the speed is down to 1e-9 mm/s:
    /// snapping it would jump the speed (and the position, past the end of the path).
    fn run_brake(&mut self, b: &Brake, snap_to: Option<f64>, target: f64, stop: bool) {
        for &(tau, j) in &b.phases {
            if tau > 0.0 {
                self.advance(j, tau, snap_to.is_some());
            }
        }
        let exact = snap_to.is_none_or(|at| {
            (self.s - at).abs() <= 1e-9 && (self.v - target).abs() <= 1e-6 * target.max(1.0)
        });
        if snap_to.is_some() && !exact {
            if self.v <= 1e-9 {
                self.close_at_rest();
            } else {
                self.flush_open();
            }
            return;
        }
        self.a = 0.0;
        if let Some(at) = snap_to {
            self.s = at;
        }
        if stop || snap_to.is_none() {
            self.close_at_rest();
        } else {
            self.v = target;
            // The next piece starts from the exact state.
            self.flush_open();
        }
    }

    /// Comes to rest where the motion is (speed and acceleration zero): marks the open piece
    /// as ending at rest and ships it.
    fn close_at_rest(&mut self) {
        (self.v, self.a) = (0.0, 0.0);
        if let Some(mut p) = self.open.take() {
            let held = self.segs.iter().find(|h| Arc::ptr_eq(&h.seg, &p.segment));
            p.stops_at_end =
                held.is_some_and(|h| (self.s - h.s0 - p.segment.curve.length()).abs() <= 1e-9);
            self.out.push_back(p);
        }
    }

    fn flush_open(&mut self) {
        if let Some(p) = self.open.take() {
            self.out.push_back(p);
        }
    }

    /// A piece at rest for `dur` seconds.
    fn rest_for(&mut self, dur: f64) {
        self.flush_open();
        let k = self.cur_seg_at_rest();
        let held = &self.segs[k - self.seg_base];
        let local = (self.s - held.s0).clamp(0.0, held.seg.curve.length());
        self.out.push_back(Piece {
            segment: held.seg.clone(),
            t0_s: self.t,
            t1_s: self.t + dur,
            s0_mm: local,
            v0_mm_s: 0.0,
            a0_mm_s2: 0.0,
            jerk_mm_s3: 0.0,
            stops_at_end: (local - held.seg.curve.length()).abs() <= 1e-9,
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

    fn account(&mut self, why: Verdict, h: f64) {
        let b = &mut self.stats.binding;
        match why {
            Verdict::Safe | Verdict::Limit => b.free_s += h,
            Verdict::Stop(_, true, _) => {
                b.window_s += h;
                if !self.window_limited
                    && self.stats.window_limited_lines.len() < MAX_WINDOW_LIMITED_LINES
                {
                    let line = self.segs[self.cur_seg - self.seg_base].seg.line;
                    self.stats.window_limited_lines.push(line);
                }
                self.window_limited = true;
                return;
            }
            Verdict::Stop(_, false, _) => b.stop_s += h,
            Verdict::Ceiling(q, _) => {
                let iv: &Interval = self.win.get(q);
                if iv.length() == 0.0 {
                    b.junction_s += h
                } else if self.win.ceiling(q) < iv.geometric_mm_s {
                    b.feed_s += h
                } else {
                    b.geometry_s += h
                }
            }
        }
        self.window_limited = false;
    }

    /// Runs jerk `j` for `dur` seconds from the current state, emitting pieces split at
    /// segment ends, and updates the state from the pieces. With `landing`, an overshoot of
    /// a segment end by less than 1e-9 mm at the very end does not start the next segment.
    fn advance(&mut self, j: f64, dur: f64, landing: bool) {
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
                let (mut lo, mut hi) = (0.0, left);
                for _ in 0..64 {
                    let mid = 0.5 * (lo + hi);
                    if at(mid) < seg_end {
                        lo = mid
                    } else {
                        hi = mid
                    }
                }
                span = hi;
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
        let can_extend = self.open.as_ref().is_some_and(|p| {
            p.jerk_mm_s3 == j
                && Arc::ptr_eq(&p.segment, &seg)
                && p.t1_s == self.t
                && p.t1_s + span - p.t0_s <= MAX_PIECE_S
        });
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
            });
        }
        let p = self.open.as_ref().expect("open");
        let (s, v, a) = p.state_at(p.t1_s);
        self.t = p.t1_s;
        self.s = seg_s0 + s;
        self.v = v;
        self.a = a;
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

/// Upper bound on the distance (mm) of any braking from speed `v1` (mm/s) and acceleration `a1`
/// (mm/s²) to any lower speed with budgets (acceleration mm/s², jerk mm/s³), and on how far
/// [`Planner::ramp_overshoot`] looks for ceilings that ramping `a1` out reaches.
fn stop_bound(v1: f64, a1: f64, (a_max, j_max): (f64, f64)) -> f64 {
    let a_up = a1.max(0.0);
    let top = v1 + a_up * a_up / (2.0 * j_max);
    longest_braking(v1, a1, a_max, j_max).max(a_up / j_max * top)
}

/// The state after a step of jerk `j` (mm/s³) for `h` seconds from `(s0, v0, a0)` (mm, mm/s,
/// mm/s²): position, speed, acceleration, and the highest speed during the step.
fn step_end((s0, v0, a0): (f64, f64, f64), j: f64, h: f64) -> (f64, f64, f64, f64) {
    let s1 = s0 + h * (v0 + h * (a0 / 2.0 + h * j / 6.0));
    let v1 = v0 + h * (a0 + h * j / 2.0);
    let a1 = a0 + h * j;
    let mut v_hi = v0.max(v1);
    if a0 * a1 < 0.0 && j != 0.0 {
        let tau = -a0 / j;
        v_hi = v_hi.max(v0 + tau * (a0 + tau * j / 2.0));
    }
    (s1, v1, a1, v_hi)
}
