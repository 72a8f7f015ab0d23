//! `Curve`: any geometry together with its arc-length table, evaluated by
//! arc length `s` (mm).

use crate::arc::Arc;
use crate::arclength::{ArcLengthTable, Cursor};
use crate::diffgeom::{Frame, frame, s_derivs};
use crate::line::Line;
use crate::nurbs::Nurbs;
use crate::param::{Derivs, Parametric};
use crate::vector::Point;
use alloc::vec::Vec;

/// The supported curve shapes.
#[derive(Debug, Clone)]
pub enum Geometry {
    /// Straight line (G0/G1).
    Line(Line),
    /// Arc, helix or spiral (G2/G3).
    Arc(Arc),
    /// Rational B-spline or Bézier segment (G5, G5.1, G6.2).
    Nurbs(Nurbs),
}

macro_rules! delegate {
    ($self:ident, $g:ident => $e:expr) => {
        match $self {
            Geometry::Line($g) => $e,
            Geometry::Arc($g) => $e,
            Geometry::Nurbs($g) => $e,
        }
    };
}

impl Parametric for Geometry {
    fn domain(&self) -> (f64, f64) {
        delegate!(self, g => g.domain())
    }
    fn piece_count(&self) -> usize {
        delegate!(self, g => g.piece_count())
    }
    fn piece_range(&self, i: usize) -> (f64, f64) {
        delegate!(self, g => g.piece_range(i))
    }
    fn piece_of(&self, u: f64) -> usize {
        delegate!(self, g => g.piece_of(u))
    }
    #[inline]
    fn point_in(&self, i: usize, u: f64) -> Point {
        delegate!(self, g => g.point_in(i, u))
    }
    #[inline]
    fn derivs_in(&self, i: usize, u: f64) -> Derivs {
        delegate!(self, g => g.derivs_in(i, u))
    }
    #[inline]
    fn speed_in(&self, i: usize, u: f64) -> f64 {
        delegate!(self, g => g.speed_in(i, u))
    }
    fn point(&self, u: f64) -> Point {
        delegate!(self, g => g.point(u))
    }
    fn derivs(&self, u: f64) -> Derivs {
        delegate!(self, g => g.derivs(u))
    }
    fn constant_speed(&self) -> Option<f64> {
        delegate!(self, g => g.constant_speed())
    }
}

/// Arc-length leaves [`Curve::prefetch_start`] prefetches.
const START_LEAVES: usize = 2;

/// A curve ready for real-time use: geometry plus arc-length table.
///
/// Building allocates (the table); every method taking `s` is
/// allocation-free with bounded cost. `s` is clamped into `[0, length]`.
#[derive(Debug, Clone)]
pub struct Curve {
    geom: Geometry,
    table: ArcLengthTable,
}

impl From<Line> for Curve {
    fn from(g: Line) -> Curve {
        Curve::new(Geometry::Line(g))
    }
}

impl From<Arc> for Curve {
    fn from(g: Arc) -> Curve {
        Curve::new(Geometry::Arc(g))
    }
}

impl From<Nurbs> for Curve {
    fn from(g: Nurbs) -> Curve {
        Curve::new(Geometry::Nurbs(g))
    }
}

impl Curve {
    /// Wraps `geom` and builds its arc-length table.
    pub fn new(geom: Geometry) -> Curve {
        let table = ArcLengthTable::new(&geom);
        Curve { geom, table }
    }

    /// A NURBS curve split at the increasing interior knots `cuts`, each part keeping its
    /// slice of this curve's arc-length table instead of building its own (the parts'
    /// knot spans are this curve's). `None` when the curve is not a NURBS, a cut is not a
    /// knot, or the split fails.
    pub fn split_at_knots(&self, cuts: &[f64]) -> Option<Vec<Curve>> {
        let Geometry::Nurbs(n) = &self.geom else {
            return None;
        };
        if cuts.iter().any(|u| !n.knots().contains(u)) {
            return None;
        }
        let parts = n.split_at(cuts).ok()?;
        let mut first = 0;
        let mut out = Vec::with_capacity(parts.len());
        for part in parts {
            let count = part.piece_count();
            // The parts' spans must be this curve's, in order.
            let same = (0..count).all(|i| part.piece_range(i) == n.piece_range(first + i));
            if !same {
                return None;
            }
            let table = self.table.pieces(first, count)?;
            first += count;
            out.push(Curve {
                geom: Geometry::Nurbs(part),
                table,
            });
        }
        (first == n.piece_count()).then_some(out)
    }

    /// The underlying geometry (parameter `u`).
    pub fn geometry(&self) -> &Geometry {
        &self.geom
    }

    /// The arc-length table.
    pub fn table(&self) -> &ArcLengthTable {
        &self.table
    }

    /// Total length (mm).
    pub fn length(&self) -> f64 {
        self.table.length()
    }

    /// Curve parameter at arc length `s`.
    pub fn u_at_s(&self, s: f64) -> f64 {
        self.table.u_at_s(s).u
    }

    /// Arc length at curve parameter `u`.
    pub fn s_at_u(&self, u: f64) -> f64 {
        self.table.s_at_u(u)
    }

    /// Position at arc length `s`.
    pub fn point_at_s(&self, s: f64) -> Point {
        let inv = self.table.u_at_s(s);
        self.geom.point_in(inv.piece, inv.u)
    }

    /// Position at arc length `s`, with a cursor for monotone queries.
    #[inline]
    pub fn point_at_s_cursor(&self, s: f64, cursor: &mut Cursor) -> Point {
        let inv = self.table.u_at_s_cursor(s, cursor);
        self.geom.point_in(inv.piece, inv.u)
    }

    /// Position and derivatives with respect to arc length at `s`:
    /// `d1` unit tangent, `d2` curvature vector, `d3` its derivative.
    pub fn derivs_at_s(&self, s: f64) -> Derivs {
        let inv = self.table.u_at_s(s);
        s_derivs(&self.geom.derivs_in(inv.piece, inv.u))
    }

    /// [`Curve::derivs_at_s`] with a cursor for monotone queries.
    #[inline]
    pub fn derivs_at_s_cursor(&self, s: f64, cursor: &mut Cursor) -> Derivs {
        let inv = self.table.u_at_s_cursor(s, cursor);
        s_derivs(&self.geom.derivs_in(inv.piece, inv.u))
    }

    /// Tangent, curvature, `dκ/ds` and torsion at arc length `s`.
    pub fn frame_at_s(&self, s: f64) -> Frame {
        frame(&self.derivs_at_s(s))
    }

    /// Curvature `κ` (1/mm) at arc length `s`.
    pub fn curvature_at_s(&self, s: f64) -> f64 {
        self.frame_at_s(s).curvature
    }

    /// Prefetches what the first evaluations near the start of the curve read: the first
    /// arc-length leaves and, for a NURBS, the first span's knots, control points and
    /// reciprocals. A hint for a real-time caller about to enter the curve (see
    /// [`crate::prefetch`]); it changes no result.
    #[inline]
    pub fn prefetch_start(&self) {
        self.table.prefetch_start(START_LEAVES);
        if let Geometry::Nurbs(n) = &self.geom {
            n.prefetch_start();
        }
    }

    /// Number of smooth pieces (knot spans; 1 for lines and arcs).
    pub fn piece_count(&self) -> usize {
        self.geom.piece_count()
    }

    /// Arc-length interval `(s0, s1)` of piece `i`.
    pub fn piece_s_range(&self, i: usize) -> (f64, f64) {
        let (a, b) = self.geom.piece_range(i);
        (self.table.s_at_u(a), self.table.s_at_u(b))
    }
}
