//! The validated machine description and its built-in default.

use contour_gcode::config::{
    AXES, DEFAULT_ARC_RADIUS_TOLERANCE_MM, DEFAULT_MAX_REPLAYED_BLOCKS, InterpConfig, Tool,
};
use std::path::PathBuf;

use crate::io::SimulatedInput;
use crate::servo::ServoParams;

/// A complete, validated machine description.
///
/// Loaded with [`Machine::from_toml_str`] or [`Machine::load`], or taken from
/// [`Machine::builtin`] when no machine file is given. Fields are public so that
/// embedders can build a machine in code; such a machine is not re-validated until it
/// is written with [`Machine::to_toml_string`] and loaded again.
#[derive(Debug, Clone, PartialEq)]
pub struct Machine {
    /// Machine name, used in IPC service names (ASCII letters, digits, `-`, `_`).
    pub name: String,
    /// Interpolator timing and lookahead depth.
    pub interpolator: Interpolator,
    /// Path and chord tolerances.
    pub tolerance: Tolerance,
    /// Per-axis kinematic limits.
    pub axes: Axes,
    /// Acceleration and jerk scale factors per dynamics mode.
    pub dynamics: Dynamics,
    /// Work offsets G54..G59 (index 0 = G54), per axis X, Y, Z, A, B, C;
    /// mm for linear axes, degrees for rotary axes.
    pub work_offsets: [[f64; AXES]; 6],
    /// The tool table, in file order (tool numbers are unique).
    pub tools: Vec<Tool>,
    /// G-code interpreter settings.
    pub gcode: GcodeSettings,
    /// Simulated servo parameters per axis slot X, Y, Z, A, B, C (the `[servo]` section;
    /// [`ServoParams`] lists the keys and defaults).
    pub servo: [ServoParams; AXES],
    /// The simulated inputs M66 waits on (the `[io]` section; none by default: every
    /// input reads 0).
    pub inputs: Vec<SimulatedInput>,
}

/// The `[interpolator]` section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interpolator {
    /// Interpolation cycle, microseconds (50..=10000).
    pub period_us: u32,
    /// Number of blocks the lookahead planner may hold (200..=10000).
    pub lookahead_blocks: u32,
}

/// The `[tolerance]` section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Default corner/blend tolerance for G64 without P, mm.
    pub path_mm: f64,
    /// Chord error bound for curved segments, mm.
    pub chord_mm: f64,
}

/// Kinematic limits of one axis.
///
/// For the rotary axes A, B and C the same field names are used but the unit is
/// degrees instead of millimetres (deg/s, deg/s², deg/s³).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisLimits {
    /// Maximum feed velocity, mm/s (deg/s for rotary axes).
    pub max_velocity_mm_s: f64,
    /// Maximum acceleration, mm/s² (deg/s² for rotary axes).
    pub max_acceleration_mm_s2: f64,
    /// Maximum jerk, mm/s³ (deg/s³ for rotary axes).
    pub max_jerk_mm_s3: f64,
    /// Rapid (G0) velocity, mm/s (deg/s for rotary axes); never above `max_velocity_mm_s`.
    pub max_rapid_mm_s: f64,
}

/// The `[axes]` section: linear axes X, Y, Z always exist, rotary axes A, B, C are optional.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axes {
    /// X axis limits.
    pub x: AxisLimits,
    /// Y axis limits.
    pub y: AxisLimits,
    /// Z axis limits.
    pub z: AxisLimits,
    /// A axis limits (degrees), if the machine has an A axis.
    pub a: Option<AxisLimits>,
    /// B axis limits (degrees), if the machine has a B axis.
    pub b: Option<AxisLimits>,
    /// C axis limits (degrees), if the machine has a C axis.
    pub c: Option<AxisLimits>,
}

impl Axes {
    /// The axes present on the machine, in X, Y, Z, A, B, C order, with their lowercase names.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, &AxisLimits)> {
        [
            ("x", Some(&self.x)),
            ("y", Some(&self.y)),
            ("z", Some(&self.z)),
            ("a", self.a.as_ref()),
            ("b", self.b.as_ref()),
            ("c", self.c.as_ref()),
        ]
        .into_iter()
        .filter_map(|(name, limits)| limits.map(|l| (name, l)))
    }
}

/// Scale factors applied to the axis acceleration and jerk limits in one dynamics mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicsFactors {
    /// Factor on `max_acceleration_mm_s2`, in (0, 10].
    pub acceleration: f64,
    /// Factor on `max_jerk_mm_s3`, in (0, 10].
    pub jerk: f64,
}

/// A dynamics mode as selected by the Siemens-style `DYN*` commands: the G-code front end's
/// [`contour_gcode::command::Dynamics`], whose `ALL` order is the `[dynamics]` table's.
pub use contour_gcode::command::Dynamics as DynamicsMode;

/// The `[dynamics]` section: one set of factors per [`DynamicsMode`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dynamics {
    /// `DYNNORM` factors.
    pub norm: DynamicsFactors,
    /// `DYNPOS` factors.
    pub pos: DynamicsFactors,
    /// `DYNROUGH` factors.
    pub rough: DynamicsFactors,
    /// `DYNSEMIFIN` factors.
    pub semi_finish: DynamicsFactors,
    /// `DYNFINISH` factors.
    pub finish: DynamicsFactors,
}

impl Dynamics {
    /// The factors of one mode.
    pub fn factors(&self, mode: DynamicsMode) -> DynamicsFactors {
        match mode {
            DynamicsMode::Norm => self.norm,
            DynamicsMode::Pos => self.pos,
            DynamicsMode::Rough => self.rough,
            DynamicsMode::SemiFinish => self.semi_finish,
            DynamicsMode::Finish => self.finish,
        }
    }
}

impl Default for Dynamics {
    fn default() -> Self {
        let f = |acceleration, jerk| DynamicsFactors { acceleration, jerk };
        Dynamics {
            norm: f(1.0, 1.0),
            pos: f(1.0, 1.0),
            rough: f(1.0, 1.5),
            semi_finish: f(0.8, 0.6),
            finish: f(0.6, 0.3),
        }
    }
}

/// The `[gcode]` section.
#[derive(Debug, Clone, PartialEq)]
pub struct GcodeSettings {
    /// Centre-format arc radius tolerance, mm (LinuxCNC's `CENTER_ARC_RADIUS_TOLERANCE_MM`).
    pub arc_radius_tolerance_mm: f64,
    /// Directories searched, in order, for `name.ngc` when `o<name> call` names a subroutine
    /// the program does not define (LinuxCNC's `SUBROUTINE_PATH`). [`Machine::load`] makes
    /// relative entries relative to the machine file's directory.
    pub subroutine_path: Vec<PathBuf>,
    /// Most blocks run from loop and subroutine bodies before a program is stopped as one
    /// that never ends.
    pub max_replayed_blocks: u64,
}

/// Defaults of the built-in machine, shared by [`Machine::builtin`] and the loader.
pub(crate) mod defaults {
    use super::AxisLimits;

    /// Machine name when `name` is left out.
    pub const NAME: &str = "default";
    /// Interpolation period, µs.
    pub const PERIOD_US: u32 = 125;
    /// Lookahead depth, blocks.
    pub const LOOKAHEAD_BLOCKS: u32 = 1000;
    /// Path tolerance, mm.
    pub const PATH_MM: f64 = 0.01;
    /// Chord tolerance, mm.
    pub const CHORD_MM: f64 = 0.001;
    /// Limits of the linear axes X, Y, Z.
    pub const LINEAR_AXIS: AxisLimits = AxisLimits {
        max_velocity_mm_s: 500.0,
        max_acceleration_mm_s2: 5000.0,
        max_jerk_mm_s3: 100_000.0,
        max_rapid_mm_s: 500.0,
    };
}

impl Machine {
    /// The built-in machine used when no machine file is given: axes X, Y, Z at
    /// 500 mm/s, 5000 mm/s², 100000 mm/s³; period 125 µs; lookahead 1000 blocks;
    /// path tolerance 0.01 mm; chord tolerance 0.001 mm; the default dynamics table;
    /// zero work offsets; no tools; LinuxCNC's arc radius tolerance; the default servo
    /// parameters ([`ServoParams::default`]) on every axis.
    pub fn builtin() -> Machine {
        Machine {
            name: defaults::NAME.to_owned(),
            interpolator: Interpolator {
                period_us: defaults::PERIOD_US,
                lookahead_blocks: defaults::LOOKAHEAD_BLOCKS,
            },
            tolerance: Tolerance {
                path_mm: defaults::PATH_MM,
                chord_mm: defaults::CHORD_MM,
            },
            axes: Axes {
                x: defaults::LINEAR_AXIS,
                y: defaults::LINEAR_AXIS,
                z: defaults::LINEAR_AXIS,
                a: None,
                b: None,
                c: None,
            },
            dynamics: Dynamics::default(),
            work_offsets: [[0.0; AXES]; 6],
            tools: Vec::new(),
            gcode: GcodeSettings {
                arc_radius_tolerance_mm: DEFAULT_ARC_RADIUS_TOLERANCE_MM,
                subroutine_path: Vec::new(),
                max_replayed_blocks: DEFAULT_MAX_REPLAYED_BLOCKS,
            },
            servo: [ServoParams::default(); AXES],
            inputs: Vec::new(),
        }
    }

    /// The interpreter settings of this machine: work offsets, tools, arc and path tolerance,
    /// subroutine path and executed-blocks limit.
    pub fn interp_config(&self) -> InterpConfig {
        InterpConfig {
            work_offsets: self.work_offsets,
            tools: self.tools.clone(),
            arc_radius_tolerance_mm: self.gcode.arc_radius_tolerance_mm,
            path_tolerance_mm: self.tolerance.path_mm,
            subroutine_path: self
                .gcode
                .subroutine_path
                .iter()
                .map(|p| p.to_string_lossy().into_owned())
                .collect(),
            max_replayed_blocks: self.gcode.max_replayed_blocks,
            ..InterpConfig::default()
        }
    }
}

impl Default for Machine {
    /// Same as [`Machine::builtin`].
    fn default() -> Self {
        Machine::builtin()
    }
}
