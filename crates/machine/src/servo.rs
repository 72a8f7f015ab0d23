//! The `[servo]` section: parameters of the simulated servo drives (`contour axis-sim`).
//!
//! ```toml
//! [servo]              # every axis; each key optional (defaults below)
//! kp_per_s = 60
//! kv_rad_s = 600
//!
//! [servo.z]            # overrides for one axis (x, y, z, a, b, c), on top of [servo]
//! inertia_kg = 80
//! ```

use contour_gcode::config::AXES;

use crate::path::KeyPath;
use crate::raw::{RawServo, RawServoParams};
use crate::validate::{Problem, problem};

/// Parameters of the simulated servo of one axis, as `contour axis-sim` runs it.
///
/// The model: a P position loop with velocity feed-forward, a PI velocity loop with
/// acceleration feed-forward, on a mass with viscous and Coulomb friction:
///
/// ```text
/// v_cmd = v_ref + kp · (p_ref − p)
/// F     = m · (kv · (v_cmd − v) + kv / ti · ∫(v_cmd − v) dt + a_ref),  |F| ≤ force_limit
/// m · dv/dt = F − b · v − fc · sign(v)
/// ```
///
/// Rotary axes take the same numbers with degrees in place of millimetres. In the file each
/// key is optional: `[servo]` sets a value for every axis, `[servo.<axis>]` overrides it for
/// one axis (an override for an axis the machine does not have is accepted and unused).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoParams {
    /// `kp_per_s`: position loop gain, 1/s, in (0, 10 000]. Default 60.
    pub kp_per_s: f64,
    /// `kv_rad_s`: velocity loop gain (bandwidth), rad/s, in (0, 100 000]. Default 600.
    pub kv_rad_s: f64,
    /// `ti_s`: velocity loop integral time, s, in (0, 100]. Default 0.005.
    pub ti_s: f64,
    /// `inertia_kg`: moved mass, kg (the controller assumes the same), in (0, 1 000 000].
    /// Default 50.
    pub inertia_kg: f64,
    /// `viscous_n_s_per_m`: viscous friction, N·s/m, in [0, 1e9]. Default 100.
    pub viscous_n_s_per_m: f64,
    /// `coulomb_n`: Coulomb (dry) friction, N, in [0, 1e9]. Default 20.
    pub coulomb_n: f64,
    /// `force_limit_n`: largest drive force, N, in (0, 1e12]. Default 10 000.
    pub force_limit_n: f64,
}

impl Default for ServoParams {
    fn default() -> Self {
        ServoParams {
            kp_per_s: 60.0,
            kv_rad_s: 600.0,
            ti_s: 0.005,
            inertia_kg: 50.0,
            viscous_n_s_per_m: 100.0,
            coulomb_n: 20.0,
            force_limit_n: 10_000.0,
        }
    }
}

/// The axis names of the `[servo.<axis>]` tables, in setpoint order.
pub(crate) const AXIS_NAMES: [&str; AXES] = ["x", "y", "z", "a", "b", "c"];

/// Whether a value may be zero, and its upper bound.
struct Range {
    zero_allowed: bool,
    max: f64,
}

const fn range(zero_allowed: bool, max: f64) -> Range {
    Range { zero_allowed, max }
}

/// The keys of a servo table, with their ranges, in file order.
pub(crate) const KEYS: [&str; 7] = [
    "kp_per_s",
    "kv_rad_s",
    "ti_s",
    "inertia_kg",
    "viscous_n_s_per_m",
    "coulomb_n",
    "force_limit_n",
];
const RANGES: [Range; 7] = [
    range(false, 1e4),
    range(false, 1e5),
    range(false, 100.0),
    range(false, 1e6),
    range(true, 1e9),
    range(true, 1e9),
    range(false, 1e12),
];

impl ServoParams {
    /// The values in [`KEYS`] order.
    pub(crate) fn values(&self) -> [f64; 7] {
        [
            self.kp_per_s,
            self.kv_rad_s,
            self.ti_s,
            self.inertia_kg,
            self.viscous_n_s_per_m,
            self.coulomb_n,
            self.force_limit_n,
        ]
    }

    fn from_values(v: [f64; 7]) -> ServoParams {
        ServoParams {
            kp_per_s: v[0],
            kv_rad_s: v[1],
            ti_s: v[2],
            inertia_kg: v[3],
            viscous_n_s_per_m: v[4],
            coulomb_n: v[5],
            force_limit_n: v[6],
        }
    }
}

impl RawServoParams {
    fn values(&self) -> [Option<f64>; 7] {
        [
            self.kp_per_s,
            self.kv_rad_s,
            self.ti_s,
            self.inertia_kg,
            self.viscous_n_s_per_m,
            self.coulomb_n,
            self.force_limit_n,
        ]
    }
}

/// `base` with the keys given in `raw` replaced, each checked against its range.
fn apply(path: &KeyPath, raw: &RawServoParams, base: ServoParams) -> Result<ServoParams, Problem> {
    let mut values = base.values();
    for (((slot, value), key), r) in values.iter_mut().zip(raw.values()).zip(KEYS).zip(&RANGES) {
        let Some(v) = value else { continue };
        let low_ok = if r.zero_allowed { v >= 0.0 } else { v > 0.0 };
        if !(low_ok && v <= r.max) {
            let open = if r.zero_allowed { '[' } else { '(' };
            return Err(problem(
                &path.key(key),
                format!("must be a number in {open}0, {}], got {v}", r.max),
            ));
        }
        *slot = v;
    }
    Ok(ServoParams::from_values(values))
}

/// The servo parameters of every axis slot (X, Y, Z, A, B, C) from the `[servo]` section.
pub(crate) fn servo(path: &KeyPath, raw: RawServo) -> Result<[ServoParams; AXES], Problem> {
    let all = RawServoParams {
        kp_per_s: raw.kp_per_s,
        kv_rad_s: raw.kv_rad_s,
        ti_s: raw.ti_s,
        inertia_kg: raw.inertia_kg,
        viscous_n_s_per_m: raw.viscous_n_s_per_m,
        coulomb_n: raw.coulomb_n,
        force_limit_n: raw.force_limit_n,
    };
    let base = apply(path, &all, ServoParams::default())?;
    let per_axis = [raw.x, raw.y, raw.z, raw.a, raw.b, raw.c];
    let mut out = [base; AXES];
    for ((slot, axis), name) in out.iter_mut().zip(per_axis).zip(AXIS_NAMES) {
        if let Some(axis) = axis {
            *slot = apply(&path.key(name), &axis, base)?;
        }
    }
    Ok(out)
}
