//! The corner between two offset moves, by LinuxCNC's rules (`convert_straight_comp2`,
//! `convert_arc_comp2`): where the offset move before the corner ends, and whether an arc
//! round the programmed corner joins it to the next.
//!
//! Angles are measured as LinuxCNC measures them, so that corners are classified alike:
//! a corner is convex (rounded) or concave (trimmed) when it turns by more than
//! [`SMALL_RAD`]; below, the next move starts where the last one ended.

use super::plane::{V2, angle, around_half_turn, dist, step};
use core::f64::consts::{FRAC_PI_2, PI};

/// LinuxCNC's `TOLERANCE_CONCAVE_CORNER`: corners turning less than this neither get an arc
/// nor are trimmed, rad.
pub const SMALL_RAD: f64 = 0.05;

/// Which side of the path the tool goes, looking along the direction of travel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// G41.
    Left,
    /// G42.
    Right,
}

/// The offset move before the corner, as far as the corner rules need it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Before {
    /// None waits: it was already given out (at a program stop), so it cannot be trimmed.
    Gone,
    /// A straight move.
    Line,
    /// An offset arc: its centre and its end, and its direction.
    Arc {
        /// Centre, mm.
        center: V2,
        /// End as it stands, mm.
        end: V2,
        /// Counter-clockwise (G3).
        ccw: bool,
    },
}

/// How the offset path goes round a corner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Corner {
    /// Outside: the last move ends where it stands, an arc round the programmed corner
    /// (a straight line for rapids) goes on to `mid`, where the next move starts.
    Round {
        /// Start of the next offset move, mm.
        mid: V2,
    },
    /// Inside: the last move ends at `at`, where the offset paths cross, and the next
    /// starts there.
    Trim {
        /// The crossing, mm.
        at: V2,
    },
    /// Nearly tangent: the next move starts where the last one ended.
    Straight,
}

/// Where the corner is: the tool's side and radius, the programmed corner and the tool.
#[derive(Debug, Clone, Copy)]
pub struct Frame {
    /// Side of the tool.
    pub side: Side,
    /// Tool radius, mm (> 0).
    pub radius: f64,
    /// The programmed corner (end of the last programmed move), mm.
    pub prog: V2,
    /// The tool (end of the last offset move), mm.
    pub cur: V2,
}

/// A corner the offset tool cannot go round, with LinuxCNC's message.
pub type Gouge = &'static str;

/// Arc to line message.
pub const ARC_TO_LINE: Gouge =
    "Arc to straight motion makes a corner the compensated tool can't fit in without gouging";
/// Concave arc message.
pub const ARC_CONCAVE: Gouge =
    "Arc move in concave corner cannot be reached by the tool without gouging";
/// Tool larger than an inside arc.
pub const TOOL_RADIUS: Gouge = "Tool radius not less than arc radius with comp";

/// The tool is inside an arc of direction `ccw` (LinuxCNC's `TOOL_INSIDE_ARC`).
pub fn inside(side: Side, ccw: bool) -> bool {
    (side == Side::Left) == ccw
}

/// A corner into a straight move to the programmed point `p`; also the offset end of it.
pub fn into_line(f: &Frame, p: V2, before: &Before) -> Result<(Corner, V2), Gouge> {
    let mut theta = angle(f.prog, f.cur);
    let mut alpha = angle(f.prog, p);
    let (beta, gamma) = match f.side {
        Side::Left => {
            if theta < alpha {
                theta += 2.0 * PI;
            }
            (theta - alpha - FRAC_PI_2, FRAC_PI_2)
        }
        Side::Right => {
            if alpha < theta {
                alpha += 2.0 * PI;
            }
            (alpha - theta - FRAC_PI_2, -FRAC_PI_2)
        }
    };
    let end = step(p, f.radius, alpha + gamma);
    let mid = step(f.prog, f.radius, alpha + gamma);
    // Over the top of an arc into a line going back along it ("h"): stay outside.
    let h_shape =
        beta > PI - SMALL_RAD && matches!(before, Before::Arc { ccw, .. } if !inside(f.side, *ccw));
    let concave = !(-SMALL_RAD..=PI + SMALL_RAD).contains(&beta) || h_shape;
    if !concave {
        let corner = if beta > SMALL_RAD {
            Corner::Round { mid }
        } else {
            Corner::Straight
        };
        return Ok((corner, end));
    }
    let at = match *before {
        Before::Arc {
            center,
            end: e,
            ccw,
        } => arc_to_line(f, p, center, e, ccw)?,
        Before::Line | Before::Gone => {
            // Half the inside corner is in (PI/2, 5PI/4]: never zero.
            let half = (beta + PI) / 2.0;
            let retreat = f.radius / libm::tan(half);
            step(f.cur, retreat, theta + gamma)
        }
    };
    Ok((Corner::Trim { at }, end))
}

/// Where the offset arc before a concave corner meets the offset of the line to `p`.
fn arc_to_line(f: &Frame, p: V2, center: V2, end: V2, ccw: bool) -> Result<V2, Gouge> {
    let old = dist(center, end);
    let base = angle(f.prog, p);
    let theta = if ccw {
        base + FRAC_PI_2
    } else {
        base - FRAC_PI_2
    };
    let phi = angle(f.prog, center);
    let tool_inside = inside(f.side, ccw);
    let uncomp = if tool_inside {
        old + f.radius
    } else {
        old - f.radius
    };
    // Distance of the old centre from the new line.
    let d = uncomp * libm::cos(theta - phi);
    let l = if tool_inside {
        (d - f.radius) / old
    } else {
        (d + f.radius) / old
    };
    if !(-1.0..=1.0).contains(&l) {
        return Err(ARC_TO_LINE);
    }
    let turn = if tool_inside == ccw {
        -libm::acos(l)
    } else {
        libm::acos(l)
    };
    Ok(step(center, old, turn + theta + PI))
}

/// A programmed arc into the corner: centre, end, direction.
#[derive(Debug, Clone, Copy)]
pub struct ArcTo {
    /// Programmed centre, mm.
    pub center: V2,
    /// Programmed end, mm.
    pub end: V2,
    /// Counter-clockwise (G3).
    pub ccw: bool,
}

/// A corner into an arc; also the offset end of it.
pub fn into_arc(f: &Frame, a: &ArcTo, before: &Before) -> Result<(Corner, V2), Gouge> {
    let arc_radius = dist(a.center, a.end);
    let left = f.side == Side::Left;
    let theta = angle(f.prog, f.cur) + if left { -FRAC_PI_2 } else { FRAC_PI_2 };
    let mut delta = angle(f.prog, a.center);
    let alpha = if a.ccw {
        delta - FRAC_PI_2
    } else {
        delta + FRAC_PI_2
    };
    let beta = around_half_turn(if left { theta - alpha } else { alpha - theta });
    let tool_inside = inside(f.side, a.ccw);
    let gamma = if tool_inside {
        if arc_radius <= f.radius {
            return Err(TOOL_RADIUS);
        }
        angle(a.end, a.center)
    } else {
        delta += PI;
        angle(a.center, a.end)
    };
    let end = step(a.end, f.radius, gamma);
    // Tangent over the top of two humps ("m"), or a line onto the top of an arc: outside.
    let concave = !(-SMALL_RAD..=PI + SMALL_RAD).contains(&beta)
        || ((beta - PI).abs() < SMALL_RAD && !tool_inside);
    if concave {
        let at = match *before {
            Before::Arc {
                center,
                end: e,
                ccw,
            } => arc_to_arc(f, a, arc_radius, center, e, ccw)?,
            Before::Line | Before::Gone => line_to_arc(f, a, arc_radius, theta, beta)?,
        };
        return Ok((Corner::Trim { at }, end));
    }
    if beta > SMALL_RAD {
        let mid = step(f.prog, f.radius, delta);
        return Ok((Corner::Round { mid }, end));
    }
    Ok((Corner::Straight, end))
}

/// Where the offset line before a concave corner meets the offset arc.
fn line_to_arc(f: &Frame, a: &ArcTo, arc_radius: f64, theta: f64, beta: f64) -> Result<V2, Gouge> {
    let cy = arc_radius * libm::sin(beta - FRAC_PI_2);
    let (from_center, angle_from_center) = if inside(f.side, a.ccw) {
        let d = arc_radius - f.radius;
        let l = (cy + f.radius) / d;
        if !(-1.0..=1.0).contains(&l) {
            return Err(ARC_CONCAVE);
        }
        let s = libm::asin(l);
        (d, if a.ccw { theta + s } else { theta - s })
    } else {
        let d = arc_radius + f.radius;
        let l = (cy - f.radius) / d;
        if !(-1.0..=1.0).contains(&l) {
            return Err(ARC_CONCAVE);
        }
        let s = libm::asin(l);
        (
            d,
            if a.ccw {
                theta + PI - s
            } else {
                theta + PI + s
            },
        )
    };
    Ok(step(a.center, from_center, angle_from_center))
}

/// Where the offset arc before a concave corner meets the next offset arc.
fn arc_to_arc(
    f: &Frame,
    a: &ArcTo,
    arc_radius: f64,
    center: V2,
    end: V2,
    ccw: bool,
) -> Result<V2, Gouge> {
    let old = dist(center, end);
    let new = if inside(f.side, a.ccw) {
        arc_radius - f.radius
    } else {
        arc_radius + f.radius
    };
    let cc = dist(center, a.center);
    if old == 0.0 || cc == 0.0 {
        return Err("Arc to arc motion is invalid because the arcs have the same center");
    }
    let c = (old * old + cc * cc - new * new) / (2.0 * old * cc);
    if !(-1.0..=1.0).contains(&c) {
        return Err(
            "Arc to arc motion makes a corner the compensated tool can't fit in without gouging",
        );
    }
    let pullback = libm::acos(c);
    let cc_dir = angle(center, a.center);
    let dir = if inside(f.side, ccw) == a.ccw {
        cc_dir + pullback
    } else {
        cc_dir - pullback
    };
    Ok(step(center, old, dir))
}
