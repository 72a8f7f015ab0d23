//! A safe wrapper over the C ABI for the tests, calling it exactly as C would.
#![allow(dead_code)] // each test binary uses part of it

use contour_ffi::*;
use std::ptr::{null, null_mut};

/// An owned handle.
pub struct K(pub *mut ContourKernel);

/// The calling thread's last error message.
pub fn last_error() -> String {
    let mut buf = [0u8; 512];
    // SAFETY: a writable buffer of the size given.
    let n = unsafe { contour_last_error(buf.as_mut_ptr().cast(), buf.len()) };
    String::from_utf8_lossy(&buf[..n.min(buf.len() - 1)]).into_owned()
}

/// Fails with the status and message unless `s` is OK.
pub fn ok(s: ContourStatus) {
    assert_eq!(s, ContourStatus::Ok, "{}", last_error());
}

impl K {
    /// A kernel for the machine file `toml`.
    pub fn from_toml(toml: &str, capacity: usize) -> Result<K, (ContourStatus, String)> {
        let mut h = null_mut();
        // SAFETY: valid text and output pointers.
        let s = unsafe {
            contour_new_from_toml(toml.as_ptr().cast(), toml.len(), capacity, null(), &mut h)
        };
        if s == ContourStatus::Ok {
            Ok(K(h))
        } else {
            assert!(h.is_null());
            Err((s, last_error()))
        }
    }

    /// A kernel for the built-in machine.
    pub fn builtin(capacity: usize) -> K {
        K::from_toml("", capacity).unwrap()
    }

    pub fn program(&self, text: &str) -> ContourStatus {
        // SAFETY: a live handle and valid text.
        unsafe {
            contour_push_program(
                self.0,
                text.as_ptr().cast(),
                text.len(),
                CONTOUR_DIALECT_AUTO,
            )
        }
    }

    pub fn line(&self, end: [f64; 6], feed_mm_s: f64, line: u32) -> ContourStatus {
        // SAFETY: a live handle and 6 doubles.
        unsafe { contour_add_line(self.0, end.as_ptr(), feed_mm_s, line) }
    }

    pub fn finish(&self) {
        // SAFETY: a live handle.
        ok(unsafe { contour_finish(self.0) });
    }

    pub fn plan(&self) -> ContourStatus {
        // SAFETY: a live handle.
        unsafe { contour_plan_ahead(self.0, null_mut()) }
    }

    pub fn cycle(&self, k: u64) -> ContourSetpoint {
        let mut sp = ContourSetpoint::default();
        // SAFETY: a live handle and a writable setpoint.
        ok(unsafe { contour_cycle(self.0, k, &mut sp) });
        sp
    }

    pub fn is_done(&self) -> bool {
        // SAFETY: a live handle.
        unsafe { contour_is_done(self.0) }
    }

    /// Plans and cycles until the end (or `max` cycles), calling `at(k)` before planning
    /// cycle `k`; the setpoints.
    pub fn run(&self, max: u64, mut at: impl FnMut(&K, u64)) -> Vec<ContourSetpoint> {
        let mut out = Vec::new();
        for k in 0..max {
            at(self, k);
            ok(self.plan());
            let sp = self.cycle(k);
            out.push(sp);
            if sp.flags & CONTOUR_FLAG_END != 0 {
                break;
            }
        }
        out
    }
}

impl Drop for K {
    fn drop(&mut self) {
        // SAFETY: the handle from `contour_new*`, freed once.
        unsafe { contour_free(self.0) };
    }
}
