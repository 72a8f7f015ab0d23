//! Straight line in up to six axes, parametrised by its arc length.

use crate::error::GeomError;
use crate::param::{Derivs, Parametric};
use crate::vector::{Point, axpy, is_finite, norm, scale, sub};

/// Straight segment from `start` to `end`; the parameter is the arc length
/// `u ∈ [0, length]` (Euclidean over all six axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    start: Point,
    dir: Point,
    length: f64,
}

impl Line {
    /// Builds the line; rejects non-finite coordinates and lengths below
    /// 1e-12 (mm).
    pub fn new(start: Point, end: Point) -> Result<Line, GeomError> {
        if !is_finite(&start) || !is_finite(&end) {
            return Err(GeomError::NonFinite);
        }
        let d = sub(&end, &start);
        let length = norm(&d);
        if length.is_nan() || length <= 1e-12 {
            return Err(GeomError::ZeroLength);
        }
        Ok(Line {
            start,
            dir: scale(1.0 / length, &d),
            length,
        })
    }

    /// Start point.
    pub fn start(&self) -> Point {
        self.start
    }

    /// End point.
    pub fn end(&self) -> Point {
        axpy(&self.start, self.length, &self.dir)
    }

    /// Length (mm, Euclidean over all axes).
    pub fn length(&self) -> f64 {
        self.length
    }
}

impl Parametric for Line {
    fn domain(&self) -> (f64, f64) {
        (0.0, self.length)
    }
    fn piece_count(&self) -> usize {
        1
    }
    fn piece_range(&self, _i: usize) -> (f64, f64) {
        (0.0, self.length)
    }
    fn piece_of(&self, _u: f64) -> usize {
        0
    }
    #[inline]
    fn point_in(&self, _i: usize, u: f64) -> Point {
        axpy(&self.start, u, &self.dir)
    }
    #[inline]
    fn derivs_in(&self, i: usize, u: f64) -> Derivs {
        Derivs {
            p: self.point_in(i, u),
            d1: self.dir,
            ..Derivs::default()
        }
    }
    fn point(&self, u: f64) -> Point {
        self.point_in(0, u.clamp(0.0, self.length))
    }
    fn derivs(&self, u: f64) -> Derivs {
        self.derivs_in(0, u.clamp(0.0, self.length))
    }
    fn constant_speed(&self) -> Option<f64> {
        Some(norm(&self.dir))
    }
}
