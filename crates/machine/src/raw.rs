//! The file schema as serde sees it: every key optional, unknown keys rejected.
//!
//! Types and key names are checked here; ranges, defaults and cross-key rules are
//! applied afterwards by [`crate::validate`].

use serde::Deserialize;

/// The whole file.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMachine {
    pub name: Option<String>,
    pub interpolator: Option<RawInterpolator>,
    pub tolerance: Option<RawTolerance>,
    pub axes: Option<RawAxes>,
    pub dynamics: Option<RawDynamics>,
    pub work_offsets: Option<RawWorkOffsets>,
    pub tools: Option<Vec<RawTool>>,
    pub gcode: Option<RawGcode>,
    pub servo: Option<RawServo>,
    pub io: Option<crate::io::RawIo>,
}

/// `[interpolator]`; integers are read as `i64` so that range errors can show the value.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawInterpolator {
    pub period_us: Option<i64>,
    pub lookahead_blocks: Option<i64>,
}

/// `[tolerance]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawTolerance {
    pub path_mm: Option<f64>,
    pub chord_mm: Option<f64>,
}

/// `[axes]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawAxes {
    pub x: Option<RawAxis>,
    pub y: Option<RawAxis>,
    pub z: Option<RawAxis>,
    pub a: Option<RawAxis>,
    pub b: Option<RawAxis>,
    pub c: Option<RawAxis>,
}

/// `[axes.<name>]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawAxis {
    pub max_velocity_mm_s: Option<f64>,
    pub max_acceleration_mm_s2: Option<f64>,
    pub max_jerk_mm_s3: Option<f64>,
    pub max_rapid_mm_s: Option<f64>,
}

/// `[dynamics]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDynamics {
    #[serde(rename = "DYNNORM")]
    pub norm: Option<RawFactors>,
    #[serde(rename = "DYNPOS")]
    pub pos: Option<RawFactors>,
    #[serde(rename = "DYNROUGH")]
    pub rough: Option<RawFactors>,
    #[serde(rename = "DYNSEMIFIN")]
    pub semi_finish: Option<RawFactors>,
    #[serde(rename = "DYNFINISH")]
    pub finish: Option<RawFactors>,
}

/// One dynamics mode.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawFactors {
    pub acceleration: Option<f64>,
    pub jerk: Option<f64>,
}

/// `[work_offsets]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawWorkOffsets {
    pub g54: Option<Vec<f64>>,
    pub g55: Option<Vec<f64>>,
    pub g56: Option<Vec<f64>>,
    pub g57: Option<Vec<f64>>,
    pub g58: Option<Vec<f64>>,
    pub g59: Option<Vec<f64>>,
}

/// One `[[tools]]` entry.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawTool {
    pub number: Option<i64>,
    pub length_mm: Option<f64>,
    pub diameter_mm: Option<f64>,
}

/// `[gcode]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawGcode {
    pub arc_radius_tolerance_mm: Option<f64>,
    pub subroutine_path: Option<Vec<String>>,
    pub max_replayed_blocks: Option<i64>,
}

/// The servo keys of `[servo]` and of `[servo.<axis>]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawServoParams {
    pub kp_per_s: Option<f64>,
    pub kv_rad_s: Option<f64>,
    pub ti_s: Option<f64>,
    pub inertia_kg: Option<f64>,
    pub viscous_n_s_per_m: Option<f64>,
    pub coulomb_n: Option<f64>,
    pub force_limit_n: Option<f64>,
}

/// `[servo]`: the keys for every axis, and per-axis overrides (serde's `flatten` does not
/// work with `deny_unknown_fields`, hence the repeated keys).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawServo {
    pub kp_per_s: Option<f64>,
    pub kv_rad_s: Option<f64>,
    pub ti_s: Option<f64>,
    pub inertia_kg: Option<f64>,
    pub viscous_n_s_per_m: Option<f64>,
    pub coulomb_n: Option<f64>,
    pub force_limit_n: Option<f64>,
    pub x: Option<RawServoParams>,
    pub y: Option<RawServoParams>,
    pub z: Option<RawServoParams>,
    pub a: Option<RawServoParams>,
    pub b: Option<RawServoParams>,
    pub c: Option<RawServoParams>,
}
