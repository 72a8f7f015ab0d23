//! The plain C types of the ABI: status codes, the setpoint, the machine limits, and the
//! numeric codes for dialects, planes and path modes (plain integers, so that a value from C
//! can never be an invalid Rust enum).

/// What a call returned. `CONTOUR_STATUS_OK` is 0; `contour_last_error` gives the
/// message of the calling thread's last failure.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContourStatus {
    /// Success.
    Ok = 0,
    /// A required pointer argument was NULL.
    NullPointer = 1,
    /// The machine description is invalid.
    Machine = 2,
    /// An error in the program text (the message has its line and column).
    Program = 3,
    /// A move that cannot become a curve (a bad arc or NURBS).
    Path = 4,
    /// A segment the planner cannot take (an axis the machine lacks, no motion possible).
    Plan = 5,
    /// An argument out of range.
    Argument = 6,
    /// The call is not possible in the kernel's present state.
    State = 7,
    /// An internal error (a Rust panic, caught at the boundary); the handle is unusable.
    Internal = 8,
}

/// Detect the dialect from the program's first 64 KiB, as `contour simulate` does.
pub const CONTOUR_DIALECT_AUTO: u32 = 0;
/// LinuxCNC (RS274/NGC).
pub const CONTOUR_DIALECT_LINUXCNC: u32 = 1;
/// Fanuc.
pub const CONTOUR_DIALECT_FANUC: u32 = 2;
/// Siemens 840D.
pub const CONTOUR_DIALECT_SIEMENS: u32 = 3;

/// Arc in the XY plane (G17), helix along Z.
pub const CONTOUR_PLANE_XY: u32 = 0;
/// Arc in the ZX plane (G18), helix along Y.
pub const CONTOUR_PLANE_ZX: u32 = 1;
/// Arc in the YZ plane (G19), helix along X.
pub const CONTOUR_PLANE_YZ: u32 = 2;

/// Exact stop at the end of every move (G61.1).
pub const CONTOUR_PATH_EXACT_STOP: u32 = 0;
/// Follow the path exactly: stop at corners, never round them (G61).
pub const CONTOUR_PATH_EXACT_PATH: u32 = 1;
/// Blend corners within a tolerance, mm (G64 P).
pub const CONTOUR_PATH_BLEND: u32 = 2;

/// Setpoint flag: the end of the program (this cycle and every one after it).
pub const CONTOUR_FLAG_END: u32 = 1;
/// Setpoint flag: nothing was queued for this cycle; the position is held at rest.
pub const CONTOUR_FLAG_STARVED: u32 = 2;
/// Setpoint flag: I/O events (M62-M68, M100-M199) take effect at this setpoint; read them
/// with `contour_cycle_io`.
pub const CONTOUR_FLAG_IO: u32 = 8;

/// One I/O event of a cycle.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContourIoEvent {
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
    /// 0 digital output, 1 analog output, 2 M66 result on a digital input, 3 analog input
    /// read, 4 user M code.
    pub kind: u8,
    /// Zero.
    pub reserved: [u8; 5],
}

/// The setpoint of one cycle.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContourSetpoint {
    /// The cycle.
    pub k: u64,
    /// Its time, `k · T`, s.
    pub t_s: f64,
    /// Axis positions X Y Z A B C, mm (degrees for A B C).
    pub position: [f64; 6],
    /// Axis velocities (feed-forward), mm/s.
    pub velocity: [f64; 6],
    /// Axis accelerations (feed-forward), mm/s².
    pub acceleration: [f64; 6],
    /// Path speed, mm/s.
    pub speed_mm_s: f64,
    /// Source line of the block executing (the `line` of a direct move).
    pub line: u32,
    /// `CONTOUR_FLAG_END`, `CONTOUR_FLAG_STARVED`, `CONTOUR_FLAG_IO`.
    pub flags: u32,
}

/// Kinematic limits of one axis (degrees instead of mm for A, B, C).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContourAxisLimits {
    /// Maximum feed velocity, mm/s; 0 for a rotary axis the machine lacks.
    pub max_velocity_mm_s: f64,
    /// Maximum acceleration, mm/s².
    pub max_acceleration_mm_s2: f64,
    /// Maximum jerk, mm/s³.
    pub max_jerk_mm_s3: f64,
    /// Rapid velocity, mm/s, at most `max_velocity_mm_s`.
    pub max_rapid_mm_s: f64,
}

/// A machine given by its limits; everything else is the built-in machine's (no work
/// offsets or tools, default dynamics factors and G-code settings). Validated as a machine
/// file is.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContourMachineLimits {
    /// Interpolation period, µs (50..=10000).
    pub period_us: u32,
    /// Lookahead window, segments (200..=10000).
    pub lookahead_blocks: u32,
    /// Corner blend tolerance of G64 without P and of direct moves, mm.
    pub path_tolerance_mm: f64,
    /// Chord error bound of curved segments, mm.
    pub chord_tolerance_mm: f64,
    /// X Y Z A B C; an A, B or C with `max_velocity_mm_s == 0` is absent.
    pub axes: [ContourAxisLimits; 6],
}
