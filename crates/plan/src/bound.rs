//! A lower bound on machining time: the time-optimal velocity- and acceleration-limited
//! profile along the fixed path, ignoring jerk (algorithms.md §1.3, §1.4, §3).
//!
//! The path is sampled on a grid in arc length. At each sample the speed cap `v_lim` is the
//! smallest of the programmed feed, the per-axis velocity limits `V_i / |T_i|` and the per-axis
//! centripetal limits `sqrt(A_i / |κN_i|)`. Sharp corners (no blending exists yet) and the two
//! ends of the path are at rest. A forward and a backward pass in `b = ṡ²` then apply the
//! per-axis acceleration constraint `|T_i s̈ + K_i b| <= A_i` (phase plane), and the duration
//! is the sum of the exact constant-acceleration step times `2Δs / (v_k + v_{k+1})`.
//!
//! Constraints hold at the samples only, so a coarse grid slightly under-estimates the
//! duration; the centripetal cap is the constant-speed one (`s̈ = 0`), which is what keeps the
//! passes free of forced stops.

use alloc::vec::Vec;
use contour_gcode::command::Feed;
use contour_geom::AXES;

use crate::limits::Limits;
use crate::path::{Junction, Path};

/// Fewest grid intervals per segment, whatever the grid spacing.
pub const MIN_INTERVALS: usize = 4;

/// Tangent or curvature components below this magnitude do not load their axis.
const TINY: f64 = 1e-9;

/// The result of [`lower_bound`].
#[derive(Debug, Clone, PartialEq)]
pub struct Bound {
    /// Duration of the time-optimal (velocity, acceleration)-limited profile, seconds
    /// (`f64::INFINITY` when the path cannot be traversed, e.g. an axis without limits moves).
    pub duration_s: f64,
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
    /// Curvature vector `κN`.
    k: [f64; AXES],
    /// Largest allowed `b = v²`.
    b_max: f64,
    /// Acceleration limits per axis.
    a: [f64; AXES],
}

impl Sample {
    /// The allowed interval of `s̈` at `b = ṡ²`: the intersection over axes of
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

/// Largest `b = v²` at a point with unit tangent `t` and curvature vector `k`, for a move
/// with path-speed cap `feed_cap` (mm/s, infinite for none) and per-axis velocity limits `vel`.
fn b_cap(
    t: &[f64; AXES],
    k: &[f64; AXES],
    feed_cap: f64,
    vel: &[f64; AXES],
    acc: &[f64; AXES],
) -> f64 {
    let mut v = feed_cap;
    let mut b = f64::INFINITY;
    for i in 0..AXES {
        let (ti, ki) = (libm::fabs(t[i]), libm::fabs(k[i]));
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
    let v = v.max(0.0);
    b.min(v * v)
}

/// The time-optimal velocity- and acceleration-limited traversal of `path` from rest to rest,
/// ignoring jerk, so no jerk-limited plan with the same limits can be faster (up to the grid
/// discretisation).
///
/// Every segment is sampled at steps of at most `grid_mm` (at least [`MIN_INTERVALS`] steps
/// per segment, both ends included). Feeds: `Feed::Velocity(v)` caps the path speed at `v`,
/// `Feed::Duration(t)` at `length / t`, `Feed::Rapid` only by the axes' rapid limits (which
/// replace the feed velocity limits for that segment). Corners (`Junction::Corner`) are passed
/// at zero speed, tangent junctions at any speed both sides allow.
pub fn lower_bound(path: &Path, limits: &Limits, grid_mm: f64) -> Bound {
    let mut samples: Vec<Sample> = Vec::new();
    let mut s_start = 0.0;
    for (idx, seg) in path.segments.iter().enumerate() {
        let len = seg.curve.length();
        let (feed_cap, vel) = match seg.feed {
            Feed::Rapid => (f64::INFINITY, &limits.rapid),
            Feed::Velocity(v) => (v, &limits.velocity),
            Feed::Duration(t) if t > 0.0 => (len / t, &limits.velocity),
            Feed::Duration(_) => (f64::INFINITY, &limits.velocity),
        };
        let n = if grid_mm > 0.0 && grid_mm.is_finite() {
            (libm::ceil(len / grid_mm) as usize).max(MIN_INTERVALS)
        } else {
            MIN_INTERVALS
        };
        let first = samples.len();
        let mut cursor = contour_geom::Cursor::default();
        for j in 0..=n {
            let s = len * j as f64 / n as f64;
            let d = seg.curve.derivs_at_s_cursor(s, &mut cursor);
            samples.push(Sample {
                s: s_start + s,
                t: d.d1,
                k: d.d2,
                b_max: b_cap(&d.d1, &d.d2, feed_cap, vel, &limits.acceleration),
                a: limits.acceleration,
            });
        }
        if idx == 0 {
            samples[first].b_max = 0.0;
        } else if matches!(path.junction(idx - 1), Some(Junction::Corner(_))) {
            samples[first].b_max = 0.0;
            samples[first - 1].b_max = 0.0;
        }
        s_start += len;
    }
    if let Some(last) = samples.last_mut() {
        last.b_max = 0.0;
    }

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

    let v: Vec<f64> = b.iter().map(|&x| libm::sqrt(x.max(0.0))).collect();
    let mut duration_s = 0.0;
    for k in 1..n {
        let ds = samples[k].s - samples[k - 1].s;
        if ds <= 0.0 {
            continue;
        }
        let vsum = v[k - 1] + v[k];
        duration_s += if vsum > 0.0 {
            2.0 * ds / vsum
        } else {
            f64::INFINITY
        };
    }
    Bound {
        duration_s,
        samples: n,
        profile: samples.iter().zip(&v).map(|(p, &v)| [p.s, v]).collect(),
    }
}
