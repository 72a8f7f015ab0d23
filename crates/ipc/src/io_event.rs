//! The I/O event payload: what takes effect at a setpoint (M62-M68, M100-M199), on the
//! service `contour/<machine>/io` next to the setpoints.

use iceoryx2::prelude::ZeroCopySend;

/// One I/O event, published right after the [`crate::Setpoint`] it takes effect at.
///
/// `#[repr(C)]`, 48 bytes without padding, type name `contour::IoEvent/v1`. The consumer
/// applies it with the setpoint whose `seq` it carries.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("contour::IoEvent/v1")]
pub struct IoEvent {
    /// `seq` of the setpoint it takes effect at.
    pub seq: u64,
    /// That setpoint's `t_ns`.
    pub t_ns: u64,
    /// Output level (0, 1) or value, an M66 result (-1 on timeout), or a user M code's P
    /// (NaN when absent).
    pub value: f64,
    /// A user M code's Q (NaN when absent or for other codes).
    pub q: f64,
    /// Output or input number.
    pub channel: u32,
    /// Source line.
    pub line: u32,
    /// The M code, 62..=199.
    pub code: u16,
    /// One of the `IO_*` kinds.
    pub kind: u8,
    /// Zero.
    pub reserved: [u8; 5],
}

/// [`IoEvent::kind`]: a digital output (M62-M65).
pub const IO_DIGITAL_OUT: u8 = 0;
/// [`IoEvent::kind`]: an analog output (M67, M68).
pub const IO_ANALOG_OUT: u8 = 1;
/// [`IoEvent::kind`]: the result of an M66 wait on a digital input.
pub const IO_DIGITAL_WAIT: u8 = 2;
/// [`IoEvent::kind`]: an analog input read by M66.
pub const IO_ANALOG_READ: u8 = 3;
/// [`IoEvent::kind`]: a user M code (M100-M199).
pub const IO_USER_M: u8 = 4;

const _: () = assert!(core::mem::size_of::<IoEvent>() == 48);
const _: () = assert!(core::mem::align_of::<IoEvent>() == 8);
