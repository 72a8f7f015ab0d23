//! The arc families: one arc or helix from the origin in G17, G18 or G19 (partial, full, or
//! on LinuxCNC up to three turns), and chains of tangent arcs of different radii that turn
//! one way or the other (S-curves).
//!
//! A chain's junctions are tangent to the last bit: every arc starts and ends where its
//! radius points along a Pythagorean direction `(a, b) / c` (`a² + b² = c²`, integers) and
//! its radius is a multiple of `c` grid steps at both ends, so the centres and the
//! junction are collinear in the written decimals. (Rounding a centre to the grid otherwise
//! turns the tangent by up to a grid step over the radius, above the planner's tangent
//! angle of 1e-6 rad: a corner, a stop.)

use super::program::Program;
use crate::cam::CamDialect;
use crate::rng::{Rng, Span};
use crate::words::Plane;
use std::f64::consts::TAU;

/// Radii drawn, mm (log-uniform).
const RADIUS_MM: Span = Span { lo: 0.5, hi: 100.0 };
/// Partial sweeps of one arc, degrees.
const SWEEP_DEG: Span = Span {
    lo: 10.0,
    hi: 350.0,
};
/// Sweeps aimed at in a chain, degrees.
const CHAIN_SWEEP_DEG: Span = Span {
    lo: 20.0,
    hi: 270.0,
};
/// Helix lifts, mm.
const LIFT_MM: Span = Span { lo: 0.1, hi: 30.0 };
/// Arcs in a chain.
const CHAIN_ARCS: std::ops::RangeInclusive<usize> = 2..=6;
/// Pythagorean triples `(a, b, c)`: the radius directions of chain junctions.
const TRIPLES: [[i64; 3]; 7] = [
    [1, 0, 1],
    [3, 4, 5],
    [5, 12, 13],
    [8, 15, 17],
    [7, 24, 25],
    [20, 21, 29],
    [9, 40, 41],
];

/// The centre-offset letters of axes X, Y, Z.
const CENTRE_LETTERS: [&str; 3] = ["I", "J", "K"];

/// A unit direction `(a, b) / c` in the plane with integer `a`, `b`, `c`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Direction {
    a: i64,
    b: i64,
    c: i64,
}

impl Direction {
    fn angle_rad(self) -> f64 {
        (self.b as f64).atan2(self.a as f64)
    }

    fn reversed(self) -> Direction {
        Direction {
            a: -self.a,
            b: -self.b,
            c: self.c,
        }
    }
}

/// Every direction of [`TRIPLES`]: both orders and all signs.
fn directions() -> Vec<Direction> {
    let mut out: Vec<Direction> = Vec::new();
    for [a, b, c] in TRIPLES {
        for (x, y) in [(a, b), (b, a)] {
            for (sx, sy) in [(1, 1), (1, -1), (-1, 1), (-1, -1)] {
                let d = Direction {
                    a: sx * x,
                    b: sy * y,
                    c,
                };
                if !out.contains(&d) {
                    out.push(d);
                }
            }
        }
    }
    out
}

fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// The sweep from radius direction `from` to `to` in the arc's sense, in `[0, 2π)`, rad.
fn sweep_rad(from: f64, to: f64, ccw: bool) -> f64 {
    let d = if ccw { to - from } else { from - to };
    d.rem_euclid(TAU)
}

/// The motion word of an arc's sense.
fn code(ccw: bool) -> &'static str {
    if ccw { "G3" } else { "G2" }
}

/// X, Y, Z words of a point in grid steps.
fn steps_words(p: &Program, steps: [i64; 3]) -> String {
    format!(
        "X{} Y{} Z{}",
        p.steps_word(steps[0]),
        p.steps_word(steps[1]),
        p.steps_word(steps[2])
    )
}

/// One arc or helix from the origin; returns its description and its plane.
pub(super) fn arc(p: &mut Program, rng: &mut Rng) -> (String, Plane) {
    let plane = Plane::ALL[rng.below(3)];
    let (a, b, n) = plane.axes();
    let ccw = rng.chance(0.5);
    let radius_mm = rng.log_in(RADIUS_MM);
    let full = rng.chance(0.35);
    let turns = if full && p.dialect == CamDialect::LinuxCnc {
        1 + rng.below(3)
    } else {
        1
    };
    let sweep = if full {
        TAU * turns as f64
    } else {
        rng.range(SWEEP_DEG.lo, SWEEP_DEG.hi).to_radians()
    };
    let lift_mm = if rng.chance(0.4) {
        rng.sign() * rng.log_in(LIFT_MM)
    } else {
        0.0
    };
    let phi0 = rng.angle();
    let grid = p.grid_mm();
    let offset = [
        (-radius_mm * phi0.cos() / grid).round() as i64,
        (-radius_mm * phi0.sin() / grid).round() as i64,
    ];
    let r_mm = (offset[0] as f64).hypot(offset[1] as f64) * grid;
    let phi1 = (-offset[1] as f64).atan2(-offset[0] as f64) + if ccw { sweep } else { -sweep };
    let mut end = [0.0; 3];
    if !full {
        end[a] = offset[0] as f64 * grid + r_mm * phi1.cos();
        end[b] = offset[1] as f64 * grid + r_mm * phi1.sin();
    }
    end[n] = lift_mm;
    let (words, _) = p.point_words(end);
    let turns_word = if turns > 1 {
        format!(" P{turns}")
    } else {
        String::new()
    };
    p.line(&format!(
        "{} {words} {}{} {}{}{turns_word}",
        code(ccw),
        CENTRE_LETTERS[a],
        p.steps_word(offset[0]),
        CENTRE_LETTERS[b],
        p.steps_word(offset[1]),
    ));
    let shape = if full {
        format!("{turns} full turn(s)")
    } else {
        format!("{:.0} deg", sweep.to_degrees())
    };
    let lift = if lift_mm == 0.0 {
        String::new()
    } else {
        format!(", helix lift {lift_mm:.2} mm")
    };
    let text = format!(
        "{} {} r {r_mm:.3} mm, {shape}{lift}",
        plane.code(),
        code(ccw)
    );
    (text, plane)
}

/// Two to six tangent arcs in a row in one plane, each of its own radius, most turning the
/// other way than the one before; returns the description and the plane.
pub(super) fn chain(p: &mut Program, rng: &mut Rng) -> (String, Plane) {
    let plane = Plane::ALL[rng.below(3)];
    let (a, b, _) = plane.axes();
    let dirs = directions();
    let count = rng.pick(&CHAIN_ARCS);
    let grid = p.grid_mm();
    let mut pos = [0i64; 2];
    let mut from = dirs[rng.below(dirs.len())];
    let mut ccw = rng.chance(0.5);
    let (mut radii, mut sweeps) = (Vec::new(), Vec::new());
    for k in 0..count {
        if k > 0 && rng.chance(0.7) {
            // An S: the next centre lies on the other side of the junction.
            ccw = !ccw;
            from = from.reversed();
        }
        let target = rng
            .range(CHAIN_SWEEP_DEG.lo, CHAIN_SWEEP_DEG.hi)
            .to_radians();
        let start = from.angle_rad();
        let to = *dirs
            .iter()
            .filter(|d| sweep_rad(start, d.angle_rad(), ccw) > 1e-9)
            .min_by(|x, y| {
                let e = |d: &Direction| (sweep_rad(start, d.angle_rad(), ccw) - target).abs();
                e(x).total_cmp(&e(y))
            })
            .expect("directions other than the start");
        let lcm = from.c / gcd(from.c, to.c) * to.c;
        let steps = ((rng.log_in(RADIUS_MM) / grid / lcm as f64).round() as i64).max(1) * lcm;
        let centre = [
            pos[0] - steps / from.c * from.a,
            pos[1] - steps / from.c * from.b,
        ];
        let end = [
            centre[0] + steps / to.c * to.a,
            centre[1] + steps / to.c * to.b,
        ];
        let mut at = [0i64; 3];
        at[a] = end[0];
        at[b] = end[1];
        p.line(&format!(
            "{} {} {}{} {}{}",
            code(ccw),
            steps_words(p, at),
            CENTRE_LETTERS[a],
            p.steps_word(centre[0] - pos[0]),
            CENTRE_LETTERS[b],
            p.steps_word(centre[1] - pos[1]),
        ));
        radii.push(format!("{:.2}", steps as f64 * grid));
        sweeps.push(format!(
            "{:.0}",
            sweep_rad(start, to.angle_rad(), ccw).to_degrees()
        ));
        pos = end;
        from = to;
    }
    let text = format!(
        "{} {count} tangent arcs, radii {} mm, sweeps {} deg",
        plane.code(),
        radii.join("/"),
        sweeps.join("/")
    );
    (text, plane)
}
