//! The opaque handle, the calling thread's last error and the guard every entry point runs
//! its body in (NULL checks, panics caught, errors turned into codes).

use crate::types::ContourStatus;
use contour_kernel::{Controls, Cycle, Kernel, KernelError};
use std::cell::{RefCell, UnsafeCell};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};

/// An opaque motion kernel: made by `contour_new` or `contour_new_from_toml`, freed by
/// `contour_free`. (Inside, the planning side and the real-time side sit in separate cells:
/// the planning thread only borrows the one, the real-time thread the other, and the
/// controls are atomics.)
pub struct ContourKernel {
    planning: UnsafeCell<Kernel>,
    cycle: UnsafeCell<Cycle>,
    /// Override, hold, resume, abort; executing line, done.
    pub(crate) controls: Controls,
    /// Six positions in the trace (the machine has rotary axes).
    pub(crate) rotary: bool,
    /// The interpolation period T, s.
    pub(crate) period_s: f64,
    /// A panic was caught: the state may be inconsistent, every later call fails.
    poisoned: AtomicBool,
}

impl ContourKernel {
    pub(crate) fn new(kernel: Kernel, cycle: Cycle) -> ContourKernel {
        ContourKernel {
            controls: kernel.controls(),
            rotary: kernel.has_rotary_axes(),
            period_s: kernel.period_s(),
            planning: UnsafeCell::new(kernel),
            cycle: UnsafeCell::new(cycle),
            poisoned: AtomicBool::new(false),
        }
    }
}

// The real-time side goes to another thread: it must be `Send`, and the controls `Sync`.
// The planning side is not `Send` (the interpreter shares parts of its state through `Rc`,
// all of them inside the `Kernel`): the threading rule makes that sound, since planning
// calls never overlap and the caller orders them (a C thread that takes over the planning
// synchronises with the previous one, as it must for any non-thread-safe C object), so the
// non-atomic counts are never touched by two threads at once.
const _: () = {
    const fn send<T: Send>() {}
    const fn sync<T: Sync>() {}
    send::<Cycle>();
    sync::<Controls>();
};

thread_local! {
    /// The message of this thread's last failed call.
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

/// Records `message` as this thread's last error.
pub(crate) fn set_error(message: String) {
    LAST_ERROR.with(|e| *e.borrow_mut() = message);
}

/// Copies this thread's last error into `buf` (NUL-terminated, cut to fit).
pub(crate) fn copy_error(buf: &mut [u8]) -> usize {
    LAST_ERROR.with(|e| copy_text(&e.borrow(), buf))
}

/// Copies `text` into `buf`, cut to fit and NUL-terminated when `buf` is not empty; returns
/// the length of the whole text (as `snprintf` does).
pub(crate) fn copy_text(text: &str, buf: &mut [u8]) -> usize {
    if let Some(room) = buf.len().checked_sub(1) {
        let n = text.len().min(room);
        buf[..n].copy_from_slice(&text.as_bytes()[..n]);
        buf[n] = 0;
    }
    text.len()
}

/// The status of a kernel error.
pub(crate) fn status_of(e: &KernelError) -> ContourStatus {
    match e {
        KernelError::Machine(_) => ContourStatus::Machine,
        KernelError::Program(_) => ContourStatus::Program,
        KernelError::Path(_) => ContourStatus::Path,
        KernelError::Plan(_) => ContourStatus::Plan,
        KernelError::Argument(_) => ContourStatus::Argument,
        KernelError::State(_) => ContourStatus::State,
    }
}

/// Fails with `status` and `message`.
pub(crate) fn fail(status: ContourStatus, message: &str) -> ContourStatus {
    set_error(message.to_owned());
    status
}

/// The message of a caught panic.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown".into());
    format!("internal error (a panic, caught): {what}")
}

/// Runs `f` on the handle behind `h` for a planning-thread call: NULL and poisoned handles
/// fail, errors become codes with their message, a panic poisons the handle.
pub(crate) fn planning(
    h: *mut ContourKernel,
    f: impl FnOnce(&mut Kernel) -> Result<(), KernelError>,
) -> ContourStatus {
    // SAFETY: the caller passes NULL or a handle from `contour_new*` not yet freed
    // (documented on every function); shared access to its fields is always valid.
    let Some(handle) = (unsafe { h.as_ref() }) else {
        return fail(ContourStatus::NullPointer, "the kernel handle is NULL");
    };
    if handle.poisoned.load(Ordering::Relaxed) {
        return fail(
            ContourStatus::Internal,
            "the handle failed before (a panic)",
        );
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: only planning-thread functions borrow `planning`, and the threading rule
        // (one planning thread at a time, documented in the header) keeps them from
        // running concurrently, so this is the only reference to it.
        let kernel = unsafe { &mut *handle.planning.get() };
        f(kernel)
    }));
    match result {
        Ok(Ok(())) => ContourStatus::Ok,
        Ok(Err(e)) => {
            set_error(e.to_string());
            status_of(&e)
        }
        Err(payload) => {
            handle.poisoned.store(true, Ordering::Relaxed);
            set_error(panic_message(&*payload));
            ContourStatus::Internal
        }
    }
}

/// Runs `f` on the real-time side of `h`: no allocation, no lock, no error message (the
/// code says it all); a panic poisons the handle.
#[inline]
pub(crate) fn realtime(h: *mut ContourKernel, f: impl FnOnce(&mut Cycle, f64)) -> ContourStatus {
    // SAFETY: as in `planning`: NULL or a live handle.
    let Some(handle) = (unsafe { h.as_ref() }) else {
        return ContourStatus::NullPointer;
    };
    if handle.poisoned.load(Ordering::Relaxed) {
        return ContourStatus::Internal;
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: only `contour_cycle` borrows `cycle`, and the threading rule (one
        // real-time thread at a time) keeps two calls from overlapping.
        let cycle = unsafe { &mut *handle.cycle.get() };
        f(cycle, handle.period_s)
    }));
    match result {
        Ok(()) => ContourStatus::Ok,
        Err(_) => {
            handle.poisoned.store(true, Ordering::Relaxed);
            ContourStatus::Internal
        }
    }
}

/// Runs `f` on the handle's thread-safe parts (controls, constants), from any thread.
pub(crate) fn shared<T>(
    h: *const ContourKernel,
    none: T,
    f: impl FnOnce(&ContourKernel) -> T,
) -> T {
    // SAFETY: as in `planning`: NULL or a live handle; only fields that are never
    // mutably borrowed (atomics, constants) are read.
    match unsafe { h.as_ref() } {
        Some(handle) => catch_unwind(AssertUnwindSafe(|| f(handle))).unwrap_or(none),
        None => none,
    }
}
