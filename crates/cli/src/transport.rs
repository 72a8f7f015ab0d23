//! What the real-time loops (`contour run`, `contour daemon`) publish: a sample as the
//! transport's [`Setpoint`], an I/O event as its [`IoEvent`], both stamped with the cycle.

use contour_interp::{FLAG_END, Sample};
use contour_ipc::{FLAG_END_OF_PROGRAM, IoEvent, Setpoint};

/// The setpoint of cycle `k` (`seq = k`, `t_ns = k·T`), with [`FLAG_END_OF_PROGRAM`] when
/// the loop's `flags` mark the end of the program.
#[inline]
pub fn to_setpoint(k: u64, period_ns: u64, sample: &Sample, flags: u32) -> Setpoint {
    Setpoint {
        seq: k,
        t_ns: k.saturating_mul(period_ns),
        pos: sample.position,
        vel: sample.velocity,
        acc: sample.acceleration,
        line: sample.line,
        flags: if flags & FLAG_END != 0 {
            FLAG_END_OF_PROGRAM
        } else {
            0
        },
    }
}

/// The I/O event `e` at the setpoint of cycle `k`, as the transport carries it.
#[inline]
pub fn to_io_event(k: u64, period_ns: u64, e: &contour_plan::io::IoEvent) -> IoEvent {
    IoEvent {
        seq: k,
        t_ns: k.saturating_mul(period_ns),
        value: e.value,
        q: e.q,
        channel: e.channel,
        line: e.line,
        code: e.code,
        kind: e.kind as u8,
        reserved: [0; 5],
    }
}
