//! Program coordinates ↔ machine coordinates under LinuxCNC's coordinate-system rotation
//! (`G10 L2 R`): program X Y, shifted by G92, turn about the work origin by the active
//! system's angle, then the work offset and tool length are added:
//! `machine_xy = R(θ)·(program_xy + g92_xy) + work_xy`, every other axis per axis as before.
//!
//! Without rotation these are exactly the per-axis sums used everywhere else (bit for bit), so
//! programs that do not rotate plan exactly as before.

use super::Ctx;
use super::state::{Motion, State};
use crate::command::{Axes, Plane};
use crate::config::InterpConfig;
use crate::diag::{Code, Diagnostic};
use crate::interp::words::{At, Words};
use alloc::format;
use alloc::string::String;

/// Turns `p` by `deg` degrees counter-clockwise about the origin (exactly `p` at 0°).
pub fn rotate(p: [f64; 2], deg: f64) -> [f64; 2] {
    if deg == 0.0 {
        return p;
    }
    let (s, c) = libm::sincos(deg.to_radians());
    [p[0] * c - p[1] * s, p[0] * s + p[1] * c]
}

impl State {
    /// Rotation of the active work system about Z, degrees (0 without one: Siemens G500).
    pub fn rotation_deg(&self) -> f64 {
        self.rotations.get(self.coord).copied().unwrap_or(0.0)
    }

    /// Machine point → program coordinates in mm (program units times the unit scale).
    pub fn to_program_mm(&self, config: &InterpConfig, m: &Axes) -> Axes {
        let mut p: Axes = core::array::from_fn(|i| m[i] - self.offset(i, config));
        let deg = self.rotation_deg();
        if deg != 0.0 {
            let shifted = [
                m[0] - self.fixed_offset(0, config),
                m[1] - self.fixed_offset(1, config),
            ];
            let r = rotate(shifted, -deg);
            p[0] = r[0] - self.g92[0];
            p[1] = r[1] - self.g92[1];
        }
        p
    }

    /// Program coordinates in mm → machine point (the inverse of [`State::to_program_mm`]).
    pub fn to_machine(&self, config: &InterpConfig, p: &Axes) -> Axes {
        let mut m: Axes = core::array::from_fn(|i| p[i] + self.offset(i, config));
        let deg = self.rotation_deg();
        if deg != 0.0 {
            let r = rotate([p[0] + self.g92[0], p[1] + self.g92[1]], deg);
            m[0] = r[0] + self.fixed_offset(0, config);
            m[1] = r[1] + self.fixed_offset(1, config);
        }
        m
    }
}

/// Rejects what contour does not place in a rotated system or with polar words: canned
/// cycles, splines and NURBS, and under rotation cutter compensation outside G17 (LinuxCNC
/// rotates them all; contour would not).
pub fn check_supported(ctx: &Ctx<'_>, w: &Words, st: &State, at: At) -> Result<(), Diagnostic> {
    let curve = match st.motion {
        Motion::Cycle(_) => Some("canned cycles"),
        Motion::Cubic | Motion::Quadratic => Some("G5 and G5.1 splines"),
        Motion::Nurbs52 | Motion::Nurbs62 | Motion::Bspline => Some("NURBS"),
        _ => None,
    };
    let what = if st.rotation_deg() != 0.0 {
        match curve {
            Some(what) => format!("{what} in a coordinate system rotated by G10 L2 R"),
            None if st.comp.is_some() && st.plane != Plane::Xy => String::from(
                "cutter compensation outside G17 in a coordinate system rotated by G10 L2 R",
            ),
            None => return Ok(()),
        }
    } else {
        match curve {
            Some(what) if w.has_polar() => format!("polar coordinates (@ ^) with {what}"),
            _ => return Ok(()),
        }
    };
    Err(ctx.err(Code::Unsupported, at, format!("{what}: not supported")))
}
