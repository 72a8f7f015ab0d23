//! What the interpreter produces: moves in absolute machine millimetres and events, in
//! program order.

use crate::diag::Span;
use alloc::boxed::Box;
use alloc::string::String;
use alloc::vec::Vec;

/// A position of all six axes: X, Y, Z in mm, A, B, C in degrees, machine coordinates.
pub type Axes = [f64; 6];

/// Arc plane. The pair is (first, second) axis of the plane; G2 turns clockwise seen from the
/// positive third axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plane {
    /// G17: (X, Y), helix along Z.
    Xy,
    /// G18: (Z, X), helix along Y.
    Zx,
    /// G19: (Y, Z), helix along X.
    Yz,
}

impl Plane {
    /// Axis indices (first, second, normal) into [`Axes`].
    pub fn axes(self) -> (usize, usize, usize) {
        match self {
            Plane::Xy => (0, 1, 2),
            Plane::Zx => (2, 0, 1),
            Plane::Yz => (1, 2, 0),
        }
    }
}

/// How the planner treats the junction at the end of a move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathControl {
    /// Stop exactly at the end of every move (G61.1, Siemens G60, Fanuc G61 exact stop mode).
    ExactStop,
    /// Follow the programmed path exactly: stop at non-tangent corners, never round them (G61).
    ExactPath,
    /// Blend corners within a tolerance.
    Blend {
        /// The code that selected blending.
        kind: BlendKind,
        /// Largest allowed deviation from the programmed path, mm.
        tolerance_mm: f64,
    },
}

/// Which command selected blending.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlendKind {
    /// G64 (LinuxCNC `P` tolerance, Fanuc cutting mode, Siemens continuous path).
    G64,
    /// Siemens G641 with `ADIS` rounding distance.
    G641,
    /// Siemens G642 axis-tolerance rounding.
    G642,
    /// Siemens G645 smoothing of corners and tangential transitions.
    G645,
    /// Siemens CYCLE832 high-speed settings.
    Cycle832,
}

/// Technology group of the dynamic response (Siemens DYN*), indexing the machine's table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Dynamics {
    /// DYNNORM (default).
    Norm,
    /// DYNPOS: positioning, tapping.
    Pos,
    /// DYNROUGH: roughing.
    Rough,
    /// DYNSEMIFIN: semi-finishing.
    SemiFinish,
    /// DYNFINISH: smooth finishing.
    Finish,
}

impl Dynamics {
    /// All modes, in the order of the machine file's `[dynamics]` table and the planner's
    /// factors ([`Dynamics::index`]).
    pub const ALL: [Dynamics; 5] = [
        Dynamics::Norm,
        Dynamics::Pos,
        Dynamics::Rough,
        Dynamics::SemiFinish,
        Dynamics::Finish,
    ];

    /// The mode's place in [`Dynamics::ALL`].
    pub fn index(self) -> usize {
        match self {
            Dynamics::Norm => 0,
            Dynamics::Pos => 1,
            Dynamics::Rough => 2,
            Dynamics::SemiFinish => 3,
            Dynamics::Finish => 4,
        }
    }

    /// The mode's name as a G-code command and machine-file key, e.g. `"DYNNORM"`.
    pub fn name(self) -> &'static str {
        match self {
            Dynamics::Norm => "DYNNORM",
            Dynamics::Pos => "DYNPOS",
            Dynamics::Rough => "DYNROUGH",
            Dynamics::SemiFinish => "DYNSEMIFIN",
            Dynamics::Finish => "DYNFINISH",
        }
    }
}

/// Siemens compressor / Fanuc smoothing selection.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Compressor {
    /// COMPOF (default).
    Off,
    /// COMPON.
    On,
    /// COMPCURV.
    Curvature,
    /// COMPCAD.
    Cad,
}

/// Path, tolerance, dynamics and smoothing modes in force for a move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Modes {
    /// Junction treatment.
    pub path: PathControl,
    /// G9: exact stop at the end of this move only.
    pub exact_stop_here: bool,
    /// SOFT (jerk-limited, default) when true, BRISK (acceleration-limited) when false.
    pub soft: bool,
    /// Dynamic response table index.
    pub dynamics: Dynamics,
    /// Feed-forward (FFWON) requested.
    pub feed_forward: bool,
    /// Band of the smoothing of dense lines, mm: the farthest the smoothed path may lie from
    /// the programmed one. 0 = no smoothing. Resolved by the interpreter from the dialect's
    /// selection (LinuxCNC `G64 P Q`, Siemens COMPON/COMPCURV/COMPCAD/CYCLE832 with CTOL,
    /// Fanuc G05.1 Q1 / G05 P10000).
    pub smoothing_mm: f64,
}

/// The feed of a move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Feed {
    /// G0: as fast as the axes' rapid limits allow.
    Rapid,
    /// Path speed, mm/s (deg/s for rotary-only moves). G94 F/60, G95 F·S/60, converted from
    /// inches where G20 is active.
    Velocity(f64),
    /// G93 inverse time: the move takes this many seconds.
    Duration(f64),
}

/// A circular arc or helix. Radius may vary linearly from start to end (spiral) within the
/// interpreter's accepted tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arc {
    /// Arc plane.
    pub plane: Plane,
    /// Centre in machine coordinates; the plane's normal coordinate is the start's.
    pub center: Axes,
    /// G2 (clockwise) when true.
    pub clockwise: bool,
    /// Extra full turns beyond the programmed arc (LinuxCNC `P` − 1).
    pub extra_turns: u32,
    /// Distance from centre to start in the plane, mm.
    pub start_radius_mm: f64,
    /// Distance from centre to end in the plane, mm.
    pub end_radius_mm: f64,
    /// The coordinate-system rotation about Z in force (LinuxCNC `G10 L2 R`), degrees: the
    /// arc lies in `plane` turned by it (an XY arc's plane stays XY). 0 without rotation.
    pub xy_rotation_deg: f64,
}

impl Arc {
    /// The unit axis the arc turns about positively (right-hand rule): the plane's normal
    /// turned by `xy_rotation_deg`, reversed for G2.
    pub fn axis(&self) -> [f64; 3] {
        let (_, _, normal) = self.plane.axes();
        let mut axis = [0.0; 3];
        axis[normal] = if self.clockwise { -1.0 } else { 1.0 };
        if self.xy_rotation_deg != 0.0 {
            let (s, c) = libm::sincos(self.xy_rotation_deg.to_radians());
            axis = [
                axis[0] * c - axis[1] * s,
                axis[0] * s + axis[1] * c,
                axis[2],
            ];
        }
        axis
    }
}

/// A validated rational B-spline: clamped knots, positive weights.
#[derive(Debug, Clone, PartialEq)]
pub struct Nurbs {
    /// Polynomial degree (order − 1), 1..=7.
    pub degree: usize,
    /// Knot vector, `points.len() + degree + 1` values, non-decreasing, clamped.
    pub knots: Vec<f64>,
    /// Control points in machine coordinates.
    pub points: Vec<Axes>,
    /// Weights, one per control point, all positive.
    pub weights: Vec<f64>,
}

/// The geometry of a move.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// Straight line (G0, G1, G28/G30 legs).
    Line,
    /// G2/G3 arc or helix.
    Arc(Arc),
    /// G5, G5.1, G5.2/G5.3, G6.2 or BSPLINE curve.
    Nurbs(Nurbs),
}

/// One motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Move {
    /// Source line of the block that ends the move (the first block for multi-block curves).
    pub line: u32,
    /// Start, machine coordinates.
    pub start: Axes,
    /// End, machine coordinates.
    pub end: Axes,
    /// Shape.
    pub geometry: Geometry,
    /// Feed.
    pub feed: Feed,
    /// Modes in force.
    pub modes: Modes,
    /// The move as programmed, when cutter radius compensation offset it (`None` otherwise).
    pub programmed: Option<Box<Programmed>>,
}

/// A programmed move behind a move that cutter radius compensation offset: the path before
/// the offset. A corner that compensation rounded has `start == end` (the programmed corner).
#[derive(Debug, Clone, PartialEq)]
pub struct Programmed {
    /// Start, machine coordinates.
    pub start: Axes,
    /// End, machine coordinates.
    pub end: Axes,
    /// Line or arc as programmed.
    pub geometry: Geometry,
}

/// Spindle direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpindleDir {
    /// M3.
    Clockwise,
    /// M4.
    CounterClockwise,
    /// M5.
    Off,
}

/// Things that happen in order with the motion.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// G4: wait, seconds.
    Dwell(f64),
    /// S word: spindle speed, rpm (surface speed under G96).
    SpindleSpeed(f64),
    /// M3/M4/M5.
    Spindle(SpindleDir),
    /// T word: tool selected for the next M6.
    ToolSelect(u32),
    /// M6: tool change (the planner stops exactly before it).
    ToolChange(u32),
    /// M7 (mist) / M8 (flood) on, M9 both off.
    Coolant {
        /// Mist on.
        mist: bool,
        /// Flood on.
        flood: bool,
    },
    /// M0: program stop.
    Stop,
    /// M1: optional stop.
    OptionalStop,
    /// M2/M30: program end.
    End,
    /// `(MSG, ...)` or `MSG("...")`.
    Message(String),
    /// M62/M63 (`sync`, at the first setpoint of the next move) or M64/M65 (where the
    /// motion has reached the block): digital output `channel` on or off.
    DigitalOut {
        /// Output number (P).
        channel: u32,
        /// On (M62, M64) or off (M63, M65).
        on: bool,
        /// True for M62/M63.
        sync: bool,
    },
    /// M67 (`sync`) or M68: analog output `channel` set to `value`.
    AnalogOut {
        /// Output number (E).
        channel: u32,
        /// The value (Q).
        value: f64,
        /// True for M67.
        sync: bool,
    },
    /// M66: wait, at rest after an exact stop, until an input meets `mode` or `timeout_s`
    /// passes.
    WaitInput {
        /// The input (P digital, E analog).
        input: Input,
        /// What to wait for (L).
        mode: WaitMode,
        /// Longest wait, s (Q; 0 with [`WaitMode::Immediate`]).
        timeout_s: f64,
    },
    /// M100-M199: a user M code with its P and Q words (no program is run).
    UserM {
        /// The M number, 100..=199.
        code: u16,
        /// The P word.
        p: Option<f64>,
        /// The Q word.
        q: Option<f64>,
    },
}

/// An input M66 waits on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    /// Digital input (P).
    Digital(u32),
    /// Analog input (E).
    Analog(u32),
}

/// M66 `L`: what the wait waits for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WaitMode {
    /// L0: no wait; the input is read.
    Immediate,
    /// L1: a rising edge.
    Rise,
    /// L2: a falling edge.
    Fall,
    /// L3: the input high.
    High,
    /// L4: the input low.
    Low,
}

/// One item of interpreter output.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// A motion.
    Move(Move),
    /// An event at `span`.
    Event {
        /// Source line.
        line: u32,
        /// The block's span.
        span: Span,
        /// What happens.
        event: Event,
    },
}
