//! Moves pushed directly, as a controller's trajectory planner receives them (LinuxCNC's
//! `tpAddLine`, `tpAddCircle`, `tpSetTermCond`): each starts where the input so far ends
//! and runs with the kernel's current modes.

use crate::Kernel;
use crate::error::KernelError;
use crate::input::{axes_text, within};
use contour_gcode::command::{
    Arc, Axes, BlendKind, Command, Dynamics, Event, Feed, Geometry, Modes, Move, Nurbs,
    PathControl, Plane,
};
use contour_gcode::diag::Span;
use contour_gcode::interp::uniform_knots;

/// Smallest arc radius, mm (LinuxCNC's `RADIUS_TOLERANCE`).
const MIN_RADIUS_MM: f64 = 0.00127;
/// How far the first NURBS control point may lie from the start, mm.
const NURBS_START_TOLERANCE_MM: f64 = 1e-9;

/// The modes of direct moves at first: blending within the machine's path tolerance
/// (LinuxCNC's G64 P), SOFT, DYNNORM, no smoothing.
pub(crate) fn default_modes(path_tolerance_mm: f64) -> Modes {
    Modes {
        path: PathControl::Blend {
            kind: BlendKind::G64,
            tolerance_mm: path_tolerance_mm,
        },
        exact_stop_here: false,
        soft: true,
        dynamics: Dynamics::Norm,
        feed_forward: false,
        smoothing_mm: 0.0,
    }
}

/// An arc or helix from the end of the input so far to `end`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcMove {
    /// End, machine coordinates.
    pub end: Axes,
    /// Plane of the arc; the helix runs along its normal.
    pub plane: Plane,
    /// Centre X, Y, Z, mm; only the plane's two coordinates are used.
    pub center: [f64; 3],
    /// Clockwise seen from the positive normal (G2).
    pub clockwise: bool,
    /// Full turns beyond the arc to the end.
    pub extra_turns: u32,
}

/// A rational B-spline from the end of the input so far. The curve ends at its last control
/// point.
#[derive(Debug, Clone, PartialEq)]
pub struct NurbsMove {
    /// Degree, 1..=7.
    pub degree: usize,
    /// Control points, machine coordinates; the first is the start (within 1e-9 mm).
    pub points: Vec<Axes>,
    /// Weights, one per point, positive; empty for all 1.
    pub weights: Vec<f64>,
    /// Knots, `points + degree + 1`, clamped; empty for a uniform clamped vector.
    pub knots: Vec<f64>,
}

fn check_feed(feed: Feed, line: u32) -> Result<(), KernelError> {
    match feed {
        Feed::Rapid => Ok(()),
        Feed::Velocity(v) | Feed::Duration(v) if v.is_finite() && v > 0.0 => Ok(()),
        _ => Err(KernelError::Argument(format!(
            "line {line}: the feed must be finite and positive"
        ))),
    }
}

fn check_point(p: &Axes, what: &str, line: u32) -> Result<(), KernelError> {
    if p.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(KernelError::Argument(format!(
            "line {line}: the {what} must be finite"
        )))
    }
}

/// LinuxCNC's rule for an arc's radii, as the interpreter applies it to G2/G3 with a
/// centre: both at least [`MIN_RADIUS_MM`], and their difference at most 100 times the
/// machine's arc radius tolerance, or within it when above 0.1 % of the radius.
fn check_radii(r1: f64, r2: f64, tolerance_mm: f64, line: u32) -> Result<(), KernelError> {
    if !(r1 >= MIN_RADIUS_MM && r2 >= MIN_RADIUS_MM) {
        return Err(KernelError::Argument(format!(
            "line {line}: zero-radius arc (radii {r1} and {r2} mm)"
        )));
    }
    let abs_err = (r1 - r2).abs();
    if abs_err > 100.0 * tolerance_mm || (abs_err / r1.max(r2) > 0.001 && abs_err > tolerance_mm) {
        return Err(KernelError::Argument(format!(
            "line {line}: the radius to the end of the arc ({r2} mm) differs from the radius to its start ({r1} mm)"
        )));
    }
    Ok(())
}

impl Kernel {
    /// How the junctions of the next direct moves are treated (`tpSetTermCond`): an exact
    /// stop after every move, the exact path (stops at corners), or blending within a
    /// tolerance, mm.
    pub fn set_path_control(&mut self, path: PathControl) -> Result<(), KernelError> {
        if let PathControl::Blend { tolerance_mm, .. } = path
            && !(tolerance_mm.is_finite() && tolerance_mm >= 0.0)
        {
            return Err(KernelError::Argument(
                "the blend tolerance must be finite and not negative".into(),
            ));
        }
        self.modes.path = path;
        Ok(())
    }

    fn push_move(
        &mut self,
        end: Axes,
        geometry: Geometry,
        feed: Feed,
        line: u32,
    ) -> Result<(), KernelError> {
        check_feed(feed, line)?;
        check_point(&end, "end point", line)?;
        let m = Move {
            line,
            start: self.input.position(),
            end,
            geometry,
            feed,
            modes: self.modes,
            programmed: None,
        };
        self.input.push_command(&Command::Move(m))
    }

    /// A straight move to `end` (`tpAddLine`); `Feed::Rapid` for a rapid.
    pub fn add_line(&mut self, end: Axes, feed: Feed, line: u32) -> Result<(), KernelError> {
        self.push_move(end, Geometry::Line, feed, line)
    }

    /// An arc or helix (`tpAddCircle`).
    pub fn add_arc(&mut self, arc: &ArcMove, feed: Feed, line: u32) -> Result<(), KernelError> {
        check_point(&arc.end, "end point", line)?;
        if !arc.center.iter().all(|c| c.is_finite()) {
            return Err(KernelError::Argument(format!(
                "line {line}: the centre must be finite"
            )));
        }
        let start = self.input.position();
        let (i, j, n) = arc.plane.axes();
        let mut center = start;
        center[i] = arc.center[i];
        center[j] = arc.center[j];
        center[n] = start[n];
        let radius = |p: &Axes| libm::hypot(p[i] - center[i], p[j] - center[j]);
        let (r1, r2) = (radius(&start), radius(&arc.end));
        check_radii(r1, r2, self.input.arc_radius_tolerance_mm(), line)?;
        let geometry = Geometry::Arc(Arc {
            plane: arc.plane,
            center,
            clockwise: arc.clockwise,
            extra_turns: arc.extra_turns,
            start_radius_mm: r1,
            end_radius_mm: r2,
            xy_rotation_deg: 0.0,
        });
        self.push_move(arc.end, geometry, feed, line)
    }

    /// A NURBS curve to its last control point.
    pub fn add_nurbs(
        &mut self,
        nurbs: NurbsMove,
        feed: Feed,
        line: u32,
    ) -> Result<(), KernelError> {
        let NurbsMove {
            degree,
            mut points,
            mut weights,
            mut knots,
        } = nurbs;
        let Some(&end) = points.last() else {
            return Err(KernelError::Argument(format!(
                "line {line}: a NURBS needs control points"
            )));
        };
        for p in &points {
            check_point(p, "control points", line)?;
        }
        let start = self.input.position();
        if !within(&points[0], &start, NURBS_START_TOLERANCE_MM) {
            return Err(KernelError::Argument(format!(
                "line {line}: the first control point must be the start, {}",
                axes_text(&start)
            )));
        }
        points[0] = start;
        if weights.is_empty() {
            weights = vec![1.0; points.len()];
        }
        if knots.is_empty() {
            knots = uniform_knots(points.len(), degree + 1);
        }
        let geometry = Geometry::Nurbs(Nurbs {
            degree,
            knots,
            points,
            weights,
        });
        self.push_move(end, geometry, feed, line)
    }

    /// An exact stop, then a dwell of `seconds` (G4).
    pub fn add_dwell(&mut self, seconds: f64, line: u32) -> Result<(), KernelError> {
        if !(seconds.is_finite() && seconds >= 0.0) {
            return Err(KernelError::Argument(format!(
                "line {line}: the dwell must be finite and not negative"
            )));
        }
        self.push_event(Event::Dwell(seconds), line)
    }

    /// An exact stop at the end of the moves so far (M0 without waiting).
    pub fn add_stop(&mut self, line: u32) -> Result<(), KernelError> {
        self.push_event(Event::Stop, line)
    }

    fn push_event(&mut self, event: Event, line: u32) -> Result<(), KernelError> {
        let span = Span {
            line,
            ..Span::default()
        };
        self.input
            .push_command(&Command::Event { line, span, event })
    }
}
