//! Input, on the planning thread: program text, moves (modelled on LinuxCNC's `tpAddLine`,
//! `tpAddCircle`, `tpSetTermCond`), dwells and stops, flush and finish.

use crate::handle::{ContourKernel, planning};
use crate::raw::{axes, bytes, doubles};
use crate::types::*;
use contour_gcode::Dialect;
use contour_gcode::command::{BlendKind, Feed, PathControl, Plane};
use contour_kernel::{ArcMove, KernelError, NurbsMove};
use std::ffi::c_char;

fn argument(why: &str) -> KernelError {
    KernelError::Argument(why.to_owned())
}

/// The feed of a direct move: `feed_mm_s` > 0.
fn feed(feed_mm_s: f64) -> Feed {
    Feed::Velocity(feed_mm_s)
}

/// Queues a program text (`len` bytes; copied) in `dialect` (`CONTOUR_DIALECT_*`). It is
/// read block by block while planning and starts where the input so far ends. An error in
/// it is reported by the `contour_plan_ahead` that reaches it (`CONTOUR_STATUS_PROGRAM`,
/// with line and column); the blocks before it still run. No other input is taken until
/// the text has been read.
///
/// # Safety
/// `h` is a live handle; `text` points to `len` readable bytes. Planning thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_push_program(
    h: *mut ContourKernel,
    text: *const c_char,
    len: usize,
    dialect: u32,
) -> ContourStatus {
    planning(h, |k| {
        // SAFETY: `text` points to `len` bytes (the caller's contract).
        let text =
            unsafe { bytes(text.cast(), len) }.ok_or_else(|| argument("the text is NULL"))?;
        let dialect = match dialect {
            CONTOUR_DIALECT_AUTO => None,
            CONTOUR_DIALECT_LINUXCNC => Some(Dialect::LinuxCnc),
            CONTOUR_DIALECT_FANUC => Some(Dialect::Fanuc),
            CONTOUR_DIALECT_SIEMENS => Some(Dialect::Siemens),
            _ => return Err(argument("unknown dialect")),
        };
        k.push_program(text, dialect)
    })
}

/// How the junctions of the next direct moves are treated (`tpSetTermCond`):
/// `CONTOUR_PATH_EXACT_STOP`, `CONTOUR_PATH_EXACT_PATH` or `CONTOUR_PATH_BLEND` within
/// `tolerance_mm` (the default, with the machine's path tolerance).
///
/// # Safety
/// `h` is a live handle. Planning thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_set_path_control(
    h: *mut ContourKernel,
    mode: u32,
    tolerance_mm: f64,
) -> ContourStatus {
    planning(h, |k| {
        let path = match mode {
            CONTOUR_PATH_EXACT_STOP => PathControl::ExactStop,
            CONTOUR_PATH_EXACT_PATH => PathControl::ExactPath,
            CONTOUR_PATH_BLEND => PathControl::Blend {
                kind: BlendKind::G64,
                tolerance_mm,
            },
            _ => return Err(argument("unknown path mode")),
        };
        k.set_path_control(path)
    })
}

/// A straight move to `end` (6 positions) at `feed_mm_s` (> 0) (`tpAddLine`); `line` is
/// reported in the setpoints. The move waits for the next (their corner may be blended)
/// until `contour_flush` or `contour_finish`.
///
/// # Safety
/// `h` is a live handle; `end` points to 6 doubles. Planning thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_add_line(
    h: *mut ContourKernel,
    end: *const f64,
    feed_mm_s: f64,
    line: u32,
) -> ContourStatus {
    planning(h, |k| {
        // SAFETY: `end` points to 6 doubles (the caller's contract).
        let end = unsafe { axes(end) }.ok_or_else(|| argument("the end point is NULL"))?;
        k.add_line(end, feed(feed_mm_s), line)
    })
}

/// A rapid (G0) straight move to `end`, as fast as the axes' rapid limits allow.
///
/// # Safety
/// As `contour_add_line`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_add_rapid(
    h: *mut ContourKernel,
    end: *const f64,
    line: u32,
) -> ContourStatus {
    planning(h, |k| {
        // SAFETY: `end` points to 6 doubles (the caller's contract).
        let end = unsafe { axes(end) }.ok_or_else(|| argument("the end point is NULL"))?;
        k.add_line(end, Feed::Rapid, line)
    })
}

/// An arc or helix to `end` (`tpAddCircle`) around `center` (X Y Z, mm; the two
/// coordinates of `plane` are used), in `plane` (`CONTOUR_PLANE_*`), clockwise seen from
/// the plane's positive normal when `clockwise`, with `extra_turns` full turns more. The
/// start and end radii must agree within the machine's arc radius tolerance.
///
/// # Safety
/// `h` is a live handle; `end` points to 6 doubles, `center` to 3. Planning thread.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)] // the C signature: plain values, as tpAddCircle's
pub unsafe extern "C" fn contour_add_arc(
    h: *mut ContourKernel,
    end: *const f64,
    center: *const f64,
    plane: u32,
    clockwise: bool,
    extra_turns: u32,
    feed_mm_s: f64,
    line: u32,
) -> ContourStatus {
    planning(h, |k| {
        // SAFETY: `end` points to 6 doubles (the caller's contract).
        let end = unsafe { axes(end) }.ok_or_else(|| argument("the end point is NULL"))?;
        // SAFETY: `center` points to 3 doubles (the caller's contract).
        let c = unsafe { doubles(center, 3) }.ok_or_else(|| argument("the centre is NULL"))?;
        let plane = match plane {
            CONTOUR_PLANE_XY => Plane::Xy,
            CONTOUR_PLANE_ZX => Plane::Zx,
            CONTOUR_PLANE_YZ => Plane::Yz,
            _ => return Err(argument("unknown plane")),
        };
        let arc = ArcMove {
            end,
            plane,
            center: [c[0], c[1], c[2]],
            clockwise,
            extra_turns,
        };
        k.add_arc(&arc, feed(feed_mm_s), line)
    })
}

/// A NURBS curve of `degree` (1..=7) through `n_points` control points (`points`: 6
/// doubles each, the first being the start), with `weights` (`n_points`, positive; NULL for
/// all 1) and `knots` (`n_knots = n_points + degree + 1`, clamped; NULL with `n_knots = 0`
/// for a uniform clamped vector). It ends at its last control point.
///
/// # Safety
/// `h` is a live handle; the arrays hold the counts given. Planning thread.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)] // the C signature: arrays with their counts
pub unsafe extern "C" fn contour_add_nurbs(
    h: *mut ContourKernel,
    degree: u32,
    points: *const f64,
    n_points: usize,
    weights: *const f64,
    knots: *const f64,
    n_knots: usize,
    feed_mm_s: f64,
    line: u32,
) -> ContourStatus {
    planning(h, |k| {
        let flat_len = n_points
            .checked_mul(6)
            .ok_or_else(|| argument("too many control points"))?;
        // SAFETY: `points` holds `n_points` × 6 doubles (the caller's contract).
        let flat = unsafe { doubles(points, flat_len) }
            .ok_or_else(|| argument("the control points are NULL"))?;
        let points = flat
            .chunks_exact(6)
            .map(|c| [c[0], c[1], c[2], c[3], c[4], c[5]])
            .collect();
        // SAFETY: `weights` is NULL or holds `n_points` doubles (the caller's contract).
        let weights = unsafe { doubles(weights, n_points) }.map_or_else(Vec::new, <[f64]>::to_vec);
        // SAFETY: `knots` is NULL or holds `n_knots` doubles (the caller's contract).
        let knots = unsafe { doubles(knots, n_knots) }.map_or_else(Vec::new, <[f64]>::to_vec);
        let nurbs = NurbsMove {
            degree: degree as usize,
            points,
            weights,
            knots,
        };
        k.add_nurbs(nurbs, feed(feed_mm_s), line)
    })
}

/// An exact stop, then a dwell of `seconds` (G4).
///
/// # Safety
/// `h` is a live handle. Planning thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_add_dwell(
    h: *mut ContourKernel,
    seconds: f64,
    line: u32,
) -> ContourStatus {
    planning(h, |k| k.add_dwell(seconds, line))
}

/// An exact stop at the end of the moves so far.
///
/// # Safety
/// `h` is a live handle. Planning thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_add_stop(h: *mut ContourKernel, line: u32) -> ContourStatus {
    planning(h, |k| k.add_stop(line))
}

/// Ends the moves received with an exact stop, so that they are planned at once: the last
/// one no longer waits for the next (whose corner with it could be blended), and the motion
/// lands exactly on its end (`contour_is_idle` then turns true). Later moves start there.
///
/// # Safety
/// `h` is a live handle. Planning thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_flush(h: *mut ContourKernel) -> ContourStatus {
    planning(h, |k| k.flush())
}

/// No input follows: once everything received has run, the cycle reports
/// `CONTOUR_FLAG_END` and `contour_is_done` turns true.
///
/// # Safety
/// `h` is a live handle. Planning thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_finish(h: *mut ContourKernel) -> ContourStatus {
    planning(h, |k| {
        k.finish();
        Ok(())
    })
}
