//! Points and angles in the compensation plane: (first, second) axis of [`Plane::axes`].

use crate::command::{Axes, Plane};
use core::f64::consts::{PI, TAU};

/// A point or vector in the plane, mm.
pub type V2 = [f64; 2];

/// The plane coordinates of `p`.
pub fn of(plane: Plane, p: &Axes) -> V2 {
    let (a, b, _) = plane.axes();
    [p[a], p[b]]
}

/// `p` with its plane coordinates replaced by `q`.
pub fn with(plane: Plane, mut p: Axes, q: V2) -> Axes {
    let (a, b, _) = plane.axes();
    p[a] = q[0];
    p[b] = q[1];
    p
}

/// Direction of `to - from`, radians.
pub fn angle(from: V2, to: V2) -> f64 {
    libm::atan2(to[1] - from[1], to[0] - from[0])
}

/// `p` moved by `len` in direction `dir` (radians).
pub fn step(p: V2, len: f64, dir: f64) -> V2 {
    [p[0] + len * libm::cos(dir), p[1] + len * libm::sin(dir)]
}

/// Distance between two points, mm.
pub fn dist(p: V2, q: V2) -> f64 {
    libm::hypot(q[0] - p[0], q[1] - p[1])
}

/// Dot product of `b - a` and `c - a`.
pub fn dot_from(a: V2, b: V2, c: V2) -> f64 {
    (b[0] - a[0]) * (c[0] - a[0]) + (b[1] - a[1]) * (c[1] - a[1])
}

/// The angle an arc sweeps from `start` to `end` round `center` (`ccw` counter-clockwise),
/// radians, > 0, with `extra_turns` full turns more: the rule the planner's arcs use (an arc
/// whose end is within 1e-12 rad of its start, or before it, goes round the full turn).
pub fn sweep(start: V2, center: V2, ccw: bool, extra_turns: u32, end: V2) -> f64 {
    let a = angle(center, start);
    let b = angle(center, end);
    let mut phi = if ccw { b - a } else { a - b };
    phi -= TAU * libm::floor(phi / TAU);
    if phi <= 1e-12 {
        phi += TAU;
    }
    phi + TAU * f64::from(extra_turns)
}

/// `x` normalised to `[-PI/2, 3PI/2)` as LinuxCNC does for the corner angle of arcs.
pub fn around_half_turn(x: f64) -> f64 {
    if x > 1.5 * PI {
        x - TAU
    } else if x < -0.5 * PI {
        x + TAU
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweep_follows_the_direction_and_full_turns() {
        let c = [0.0, 0.0];
        let q = [1.0, 0.0];
        let top = [0.0, 1.0];
        assert!((sweep(q, c, true, 0, top) - PI / 2.0).abs() < 1e-15);
        assert!((sweep(q, c, false, 0, top) - 1.5 * PI).abs() < 1e-15);
        assert!((sweep(q, c, true, 0, q) - TAU).abs() < 1e-15);
        assert!((sweep(q, c, false, 2, q) - 3.0 * TAU).abs() < 1e-15);
    }

    #[test]
    fn points_move_in_and_out_of_the_plane() {
        let p = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        assert_eq!(of(Plane::Zx, &p), [3.0, 1.0]);
        assert_eq!(
            with(Plane::Zx, p, [7.0, 8.0]),
            [8.0, 2.0, 7.0, 4.0, 5.0, 6.0]
        );
        assert_eq!(around_half_turn(1.6 * PI), 1.6 * PI - TAU);
        assert_eq!(around_half_turn(-0.6 * PI), -0.6 * PI + TAU);
    }
}
