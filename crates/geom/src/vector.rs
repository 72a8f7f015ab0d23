//! Small fixed-size vector helpers on 6-axis points.

/// Number of axes carried by every point (X, Y, Z, A, B, C).
pub const AXES: usize = 6;

/// A point or vector in machine coordinates: X, Y, Z in mm, A, B, C in the
/// units of the rotary axes (degrees or radians, as the caller chose). Unused
/// axes are zero.
pub type Point = [f64; AXES];

/// `a + k * b`.
#[inline(always)]
pub(crate) fn axpy(a: &Point, k: f64, b: &Point) -> Point {
    core::array::from_fn(|i| a[i] + k * b[i])
}

/// `a - b`.
#[inline(always)]
pub(crate) fn sub(a: &Point, b: &Point) -> Point {
    core::array::from_fn(|i| a[i] - b[i])
}

/// `k * a`.
#[inline(always)]
pub(crate) fn scale(k: f64, a: &Point) -> Point {
    core::array::from_fn(|i| k * a[i])
}

/// Dot product.
#[inline(always)]
pub(crate) fn dot(a: &Point, b: &Point) -> f64 {
    let mut s = 0.0;
    for i in 0..AXES {
        s += a[i] * b[i];
    }
    s
}

/// Euclidean norm.
#[inline(always)]
pub(crate) fn norm(a: &Point) -> f64 {
    libm::sqrt(dot(a, a))
}

/// Euclidean distance between two points.
#[inline]
pub fn distance(a: &Point, b: &Point) -> f64 {
    norm(&sub(a, b))
}

/// True if every component is finite.
pub(crate) fn is_finite(a: &Point) -> bool {
    a.iter().all(|x| x.is_finite())
}
