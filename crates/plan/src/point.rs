//! Small vector arithmetic on points (mm) for the path-shaping code.

use contour_geom::Point;

/// `a - b`.
pub(crate) fn sub(a: &Point, b: &Point) -> Point {
    core::array::from_fn(|i| a[i] - b[i])
}

/// Dot product.
pub(crate) fn dot(a: &Point, b: &Point) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Euclidean length.
pub(crate) fn norm(a: &Point) -> f64 {
    libm::sqrt(dot(a, a))
}

/// `a` scaled to unit length.
pub(crate) fn unit(a: &Point) -> Point {
    let n = norm(a);
    core::array::from_fn(|i| a[i] / n)
}

/// `a + t (b - a)`.
pub(crate) fn lerp(a: &Point, b: &Point, t: f64) -> Point {
    core::array::from_fn(|i| a[i] + t * (b[i] - a[i]))
}

/// Distance from `q` to the segment `a`-`b`, mm.
pub(crate) fn distance_to_segment(q: &Point, a: &Point, b: &Point) -> f64 {
    let ab = sub(b, a);
    let len2 = dot(&ab, &ab);
    let t = if len2 > 0.0 {
        (dot(&sub(q, a), &ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    norm(&sub(q, &lerp(a, b, t)))
}
