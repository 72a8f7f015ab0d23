//! NURBS in the three dialects: LinuxCNC G5.2/G5.3 (uniform knots, P weights, L order) and
//! G5/G5.1 Béziers, Fanuc G06.2 (explicit knots, repeated interior knots, R weights, P
//! order), Siemens BSPLINE (SD degree, PL intervals, PW weights).

use super::Feature;
use super::moves::{LONGEST_FEATURE_LINES, random_dir, turn_rad, turned, unit};
use super::text::{Writer, dist};
use crate::cam::CamDialect;
use crate::rng::{Rng, Span};
use crate::words::{self, ControlPoint, Plane};
use std::ops::RangeInclusive;

/// Degrees drawn: 2-5 (Siemens BSPLINE: SD 2 or 3).
const DEGREES: RangeInclusive<usize> = 2..=5;
const SIEMENS_DEGREES: RangeInclusive<usize> = 2..=3;
/// Most control points beyond the fewest the degree needs.
const MOST_EXTRA_POINTS: usize = 5;
/// Longest control leg, mm.
const LONGEST_LEG_MM: f64 = 15.0;
/// Shortest control leg, mm.
const SHORTEST_LEG_MM: f64 = 0.05;
/// Weights of rational curves (Siemens PW allows at most 3).
const WEIGHT: Span = Span { lo: 0.3, hi: 3.0 };
/// Knot spans and PL intervals drawn.
const SPAN: Span = Span { lo: 0.3, hi: 3.0 };
/// Share of Fanuc interior knots that repeat the one before.
const REPEATED_KNOT: f64 = 0.2;
/// Share of repeats allowed to reach the degree (a knot where the curve is only C0).
const FULL_MULTIPLICITY: f64 = 0.15;

/// The motion "code" of an open BSPLINE.
const BSPLINE: &str = "BSPLINE";

/// A curve's control points (the first is the current position) and weights.
struct Polygon {
    points: Vec<[f64; 3]>,
    weights: Vec<f64>,
}

impl Polygon {
    fn length_mm(&self) -> f64 {
        self.points.windows(2).map(|p| dist(p[0], p[1])).sum()
    }

    /// About the tightest radius of the curve: the shorter leg over the turn at each inner
    /// point.
    fn tightest_radius_mm(&self) -> f64 {
        self.points
            .windows(3)
            .map(|p| {
                let (a, b) = (dist(p[0], p[1]), dist(p[1], p[2]));
                let d = |i: usize, j: usize| unit([0, 1, 2].map(|k| p[j][k] - p[i][k]));
                a.min(b) / turn_rad(d(0, 1), d(1, 2)).max(1e-3)
            })
            .fold(f64::INFINITY, f64::min)
    }
}

/// A weight written with 3 decimals.
fn weight(rng: &mut Rng) -> f64 {
    (rng.log_in(WEIGHT) * 1000.0).round() / 1000.0
}

/// `count` control points from the current position: a walk of legs of 0.05-15 mm (as the
/// budget allows) turning by up to a random bend, in XY or in space; rational half the time.
fn polygon(w: &mut Writer, rng: &mut Rng, count: usize) -> Polygon {
    let planar = rng.chance(0.5);
    let bend = rng.range(10.0, 120.0).to_radians();
    let speed = w.speed_mm_s(false);
    let longest = w
        .longest_mm(speed)
        .clamp(SHORTEST_LEG_MM * 1.2, LONGEST_LEG_MM);
    let rational = rng.chance(0.5);
    let mut dir = if rng.chance(0.5) && w.dir != [0.0; 3] {
        w.dir
    } else {
        random_dir(rng, planar)
    };
    let mut points = vec![w.pos_mm];
    let mut weights = vec![1.0];
    while points.len() < count {
        let last = *points.last().expect("the start");
        let len = rng.log_range(SHORTEST_LEG_MM, longest);
        let p = [0, 1, 2].map(|i| last[i] + dir[i] * len);
        let (_, at) = w.absolute_words(p);
        if dist(at, last) > 1e-3 {
            points.push(at);
            weights.push(if rational { weight(rng) } else { 1.0 });
        }
        let angle = rng.range(0.0, bend);
        dir = turned(rng, dir, angle, planar);
    }
    if rational {
        w.has(Feature::RationalNurbs);
    }
    Polygon { points, weights }
}

/// Writes a pending feed on its own line (curve blocks carry none).
fn feed_line(w: &mut Writer) {
    if std::mem::take(&mut w.feed_pending) {
        let f = w.feed_word(w.feed_mm_s);
        w.line(&format!("F{f}"));
    }
}

/// Updates the position, direction and estimate after a curve through `poly`.
fn after(w: &mut Writer, poly: &Polygon) {
    let n = poly.points.len();
    let start_dir = unit([0, 1, 2].map(|i| poly.points[1][i] - poly.points[0][i]));
    let end_dir = unit([0, 1, 2].map(|i| poly.points[n - 1][i] - poly.points[n - 2][i]));
    let turn = turn_rad(w.dir, start_dir);
    w.estimate_curve(poly.length_mm(), poly.tightest_radius_mm(), turn);
    w.moved(poly.points[n - 1], end_dir);
    w.motion = None;
}

/// The control points of `poly` from index `first` on, as written (absolute words).
fn control_points(w: &Writer, poly: &Polygon, first: usize) -> Vec<ControlPoint> {
    words::control_points(&poly.points, &poly.weights, first, |p| {
        w.absolute_words(p).0
    })
}

/// LinuxCNC G5.2 ... G5.3 of degree 2-5 (L3-L6), all three axes on every point.
fn g5_2(w: &mut Writer, rng: &mut Rng) {
    let degree = rng.pick(&DEGREES);
    let order = degree + 1;
    let extra = rng.below(MOST_EXTRA_POINTS + 1);
    let poly = polygon(w, rng, order + extra);
    w.has(Feature::Nurbs(degree as u8));
    feed_line(w);
    let rest = control_points(w, &poly, 1);
    for line in words::g5_2_blocks(order, poly.weights[0], &rest) {
        w.line(&line);
    }
    after(w, &poly);
}

/// A LinuxCNC G5 cubic or G5.1 quadratic Bézier in XY.
fn bezier(w: &mut Writer, rng: &mut Rng) {
    w.has(Feature::Bezier);
    let prefix = if w.plane == Plane::Xy {
        ""
    } else {
        w.plane = Plane::Xy;
        "G17 "
    };
    let cubic = rng.chance(0.6);
    let poly = {
        let mut p = polygon(w, rng, if cubic { 4 } else { 3 });
        for q in &mut p.points {
            q[2] = w.pos_mm[2];
        }
        p.weights.fill(1.0);
        p
    };
    if poly.points.windows(2).any(|p| dist(p[0], p[1]) < 1e-3) {
        return;
    }
    feed_line(w);
    let d = |a: [f64; 3], b: [f64; 3], i: usize| w.len_word(b[i] - a[i]);
    let pts = &poly.points;
    let end = *pts.last().expect("points");
    let (words, _) = w.absolute_words(end);
    let xy: Vec<&str> = words.split(' ').take(2).collect();
    let (first, second) = (d(pts[0], pts[1], 0), d(pts[0], pts[1], 1));
    let text = if cubic {
        let (p, q) = (d(end, pts[2], 0), d(end, pts[2], 1));
        format!(
            "{prefix}G5 {} {} I{first} J{second} P{p} Q{q}",
            xy[0], xy[1]
        )
    } else {
        format!("{prefix}G5.1 {} {} I{first} J{second}", xy[0], xy[1])
    };
    w.has(Feature::Nurbs(if cubic { 3 } else { 2 }));
    w.line(&text);
    after(w, &poly);
}

/// How often a Fanuc curve's interior knots repeat.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Repeats {
    /// Share of interior knots that repeat the one before.
    pub(crate) repeated: f64,
    /// Share of repeats allowed to reach the degree (a knot where the curve is only C0).
    pub(crate) full: f64,
}

/// The campaign's repeats.
const CAMPAIGN_REPEATS: Repeats = Repeats {
    repeated: REPEATED_KNOT,
    full: FULL_MULTIPLICITY,
};

/// The knots of a Fanuc curve of `count` points and `order`: clamped at 0 and at the end,
/// interior spans of 0.3-3, some interior knots repeated as `repeats` says (up to the degree
/// at times).
pub(crate) fn fanuc_knots(rng: &mut Rng, count: usize, order: usize, repeats: Repeats) -> Vec<f64> {
    let degree = order - 1;
    let mut knots = vec![0.0; order];
    let (mut t, mut run) = (0.0, 0);
    for _ in 0..count - order {
        let most = if rng.chance(repeats.full) {
            degree
        } else {
            degree - 1
        };
        if t > 0.0 && run < most && rng.chance(repeats.repeated) {
            run += 1;
        } else {
            t += (rng.range(SPAN.lo, SPAN.hi) * 1000.0).round() / 1000.0;
            run = 1;
        }
        knots.push(t);
    }
    let end = t + (rng.range(SPAN.lo, SPAN.hi) * 1000.0).round() / 1000.0;
    knots.extend(std::iter::repeat_n(end, order));
    knots
}

/// Fanuc G06.2 of degree 2-5 (P3-P6) with explicit knots: the first control point is the
/// current position (an anchor G01 puts it on the program's grid), then the points with
/// their knots and weights, then `order` knot-only blocks.
fn g06_2(w: &mut Writer, rng: &mut Rng) {
    let degree = rng.pick(&DEGREES);
    let order = degree + 1;
    let extra = rng.below(MOST_EXTRA_POINTS.min(LONGEST_FEATURE_LINES - 2 * order) + 1);
    let (anchor, at) = w.absolute_words(w.pos_mm);
    if at != w.pos_mm {
        let code = w.motion_code("G01");
        w.line(&format!("{code}{anchor}"));
        w.pos_mm = at;
    }
    let poly = polygon(w, rng, order + extra);
    let count = poly.points.len();
    let knots = fanuc_knots(rng, count, order, CAMPAIGN_REPEATS);
    if knots[order..count].windows(2).any(|k| k[0] == k[1]) {
        w.has(Feature::RepeatedKnot);
    }
    w.has(Feature::Nurbs(degree as u8));
    feed_line(w);
    for line in words::g06_2_blocks(order, &control_points(w, &poly, 0), &knots) {
        w.line(&line);
    }
    after(w, &poly);
}

/// Siemens BSPLINE of SD 2 or 3: the current position is the first point, every further
/// point on its own block with PL (most of the time) and PW (rational curves).
fn bspline(w: &mut Writer, rng: &mut Rng) {
    let degree = rng.pick(&SIEMENS_DEGREES);
    let extra = rng.below(MOST_EXTRA_POINTS + 1);
    let poly = polygon(w, rng, degree + 1 + extra);
    w.has(Feature::Nurbs(degree as u8));
    // BSPLINE is modal: a block without axes (the feed) ends the curve before.
    if w.motion == Some(BSPLINE) {
        w.feed_pending = true;
    }
    feed_line(w);
    let rest = control_points(w, &poly, 1);
    let pl: Vec<Option<f64>> = rest
        .iter()
        .map(|_| {
            rng.chance(0.7)
                .then(|| (rng.range(SPAN.lo, SPAN.hi) * 1000.0).round() / 1000.0)
        })
        .collect();
    for line in words::bspline_blocks(degree, &rest, &pl) {
        w.line(&line);
    }
    after(w, &poly);
    w.motion = Some(BSPLINE);
}

/// A NURBS in the program's dialect.
pub(super) fn curve(w: &mut Writer, rng: &mut Rng) {
    match w.dialect {
        CamDialect::LinuxCnc if rng.chance(0.25) => bezier(w, rng),
        CamDialect::LinuxCnc => g5_2(w, rng),
        CamDialect::Fanuc => g06_2(w, rng),
        CamDialect::Siemens => bspline(w, rng),
    }
}
