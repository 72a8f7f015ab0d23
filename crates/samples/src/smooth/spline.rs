//! The smooth NURBS families: one curve from the origin through a gently turning control
//! polygon, in Fanuc G06.2 (degree 2-5, non-uniform clamped knots), Siemens BSPLINE (SD 2
//! or 3, PL intervals, PW weights) or LinuxCNC G5.2/G5.3 (degree 2-5 via L, P weights).

use super::program::Program;
use crate::campaign::moves::{random_dir, turned};
use crate::campaign::nurbs::{Repeats, fanuc_knots};
use crate::campaign::text::dist;
use crate::rng::{Rng, Span};
use crate::words::{self, ControlPoint};
use std::ops::RangeInclusive;

/// Degrees drawn for Fanuc and LinuxCNC.
const DEGREES: RangeInclusive<usize> = 2..=5;
/// Degrees drawn for Siemens: the interpreter takes SD=2 and SD=3 only (as the control does).
const SIEMENS_DEGREES: RangeInclusive<usize> = 2..=3;
/// Most control points beyond the fewest the degree needs.
const MOST_EXTRA_POINTS: usize = 6;
/// Control legs, mm (one scale per curve, each leg within a factor 2 of it).
const LEG_SCALE_MM: Span = Span { lo: 1.0, hi: 30.0 };
/// Largest turn of the polygon at one control point drawn, degrees (turns up to it; more
/// would let the curve nearly stop where the polygon doubles back).
const BEND_DEG: Span = Span { lo: 10.0, hi: 75.0 };
/// Weights of rational curves.
const WEIGHT: Span = Span { lo: 0.5, hi: 2.0 };
/// Knot spans and PL intervals.
const SPAN: Span = Span { lo: 0.3, hi: 3.0 };
/// Smooth curves repeat no interior knot.
const NO_REPEATS: Repeats = Repeats {
    repeated: 0.0,
    full: 0.0,
};

/// A curve's control points (the first is the origin) as the interpreter reads them, mm, and
/// their weights.
struct Polygon {
    points: Vec<[f64; 3]>,
    weights: Vec<f64>,
    rational: bool,
}

impl Polygon {
    fn length_mm(&self) -> f64 {
        self.points.windows(2).map(|p| dist(p[0], p[1])).sum()
    }

    /// The points from index `first` on, as written.
    fn written(&self, p: &Program, first: usize) -> Vec<ControlPoint> {
        words::control_points(&self.points, &self.weights, first, |q| p.point_words(q).0)
    }

    /// What the curve is, for the description.
    fn describe(&self, form: &str, degree: usize) -> String {
        let kind = if self.rational {
            "rational"
        } else {
            "non-rational"
        };
        format!(
            "{form} degree {degree} {kind}, {} points, polygon {:.1} mm",
            self.points.len(),
            self.length_mm()
        )
    }
}

/// `count` control points from the origin: legs within a factor 2 of a scale of 1-30 mm,
/// turning by up to a bend of 10-75° each, in XY or in space; rational half the time
/// (weights 0.5-2, 3 decimals).
fn polygon(p: &Program, rng: &mut Rng, count: usize) -> Polygon {
    let planar = rng.chance(0.5);
    let bend = rng.log_in(BEND_DEG).to_radians();
    let scale = rng.log_in(LEG_SCALE_MM);
    let rational = rng.chance(0.5);
    let mut dir = random_dir(rng, planar);
    let mut points = vec![[0.0; 3]];
    let weight = |rng: &mut Rng| {
        if rational {
            (rng.log_in(WEIGHT) * 1000.0).round() / 1000.0
        } else {
            1.0
        }
    };
    let mut weights = vec![weight(rng)];
    while points.len() < count {
        let last = *points.last().expect("the start");
        let len = scale * rng.log_range(0.5, 2.0);
        let (_, at) = p.point_words([0, 1, 2].map(|i| last[i] + dir[i] * len));
        points.push(at);
        weights.push(weight(rng));
        let angle = rng.range(0.0, bend);
        dir = turned(rng, dir, angle, planar);
    }
    Polygon {
        points,
        weights,
        rational,
    }
}

/// Fanuc G06.2 of degree 2-5 from the origin with clamped, non-uniform knots (spans of
/// 0.3-3, none repeated); returns the description.
pub(super) fn fanuc(p: &mut Program, rng: &mut Rng) -> String {
    let degree = rng.pick(&DEGREES);
    let order = degree + 1;
    let extra = rng.below(MOST_EXTRA_POINTS + 1);
    let poly = polygon(p, rng, order + extra);
    let knots = fanuc_knots(rng, poly.points.len(), order, NO_REPEATS);
    for line in words::g06_2_blocks(order, &poly.written(p, 0), &knots) {
        p.line(&line);
    }
    poly.describe("G06.2", degree)
}

/// Siemens BSPLINE of SD 2 or 3 from the origin, a PL interval of 0.3-3 on most points (the
/// others take 1) and PW weights on rational curves; returns the description.
pub(super) fn siemens(p: &mut Program, rng: &mut Rng) -> String {
    let degree = rng.pick(&SIEMENS_DEGREES);
    let extra = rng.below(MOST_EXTRA_POINTS + 1);
    let poly = polygon(p, rng, degree + 1 + extra);
    let rest = poly.written(p, 1);
    let pl: Vec<Option<f64>> = rest
        .iter()
        .map(|_| {
            rng.chance(0.8)
                .then(|| (rng.log_in(SPAN) * 1000.0).round() / 1000.0)
        })
        .collect();
    for line in words::bspline_blocks(degree, &rest, &pl) {
        p.line(&line);
    }
    poly.describe("BSPLINE", degree)
}

/// LinuxCNC G5.2 ... G5.3 of degree 2-5 (L3-L6, uniform knots) from the origin with P
/// weights; returns the description.
pub(super) fn linuxcnc(p: &mut Program, rng: &mut Rng) -> String {
    let degree = rng.pick(&DEGREES);
    let order = degree + 1;
    let extra = rng.below(MOST_EXTRA_POINTS + 1);
    let poly = polygon(p, rng, order + extra);
    for line in words::g5_2_blocks(order, poly.weights[0], &poly.written(p, 1)) {
        p.line(&line);
    }
    poly.describe("G5.2", degree)
}
