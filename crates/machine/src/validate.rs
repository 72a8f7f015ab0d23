//! Ranges, defaults and cross-key rules: turns the raw file into a [`Machine`].

use std::collections::HashMap;

use contour_gcode::config::{
    AXES, DEFAULT_ARC_RADIUS_TOLERANCE_MM, DEFAULT_MAX_REPLAYED_BLOCKS, Tool,
};
use std::path::PathBuf;

use crate::machine::{
    Axes, AxisLimits, Dynamics, DynamicsFactors, DynamicsMode, GcodeSettings, Interpolator,
    Machine, Tolerance, defaults,
};
use crate::path::KeyPath;
use crate::raw::{
    RawAxes, RawAxis, RawDynamics, RawFactors, RawGcode, RawInterpolator, RawMachine, RawTolerance,
    RawTool, RawWorkOffsets,
};

/// Range of `interpolator.period_us`, µs.
const PERIOD_US: (i64, i64) = (50, 10_000);
/// Range of `interpolator.lookahead_blocks`.
const LOOKAHEAD_BLOCKS: (i64, i64) = (200, 10_000);
/// Upper bound of the tolerances, mm.
const MAX_TOLERANCE_MM: f64 = 10.0;
/// Upper bound of a dynamics factor.
const MAX_DYNAMICS_FACTOR: f64 = 10.0;
/// Range of `gcode.arc_radius_tolerance_mm`, mm (as LinuxCNC's INI allows).
const ARC_RADIUS_TOLERANCE_MM: (f64, f64) = (0.001, DEFAULT_ARC_RADIUS_TOLERANCE_MM);
/// Range of `gcode.max_replayed_blocks`.
const MAX_REPLAYED_BLOCKS: (i64, i64) = (1, 1_000_000_000_000);
/// Longest machine name.
const MAX_NAME_LEN: usize = 64;

/// A rule broken by a value, at `path`.
#[derive(Debug)]
pub(crate) struct Problem {
    /// Where the value is (or, for a missing key, where it belongs).
    pub path: KeyPath,
    /// What is wrong with it.
    pub detail: String,
}

type Result<T> = std::result::Result<T, Problem>;

pub(crate) fn problem(path: &KeyPath, detail: impl Into<String>) -> Problem {
    Problem {
        path: path.clone(),
        detail: detail.into(),
    }
}

/// Applies defaults and checks every rule; the first broken rule is returned.
pub(crate) fn machine(raw: RawMachine) -> Result<Machine> {
    let root = KeyPath::root();
    Ok(Machine {
        name: name(&root.key("name"), raw.name)?,
        interpolator: interpolator(
            &root.key("interpolator"),
            raw.interpolator.unwrap_or_default(),
        )?,
        tolerance: tolerance(&root.key("tolerance"), raw.tolerance.unwrap_or_default())?,
        axes: axes(&root.key("axes"), raw.axes.unwrap_or_default())?,
        dynamics: dynamics(&root.key("dynamics"), raw.dynamics.unwrap_or_default())?,
        work_offsets: work_offsets(
            &root.key("work_offsets"),
            raw.work_offsets.unwrap_or_default(),
        )?,
        tools: tools(&root.key("tools"), raw.tools.unwrap_or_default())?,
        gcode: gcode(&root.key("gcode"), raw.gcode.unwrap_or_default())?,
        servo: crate::servo::servo(&root.key("servo"), raw.servo.unwrap_or_default())?,
        inputs: crate::io::inputs(&root.key("io"), raw.io.unwrap_or_default())?,
    })
}

fn name(path: &KeyPath, name: Option<String>) -> Result<String> {
    let Some(name) = name else {
        return Ok(defaults::NAME.to_owned());
    };
    let valid_chars = name
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    if name.is_empty() || name.len() > MAX_NAME_LEN || !valid_chars {
        return Err(problem(
            path,
            format!(
                "must be 1 to {MAX_NAME_LEN} ASCII letters, digits, '-' or '_' \
                 (it is used in IPC service names), got {name:?}"
            ),
        ));
    }
    Ok(name)
}

fn interpolator(path: &KeyPath, raw: RawInterpolator) -> Result<Interpolator> {
    Ok(Interpolator {
        period_us: integer(
            &path.key("period_us"),
            raw.period_us,
            defaults::PERIOD_US,
            PERIOD_US,
        )?,
        lookahead_blocks: integer(
            &path.key("lookahead_blocks"),
            raw.lookahead_blocks,
            defaults::LOOKAHEAD_BLOCKS,
            LOOKAHEAD_BLOCKS,
        )?,
    })
}

fn tolerance(path: &KeyPath, raw: RawTolerance) -> Result<Tolerance> {
    let check = |key: &str, value: Option<f64>, default: f64| {
        bounded(&path.key(key), value.unwrap_or(default), MAX_TOLERANCE_MM)
    };
    Ok(Tolerance {
        path_mm: check("path_mm", raw.path_mm, defaults::PATH_MM)?,
        chord_mm: check("chord_mm", raw.chord_mm, defaults::CHORD_MM)?,
    })
}

/// Axes; X, Y and Z take the built-in limits when their table (or a key in it) is left out.
fn axes(path: &KeyPath, raw: RawAxes) -> Result<Axes> {
    let linear = |key: &str, raw: Option<RawAxis>| {
        axis(
            &path.key(key),
            raw.unwrap_or_default(),
            Some(&defaults::LINEAR_AXIS),
        )
    };
    let rotary = |key: &str, raw: Option<RawAxis>| {
        raw.map(|raw| axis(&path.key(key), raw, None)).transpose()
    };
    Ok(Axes {
        x: linear("x", raw.x)?,
        y: linear("y", raw.y)?,
        z: linear("z", raw.z)?,
        a: rotary("a", raw.a)?,
        b: rotary("b", raw.b)?,
        c: rotary("c", raw.c)?,
    })
}

/// One axis; rotary axes have no `default` and must give all three limits.
fn axis(path: &KeyPath, raw: RawAxis, default: Option<&AxisLimits>) -> Result<AxisLimits> {
    let limit = |key: &str, value: Option<f64>, default: Option<f64>| {
        let path = path.key(key);
        match value.or(default) {
            Some(v) => positive(&path, v),
            None => Err(problem(
                &path,
                "required for a rotary axis (there is no default in degrees)",
            )),
        }
    };
    let max_velocity_mm_s = limit(
        "max_velocity_mm_s",
        raw.max_velocity_mm_s,
        default.map(|d| d.max_velocity_mm_s),
    )?;
    let max_acceleration_mm_s2 = limit(
        "max_acceleration_mm_s2",
        raw.max_acceleration_mm_s2,
        default.map(|d| d.max_acceleration_mm_s2),
    )?;
    let max_jerk_mm_s3 = limit(
        "max_jerk_mm_s3",
        raw.max_jerk_mm_s3,
        default.map(|d| d.max_jerk_mm_s3),
    )?;
    let max_rapid_mm_s = limit(
        "max_rapid_mm_s",
        raw.max_rapid_mm_s,
        Some(max_velocity_mm_s),
    )?;
    if max_rapid_mm_s > max_velocity_mm_s {
        return Err(problem(
            &path.key("max_rapid_mm_s"),
            format!(
                "must not exceed max_velocity_mm_s ({max_velocity_mm_s}), got {max_rapid_mm_s}"
            ),
        ));
    }
    Ok(AxisLimits {
        max_velocity_mm_s,
        max_acceleration_mm_s2,
        max_jerk_mm_s3,
        max_rapid_mm_s,
    })
}

fn dynamics(path: &KeyPath, raw: RawDynamics) -> Result<Dynamics> {
    let defaults = Dynamics::default();
    let mode = |mode: DynamicsMode, raw: Option<RawFactors>| {
        factors(
            &path.key(mode.name()),
            raw.unwrap_or_default(),
            defaults.factors(mode),
        )
    };
    Ok(Dynamics {
        norm: mode(DynamicsMode::Norm, raw.norm)?,
        pos: mode(DynamicsMode::Pos, raw.pos)?,
        rough: mode(DynamicsMode::Rough, raw.rough)?,
        semi_finish: mode(DynamicsMode::SemiFinish, raw.semi_finish)?,
        finish: mode(DynamicsMode::Finish, raw.finish)?,
    })
}

fn factors(path: &KeyPath, raw: RawFactors, default: DynamicsFactors) -> Result<DynamicsFactors> {
    Ok(DynamicsFactors {
        acceleration: bounded(
            &path.key("acceleration"),
            raw.acceleration.unwrap_or(default.acceleration),
            MAX_DYNAMICS_FACTOR,
        )?,
        jerk: bounded(
            &path.key("jerk"),
            raw.jerk.unwrap_or(default.jerk),
            MAX_DYNAMICS_FACTOR,
        )?,
    })
}

fn work_offsets(path: &KeyPath, raw: RawWorkOffsets) -> Result<[[f64; AXES]; 6]> {
    let entries = [raw.g54, raw.g55, raw.g56, raw.g57, raw.g58, raw.g59];
    let mut offsets = [[0.0; AXES]; 6];
    for (i, (entry, offset)) in entries.into_iter().zip(&mut offsets).enumerate() {
        let Some(values) = entry else { continue };
        let path = path.key(&format!("g{}", 54 + i));
        if !(3..=AXES).contains(&values.len()) {
            return Err(problem(
                &path,
                format!(
                    "must be an array of 3 to {AXES} numbers (x, y, z[, a, b, c]), got {} numbers",
                    values.len()
                ),
            ));
        }
        for (j, (value, slot)) in values.into_iter().zip(offset.iter_mut()).enumerate() {
            *slot = finite(&path.index(j), value)?;
        }
    }
    Ok(offsets)
}

fn tools(path: &KeyPath, raw: Vec<RawTool>) -> Result<Vec<Tool>> {
    let mut first_index: HashMap<u32, usize> = HashMap::new();
    let mut tools = Vec::with_capacity(raw.len());
    for (i, raw) in raw.into_iter().enumerate() {
        let path = path.index(i);
        let number_path = path.key("number");
        let Some(number) = raw.number else {
            return Err(problem(&number_path, "required: every tool needs a number"));
        };
        let number = u32::try_from(number)
            .ok()
            .filter(|n| *n >= 1)
            .ok_or_else(|| {
                problem(
                    &number_path,
                    format!("must be an integer in [1, {}], got {number}", u32::MAX),
                )
            })?;
        if let Some(previous) = first_index.insert(number, i) {
            return Err(problem(
                &number_path,
                format!("duplicate tool number {number} (already used by tools[{previous}])"),
            ));
        }
        let diameter_mm = finite(&path.key("diameter_mm"), raw.diameter_mm.unwrap_or(0.0))?;
        if diameter_mm < 0.0 {
            return Err(problem(
                &path.key("diameter_mm"),
                format!("must be a finite number >= 0, got {diameter_mm}"),
            ));
        }
        tools.push(Tool {
            number,
            length_mm: finite(&path.key("length_mm"), raw.length_mm.unwrap_or(0.0))?,
            diameter_mm,
        });
    }
    Ok(tools)
}

fn gcode(path: &KeyPath, raw: RawGcode) -> Result<GcodeSettings> {
    let arc_path = path.key("arc_radius_tolerance_mm");
    let value = raw
        .arc_radius_tolerance_mm
        .unwrap_or(DEFAULT_ARC_RADIUS_TOLERANCE_MM);
    let (lo, hi) = ARC_RADIUS_TOLERANCE_MM;
    if !(lo..=hi).contains(&value) {
        return Err(problem(
            &arc_path,
            format!("must be a number in [{lo}, {hi}] mm, got {value}"),
        ));
    }
    let dirs = raw.subroutine_path.unwrap_or_default();
    if dirs.iter().any(|d| d.trim().is_empty()) {
        return Err(problem(
            &path.key("subroutine_path"),
            "entries must be directory names, not empty strings",
        ));
    }
    let limit_path = path.key("max_replayed_blocks");
    let max_replayed_blocks = match raw.max_replayed_blocks {
        None => DEFAULT_MAX_REPLAYED_BLOCKS,
        Some(n) if (MAX_REPLAYED_BLOCKS.0..=MAX_REPLAYED_BLOCKS.1).contains(&n) => n as u64,
        Some(n) => {
            let (lo, hi) = MAX_REPLAYED_BLOCKS;
            return Err(problem(
                &limit_path,
                format!("must be an integer in [{lo}, {hi}], got {n}"),
            ));
        }
    };
    Ok(GcodeSettings {
        arc_radius_tolerance_mm: value,
        subroutine_path: dirs.into_iter().map(PathBuf::from).collect(),
        max_replayed_blocks,
    })
}

fn integer(path: &KeyPath, value: Option<i64>, default: u32, (lo, hi): (i64, i64)) -> Result<u32> {
    let Some(value) = value else {
        return Ok(default);
    };
    if !(lo..=hi).contains(&value) {
        return Err(problem(
            path,
            format!("must be an integer in [{lo}, {hi}], got {value}"),
        ));
    }
    // In range, so it fits.
    Ok(value as u32)
}

fn finite(path: &KeyPath, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(problem(
            path,
            format!("must be a finite number, got {value}"),
        ))
    }
}

fn positive(path: &KeyPath, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(problem(
            path,
            format!("must be a positive finite number, got {value}"),
        ))
    }
}

/// A value in (0, `max`].
fn bounded(path: &KeyPath, value: f64, max: f64) -> Result<f64> {
    if value > 0.0 && value <= max {
        Ok(value)
    } else {
        Err(problem(
            path,
            format!("must be a number in (0, {max}], got {value}"),
        ))
    }
}
