//! Planning ahead, the cycle call, the controls and the queries; the trace row.

use crate::handle::{ContourKernel, copy_text, planning, realtime, shared};
use crate::raw::bytes_mut;
use crate::types::{ContourIoEvent, ContourSetpoint, ContourStatus};
use contour_kernel::Sample;
use contour_kernel::{KernelError, trace_header, write_trace_row};
use std::ffi::c_char;
use std::fmt;

/// Writes `value` to `out` unless it is NULL.
///
/// # Safety
/// `out` is NULL or points to writable storage for a `T`.
unsafe fn put<T>(out: *mut T, value: T) {
    if !out.is_null() {
        // SAFETY: `out` is not NULL and writable (this function's contract).
        unsafe { out.write(value) };
    }
}

/// Plans until the queue is full or nothing more can be planned now, after applying the
/// control requests; writes the pieces queued to `*queued` (may be NULL). Call it on the
/// planning thread often enough that the queue never runs dry while the machine moves.
///
/// # Safety
/// `h` is a live handle; `queued` is NULL or writable. Planning thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_plan_ahead(
    h: *mut ContourKernel,
    queued: *mut usize,
) -> ContourStatus {
    planning(h, |k| {
        let n = k.plan_ahead()?;
        // SAFETY: `queued` is NULL or writable (the caller's contract).
        unsafe { put(queued, n) };
        Ok(())
    })
}

/// The setpoint of cycle `k` (call with `k = 0, 1, 2, …`, one per period) into `*out`.
/// Never allocates, locks or blocks; sets no error message. Real-time thread.
///
/// # Safety
/// `h` is a live handle; `out` points to a writable `ContourSetpoint`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_cycle(
    h: *mut ContourKernel,
    k: u64,
    out: *mut ContourSetpoint,
) -> ContourStatus {
    if out.is_null() {
        return ContourStatus::NullPointer;
    }
    realtime(h, |cycle, period_s| {
        let o = cycle.step(k);
        let s = &o.sample;
        let setpoint = ContourSetpoint {
            k,
            t_s: k as f64 * period_s,
            position: s.position,
            velocity: s.velocity,
            acceleration: s.acceleration,
            speed_mm_s: s.speed_mm_s,
            line: s.line,
            flags: o.flags,
        };
        // SAFETY: `out` is not NULL and points to a writable setpoint (the caller's
        // contract).
        unsafe { out.write(setpoint) };
    })
}

/// The I/O events of the setpoint the last `contour_cycle` gave (in program order): writes
/// the first `cap` of them to `out` (NULL when `cap` is 0) and their number to `*count`
/// (may be NULL), which may exceed `cap`. Never allocates, locks or blocks. Real-time
/// thread, after `contour_cycle`.
///
/// # Safety
/// `h` is a live handle; `out` is NULL or points to `cap` writable `ContourIoEvent`s;
/// `count` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_cycle_io(
    h: *mut ContourKernel,
    out: *mut ContourIoEvent,
    cap: usize,
    count: *mut usize,
) -> ContourStatus {
    if out.is_null() && cap > 0 {
        return ContourStatus::NullPointer;
    }
    realtime(h, |cycle, _| {
        let events = cycle.io_events();
        for (i, e) in events.iter().take(cap).enumerate() {
            let event = ContourIoEvent {
                value: e.value,
                q: e.q,
                channel: e.channel,
                line: e.line,
                code: e.code,
                kind: e.kind as u8,
                reserved: [0; 5],
            };
            // SAFETY: `i < cap` and `out` points to `cap` writable events (the caller's
            // contract).
            unsafe { out.add(i).write(event) };
        }
        // SAFETY: `count` is NULL or writable (the caller's contract).
        unsafe { put(count, events.len()) };
    })
}

/// Feed override, 0 to 2 (1 = 100 %), applied by the next `contour_plan_ahead` to the
/// motion not yet queued. Any thread.
///
/// # Safety
/// `h` is a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_set_feed_override(
    h: *mut ContourKernel,
    factor: f64,
) -> ContourStatus {
    shared(h, ContourStatus::NullPointer, |k| {
        k.controls.set_feed_override(factor);
        ContourStatus::Ok
    })
}

/// Feed hold: brake to a stop along the path. Any thread.
///
/// # Safety
/// `h` is a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_hold(h: *mut ContourKernel) -> ContourStatus {
    shared(h, ContourStatus::NullPointer, |k| {
        k.controls.hold();
        ContourStatus::Ok
    })
}

/// Continue after a hold. Any thread.
///
/// # Safety
/// `h` is a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_resume(h: *mut ContourKernel) -> ContourStatus {
    shared(h, ContourStatus::NullPointer, |k| {
        k.controls.resume();
        ContourStatus::Ok
    })
}

/// Controlled stop: brake to a stop along the path and drop all input not yet planned;
/// input is taken again, from where the motion stopped, once `contour_is_idle`. Any thread.
///
/// # Safety
/// `h` is a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_abort(h: *mut ContourKernel) -> ContourStatus {
    shared(h, ContourStatus::NullPointer, |k| {
        k.controls.abort();
        ContourStatus::Ok
    })
}

/// Source line of the last setpoint output (0 before the first, or for NULL). Any thread.
///
/// # Safety
/// `h` is NULL or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_executing_line(h: *const ContourKernel) -> u32 {
    shared(h, 0, |k| k.controls.executing_line())
}

/// True once the cycle has output the end of the program (after `contour_finish`).
/// Any thread.
///
/// # Safety
/// `h` is NULL or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_is_done(h: *const ContourKernel) -> bool {
    shared(h, false, |k| k.controls.is_done())
}

/// The interpolation period T, s (0 for NULL). Any thread.
///
/// # Safety
/// `h` is NULL or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_period_s(h: *const ContourKernel) -> f64 {
    shared(h, 0.0, |k| k.period_s)
}

/// Pieces in the queue not yet taken by the cycle, into `*depth`.
///
/// # Safety
/// `h` is a live handle; `depth` is writable. Planning thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_queue_depth(
    h: *mut ContourKernel,
    depth: *mut usize,
) -> ContourStatus {
    planning(h, |k| {
        // SAFETY: `depth` is NULL or writable (the caller's contract).
        unsafe { put(depth, k.queue_depth()) };
        Ok(())
    })
}

/// Whether everything received has been planned and executed and the machine is at rest,
/// into `*idle` (moves not made final by `contour_flush` do not count).
///
/// # Safety
/// `h` is a live handle; `idle` is writable. Planning thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_is_idle(h: *mut ContourKernel, idle: *mut bool) -> ContourStatus {
    planning(h, |k| {
        // SAFETY: `idle` is NULL or writable (the caller's contract).
        unsafe { put(idle, k.is_idle()) };
        Ok(())
    })
}

/// Once the end of the program is queued: the number of cycles `contour simulate --trace`
/// writes for it (`0..n`), into `*cycles`; `CONTOUR_STATUS_STATE` before.
///
/// # Safety
/// `h` is a live handle; `cycles` is writable. Planning thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_motion_cycles(
    h: *mut ContourKernel,
    cycles: *mut u64,
) -> ContourStatus {
    planning(h, |k| {
        let n = k.motion_cycles().ok_or(KernelError::State(
            "the end of the program is not planned yet",
        ))?;
        // SAFETY: `cycles` is NULL or writable (the caller's contract).
        unsafe { put(cycles, n) };
        Ok(())
    })
}

/// The end of the input received so far (where the next direct move starts), 6 positions
/// into `out`.
///
/// # Safety
/// `h` is a live handle; `out` points to 6 writable doubles. Planning thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_position(
    h: *mut ContourKernel,
    out: *mut [f64; 6],
) -> ContourStatus {
    planning(h, |k| {
        // SAFETY: `out` is NULL or points to 6 writable doubles (the caller's contract).
        unsafe { put(out, k.position()) };
        Ok(())
    })
}

/// Takes the oldest warning of the program text into `buf` (as `contour_last_error`);
/// returns its length, 0 when there is none.
///
/// # Safety
/// `h` is a live handle; `buf` points to `cap` writable bytes. Planning thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_take_warning(
    h: *mut ContourKernel,
    buf: *mut c_char,
    cap: usize,
) -> usize {
    let mut len = 0;
    planning(h, |k| {
        if let Some(w) = k.take_warning() {
            // SAFETY: `buf` points to `cap` writable bytes (the caller's contract).
            len = copy_text(
                &w,
                unsafe { bytes_mut(buf.cast(), cap) }.unwrap_or_default(),
            );
        }
        Ok(())
    });
    len
}

/// A `fmt::Write` into a fixed buffer that fails when it is full.
struct Fixed<'a> {
    buf: &'a mut [u8],
    len: usize,
}

impl fmt::Write for Fixed<'_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let end = self.len + s.len();
        // Keep a byte for the NUL.
        if end >= self.buf.len() {
            return Err(fmt::Error);
        }
        self.buf[self.len..end].copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

/// Writes the header line of the `contour simulate --trace` CSV (with its `\n`, then a NUL)
/// into `buf`; returns its length, 0 when `cap` is too small. Any thread.
///
/// # Safety
/// `h` is a live handle; `buf` points to `cap` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_trace_header(
    h: *const ContourKernel,
    buf: *mut c_char,
    cap: usize,
) -> usize {
    shared(h, 0, |k| {
        let text = trace_header(k.rotary);
        // SAFETY: `buf` points to `cap` writable bytes (the caller's contract).
        let buf = unsafe { bytes_mut(buf.cast(), cap) }.unwrap_or_default();
        if text.len() < buf.len() {
            copy_text(text, buf)
        } else {
            0
        }
    })
}

/// Writes the row of `setpoint` exactly as `contour simulate --trace` writes it (Rust's
/// shortest round-trip numbers, which C's printf cannot produce; with its `\n`, then a NUL)
/// into `buf`; returns its length, 0 when `cap` is too small (256 bytes always suffice).
/// Allocates nothing. Any thread.
///
/// # Safety
/// `h` is a live handle; `setpoint` points to a setpoint; `buf` to `cap` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn contour_trace_row(
    h: *const ContourKernel,
    setpoint: *const ContourSetpoint,
    buf: *mut c_char,
    cap: usize,
) -> usize {
    shared(h, 0, |k| {
        // SAFETY: `setpoint` is NULL or points to a setpoint (the caller's contract).
        let Some(sp) = (unsafe { setpoint.as_ref() }) else {
            return 0;
        };
        // SAFETY: `buf` points to `cap` writable bytes (the caller's contract).
        let buf = unsafe { bytes_mut(buf.cast(), cap) }.unwrap_or_default();
        let sample = Sample {
            position: sp.position,
            velocity: sp.velocity,
            acceleration: sp.acceleration,
            speed_mm_s: sp.speed_mm_s,
            line: sp.line,
        };
        let mut w = Fixed { buf, len: 0 };
        match write_trace_row(&mut w, sp.t_s, &sample, k.rotary) {
            Ok(()) => {
                w.buf[w.len] = 0;
                w.len
            }
            Err(_) => 0,
        }
    })
}
