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
//! Knots: uniform spans first (the first and last of them halved, [`HALVED_ENDS_FROM`]),
//! shortened all along the polyline while the fit uses more than
//! [`UNIFORM_SHARE`] of the band (similar neighbouring raster passes thus get similar
//! spans, where halving only the spans over the band would halve one pass and not the next
//! and leave a stripe), down to [`POINTS_PER_SPAN_MIN`] fitted point a span; then every span
//! still over the band is halved and the fit repeated. Halved spans hold two or three points
//! and let the fit follow the polyline's facets and noise (a kink in the curvature of 10-20 %
//! of the peak, which one twin of a rounded program gets and the other does not), so the
//! uniform spans go as short as their points allow before any is halved; no length in mm
//! limits them.
//! The uniform spans are judged by the vertex errors averaged over a few neighbours: the
//! rounding noise of single vertices would otherwise choose them, and a rounded program would
//! get other spans, and another curvature, than its exact twin.

use crate::banded::BandedSystem;
use crate::point::norm;
use alloc::vec::Vec;
use contour_geom::{AXES, Nurbs, Point};

/// Degree of the fitted splines.
const DEGREE: usize = 3;
/// Most rounds of knot insertion.
const MAX_ROUNDS: usize = 24;
/// Deviation the uniform spans aim under, as a share of the band.
const UNIFORM_SHARE: f64 = 0.5;
/// Most rounds of shortening the uniform spans.
const UNIFORM_ROUNDS: usize = 4;
/// Fewest fitted points per uniform span, on average over the polyline: the uniform spans may
/// get as short as the points' mean spacing. A chord-sampled run holds many more points a span
/// where its curvature is high, which is where the spans need to be short; a higher floor
/// left those spans to the halving, whose choice the rounding noise changes.
const POINTS_PER_SPAN_MIN: f64 = 1.0;
/// Fewest uniform spans whose end spans are halved from the start. At a straight end the
/// curvature must rise from zero within the first span (fall to it within the last): halved,
/// those spans follow it within the band at the count the rest of the run needs, where
/// whole ones made their error choose the count, and the rounding noise with it.
const HALVED_ENDS_FROM: usize = 3;
/// Smoothing length of the curvature-rate penalty, in lengths of the span it is measured by
/// ([`Smoothing`]).
const PENALTY_SHARE: f64 = 0.7;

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
    // of them halved.
    let uniform = |count: usize| -> Vec<f64> {
        let mut inner: Vec<f64> = Vec::with_capacity(count + 8);
        let mut at = 0.0;
        for s in fixed {
            at += s;
            inner.push(at);
        }
        let knot = |k: f64| fixed_mm + free_mm * k / count as f64;
        let halved_ends = count >= HALVED_ENDS_FROM;
        if halved_ends && fixed.is_empty() {
            inner.push(knot(0.5));
        }
        inner.extend((1..count).map(|k| knot(k as f64)));
        if halved_ends {
            inner.push(knot(count as f64 - 0.5));
        }
        inner
    };
    // Uniform spans, shortened while the fit uses more than its share of the band (a cubic
    // fit's error falls with the fourth power of the span) and that still helps.
    let mut count = (libm::ceil(free_mm / p.span_mm) as usize).max(needed);
    let target_mm = UNIFORM_SHARE * p.band_mm;
    let mut before_mm = f64::INFINITY;
    let mut last: Option<Trial> = None;
    for _ in 0..UNIFORM_ROUNDS {
        let knots = clamped(&uniform(count), total);
        let lengths = smoothing_lengths(&knots, fixed.len(), free_mm / count as f64, smoothing);
        let trial = Trial::of(p, knots, &lengths, density)?;
        let deviation_mm = trial.shape_mm;
        last = Some(trial);
        if deviation_mm <= target_mm || deviation_mm > 0.8 * before_mm {
            break;
        }
        let more = libm::ceil(count as f64 * 1.1 * libm::pow(deviation_mm / target_mm, 0.25));
        if free_mm / more < POINTS_PER_SPAN_MIN * p.min_span_mm {
            break;
        }
        before_mm = deviation_mm;
        count = more as usize;
        last = None;
    }
    let mut inner = uniform(count);
    let uniform_mm = free_mm / count as f64;
    let mut lengths =
        smoothing_lengths(&clamped(&inner, total), fixed.len(), uniform_mm, smoothing);
    for _ in 0..MAX_ROUNDS {
        let trial = match last.take() {
            Some(t) => t,
            None => Trial::of(p, clamped(&inner, total), &lengths, density)?,
        };
        if trial.over.is_empty() {
            let nurbs = Nurbs::non_rational(DEGREE, trial.knots, trial.points).ok()?;
            return Some(Fitted {
                nurbs,
                deviation_mm: trial.deviation_mm,
            });
        }
        let halved = spans_to_halve(&inner, total, &trial.over, fixed.len(), p.min_span_mm)?;
        let mut refined = Vec::with_capacity(inner.len() + halved.len());
        let mut refined_lengths = Vec::with_capacity(lengths.len() + halved.len());
        for span in 0..=inner.len() {
            let a = if span == 0 { 0.0 } else { inner[span - 1] };
            let b = inner.get(span).copied().unwrap_or(total);
            if halved.binary_search(&span).is_ok() {
                refined.push(0.5 * (a + b));
                refined_lengths.extend([0.5 * (b - a); 2]);
            } else {
                refined_lengths.push(lengths[span]);
            }
            if span < inner.len() {
                refined.push(b);
            }
        }
        inner = refined;
        lengths = refined_lengths;
    }
    None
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

/// The spans to halve (sorted) where the spans `over` (sorted) leave the band, with
/// `inner` the interior knots, `total` the parameter's end and the first `fixed` spans fixed:
/// each span over the band, or, where it is already shorter than twice `min_span_mm`, its
/// longer neighbours (a span next to one that cannot follow the data, as at a run's end,
/// where the curvature must rise from zero: the rise needs shorter spans beside it). `None`
/// when a fixed span is over or no span can be halved for one that is.
fn spans_to_halve(
    inner: &[f64],
    total: f64,
    over: &[usize],
    fixed: usize,
    min_span_mm: f64,
) -> Option<Vec<usize>> {
    let length = |span: usize| {
        let a = if span == 0 { 0.0 } else { inner[span - 1] };
        inner.get(span).copied().unwrap_or(total) - a
    };
    let can_halve =
        |span: usize| span >= fixed && span <= inner.len() && length(span) >= 2.0 * min_span_mm;
    let mut halved = Vec::with_capacity(over.len());
    for &span in over {
        if span < fixed {
            return None;
        }
        if can_halve(span) {
            halved.push(span);
            continue;
        }
        let before = halved.len();
        halved.extend(
            [span.checked_sub(1), Some(span + 1)]
                .into_iter()
                .flatten()
                .filter(|&k| can_halve(k)),
        );
        if halved.len() == before {
            return None;
        }
    }
    halved.sort_unstable();
    halved.dedup();
    Some(halved)
}

/// One fit on given knots: its control points, its deviation bound, the same bound on the
/// locally averaged vertex errors (what the uniform spans are chosen by) and the spans over
/// the band.
struct Trial {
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
fn clamped(inner: &[f64], total: f64) -> Vec<f64> {
    let mut knots = Vec::with_capacity(inner.len() + 2 * (DEGREE + 1));
    knots.extend([0.0; DEGREE + 1]);
    knots.extend_from_slice(inner);
    knots.extend([total; DEGREE + 1]);
    knots
}

/// The control points: the fixed ends, and the least-squares solution in between, with the
/// penalty of span `k` set by the length `smoothing_mm[k]`.
fn solve(p: &Problem<'_>, knots: &[f64], smoothing_mm: &[f64], density: f64) -> Option<Vec<Point>> {
    let n = knots.len() - DEGREE - 1;
    let spans = n - DEGREE;
    let span_len = |k: usize| knots[DEGREE + k + 1] - knots[DEGREE + k];
    let mut points: Vec<Point> = alloc::vec![[0.0; AXES]; n];
    // The ends: position, tangent and curvature.
    let along = |from: &Point, dir: &Point, d: f64| -> Point {
        core::array::from_fn(|a| from[a] + d * dir[a])
    };
    let q0 = p.vertices[0];
    match p.start {
        Start::Tangent(u) => {
            points[0] = q0;
            points[1] = along(&q0, u, span_len(0) / 3.0);
            points[2] = along(&points[1], u, (span_len(0) + span_len(1)) / 3.0);
        }
        Start::Joint(j) => points[..3].copy_from_slice(&j.points),
    }
    let qm = *p.vertices.last()?;
    let u = p.end_direction;
    let (last, before) = (span_len(spans - 1), span_len(spans - 2));
    points[n - 1] = qm;
    points[n - 2] = along(&qm, &u, -last / 3.0);
    points[n - 3] = along(&points[n - 2], &u, -(last + before) / 3.0);
    let free = n - 6;
    if free == 0 {
        return Some(points);
    }
    let mut sys = BandedSystem::new(free);
    // One residual row: weight, the basis values of control points first..first+3, target.
    let mut row = |weight: f64, first: usize, basis: &[f64; 4], target: &Point, pts: &[Point]| {
        let mut fixed_part = *target;
        for (c, b) in basis.iter().enumerate() {
            let j = first + c;
            if !(3..n - 3).contains(&j) {
                for a in 0..AXES {
                    fixed_part[a] -= b * pts[j][a];
                }
            }
        }
        for (c, bc) in basis.iter().enumerate() {
            let j = first + c;
            if !(3..n - 3).contains(&j) {
                continue;
            }
            sys.add_rhs(j - 3, weight * bc, &fixed_part);
            for (d, bd) in basis.iter().enumerate().take(c + 1) {
                let k = first + d;
                if (3..n - 3).contains(&k) {
                    sys.add(j - 3, k - 3, weight * bc * bd);
                }
            }
        }
    };
    let mut span = DEGREE;
    for (t, q) in p.params.iter().zip(p.vertices).skip(1) {
        span = find_span(knots, span, *t);
        row(1.0, span - DEGREE, &values(knots, span, *t), q, &points);
    }
    // The penalty on the curvature rate: ∫ |C'''|², C''' constant on each span, with the
    // smoothing length a share of the span.
    let zero = [0.0; AXES];
    for k in DEGREE..DEGREE + spans {
        let (a, b) = (knots[k], knots[k + 1]);
        let d = basis(knots, k, 0.5 * (a + b));
        let length = PENALTY_SHARE * smoothing_mm[k - DEGREE];
        let weight = density * libm::pow(length, 6.0) * (b - a);
        row(weight, k - DEGREE, &d[3], &zero, &points);
    }
    let solved = sys.solve()?;
    points[3..n - 3].copy_from_slice(&solved);
    Some(points)
}

/// How far a fit strays from the polyline.
struct Deviation {
    /// The largest deviation bound over the lines (see the module docs), mm.
    bound_mm: f64,
    /// The same bound with each vertex error averaged over its [`SHAPE_WINDOW`] neighbours
    /// on either side: the rounding noise of single vertices mostly averages out of it, the
    /// fit's own shape error does not, mm.
    shape_mm: f64,
    /// The spans, in order, that lines over the band touch.
    over: Vec<usize>,
}

/// Neighbours on either side a vertex error is averaged over for [`Deviation::shape_mm`].
const SHAPE_WINDOW: usize = 3;

/// How far the fit `points` on `knots` strays from the polyline of `p`.
fn deviation(p: &Problem<'_>, knots: &[f64], points: &[Point]) -> Deviation {
    let (vertices, params) = (p.vertices, p.params);
    let spans = knots.len() - 2 * DEGREE - 1;
    // |C''| at every knot of the domain.
    let curvature: Vec<f64> = (0..=spans)
        .map(|s| {
            let t = knots[DEGREE + s];
            let k = find_span(knots, DEGREE + s.min(spans - 1), t);
            norm(&combine(&basis(knots, k, t)[2], &points[k - DEGREE..]))
        })
        .collect();
    // The vertex errors, and for each line the spans it crosses and its chord term.
    let mut errors: Vec<Point> = Vec::with_capacity(params.len());
    errors.push(crate::point::sub(&points[0], &vertices[0]));
    let mut lines: Vec<LineSpans> = Vec::with_capacity(params.len());
    // Each line starts in the span the line before ended in.
    let mut span = find_span(knots, DEGREE, params[0]);
    for i in 1..params.len() {
        let (t0, t1) = (params[i - 1], params[i]);
        let first = span - DEGREE;
        span = find_span(knots, span, t1);
        let at = combine(&values(knots, span, t1), &points[span - DEGREE..]);
        errors.push(crate::point::sub(&at, &vertices[i]));
        let last = span - DEGREE;
        let bend = (first..=last)
            .map(|s| curvature[s].max(curvature[s + 1]))
            .fold(0.0, f64::max);
        lines.push(LineSpans {
            first,
            last,
            chord_mm: (t1 - t0) * (t1 - t0) / 8.0 * bend,
        });
    }
    let averaged = moving_average(&errors, SHAPE_WINDOW);
    let mut d = Deviation {
        bound_mm: 0.0,
        shape_mm: 0.0,
        over: Vec::new(),
    };
    for (i, line) in lines.iter().enumerate() {
        let bound = norm(&errors[i]).max(norm(&errors[i + 1])) + line.chord_mm;
        let shape = norm(&averaged[i]).max(norm(&averaged[i + 1])) + line.chord_mm;
        d.bound_mm = d.bound_mm.max(bound);
        d.shape_mm = d.shape_mm.max(shape);
        if bound > p.band_of(i) {
            for s in line.first..=line.last {
                if d.over.last().is_none_or(|&l| l < s) {
                    d.over.push(s);
                }
            }
        }
    }
    d
}

/// The spans a line of the polyline crosses, and the chord term of its deviation bound, mm.
struct LineSpans {
    first: usize,
    last: usize,
    chord_mm: f64,
}

/// Each of `errors` averaged with up to `half` neighbours on either side (fewer at the ends).
fn moving_average(errors: &[Point], half: usize) -> Vec<Point> {
    let mut sum = [0.0; AXES];
    let mut out = Vec::with_capacity(errors.len());
    let (mut from, mut to) = (0, 0);
    for i in 0..errors.len() {
        while to < errors.len() && to <= i + half {
            (0..AXES).for_each(|a| sum[a] += errors[to][a]);
            to += 1;
        }
        while from + half < i {
            (0..AXES).for_each(|a| sum[a] -= errors[from][a]);
            from += 1;
        }
        let n = (to - from) as f64;
        out.push(core::array::from_fn(|a| sum[a] / n));
    }
    out
}

/// `Σ basis[c] · points[c]`.
fn combine(basis: &[f64; 4], points: &[Point]) -> Point {
    core::array::from_fn(|a| (0..4).map(|c| basis[c] * points[c][a]).sum())
}

/// The knot index `k` with `knots[k] ≤ t < knots[k + 1]` (the last span for `t` at the end),
/// searching forward from `from`.
fn find_span(knots: &[f64], from: usize, t: f64) -> usize {
    let last = knots.len() - DEGREE - 2;
    let mut k = from.clamp(DEGREE, last);
    while k > DEGREE && knots[k] > t {
        k -= 1;
    }
    while k < last && knots[k + 1] <= t {
        k += 1;
    }
    k
}

/// Values of the four cubic basis functions that are nonzero on span `k` at `t`.
fn values(knots: &[f64], k: usize, t: f64) -> [f64; 4] {
    let mut n = [0.0; 4];
    let mut left = [0.0; 4];
    let mut right = [0.0; 4];
    n[0] = 1.0;
    for j in 1..=DEGREE {
        left[j] = t - knots[k + 1 - j];
        right[j] = knots[k + j] - t;
        let mut saved = 0.0;
        for r in 0..j {
            let temp = n[r] / (right[r + 1] + left[j - r]);
            n[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        n[j] = saved;
    }
    n
}

/// Values and first to third derivatives of the four cubic basis functions that are nonzero
/// on span `k` at `t` (Cox–de Boor with derivatives).
fn basis(knots: &[f64], k: usize, t: f64) -> [[f64; 4]; 4] {
    let mut ndu = [[0.0; 4]; 4];
    let mut left = [0.0; 4];
    let mut right = [0.0; 4];
    ndu[0][0] = 1.0;
    for j in 1..=DEGREE {
        left[j] = t - knots[k + 1 - j];
        right[j] = knots[k + j] - t;
        let mut saved = 0.0;
        for r in 0..j {
            ndu[j][r] = right[r + 1] + left[j - r];
            let temp = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    let mut out = [[0.0; 4]; 4];
    for j in 0..=DEGREE {
        out[0][j] = ndu[j][DEGREE];
    }
    let mut a = [[0.0; 4]; 2];
    for r in 0..=DEGREE {
        let (mut s1, mut s2) = (0, 1);
        a[0][0] = 1.0;
        for d in 1..=DEGREE {
            let mut value = 0.0;
            let rk = r as isize - d as isize;
            let pk = DEGREE - d;
            if r >= d {
                let rk = rk as usize;
                a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
                value = a[s2][0] * ndu[rk][pk];
            }
            let j1 = if rk >= -1 { 1 } else { (-rk) as usize };
            let j2 = if r <= pk + 1 { d - 1 } else { DEGREE - r };
            for j in j1..=j2 {
                let idx = (rk + j as isize) as usize;
                a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][idx];
                value += a[s2][j] * ndu[idx][pk];
            }
            if r <= pk {
                a[s2][d] = -a[s1][d - 1] / ndu[pk + 1][r];
                value += a[s2][d] * ndu[r][pk];
            }
            out[d][r] = value;
            core::mem::swap(&mut s1, &mut s2);
        }
    }
    let mut factor = DEGREE as f64;
    for (d, row) in out.iter_mut().enumerate().skip(1) {
        for v in row.iter_mut() {
            *v *= factor;
        }
        factor *= (DEGREE - d) as f64;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use contour_geom::Parametric;

    fn p(x: f64, y: f64) -> Point {
        [x, y, 0.0, 0.0, 0.0, 0.0]
    }

    /// The basis functions and their derivatives agree with the geometry kernel's NURBS.
    #[test]
    fn basis_matches_the_kernel() {
        let knots = alloc::vec![0.0, 0.0, 0.0, 0.0, 0.7, 1.5, 2.0, 3.1, 3.1, 3.1, 3.1];
        let points: Vec<Point> = (0..7).map(|i| p(i as f64, (i * i % 5) as f64)).collect();
        let nurbs = Nurbs::non_rational(3, knots.clone(), points.clone()).unwrap();
        for k in 0..=40 {
            let t = 3.1 * k as f64 / 40.0;
            let span = find_span(&knots, DEGREE, t);
            let b = basis(&knots, span, t);
            assert_eq!(values(&knots, span, t), b[0]);
            let d = nurbs.derivs(t);
            for (order, want) in [(0, d.p), (1, d.d1), (2, d.d2), (3, d.d3)] {
                let got = combine(&b[order], &points[span - DEGREE..]);
                for a in 0..2 {
                    assert!(
                        (got[a] - want[a]).abs() < 1e-9,
                        "t {t} order {order}: {got:?} vs {want:?}"
                    );
                }
            }
        }
    }

    /// Noisy points along a gentle arc: the fit keeps the band and averages the noise (its
    /// curvature stays near the arc's, where interpolating the points would not).
    #[test]
    fn a_fit_averages_rounding_noise_inside_the_band() {
        let radius = 50.0;
        let vertices: Vec<Point> = (0..=400)
            .map(|i| {
                let a = 0.05 * i as f64 / radius;
                let round = |v: f64| libm::round(v * 1000.0) / 1000.0;
                p(
                    round(radius * libm::sin(a)),
                    round(radius * (1.0 - libm::cos(a))),
                )
            })
            .collect();
        let last = vertices.len() - 1;
        let end = 0.05 * last as f64 / radius;
        let params = chord_params(&vertices);
        let problem = Problem {
            vertices: &vertices,
            params: &params,
            start: &Start::Tangent(p(1.0, 0.0)),
            end_direction: p(libm::cos(end), libm::sin(end)),
            band_mm: 0.005,
            span_mm: 2.0,
            min_span_mm: 0.05,
            ends: [OffLines::default(); 2],
        };
        let fitted = fit(&problem).expect("fits");
        assert!(fitted.deviation_mm <= 0.005);
        // Every vertex within the band, checked directly on a fine sampling.
        let n = &fitted.nurbs;
        for (t, v) in params.iter().zip(&vertices) {
            let e = norm(&crate::point::sub(&n.eval(*t), v));
            assert!(e <= fitted.deviation_mm + 1e-12, "vertex off by {e}");
        }
        // Curvature within 10 % of the arc's away from the ends.
        let curve = contour_geom::Curve::from(n.clone());
        let len = curve.length();
        for k in 1..100 {
            let s = len * (0.2 + 0.6 * k as f64 / 100.0);
            let kappa = curve.curvature_at_s(s);
            assert!(
                (kappa * radius - 1.0).abs() < 0.1,
                "curvature {kappa} at {s}"
            );
        }
    }

    /// A band used up by the straight ends (zero or less, on every line or on the lines of
    /// both ends together) fits nothing, and says so.
    #[test]
    fn no_band_no_fit() {
        let vertices: Vec<Point> = (0..=40).map(|i| p(0.05 * i as f64, 0.0)).collect();
        let params = chord_params(&vertices);
        let off = |deviation_mm| OffLines {
            lines: 40,
            deviation_mm,
        };
        for (band_mm, ends) in [
            (0.0, [OffLines::default(); 2]),
            (-0.001, [OffLines::default(); 2]),
            (f64::NAN, [OffLines::default(); 2]),
            (0.01, [off(0.006), off(0.004)]),
        ] {
            let problem = Problem {
                vertices: &vertices,
                params: &params,
                start: &Start::Tangent(p(1.0, 0.0)),
                end_direction: p(1.0, 0.0),
                band_mm,
                span_mm: 2.0,
                min_span_mm: 0.05,
                ends,
            };
            assert!(fit(&problem).is_none(), "band {band_mm}");
        }
    }

    /// A straight end's deviation lowers the band of the lines at its own end only.
    #[test]
    fn an_end_lowers_the_band_of_its_own_lines() {
        let vertices: Vec<Point> = (0..=40).map(|i| p(0.05 * i as f64, 0.0)).collect();
        let params = chord_params(&vertices);
        let problem = Problem {
            vertices: &vertices,
            params: &params,
            start: &Start::Tangent(p(1.0, 0.0)),
            end_direction: p(1.0, 0.0),
            band_mm: 0.01,
            span_mm: 2.0,
            min_span_mm: 0.05,
            ends: [
                OffLines {
                    lines: 3,
                    deviation_mm: 0.002,
                },
                OffLines {
                    lines: 2,
                    deviation_mm: 0.001,
                },
            ],
        };
        let bands: Vec<f64> = (0..40).map(|i| problem.band_of(i)).collect();
        assert!(
            bands[..3].iter().all(|&b| (b - 0.008).abs() < 1e-15),
            "{bands:?}"
        );
        assert!(bands[3..38].iter().all(|&b| b == 0.01), "{bands:?}");
        assert!(
            bands[38..].iter().all(|&b| (b - 0.009).abs() < 1e-15),
            "{bands:?}"
        );
    }
}
