//! The straight ends of a run of dense lines, where its spline joins the path.
//!
//! A straight end leaves the run's end vertex along the path's tangent there, as the
//! programmed points give it: a quadratic fitted by least squares to the vertices of the
//! first few millimetres (through the end vertex), its tangent taken half way along the
//! straight end. One rounded line, or a chord over a few of them, points up to a degree off;
//! the spline would leave along that error and bend back over millimetres, and the bend would
//! change with every rounding. The fitted tangent averages the rounding away.

use crate::point::{distance_to_segment, dot, norm, sub, unit};
use contour_geom::Point;

/// Longest straight end, mm.
pub(crate) const CHORD_MM: f64 = 2.0;
/// The stretch of vertices the curvature is first estimated on, mm.
const FIRST_WINDOW_MM: f64 = 2.0;
/// Shortest and longest stretch of vertices the tangent is fitted to, mm.
const WINDOW_MM: [f64; 2] = [0.5, 4.0];
/// How far a circle of the estimated curvature may stray from the fitted quadratic over the
/// window, mm: the window is as long as that allows.
const MODEL_ERROR_MM: f64 = 0.0005;

/// A straight end: over the first `lines` lines of the run, in `direction` (a unit vector
/// from the end vertex into the run), `length_mm` long, within `deviation_mm` of the lines'
/// vertices it replaces.
pub(crate) struct StraightEnd {
    pub lines: usize,
    pub direction: Point,
    pub length_mm: f64,
    pub deviation_mm: f64,
}

impl StraightEnd {
    /// The end of the straight end's first half from `from` (the run's end vertex): where the
    /// spline starts (or ends).
    pub(crate) fn half_way(&self, from: &Point) -> Point {
        core::array::from_fn(|i| from[i] + 0.5 * self.length_mm * self.direction[i])
    }
}

/// The straight end over the first of `vertices` (a run's vertices, in the direction the end
/// is taken): as long as the fitted quadratic stays within `allowed_mm` of it, at most
/// `max_lines` lines and [`CHORD_MM`], shorter while a vertex strays further; the first line
/// along itself when none does. The tangent is fitted to up to `2 · max_lines` lines, over a
/// window as long as the curvature allows ([`MODEL_ERROR_MM`]).
pub(crate) fn straight_end(vertices: &[Point], max_lines: usize, allowed_mm: f64) -> StraightEnd {
    let max_lines = max_lines.max(1).min(vertices.len() - 1);
    let window = &vertices[..=(2 * max_lines).min(vertices.len() - 1)];
    let tangent = Quadratic::fit(window, FIRST_WINDOW_MM).and_then(|first| {
        let curvature = first.curvature_per_mm();
        let window_mm = libm::pow(
            8.0 * MODEL_ERROR_MM / (curvature * curvature * curvature),
            0.25,
        );
        Quadratic::fit(window, window_mm.clamp(WINDOW_MM[0], WINDOW_MM[1]))
    });
    let along_itself = StraightEnd {
        lines: 1,
        direction: unit(&sub(&vertices[1], &vertices[0])),
        length_mm: norm(&sub(&vertices[1], &vertices[0])),
        deviation_mm: 0.0,
    };
    let Some(tangent) = tangent else {
        return along_itself;
    };
    // The longest straight end the fitted quadratic allows, rounded down to a vertex; shorter
    // while the vertices stray further than allowed.
    let longest_mm = CHORD_MM.min(tangent.chord_within_mm(allowed_mm));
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
        .find(|e| e.deviation_mm <= allowed_mm)
        .unwrap_or(along_itself)
}

/// `p(s) = p_0 + a·s + b·s²` in the chord length `s` from the first vertex, through it.
struct Quadratic {
    a: Point,
    b: Point,
}

impl Quadratic {
    /// The least-squares quadratic through the first of `vertices` fitted to those within
    /// `window_mm` of chord length (at least three); `None` when there are too few.
    fn fit(vertices: &[Point], window_mm: f64) -> Option<Quadratic> {
        let (mut s, mut taken) = (0.0, 0);
        let (mut s2, mut s3, mut s4) = (0.0, 0.0, 0.0);
        let (mut sd, mut s2d) = ([0.0; 6], [0.0; 6]);
        for w in vertices.windows(2) {
            s += norm(&sub(&w[1], &w[0]));
            if s > window_mm && taken >= 3 {
                break;
            }
            let d = sub(&w[1], &vertices[0]);
            taken += 1;
            s2 += s * s;
            s3 += s * s * s;
            s4 += s * s * s * s;
            for i in 0..6 {
                sd[i] += s * d[i];
                s2d[i] += s * s * d[i];
            }
        }
        if taken < 3 {
            return None;
        }
        let det = s2 * s4 - s3 * s3;
        if det <= f64::EPSILON * s2 * s4 {
            return None;
        }
        Some(Quadratic {
            a: core::array::from_fn(|i| (s4 * sd[i] - s3 * s2d[i]) / det),
            b: core::array::from_fn(|i| (s2 * s2d[i] - s3 * sd[i]) / det),
        })
    }

    /// The unit tangent at half of `length_mm`; `None` where it vanishes.
    fn direction_half_way(&self, length_mm: f64) -> Option<Point> {
        let t: Point = core::array::from_fn(|i| self.a[i] + self.b[i] * length_mm);
        (norm(&t) > 0.0).then(|| unit(&t))
    }

    /// The part of `b` across the start tangent, mm⁻¹.
    fn bend(&self) -> f64 {
        let a = unit(&self.a);
        let along = dot(&self.b, &a);
        norm(&core::array::from_fn(|i| self.b[i] - along * a[i]))
    }

    /// The curvature at the start, 1/mm.
    fn curvature_per_mm(&self) -> f64 {
        2.0 * self.bend() / dot(&self.a, &self.a)
    }

    /// The longest chord that stays within `allowed_mm` of the quadratic, mm: a parabola
    /// strays `|b⊥| L² / 4` from its chord of length `L`.
    fn chord_within_mm(&self, allowed_mm: f64) -> f64 {
        2.0 * libm::sqrt(allowed_mm / self.bend())
    }

    /// The straight end from the first of `vertices` to the last along the tangent half way,
    /// with its deviation from the vertices; `None` where the tangent vanishes or turns back.
    fn straight_end(&self, vertices: &[Point]) -> Option<StraightEnd> {
        let (start, end) = (&vertices[0], &vertices[vertices.len() - 1]);
        let direction = self.direction_half_way(norm(&sub(end, start)))?;
        let length_mm = dot(&sub(end, start), &direction);
        if length_mm <= 0.0 {
            return None;
        }
        let to: Point = core::array::from_fn(|i| start[i] + length_mm * direction[i]);
        let deviation_mm = vertices[1..]
            .iter()
            .map(|p| distance_to_segment(p, start, &to))
            .fold(0.0, f64::max);
        Some(StraightEnd {
            lines: vertices.len() - 1,
            direction,
            length_mm,
            deviation_mm,
        })
    }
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
            let e = straight_end(&vertices, 50, 0.0025);
            let chord_worst = 2.0 * core::f64::consts::SQRT_2 * 0.00254 / e.length_mm;
            assert!(
                tangent_error(&e, radius_mm) < 0.1 * chord_worst,
                "radius {radius_mm}: {} rad",
                tangent_error(&e, radius_mm)
            );
            assert!(e.deviation_mm <= 0.0025, "radius {radius_mm}");
            assert!(e.length_mm <= CHORD_MM);
        }
    }

    /// On a straight run the straight end is as long as allowed: [`CHORD_MM`] rounded down to
    /// a vertex.
    #[test]
    fn a_straight_run_gets_the_longest_straight_end() {
        let vertices: Vec<Point> = (0..=100)
            .map(|i| [0.05 * i as f64, 0.0, 0.0, 0.0, 0.0, 0.0])
            .collect();
        let e = straight_end(&vertices, 50, 0.0025);
        assert_eq!(e.lines, 40);
        assert!((e.length_mm - 2.0).abs() < 1e-9);
        assert_eq!(e.deviation_mm, 0.0);
    }
}
