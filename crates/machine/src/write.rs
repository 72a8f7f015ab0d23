//! Writing a machine back to TOML.

use std::fmt::Write;

use crate::machine::{DynamicsMode, Machine};
use crate::servo::{AXIS_NAMES, KEYS, ServoParams};

impl Machine {
    /// A complete machine file with every key written out, which
    /// [`Machine::from_toml_str`] loads back equal to `self` (for a valid machine).
    ///
    /// Numbers are written in Rust's shortest round-trip form, so values survive exactly.
    /// Work offsets are written with 3 values when A, B and C are zero, else with 6.
    pub fn to_toml_string(&self) -> String {
        let mut out = String::new();
        self.write_toml(&mut out)
            .expect("writing to a String cannot fail");
        out
    }

    fn write_toml(&self, out: &mut String) -> std::fmt::Result {
        writeln!(out, "name = {}", toml::Value::String(self.name.clone()))?;

        writeln!(out, "\n[interpolator]")?;
        writeln!(out, "period_us = {}", self.interpolator.period_us)?;
        writeln!(
            out,
            "lookahead_blocks = {}",
            self.interpolator.lookahead_blocks
        )?;

        writeln!(out, "\n[tolerance]")?;
        writeln!(out, "path_mm = {}", num(self.tolerance.path_mm))?;
        writeln!(out, "chord_mm = {}", num(self.tolerance.chord_mm))?;

        for (name, limits) in self.axes.iter() {
            writeln!(out, "\n[axes.{name}]")?;
            writeln!(out, "max_velocity_mm_s = {}", num(limits.max_velocity_mm_s))?;
            writeln!(
                out,
                "max_acceleration_mm_s2 = {}",
                num(limits.max_acceleration_mm_s2)
            )?;
            writeln!(out, "max_jerk_mm_s3 = {}", num(limits.max_jerk_mm_s3))?;
            writeln!(out, "max_rapid_mm_s = {}", num(limits.max_rapid_mm_s))?;
        }

        writeln!(out, "\n[dynamics]")?;
        for mode in DynamicsMode::ALL {
            let f = self.dynamics.factors(mode);
            writeln!(
                out,
                "{} = {{ acceleration = {}, jerk = {} }}",
                mode.name(),
                num(f.acceleration),
                num(f.jerk)
            )?;
        }

        writeln!(out, "\n[work_offsets]")?;
        for (i, offset) in self.work_offsets.iter().enumerate() {
            let len = if offset[3..].iter().all(|v| *v == 0.0) {
                3
            } else {
                offset.len()
            };
            let values: Vec<String> = offset[..len].iter().map(|v| num(*v)).collect();
            writeln!(out, "g{} = [{}]", 54 + i, values.join(", "))?;
        }

        for tool in &self.tools {
            writeln!(out, "\n[[tools]]")?;
            writeln!(out, "number = {}", tool.number)?;
            writeln!(out, "length_mm = {}", num(tool.length_mm))?;
            writeln!(out, "diameter_mm = {}", num(tool.diameter_mm))?;
        }

        writeln!(out, "\n[gcode]")?;
        writeln!(
            out,
            "arc_radius_tolerance_mm = {}",
            num(self.gcode.arc_radius_tolerance_mm)
        )?;
        let dirs: Vec<String> = self
            .gcode
            .subroutine_path
            .iter()
            .map(|p| toml::Value::String(p.to_string_lossy().into_owned()).to_string())
            .collect();
        writeln!(out, "subroutine_path = [{}]", dirs.join(", "))?;
        writeln!(
            out,
            "max_replayed_blocks = {}",
            self.gcode.max_replayed_blocks
        )?;

        // X's parameters for every axis, then a full table for each axis that differs.
        let base = self.servo[0];
        writeln!(out, "\n[servo]")?;
        write_servo(out, &base)?;
        for (name, params) in AXIS_NAMES.iter().zip(&self.servo).skip(1) {
            if *params != base {
                writeln!(out, "\n[servo.{name}]")?;
                write_servo(out, params)?;
            }
        }
        crate::io::write(out, &self.inputs)
    }
}

fn write_servo(out: &mut String, params: &ServoParams) -> std::fmt::Result {
    for (key, value) in KEYS.iter().zip(params.values()) {
        writeln!(out, "{key} = {}", num(value))?;
    }
    Ok(())
}

/// A float as a TOML float that parses back to the same value (`500.0`, `1e-7`).
fn num(value: f64) -> String {
    format!("{value:?}")
}
