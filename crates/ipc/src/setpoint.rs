//! The shared-memory payload: one interpolated setpoint per interpolation cycle.

use iceoryx2::prelude::ZeroCopySend;

/// Number of axis slots in a [`Setpoint`]: X, Y, Z, A, B, C in this order.
pub const AXES: usize = 6;

/// The last setpoint of a program: `pos` is the programmed end point and no further setpoint
/// of this program follows. The consumer may finish (or wait for the next program).
pub const FLAG_END_OF_PROGRAM: u32 = 1 << 0;

/// Feed hold is active: the interpolator is decelerating to, or standing at, a hold position.
/// Setpoints keep coming every cycle; the flag clears when the program resumes.
pub const FLAG_HOLD: u32 = 1 << 1;

/// The interpolator has faulted (planner error, overrun policy, lost consumer...). This
/// setpoint is the last valid one; the consumer must stop the axes and not expect more.
pub const FLAG_FAULT: u32 = 1 << 2;

/// One interpolated setpoint, the payload of the setpoint service.
///
/// The layout is `#[repr(C)]` with only fixed-size fields and no padding (168 bytes, 8-byte
/// aligned), so the interpolator and the axis process share it byte for byte through shared
/// memory. Axis slots are X, Y, Z, A, B, C; unused axes carry zeros.
///
/// Units: positions in mm, velocities in mm/s, accelerations in mm/s² (degrees, deg/s and
/// deg/s² for the rotary axes A, B, C), all in machine coordinates.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("contour::Setpoint/v1")]
pub struct Setpoint {
    /// Sequence number: increases by one per published setpoint (normally the cycle index
    /// `k`), so the consumer detects lost setpoints from gaps.
    pub seq: u64,
    /// Commanded time of this setpoint, `k·T` in nanoseconds computed from the integer cycle
    /// index `k` and the period `T` (never accumulated).
    pub t_ns: u64,
    /// Commanded position per axis.
    pub pos: [f64; AXES],
    /// Commanded velocity per axis.
    pub vel: [f64; AXES],
    /// Commanded acceleration per axis.
    pub acc: [f64; AXES],
    /// Source line of the block being executed (0 when not known).
    pub line: u32,
    /// Bit set of `FLAG_*` constants ([`FLAG_END_OF_PROGRAM`], [`FLAG_HOLD`], [`FLAG_FAULT`]).
    pub flags: u32,
}

// No padding, so the bytes that cross the process boundary are exactly the fields.
const _: () = assert!(core::mem::size_of::<Setpoint>() == 8 + 8 + 3 * AXES * 8 + 4 + 4);
const _: () = assert!(core::mem::align_of::<Setpoint>() == 8);

impl Setpoint {
    /// Whether all bits of `flag` are set in [`Setpoint::flags`].
    #[must_use]
    pub const fn has_flag(&self, flag: u32) -> bool {
        self.flags & flag == flag
    }

    /// Whether the two setpoints are identical bit for bit (floats compared by `to_bits`, so
    /// `-0.0 != 0.0` and a NaN equals the same NaN).
    #[must_use]
    pub fn bit_eq(&self, other: &Self) -> bool {
        fn bits(a: &[f64; AXES], b: &[f64; AXES]) -> bool {
            a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
        }
        self.seq == other.seq
            && self.t_ns == other.t_ns
            && bits(&self.pos, &other.pos)
            && bits(&self.vel, &other.vel)
            && bits(&self.acc, &other.acc)
            && self.line == other.line
            && self.flags == other.flags
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_is_fixed() {
        assert_eq!(core::mem::size_of::<Setpoint>(), 168);
        assert_eq!(core::mem::offset_of!(Setpoint, pos), 16);
        assert_eq!(core::mem::offset_of!(Setpoint, line), 160);
        assert_eq!(core::mem::offset_of!(Setpoint, flags), 164);
    }

    #[test]
    fn flags_are_distinct_bits() {
        let all = [FLAG_END_OF_PROGRAM, FLAG_HOLD, FLAG_FAULT];
        for (i, a) in all.iter().enumerate() {
            assert_eq!(a.count_ones(), 1);
            for b in &all[i + 1..] {
                assert_eq!(a & b, 0);
            }
        }
        let sp = Setpoint {
            flags: FLAG_HOLD | FLAG_FAULT,
            ..Setpoint::default()
        };
        assert!(sp.has_flag(FLAG_HOLD) && sp.has_flag(FLAG_FAULT));
        assert!(!sp.has_flag(FLAG_END_OF_PROGRAM));
    }

    #[test]
    fn bit_eq_compares_bits() {
        let a = Setpoint {
            pos: [f64::NAN, -0.0, 1.0, 0.0, 0.0, 0.0],
            ..Setpoint::default()
        };
        let mut b = a;
        assert!(a.bit_eq(&b));
        assert_ne!(a, b); // NaN != NaN under PartialEq
        b.pos[1] = 0.0;
        assert!(!a.bit_eq(&b));
    }
}
