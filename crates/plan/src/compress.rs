//! Micro-segment fitting: runs of short, gently turning G1 lines (dense CAM code) become one
//! smooth cubic B-spline each, inside the blend tolerance.
//!
//! Blending every corner of 0.01-0.1 mm segments alone gives a chain of tiny curvature
//! pulses whose curvature rate caps the speed far below what the surface allows. Instead, the
//! vertices of a run become the control points of a uniform cubic B-spline, which smooths the
//! whole run at once: near vertex `P_i` it passes `(P_{i-1} + 4 P_i + P_{i+1}) / 6`, a sixth of
//! the second difference away. The spline starts and ends at the midpoints of the run's
//! first and last lines; with the next control point halfway to the vertex, the first three
//! (and the last three) are collinear, so the spline leaves (and meets) those lines tangent
//! with zero curvature. The halves of those lines stay straight, so the junctions are smooth
//! and the corners beyond them are blended as before.
//!
//! Every spline is checked against the lines it replaces: the distance of samples `h` apart
//! in arc length to the nearby lines, plus `h / 2` (the distance function changes at most as
//! fast as arc length), must stay within half the tolerance, else the run is left alone.

use crate::path::Segment;
use alloc::collections::VecDeque;
use alloc::vec::Vec;
use contour_gcode::command::{Feed, PathControl};
use contour_geom::{Curve, Geometry, Line, Nurbs, Point};

/// Longest line taken into a run, mm.
const MAX_LINE_MM: f64 = 2.0;
/// Largest turn at a vertex inside a run, rad.
const MAX_TURN_RAD: f64 = 0.35;
/// Largest length ratio of neighbouring lines in a run (uniform knots need similar spans).
const MAX_LENGTH_RATIO: f64 = 4.0;
/// Fewest lines worth a spline.
const MIN_RUN: usize = 4;
/// Most lines per spline; a longer run continues with the next spline from the last line's
/// midpoint.
const MAX_RUN: usize = 200;
/// Samples per span in the deviation check.
const CHECK_SAMPLES: usize = 16;

/// The fitting stage between the path builder and the blending: segments in, segments out, in
/// order; lines that can be smoothed are held until their run ends.
#[derive(Debug, Default)]
pub struct Compressor {
    run: Vec<Segment>,
    out: VecDeque<Segment>,
}

impl Compressor {
    /// Takes the next segment of the path.
    pub fn push(&mut self, seg: Segment) {
        if !fits(&seg) {
            self.flush();
            self.out.push_back(seg);
            return;
        }
        if let Some(last) = self.run.last()
            && !joins(last, &seg)
        {
            self.flush();
        }
        self.run.push(seg);
        if self.run.len() == MAX_RUN {
            self.emit(true);
        }
    }

    /// Ends the current run (a stop, or the end of the program).
    pub fn flush(&mut self) {
        self.emit(false);
    }

    /// The next segment ready for blending.
    pub fn pop(&mut self) -> Option<Segment> {
        self.out.pop_front()
    }

    /// Emits the run: as one spline between the halves of its end lines when it is long
    /// enough and the spline keeps the tolerance, else unchanged. With `continues`, the last
    /// line's second half starts the next run.
    fn emit(&mut self, continues: bool) {
        let run = core::mem::take(&mut self.run);
        let fitted = if run.len() >= MIN_RUN {
            fit(&run)
        } else {
            None
        };
        match fitted {
            Some((head, spline, tail)) => {
                self.out.extend(head);
                self.out.push_back(spline);
                if continues {
                    self.run.extend(tail);
                } else {
                    self.out.extend(tail);
                }
            }
            None => self.out.extend(run),
        }
    }
}

/// A line that may join a run: a feed move (not rapid, not inverse time) under blending.
fn fits(seg: &Segment) -> bool {
    let Geometry::Line(l) = seg.curve.geometry() else {
        return false;
    };
    matches!(seg.feed, Feed::Velocity(_))
        && matches!(seg.modes.path, PathControl::Blend { tolerance_mm, .. } if tolerance_mm > 0.0)
        && !seg.modes.exact_stop_here
        && l.length() <= MAX_LINE_MM
}

/// Whether `b` continues the run that ends with `a`: same feed and modes, a gentle turn, a
/// similar length, and a vertex the spline passes within a quarter of the tolerance.
fn joins(a: &Segment, b: &Segment) -> bool {
    let (Geometry::Line(la), Geometry::Line(lb)) = (a.curve.geometry(), b.curve.geometry()) else {
        return false;
    };
    let PathControl::Blend { tolerance_mm, .. } = a.modes.path else {
        return false;
    };
    if a.feed != b.feed || a.modes != b.modes {
        return false;
    }
    let (da, db) = (la.length(), lb.length());
    if da.max(db) > MAX_LENGTH_RATIO * da.min(db) {
        return false;
    }
    let (p0, p1, p2) = (la.start(), la.end(), lb.end());
    let (ua, ub) = (unit(&sub(&p1, &p0)), unit(&sub(&p2, &p1)));
    let turn = libm::acos(dot(&ua, &ub).clamp(-1.0, 1.0));
    let second: Point = core::array::from_fn(|i| p0[i] - 2.0 * p1[i] + p2[i]);
    turn <= MAX_TURN_RAD && norm(&second) / 6.0 <= 0.25 * tolerance_mm
}

/// The spline of a run with the straight halves before and after it; `None` when it would
/// leave half the tolerance.
fn fit(run: &[Segment]) -> Option<(Option<Segment>, Segment, Option<Segment>)> {
    let (first, last) = (&run[0], &run[run.len() - 1]);
    let PathControl::Blend { tolerance_mm, .. } = first.modes.path else {
        return None;
    };
    let start = |s: &Segment| match s.curve.geometry() {
        Geometry::Line(l) => l.start(),
        _ => unreachable!("runs hold lines only"),
    };
    let m0 = midpoint(&start(first), &first.end);
    let mk = midpoint(&start(last), &last.end);
    let (p1, pk) = (first.end, start(last));
    let mut points: Vec<Point> = Vec::with_capacity(run.len() + 3);
    points.push(m0);
    points.push(midpoint(&m0, &p1));
    points.extend(run[1..].iter().map(start));
    points.push(midpoint(&pk, &mk));
    points.push(mk);
    let spans = points.len() - 3;
    let mut knots = Vec::with_capacity(points.len() + 4);
    knots.extend([0.0; 4]);
    knots.extend((1..spans).map(|k| k as f64));
    knots.extend([spans as f64; 4]);
    let weights = alloc::vec![1.0; points.len()];
    let nurbs = Nurbs::new(3, knots, points, weights).ok()?;
    let curve = Curve::from(nurbs);
    if !within(&curve, run, spans, 0.5 * tolerance_mm) {
        return None;
    }
    let half = |s: &Segment, from: Point, to: Point| {
        Line::new(from, to).ok().map(|l| Segment {
            curve: Curve::from(l),
            end: to,
            ..s.clone()
        })
    };
    let head = half(first, start(first), m0);
    let tail = half(last, mk, last.end);
    let spline = Segment {
        curve,
        end: mk,
        ..run[1].clone()
    };
    Some((head, spline, tail))
}

/// Whether every point of `curve` is within `allowed_mm` of the lines of `run`: samples at
/// `CHECK_SAMPLES` parameter steps per span, each with half the arc length to its neighbours
/// as margin (the distance changes at most as fast as arc length).
fn within(curve: &Curve, run: &[Segment], spans: usize, allowed_mm: f64) -> bool {
    let lines: Vec<(Point, Point)> = run
        .iter()
        .map(|s| match s.curve.geometry() {
            Geometry::Line(l) => (l.start(), l.end()),
            _ => unreachable!("runs hold lines only"),
        })
        .collect();
    let n = spans * CHECK_SAMPLES;
    let s: Vec<f64> = (0..=n)
        .map(|k| curve.s_at_u(k as f64 / CHECK_SAMPLES as f64))
        .collect();
    (0..=n).all(|k| {
        let gap = (s[k] - s[k.saturating_sub(1)]).max(s[(k + 1).min(n)] - s[k]);
        let q = curve.point_at_s(s[k]);
        // Span j's control points lie on lines j-3 ..= j+1: search those, clamped.
        let j = (k / CHECK_SAMPLES).min(spans - 1);
        let lo = j.saturating_sub(4).min(lines.len() - 1);
        let hi = (j + 2).min(lines.len());
        let d = lines[lo..hi]
            .iter()
            .map(|(a, b)| distance_to_segment(&q, a, b))
            .fold(f64::INFINITY, f64::min);
        // Every point of the curve is within half a gap of arc length from a sample.
        d + 0.5 * gap <= allowed_mm
    })
}

fn sub(a: &Point, b: &Point) -> Point {
    core::array::from_fn(|i| a[i] - b[i])
}

fn dot(a: &Point, b: &Point) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &Point) -> f64 {
    libm::sqrt(dot(a, a))
}

fn unit(a: &Point) -> Point {
    let n = norm(a);
    core::array::from_fn(|i| a[i] / n)
}

fn lerp(a: &Point, b: &Point, t: f64) -> Point {
    core::array::from_fn(|i| a[i] + t * (b[i] - a[i]))
}

fn midpoint(a: &Point, b: &Point) -> Point {
    lerp(a, b, 0.5)
}

/// Distance from `q` to the segment `a`-`b`, mm.
fn distance_to_segment(q: &Point, a: &Point, b: &Point) -> f64 {
    let ab = sub(b, a);
    let len2 = dot(&ab, &ab);
    let t = if len2 > 0.0 {
        (dot(&sub(q, a), &ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    norm(&sub(q, &lerp(a, b, t)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::Path;
    use alloc::format;
    use alloc::string::String;
    use contour_gcode::Dialect;
    use contour_gcode::command::{Command, Move};
    use contour_gcode::config::InterpConfig;
    use contour_gcode::program::{Output, Program};

    fn moves(text: &str) -> Vec<Move> {
        Program::new(text.as_bytes(), Dialect::LinuxCnc, InterpConfig::default())
            .filter_map(|o| match o {
                Output::Command(Command::Move(m)) => Some(m),
                _ => None,
            })
            .collect()
    }

    fn compressed(text: &str) -> (Path, Vec<Segment>) {
        let mut programmed = Path::default();
        let mut c = Compressor::default();
        let mut out = Vec::new();
        for m in moves(text) {
            if programmed.push(&m, 0.028).unwrap() {
                c.push(programmed.segments.last().unwrap().clone());
            }
        }
        c.flush();
        while let Some(s) = c.pop() {
            out.push(s);
        }
        (programmed, out)
    }

    /// A circle of radius 20 mm in 0.05 mm chords, with G64 P0.01.
    fn dense_circle() -> String {
        let mut text = String::from("G21 G90 G64 P0.01 G0 X20 Y0\nG1 F3000\n");
        let n = (2.0 * core::f64::consts::PI * 20.0 / 0.05) as usize;
        for k in 1..=n {
            let a = 2.0 * core::f64::consts::PI * k as f64 / n as f64;
            text.push_str(&format!(
                "X{:.4} Y{:.4}\n",
                20.0 * libm::cos(a),
                20.0 * libm::sin(a)
            ));
        }
        text + "M2\n"
    }

    #[test]
    fn dense_lines_become_splines_within_half_the_tolerance() {
        let (programmed, out) = compressed(&dense_circle());
        let splines = out
            .iter()
            .filter(|s| matches!(s.curve.geometry(), Geometry::Nurbs(_)))
            .count();
        assert!(splines >= 12, "{splines} splines for 2513 chords");
        // Continuous, and every point within half the tolerance of the chords.
        for w in out.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            let gap = norm(&sub(
                &a.curve.point_at_s(a.curve.length()),
                &b.curve.point_at_s(0.0),
            ));
            assert!(gap < 1e-12, "gap {gap}");
        }
        let chords: Vec<(Point, Point)> = programmed
            .segments
            .iter()
            .map(|s| {
                (
                    s.curve.point_at_s(0.0),
                    s.curve.point_at_s(s.curve.length()),
                )
            })
            .collect();
        for s in out
            .iter()
            .filter(|s| matches!(s.curve.geometry(), Geometry::Nurbs(_)))
        {
            for k in 0..=200 {
                let q = s.curve.point_at_s(s.curve.length() * k as f64 / 200.0);
                let d = chords
                    .iter()
                    .map(|(a, b)| distance_to_segment(&q, a, b))
                    .fold(f64::INFINITY, f64::min);
                assert!(d <= 0.005 + 1e-12, "{d} mm off the chords");
            }
            // Tangent to the lines and without curvature where it meets them.
            assert!(s.curve.curvature_at_s(0.0) < 1e-9);
            assert!(s.curve.curvature_at_s(s.curve.length()) < 1e-9);
        }
        let end = out.last().unwrap().end;
        assert_eq!(
            end,
            programmed.segments.last().unwrap().end,
            "the end point is exact"
        );
    }

    #[test]
    fn corners_rapids_and_long_lines_are_left_alone() {
        let text = "G21 G90 G64 P0.01 G1 X0.05 F3000\nX0.1\nX0.15\nX0.15 Y0.05\nY0.1\nY0.15\n\
                    G0 X1\nX1.05\nX1.1\nX1.15\nX1.2\nG1 X5\nX10\nX15\nX20\nM2\n";
        let (programmed, out) = compressed(text);
        assert!(
            out.iter()
                .all(|s| matches!(s.curve.geometry(), Geometry::Line(_))),
            "a 90° turn splits the runs below four lines; rapids and long lines never join"
        );
        assert_eq!(out.len(), programmed.segments.len());
    }
}
