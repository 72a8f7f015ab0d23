//! The straight ends of a run of dense lines, where its spline joins the path.
//!
//! A straight end leaves the run's end vertex along the path's tangent there, as the
//! programmed points give it: a cubic fitted by least squares to the vertices of the first
//! few millimetres (through the end vertex), its tangent taken half way along the straight
//! end. One rounded line, or a chord over a few of them, points up to a degree off; the
//! spline would leave along that error and bend back over millimetres, and the bend would
//! change with every rounding. The fitted tangent averages the rounding away. The cubic
//! follows a curvature that changes along the window, as at the end of a lobe whose curvature
//! falls to zero at a corner: a quadratic there fits the mean curvature of the window and
//! tilts its tangent by up to 1.5°, which the spline then has to bend back from inside the
//! band. Where the path beyond the end vertex can follow a move ([`Corner::Free`]), the cubic
//! is not held to pass through the vertex, and the straight end starts where it puts it.

use crate::point::{distance_to_segment, dot, norm, sub, unit};
use contour_geom::{AXES, Point};

/// Longest straight end, mm.
pub(crate) const CHORD_MM: f64 = 2.0;
/// The stretch of vertices the curvature is first estimated on, mm.
const FIRST_WINDOW_MM: f64 = 2.0;
/// Shortest and longest stretch of vertices the tangent is fitted to, mm. Where the curvature
/// is low the window is the longest: the tangent's rounding noise falls with its length, and
/// the spline, which leaves along the tangent with zero curvature, bends to the data within
/// its first span by as much as the tangent is off.
const WINDOW_MM: [f64; 2] = [0.5, 8.0];
/// How far a circle of the estimated curvature may stray from the fitted polynomial over the
/// window, mm: the window is as long as that allows.
const MODEL_ERROR_MM: f64 = 0.0005;

/// A straight end: over the first `lines` lines of the run, in `direction` (a unit vector
/// from the end vertex into the run), `length_mm` long, within `deviation_mm` of the lines'
/// vertices it replaces.
pub(crate) struct StraightEnd {
    /// Where it starts: the end vertex, or where the fitted cubic puts it when the vertex may
    /// move ([`Corner::Free`]).
    pub corner: Point,
    pub lines: usize,
    pub direction: Point,
    pub length_mm: f64,
    pub deviation_mm: f64,
    /// The programmed path's curvature where the spline meets the straight end (half way
    /// along it), from the fitted cubic, 1/mm; 0 when no cubic could be fitted.
    pub curvature_per_mm: f64,
}

impl StraightEnd {
    /// The end of the straight end's first half from its corner: where the spline starts (or
    /// ends).
    pub(crate) fn half_way(&self) -> Point {
        core::array::from_fn(|i| self.corner[i] + 0.5 * self.length_mm * self.direction[i])
    }
}

/// A candidate straight end with the deviation of the fitted polynomial from it at the
/// vertices' chord lengths, mm: what its length is judged by, so that the rounding of the
/// vertices does not choose it.
struct Judged {
    end: StraightEnd,
    smooth_deviation_mm: f64,
}

/// How far the vertices themselves may stray from a straight end, in shares of what the fitted
/// polynomial may: the rounding of the coordinates on top of the polynomial's deviation.
const VERTEX_SHARE: f64 = 2.0;

/// Whether a run's end vertex stays where it is programmed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Corner {
    /// It stays: the path beyond it cannot follow a move.
    Pinned,
    /// It may move, by at most this far (mm), to where the cubic fitted to the run's vertices
    /// puts it: a programmed line beyond it follows. The path passes through the vertex, which
    /// the rounding of the coordinates moves by up to a few micrometres, and bending into it
    /// over the run's last millimetre or two otherwise takes a tenth of a gentle run's
    /// curvature.
    Free(f64),
}

/// The straight end over the first of `vertices` (a run's vertices, in the direction the end
/// is taken): as long as the fitted cubic stays within `allowed_mm` of it (at the vertices'
/// chord lengths), at most `max_lines` lines and [`CHORD_MM`], shorter while a vertex strays
/// further than [`VERTEX_SHARE`] times that; the first line along itself when none does.
/// Judged by the cubic, not by the vertices, its length does not change with the rounding of
/// the coordinates. The tangent is fitted to up to `2 · max_lines` lines, over a
/// window as long as the curvature (first estimated by a quadratic) allows
/// ([`MODEL_ERROR_MM`]).
pub(crate) fn straight_end(
    vertices: &[Point],
    max_lines: usize,
    allowed_mm: f64,
    corner: Corner,
) -> StraightEnd {
    let max_lines = max_lines.max(1).min(vertices.len() - 1);
    let window = &vertices[..=(2 * max_lines).min(vertices.len() - 1)];
    let tangent = fitted(window, 3, corner);
    let along_itself = StraightEnd {
        corner: vertices[0],
        lines: 1,
        direction: unit(&sub(&vertices[1], &vertices[0])),
        length_mm: norm(&sub(&vertices[1], &vertices[0])),
        deviation_mm: 0.0,
        curvature_per_mm: 0.0,
    };
    let Some(tangent) = tangent else {
        return along_itself;
    };
    // The longest straight end the fitted cubic allows, rounded down to a vertex; shorter
    // while the vertices stray further than allowed.
    let longest_mm = CHORD_MM.min(tangent.chord_within_mm(allowed_mm, CHORD_MM));
    let mut s = 0.0;
    let mut lines = 1;
    for k in 2..=max_lines {
        s += norm(&sub(&vertices[k - 1], &vertices[k - 2]));
        if s + norm(&sub(&vertices[k], &vertices[k - 1])) > longest_mm {
            break;
        }
        lines = k;
    }
    (1..=lines)
        .rev()
        .filter_map(|k| tangent.straight_end(&vertices[..=k]))
        .find(|e| {
            e.smooth_deviation_mm <= allowed_mm && e.end.deviation_mm <= VERTEX_SHARE * allowed_mm
        })
        .map(|e| e.end)
        .unwrap_or(along_itself)
}

/// The polynomial of `degree` fitted to the first of `vertices` over a window as long as the
/// curvature there (estimated by a quadratic over [`FIRST_WINDOW_MM`]) allows, through the
/// first vertex unless the `corner` is free to move (and the fit moves it at most that far).
fn fitted(vertices: &[Point], degree: usize, corner: Corner) -> Option<Polynomial> {
    let first = Polynomial::fit(vertices, FIRST_WINDOW_MM, 2, false)?;
    let curvature = first.curvature_per_mm();
    let window_mm = libm::pow(
        8.0 * MODEL_ERROR_MM / (curvature * curvature * curvature),
        0.25,
    );
    let window_mm = window_mm.clamp(WINDOW_MM[0], WINDOW_MM[1]);
    let through = || Polynomial::fit(vertices, window_mm, degree, false);
    let Corner::Free(most_mm) = corner else {
        return through();
    };
    Polynomial::fit(vertices, window_mm, degree, true)
        .filter(|p| norm(&p.offset) <= most_mm)
        .or_else(through)
}

/// Most coefficients of a [`Polynomial`] (a cubic).
const MAX_DEGREE: usize = 3;
/// Most unknowns of its fit: the coefficients and the offset.
const MAX_UNKNOWNS: usize = MAX_DEGREE + 1;

/// `p(s) = p_0 + o + Σ_k c_k·s^k` (k = 1 ..= degree, degree 2 or 3) in the chord length `s`
/// from the first vertex `p_0`, through it unless fitted with an offset `o`.
struct Polynomial {
    /// `c_1 ..= c_3` (zero above the degree).
    c: [Point; MAX_DEGREE],
    /// `o`: where the polynomial starts, from the first vertex.
    offset: Point,
}

impl Polynomial {
    /// The least-squares polynomial of `degree` (2 or 3) through the first of `vertices`, or
    /// with an offset from it (`offset`), fitted to those within `window_mm` of chord length
    /// (at least `degree + 1` after the first); `None` when there are too few or they leave it
    /// undetermined.
    fn fit(vertices: &[Point], window_mm: f64, degree: usize, offset: bool) -> Option<Polynomial> {
        let degree = degree.clamp(1, MAX_DEGREE);
        // Unknowns: the offset (when fitted), then c_1 ..= c_degree. Normal equations:
        // a[j][k] = Σ φ_j φ_k, rhs[j] = Σ φ_j·d, φ the powers of s the unknowns multiply.
        let first = usize::from(!offset);
        let n = degree + 1 - first;
        let mut a = [[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS];
        let mut rhs = [[0.0; AXES]; MAX_UNKNOWNS];
        let mut add = |s: f64, d: &Point| {
            let powers = [1.0, s, s * s, s * s * s];
            let phi = &powers[first..first + n];
            for j in 0..n {
                for k in 0..n {
                    a[j][k] += phi[j] * phi[k];
                }
                for (r, x) in rhs[j].iter_mut().zip(d) {
                    *r += phi[j] * x;
                }
            }
        };
        if offset {
            add(0.0, &[0.0; AXES]);
        }
        let (mut s, mut taken) = (0.0, 0);
        for w in vertices.windows(2) {
            s += norm(&sub(&w[1], &w[0]));
            if s > window_mm && taken > degree {
                break;
            }
            taken += 1;
            add(s, &sub(&w[1], &vertices[0]));
        }
        if taken <= degree {
            return None;
        }
        let solved = solve_normal(a, rhs, n)?;
        let mut c = [[0.0; AXES]; MAX_DEGREE];
        c[..degree].copy_from_slice(&solved[1 - first..n]);
        let offset = if offset { solved[0] } else { [0.0; AXES] };
        Some(Polynomial { c, offset })
    }

    /// The unit tangent at half of `length_mm`; `None` where it vanishes.
    fn direction_half_way(&self, length_mm: f64) -> Option<Point> {
        let h = 0.5 * length_mm;
        let t: Point = core::array::from_fn(|i| {
            self.c[0][i] + 2.0 * self.c[1][i] * h + 3.0 * self.c[2][i] * h * h
        });
        (norm(&t) > 0.0).then(|| unit(&t))
    }

    /// The point at chord length `s` from `start` (the first vertex).
    fn point_at(&self, start: &Point, s: f64) -> Point {
        core::array::from_fn(|i| {
            start[i] + self.offset[i] + s * (self.c[0][i] + s * (self.c[1][i] + s * self.c[2][i]))
        })
    }

    /// Half the second derivative at `s`, across the start tangent, mm⁻¹.
    fn bend_at(&self, s: f64) -> f64 {
        let a = unit(&self.c[0]);
        let half: Point = core::array::from_fn(|i| self.c[1][i] + 3.0 * self.c[2][i] * s);
        let along = dot(&half, &a);
        norm(&core::array::from_fn(|i| half[i] - along * a[i]))
    }

    /// The curvature at chord length `s`, 1/mm.
    fn curvature_at(&self, s: f64) -> f64 {
        let d1: Point = core::array::from_fn(|i| {
            self.c[0][i] + s * (2.0 * self.c[1][i] + 3.0 * s * self.c[2][i])
        });
        let d2: Point = core::array::from_fn(|i| 2.0 * self.c[1][i] + 6.0 * s * self.c[2][i]);
        let speed2 = dot(&d1, &d1);
        if speed2 <= 0.0 {
            return 0.0;
        }
        let along = dot(&d2, &d1) / speed2;
        let normal: Point = core::array::from_fn(|i| d2[i] - along * d1[i]);
        norm(&normal) / speed2
    }

    /// The curvature at the start, 1/mm.
    fn curvature_per_mm(&self) -> f64 {
        self.curvature_at(0.0)
    }

    /// The longest chord from the start, up to `up_to_mm`, that stays within `allowed_mm` of
    /// the polynomial, mm: a curve strays at most `max |p''⊥| L² / 8` from its chord of length
    /// `L`, and `p''` is linear in `s`, so its largest norm over `[0, L]` is at an end. `L` is
    /// first taken from the bend at the start: the cubic term, extrapolated far past the
    /// window the polynomial was fitted to, is mostly the rounding noise of the vertices.
    fn chord_within_mm(&self, allowed_mm: f64, up_to_mm: f64) -> f64 {
        let within = |bend: f64| (2.0 * libm::sqrt(allowed_mm / bend)).min(up_to_mm);
        let start = self.bend_at(0.0);
        within(start.max(self.bend_at(within(start))))
    }

    /// The straight end from the polynomial's start (the first of `vertices`, moved by the
    /// offset) to the last vertex along the tangent half way, with its deviation from the
    /// vertices; `None` where the tangent vanishes or turns back.
    fn straight_end(&self, vertices: &[Point]) -> Option<Judged> {
        let (first, end) = (&vertices[0], &vertices[vertices.len() - 1]);
        let corner: Point = core::array::from_fn(|i| first[i] + self.offset[i]);
        let direction = self.direction_half_way(norm(&sub(end, &corner)))?;
        let length_mm = dot(&sub(end, &corner), &direction);
        if length_mm <= 0.0 {
            return None;
        }
        let to: Point = core::array::from_fn(|i| corner[i] + length_mm * direction[i]);
        let deviation_mm = vertices[1..]
            .iter()
            .map(|p| distance_to_segment(p, &corner, &to))
            .fold(0.0, f64::max);
        let mut s = 0.0;
        let mut smooth_deviation_mm: f64 = 0.0;
        for w in vertices.windows(2) {
            s += norm(&sub(&w[1], &w[0]));
            let on = self.point_at(first, s);
            smooth_deviation_mm = smooth_deviation_mm.max(distance_to_segment(&on, &corner, &to));
        }
        Some(Judged {
            end: StraightEnd {
                corner,
                lines: vertices.len() - 1,
                direction,
                length_mm,
                deviation_mm,
                curvature_per_mm: self.curvature_at(0.5 * length_mm),
            },
            smooth_deviation_mm,
        })
    }
}

/// The solution of the `n`×`n` normal equations `a · c = rhs` (one right-hand side per axis)
/// by Gaussian elimination with partial pivoting; `None` when a pivot vanishes against the
/// matrix's scale.
fn solve_normal(
    mut a: [[f64; MAX_UNKNOWNS]; MAX_UNKNOWNS],
    mut rhs: [Point; MAX_UNKNOWNS],
    n: usize,
) -> Option<[Point; MAX_UNKNOWNS]> {
    let scale = (0..n).map(|j| a[j][j]).fold(0.0, f64::max);
    for col in 0..n {
        let pivot = (col..n).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))?;
        let size = a[pivot][col].abs();
        if size.is_nan() || size <= 1e-12 * scale {
            return None;
        }
        a.swap(col, pivot);
        rhs.swap(col, pivot);
        for row in col + 1..n {
            let f = a[row][col] / a[col][col];
            let above = a[col];
            for (x, y) in a[row][col..n].iter_mut().zip(&above[col..n]) {
                *x -= f * y;
            }
            let pivot_rhs = rhs[col];
            for (r, x) in rhs[row].iter_mut().zip(&pivot_rhs) {
                *r -= f * x;
            }
        }
    }
    let mut c = [[0.0; AXES]; MAX_UNKNOWNS];
    for row in (0..n).rev() {
        for i in 0..AXES {
            let known: f64 = (row + 1..n).map(|k| a[row][k] * c[k][i]).sum();
            c[row][i] = (rhs[row][i] - known) / a[row][row];
        }
    }
    Some(c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec::Vec;

    /// Points every 0.05 mm along a circle of `radius_mm` from the origin (tangent +X, turning
    /// left), rounded to `step_mm`.
    fn rounded_arc(radius_mm: f64, step_mm: f64, count: usize) -> Vec<Point> {
        let round = |v: f64| libm::round(v / step_mm) * step_mm;
        (0..=count)
            .map(|i| {
                let a = 0.05 * i as f64 / radius_mm;
                let mut q = [0.0; 6];
                q[0] = round(radius_mm * libm::sin(a));
                q[1] = round(radius_mm * (1.0 - libm::cos(a)));
                q
            })
            .collect()
    }

    /// The angle between the straight end and the circle's tangent half way along it, rad.
    fn tangent_error(e: &StraightEnd, radius_mm: f64) -> f64 {
        let a = 0.5 * e.length_mm / radius_mm;
        let dot = e.direction[0] * libm::cos(a) + e.direction[1] * libm::sin(a);
        libm::acos(dot.min(1.0))
    }

    /// Rounded to 4 decimals of an inch, a chord over the straight end's vertices may point
    /// `2·√2·0.00254 mm / length` off; the fitted tangent is ten times closer, on circles of
    /// 3 to 200 mm radius.
    #[test]
    fn the_fitted_tangent_averages_the_rounding() {
        for radius_mm in [3.0, 10.0, 50.0, 200.0] {
            let vertices = rounded_arc(radius_mm, 0.00254, 200);
            let e = straight_end(&vertices, 50, 0.0025, Corner::Pinned);
            let chord_worst = 2.0 * core::f64::consts::SQRT_2 * 0.00254 / e.length_mm;
            assert!(
                tangent_error(&e, radius_mm) < 0.1 * chord_worst,
                "radius {radius_mm}: {} rad",
                tangent_error(&e, radius_mm)
            );
            assert!(
                e.deviation_mm <= VERTEX_SHARE * 0.0025,
                "radius {radius_mm}"
            );
            assert!(e.length_mm <= CHORD_MM);
        }
    }

    /// The straight end of a circle rounded to 4 decimals of an inch is as long as that of
    /// the exact circle, within one line: the fitted cubic judges it, not the rounded
    /// vertices, whose noise alone nearly fills the allowance (radius 3 to 200 mm); the exact
    /// circle's vertices stay within the allowance itself.
    #[test]
    fn the_rounding_does_not_choose_the_straight_ends_length() {
        for radius_mm in [3.0, 10.0, 20.0, 50.0, 200.0] {
            let rounded = straight_end(
                &rounded_arc(radius_mm, 0.00254, 200),
                50,
                0.0025,
                Corner::Pinned,
            );
            let exact = straight_end(
                &rounded_arc(radius_mm, 1e-12, 200),
                50,
                0.0025,
                Corner::Pinned,
            );
            assert!(
                rounded.lines.abs_diff(exact.lines) <= 1,
                "radius {radius_mm}: {} lines rounded, {} exact",
                rounded.lines,
                exact.lines
            );
            // Without rounding the vertices lie on the cubic: they keep its allowance.
            assert!(
                exact.deviation_mm <= 0.0025,
                "radius {radius_mm}: {}",
                exact.deviation_mm
            );
        }
    }

    /// Points every 0.1 mm along a curve whose curvature grows as `rate · s` from the origin
    /// (tangent +X, turning left): the end of a lobe whose curvature falls to zero at its
    /// corner, seen from the corner.
    fn lobe_end(rate_per_mm2: f64, count: usize) -> Vec<Point> {
        let (step, substeps) = (0.1, 100);
        let h = step / substeps as f64;
        let mut q = [0.0; 6];
        let mut out = alloc::vec![q];
        for i in 0..count * substeps {
            let s = (i as f64 + 0.5) * h;
            let heading = 0.5 * rate_per_mm2 * s * s;
            q[0] += h * libm::cos(heading);
            q[1] += h * libm::sin(heading);
            if (i + 1) % substeps == 0 {
                out.push(q);
            }
        }
        out
    }

    /// Where the curvature falls linearly to zero at the end vertex (0.02-0.08 /mm per mm),
    /// the straight end leaves along the curve's tangent half way along it, within 0.01°; a
    /// quadratic fitted to the same window follows the window's mean curvature and tilts by
    /// over 0.3° (0.5-0.6°).
    #[test]
    fn the_fitted_tangent_follows_a_curvature_that_falls_to_zero() {
        for rate in [0.02, 0.05, 0.08] {
            let vertices = lobe_end(rate, 60);
            let e = straight_end(&vertices, 30, 0.0025, Corner::Pinned);
            let half = 0.5 * e.length_mm;
            let truth = 0.5 * rate * half * half;
            let angle = |d: &Point| libm::atan2(d[1], d[0]);
            let error = (angle(&e.direction) - truth).abs();
            assert!(error < 0.01f64.to_radians(), "rate {rate}: {error} rad");
            let quadratic = fitted(&vertices[..=60], 2, Corner::Pinned).unwrap();
            let tilt = (angle(&quadratic.direction_half_way(e.length_mm).unwrap()) - truth).abs();
            assert!(
                tilt > 0.3f64.to_radians(),
                "rate {rate}: quadratic {tilt} rad"
            );
        }
    }

    /// On a straight run the straight end is as long as allowed: [`CHORD_MM`] rounded down to
    /// a vertex.
    #[test]
    fn a_straight_run_gets_the_longest_straight_end() {
        let vertices: Vec<Point> = (0..=100)
            .map(|i| [0.05 * i as f64, 0.0, 0.0, 0.0, 0.0, 0.0])
            .collect();
        let e = straight_end(&vertices, 50, 0.0025, Corner::Pinned);
        assert_eq!(e.lines, 40);
        assert!((e.length_mm - 2.0).abs() < 1e-9);
        assert_eq!(e.deviation_mm, 0.0);
    }
}
