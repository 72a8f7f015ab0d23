//! Feed limits along the path: every segment becomes short intervals of arc length, each with
//! a speed ceiling and the tangential acceleration and jerk that its curvature leaves free.
//!
//! Along a curve with unit tangent `T = dC/ds`, curvature vector `K = d²C/ds²` and
//! `K' = d³C/ds³`, axis `i` sees velocity `T_i ṡ`, acceleration `T_i s̈ + K_i ṡ²` and jerk
//! `T_i s⃛ + 3 K_i ṡ s̈ + K'_i ṡ³`. Per interval (maxima of `|T_i|`, `|K_i|`, `|K'_i|` sampled
//! at both ends and three points between, with a 2 % margin, on intervals that turn by at
//! most [`MAX_TURN_RAD`]; at a knot each interval samples its own span's side; where `K_i`
//! changes between samples faster than their `|K'_i|` allow, the interval is halved):
//! - the speed ceiling keeps `|T_i| ṡ ≤ V_i`, `|K_i| ṡ² ≤ A_i (1 − ρ|T_i|)`,
//!   `|K'_i| ṡ³ ≤ J_i (1 − 2ρ)` and the chord error at the interpolation period within
//!   tolerance, with `ρ` = [`RESERVE`] so that some acceleration and jerk is always left for
//!   speed changes;
//! - the tangential acceleration limit is the largest `s̈` with `|T_i| s̈ + |K_i| c² ≤ A_i` and
//!   `3 |K_i| c s̈ + |K'_i| c³ ≤ (1 − ρ) J_i` at the interval's budget speed `c`;
//! - the tangential jerk limit is what is left: `|T_i| s⃛ ≤ J_i − |K'_i| c³ − 3 |K_i| c s̈`;
//! - where that leaves the jerk too little, the acceleration limit is held down for it, and
//!   only where no split keeps both shares is the ceiling lowered (the `share` module);
//! - on an arc, the budget speed and split are instead the ones that run the arc fastest from
//!   rest to rest at its feed (the `guide` module).
//!
//! Near a curvature step (a knot inside a curve, or a junction with the segment before or
//! after it), the acceleration step takes up to [`CURVATURE_STEP_SHARE`] of the sampled jerk,
//! so the intervals within three periods' travel of it have their budgets and ceiling
//! computed with what the step, at the fastest speed it can be crossed with, leaves of each
//! axis's jerk limit (see [`JunctionStep`] and [`curvature_step_cap`]).
//!
//! The budget speed is the ceiling with the feed at the highest override (200 %), so feed
//! override never invalidates a budget. Under BRISK the jerk limit is the acceleration limit
//! reached in one interpolation period, and jerk does not limit the speed.

use crate::limits::Limits;
use crate::path::Segment;
use alloc::vec::Vec;
use contour_gcode::command::{Dynamics, Feed};
use contour_geom::Derivs;
use guide::{Choice, arc_guide};
pub use share::MIN_SHARE;
use share::Shares;
pub use steps::{CURVATURE_STEP_SHARE, JunctionStep, curvature_step_cap};
use steps::{StepZone, step_zone, zone_half_width_mm};

mod guide;
mod share;
mod steps;

/// Share of the acceleration and jerk kept free for speed changes on curves.
pub const RESERVE: f64 = 0.1;
/// Longest interval on a curve, mm.
pub const MAX_INTERVAL_MM: f64 = 0.25;
/// Largest turn of the tangent inside one interval, radians.
pub const MAX_TURN_RAD: f64 = 0.05;
/// Most halvings of an interval that turns more than [`MAX_TURN_RAD`].
pub const MAX_HALVINGS: u32 = 40;
/// Most halvings of an interval whose curvature rate peaks between its samples.
pub const MAX_RATE_HALVINGS: u32 = 6;
/// Intervals shorter than this (mm) are not halved for their curvature rate.
pub const MIN_RATE_INTERVAL_MM: f64 = 1e-3;
/// Intervals shorter than this (mm) are not halved.
pub const MIN_INTERVAL_MM: f64 = 1e-9;
/// Highest feed override, as a factor.
pub const MAX_OVERRIDE: f64 = 2.0;
/// Acceleration and jerk factors per dynamics mode (DYNNORM, DYNPOS, DYNROUGH, DYNSEMIFIN,
/// DYNFINISH), applied to the axis limits of the blocks that run under that mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicsTable {
    /// `(acceleration factor, jerk factor)` in the order above.
    pub factors: [(f64, f64); 5],
}

impl Default for DynamicsTable {
    fn default() -> Self {
        DynamicsTable {
            factors: [(1.0, 1.0); 5],
        }
    }
}

impl DynamicsTable {
    /// The (acceleration, jerk) factors of `mode`.
    pub fn of(&self, mode: Dynamics) -> (f64, f64) {
        self.factors[mode.index()]
    }
}

/// What the planner needs to know about the machine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MachineLimits {
    /// Per-axis limits.
    pub limits: Limits,
    /// Dynamics-mode factors.
    pub dynamics: DynamicsTable,
    /// Interpolation period, s.
    pub period_s: f64,
    /// Chord tolerance for curved segments at the interpolation period, mm.
    pub chord_mm: f64,
}

/// A stretch of path with its limits. Zero-length intervals carry junction limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Start, mm of path (from the start of the program).
    pub s0: f64,
    /// End, mm of path.
    pub s1: f64,
    /// Ceiling from axes and geometry (no feed), mm/s.
    pub geometric_mm_s: f64,
    /// Programmed feed, mm/s (infinite for rapids, which override leaves alone).
    pub feed_mm_s: f64,
    /// True for G0.
    pub rapid: bool,
    /// Tangential acceleration limit, mm/s² (infinite on zero-length intervals).
    pub accel_mm_s2: f64,
    /// Tangential jerk limit, mm/s³ (infinite on zero-length intervals).
    pub jerk_mm_s3: f64,
    /// Highest speed the budgets hold for, mm/s.
    pub budget_mm_s: f64,
}

impl Interval {
    /// Length, mm.
    pub fn length(&self) -> f64 {
        self.s1 - self.s0
    }

    /// True for a point where the motion must stop (a zero-length interval of ceiling 0: an
    /// exact stop or a corner that is not blended).
    pub fn is_stop(&self) -> bool {
        self.length() == 0.0 && self.geometric_mm_s == 0.0
    }

    /// Speed ceiling under feed override `factor`, mm/s.
    pub fn ceiling(&self, factor: f64) -> f64 {
        if self.rapid {
            self.geometric_mm_s
        } else {
            self.geometric_mm_s.min(self.feed_mm_s * factor)
        }
    }
}

/// Why a segment cannot be planned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LimitError {
    /// An axis the machine does not have would move.
    MissingAxis,
    /// The limits leave no motion (zero or non-finite speed, acceleration or jerk).
    NoMotion,
    /// The segment's curve has a corner inside it (a knot of full multiplicity).
    CornerInsideCurve,
}

/// Per-axis maxima of `|T_i|`, `|K_i|`, `|K'_i|` and of the curvature over some stretch.
#[derive(Debug, Clone, Copy, Default)]
struct Maxima {
    t: [f64; 6],
    k: [f64; 6],
    k3: [f64; 6],
    kappa: f64,
}

impl Maxima {
    fn add(&mut self, d: &Derivs) {
        let mut kk = 0.0;
        for i in 0..6 {
            self.t[i] = self.t[i].max(d.d1[i].abs());
            self.k[i] = self.k[i].max(d.d2[i].abs());
            self.k3[i] = self.k3[i].max(d.d3[i].abs());
            kk += d.d2[i] * d.d2[i];
        }
        self.kappa = self.kappa.max(libm::sqrt(kk));
    }

    /// Raises `|T_i|` by what it can exceed its samples by between two of them `step_mm`
    /// apart: `T_i'' = K'_i`, so by at most `step² / 8 · max |K'_i|`.
    fn bound_tangent_between(&mut self, step_mm: f64) {
        for i in 0..6 {
            self.t[i] += step_mm * step_mm / 8.0 * self.k3[i];
        }
    }

    /// Raises `|K'_i|` to at least the rates at which `K_i` changes between neighbouring
    /// samples ([`curvature_rates`]), which `|K'_i|` reaches between them (mean value
    /// theorem).
    fn cover_curvature_rates(&mut self, rates: &CurvatureRates) {
        for pair in rates {
            for (k3, rate) in self.k3.iter_mut().zip(pair) {
                *k3 = k3.max(*rate);
            }
        }
    }

    fn widen(&mut self, factor: f64) {
        for i in 0..6 {
            self.k[i] *= factor;
            self.k3[i] *= factor;
        }
        self.kappa *= factor;
    }
}

/// The curvature steps at a segment's two junctions (under SOFT), if any.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SegmentEnds {
    /// The step at the junction with the segment before.
    pub entry: Option<JunctionStep>,
    /// The step at the junction with the segment after.
    pub exit: Option<JunctionStep>,
}

/// How fast the motion can be anywhere after the last point it stopped at: the tangential
/// acceleration `s̈ = a · T` is at most `|a| ≤ |A|` (the norm of the axis acceleration
/// limits), so `ṡ ≤ √(2 |A| (s − s_stop))` whatever the feed, its override or a hold. An
/// interval's budgets need only hold up to that speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reach {
    /// Path position of the last stop, mm.
    pub stop_mm: f64,
    /// The norm of the axis acceleration limits (under the largest dynamics factor), mm/s².
    pub accel_mm_s2: f64,
}

impl Reach {
    /// No bound: for a segment planned without the path before it.
    pub const UNBOUNDED: Reach = Reach {
        stop_mm: f64::NEG_INFINITY,
        accel_mm_s2: f64::INFINITY,
    };

    /// The bound after a stop at `stop_mm` on machine `m`.
    pub fn after_stop(stop_mm: f64, m: &MachineLimits) -> Reach {
        let factor = m.dynamics.factors.iter().fold(1.0, |f: f64, d| f.max(d.0));
        let norm = libm::sqrt(m.limits.acceleration.iter().map(|a| a * a).sum::<f64>());
        Reach {
            stop_mm,
            accel_mm_s2: REACH_MARGIN * factor * norm,
        }
    }

    /// The fastest the motion can be at path position `s_mm`, mm/s.
    pub fn speed_at(&self, s_mm: f64) -> f64 {
        libm::sqrt(2.0 * self.accel_mm_s2 * (s_mm - self.stop_mm).max(0.0))
    }
}

/// Margin on the acceleration of [`Reach`] over the axis limits (the verifier's tolerance
/// on them, and rounding).
const REACH_MARGIN: f64 = 1.01;

/// Which of a segment's intervals [`segment_intervals`] appends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// All of them, with the point caps of its knots.
    Whole,
    /// Those of its [`Tail`] only.
    Tail,
}

/// The end of a segment that a step at its exit can change: the intervals from the one that
/// holds the end's widest possible zone on. Those before it are the same whatever the exit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Tail {
    /// Index in the output of the tail's first interval.
    pub index: usize,
    /// The exit step given takes a measurable share of some axis's jerk: the tail's intervals
    /// differ from those computed without it.
    pub exit_zone: bool,
}

/// The intervals of `seg`, which starts at path position `s_start` (mm), appended to `out`:
/// all of them or its tail only (`part`), with the zones of the curvature steps at its
/// junctions (`ends`), and budgets that hold up to the speed the motion can `reach`.
pub fn segment_intervals(
    seg: &Segment,
    s_start: f64,
    m: &MachineLimits,
    ends: &SegmentEnds,
    reach: &Reach,
    part: Part,
    out: &mut Vec<Interval>,
) -> Result<Tail, LimitError> {
    let len = seg.curve.length();
    let (fa, fj) = m.dynamics.of(seg.modes.dynamics);
    let mut acc = m.limits.acceleration;
    let mut jerk = m.limits.jerk;
    for (a, j) in acc.iter_mut().zip(jerk.iter_mut()) {
        *a *= fa;
        *j *= fj;
    }
    let rapid = seg.feed == Feed::Rapid;
    let vel = if rapid {
        m.limits.rapid
    } else {
        m.limits.velocity
    };
    let feed = match seg.feed {
        Feed::Velocity(f) => f,
        Feed::Duration(t) => len / t,
        Feed::Rapid => f64::INFINITY,
    };
    let straight = seg.curve.piece_count() == 1
        && matches!(seg.curve.geometry(), contour_geom::Geometry::Line(_));
    let n = if straight {
        1
    } else {
        // Sample the curvature to choose the interval count.
        let mut kappa: f64 = 0.0;
        for k in 0..=16 {
            kappa = kappa.max(seg.curve.curvature_at_s(len * k as f64 / 16.0));
        }
        let by_len = libm::ceil(len / MAX_INTERVAL_MM);
        let by_turn = libm::ceil(1.5 * kappa * len / MAX_TURN_RAD);
        (by_len.max(by_turn).max(2.0) as usize).min(100_000)
    };
    // Curvature steps at knots inside the curve become point caps, and interval ends.
    let mut knots: Vec<(f64, f64)> = Vec::new();
    let mut zones: Vec<StepZone> = Vec::new();
    let top_mm_s = if rapid {
        f64::INFINITY
    } else {
        feed * MAX_OVERRIDE
    };
    // How far from a knot its two sides are evaluated, mm.
    let side_mm = 1e-9 * len.max(1.0);
    for piece in 1..seg.curve.piece_count() {
        let (s, _) = seg.curve.piece_s_range(piece);
        let (l, r) = (
            seg.curve.derivs_at_s(s - side_mm),
            seg.curve.derivs_at_s(s + side_mm),
        );
        let turn: f64 = l.d1.iter().zip(&r.d1).map(|(x, y)| x * y).sum();
        if turn < 1.0 - 1e-9 {
            return Err(LimitError::CornerInsideCurve);
        }
        let cap = curvature_step_cap(&l, &r, &jerk, &acc, seg.modes.soft, m.period_s);
        if cap.is_finite() && s > 0.0 && s < len {
            knots.push((s, cap));
            let speed = cap.min(top_mm_s);
            let zone = step_zone(s, (&l, &r), speed, len, (&acc, &jerk), m.period_s);
            if seg.modes.soft && zone.matters() {
                zones.push(zone);
            }
        }
    }
    // The junction steps' zones; no path speed exceeds the norm of the axis speed limits, so
    // every exit zone starts after `tail_from` (strictly: the break an exit zone adds then
    // never ends the window that holds `tail_from`, which starts the tail either way).
    let fastest_mm_s = top_mm_s.min(libm::sqrt(vel.iter().map(|v| v * v).sum::<f64>()));
    let widest_mm = zone_half_width_mm(fastest_mm_s, &acc, m.period_s);
    let tail_from = (len - 1.01 * widest_mm - 1e-9).max(0.0);
    let junction_zone = |step: &JunctionStep, s: f64| {
        let speed = step.cap_mm_s.min(fastest_mm_s);
        let sides = (&step.before, &step.after);
        let zone = step_zone(s, sides, speed, len, (&acc, &jerk), m.period_s);
        (seg.modes.soft && zone.matters()).then_some(zone)
    };
    zones.extend(ends.entry.and_then(|step| junction_zone(&step, 0.0)));
    let exit = ends.exit.and_then(|step| junction_zone(&step, len));
    zones.extend(exit);
    let mut breaks: Vec<f64> = (0..=n).map(|k| len * k as f64 / n as f64).collect();
    breaks[n] = len;
    for &(s, _) in &knots {
        breaks.push(s);
    }
    for z in &zones {
        breaks.extend([z.lo_mm, z.hi_mm]);
    }
    // Every knot span starts an interval: the third derivative of a spline (and with it the
    // jerk from the curvature rate) steps at knots, which sampling inside a longer interval
    // can miss.
    let piece_starts: Vec<f64> = (1..seg.curve.piece_count())
        .map(|piece| seg.curve.piece_s_range(piece).0)
        .collect();
    breaks.extend(&piece_starts);
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let is_arc = matches!(seg.curve.geometry(), contour_geom::Geometry::Arc(_));
    let choice = if is_arc && seg.modes.soft {
        arc_guide(seg, len, feed, rapid, (&vel, &acc, &jerk), m)
    } else {
        Choice::Floors
    };
    let mut knot = knots.iter().peekable();
    let mut prev = seg.curve.derivs_at_s(0.0);
    let mut tail_index = None;
    // Stretches still to emit, last first: (start, end, halvings so far).
    let mut pending: Vec<(f64, f64, u32)> = Vec::new();
    for w in breaks.windows(2) {
        let (a, b) = (w[0], w[1]);
        let in_tail = b > tail_from;
        if part == Part::Tail && !in_tail {
            continue;
        }
        let first_of_tail = in_tail && tail_index.is_none();
        while let Some(&&(s, cap)) = knot.peek() {
            if s > a {
                break;
            }
            // The caps before the tail are not part of it.
            if !(part == Part::Tail && first_of_tail) {
                out.push(point_cap(s_start + s, cap));
            }
            knot.next();
        }
        if first_of_tail {
            tail_index = Some(out.len());
            if part == Part::Tail {
                prev = seg.curve.derivs_at_s(a);
            }
        }
        pending.push((a, b, 0));
        while let Some((a, b, depth)) = pending.pop() {
            // At a knot the derivatives step: this interval ends with those of the span
            // before it, the next starts with those of the span after it.
            // (Intervals too short to hold a sample that close to their end keep the knot's:
            // the one before them has sampled the span a hair from it.)
            let at_knot = piece_starts.binary_search_by(|x| x.total_cmp(&b)).is_ok();
            let end_mm = if at_knot && b - a > 400.0 * side_mm {
                b - side_mm
            } else {
                b
            };
            let next = seg.curve.derivs_at_s(end_mm);
            let mut mx = Maxima::default();
            mx.add(&prev);
            mx.add(&next);
            if !straight {
                let inner_mm = [0.25, 0.5, 0.75].map(|f| a + f * (b - a));
                let inner = inner_mm.map(|s| seg.curve.derivs_at_s(s));
                // The tangent turns faster than the interval count assumed (near a vanishing
                // parametric speed the curvature peaks within micrometres): halve.
                let mut turn = 0.0;
                let mut t = &prev.d1;
                for d in inner.iter().chain([&next]) {
                    turn += angle(t, &d.d1);
                    t = &d.d1;
                }
                let samples = [&prev, &inner[0], &inner[1], &inner[2], &next];
                let positions = [a, inner_mm[0], inner_mm[1], inner_mm[2], end_mm];
                let rates = curvature_rates(&samples, &positions);
                let unresolved = depth < MAX_RATE_HALVINGS
                    && b - a > MIN_RATE_INTERVAL_MM
                    && curvature_rate_unresolved(&samples, &rates);
                if (turn > MAX_TURN_RAD || unresolved)
                    && depth < MAX_HALVINGS
                    && b - a > MIN_INTERVAL_MM
                {
                    let m = 0.5 * (a + b);
                    pending.push((m, b, depth + 1));
                    pending.push((a, m, depth + 1));
                    continue;
                }
                for d in &inner {
                    mx.add(d);
                }
                mx.cover_curvature_rates(&rates);
                mx.widen(1.02);
                mx.bound_tangent_between((b - a) / 4.0);
            }
            prev = if end_mm < b {
                seg.curve.derivs_at_s(b + side_mm)
            } else {
                next
            };
            let mid = 0.5 * (a + b);
            let mut kept = jerk;
            for z in zones.iter().filter(|z| z.covers(mid)) {
                for i in 0..6 {
                    kept[i] = kept[i].min(jerk[i] * z.keep[i]);
                }
            }
            out.push(interval(
                s_start + a,
                s_start + b,
                &mx,
                feed,
                reach.speed_at(s_start + b),
                rapid,
                &vel,
                &acc,
                &kept,
                seg.modes.soft,
                m,
                choice,
            )?);
        }
    }
    Ok(Tail {
        index: tail_index.unwrap_or(out.len()),
        exit_zone: exit.is_some(),
    })
}

/// The ceiling (mm/s) that the axis limits and the chord tolerance leave on a stretch with
/// maxima `mx`, before any share is kept for speed changes.
fn geometric_ceiling(
    mx: &Maxima,
    vel: &[f64; 6],
    acc: &[f64; 6],
    jerk: &[f64; 6],
    soft: bool,
    m: &MachineLimits,
) -> Result<f64, LimitError> {
    let mut c = f64::INFINITY;
    for i in 0..6 {
        let moves = mx.t[i] > 1e-12 || mx.k[i] > 1e-12 || mx.k3[i] > 1e-12;
        if !moves {
            continue;
        }
        if !(vel[i] > 0.0 && acc[i] > 0.0 && jerk[i] > 0.0) {
            return Err(LimitError::MissingAxis);
        }
        if mx.t[i] > 1e-12 {
            c = c.min(vel[i] / mx.t[i]);
        }
        if mx.k[i] > 0.0 {
            c = c.min(libm::sqrt(acc[i] * (1.0 - RESERVE * mx.t[i]) / mx.k[i]));
        }
        if soft && mx.k3[i] > 0.0 {
            c = c.min(libm::cbrt(jerk[i] * (1.0 - 2.0 * RESERVE) / mx.k3[i]));
        }
    }
    let rho = if mx.kappa > 0.0 { 1.0 / mx.kappa } else { 0.0 };
    if mx.kappa > 0.0 && m.chord_mm > 0.0 && rho > m.chord_mm {
        let half = libm::sqrt((2.0 * rho * m.chord_mm - m.chord_mm * m.chord_mm).max(0.0));
        c = c.min(2.0 * half / m.period_s);
    }
    Ok(c)
}

/// Per pair of neighbouring samples, per axis: the rate (1/mm²) at which `K_i` changes.
type CurvatureRates = [[f64; 6]; 4];

/// The [`CurvatureRates`] of samples at path positions `positions` (mm); 0 for samples closer
/// than [`MIN_INTERVAL_MM`], where the rounding of `K_i` would make the rate.
fn curvature_rates(samples: &[&Derivs; 5], positions: &[f64; 5]) -> CurvatureRates {
    core::array::from_fn(|k| {
        let apart_mm = positions[k + 1] - positions[k];
        core::array::from_fn(|i| {
            if apart_mm > MIN_INTERVAL_MM {
                libm::fabs(samples[k + 1].d2[i] - samples[k].d2[i]) / apart_mm
            } else {
                0.0
            }
        })
    })
}

/// True where the curvature changes between two neighbouring samples faster (`rates`) than
/// the larger of their `|K'_i|` allows (with a 2 % margin): by the mean value theorem
/// `|K'_i|` then peaks between them above both samples, and the interval's maxima would miss
/// it.
fn curvature_rate_unresolved(samples: &[&Derivs; 5], rates: &CurvatureRates) -> bool {
    (0..4).any(|k| {
        (0..6).any(|i| {
            let sampled = libm::fabs(samples[k].d3[i]).max(libm::fabs(samples[k + 1].d3[i]));
            rates[k][i] > 1.02 * sampled + 1e-9
        })
    })
}

/// Angle between unit vectors `a` and `b`, radians.
fn angle(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    let dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    libm::acos(dot.clamp(-1.0, 1.0))
}

/// A zero-length interval at `s` with ceiling `cap`.
pub fn point_cap(s: f64, cap: f64) -> Interval {
    Interval {
        s0: s,
        s1: s,
        geometric_mm_s: cap,
        feed_mm_s: f64::INFINITY,
        rapid: true,
        accel_mm_s2: f64::INFINITY,
        jerk_mm_s3: f64::INFINITY,
        budget_mm_s: cap,
    }
}

#[allow(clippy::too_many_arguments)]
fn interval(
    s0: f64,
    s1: f64,
    mx: &Maxima,
    feed: f64,
    reach_mm_s: f64,
    rapid: bool,
    vel: &[f64; 6],
    acc: &[f64; 6],
    jerk: &[f64; 6],
    soft: bool,
    m: &MachineLimits,
    choice: Choice,
) -> Result<Interval, LimitError> {
    let mut c = geometric_ceiling(mx, vel, acc, jerk, soft, m)?;
    let unreached = if rapid { c } else { c.min(feed * MAX_OVERRIDE) };
    let top = unreached.min(reach_mm_s);
    let shares = Shares {
        mx,
        acc,
        jerk,
        soft,
        period_s: m.period_s,
    };
    let (budget, b) = match choice {
        Choice::Floors => shares.at_most(top),
        Choice::Guided { speed_mm_s, most } => shares.guided(top, speed_mm_s, &most),
    };
    // Where the budgets hold up to the reachable speed, that speed is never passed: the
    // ceiling stays.
    if budget < top || top >= unreached {
        c = c.min(budget);
    }
    let (a, j) = (b.accel_mm_s2, b.jerk_mm_s3);
    let usable = |x: f64| x.is_finite() && x > 0.0;
    if !(usable(c) && usable(a) && usable(j) && feed > 0.0) {
        return Err(LimitError::NoMotion);
    }
    Ok(Interval {
        s0,
        s1,
        geometric_mm_s: c,
        feed_mm_s: feed,
        rapid,
        accel_mm_s2: a,
        jerk_mm_s3: j,
        budget_mm_s: budget,
    })
}
