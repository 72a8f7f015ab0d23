//! The common parametric-curve interface shared by lines, arcs and NURBS.

use crate::vector::Point;

/// Position and its first three derivatives with respect to the curve's own
/// parameter `u` (or, for the `*_at_s` methods, with respect to arc length).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Derivs {
    /// Position `C`.
    pub p: Point,
    /// First derivative `C'`.
    pub d1: Point,
    /// Second derivative `C''`.
    pub d2: Point,
    /// Third derivative `C'''`.
    pub d3: Point,
}

/// A curve `C(u)` on a closed parameter interval, split into smooth pieces
/// (knot spans for NURBS, a single piece for lines and arcs).
///
/// Inside a piece the curve is C-infinity; at piece boundaries it may be only
/// as smooth as the knot multiplicity allows. Evaluation never allocates.
pub trait Parametric {
    /// Parameter domain `(u_start, u_end)`, `u_start < u_end`.
    fn domain(&self) -> (f64, f64);
    /// Number of smooth pieces (at least one).
    fn piece_count(&self) -> usize;
    /// Parameter interval of piece `i` (panics unless `i < piece_count()`).
    fn piece_range(&self, i: usize) -> (f64, f64);
    /// Index of the piece containing `u` (clamped into the domain).
    fn piece_of(&self, u: f64) -> usize;
    /// Position at `u` using piece `i` (`i < piece_count()`, else panics;
    /// `u` outside the piece extrapolates that piece's formula).
    fn point_in(&self, i: usize, u: f64) -> Point;
    /// Position and first three derivatives at `u` using piece `i`.
    fn derivs_in(&self, i: usize, u: f64) -> Derivs;
    /// Parametric speed `|dC/du|` at `u` using piece `i` (what arc length integrates).
    fn speed_in(&self, i: usize, u: f64) -> f64 {
        crate::vector::norm(&self.derivs_in(i, u).d1)
    }

    /// Position at `u` (clamped into the domain).
    fn point(&self, u: f64) -> Point;
    /// Position and first three derivatives at `u` (clamped into the domain).
    fn derivs(&self, u: f64) -> Derivs;
    /// The speed `|dC/du|` when it is the same everywhere, so that arc length is linear in
    /// `u` (lines, circular arcs and helices); `None` otherwise.
    fn constant_speed(&self) -> Option<f64> {
        None
    }
}
