//! Random valid machines survive `to_toml_string` / `from_toml_str` unchanged.

use std::collections::BTreeMap;

use contour_gcode::config::{AXES, DEFAULT_ARC_RADIUS_TOLERANCE_MM};
use contour_machine::{
    Axes, AxisLimits, Dynamics, DynamicsFactors, GcodeSettings, Interpolator, Machine, ServoParams,
    Tolerance, Tool,
};
use proptest::prelude::*;

fn positive() -> impl Strategy<Value = f64> {
    prop_oneof![1e-6..1e7_f64, (1u32..100_000).prop_map(f64::from)]
}

fn axis() -> impl Strategy<Value = AxisLimits> {
    (positive(), positive(), positive(), 0.001..=1.0_f64).prop_map(|(v, a, j, rapid)| AxisLimits {
        max_velocity_mm_s: v,
        max_acceleration_mm_s2: a,
        max_jerk_mm_s3: j,
        max_rapid_mm_s: (v * rapid).min(v),
    })
}

fn factors() -> impl Strategy<Value = DynamicsFactors> {
    (1e-3..=10.0_f64, 1e-3..=10.0_f64)
        .prop_map(|(acceleration, jerk)| DynamicsFactors { acceleration, jerk })
}

fn offset() -> impl Strategy<Value = [f64; AXES]> {
    (
        prop::array::uniform3(-2000.0..2000.0_f64),
        prop::bool::ANY,
        prop::array::uniform3(-360.0..360.0_f64),
    )
        .prop_map(|(xyz, rotary, abc)| {
            let mut o = [0.0; AXES];
            o[..3].copy_from_slice(&xyz);
            if rotary {
                o[3..].copy_from_slice(&abc);
            }
            o
        })
}

fn tools() -> impl Strategy<Value = Vec<Tool>> {
    prop::collection::btree_map(1u32..=u32::MAX, (-200.0..200.0_f64, 0.0..50.0_f64), 0..6).prop_map(
        |map: BTreeMap<u32, (f64, f64)>| {
            map.into_iter()
                .map(|(number, (length_mm, diameter_mm))| Tool {
                    number,
                    length_mm,
                    diameter_mm,
                })
                .collect()
        },
    )
}

fn servo_params() -> impl Strategy<Value = ServoParams> {
    (
        (
            1e-3..=1e4_f64,
            1e-3..=1e5_f64,
            1e-6..=100.0_f64,
            1e-3..=1e6_f64,
        ),
        (0.0..=1e9_f64, 0.0..=1e9_f64, 1e-3..=1e12_f64),
    )
        .prop_map(|((kp, kv, ti, m), (b, fc, f))| ServoParams {
            kp_per_s: kp,
            kv_rad_s: kv,
            ti_s: ti,
            inertia_kg: m,
            viscous_n_s_per_m: b,
            coulomb_n: fc,
            force_limit_n: f,
        })
}

/// The parameters of every axis: a common set, some axes with their own.
fn servo() -> impl Strategy<Value = [ServoParams; AXES]> {
    (
        servo_params(),
        prop::array::uniform6(prop::option::of(servo_params())),
    )
        .prop_map(|(base, own)| own.map(|p| p.unwrap_or(base)))
}

fn machine() -> impl Strategy<Value = Machine> {
    (
        "[A-Za-z0-9_-]{1,64}",
        (50u32..=10_000, 200u32..=10_000),
        (1e-6..=10.0_f64, 1e-6..=10.0_f64),
        (axis(), axis(), axis()),
        (
            prop::option::of(axis()),
            prop::option::of(axis()),
            prop::option::of(axis()),
        ),
        (factors(), factors(), factors(), factors(), factors()),
        prop::array::uniform6(offset()),
        tools(),
        (
            0.001..=DEFAULT_ARC_RADIUS_TOLERANCE_MM,
            prop::collection::vec("[A-Za-z0-9_ ./\\\\\"-]{1,20}", 0..3),
            1u64..=1_000_000_000_000,
        ),
        servo(),
    )
        .prop_map(
            |(
                name,
                (period_us, lookahead_blocks),
                (path_mm, chord_mm),
                (x, y, z),
                (a, b, c),
                d,
                work_offsets,
                tools,
                (arc, dirs, max_replayed_blocks),
                servo,
            )| {
                Machine {
                    name,
                    interpolator: Interpolator {
                        period_us,
                        lookahead_blocks,
                    },
                    tolerance: Tolerance { path_mm, chord_mm },
                    axes: Axes { x, y, z, a, b, c },
                    dynamics: Dynamics {
                        norm: d.0,
                        pos: d.1,
                        rough: d.2,
                        semi_finish: d.3,
                        finish: d.4,
                    },
                    work_offsets,
                    tools,
                    gcode: GcodeSettings {
                        arc_radius_tolerance_mm: arc,
                        subroutine_path: dirs
                            .into_iter()
                            .filter(|d: &String| !d.trim().is_empty())
                            .map(std::path::PathBuf::from)
                            .collect(),
                        max_replayed_blocks,
                    },
                    servo,
                    inputs: vec![
                        contour_machine::SimulatedInput {
                            input: contour_gcode::command::Input::Digital(3),
                            value: 0.0,
                            change: Some((0.5, 1.0)),
                        },
                        contour_machine::SimulatedInput {
                            input: contour_gcode::command::Input::Analog(0),
                            value: 2.5,
                            change: None,
                        },
                    ],
                }
            },
        )
}

proptest! {
    #[test]
    fn random_machines_round_trip(m in machine()) {
        let text = m.to_toml_string();
        let back = Machine::from_toml_str(&text, "random.toml");
        prop_assert!(back.is_ok(), "{}\n{}", back.unwrap_err(), text);
        prop_assert_eq!(back.unwrap(), m);
    }
}
