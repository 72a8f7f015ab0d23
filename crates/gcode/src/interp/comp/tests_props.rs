//! Properties of the offset path: for random convex polygons, some sides bulging arcs, with
//! G41 or G42 and a tool smaller than every feature, every offset move (corner arcs
//! included) stays at exactly the tool radius from the programmed contour, on the side
//! G41/G42 names, and the moves chain exactly from the start back to it.

use super::plane::{self, V2};
use crate::command::{Command, Geometry, Move, Plane};
use crate::dialect::Dialect;
use crate::program::{Output, Program};
use core::f64::consts::TAU;
use proptest::prelude::*;
use std::format;
use std::string::String;
use std::vec::Vec;

/// A programmed side: a line, or an arc with its centre and direction.
struct Side {
    start: V2,
    end: V2,
    arc: Option<(V2, bool)>,
}

impl Side {
    /// Distance from `p` to the side, and the nearest point of it.
    fn nearest(&self, p: V2) -> (f64, V2) {
        match self.arc {
            None if self.start == self.end => (plane::dist(p, self.start), self.start),
            None => {
                let d = [self.end[0] - self.start[0], self.end[1] - self.start[1]];
                let t = (((p[0] - self.start[0]) * d[0] + (p[1] - self.start[1]) * d[1])
                    / (d[0] * d[0] + d[1] * d[1]))
                    .clamp(0.0, 1.0);
                let q = [self.start[0] + t * d[0], self.start[1] + t * d[1]];
                (plane::dist(p, q), q)
            }
            Some((c, ccw)) => {
                let r = plane::dist(c, self.start);
                let full = plane::sweep(self.start, c, ccw, 0, self.end);
                let to_p = plane::sweep(self.start, c, ccw, 0, p);
                if to_p <= full {
                    let q = plane::step(c, r, plane::angle(c, p));
                    return (plane::dist(p, q), q);
                }
                let (ds, de) = (plane::dist(p, self.start), plane::dist(p, self.end));
                if ds < de {
                    (ds, self.start)
                } else {
                    (de, self.end)
                }
            }
        }
    }
}

/// A polygon: vertices on a circle, which sides are arcs and how much they bulge.
#[derive(Debug, Clone)]
struct Case {
    gaps: Vec<f64>,
    phase: f64,
    size: f64,
    bulge: Vec<f64>,
    ccw: bool,
    left: bool,
    radius: f64,
}

fn cases() -> impl Strategy<Value = Case> {
    (3usize..=7)
        .prop_flat_map(|n| {
            (
                proptest::collection::vec(1.0f64..3.0, n),
                0.0..TAU,
                20.0f64..80.0,
                proptest::collection::vec(prop_oneof![Just(0.0), 0.0f64..1.0], n),
                any::<bool>(),
                any::<bool>(),
                0.05f64..1.0,
            )
        })
        .prop_map(|(w, phase, size, bulge, ccw, left, radius)| {
            let total: f64 = w.iter().sum();
            Case {
                gaps: w.iter().map(|x| x / total * TAU).collect(),
                phase,
                size,
                bulge,
                ccw,
                left,
                radius,
            }
        })
}

/// `x` in G-code, a decimal that reads back as `x` exactly: the shortest one, or below 1e-4
/// (where `{:?}` writes an exponent, which G-code does not allow) 40 places.
fn num(x: f64) -> String {
    let short = format!("{x:?}");
    if !short.contains('e') {
        return short;
    }
    let fixed = format!("{x:.40}");
    String::from(fixed.trim_end_matches('0'))
}

/// The program of `case` and the start point; `None` when the polygon is too thin.
fn program(case: &Case) -> Option<(String, V2, f64)> {
    let n = case.gaps.len();
    if case
        .gaps
        .iter()
        .any(|&g| !(0.3..=core::f64::consts::PI - 0.3).contains(&g))
    {
        return None;
    }
    let mut angles = Vec::new();
    let mut a = case.phase;
    for g in &case.gaps {
        angles.push(a);
        a += if case.ccw { *g } else { -*g };
    }
    let v: Vec<V2> = angles
        .iter()
        .map(|a| [case.size * libm::cos(*a), case.size * libm::sin(*a)])
        .collect();
    // The turn at each vertex of a polygon on a circle: half the gaps beside it.
    let turn = |i: usize| (case.gaps[(i + n - 1) % n] + case.gaps[i]) / 2.0;
    let mut min_feature = f64::INFINITY;
    let mut sides = String::new();
    for i in 0..n {
        let (s, e) = (v[i], v[(i + 1) % n]);
        let chord = plane::dist(s, e);
        min_feature = min_feature.min(chord);
        let room = turn(i).min(turn((i + 1) % n)) - 0.2;
        let sweep = case.bulge[i] * room;
        if i == 0 || sweep < 0.1 {
            sides += &format!("G1 X{} Y{}\n", num(e[0]), num(e[1]));
            continue;
        }
        // An arc bulging outwards: its centre on the inner side of the chord.
        let r = chord / 2.0 / libm::sin(sweep / 2.0);
        let h = libm::sqrt(r * r - chord * chord / 4.0);
        let m = [(s[0] + e[0]) / 2.0, (s[1] + e[1]) / 2.0];
        let inward = if case.ccw { 1.0 } else { -1.0 };
        let u = [
            -(e[1] - s[1]) / chord * inward,
            (e[0] - s[0]) / chord * inward,
        ];
        let c = [m[0] + h * u[0], m[1] + h * u[1]];
        min_feature = min_feature.min(r);
        let code = if case.ccw { "G3" } else { "G2" };
        sides += &format!(
            "{code} X{} Y{} I{} J{}\n",
            num(e[0]),
            num(e[1]),
            num(c[0] - s[0]),
            num(c[1] - s[1])
        );
    }
    // Inside, a side loses r·cot(a/2) at a corner of interior angle a: keep r well below.
    let sharpest = (0..n).map(turn).fold(0.0, f64::max);
    let radius =
        case.radius * min_feature * libm::tan((core::f64::consts::PI - sharpest) / 2.0) / 4.0;
    // The entry comes along the first side (a line), so that no corner follows it.
    let first = plane::dist(v[0], v[1]);
    let start = [
        v[0][0] - case.size * (v[1][0] - v[0][0]) / first,
        v[0][1] - case.size * (v[1][1] - v[0][1]) / first,
    ];
    let half = [(v[0][0] + v[1][0]) / 2.0, (v[0][1] + v[1][1]) / 2.0];
    let side = if case.left { "G41.1" } else { "G42.1" };
    let src = format!(
        "G21 G90 G17\nG0 X{sx} Y{sy}\n{side} D{d}\nG1 X{} Y{} F600\n{sides}G1 X{} Y{}\nG40 G1 X{sx} Y{sy}\nM2\n",
        num(v[0][0]),
        num(v[0][1]),
        num(half[0]),
        num(half[1]),
        sx = num(start[0]),
        sy = num(start[1]),
        d = num(2.0 * radius),
    );
    Some((src, start, radius))
}

/// Points along a move with the direction of travel there.
fn samples(m: &Move) -> Vec<(V2, V2)> {
    let (s, e) = (plane::of(Plane::Xy, &m.start), plane::of(Plane::Xy, &m.end));
    (0..=16)
        .map(|k| {
            let t = f64::from(k) / 16.0;
            match &m.geometry {
                Geometry::Arc(a) => {
                    let c = plane::of(Plane::Xy, &a.center);
                    let sweep = plane::sweep(s, c, !a.clockwise, a.extra_turns, e);
                    let dir = if a.clockwise { -1.0 } else { 1.0 };
                    let phi = plane::angle(c, s) + dir * sweep * t;
                    let rho = a.start_radius_mm + (a.end_radius_mm - a.start_radius_mm) * t;
                    let p = plane::step(c, rho, phi);
                    (p, [-dir * libm::sin(phi), dir * libm::cos(phi)])
                }
                _ => {
                    let d = plane::dist(s, e);
                    let p = [s[0] + t * (e[0] - s[0]), s[1] + t * (e[1] - s[1])];
                    (p, [(e[0] - s[0]) / d, (e[1] - s[1]) / d])
                }
            }
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn the_offset_path_is_the_tool_radius_from_the_contour(case in cases()) {
        let built = program(&case);
        prop_assume!(built.is_some());
        let (src, start, radius) = built.unwrap();
        let mut moves = Vec::new();
        for o in Program::new(src.as_bytes(), Dialect::LinuxCnc, Default::default()) {
            match o {
                Output::Command(Command::Move(m)) => moves.push(m),
                Output::Command(_) => {}
                Output::Diagnostic(d) => prop_assert!(false, "{src}{d}"),
            }
        }
        // Rapid, entry, ..., exit: the moves chain exactly from the start back to it.
        prop_assert_eq!(plane::of(Plane::Xy, &moves[1].start), start);
        prop_assert_eq!(plane::of(Plane::Xy, &moves.last().unwrap().end), start);
        for w in moves.windows(2) {
            prop_assert_eq!(w[0].end, w[1].start);
        }
        let offset = &moves[2..moves.len() - 1];
        let side_of = |p: &crate::command::Programmed| Side {
            start: plane::of(Plane::Xy, &p.start),
            end: plane::of(Plane::Xy, &p.end),
            arc: match &p.geometry {
                Geometry::Arc(a) => Some((plane::of(Plane::Xy, &a.center), !a.clockwise)),
                _ => None,
            },
        };
        let contour: Vec<Side> = offset
            .iter()
            .filter_map(|m| m.programmed.as_deref())
            .filter(|p| p.start != p.end)
            .map(side_of)
            .collect();
        let sign = if case.left { 1.0 } else { -1.0 };
        let mut corner_arcs = 0;
        for (k, m) in offset.iter().enumerate() {
            let p = m.programmed.as_deref().unwrap();
            corner_arcs += usize::from(p.start == p.end);
            let own = side_of(p);
            for (q, t) in samples(m) {
                // From the programmed move (or corner) it offsets: the radius, on its side.
                let (d, foot) = own.nearest(q);
                prop_assert!((d - radius).abs() < 1e-9, "line {}: {d} from its side, not {radius}\n{src}", m.line);
                let cross = t[0] * (q[1] - foot[1]) - t[1] * (q[0] - foot[0]);
                prop_assert!((cross * sign - radius).abs() < 1e-6, "line {}: on the wrong side ({cross})\n{src}", m.line);
                // From the whole contour: the radius too, but on the first side, which starts
                // perpendicular to it before the last side (that comes round again) exists.
                let d = contour
                    .iter()
                    .map(|s| s.nearest(q).0)
                    .fold(f64::INFINITY, f64::min);
                prop_assert!(k == 0 || (d - radius).abs() < 1e-9, "line {}: {d} from the contour, not {radius}\n{src}", m.line);
            }
        }
        // Outside, every corner of the contour is rounded; inside, none is.
        let n = case.gaps.len();
        if case.ccw != case.left {
            prop_assert_eq!(corner_arcs, n);
        } else {
            prop_assert_eq!(corner_arcs, 0);
        }
    }
}
