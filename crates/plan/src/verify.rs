//! The verifier: checks a sampled position trace against the machine's limits and the
//! programmed path.
//!
//! [`verify`] takes the commanded positions at a fixed period and reports, per axis, the
//! largest velocity, acceleration and jerk as fractions of the limits (by finite
//! differences), the largest distance of a sample from the path, and the distance between the
//! last sample and the end of the path. [`Report::within`] turns the report into pass/fail.

use alloc::vec::Vec;
use contour_gcode::command::Feed;
use contour_geom::{AXES, Closest, Cursor, Curve, Geometry, Parametric, Point, distance};

use crate::blend;
use crate::limits::Limits;
use crate::path::{Path, segment_starts};

/// Slack (mm) of the tracked search: the smallest distance it reports exactly, and the
/// margin of the bounding boxes.
const SLACK_MM: f64 = 1e-9;

/// Arc-length samples per piece of a curved segment for its bounding box.
const BOX_SAMPLES_PER_PIECE: usize = 32;

/// How [`verify_with`] finds the distance of each sample from the path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Search {
    /// Searches the segments near the one the previous sample was nearest to and confirms
    /// over the whole path only what could matter: the reported deviation is the true distance
    /// to the whole path whenever it exceeds `exact_above_mm`, and at most `exact_above_mm`
    /// (an upper bound of the true one) otherwise. See [`verify`].
    Tracked {
        /// Below this (mm), a distance to a nearby segment is accepted.
        exact_above_mm: f64,
    },
    /// Every segment for every sample: O(samples × segments), the reference for the tracked
    /// search.
    Exhaustive,
}

/// Axis-aligned box containing every point of a segment, inflated by [`SLACK_MM`].
#[derive(Debug, Clone, Copy)]
struct Aabb {
    lo: Point,
    hi: Point,
}

impl Aabb {
    /// The box of `curve`: exact for lines; for other curves, samples every `h` of arc length
    /// widened by `h/2` on each axis (a point of the curve is within `h/2` of arc length, so
    /// within `h/2` per axis, of a sample).
    fn of(curve: &Curve) -> Aabb {
        let (mut lo, mut hi) = ([f64::INFINITY; AXES], [f64::NEG_INFINITY; AXES]);
        let mut grow = |p: &Point| {
            for i in 0..AXES {
                lo[i] = lo[i].min(p[i]);
                hi[i] = hi[i].max(p[i]);
            }
        };
        let pad = match curve.geometry() {
            Geometry::Line(l) => {
                grow(&l.start());
                grow(&l.end());
                0.0
            }
            _ => {
                let n = BOX_SAMPLES_PER_PIECE * curve.piece_count();
                let h = curve.length() / n as f64;
                let mut cursor = Cursor::default();
                for k in 0..=n {
                    grow(&curve.point_at_s_cursor(h * k as f64, &mut cursor));
                }
                // Arc-length tables are accurate far below 1e-6 of the spacing.
                0.5 * h * (1.0 + 1e-6)
            }
        };
        let margin = |x: f64| pad + SLACK_MM + 1e-12 * libm::fabs(x);
        Aabb {
            lo: core::array::from_fn(|i| lo[i] - margin(lo[i])),
            hi: core::array::from_fn(|i| hi[i] + margin(hi[i])),
        }
    }

    /// Squared distance from `q` to the box (0 inside), a lower bound of the squared distance
    /// to the segment.
    #[inline]
    fn distance2(&self, q: &Point) -> f64 {
        let mut d2 = 0.0;
        for ((lo, hi), x) in self.lo.iter().zip(&self.hi).zip(q) {
            let e = (lo - x).max(x - hi).max(0.0);
            d2 += e * e;
        }
        d2
    }
}

/// The nearest point found for a sample: segment, curve parameter, distance (mm).
#[derive(Debug, Clone, Copy)]
struct Foot {
    seg: usize,
    u: f64,
    d: f64,
}

impl Foot {
    /// Nothing found yet.
    const NONE: Foot = Foot {
        seg: 0,
        u: 0.0,
        d: f64::INFINITY,
    };

    /// Replaces `self` by `c` on segment `seg` if nearer.
    #[inline]
    fn lower(&mut self, seg: usize, c: Closest) {
        if c.distance < self.d {
            *self = Foot {
                seg,
                u: c.u,
                d: c.distance,
            };
        }
    }
}

/// The path prepared for distance queries: bounding boxes and cumulative lengths.
struct Finder<'a> {
    path: &'a Path,
    boxes: Vec<Aabb>,
    /// `starts[i]`: arc length of the path at the start of segment `i`; one more entry for
    /// the end.
    starts: Vec<f64>,
}

impl<'a> Finder<'a> {
    fn new(path: &'a Path) -> Finder<'a> {
        let boxes = path.segments.iter().map(|s| Aabb::of(&s.curve)).collect();
        Finder {
            path,
            boxes,
            starts: segment_starts(&path.segments),
        }
    }

    /// True when segment `i` may be nearer to `q` than `best` (by its box).
    #[inline]
    fn may_beat(&self, i: usize, q: &Point, best: &Foot) -> bool {
        self.boxes[i].distance2(q) < best.d * best.d
    }

    /// Nearest point over the whole path ([`Curve::closest_point`] on every segment whose box
    /// is nearer than the best so far).
    fn nearest(&self, q: &Point) -> Foot {
        let mut best = Foot::NONE;
        for (i, seg) in self.path.segments.iter().enumerate() {
            if self.may_beat(i, q, &best) {
                best.lower(i, seg.curve.closest_point(q));
            }
        }
        best
    }

    /// Nearest point by local searches ([`Curve::closest_point_near`]) on the segment of
    /// `prev` (from its foot) and on the segments whose ends are within `reach` (mm of path
    /// length) of it (from their end nearer to it), at least one on each side.
    fn nearest_around(&self, q: &Point, prev: &Foot, reach: f64) -> Foot {
        let segs = &self.path.segments;
        let cur = prev.seg;
        let mut best = Foot::NONE;
        best.lower(cur, segs[cur].curve.closest_point_near(q, prev.u));
        let (start, end) = (self.starts[cur], self.starts[cur + 1]);
        let mut j = cur;
        while j > 0 {
            j -= 1;
            if self.may_beat(j, q, &best) {
                let c = &segs[j].curve;
                best.lower(j, c.closest_point_near(q, c.geometry().domain().1));
            }
            if start - self.starts[j] > reach {
                break;
            }
        }
        for (j, seg) in segs.iter().enumerate().skip(cur + 1) {
            if self.may_beat(j, q, &best) {
                let c = &seg.curve;
                best.lower(j, c.closest_point_near(q, c.geometry().domain().0));
            }
            if self.starts[j + 1] - end > reach {
                break;
            }
        }
        best
    }
}

/// The largest value of one quantity on one axis.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Peak {
    /// Largest `|value| / limit` (0 when the axis never moves; `f64::INFINITY` when it moves
    /// with a zero limit; NaN when a sample is not finite).
    pub ratio: f64,
    /// Sample index the maximum is reported at (see [`verify`] for the stencils).
    pub sample: usize,
}

/// What [`verify`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Per axis (X Y Z A B C): largest `|v| / v_max`.
    pub velocity: [Peak; AXES],
    /// Per axis: largest `|a| / a_max`.
    pub acceleration: [Peak; AXES],
    /// Per axis: largest `|j| / j_max`.
    pub jerk: [Peak; AXES],
    /// Largest distance of a sample from the path, mm (`f64::INFINITY` for an empty path
    /// with samples; 0 without samples).
    pub deviation_mm: f64,
    /// Sample where the largest deviation occurs.
    pub deviation_sample: usize,
    /// Distance between the last sample and the path's end point, mm (`f64::INFINITY` when
    /// there are no samples or the path is empty).
    pub end_error_mm: f64,
    /// Index of the last sample (0 without samples).
    pub end_sample: usize,
}

/// Which bound a trace broke.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Check {
    /// Velocity limit.
    Velocity,
    /// Acceleration limit.
    Acceleration,
    /// Jerk limit.
    Jerk,
    /// Deviation from the path.
    Deviation,
    /// Distance of the last sample from the path's end.
    EndPoint,
}

/// A failed bound, as returned by [`Report::within`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Violation {
    /// The bound that failed.
    pub check: Check,
    /// The axis (0..6 = X Y Z A B C) for the kinematic checks, `None` for the geometric ones.
    pub axis: Option<usize>,
    /// What was measured: a ratio to the limit for the kinematic checks, mm otherwise.
    pub value: f64,
    /// What was allowed, in the same unit (`1 + tol` for ratios).
    pub allowed: f64,
    /// Sample index where `value` occurs (the last sample for [`Check::EndPoint`]).
    pub sample: usize,
}

impl Violation {
    /// How far over the bound, in the unit of `value` (`value - allowed`).
    pub fn excess(&self) -> f64 {
        self.value - self.allowed
    }

    /// `value / allowed`: how many times the bound was exceeded (used to pick the worst).
    pub fn severity(&self) -> f64 {
        let r = self.value / self.allowed;
        if r.is_nan() { f64::INFINITY } else { r }
    }
}

impl Report {
    /// Passes when every velocity ratio is ≤ `1 + v_tol`, every acceleration ratio
    /// ≤ `1 + a_tol`, every jerk ratio ≤ `1 + j_tol`, the deviation ≤ `deviation_mm` and the
    /// end error ≤ `end_mm`. NaN values fail.
    ///
    /// Otherwise returns the worst failed bound, the one with the largest
    /// [`Violation::severity`] (`value / allowed`); ties go to the earlier check in the order
    /// velocity, acceleration, jerk, deviation, end point, and within a check to the lower axis.
    /// (The worst rather than the first, because one bad sample breaks all three kinematic
    /// bounds and the jerk bound by far the most.)
    pub fn within(
        &self,
        v_tol: f64,
        a_tol: f64,
        j_tol: f64,
        deviation_mm: f64,
        end_mm: f64,
    ) -> Result<(), Violation> {
        let mut worst: Option<Violation> = None;
        let mut consider = |v: Violation| {
            let passes = v.value <= v.allowed;
            if !passes && worst.is_none_or(|w: Violation| v.severity() > w.severity()) {
                worst = Some(v);
            }
        };
        for (check, peaks, tol) in [
            (Check::Velocity, &self.velocity, v_tol),
            (Check::Acceleration, &self.acceleration, a_tol),
            (Check::Jerk, &self.jerk, j_tol),
        ] {
            for (axis, p) in peaks.iter().enumerate() {
                consider(Violation {
                    check,
                    axis: Some(axis),
                    value: p.ratio,
                    allowed: 1.0 + tol,
                    sample: p.sample,
                });
            }
        }
        consider(Violation {
            check: Check::Deviation,
            axis: None,
            value: self.deviation_mm,
            allowed: deviation_mm,
            sample: self.deviation_sample,
        });
        consider(Violation {
            check: Check::EndPoint,
            axis: None,
            value: self.end_error_mm,
            allowed: end_mm,
            sample: self.end_sample,
        });
        match worst {
            None => Ok(()),
            Some(v) => Err(v),
        }
    }
}

/// `|d| / limit`, with a zero (or negative) limit giving 0 for no motion and infinity else.
fn ratio(d: f64, limit: f64) -> f64 {
    if limit > 0.0 {
        libm::fabs(d) / limit
    } else if d == 0.0 {
        0.0
    } else {
        // Includes NaN differences: they must not pass.
        if d.is_nan() { f64::NAN } else { f64::INFINITY }
    }
}

/// Raises `peak` to `r` at `sample` if larger (NaN always wins and sticks).
fn raise(peak: &mut Peak, r: f64, sample: usize) {
    if peak.ratio.is_nan() {
        return;
    }
    if r > peak.ratio || r.is_nan() {
        *peak = Peak { ratio: r, sample };
    }
}

/// The nearest segment of every sample (by `search`), and the largest distance with its
/// sample. `path` must not be empty.
fn deviation(samples: &[[f64; 6]], path: &Path, search: Search) -> (Vec<usize>, f64, usize) {
    let mut nearest: Vec<usize> = Vec::with_capacity(samples.len());
    let (mut deviation_mm, mut deviation_sample) = (0.0f64, 0usize);
    let finder = Finder::new(path);
    let mut prev = Foot::NONE;
    for (k, q) in samples.iter().enumerate() {
        let foot = match search {
            Search::Exhaustive => {
                let mut best = Foot::NONE;
                for (i, seg) in path.segments.iter().enumerate() {
                    best.lower(i, seg.curve.closest_point(q));
                }
                best
            }
            Search::Tracked { .. } if k == 0 => finder.nearest(q),
            Search::Tracked { exact_above_mm } => {
                // The foot on the path moves with the sample, and jumps across a corner by
                // about twice the distance from the path.
                let reach = 2.0 * (distance(q, &samples[k - 1]) + prev.d) + SLACK_MM;
                let local = finder.nearest_around(q, &prev, reach);
                // An upper bound of the true distance: confirmed over the whole path only
                // where it could raise the maximum above `exact_above_mm`.
                if local.d <= exact_above_mm.max(SLACK_MM).max(deviation_mm) {
                    local
                } else {
                    finder.nearest(q)
                }
            }
        };
        nearest.push(foot.seg);
        prev = foot;
        let d = foot.d;
        if d > deviation_mm || d.is_nan() && !deviation_mm.is_nan() {
            deviation_mm = d;
            deviation_sample = k;
        }
    }
    (nearest, deviation_mm, deviation_sample)
}

/// Checks a trace of commanded positions against `limits` and `path`.
///
/// `samples[k]` is the position (X Y Z A B C, mm/degrees) at `t = k·period_s`.
///
/// **Kinematics.** Per axis, with `T = period_s`, the backward stencils
/// - velocity at sample `k ≥ 1`: `(x[k] − x[k−1]) / T`, centred at `t = (k − ½)T`;
/// - acceleration at `1 ≤ k ≤ n−2`: `(x[k+1] − 2x[k] + x[k−1]) / T²`, centred at `t = kT`;
/// - jerk at `2 ≤ k ≤ n−2`: `(x[k+1] − 3x[k] + 3x[k−1] − x[k−2]) / T³`, centred at
///   `t = (k − ½)T` (the same centre as the velocity at `k`).
///
/// For a piecewise-polynomial trace each difference is a weighted mean (B-spline kernel) of
/// the exact derivative over the stencil, so a trace within its limits gives ratios ≤ 1 up to
/// rounding. A single displaced sample `m` moves the jerk stencils at `m` and `m + 1` by the
/// same amount (weight 3), so its jerk peak is reported at one of the two.
///
/// The velocity limit is `limits.rapid` for a difference where either sample is nearest a
/// G0 segment of the path, `limits.velocity` otherwise. A zero limit counts as "the axis does
/// not exist": no motion on it gives ratio 0, any motion an infinite ratio.
///
/// **Deviation.** The distance of each sample to the nearest curve of the path
/// ([`contour_geom::Curve::closest_point`]), searched as [`Search::Tracked`] with
/// `exact_above_mm` the path's largest blend tolerance ([`blend::max_tolerance`]; at least
/// 1e-9 mm): the reported deviation is the true distance to the whole path whenever it is
/// above that, so a check against the tolerance (or anything larger) passes or fails exactly
/// as the exhaustive search would; below it, it is an upper bound.
///
/// The tracked search follows the trace along the path: for each sample it searches the
/// segment the previous sample was nearest to and the segments whose ends lie within
/// `2·(step + previous distance)` of path length of it (at least one on each side), each
/// behind an axis-aligned bounding-box test. A local distance at most `exact_above_mm`, or at
/// most the largest distance reported so far, is accepted (it is the distance to a point of
/// the path, so the true distance is no larger, and cannot raise the maximum); otherwise the
/// whole path is searched, every segment whose box is nearer than the best distance found.
/// The first sample is searched over the whole path. So a trace that stays within the
/// tolerance costs a few closest-point queries per sample, and every distance that could be
/// the reported maximum above the tolerance is exact. (Proof: a value that raises the maximum
/// above `exact_above_mm` was searched over the whole path, so is exact; the sample of the
/// true maximum either was searched, or its local value, itself at least the true maximum,
/// was at most the maximum so far, which then is exact and so equals the true maximum.)
///
/// **BRISK.** Jerk is only checked where all four samples of the stencil are nearest to
/// segments run under SOFT.
///
/// **End point.** The distance between the last sample and [`Path::end`].
///
/// # Panics
/// In debug builds, when `period_s` is not positive and finite.
pub fn verify(samples: &[[f64; 6]], period_s: f64, path: &Path, limits: &Limits) -> Report {
    let exact_above_mm = blend::max_tolerance(path);
    verify_with(
        samples,
        period_s,
        path,
        limits,
        Search::Tracked { exact_above_mm },
    )
}

/// [`verify`] with the deviation search given.
///
/// # Panics
/// In debug builds, when `period_s` is not positive and finite.
pub fn verify_with(
    samples: &[[f64; 6]],
    period_s: f64,
    path: &Path,
    limits: &Limits,
    search: Search,
) -> Report {
    check(samples, None, period_s, path, limits, search)
}

/// [`verify`] knowing, for every sample, whether the segment it was executed on ran under SOFT
/// (`soft[k]`, from the plan's pieces): jerk is checked where all four samples of the stencil
/// ran under SOFT. This is exact at BRISK/SOFT junctions, where a BRISK blend can pass closer
/// to the next (SOFT) programmed line than to its own.
///
/// # Panics
/// In debug builds, when `period_s` is not positive and finite or `soft` is not one flag per
/// sample.
pub fn verify_executed(
    samples: &[[f64; 6]],
    soft: &[bool],
    period_s: f64,
    path: &Path,
    limits: &Limits,
) -> Report {
    debug_assert_eq!(soft.len(), samples.len(), "one flag per sample");
    let exact_above_mm = blend::max_tolerance(path);
    let search = Search::Tracked { exact_above_mm };
    check(samples, Some(soft), period_s, path, limits, search)
}

fn check(
    samples: &[[f64; 6]],
    executed_soft: Option<&[bool]>,
    period_s: f64,
    path: &Path,
    limits: &Limits,
    search: Search,
) -> Report {
    debug_assert!(
        period_s > 0.0 && period_s.is_finite(),
        "period must be positive: {period_s}"
    );
    let n = samples.len();

    // Deviation, with the nearest segment of every sample for the velocity limits.
    let (nearest, deviation_mm, deviation_sample) = if path.segments.is_empty() {
        let d = if n > 0 { f64::INFINITY } else { 0.0 };
        (Vec::new(), d, 0)
    } else {
        deviation(samples, path, search)
    };
    let rapid_at = |k: usize| {
        nearest
            .get(k)
            .is_some_and(|&i| matches!(path.segments[i].feed, Feed::Rapid))
    };

    // Jerk is limited only under SOFT: BRISK blocks change acceleration in steps.
    let soft_at = |k: usize| match executed_soft {
        Some(soft) => soft.get(k).copied().unwrap_or(true),
        None => nearest.get(k).is_none_or(|&i| path.segments[i].modes.soft),
    };

    let mut velocity = [Peak::default(); AXES];
    let mut acceleration = [Peak::default(); AXES];
    let mut jerk = [Peak::default(); AXES];
    let (t1, t2, t3) = (
        period_s,
        period_s * period_s,
        period_s * period_s * period_s,
    );
    for k in 1..n {
        let v_lim = if rapid_at(k - 1) || rapid_at(k) {
            &limits.rapid
        } else {
            &limits.velocity
        };
        for ax in 0..AXES {
            let x = |i: usize| samples[i][ax];
            raise(
                &mut velocity[ax],
                ratio((x(k) - x(k - 1)) / t1, v_lim[ax]),
                k,
            );
            if k + 1 < n {
                let a = (x(k + 1) - 2.0 * x(k) + x(k - 1)) / t2;
                raise(&mut acceleration[ax], ratio(a, limits.acceleration[ax]), k);
                if k >= 2 && (k - 2..=k + 1).all(soft_at) {
                    let j = (x(k + 1) - 3.0 * x(k) + 3.0 * x(k - 1) - x(k - 2)) / t3;
                    raise(&mut jerk[ax], ratio(j, limits.jerk[ax]), k);
                }
            }
        }
    }

    let end_error_mm = match (samples.last(), path.end()) {
        (Some(q), Some(e)) => distance(q, &e),
        _ => f64::INFINITY,
    };
    Report {
        velocity,
        acceleration,
        jerk,
        deviation_mm,
        deviation_sample,
        end_error_mm,
        end_sample: n.saturating_sub(1),
    }
}
