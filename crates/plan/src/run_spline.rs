//! The spline of one run of dense lines, with the straight ends it joins the path by.
//!
//! A run's spline starts and ends tangent to a straight end ([`crate::run_end`]), with zero
//! curvature: the straight end covers the run's first (last) lines, as many as the cubic
//! fitted to them keeps within a quarter of the band of it (the vertices within half),
//! up to [`crate::run_end::CHORD_MM`] long, at least one line. The spline starts half way
//! along it; its outer half stays straight (the head, or the tail at the end), so the
//! corner beyond it is blended between straight lines as before, within the blend tolerance
//! lowered by the straight end's deviation from the lines it replaces. The spline keeps the
//! band lowered by that deviation where it follows the straight end's half (from its midpoint
//! to the vertex where the lines it replaces end), and the whole band elsewhere: a
//! band lowered all along by a deviation at one end gave a rounded program and its exact twin
//! (whose straight ends differ by a micrometre or two) other spans mid-run. Where the run's end
//! vertex may move ([`Movable`]), the straight end starts where the fitted cubic puts it, and
//! its blend tolerance is lowered by the larger of its deviation and the move.

use crate::fit::{Joint, OffLines, Problem, Start, chord_params};
use crate::path::Segment;
use crate::point::{lerp, norm, sub};
use crate::run_end::{Corner, StraightEnd, straight_end};
use alloc::vec::Vec;
use contour_gcode::command::PathControl;
use contour_geom::{Curve, Line, Nurbs, Point};

/// Length of the spans the fit starts from, mm.
const SPAN_MM: f64 = 2.0;
/// Fewest fitted points per starting span.
const POINTS_PER_SPAN: f64 = 8.0;
/// Longest step between fitted points along a line, mm.
const DATA_STEP_MM: f64 = 0.25;
/// Fewest spans of a cut spline that the next fit refits.
const CONTINUED_SPANS: usize = 3;
/// Largest deviation of a straight end from the lines it replaces, as a share of the band.
const CHORD_SHARE: f64 = 0.25;
/// Farthest a run's end vertex may move ([`Corner::Free`]), as a share of the band (or of
/// what the line beyond it allows, when that is less).
const CORNER_SHARE: f64 = 0.25;

/// How far the programmed line beyond a run's first and last vertex can follow a move of that
/// vertex, mm: the smaller of that line's blend tolerance and band, 0 where no such line is
/// (a line of the run's feed under blending; see `compress`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Movable {
    pub start_mm: f64,
    pub end_mm: f64,
}

/// The rest of a spline cut at a knot, which the next run's spline continues.
#[derive(Debug)]
pub(crate) struct Lead {
    /// The start the continuing fit keeps.
    joint: Joint,
    /// The point of `run[0]` that the joint pairs with (where the fitted polyline starts).
    start_point: Point,
    /// Lines of the run the rest covers: the continuing run starts with them.
    pub covered: usize,
    /// The rest as it was checked, ending at `rest_end`, and the straight end after it: what
    /// is emitted when the continued run cannot be fitted (its curve is only built then).
    pub rest: Nurbs,
    pub rest_end: Point,
    pub tail: Option<Segment>,
}

/// A fitted run: the straight end before the spline (none when it continues a cut spline),
/// the spline, and either the straight end after it or, for a spline cut before its end,
/// the rest to be continued.
pub(crate) struct Fitted {
    pub head: Option<Segment>,
    pub spline: Segment,
    pub tail: Option<Segment>,
    pub next: Option<Lead>,
    /// The largest distance of the spline from the programmed lines, mm.
    pub deviation_mm: f64,
    /// Where the run's first and last vertex moved to ([`Movable`]), if they did.
    pub moved: [Option<Point>; 2],
}

/// How a run's spline starts: continuing a cut spline, or from a straight end.
enum Entry<'a> {
    Continued(&'a Lead),
    Straight(StraightEnd),
}

impl Entry<'_> {
    /// Lines of the run before the fitted polyline starts.
    fn lines(&self) -> usize {
        match self {
            Entry::Continued(_) => 0,
            Entry::Straight(e) => e.lines,
        }
    }

    /// Where the spline starts.
    fn point(&self) -> Point {
        match self {
            Entry::Continued(l) => l.start_point,
            Entry::Straight(e) => e.half_way(),
        }
    }

    /// The programmed path's curvature where the spline starts, 1/mm (0 for a continued one,
    /// whose first spans are kept).
    fn curvature_per_mm(&self) -> f64 {
        match self {
            Entry::Continued(_) => 0.0,
            Entry::Straight(e) => e.curvature_per_mm,
        }
    }

    /// How far the straight end strays from the lines it replaces, mm.
    fn deviation_mm(&self) -> f64 {
        match self {
            Entry::Continued(_) => 0.0,
            Entry::Straight(e) => e.deviation_mm,
        }
    }
}

/// The spline of a run of lines (continuing `lead` when given), with its straight ends or,
/// with `cut`, cut at a knot some spans before its end; `None` when the band cannot be kept.
/// The run's first and last vertex move where `movable` says they may.
///
/// The polyline fitted: the start (the midpoint of the start chord, or where the continued
/// spline was cut), the vertices, the midpoint of the end chord; lines longer than
/// [`DATA_STEP_MM`] get points in between, so that the fit follows them too.
pub(crate) fn fit_run(
    run: &[Segment],
    lead: Option<&Lead>,
    cut: bool,
    movable: Movable,
) -> Option<Fitted> {
    let (first, last) = (&run[0], &run[run.len() - 1]);
    let band_mm = first.modes.smoothing_mm;
    let corners: Vec<Point> = core::iter::once(first.line()?.start())
        .chain(run.iter().map(|s| s.end))
        .collect();
    let n = run.len();
    let max_chord = n / 4;
    let allowed_mm = CHORD_SHARE * band_mm;
    let corner = |line_mm: f64| match line_mm > 0.0 {
        true => Corner::Free(CORNER_SHARE * band_mm.min(line_mm)),
        false => Corner::Pinned,
    };
    let entry = match lead {
        Some(l) => Entry::Continued(l),
        None => Entry::Straight(straight_end(
            &corners,
            max_chord,
            allowed_mm,
            corner(movable.start_mm),
        )),
    };
    let reversed: Vec<Point> = corners.iter().rev().copied().collect();
    let exit = straight_end(
        &reversed,
        max_chord,
        allowed_mm,
        corner(if cut { 0.0 } else { movable.end_mm }),
    );
    let (ka, kb) = (entry.lines(), exit.lines);
    if ka + kb >= n {
        return None;
    }
    let start_point = entry.point();
    let end_point = exit.half_way();
    let chord_deviation_mm = entry.deviation_mm().max(exit.deviation_mm);
    let mut vertices: Vec<Point> = Vec::with_capacity(n + 2);
    vertices.push(start_point);
    // The index in `vertices` where each polyline segment ends, for the cut.
    let mut corner_ends: Vec<usize> = Vec::with_capacity(n);
    let inner = corners[ka.max(1)..=n - kb].iter().copied();
    for to in inner.chain(core::iter::once(end_point)) {
        let from = *vertices.last().expect("a start");
        let steps = libm::ceil(norm(&sub(&to, &from)) / DATA_STEP_MM).max(1.0) as usize;
        vertices.extend((1..steps).map(|k| lerp(&from, &to, k as f64 / steps as f64)));
        vertices.push(to);
        corner_ends.push(vertices.len() - 1);
    }
    let start = match &entry {
        Entry::Continued(l) => Start::Joint(l.joint.clone()),
        Entry::Straight(e) => Start::Tangent(e.direction),
    };
    let params = chord_params(&vertices);
    let spacing = params[params.len() - 1] / (vertices.len() - 1) as f64;
    // The polyline runs off the programmed lines only from the start point to the first
    // vertex kept, and from the last vertex kept to the end point: only there does a straight
    // end's deviation lower the band.
    let ends = [
        OffLines {
            lines: corner_ends[0],
            deviation_mm: entry.deviation_mm(),
        },
        OffLines {
            lines: vertices.len() - 1 - corner_ends[corner_ends.len() - 2],
            deviation_mm: exit.deviation_mm,
        },
    ];
    let fitted = crate::fit::fit(&Problem {
        vertices: &vertices,
        params: &params,
        start: &start,
        end_direction: exit.direction.map(|c| -c),
        band_mm,
        ends,
        end_curvatures_per_mm: [entry.curvature_per_mm(), exit.curvature_per_mm],
        span_mm: SPAN_MM.max(POINTS_PER_SPAN * spacing),
        min_span_mm: spacing,
    })?;
    let straight = |s: &Segment, from: Point, to: Point, deviation_mm: f64| {
        let mut modes = s.modes;
        if let PathControl::Blend { kind, tolerance_mm } = modes.path {
            modes.path = PathControl::Blend {
                kind,
                tolerance_mm: tolerance_mm - deviation_mm,
            };
        }
        Line::new(from, to).ok().map(|l| Segment {
            curve: Curve::from(l),
            end: to,
            modes,
            ..s.clone()
        })
    };
    // A straight end strays from the lines it replaces by its deviation from their vertices
    // after the first, and by how far its corner moved from the first.
    let off_mm =
        |e: &StraightEnd, vertex: &Point| e.deviation_mm.max(norm(&sub(&e.corner, vertex)));
    let head_off_mm = match &entry {
        Entry::Continued(_) => 0.0,
        Entry::Straight(e) => off_mm(e, &corners[0]),
    };
    let tail_off_mm = off_mm(&exit, &corners[n]);
    let head = match &entry {
        Entry::Continued(_) => None,
        Entry::Straight(e) => straight(first, e.corner, start_point, head_off_mm),
    };
    let tail = straight(last, end_point, exit.corner, tail_off_mm);
    let moved = [
        match &entry {
            Entry::Straight(e) if e.corner != corners[0] => Some(e.corner),
            _ => None,
        },
        (exit.corner != corners[n]).then_some(exit.corner),
    ];
    let segment = |curve: Curve, end: Point| Segment {
        curve,
        end,
        ..first.clone()
    };
    let nurbs = fitted.nurbs;
    let deviation_mm = (fitted.deviation_mm + chord_deviation_mm)
        .max(head_off_mm)
        .max(tail_off_mm);
    // A cut stays off the chords: the next run starts on a programmed line.
    let lines = Span {
        from: params[corner_ends[0]],
        to: params[corner_ends[corner_ends.len() - 2]],
    };
    let split = cut.then(|| cut_knot(nurbs.knots(), lines)).flatten();
    let Some(at) = split else {
        return Some(Fitted {
            head,
            spline: segment(Curve::from(nurbs), end_point),
            tail,
            next: None,
            deviation_mm,
            moved,
        });
    };
    let tau = nurbs.knots()[at];
    let (left, right) = nurbs.split(tau).ok()?;
    // The polyline segment the cut falls on, the run's line it lies on, and the point of it
    // that the cut's spline point pairs with.
    let v = params
        .partition_point(|&t| t <= tau)
        .clamp(1, vertices.len() - 1)
        - 1;
    let line_at = ka.saturating_sub(1) + corner_ends.partition_point(|&e| e <= v);
    let pairing = lerp(
        &vertices[v],
        &vertices[v + 1],
        (tau - params[v]) / (params[v + 1] - params[v]),
    );
    let rk = right.knots();
    let joint = Joint {
        points: [
            right.control_point(0),
            right.control_point(1),
            right.control_point(2),
        ],
        spans: [rk[4] - rk[3], rk[5] - rk[4]],
    };
    let left = Curve::from(left);
    let joint_point = left.point_at_s(left.length());
    Some(Fitted {
        head,
        spline: segment(left, joint_point),
        tail: None,
        next: Some(Lead {
            joint,
            start_point: pairing,
            covered: n - line_at,
            rest: right,
            rest_end: end_point,
            tail,
        }),
        deviation_mm,
        moved,
    })
}

/// A range of the fit's parameter.
struct Span {
    from: f64,
    to: f64,
}

/// The knot to cut a long run's spline at: the last interior knot inside `lines` and before
/// three quarters of its length that leaves at least [`CONTINUED_SPANS`] spans after it;
/// `None` when there is none.
fn cut_knot(knots: &[f64], lines: Span) -> Option<usize> {
    let total = knots[knots.len() - 1];
    let last_interior = knots.len() - 5;
    (6..=last_interior.checked_sub(CONTINUED_SPANS - 1)?)
        .rev()
        .find(|&k| knots[k] <= 0.75 * total && knots[k] > lines.from && knots[k] < lines.to)
}
