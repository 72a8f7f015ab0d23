//! Corner blending between straight moves: a curvature-continuous quintic Bézier replaces
//! the corner, inside the active blend tolerance.
//!
//! At a corner `C` between unit directions `u1` (in) and `u2` (out) the blend has control
//! points `C − L u1, C − 2L/3 u1, C − L/3 u1, C + L/3 u2, C + 2L/3 u2, C + L u2`. Its first three
//! and last three control points are collinear with the lines, so tangent and curvature
//! (zero) match the lines at both ends: the junctions become smooth. The point farthest from
//! the corner is the middle, `C + 23L/96 (u2 − u1)`, at distance `23L/48 sin(θ/2)` from `C`
//! (θ the turning angle), which bounds the deviation from the programmed lines; `L` is chosen
//! so that this is at most the tolerance, and at most half of either line.

use crate::path::{Junction, Path, Segment};
use alloc::vec;
use alloc::vec::Vec;
use contour_gcode::command::{BlendKind, PathControl};
use contour_geom::{Curve, Geometry, Line, Nurbs, Point};

/// A corner to round: corner point, incoming and outgoing unit directions, blend length.
type Corner = (Point, Point, Point, f64);

/// Blends every line-line corner of `path` whose first move allows blending with a positive
/// tolerance; other corners are left as they are (the planner stops there).
pub fn blend_corners(path: &Path) -> Path {
    let n = path.segments.len();
    let mut trim_start = vec![0.0; n];
    let mut trim_end = vec![0.0; n];
    let mut corners: Vec<Option<Corner>> = vec![None; n];
    for i in 0..n.saturating_sub(1) {
        let (a, b) = (&path.segments[i], &path.segments[i + 1]);
        let (Some(Junction::Corner(theta)), Some(la), Some(lb)) =
            (path.junction(i), line(a), line(b))
        else {
            continue;
        };
        let PathControl::Blend { kind, tolerance_mm } = a.modes.path else {
            continue;
        };
        if tolerance_mm <= 0.0 || a.modes.exact_stop_here || theta >= REVERSAL_RAD {
            continue;
        }
        // G641 programs the rounding distance (ADIS): the blend starts that far before the
        // corner and deviates by 23/48·sin(θ/2) of it. Otherwise the tolerance is the
        // deviation: the quintic's apex lies 23/48·l·sin(θ/2) off the corner.
        let l = if kind == BlendKind::G641 {
            tolerance_mm
        } else {
            48.0 * tolerance_mm / (23.0 * libm::sin(theta / 2.0))
        };
        let l = l.min(0.5 * la.length()).min(0.5 * lb.length());
        trim_end[i] = l;
        trim_start[i + 1] = l;
        corners[i] = Some((a.end, direction(&la), direction(&lb), l));
    }
    let mut out = Path::default();
    for (i, seg) in path.segments.iter().enumerate() {
        if trim_start[i] == 0.0 && trim_end[i] == 0.0 {
            out.segments.push(seg.clone());
        } else {
            let len = seg.curve.length();
            let (s0, s1) = (trim_start[i], len - trim_end[i]);
            if s1 - s0 > 1e-12 * len.max(1.0) {
                let p0 = seg.curve.point_at_s(s0);
                let p1 = if trim_end[i] == 0.0 {
                    seg.end
                } else {
                    seg.curve.point_at_s(s1)
                };
                if let Ok(l) = Line::new(p0, p1) {
                    out.segments.push(Segment {
                        curve: Curve::from(l),
                        end: p1,
                        ..seg.clone()
                    });
                }
            }
        }
        if let Some((c, u1, u2, l)) = corners[i] {
            let at = |u: &Point, k: f64| -> Point { core::array::from_fn(|j| c[j] + k * u[j]) };
            let points = vec![
                at(&u1, -l),
                at(&u1, -2.0 * l / 3.0),
                at(&u1, -l / 3.0),
                at(&u2, l / 3.0),
                at(&u2, 2.0 * l / 3.0),
                at(&u2, l),
            ];
            let end = points[5];
            if let Ok(nurbs) = Nurbs::bezier(points, vec![1.0; 6]) {
                out.segments.push(Segment {
                    curve: Curve::from(nurbs),
                    end,
                    ..seg.clone()
                });
            }
        }
    }
    out
}

/// Corners turning by more than this (171°) are near reversals and stop exactly: a blend
/// inside the tolerance would pass them at a few mm/s at most, and its extreme curvature
/// leaves the whole lookahead window with tiny braking budgets.
pub const REVERSAL_RAD: f64 = 0.95 * core::f64::consts::PI;

/// Most pieces a curve is cut into for planning.
pub const MAX_PIECES: usize = 32;

/// Cuts every NURBS of `path` at interior knots into at most [`MAX_PIECES`] pieces of about
/// equal span counts, so that the planner can give each piece its own speed limit instead of
/// the slowest of the whole curve. The geometry is unchanged (knot insertion).
pub fn split_curves(path: &Path) -> Path {
    let mut out = Path::default();
    for seg in &path.segments {
        let Geometry::Nurbs(n) = seg.curve.geometry() else {
            out.segments.push(seg.clone());
            continue;
        };
        let mut interior: Vec<f64> = Vec::new();
        let knots = n.knots();
        let (lo, hi) = (knots[0], knots[knots.len() - 1]);
        for &k in knots {
            if k > lo && k < hi && interior.last() != Some(&k) {
                interior.push(k);
            }
        }
        let step = interior.len().div_ceil(MAX_PIECES).max(1);
        let cuts: Vec<f64> = interior
            .iter()
            .copied()
            .skip(step - 1)
            .step_by(step)
            .collect();
        let mut rest = n.clone();
        let mut pieces: Vec<Nurbs> = Vec::with_capacity(cuts.len() + 1);
        for &u in &cuts {
            match rest.split(u) {
                Ok((left, right)) => {
                    pieces.push(left);
                    rest = right;
                }
                Err(_) => break,
            }
        }
        pieces.push(rest);
        let count = pieces.len();
        for (i, piece) in pieces.into_iter().enumerate() {
            let curve = Curve::from(piece);
            let end = if i + 1 == count {
                seg.end
            } else {
                curve.point_at_s(curve.length())
            };
            let mut modes = seg.modes;
            if i + 1 < count {
                // Inside one block: no exact stop between the pieces.
                modes.exact_stop_here = false;
                if modes.path == PathControl::ExactStop {
                    modes.path = PathControl::ExactPath;
                }
            }
            out.segments.push(Segment {
                curve,
                end,
                modes,
                ..seg.clone()
            });
        }
    }
    out
}

/// The segment as a line, when it is one.
fn line(s: &Segment) -> Option<Line> {
    match s.curve.geometry() {
        Geometry::Line(l) => Some(*l),
        _ => None,
    }
}

fn direction(l: &Line) -> Point {
    let (a, b) = (l.start(), l.end());
    let len = l.length();
    core::array::from_fn(|j| (b[j] - a[j]) / len)
}

/// The largest blend tolerance of the path (0 when nothing may be blended), mm.
pub fn max_tolerance(path: &Path) -> f64 {
    path.segments
        .iter()
        .filter_map(|s| match s.modes.path {
            PathControl::Blend { tolerance_mm, .. } => Some(tolerance_mm),
            _ => None,
        })
        .fold(0.0, f64::max)
}
