//! Moves through the stage: the entry move after G41/G42, offset moves with their corners,
//! moves without motion in the plane, and the exit move after G40.

use super::corner::{self, ArcTo, Before, Corner, Frame, Gouge, Side};
use super::plane::{self, V2, angle, dist, dot_from, step};
use super::{Check, Mode, Pending, Stage};
use crate::command::{Arc, Axes, Command, Feed, Geometry, Move, Plane, Programmed};
use alloc::boxed::Box;
use alloc::collections::VecDeque;
use core::f64::consts::FRAC_PI_2;

/// The move after G40 was an arc or a curve.
pub const EXIT_ARC: Gouge =
    "The move just after exiting cutter compensation mode must be straight, not an arc";
/// A spline or NURBS while compensation is on.
pub const SPLINE: Gouge = "Cannot use splines or NURBS (G5, G5.1, G5.2, G6.2, BSPLINE) with \
     cutter radius compensation on";
/// An inside corner after the move before it went out at a program stop.
pub const GONE: Gouge = "Concave corner with cutter radius comp: the move before it already \
     went out (at a program stop), so it cannot be trimmed";

/// The sweep an arc's end may gain when trimmed, rad (LinuxCNC's 0.001).
const SWEEP_SLACK_RAD: f64 = 0.001;

/// `|cos|` below which an entry arc has no centre (LinuxCNC's `TOLERANCE_EQUAL`).
const ENTRY_COS_MIN: f64 = 1e-4;

impl Stage {
    /// Takes the programmed move `mv` from `from` (programmed, machine coordinates) under
    /// `mode` in `plane`: passes it, or offsets it and lets the move before it go out.
    pub fn take(
        &mut self,
        mode: Option<Mode>,
        plane: Plane,
        from: Axes,
        mut mv: Move,
        out: &mut VecDeque<Command>,
    ) -> Result<(), Gouge> {
        let straight = matches!(mv.geometry, Geometry::Line);
        if self.exiting && !straight {
            return Err(EXIT_ARC);
        }
        if straight {
            self.exiting = false;
        }
        let radius = match mode {
            Some(m) if m.radius_mm > 0.0 => m.radius_mm,
            _ => {
                if let Some(tool) = self.tool.take() {
                    if matches!(mv.geometry, Geometry::Nurbs(_)) {
                        return Err(EXIT_ARC);
                    }
                    mv.programmed = Some(programmed(from, &mv));
                    mv.start = tool;
                }
                if mode.is_some() && matches!(mv.geometry, Geometry::Nurbs(_)) {
                    return Err(SPLINE);
                }
                self.pass(Command::Move(mv), out);
                return Ok(());
            }
        };
        let side = mode.map_or(Side::Left, |m| m.side);
        if matches!(mv.geometry, Geometry::Nurbs(_)) {
            return Err(SPLINE);
        }
        if self.entered {
            self.corner(side, radius, plane, from, mv, out)
        } else {
            self.entry(side, radius, plane, from, mv)
        }
    }

    /// The first move after G41/G42: a line ends perpendicular to its direction, an arc is
    /// replaced by one through the tool that meets the offset arc at its end (LinuxCNC's
    /// `convert_straight_comp1`, `convert_arc_comp1`).
    fn entry(
        &mut self,
        side: Side,
        radius: f64,
        plane: Plane,
        from: Axes,
        mv: Move,
    ) -> Result<(), Gouge> {
        let c = plane::of(plane, &from);
        let p = plane::of(plane, &mv.end);
        let start = self.tool.unwrap_or(from);
        let prog = programmed(from, &mv);
        let feed = feed_of(&mv, &from, plane);
        let (end, geometry, check) = match mv.geometry {
            Geometry::Line => {
                if dist(c, p) <= radius {
                    return Err(
                        "Length of cutter compensation entry move is not greater than the tool radius",
                    );
                }
                let normal = angle(c, p) + normal_turn(side);
                let end = step(p, radius, normal);
                let dir = [p[0] - c[0], p[1] - c[1]];
                let rapid = matches!(mv.feed, Feed::Rapid);
                (end, Geometry::Line, Check::Line { dir, rapid })
            }
            Geometry::Arc(a) => {
                if dist(c, p) <= radius {
                    return Err(
                        "Radius of cutter compensation entry arc is not greater than the tool radius",
                    );
                }
                let o = plane::of(plane, &a.center);
                let ccw = !a.clockwise;
                let out_dir = if corner::inside(side, ccw) {
                    angle(p, o)
                } else {
                    angle(o, p)
                };
                let end = step(p, radius, out_dir);
                // The centre: on the line from the end towards the programmed centre,
                // equally far from the tool and the end.
                let towards = angle(end, o);
                let cos = libm::cos(angle(end, c) - towards);
                if cos.abs() < ENTRY_COS_MIN {
                    return Err(corner::TOOL_RADIUS);
                }
                let center = step(end, dist(c, end) / 2.0 / cos, towards);
                let arc = Arc {
                    center: plane::with(plane, start, center),
                    start_radius_mm: dist(plane::of(plane, &start), center),
                    end_radius_mm: dist(end, center),
                    ..a
                };
                let sweep = plane::sweep(c, center, ccw, a.extra_turns, end);
                let check = Check::Arc {
                    center,
                    ccw,
                    extra_turns: a.extra_turns,
                    sweep,
                };
                (end, Geometry::Arc(arc), check)
            }
            Geometry::Nurbs(_) => return Err(SPLINE),
        };
        let offset = Move {
            start,
            end: plane::with(plane, mv.end, end),
            geometry,
            feed,
            programmed: Some(prog),
            ..mv
        };
        self.hold(offset, c, check);
        self.entered = true;
        Ok(())
    }

    /// A move after the entry: the corner before it, then the move offset.
    fn corner(
        &mut self,
        side: Side,
        radius: f64,
        plane: Plane,
        from: Axes,
        mv: Move,
        out: &mut VecDeque<Command>,
    ) -> Result<(), Gouge> {
        let tool = self.tool.unwrap_or(from);
        let prog = plane::of(plane, &from);
        let cur = plane::of(plane, &tool);
        let p = plane::of(plane, &mv.end);
        let feed = feed_of(&mv, &from, plane);
        let programmed_mv = programmed(from, &mv);
        if matches!(mv.geometry, Geometry::Line) && p == prog {
            // No motion in the plane: the tool moves along the normal where it is.
            let offset = Move {
                start: tool,
                end: plane::with(plane, mv.end, cur),
                feed,
                programmed: Some(programmed_mv),
                ..mv
            };
            self.tool = Some(offset.end);
            self.pass(Command::Move(offset), out);
            return Ok(());
        }
        let f = Frame {
            side,
            radius,
            prog,
            cur,
        };
        let before = match &self.pending {
            None => Before::Gone,
            Some(pd) => match pd.check {
                Check::Line { .. } => Before::Line,
                Check::Arc { center, ccw, .. } => Before::Arc {
                    center,
                    end: plane::of(plane, &pd.mv.end),
                    ccw,
                },
            },
        };
        let arc = match &mv.geometry {
            Geometry::Arc(a) => Some(*a),
            _ => None,
        };
        let (corner, end) = match &arc {
            None => corner::into_line(&f, p, &before)?,
            Some(a) => {
                let to = ArcTo {
                    center: plane::of(plane, &a.center),
                    end: p,
                    ccw: !a.clockwise,
                };
                corner::into_arc(&f, &to, &before)?
            }
        };
        let (last_end, start) = match corner {
            Corner::Round { mid } => (cur, mid),
            Corner::Trim { at } => {
                if before == Before::Gone {
                    return Err(GONE);
                }
                (at, at)
            }
            Corner::Straight => (cur, cur),
        };
        self.finish_pending(plane, last_end, out)?;
        let mut tool = plane::with(plane, self.tool.unwrap_or(tool), last_end);
        if let Corner::Round { mid } = corner {
            let round = round_corner(side, plane, &from, tool, mid, &mv, feed);
            tool = round.end;
            out.push_back(Command::Move(round));
        }
        let rapid = matches!(mv.feed, Feed::Rapid);
        let trimmed = matches!(corner, Corner::Trim { .. });
        let (geometry, check) = match arc {
            None => {
                let dir = [p[0] - prog[0], p[1] - prog[1]];
                if trimmed && dot_from(start, add(start, dir), end) < 0.0 {
                    return Err(line_gouge(rapid));
                }
                (Geometry::Line, Check::Line { dir, rapid })
            }
            Some(a) => {
                let center = plane::of(plane, &a.center);
                let ccw = !a.clockwise;
                let sweep = plane::sweep(start, center, ccw, a.extra_turns, end);
                let programmed_sweep = plane::sweep(prog, center, ccw, a.extra_turns, p);
                if trimmed && sweep > programmed_sweep + SWEEP_SLACK_RAD {
                    return Err(corner::ARC_CONCAVE);
                }
                let offset = Arc {
                    center: plane::with(plane, tool, center),
                    start_radius_mm: dist(start, center),
                    end_radius_mm: dist(end, center),
                    ..a
                };
                let check = Check::Arc {
                    center,
                    ccw,
                    extra_turns: a.extra_turns,
                    sweep,
                };
                (Geometry::Arc(offset), check)
            }
        };
        let offset = Move {
            start: tool,
            end: plane::with(plane, mv.end, end),
            geometry,
            feed,
            programmed: Some(programmed_mv),
            ..mv
        };
        self.hold(offset, start, check);
        Ok(())
    }

    /// Holds the offset move `mv` (starting at `start` in the plane) back until the next
    /// corner decides its end; the tool stands at its end meanwhile.
    fn hold(&mut self, mv: Move, start: V2, check: Check) {
        self.tool = Some(mv.end);
        self.pending = Some(Pending { mv, start, check });
    }

    /// Ends the pending move at `x` (and what waits behind it there) and lets them go out;
    /// a line that would turn back or an arc that would sweep more is a gouge.
    fn finish_pending(
        &mut self,
        plane: Plane,
        x: V2,
        out: &mut VecDeque<Command>,
    ) -> Result<(), Gouge> {
        let Some(mut p) = self.pending.take() else {
            return Ok(());
        };
        match p.check {
            Check::Line { dir, rapid } => {
                if dot_from(p.start, add(p.start, dir), x) < 0.0 {
                    return Err(line_gouge(rapid));
                }
            }
            Check::Arc {
                center,
                ccw,
                extra_turns,
                sweep,
            } => {
                if plane::sweep(p.start, center, ccw, extra_turns, x) > sweep + SWEEP_SLACK_RAD {
                    return Err(corner::ARC_CONCAVE);
                }
                if let Geometry::Arc(a) = &mut p.mv.geometry {
                    a.end_radius_mm = dist(x, center);
                }
            }
        }
        p.mv.end = plane::with(plane, p.mv.end, x);
        out.push_back(Command::Move(p.mv));
        for mut c in self.held.drain(..) {
            if let Command::Move(m) = &mut c {
                m.start = plane::with(plane, m.start, x);
                m.end = plane::with(plane, m.end, x);
            }
            out.push_back(c);
        }
        if let Some(t) = &mut self.tool {
            *t = plane::with(plane, *t, x);
        }
        Ok(())
    }
}

/// The arc round the programmed corner (`from`) from the tool to `mid`, at the tool's
/// height; a straight line for rapids (there is no rapid arc). It carries the next move's
/// line, feed and modes, without its G9.
fn round_corner(
    side: Side,
    plane: Plane,
    from: &Axes,
    tool: Axes,
    mid: V2,
    next: &Move,
    feed: Feed,
) -> Move {
    let corner = plane::of(plane, from);
    let end = plane::with(plane, tool, mid);
    let geometry = if matches!(next.feed, Feed::Rapid) {
        Geometry::Line
    } else {
        Geometry::Arc(Arc {
            plane,
            center: plane::with(plane, tool, corner),
            clockwise: side == Side::Left,
            extra_turns: 0,
            start_radius_mm: dist(plane::of(plane, &tool), corner),
            end_radius_mm: dist(mid, corner),
            xy_rotation_deg: 0.0,
        })
    };
    let mut modes = next.modes;
    modes.exact_stop_here = false;
    Move {
        line: next.line,
        start: tool,
        end,
        geometry,
        feed,
        modes,
        programmed: Some(Box::new(Programmed {
            start: *from,
            end: *from,
            geometry: Geometry::Line,
        })),
    }
}

/// The programmed move behind an offset one.
fn programmed(from: Axes, mv: &Move) -> Box<Programmed> {
    Box::new(Programmed {
        start: from,
        end: mv.end,
        geometry: mv.geometry.clone(),
    })
}

/// The feed of the offset moves of `mv`: under G93 the speed of the programmed move (its
/// programmed length over its time, as LinuxCNC), since the offset changes the length.
fn feed_of(mv: &Move, from: &Axes, plane: Plane) -> Feed {
    let Feed::Duration(t) = mv.feed else {
        return mv.feed;
    };
    let len = match &mv.geometry {
        Geometry::Arc(a) => {
            let (_, _, n) = plane.axes();
            let c = plane::of(plane, &a.center);
            let sweep = plane::sweep(
                plane::of(plane, from),
                c,
                !a.clockwise,
                a.extra_turns,
                plane::of(plane, &mv.end),
            );
            libm::hypot(sweep * a.start_radius_mm, mv.end[n] - from[n])
        }
        _ => libm::sqrt(
            (0..3)
                .map(|i| (mv.end[i] - from[i]) * (mv.end[i] - from[i]))
                .sum(),
        ),
    };
    if t > 0.0 && len > 0.0 {
        Feed::Velocity(len / t)
    } else {
        mv.feed
    }
}

/// The turn from the direction of travel to the tool's side, rad.
fn normal_turn(side: Side) -> f64 {
    match side {
        Side::Left => FRAC_PI_2,
        Side::Right => -FRAC_PI_2,
    }
}

/// LinuxCNC's message for a line trimmed past its start.
fn line_gouge(rapid: bool) -> Gouge {
    if rapid {
        "Straight traverse in concave corner cannot be reached by the tool without gouging"
    } else {
        "Straight feed in concave corner cannot be reached by the tool without gouging"
    }
}

fn add(p: V2, d: V2) -> V2 {
    [p[0] + d[0], p[1] + d[1]]
}
