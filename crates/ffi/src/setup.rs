//! Creating and freeing a kernel; the error message and status names.

use crate::handle::{ContourKernel, copy_error, fail, set_error, status_of};
use crate::raw::{axes_or, bytes, bytes_mut};
use crate::types::{ContourMachineLimits, ContourStatus};
use contour_kernel::{Kernel, KernelError};
use contour_machine::{AxisLimits, Machine};
use std::ffi::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Creates the kernel for `machine` and writes the handle to `out`.
fn create(
    machine: Result<Machine, KernelError>,
    capacity: usize,
    start: *const f64,
    out: *mut *mut ContourKernel,
) -> ContourStatus {
    if out.is_null() {
        return fail(ContourStatus::NullPointer, "the output pointer is NULL");
    }
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `start` is NULL or points to 6 doubles (documented on the callers).
        let start = unsafe { axes_or(start, [0.0; 6]) };
        let (kernel, cycle) = Kernel::with_start(&machine?, capacity, start)?;
        Ok::<_, KernelError>(Box::new(ContourKernel::new(kernel, cycle)))
    }));
    match made {
        Ok(Ok(handle)) => {
            // SAFETY: `out` is not NULL and points to writable storage for a pointer.
            unsafe { out.write(Box::into_raw(handle)) };
            ContourStatus::Ok
        }
        Ok(Err(e)) => {
            set_error(e.to_string());
            status_of(&e)
        }
        Err(_) => fail(ContourStatus::Internal, "internal error (a panic, caught)"),
    }
}

/// Creates a kernel for the machine file `toml` (`len` bytes of UTF-8, the format of
/// `contour --machine`) whose queue holds `capacity` pieces (at least 4 is advisable: one
/// cycle may pass several pieces shorter than a period), starting at `start` (6 positions,
/// or NULL for the origin). Writes the handle to `*out`.
///
/// # Safety
/// `toml` points to `len` readable bytes; `start` is NULL or points to 6 doubles; `out`
/// points to writable storage for one pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_new_from_toml(
    toml: *const c_char,
    len: usize,
    capacity: usize,
    start: *const f64,
    out: *mut *mut ContourKernel,
) -> ContourStatus {
    // SAFETY: `toml` points to `len` bytes (the caller's contract).
    let Some(text) = (unsafe { bytes(toml.cast(), len) }) else {
        return fail(ContourStatus::NullPointer, "the machine text is NULL");
    };
    let machine = match std::str::from_utf8(text) {
        Ok(t) => Machine::from_toml_str(t, "machine file").map_err(KernelError::Machine),
        Err(e) => Err(KernelError::Argument(format!(
            "the machine text is not UTF-8: {e}"
        ))),
    };
    create(machine, capacity, start, out)
}

/// Creates a kernel for a machine given by its limits (see `ContourMachineLimits`);
/// otherwise as `contour_new_from_toml`.
///
/// # Safety
/// `limits` points to a `ContourMachineLimits`; `start` and `out` as for
/// `contour_new_from_toml`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_new(
    limits: *const ContourMachineLimits,
    capacity: usize,
    start: *const f64,
    out: *mut *mut ContourKernel,
) -> ContourStatus {
    // SAFETY: `limits` is NULL or points to a `ContourMachineLimits` (the caller's contract).
    let Some(limits) = (unsafe { limits.as_ref() }) else {
        return fail(ContourStatus::NullPointer, "the machine limits are NULL");
    };
    create(machine_of(limits), capacity, start, out)
}

/// The built-in machine with `l`'s limits, validated by writing it as a machine file and
/// loading that (so the checks and messages are the machine file's).
fn machine_of(l: &ContourMachineLimits) -> Result<Machine, KernelError> {
    let mut m = Machine::builtin();
    m.interpolator.period_us = l.period_us;
    m.interpolator.lookahead_blocks = l.lookahead_blocks;
    m.tolerance.path_mm = l.path_tolerance_mm;
    m.tolerance.chord_mm = l.chord_tolerance_mm;
    let axis = |a: &crate::types::ContourAxisLimits| AxisLimits {
        max_velocity_mm_s: a.max_velocity_mm_s,
        max_acceleration_mm_s2: a.max_acceleration_mm_s2,
        max_jerk_mm_s3: a.max_jerk_mm_s3,
        max_rapid_mm_s: a.max_rapid_mm_s,
    };
    let rotary =
        |a: &crate::types::ContourAxisLimits| (a.max_velocity_mm_s != 0.0).then(|| axis(a));
    m.axes.x = axis(&l.axes[0]);
    m.axes.y = axis(&l.axes[1]);
    m.axes.z = axis(&l.axes[2]);
    m.axes.a = rotary(&l.axes[3]);
    m.axes.b = rotary(&l.axes[4]);
    m.axes.c = rotary(&l.axes[5]);
    Ok(Machine::from_toml_str(
        &m.to_toml_string(),
        "machine limits",
    )?)
}

/// Frees a kernel (NULL is ignored). No other call on it may run or follow.
///
/// # Safety
/// `h` is NULL or a handle from `contour_new*` not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_free(h: *mut ContourKernel) {
    if !h.is_null() {
        // SAFETY: `h` came from `Box::into_raw` in `create` and is freed once.
        let handle = unsafe { Box::from_raw(h) };
        let _ = catch_unwind(AssertUnwindSafe(|| drop(handle)));
    }
}

/// Copies the message of the calling thread's last failed call into `buf` (`cap` bytes,
/// NUL-terminated, cut to fit; `buf` may be NULL when `cap` is 0) and returns its full
/// length. Real-time calls (`contour_cycle`) leave no message.
///
/// # Safety
/// `buf` points to `cap` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_last_error(buf: *mut c_char, cap: usize) -> usize {
    // SAFETY: `buf` points to `cap` writable bytes (the caller's contract).
    let buf = unsafe { bytes_mut(buf.cast(), cap) }.unwrap_or_default();
    catch_unwind(AssertUnwindSafe(|| copy_error(buf))).unwrap_or(0)
}

/// A static, NUL-terminated name of a status ("ok", "program error", ...).
#[unsafe(no_mangle)]
pub extern "C" fn contour_status_text(status: ContourStatus) -> *const c_char {
    let text: &'static [u8] = match status {
        ContourStatus::Ok => b"ok\0",
        ContourStatus::NullPointer => b"null pointer\0",
        ContourStatus::Machine => b"invalid machine\0",
        ContourStatus::Program => b"program error\0",
        ContourStatus::Path => b"invalid move\0",
        ContourStatus::Plan => b"cannot plan\0",
        ContourStatus::Argument => b"invalid argument\0",
        ContourStatus::State => b"not possible now\0",
        ContourStatus::Internal => b"internal error\0",
    };
    text.as_ptr().cast()
}
