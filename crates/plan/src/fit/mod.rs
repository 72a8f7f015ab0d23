//! Least-squares cubic B-spline fitting of a polyline inside a tolerance band.
//!
//! The polyline's vertices `Q_0 ..= Q_m` get chord-length parameters `t_i`; the spline is
//! clamped on `[0, t_m]` with interior knots placed along that parameter, uniformly at first.
//! Its end control points are fixed: it starts at `Q_0` and ends at `Q_m`, tangent to given
//! directions with zero curvature (or, at the start, continuing a spline it was cut from:
//! same point, tangent and curvature). The other control points minimise
//! `Σ |C(t_i) − Q_i|² + Σ_k λ_k ∫ |C'''(t)|² dt` (the curvature rate, per span `k`): far
//! fewer control points than vertices, so the rounding noise of the vertices averages out
//! instead of entering the curvature. The penalty's smoothing length is a share of the run's
//! uniform span, the same on the halved end spans, which hold few points and otherwise
//! followed the noise; where that cannot keep the band, the fit is made again with each
//! span's own length.
//!
//! Deviation: on line `i` the spline point `C(t)` is paired with the line's point `L(t)`
//! at the same parameter. `C − L` is `C`'s deviation from its own linear interpolant between
//! `t_i` and `t_{i+1}` plus the linear interpolant of the end errors, so
//! `|C(t) − L(t)| ≤ max(|C(t_i) − Q_i|, |C(t_{i+1}) − Q_{i+1}|) + (t_{i+1} − t_i)²/8 · max|C''|`.
//! `C''` is linear on each span, so its largest norm on a span is at a knot. The bound holds
//! both ways: every point of the spline is that close to the polyline and every point of
//! the polyline that close to the spline.
//!
//! Knots: uniform spans first, the first and the last of them split ([`HALVED_ENDS_FROM`]):
//! next to a straight end the spline's curvature rises from zero, lagging the path's by about
//! `κ h²/3` over an end span `h`, so that span is as short as keeps the lag within
//! [`RAMP_SHARE`] of the band at the path's curvature there, and at most half a uniform span
//! ([`end_span_mm`]). The uniform spans are the fewest that keep the fit within
//! [`UNIFORM_SHARE`] of the band (found by growing their count, then bisecting between the
//! last count over and the first within: the growth's own overshoot changed with the rounding
//! of the coordinates), so similar neighbouring raster passes get similar spans, where halving
//! only the spans over the band would halve one pass and not the next and leave a stripe;
//! they get as short as [`POINTS_PER_SPAN_MIN`] fitted point a span. Then every span still
//! over the band is halved and the fit repeated; where a span cannot be halved (it would get
//! too short), the fit is made again on up to [`EXTRA_COUNTS`] more uniform spans before the
//! run is given up (and fitted in halves by the caller, with other spans all along). Halved
//! spans hold two or three points and let the fit follow the polyline's facets and noise (a
//! kink in the curvature of 10-20 % of the peak, which one twin of a rounded program gets and
//! the other does not), so the uniform spans go as short as their points allow before any is
//! halved; no length in mm limits them.
//! The uniform spans are judged by the vertex errors averaged over a few neighbours: the
//! rounding noise of single vertices would otherwise choose them, and a rounded program would
//! get other spans, and another curvature, than its exact twin.

use crate::point::norm;
use alloc::vec::Vec;
use contour_geom::{Nurbs, Point};
use refine::Refined;
use solve::{deviation, solve};

mod refine;
mod solve;
#[cfg(test)]
mod tests;

/// Degree of the fitted splines.
pub(super) const DEGREE: usize = 3;
/// Most rounds of knot insertion.
pub(super) const MAX_ROUNDS: usize = 24;
/// Deviation the uniform spans aim under, as a share of the band.
const UNIFORM_SHARE: f64 = 0.5;
/// Most uniform spans added where the halving cannot keep the band.
const EXTRA_COUNTS: usize = 4;
/// Most rounds of shortening the uniform spans.
const UNIFORM_ROUNDS: usize = 8;
/// Fewest fitted points per uniform span, on average over the polyline: the uniform spans may
/// get as short as the points' mean spacing. A chord-sampled run holds many more points a span
/// where its curvature is high, which is where the spans need to be short; a higher floor
/// left those spans to the halving, whose choice the rounding noise changes.
const POINTS_PER_SPAN_MIN: f64 = 1.0;
/// Fewest uniform spans whose first and last are split from the start ([`end_span_mm`]). At
/// a straight end the curvature must rise from zero within the first span (fall to it within
/// the last): split, those spans follow it within the band at the count the rest of the run needs, where
/// whole ones made their error choose the count, and the rounding noise with it.
const HALVED_ENDS_FROM: usize = 3;
/// Share of the band the end spans' curvature ramp may lag the path by ([`end_span_mm`]).
const RAMP_SHARE: f64 = 0.1;

/// Which span length sets the smoothing length of each span's curvature-rate penalty.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Smoothing {
    /// The uniform span of the run, also for the halved end spans (a span halved for the band
    /// takes its own). The end spans, which hold few points, are smoothed as much as the rest
    /// and follow the rounding noise less.
    RunWide,
    /// Each span's own length: the fallback where the run-wide smoothing cannot keep the band.
    OwnSpan,
}

/// How the spline starts.
#[derive(Debug, Clone)]
pub(crate) enum Start {
    /// At `Q_0`, tangent to this unit direction, with zero curvature.
    Tangent(Point),
    /// Continuing a spline cut at a knot: its first three control points and the lengths of
    /// its first two spans, which stay as they are.
    Joint(Joint),
}

/// The start of a spline cut at a knot, which a continuing fit keeps.
#[derive(Debug, Clone)]
pub(crate) struct Joint {
    /// The first three control points; the first one is the joint.
    pub points: [Point; 3],
    /// Lengths of the first two spans, in the chord-length parameter.
    pub spans: [f64; 2],
}

/// A fitted spline.
#[derive(Debug, Clone)]
pub(crate) struct Fitted {
    /// The spline, parameterised like the vertices.
    pub nurbs: Nurbs,
    /// The largest distance between the spline and the polyline, mm (the bound above).
    pub deviation_mm: f64,
}

/// The problem of one fit: the polyline and its parameters, the end conditions, the band.
pub(crate) struct Problem<'a> {
    /// The vertices; the spline starts at the first and ends at the last.
    pub vertices: &'a [Point],
    /// Their chord-length parameters ([`chord_params`]).
    pub params: &'a [f64],
    /// How it starts.
    pub start: &'a Start,
    /// The unit direction it ends in (with zero curvature).
    pub end_direction: Point,
    /// Largest allowed deviation, mm.
    pub band_mm: f64,
    /// The first and the last lines of the polyline that run off the programmed lines, and by
    /// how much: their band is lowered by it.
    pub ends: [OffLines; 2],
    /// The programmed path's curvature at the start and at the end, 1/mm: it sets the length
    /// of the end spans ([`end_span_mm`]).
    pub end_curvatures_per_mm: [f64; 2],
    /// Length of the spans to start from, mm (in the chord-length parameter).
    pub span_mm: f64,
    /// Shortest span the knot insertion may make, mm.
    pub min_span_mm: f64,
}

/// Lines at one end of the polyline that run up to `deviation_mm` off the programmed lines
/// (from the midpoint of a straight end to the vertex where the lines it replaces end).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct OffLines {
    pub lines: usize,
    pub deviation_mm: f64,
}

impl Problem<'_> {
    /// The band of line `i` of the polyline (from vertex `i` to `i + 1`), mm.
    fn band_of(&self, i: usize) -> f64 {
        let lines = self.vertices.len() - 1;
        let [first, last] = self.ends;
        let mut band_mm = self.band_mm;
        if i < first.lines {
            band_mm -= first.deviation_mm;
        }
        if i + last.lines >= lines {
            band_mm -= last.deviation_mm;
        }
        band_mm
    }
}

/// The spline within the band of the polyline ([`Problem::band_of`] on each line), `None`
/// when the band cannot be kept (too short a polyline, or spans would get shorter than
/// `min_span_mm`, or a fixed start span leaves the band).
pub(crate) fn fit(p: &Problem<'_>) -> Option<Fitted> {
    fit_smoothed(p, Smoothing::RunWide).or_else(|| fit_smoothed(p, Smoothing::OwnSpan))
}

/// [`fit`] with the penalty's smoothing length taken as `smoothing` says.
fn fit_smoothed(p: &Problem<'_>, smoothing: Smoothing) -> Option<Fitted> {
    let params = p.params;
    let total = *params.last()?;
    let fixed: &[f64] = match p.start {
        Start::Tangent(_) => &[],
        Start::Joint(j) => &j.spans,
    };
    let fixed_mm: f64 = fixed.iter().sum();
    let free_mm = total - fixed_mm;
    // At least four spans: three fixed control points at each end and one free.
    let needed = 4 - fixed.len();
    let lines = p.vertices.len().saturating_sub(1);
    let narrowest_mm = (0..lines).map(|i| p.band_of(i)).fold(p.band_mm, f64::min);
    if free_mm.is_nan() || free_mm <= 0.0 || narrowest_mm.is_nan() || narrowest_mm <= 0.0 {
        return None;
    }
    let density = (p.vertices.len() - 1) as f64 / total;
    // `count` uniform spans after the fixed ones, the first (at a straight end) and the last
    // of them split at the end span's length ([`end_span_mm`]).
    let uniform = |count: usize| -> Vec<f64> {
        let mut inner: Vec<f64> = Vec::with_capacity(count + 8);
        let mut at = 0.0;
        for s in fixed {
            at += s;
            inner.push(at);
        }
        let knot = |k: f64| fixed_mm + free_mm * k / count as f64;
        let halved_ends = count >= HALVED_ENDS_FROM;
        let u = free_mm / count as f64;
        let [first, last] = p.end_curvatures_per_mm.map(|k| end_span_mm(k, u, p));
        if halved_ends && fixed.is_empty() {
            inner.push(fixed_mm + first);
        }
        inner.extend((1..count).map(|k| knot(k as f64)));
        if halved_ends {
            inner.push(total - last);
        }
        inner
    };
    // The interior knots of `count` uniform spans and the penalty lengths on them.
    let spans = |count: usize| -> (Vec<f64>, Vec<f64>) {
        let inner = uniform(count);
        let uniform_mm = free_mm / count as f64;
        let lengths =
            smoothing_lengths(&clamped(&inner, total), fixed.len(), uniform_mm, smoothing);
        (inner, lengths)
    };
    // Uniform spans, shortened while the fit uses more than its share of the band (a cubic
    // fit's error falls with the fourth power of the span) and that still helps.
    let try_count = |count: usize| -> Option<Trial> {
        let (inner, lengths) = spans(count);
        Trial::of(p, clamped(&inner, total), &lengths, density)
    };
    let mut count = (libm::ceil(free_mm / p.span_mm) as usize).max(needed);
    let target_mm = UNIFORM_SHARE * p.band_mm;
    let mut before_mm = f64::INFINITY;
    let mut last: Option<Trial> = None;
    // The largest count tried whose fit uses more than its share of the band.
    let mut over_target: Option<usize> = None;
    for _ in 0..UNIFORM_ROUNDS {
        let trial = try_count(count)?;
        let deviation_mm = trial.shape_mm;
        last = Some(trial);
        if deviation_mm <= target_mm || deviation_mm > 0.8 * before_mm {
            break;
        }
        let more = libm::ceil(count as f64 * 1.1 * libm::pow(deviation_mm / target_mm, 0.25));
        if free_mm / more < POINTS_PER_SPAN_MIN * p.min_span_mm {
            break;
        }
        over_target = Some(count);
        before_mm = deviation_mm;
        count = more as usize;
        last = None;
    }
    // The fewest spans within the share, between the last count over it and the first within
    // it: the step above overshoots by its own rounding, which the rounding noise changes.
    if let (Some(mut low), Some(within)) = (over_target, &last)
        && within.shape_mm <= target_mm
    {
        while count - low > 1 {
            let mid = (low + count) / 2;
            let trial = try_count(mid)?;
            if trial.shape_mm <= target_mm {
                count = mid;
                last = Some(trial);
            } else {
                low = mid;
            }
        }
    }
    // Where halving the spans over the band cannot keep it (they would get too short), a
    // few more uniform spans: a run one twin of a rounded program fits and the other does
    // not was otherwise fitted in two halves, with other spans all along.
    let refined = Refined {
        problem: p,
        total,
        fixed: fixed.len(),
        density,
    };
    for extra in 0..=EXTRA_COUNTS {
        let count = count + extra;
        if extra > 0 && free_mm / (count as f64) < POINTS_PER_SPAN_MIN * p.min_span_mm {
            break;
        }
        let (inner, lengths) = spans(count);
        let first = if extra == 0 { last.take() } else { None };
        if let Some(fitted) = refined.fit(inner, lengths, first) {
            return Some(fitted);
        }
    }
    None
}

/// Length of the end span next to a straight end where the programmed path's curvature is
/// `curvature_per_mm`, within the first (last) uniform span of `uniform_mm`, mm: where the
/// curvature is high it follows from the path, not from the count of uniform spans, which
/// the rounding of the coordinates changes; never shorter than the points' spacing.
fn end_span_mm(curvature_per_mm: f64, uniform_mm: f64, p: &Problem<'_>) -> f64 {
    let ramp_mm = libm::sqrt(3.0 * RAMP_SHARE * p.band_mm / curvature_per_mm);
    ramp_mm.clamp(p.min_span_mm.min(0.5 * uniform_mm), 0.5 * uniform_mm)
}

/// The span length that sets each span's penalty on `knots` before any span is halved for
/// the band, mm: `uniform_mm` under [`Smoothing::RunWide`], except for the first `fixed`
/// spans (a cut spline's, kept as they are), which take their own.
fn smoothing_lengths(
    knots: &[f64],
    fixed: usize,
    uniform_mm: f64,
    smoothing: Smoothing,
) -> Vec<f64> {
    let spans = knots.len() - 2 * DEGREE - 1;
    (0..spans)
        .map(|k| match smoothing {
            Smoothing::RunWide if k >= fixed => uniform_mm,
            _ => knots[DEGREE + k + 1] - knots[DEGREE + k],
        })
        .collect()
}

/// One fit on given knots: its control points, its deviation bound, the same bound on the
/// locally averaged vertex errors (what the uniform spans are chosen by) and the spans over
/// the band.
pub(super) struct Trial {
    knots: Vec<f64>,
    points: Vec<Point>,
    deviation_mm: f64,
    shape_mm: f64,
    over: Vec<usize>,
}

impl Trial {
    /// The fit of `p` on `knots`, each span's penalty set by its length in `smoothing_mm`.
    fn of(p: &Problem<'_>, knots: Vec<f64>, smoothing_mm: &[f64], density: f64) -> Option<Trial> {
        let points = solve(p, &knots, smoothing_mm, density)?;
        let d = deviation(p, &knots, &points);
        Some(Trial {
            knots,
            points,
            deviation_mm: d.bound_mm,
            shape_mm: d.shape_mm,
            over: d.over,
        })
    }
}

/// Cumulative chord lengths of the vertices, from 0.
pub(crate) fn chord_params(vertices: &[Point]) -> Vec<f64> {
    let mut t = Vec::with_capacity(vertices.len());
    let mut at = 0.0;
    t.push(0.0);
    for w in vertices.windows(2) {
        at += norm(&crate::point::sub(&w[1], &w[0]));
        t.push(at);
    }
    t
}

/// The clamped cubic knot vector with these interior knots on `[0, total]`.
pub(super) fn clamped(inner: &[f64], total: f64) -> Vec<f64> {
    let mut knots = Vec::with_capacity(inner.len() + 2 * (DEGREE + 1));
    knots.extend([0.0; DEGREE + 1]);
    knots.extend_from_slice(inner);
    knots.extend([total; DEGREE + 1]);
    knots
}
