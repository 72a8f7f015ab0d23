//! Geometry kernel of contour: lines, circular arcs, helices and spirals, rational NURBS
//! (degree 1 to 7, up to six axes) with derivatives up to third order, arc length and its
//! inverse, curvature, torsion, per-axis derivative bounds, splitting and closest points.
//!
//! `no_std`; allocation happens only when a curve is built (`Nurbs::new`, `Curve::new`,
//! `Nurbs::split`), never when it is evaluated (fixed-size stack buffers).
//! Units: mm for lengths, radians for angles; A, B, C carry whatever unit the caller uses
//! and enter the arc length as Euclidean coordinates.
#![no_std]
#![deny(clippy::undocumented_unsafe_blocks)]

extern crate alloc;

mod arc;
mod arclength;
mod bounds;
mod chebyshev;
mod closest;
mod curve;
mod diffgeom;
mod error;
mod line;
mod nurbs;
mod param;
pub mod prefetch;
mod quadrature;
mod vector;

pub use arc::Arc;
pub use arclength::{ArcLengthTable, Cursor, Inverse, MAX_ITER};
pub use bounds::{AxisBounds, BOUND_SAMPLES};
pub use closest::Closest;
pub use curve::{Curve, Geometry};
pub use diffgeom::{Frame, frame, s_derivs};
pub use error::GeomError;
pub use line::Line;
pub use nurbs::rules as nurbs_rules;
pub use nurbs::{MAX_DEGREE, Nurbs, NurbsError};
pub use param::{Derivs, Parametric};
pub use vector::{AXES, Point, distance};
