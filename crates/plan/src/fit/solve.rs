//! One least-squares fit on given knots, and how far it strays from the polyline.

use super::{DEGREE, Problem, Start};
use crate::banded::BandedSystem;
use crate::point::norm;
use alloc::vec::Vec;
use contour_geom::{AXES, Point};

/// Smoothing length of the curvature-rate penalty, in lengths of the span it is measured by
/// (`Smoothing`). Rounded programs and their exact twins: 0.7 left the largest curvature gap
/// above a tenth of the peak on 1.4 % of the cases, 0.9 on 0.9 %, 1.0 on 1.2 %.
const PENALTY_SHARE: f64 = 0.9;

/// The control points: the fixed ends, and the least-squares solution in between, with the
/// penalty of span `k` set by the length `smoothing_mm[k]`.
pub(super) fn solve(
    p: &Problem<'_>,
    knots: &[f64],
    smoothing_mm: &[f64],
    density: f64,
) -> Option<Vec<Point>> {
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
pub(super) struct Deviation {
    /// The largest deviation bound over the lines (see the module docs), mm.
    pub bound_mm: f64,
    /// The same bound with each vertex error averaged over its [`SHAPE_WINDOW`] neighbours
    /// on either side: the rounding noise of single vertices mostly averages out of it, the
    /// fit's own shape error does not, mm.
    pub shape_mm: f64,
    /// The spans, in order, that lines over the band touch.
    pub over: Vec<usize>,
}

/// Neighbours on either side a vertex error is averaged over for [`Deviation::shape_mm`].
const SHAPE_WINDOW: usize = 3;

/// How far the fit `points` on `knots` strays from the polyline of `p`.
pub(super) fn deviation(p: &Problem<'_>, knots: &[f64], points: &[Point]) -> Deviation {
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
pub(super) fn combine(basis: &[f64; 4], points: &[Point]) -> Point {
    core::array::from_fn(|a| (0..4).map(|c| basis[c] * points[c][a]).sum())
}

/// The knot index `k` with `knots[k] ≤ t < knots[k + 1]` (the last span for `t` at the end),
/// searching forward from `from`.
pub(super) fn find_span(knots: &[f64], from: usize, t: f64) -> usize {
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
pub(super) fn values(knots: &[f64], k: usize, t: f64) -> [f64; 4] {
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
pub(super) fn basis(knots: &[f64], k: usize, t: f64) -> [[f64; 4]; 4] {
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
