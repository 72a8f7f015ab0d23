//! A lower bound on machining time: the time-optimal velocity- and acceleration-limited
//! profile along the fixed path, ignoring jerk (algorithms.md §1.3, §1.4, §3).
//!
//! The path is sampled on a grid in arc length. At each sample the speed cap `v_lim` is the
//! smallest of the programmed feed, the per-axis velocity limits `V_i / |T_i|`, the per-axis
//! centripetal limits `sqrt(A_i / |κN_i|)` and, with a machine period and chord tolerance,
//! the chord-error limit `(2/T)·sqrt(2ρδ − δ²)` (where `ρ > δ`, as the planner applies it).
//! The path is at rest at both ends, at sharp corners (a non-tangent junction cannot be
//! passed at speed without unbounded acceleration), at programmed exact stops (G9, G61.1,
//! G60, M0, M1, M6, M2, M30) and at dwells (G4). Accelerations are the axis limits scaled
//! by the dynamics mode (DYNNORM ... DYNFINISH) of each segment. A forward and a backward
//! pass in `b = ṡ²` then apply the per-axis acceleration constraint `|T_i s̈ + K_i b| <= A_i`
//! (phase plane).
//!
//! Between two samples the speed follows the fastest profile the samples allow: the largest
//! of accelerating from the first sample at its largest `s̈`, braking into the second at its
//! largest deceleration and cruising at the higher of the two caps, integrated in closed form
//! (`b` is piecewise linear in `s`). On a straight line this is the exact trapezoid or
//! triangle. Dwells add their time. Constraints hold at the samples only, so a coarse grid
//! slightly under-estimates the duration; the centripetal cap is the constant-speed one
//! (`s̈ = 0`), which is what keeps the passes free of forced stops.

use alloc::vec::Vec;
use contour_gcode::command::{Feed, PathControl};
use contour_geom::AXES;

use crate::ceiling::{DynamicsTable, MachineLimits};
use crate::limits::Limits;
use crate::offline::Input;
use crate::path::{Junction, Path, Segment};

/// Fewest grid intervals per segment, whatever the grid spacing.
pub const MIN_INTERVALS: usize = 4;

/// Tangent or curvature components below this magnitude do not load their axis.
const TINY: f64 = 1e-9;

/// The result of [`lower_bound`] and [`program_lower_bound`].
#[derive(Debug, Clone, PartialEq)]
pub struct Bound {
    /// Duration of the time-optimal (velocity, acceleration)-limited profile plus the dwells,
    /// seconds (`f64::INFINITY` when the path cannot be traversed, e.g. an axis without
    /// limits moves).
    pub duration_s: f64,
    /// Time spent dwelling (G4), seconds; included in `duration_s`.
    pub dwell_s: f64,
    /// Number of grid samples (both ends of every segment included).
    pub samples: usize,
    /// The profile: `[s, v]` per sample, path arc length in mm from the path start and path
    /// speed in mm/s. Segment boundaries appear twice (end of one, start of the next).
    pub profile: Vec<[f64; 2]>,
}

/// One grid sample.
struct Sample {
    /// Arc length from the path start, mm.
    s: f64,
    /// Unit tangent.
    t: [f64; AXES],
    /// Curvature vector `κN`, 1/mm.
    k: [f64; AXES],
    /// Largest allowed `b = v²`, mm²/s².
    b_max: f64,
    /// Acceleration limits per axis, mm/s² (the segment's dynamics mode applied).
    a: [f64; AXES],
}

impl Sample {
    /// The allowed interval of `s̈` (mm/s²) at `b = ṡ²`: the intersection over axes of
    /// `|T_i s̈ + K_i b| <= A_i`. Axes with `|T_i|` tiny constrain `b` only (in `b_max`).
    /// Since `b <= b_max` makes `s̈ = 0` feasible, the interval is widened to contain 0 against
    /// rounding.
    fn accel_range(&self, b: f64) -> (f64, f64) {
        let mut lo = f64::NEG_INFINITY;
        let mut hi = f64::INFINITY;
        for i in 0..AXES {
            let ti = self.t[i];
            if libm::fabs(ti) <= TINY {
                continue;
            }
            let c = self.k[i] * b;
            let (mut l, mut h) = ((-self.a[i] - c) / ti, (self.a[i] - c) / ti);
            if ti < 0.0 {
                core::mem::swap(&mut l, &mut h);
            }
            lo = lo.max(l);
            hi = hi.min(h);
        }
        (lo.min(0.0), hi.max(0.0))
    }
}

/// Largest `b = v²` (mm²/s²) at a point with unit tangent `t` and curvature vector `k`, for
/// a move with path-speed cap `feed_cap` (mm/s, infinite for none), per-axis velocity limits
/// `vel` and accelerations `acc`, and the chord-error cap of machine `m`.
fn b_cap(
    t: &[f64; AXES],
    k: &[f64; AXES],
    feed_cap: f64,
    vel: &[f64; AXES],
    acc: &[f64; AXES],
    m: &MachineLimits,
) -> f64 {
    let mut v = feed_cap;
    let mut b = f64::INFINITY;
    let mut kk = 0.0;
    for i in 0..AXES {
        let (ti, ki) = (libm::fabs(t[i]), libm::fabs(k[i]));
        kk += k[i] * k[i];
        if ti > TINY {
            if vel[i] <= 0.0 || acc[i] <= 0.0 {
                return 0.0;
            }
            v = v.min(vel[i] / ti);
        }
        if ki > TINY {
            if acc[i] <= 0.0 {
                return 0.0;
            }
            b = b.min(acc[i] / ki);
        }
    }
    let (chord, period) = (m.chord_mm, m.period_s);
    if kk > 0.0 && chord > 0.0 && period > 0.0 {
        let rho = 1.0 / libm::sqrt(kk);
        if rho > chord {
            v = v.min(2.0 * libm::sqrt(2.0 * rho * chord - chord * chord) / period);
        }
    }
    let v = v.max(0.0);
    b.min(v * v)
}

/// True when a segment with these modes ends in an exact stop (G9, G61.1, G60), as the
/// planner treats it.
fn stops_at_end(seg: &Segment) -> bool {
    seg.modes.exact_stop_here || matches!(seg.modes.path, PathControl::ExactStop)
}

/// The grid under construction: samples, where the next segment starts, and whether it must
/// start at rest.
struct Grid<'a> {
    m: &'a MachineLimits,
    grid_mm: f64,
    samples: Vec<Sample>,
    /// Path position where the next segment starts, mm.
    s_end: f64,
    /// The previous segment, to classify the junction with the next one.
    last: Option<&'a Segment>,
    /// The next segment starts at rest (after a stop, a dwell or an exact-stop mode).
    stop: bool,
    dwell_s: f64,
}

impl<'a> Grid<'a> {
    fn new(m: &'a MachineLimits, grid_mm: f64) -> Grid<'a> {
        Grid {
            m,
            grid_mm,
            samples: Vec::new(),
            s_end: 0.0,
            last: None,
            stop: false,
            dwell_s: 0.0,
        }
    }

    /// A stop at the end of the path so far.
    fn stop(&mut self) {
        self.stop = true;
        if let Some(last) = self.samples.last_mut() {
            last.b_max = 0.0;
        }
    }

    /// A dwell of `seconds` at the end of the path so far (after a stop); dwells that are not
    /// positive and finite take no time, as in the planner.
    fn dwell(&mut self, seconds: f64) {
        self.stop();
        if seconds > 0.0 && seconds.is_finite() {
            self.dwell_s += seconds;
        }
    }

    fn segment(&mut self, seg: &'a Segment) {
        let len = seg.curve.length();
        let limits = &self.m.limits;
        let (feed_cap, vel) = match seg.feed {
            Feed::Rapid => (f64::INFINITY, &limits.rapid),
            Feed::Velocity(v) => (v, &limits.velocity),
            Feed::Duration(t) if t > 0.0 => (len / t, &limits.velocity),
            Feed::Duration(_) => (f64::INFINITY, &limits.velocity),
        };
        let factor = self.m.dynamics.of(seg.modes.dynamics).0;
        let acc = limits.acceleration.map(|a| a * factor);
        let n = if self.grid_mm > 0.0 && self.grid_mm.is_finite() {
            (libm::ceil(len / self.grid_mm) as usize).max(MIN_INTERVALS)
        } else {
            MIN_INTERVALS
        };
        let corner = match self.last {
            None => true,
            Some(prev) => matches!(Junction::between(prev, seg), Junction::Corner(_)),
        };
        if (corner || self.stop)
            && let Some(last) = self.samples.last_mut()
        {
            last.b_max = 0.0;
        }
        let first = self.samples.len();
        let mut cursor = contour_geom::Cursor::default();
        for j in 0..=n {
            // The last sample is exactly at the end, so that it and the next segment's first
            // sample share their position bit for bit.
            let s = if j == n {
                len
            } else {
                len * j as f64 / n as f64
            };
            let d = seg.curve.derivs_at_s_cursor(s, &mut cursor);
            self.samples.push(Sample {
                s: self.s_end + s,
                t: d.d1,
                k: d.d2,
                b_max: b_cap(&d.d1, &d.d2, feed_cap, vel, &acc, self.m),
                a: acc,
            });
        }
        if corner || self.stop {
            self.samples[first].b_max = 0.0;
        }
        self.s_end += len;
        self.last = Some(seg);
        self.stop = stops_at_end(seg);
    }

    fn finish(mut self) -> Bound {
        if let Some(last) = self.samples.last_mut() {
            last.b_max = 0.0;
        }
        let samples = self.samples;
        let n = samples.len();
        let mut b: Vec<f64> = samples.iter().map(|p| p.b_max).collect();
        for k in 1..n {
            let ds = samples[k].s - samples[k - 1].s;
            let (_, hi) = samples[k - 1].accel_range(b[k - 1]);
            b[k] = b[k].min(b[k - 1] + 2.0 * hi * ds);
        }
        for k in (0..n.saturating_sub(1)).rev() {
            let ds = samples[k + 1].s - samples[k].s;
            let (lo, _) = samples[k + 1].accel_range(b[k + 1]);
            b[k] = b[k].min(b[k + 1] - 2.0 * lo * ds);
        }
        let mut motion_s = 0.0;
        for k in 1..n {
            let (p, q) = (&samples[k - 1], &samples[k]);
            let ds = q.s - p.s;
            if ds <= 0.0 {
                continue;
            }
            let (b0, b1) = (b[k - 1].max(0.0), b[k].max(0.0));
            // The steepest rise out of the first sample and fall into the second, at least
            // what joins the two samples (the passes guarantee that up to rounding).
            let rise = p.accel_range(b0).1.max((b1 - b0) / (2.0 * ds));
            let fall = (-q.accel_range(b1).0).max((b0 - b1) / (2.0 * ds));
            let cap = p.b_max.max(q.b_max).max(b0).max(b1);
            motion_s += step_time(ds, b0, b1, rise, fall, cap);
        }
        let v: Vec<f64> = b.iter().map(|&x| libm::sqrt(x.max(0.0))).collect();
        Bound {
            duration_s: motion_s + self.dwell_s,
            dwell_s: self.dwell_s,
            samples: n,
            profile: samples.iter().zip(&v).map(|(p, &v)| [p.s, v]).collect(),
        }
    }
}

/// Time (s) to cover `ds` mm along `b(x) = min(cap, b0 + 2·rise·x, b1 + 2·fall·(ds − x))`
/// (`b = v²` in mm²/s², `rise` and `fall` in mm/s², both `>= 0`, `b0, b1 <= cap`,
/// `b1 <= b0 + 2·rise·ds` and `b0 <= b1 + 2·fall·ds`). Every piece has `b` linear in `x`,
/// covered in `2·Δx / (v_start + v_end)`.
fn step_time(ds: f64, b0: f64, b1: f64, rise: f64, fall: f64, cap: f64) -> f64 {
    // Where the rise meets the fall (the rise holds before, the fall after).
    let meet = if rise + fall > 0.0 {
        ((b1 + 2.0 * fall * ds - b0) / (2.0 * (rise + fall))).clamp(0.0, ds)
    } else {
        0.0
    };
    // Where the rise reaches the cap and where the fall leaves it.
    let up = if rise > 0.0 {
        (cap - b0) / (2.0 * rise)
    } else {
        f64::INFINITY
    };
    let down = if fall > 0.0 {
        ds - (cap - b1) / (2.0 * fall)
    } else {
        f64::NEG_INFINITY
    };
    let x1 = up.min(meet).clamp(0.0, ds);
    let x2 = down.max(meet).clamp(x1, ds);
    let linear = |dx: f64, ba: f64, bb: f64| {
        if dx <= 0.0 {
            0.0
        } else {
            2.0 * dx / (libm::sqrt(ba.max(0.0)) + libm::sqrt(bb.max(0.0)))
        }
    };
    let b_x1 = (b0 + 2.0 * rise * x1).min(cap);
    let b_x2 = (b1 + 2.0 * fall * (ds - x2)).min(cap);
    linear(x1, b0, b_x1) + linear(x2 - x1, b_x1, b_x2) + linear(ds - x2, b_x2, b1)
}

/// The time-optimal velocity- and acceleration-limited traversal of the planner inputs
/// `inputs` (segments, exact stops, dwells) on machine `m`, from rest to rest, ignoring jerk,
/// so no jerk-limited plan of the same program on the same machine can be faster (up to the
/// grid discretisation). Dwells count with their time.
///
/// Every segment is sampled at steps of at most `grid_mm` (at least [`MIN_INTERVALS`] steps
/// per segment, both ends included). Feeds: `Feed::Velocity(v)` caps the path speed at `v`
/// (mm/s; G95 feeds arrive here already multiplied by the spindle speed), `Feed::Duration(t)`
/// at `length / t`, `Feed::Rapid` only by the axes' rapid limits (which replace the feed
/// velocity limits for that segment). Corners ([`Junction::Corner`]) and exact stops are
/// passed at zero speed, tangent junctions at any speed both sides allow. The chord-error cap
/// applies when `m.period_s` and `m.chord_mm` are positive.
pub fn program_lower_bound(inputs: &[Input], m: &MachineLimits, grid_mm: f64) -> Bound {
    let mut grid = Grid::new(m, grid_mm);
    for input in inputs {
        match input {
            Input::Segment(seg) => grid.segment(seg),
            // A wait lasts at least nothing.
            Input::Stop | Input::Wait(_) => grid.stop(),
            Input::Dwell(seconds) => grid.dwell(*seconds),
            Input::Io(_) => {}
        }
    }
    grid.finish()
}

/// [`program_lower_bound`] of a path without stops or dwells other than those its segments'
/// modes require, on a machine with per-axis `limits`, no dynamics factors and no chord cap.
pub fn lower_bound(path: &Path, limits: &Limits, grid_mm: f64) -> Bound {
    let m = MachineLimits {
        limits: *limits,
        dynamics: DynamicsTable::default(),
        period_s: 0.0,
        chord_mm: 0.0,
    };
    let mut grid = Grid::new(&m, grid_mm);
    for seg in &path.segments {
        grid.segment(seg);
    }
    grid.finish()
}
