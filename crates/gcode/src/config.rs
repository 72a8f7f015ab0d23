//! What the interpreter needs to know about the machine: work offsets, tools, tolerances.
//!
//! The `contour-machine` crate fills this from the machine TOML file; embedders may build it
//! directly. All lengths are in millimetres.

use alloc::string::String;
use alloc::vec::Vec;

/// Number of axes the interpreter tracks: X, Y, Z, A, B, C.
pub const AXES: usize = 6;

/// One entry of the tool table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tool {
    /// Tool number as programmed with `T` and selected for offsets with `H`.
    pub number: u32,
    /// Tool length offset applied along Z by `G43 H<number>`, mm.
    pub length_mm: f64,
    /// Cutter diameter, mm: cutter radius compensation (G41/G42 D) offsets by half of it.
    pub diameter_mm: f64,
}

/// Interpreter settings taken from the machine description.
#[derive(Debug, Clone, PartialEq)]
pub struct InterpConfig {
    /// Work offsets G54..G59 (index 0 = G54), per axis, mm (degrees for A/B/C).
    pub work_offsets: [[f64; AXES]; 6],
    /// The tool table.
    pub tools: Vec<Tool>,
    /// Centre-format arc radius tolerance `T_abs`, mm (LinuxCNC default 0.028284).
    pub arc_radius_tolerance_mm: f64,
    /// Default blend tolerance for G64 without P, mm.
    pub path_tolerance_mm: f64,
    /// Directories searched, in order, for `name.ngc` when `o<name> call` names a subroutine
    /// the program does not define (LinuxCNC's `SUBROUTINE_PATH`).
    pub subroutine_path: Vec<String>,
    /// Most blocks run from kept lines (loop and subroutine bodies, replays); beyond, the
    /// program stops with a `flow-limit` error, so that a loop that never ends cannot hang a
    /// check.
    pub max_replayed_blocks: u64,
    /// Most bytes of source lines kept for subroutine and loop bodies (besides the first MiB
    /// of the main program, kept for an M99 restart); beyond, the program stops with a
    /// `flow-limit` error.
    pub max_kept_bytes: usize,
}

impl Default for InterpConfig {
    fn default() -> Self {
        InterpConfig {
            work_offsets: [[0.0; AXES]; 6],
            tools: Vec::new(),
            arc_radius_tolerance_mm: DEFAULT_ARC_RADIUS_TOLERANCE_MM,
            path_tolerance_mm: 0.01,
            subroutine_path: Vec::new(),
            max_replayed_blocks: DEFAULT_MAX_REPLAYED_BLOCKS,
            max_kept_bytes: DEFAULT_MAX_KEPT_BYTES,
        }
    }
}

/// LinuxCNC's default centre-format arc tolerance, `2 * 0.01 * sqrt(2)` mm.
pub const DEFAULT_ARC_RADIUS_TOLERANCE_MM: f64 = 0.028_284_271_247_461_9;

/// Default of [`InterpConfig::max_replayed_blocks`]: ten million blocks (seconds of work).
pub const DEFAULT_MAX_REPLAYED_BLOCKS: u64 = 10_000_000;

/// Default of [`InterpConfig::max_kept_bytes`]: 64 MiB.
pub const DEFAULT_MAX_KEPT_BYTES: usize = 64 << 20;
