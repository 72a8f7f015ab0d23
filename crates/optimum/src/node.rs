//! The path at one grid node: its derivatives with respect to arc length on each side (they
//! differ where the curvature jumps: at a knot of a degree-2 NURBS, at a line-arc junction),
//! the segment each side belongs to, and the speed cap from the feed, the axis velocities and
//! the chord error.

use contour_geom::{AXES, Cursor, Parametric, s_derivs};
use contour_plan::ceiling::MachineLimits;
use contour_plan::path::segment_starts;

use crate::OptimumError;
use crate::limits::SegmentLimits;
use crate::section::Section;

/// Tangent, curvature or curvature-rate components below this magnitude do not load their
/// axis (as in [`contour_plan::bound`]).
pub const TINY: f64 = 1e-9;

/// Where a node lies on a section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Place {
    /// On segment `seg` at `s_mm` of arc length from its start (its ends included).
    On {
        /// Segment index in the section.
        seg: usize,
        /// Arc length from the segment start, mm.
        s_mm: f64,
    },
    /// The (tangent) junction between segments `seg` and `seg + 1`.
    Junction {
        /// Index of the segment before the junction.
        seg: usize,
    },
    /// The knot between pieces `piece - 1` and `piece` of segment `seg`.
    Knot {
        /// Segment index in the section.
        seg: usize,
        /// Index of the piece that starts at the knot.
        piece: usize,
    },
}

/// The path on one side of a node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Side {
    /// Index of the segment this side belongs to.
    pub seg: usize,
    /// Unit tangent `dC/ds`.
    pub d1: [f64; AXES],
    /// Curvature vector `d²C/ds²`, 1/mm.
    pub d2: [f64; AXES],
    /// Its derivative `d³C/ds³`, 1/mm².
    pub d3: [f64; AXES],
}

/// One grid node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// Arc length from the section start, mm.
    pub s_mm: f64,
    /// The path just before the node.
    pub left: Side,
    /// The path just after the node (equal to `left` where the path is smooth).
    pub right: Side,
    /// Largest squared path speed the feed, the axis velocities and the chord error allow,
    /// mm²/s².
    pub b_cap: f64,
}

impl Node {
    /// The distinct sides: one where the path is smooth, both at a jump.
    pub fn sides(&self) -> impl Iterator<Item = &Side> {
        let two = self.left != self.right;
        core::iter::once(&self.left).chain(two.then_some(&self.right))
    }

    /// Largest jump of axis `axis`'s curvature component across the node, 1/mm.
    pub fn curvature_jump(&self, axis: usize) -> f64 {
        (self.left.d2[axis] - self.right.d2[axis]).abs()
    }
}

/// Evaluates places of one section: keeps a cursor per segment for monotone queries.
pub struct Evaluator<'a> {
    section: &'a Section<'a>,
    limits: &'a [SegmentLimits],
    machine: &'a MachineLimits,
    /// Arc length at the start of every segment, mm, and one more entry for the end.
    starts: Vec<f64>,
    cursors: Vec<Cursor>,
}

impl<'a> Evaluator<'a> {
    /// An evaluator of `section`, whose segments run under `limits`, on machine `machine`.
    pub fn new(
        section: &'a Section<'a>,
        limits: &'a [SegmentLimits],
        machine: &'a MachineLimits,
    ) -> Evaluator<'a> {
        Evaluator {
            section,
            limits,
            machine,
            starts: segment_starts(section.segments.iter().copied()),
            cursors: vec![Cursor::default(); section.segments.len()],
        }
    }

    /// Arc length at the start of segment `seg` from the section start, mm (the section's
    /// length for `seg` = the segment count).
    pub fn start_of(&self, seg: usize) -> f64 {
        self.starts[seg]
    }

    /// The segment's derivatives at `s_mm` from its start.
    fn side_on(&mut self, seg: usize, s_mm: f64) -> Side {
        let d = self.section.segments[seg]
            .curve
            .derivs_at_s_cursor(s_mm, &mut self.cursors[seg]);
        Side {
            seg,
            d1: d.d1,
            d2: d.d2,
            d3: d.d3,
        }
    }

    /// The derivatives of piece `piece` of segment `seg` at parameter `u`.
    fn side_in(&self, seg: usize, piece: usize, u: f64) -> Side {
        let d = s_derivs(
            &self.section.segments[seg]
                .curve
                .geometry()
                .derivs_in(piece, u),
        );
        Side {
            seg,
            d1: d.d1,
            d2: d.d2,
            d3: d.d3,
        }
    }

    /// The node at `place`. Fails when a side moves an axis without limits.
    pub fn node(&mut self, place: Place) -> Result<Node, OptimumError> {
        let (s_mm, left, right) = match place {
            Place::On { seg, s_mm } => {
                let side = self.side_on(seg, s_mm);
                (self.starts[seg] + s_mm, side, side)
            }
            Place::Junction { seg } => {
                let len = self.section.segments[seg].curve.length();
                let left = self.side_on(seg, len);
                let right = self.side_on(seg + 1, 0.0);
                (self.starts[seg + 1], left, right)
            }
            Place::Knot { seg, piece } => {
                let curve = &self.section.segments[seg].curve;
                let (u, _) = curve.geometry().piece_range(piece);
                let (s, _) = curve.piece_s_range(piece);
                let left = self.side_in(seg, piece - 1, u);
                let right = self.side_in(seg, piece, u);
                (self.starts[seg] + s, left, right)
            }
        };
        let mut b_cap = f64::INFINITY;
        for side in [&left, &right] {
            b_cap = b_cap.min(self.side_cap(side)?);
        }
        Ok(Node {
            s_mm,
            left,
            right,
            b_cap,
        })
    }

    /// The path on segment `seg` at `s_mm` from its start, and its speed cap (mm²/s², as
    /// [`Node::b_cap`]).
    pub fn probe(&mut self, seg: usize, s_mm: f64) -> Result<(Side, f64), OptimumError> {
        let side = self.side_on(seg, s_mm);
        Ok((side, self.side_cap(&side)?))
    }

    /// Largest `v²` (mm²/s²) on `side`: feed, axis velocities, chord error at the period.
    fn side_cap(&self, side: &Side) -> Result<f64, OptimumError> {
        let lim = &self.limits[side.seg];
        let line = self.section.segments[side.seg].line;
        let mut v = lim.feed_mm_s;
        let mut kk = 0.0;
        for i in 0..AXES {
            let moves = side.d1[i].abs() > TINY || side.d2[i].abs() > TINY;
            let curving = side.d3[i].abs() > TINY;
            let (vel, acc, jerk) = (
                lim.velocity_mm_s[i],
                lim.acceleration_mm_s2[i],
                lim.jerk_mm_s3[i],
            );
            let missing = vel.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater)
                || acc.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater)
                || (lim.soft && jerk.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater));
            if (moves || curving) && missing {
                return Err(OptimumError::MissingAxis { line, axis: i });
            }
            if side.d1[i].abs() > TINY {
                v = v.min(vel / side.d1[i].abs());
            }
            kk += side.d2[i] * side.d2[i];
        }
        let (chord, period) = (self.machine.chord_mm, self.machine.period_s);
        if kk > 0.0 && chord > 0.0 && period > 0.0 {
            let rho = 1.0 / kk.sqrt();
            if rho > chord {
                v = v.min(2.0 * (2.0 * rho * chord - chord * chord).sqrt() / period);
            }
        }
        if !v.is_finite() || v <= 0.0 {
            return Err(OptimumError::NoMotion { line });
        }
        Ok(v * v)
    }
}
