//! The path: interpreter moves as geometry-kernel curves, with feed, modes and the kind of
//! junction between neighbours.

use alloc::vec::Vec;
use contour_gcode::command::{Axes, Feed, Geometry, Modes, Move};
use contour_geom::{Arc, Curve, GeomError, Line, Nurbs};

/// Junctions whose tangents differ by less than this angle (radians) are tangent.
pub const TANGENT_ANGLE_RAD: f64 = 1e-6;

/// A move that cannot become a curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathError {
    /// Source line of the move.
    pub line: u32,
    /// Why the geometry kernel refused it.
    pub error: GeomError,
}

/// One move as a curve parametrised by arc length.
#[derive(Debug, Clone)]
pub struct Segment {
    /// The curve, from the move's start to its end.
    pub curve: Curve,
    /// Source line.
    pub line: u32,
    /// Feed as programmed.
    pub feed: Feed,
    /// Path, dynamics and smoothing modes.
    pub modes: Modes,
    /// The programmed end point, exactly as the interpreter computed it.
    pub end: Axes,
}

impl Segment {
    /// The segment's geometry as a line, when it is one.
    pub fn line(&self) -> Option<Line> {
        match self.curve.geometry() {
            contour_geom::Geometry::Line(l) => Some(*l),
            _ => None,
        }
    }
}

/// How the path continues at the end of a segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Junction {
    /// Same direction on both sides.
    Tangent,
    /// A corner turning by this angle (radians, in (0, π]).
    Corner(f64),
}

impl Junction {
    /// The junction from the end of `a` to the start of `b`.
    pub fn between(a: &Segment, b: &Segment) -> Junction {
        let t0 = a.curve.frame_at_s(a.curve.length()).tangent;
        let t1 = b.curve.frame_at_s(0.0).tangent;
        let dot: f64 = t0.iter().zip(&t1).map(|(x, y)| x * y).sum();
        let angle = libm::acos(dot.clamp(-1.0, 1.0));
        if angle < TANGENT_ANGLE_RAD {
            Junction::Tangent
        } else {
            Junction::Corner(angle)
        }
    }
}

/// Where each of `segments` starts along them, mm from the first one's start, and their total
/// length last (one more entry than segments).
pub fn segment_starts<'a>(segments: impl IntoIterator<Item = &'a Segment>) -> Vec<f64> {
    let segments = segments.into_iter();
    let mut starts = Vec::with_capacity(segments.size_hint().0 + 1);
    let mut s = 0.0;
    starts.push(s);
    for seg in segments {
        s += seg.curve.length();
        starts.push(s);
    }
    starts
}

/// The whole path, in order.
#[derive(Debug, Clone, Default)]
pub struct Path {
    /// The segments; zero-length moves are left out.
    pub segments: Vec<Segment>,
}

impl Path {
    /// Appends a move; moves that go nowhere are skipped (returns `Ok(false)`).
    pub fn push(&mut self, m: &Move, arc_radius_tolerance_mm: f64) -> Result<bool, PathError> {
        let err = |error| PathError {
            line: m.line,
            error,
        };
        let curve = match &m.geometry {
            Geometry::Line => match Line::new(m.start, m.end) {
                Ok(line) => Curve::from(line),
                Err(GeomError::ZeroLength) => return Ok(false),
                Err(e) => return Err(err(e)),
            },
            Geometry::Arc(a) => {
                let axis = a.axis();
                let center = [a.center[0], a.center[1], a.center[2]];
                let tol = arc_radius_tolerance_mm.max((a.start_radius_mm - a.end_radius_mm).abs());
                Curve::from(
                    Arc::new(m.start, m.end, center, axis, a.extra_turns, tol).map_err(err)?,
                )
            }
            Geometry::Nurbs(n) => Curve::from(
                Nurbs::new(
                    n.degree,
                    n.knots.clone(),
                    n.points.clone(),
                    n.weights.clone(),
                )
                .map_err(err)?,
            ),
        };
        if curve.length() == 0.0 {
            return Ok(false);
        }
        // G93: the move takes the programmed time, i.e. runs at its length over that time;
        // as a speed it survives blending, which shortens the move.
        let feed = match m.feed {
            Feed::Duration(t) if t > 0.0 => Feed::Velocity(curve.length() / t),
            f => f,
        };
        self.segments.push(Segment {
            curve,
            line: m.line,
            feed,
            modes: m.modes,
            end: m.end,
        });
        Ok(true)
    }

    /// Total length, mm (A B C count as Euclidean coordinates).
    pub fn length(&self) -> f64 {
        self.segments.iter().map(|s| s.curve.length()).sum()
    }

    /// The junction after segment `i` (`None` after the last one).
    pub fn junction(&self, i: usize) -> Option<Junction> {
        let a = self.segments.get(i)?;
        let b = self.segments.get(i + 1)?;
        Some(Junction::between(a, b))
    }

    /// The programmed point at the end of the path (machine coordinates).
    pub fn end(&self) -> Option<Axes> {
        self.segments.last().map(|s| s.end)
    }
}
