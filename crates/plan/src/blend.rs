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

use crate::ceiling::MachineLimits;
use crate::corner;
use crate::path::{Junction, Path, Segment};
use crate::point::{dot, norm, sub, unit};
use alloc::vec;
use alloc::vec::Vec;
use contour_gcode::command::{BlendKind, PathControl};
use contour_geom::{Curve, Geometry, Line, Nurbs, Parametric, Point};

/// A corner to round: corner point, incoming and outgoing unit directions, blend length.
type Corner = (Point, Point, Point, f64);

/// Blends every line-line corner of `path` whose first move allows blending with a positive
/// tolerance (the smaller of the two moves' tolerances when both blend the same way); other
/// corners are left as they are (the planner stops there). With a `machine`, a corner is
/// only blended where that is faster than stopping at it ([`corner::blend_pays`]).
pub fn blend_corners(path: &Path, machine: Option<&MachineLimits>) -> Path {
    let n = path.segments.len();
    let mut trim_start = vec![0.0; n];
    let mut trim_end = vec![0.0; n];
    // The blend that rounds the corner at the end of each segment.
    let mut blends: Vec<Option<Segment>> = vec![None; n];
    for i in 0..n.saturating_sub(1) {
        let (a, b) = (&path.segments[i], &path.segments[i + 1]);
        let (Some(Junction::Corner(theta)), Some(la), Some(lb)) =
            (path.junction(i), a.line(), b.line())
        else {
            continue;
        };
        let PathControl::Blend { kind, tolerance_mm } = a.modes.path else {
            continue;
        };
        // The corner belongs to both lines: the smaller tolerance of the same kind holds.
        let tolerance_mm = match b.modes.path {
            PathControl::Blend {
                kind: k,
                tolerance_mm: t,
            } if k == kind => tolerance_mm.min(t),
            _ => tolerance_mm,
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
        let Some(blend) = corner_curve((a.end, direction(&la), direction(&lb), l), a) else {
            continue;
        };
        if machine.is_some_and(|m| !corner::blend_pays(a, b, &blend, l, m)) {
            continue;
        }
        trim_end[i] = l;
        trim_start[i + 1] = l;
        blends[i] = Some(blend);
    }
    let mut out = Path::default();
    for (i, (seg, blend)) in path.segments.iter().zip(blends).enumerate() {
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
        out.segments.extend(blend);
    }
    out
}

/// The quintic that rounds `corner`, with the feed and modes of `seg` (the line before it).
fn corner_curve((c, u1, u2, l): Corner, seg: &Segment) -> Option<Segment> {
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
    let nurbs = Nurbs::bezier(points, vec![1.0; 6]).ok()?;
    Some(Segment {
        curve: Curve::from(nurbs),
        end,
        ..seg.clone()
    })
}

/// Corners turning by more than this (171°) are near reversals and stop exactly: a blend
/// inside the tolerance would pass them at a few mm/s at most, and its extreme curvature
/// leaves the whole lookahead window with tiny braking budgets.
pub const REVERSAL_RAD: f64 = 0.95 * core::f64::consts::PI;

/// Most pieces a curve is cut into for planning.
pub const MAX_PIECES: usize = 32;

/// Parametric speed, relative to the largest on the curve, at or below which a NURBS is taken
/// to stand still: a cusp inside it, or an end whose first control leg has no length.
const STILL: f64 = 1e-6;

/// Where no blend tolerance applies (G61, G60): largest distance (mm) between a standing end
/// of a curve and the chord that replaces it.
pub const EXACT_CHORD_MM: f64 = 1e-7;

/// Length of the piece cut off at an opened end, in openings.
const OPENING_PIECE: f64 = 20.0;

/// Samples per knot span in the search for cusps.
const CUSP_SAMPLES: usize = 16;

/// Cuts every NURBS of `path` into pieces the planner can follow:
///
/// - at every cusp (a point inside the curve where its parametric speed vanishes and the
///   tangent reverses), so that the planner stops there (the pieces meet at a corner);
/// - at interior knots into at most [`MAX_PIECES`] pieces of about equal span counts, so that
///   the planner can give each piece its own speed limit instead of the slowest of the whole
///   curve (knot insertion: the geometry is unchanged).
///
/// A piece that starts or ends standing still (its first or last control leg has no length, as
/// a G5.2 curve whose first point repeats the current position, or either side of a cusp) has
/// infinite curvature there: near the end the curve is `a u² + b u³`, whose curvature grows as
/// `1/√s`, so no feed the planner can see keeps the jerk there within its limit. Such an end
/// is opened: the repeated control points are moved, by at most half the blend tolerance,
/// onto the line to the first distinct control point, which is the direction the curve
/// leaves in. The curve then leaves in that direction with zero curvature, and moves by at
/// most that distance (a point of a NURBS is a convex combination of its control points).
/// Without a blend tolerance the curve is not moved: the stretch next to the standing end
/// whose chord is within [`EXACT_CHORD_MM`] of it becomes that chord, and the planner stops
/// where chord and curve meet (at a corner), from where the curvature is finite.
pub fn split_curves(path: &Path) -> Path {
    let mut out = Path::default();
    for seg in &path.segments {
        let Geometry::Nurbs(n) = seg.curve.geometry() else {
            out.segments.push(seg.clone());
            continue;
        };
        let tolerance_mm = match seg.modes.path {
            PathControl::Blend { tolerance_mm, .. } if tolerance_mm > 0.0 => Some(tolerance_mm),
            _ => None,
        };
        let cut_at = cusps(n);
        if cut_at.is_empty() && standing_ends(n) == (false, false) {
            // The common case (fitted dense lines): cut at knots only, and keep the slices of
            // the table already built instead of building the parts' own.
            if let Some(pieces) = seg.curve.split_at_knots(&knot_cuts(n)) {
                push_pieces(&mut out, seg, pieces);
                continue;
            }
        }
        let mut parts: Vec<Nurbs> = Vec::new();
        let mut rest = n.clone();
        for u in cut_at {
            if let Ok((left, right)) = rest.split(u) {
                parts.push(left);
                rest = right;
            }
        }
        parts.push(rest);
        let mut pieces: Vec<Curve> = Vec::new();
        for part in &parts {
            match tolerance_mm {
                Some(t) => {
                    let (opened, ends) = open_ends(part, 0.5 * t);
                    let cut = apart(opened, ends, 0.5 * t);
                    pieces.extend(cut.into_iter().map(Curve::from));
                }
                None => pieces.extend(chorded(part)),
            }
        }
        push_pieces(&mut out, seg, pieces);
    }
    out
}

/// Appends the `pieces` of `seg`'s curve as segments of their own: each piece ends where the
/// next begins, the last at the programmed end; no exact stop between them.
fn push_pieces(out: &mut Path, seg: &Segment, pieces: Vec<Curve>) {
    let count = pieces.len();
    for (i, curve) in pieces.into_iter().enumerate() {
        let end = if i + 1 == count {
            seg.end
        } else {
            curve.point_at_s(curve.length())
        };
        let mut modes = seg.modes;
        if i + 1 < count {
            // Inside one block: no exact stop between the pieces (the planner still
            // stops at a cusp, where the pieces meet at a corner).
            modes.exact_stop_here = false;
            if modes.path == PathControl::ExactStop {
                modes.path = PathControl::ExactPath;
            }
        }
        out.segments.push(Segment {
            curve,
            line: seg.line,
            feed: seg.feed,
            modes,
            end,
        });
    }
}

/// The interior knots where [`knot_pieces`] cuts `n`.
fn knot_cuts(n: &Nurbs) -> Vec<f64> {
    let mut interior: Vec<f64> = Vec::new();
    let knots = n.knots();
    let (lo, hi) = (knots[0], knots[knots.len() - 1]);
    for &k in knots {
        if k > lo && k < hi && interior.last() != Some(&k) {
            interior.push(k);
        }
    }
    let step = interior.len().div_ceil(MAX_PIECES).max(1);
    interior
        .iter()
        .copied()
        .skip(step - 1)
        .step_by(step)
        .collect()
}

/// `n` cut at interior knots into at most [`MAX_PIECES`] pieces of about equal span counts.
fn knot_pieces(n: &Nurbs) -> Vec<Nurbs> {
    // All cuts at once: splitting off one piece after the other prepared the rest again
    // for every cut.
    n.split_at(&knot_cuts(n))
        .unwrap_or_else(|_| vec![n.clone()])
}

/// Parametric speed `|C'(u)|`.
fn speed(n: &Nurbs, u: f64) -> f64 {
    norm(&n.eval_derivs(u).d1)
}

/// The parameters strictly inside `n` where it stands still (speed at most [`STILL`] of the
/// largest sampled) and its tangent reverses: its cusps, in increasing order. Found as local
/// minima of the speed sampled [`CUSP_SAMPLES`] times per knot span, refined by golden-section
/// search.
fn cusps(n: &Nurbs) -> Vec<f64> {
    let (lo, hi) = n.domain();
    let mut us: Vec<f64> = Vec::with_capacity(n.piece_count() * CUSP_SAMPLES + 1);
    for i in 0..n.piece_count() {
        let (a, b) = n.piece_range(i);
        us.extend((0..CUSP_SAMPLES).map(|k| a + (b - a) * k as f64 / CUSP_SAMPLES as f64));
    }
    us.push(hi);
    let speeds: Vec<f64> = us.iter().map(|&u| speed(n, u)).collect();
    let top = speeds.iter().copied().fold(0.0, f64::max);
    let margin = 1e-9 * (hi - lo);
    let golden = 0.5 * (libm::sqrt(5.0) - 1.0);
    let mut found: Vec<f64> = Vec::new();
    for k in 1..us.len() - 1 {
        let low = speeds[k] <= speeds[k - 1] && speeds[k] <= speeds[k + 1];
        if !(low && speeds[k] < 0.01 * top) {
            continue;
        }
        let (mut a, mut b) = (us[k - 1], us[k + 1]);
        for _ in 0..80 {
            let (c, d) = (b - golden * (b - a), a + golden * (b - a));
            if speed(n, c) < speed(n, d) {
                b = d;
            } else {
                a = c;
            }
        }
        let u = 0.5 * (a + b);
        if speed(n, u) > STILL * top || u <= lo + margin || u >= hi - margin {
            continue;
        }
        // A cusp turns the tangent around; a standstill the curve passes straight through is
        // left alone.
        let h = 1e-3 * (us[k + 1] - us[k - 1]);
        let (before, after) = (n.eval_derivs(u - h).d1, n.eval_derivs(u + h).d1);
        if dot(&before, &after) < 0.0 && found.last().is_none_or(|&f| u - f > margin) {
            found.push(u);
        }
    }
    found
}

/// `n` with its standing ends opened by at most `opening_mm` (see [`split_curves`]), and
/// which ends were opened (start, end).
fn open_ends(n: &Nurbs, opening_mm: f64) -> (Nurbs, (bool, bool)) {
    let count = n.control_point_count();
    let mut points: Vec<Point> = (0..count).map(|i| n.control_point(i)).collect();
    let polygon_mm: f64 = points.windows(2).map(|w| norm(&sub(&w[1], &w[0]))).sum();
    let still_mm = STILL * polygon_mm;
    let start = open_start(&mut points, still_mm, opening_mm);
    points.reverse();
    let end = open_start(&mut points, still_mm, opening_mm);
    points.reverse();
    if !(start || end) {
        return (n.clone(), (false, false));
    }
    let weights: Vec<f64> = (0..count).map(|i| n.weight(i)).collect();
    match Nurbs::new(n.degree(), n.knots().to_vec(), points, weights) {
        Ok(opened) => (opened, (start, end)),
        Err(_) => (n.clone(), (false, false)),
    }
}

/// `n` cut into pieces for planning ([`knot_pieces`]), with the stretch of
/// [`OPENING_PIECE`] openings at each opened end (`ends`: start, end) a piece of its own: its
/// sharp bend then gets intervals of its own instead of capping the feed over a whole one.
fn apart(n: Nurbs, ends: (bool, bool), opening_mm: f64) -> Vec<Nurbs> {
    if !(ends.0 || ends.1) {
        return knot_pieces(&n);
    }
    let curve = Curve::from(n.clone());
    let (len, reach) = (curve.length(), OPENING_PIECE * opening_mm);
    if reach > 0.25 * len {
        return knot_pieces(&n);
    }
    let mut out = Vec::new();
    let mut rest = n;
    if ends.0
        && let Ok((left, right)) = rest.split(curve.u_at_s(reach))
    {
        out.push(left);
        rest = right;
    }
    let mut last = None;
    if ends.1
        && let Ok((left, right)) = rest.split(curve.u_at_s(len - reach))
    {
        rest = left;
        last = Some(right);
    }
    out.extend(knot_pieces(&rest));
    out.extend(last);
    out
}

/// `n` cut into pieces for planning ([`knot_pieces`]), with the stretch at each standing end
/// whose chord is within [`EXACT_CHORD_MM`] of it replaced by that chord (see
/// [`split_curves`]).
fn chorded(n: &Nurbs) -> Vec<Curve> {
    let (start, end) = standing_ends(n);
    let mut rest = n.clone();
    let mut first = None;
    if start && let Some((chord, right)) = chord_off(&rest, true) {
        first = Some(chord);
        rest = right;
    }
    let mut last = None;
    if end && let Some((chord, left)) = chord_off(&rest, false) {
        last = Some(chord);
        rest = left;
    }
    let mut out: Vec<Curve> = first.into_iter().map(Curve::from).collect();
    out.extend(knot_pieces(&rest).into_iter().map(Curve::from));
    out.extend(last.map(Curve::from));
    out
}

/// The longest stretch (halving from a quarter of the domain) at the start (`at_start`) or
/// the end of `n` that stays within half of [`EXACT_CHORD_MM`] of its chord at 15 samples: the
/// chord, and the rest of the curve.
fn chord_off(n: &Nurbs, at_start: bool) -> Option<(Line, Nurbs)> {
    let (lo, hi) = n.domain();
    let last = n.control_point_count() - 1;
    let (from, end) = if at_start {
        (lo, n.control_point(0))
    } else {
        (hi, n.control_point(last))
    };
    for k in 2..60 {
        let u = from + (if at_start { 1.0 } else { -1.0 }) * (hi - lo) * libm::ldexp(1.0, -k);
        let to = n.eval(u);
        let close = (1..16).all(|i| {
            let q = n.eval(from + (u - from) * i as f64 / 16.0);
            crate::point::distance_to_segment(&q, &end, &to) <= 0.5 * EXACT_CHORD_MM
        });
        if close {
            let (left, right) = n.split(u).ok()?;
            return if at_start {
                Some((Line::new(end, right.control_point(0)).ok()?, right))
            } else {
                let joint = left.control_point(left.control_point_count() - 1);
                Some((Line::new(joint, end).ok()?, left))
            };
        }
    }
    None
}

/// Whether `n` stands still at its start and at its end (see [`standing`]).
fn standing_ends(n: &Nurbs) -> (bool, bool) {
    let count = n.control_point_count();
    let mut points: Vec<Point> = (0..count).map(|i| n.control_point(i)).collect();
    let polygon_mm: f64 = points.windows(2).map(|w| norm(&sub(&w[1], &w[0]))).sum();
    let still_mm = STILL * polygon_mm;
    let start = standing(&points, still_mm).is_some();
    points.reverse();
    (start, standing(&points, still_mm).is_some())
}

/// Index of the first of `points` farther than `still_mm` from `points[0]`, when the ones
/// before it (more than `points[0]` alone) stand still there.
fn standing(points: &[Point], still_mm: f64) -> Option<usize> {
    let p0 = points[0];
    let k = points.iter().position(|p| norm(&sub(p, &p0)) > still_mm)?;
    (k >= 2).then_some(k)
}

/// Moves the control points after `points[0]` that lie within `still_mm` of it onto the line
/// to the first one farther away, evenly spaced up to `opening_mm` from `points[0]` (at most
/// half the way to that point). True when something moved.
fn open_start(points: &mut [Point], still_mm: f64, opening_mm: f64) -> bool {
    let Some(k) = standing(points, still_mm) else {
        return false;
    };
    let p0 = points[0];
    let to = sub(&points[k], &p0);
    let reach_mm = opening_mm.min(0.5 * norm(&to));
    let e = unit(&to);
    for (i, p) in points.iter_mut().enumerate().take(k).skip(1) {
        let d = reach_mm * i as f64 / (k - 1) as f64;
        *p = core::array::from_fn(|j| p0[j] + d * e[j]);
    }
    true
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

#[cfg(test)]
mod tests {
    use super::*;
    use contour_gcode::Dialect;
    use contour_gcode::command::Command;
    use contour_gcode::config::InterpConfig;
    use contour_gcode::program::{Output, Program};

    /// The NURBS moves of `text`.
    fn curves(text: &str) -> Path {
        let mut p = Path::default();
        for o in Program::new(text.as_bytes(), Dialect::LinuxCnc, InterpConfig::default()) {
            if let Output::Command(Command::Move(m)) = o {
                p.push(&m, 0.028).unwrap();
            }
        }
        p.segments.retain(|s| s.line().is_none());
        p
    }

    /// The largest distance of `pieces` from `original`, mm, measured to a polyline through
    /// 20 000 points of `original` evenly spaced in its parameter (far closer than the
    /// distances checked), not by closest-point search, which a standstill can mislead.
    fn distance_from(pieces: &[Segment], original: &Curve) -> f64 {
        let g = original.geometry();
        let (lo, hi) = g.domain();
        let n = 20_000;
        let poly: Vec<Point> = (0..=n)
            .map(|k| g.point(lo + (hi - lo) * k as f64 / n as f64))
            .collect();
        let mut worst: f64 = 0.0;
        for s in pieces {
            for k in 0..=100 {
                let q = s.curve.point_at_s(s.curve.length() * k as f64 / 100.0);
                let d = poly
                    .windows(2)
                    .map(|w| crate::point::distance_to_segment(&q, &w[0], &w[1]))
                    .fold(f64::INFINITY, f64::min);
                worst = worst.max(d);
            }
        }
        worst
    }

    #[test]
    fn a_cubic_through_a_cusp_is_cut_there_and_its_ends_opened() {
        // Control points (0,0) (10,10) (0,10) (10,0): the speed vanishes at u = 1/2, at (5, 7.5).
        let p = curves("G21 G90 G64 P0.01 G0 X0 Y0\nG5 X10 Y0 I10 J10 P-10 Q10 F600\n");
        let original = p.segments[0].curve.clone();
        let pieces = split_curves(&p).segments;
        // Each side of the cusp, with the stretch next to it a piece of its own.
        assert_eq!(pieces.len(), 4);
        let (a, b) = (&pieces[1].curve, &pieces[2].curve);
        let cusp = [5.0, 7.5, 0.0, 0.0, 0.0, 0.0];
        assert!(norm(&sub(&a.point_at_s(a.length()), &cusp)) < 1e-6);
        assert!(norm(&sub(&b.point_at_s(0.0), &cusp)) < 1e-6);
        // The tangent turns around at the cusp: the planner stops there.
        let (ta, tb) = (a.derivs_at_s(a.length()).d1, b.derivs_at_s(0.0).d1);
        assert!(dot(&ta, &tb) < -0.999, "{}", dot(&ta, &tb));
        // Both sides of the cusp are regular, without curvature, and within half the
        // tolerance of the programmed cubic.
        for (c, u) in [(a, a.geometry().domain().1), (b, b.geometry().domain().0)] {
            assert!(norm(&c.geometry().derivs(u).d1) > 1e-3);
            let s = if u == c.geometry().domain().0 {
                0.0
            } else {
                c.length()
            };
            assert!(c.curvature_at_s(s) < 1e-6, "{}", c.curvature_at_s(s));
        }
        let d = distance_from(&pieces, &original);
        assert!(d <= 0.005 + 1e-12 && d > 1e-4, "{d} mm off");
    }

    #[test]
    fn a_curve_starting_with_zero_speed_is_opened_within_half_the_tolerance() {
        // The first control point repeats the start (trident-xy.ngc).
        let p = curves(
            "G21 G90 G64 P0.01 G0 X10 Y0\nG5.2 P1 L4 F600\nX10 Y0 P1\nX20 Y20 P1\nX12 Y8 P1\n\
             X10 Y20 P1\nG5.3\n",
        );
        let original = p.segments[0].curve.clone();
        let (lo, _) = original.geometry().domain();
        assert_eq!(norm(&original.geometry().derivs(lo).d1), 0.0);
        let pieces = split_curves(&p).segments;
        let c = &pieces[0].curve;
        let d = c.geometry().derivs(c.geometry().domain().0);
        assert!(norm(&d.d1) > 1e-3, "still standing");
        assert!(c.curvature_at_s(0.0) < 1e-6, "{}", c.curvature_at_s(0.0));
        // It leaves where the programmed curve points: towards (20, 20), from (10, 0).
        let t = c.derivs_at_s(0.0).d1;
        let sqrt5 = libm::sqrt(5.0);
        assert!((t[0] - 1.0 / sqrt5).abs() < 1e-9 && (t[1] - 2.0 / sqrt5).abs() < 1e-9);
        assert!(norm(&sub(&c.point_at_s(0.0), &original.point_at_s(0.0))) < 1e-12);
        let d = distance_from(&pieces, &original);
        assert!(d <= 0.005 + 1e-12 && d > 1e-4, "{d} mm off");
    }

    #[test]
    fn without_a_tolerance_a_standing_end_becomes_a_short_chord() {
        let p = curves("G21 G90 G61 G0 X0 Y0\nG5 X10 Y0 I10 J10 P-10 Q10 F600\n");
        let original = p.segments[0].curve.clone();
        let pieces = split_curves(&p).segments;
        // Curve, chord up to the cusp, chord from it, curve.
        let kinds: Vec<bool> = pieces.iter().map(|s| s.line().is_some()).collect();
        assert_eq!(kinds, [false, true, true, false]);
        let cusp = [5.0, 7.5, 0.0, 0.0, 0.0, 0.0];
        assert_eq!(pieces[1].end, cusp);
        for s in &pieces[1..3] {
            assert!(s.curve.length() > 1e-5 && s.curve.length() < 1e-2);
        }
        // Where chord and curve meet the curvature is finite, and nothing moved.
        assert!(pieces[0].curve.curvature_at_s(pieces[0].curve.length()) < 100.0);
        assert!(pieces[3].curve.curvature_at_s(0.0) < 100.0);
        assert!(distance_from(&pieces, &original) <= EXACT_CHORD_MM);
    }
}
