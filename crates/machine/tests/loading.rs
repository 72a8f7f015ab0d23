//! Defaults, the checked-in sample machines, round trips and the interpreter conversion.

use std::path::PathBuf;

use contour_gcode::config::{DEFAULT_ARC_RADIUS_TOLERANCE_MM, InterpConfig};
use contour_machine::{AxisLimits, DynamicsMode, Machine, ServoParams, Tool};

fn sample(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../gcode-samples/machines")
        .join(name)
}

#[test]
fn builtin_values() {
    let m = Machine::builtin();
    assert_eq!(m, Machine::default());
    assert_eq!(m.name, "default");
    assert_eq!(m.interpolator.period_us, 125);
    assert_eq!(m.interpolator.lookahead_blocks, 1000);
    assert_eq!(m.tolerance.path_mm, 0.01);
    assert_eq!(m.tolerance.chord_mm, 0.001);
    let linear = AxisLimits {
        max_velocity_mm_s: 500.0,
        max_acceleration_mm_s2: 5000.0,
        max_jerk_mm_s3: 100_000.0,
        max_rapid_mm_s: 500.0,
    };
    let axes: Vec<_> = m.axes.iter().collect();
    assert_eq!(axes, [("x", &linear), ("y", &linear), ("z", &linear)]);
    let factors: Vec<(f64, f64)> = DynamicsMode::ALL
        .iter()
        .map(|mode| m.dynamics.factors(*mode))
        .map(|f| (f.acceleration, f.jerk))
        .collect();
    assert_eq!(
        factors,
        [(1.0, 1.0), (1.0, 1.0), (1.0, 1.5), (0.8, 0.6), (0.6, 0.3)]
    );
    assert_eq!(m.work_offsets, [[0.0; 6]; 6]);
    assert!(m.tools.is_empty());
    assert_eq!(
        m.gcode.arc_radius_tolerance_mm,
        DEFAULT_ARC_RADIUS_TOLERANCE_MM
    );
}

#[test]
fn empty_file_is_the_builtin_machine() {
    assert_eq!(
        Machine::from_toml_str("", "empty.toml").unwrap(),
        Machine::builtin()
    );
    assert_eq!(
        Machine::from_toml_str("# only a comment\n", "c.toml").unwrap(),
        Machine::builtin()
    );
}

#[test]
fn empty_sections_take_defaults() {
    let text = "[interpolator]\n[tolerance]\n[axes]\n[dynamics]\n[work_offsets]\n[gcode]\n";
    assert_eq!(
        Machine::from_toml_str(text, "m").unwrap(),
        Machine::builtin()
    );
}

#[test]
fn missing_keys_and_axes_take_defaults() {
    let text = "\
[axes.x]
max_velocity_mm_s = 200

[dynamics]
DYNFINISH = { jerk = 0.2 }
";
    let m = Machine::from_toml_str(text, "m").unwrap();
    let builtin = Machine::builtin();
    assert_eq!(m.axes.x.max_velocity_mm_s, 200.0);
    assert_eq!(
        m.axes.x.max_rapid_mm_s, 200.0,
        "rapid defaults to max velocity"
    );
    assert_eq!(m.axes.x.max_acceleration_mm_s2, 5000.0);
    assert_eq!(m.axes.y, builtin.axes.y);
    assert_eq!(m.axes.z, builtin.axes.z);
    assert_eq!(m.axes.a, None);
    assert_eq!(m.dynamics.finish.jerk, 0.2);
    assert_eq!(
        m.dynamics.finish.acceleration, 0.6,
        "missing factor keeps the mode default"
    );
    assert_eq!(m.dynamics.norm, builtin.dynamics.norm);
    assert_eq!(m.interpolator, builtin.interpolator);
}

#[test]
fn integers_are_accepted_for_numbers() {
    let m = Machine::from_toml_str("[tolerance]\npath_mm = 1\n", "m").unwrap();
    assert_eq!(m.tolerance.path_mm, 1.0);
}

#[test]
fn rotary_axes_work_offsets_and_tools() {
    let text = "\
[axes.c]
max_velocity_mm_s = 3600
max_acceleration_mm_s2 = 36000
max_jerk_mm_s3 = 720000
max_rapid_mm_s = 1800

[work_offsets]
g54 = [10, 20, -5]
g55 = [1, 2, 3, 0, 0, 90]

[[tools]]
number = 3
length_mm = 42.5

[[tools]]
number = 7
diameter_mm = 6
";
    let m = Machine::from_toml_str(text, "m").unwrap();
    let c = m.axes.c.unwrap();
    assert_eq!((c.max_velocity_mm_s, c.max_rapid_mm_s), (3600.0, 1800.0));
    assert_eq!(
        m.axes.iter().map(|(n, _)| n).collect::<Vec<_>>(),
        ["x", "y", "z", "c"]
    );
    assert_eq!(m.work_offsets[0], [10.0, 20.0, -5.0, 0.0, 0.0, 0.0]);
    assert_eq!(m.work_offsets[1], [1.0, 2.0, 3.0, 0.0, 0.0, 90.0]);
    assert_eq!(m.work_offsets[2], [0.0; 6]);
    assert_eq!(
        m.tools,
        [
            Tool {
                number: 3,
                length_mm: 42.5,
                diameter_mm: 0.0
            },
            Tool {
                number: 7,
                length_mm: 0.0,
                diameter_mm: 6.0
            },
        ]
    );
}

#[test]
fn interp_config_conversion() {
    let builtin = Machine::builtin();
    assert_eq!(builtin.interp_config(), InterpConfig::default());

    let m = Machine::load(sample("small-router.toml")).unwrap();
    let config = m.interp_config();
    assert_eq!(config.work_offsets, m.work_offsets);
    assert_eq!(config.work_offsets[1][0], 420.0);
    assert_eq!(config.tools, m.tools);
    assert_eq!(config.arc_radius_tolerance_mm, 0.01);
    assert_eq!(config.path_tolerance_mm, 0.02);
}

#[test]
fn subroutine_path_is_relative_to_the_machine_file() {
    let dir = std::env::temp_dir().join(format!("contour-machine-subs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("m.toml");
    std::fs::write(
        &file,
        "[gcode]\nsubroutine_path = [\"subs\", \"/opt/ngc\"]\nmax_replayed_blocks = 5000\n",
    )
    .unwrap();
    let m = Machine::load(&file).unwrap();
    assert_eq!(
        m.gcode.subroutine_path,
        [dir.join("subs"), PathBuf::from("/opt/ngc")]
    );
    let config = m.interp_config();
    assert_eq!(
        config.subroutine_path,
        [
            dir.join("subs").to_string_lossy().into_owned(),
            String::from("/opt/ngc")
        ]
    );
    assert_eq!(config.max_replayed_blocks, 5000);
    // Written back, the resolved paths load again unchanged.
    let back = Machine::from_toml_str(&m.to_toml_string(), "back.toml").unwrap();
    assert_eq!(back, m);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn default_sample_equals_builtin() {
    assert_eq!(
        Machine::load(sample("default.toml")).unwrap(),
        Machine::builtin()
    );
}

#[test]
fn small_router_sample() {
    let m = Machine::load(sample("small-router.toml")).unwrap();
    assert_eq!(m.name, "small-router");
    assert_eq!(
        (m.interpolator.period_us, m.interpolator.lookahead_blocks),
        (250, 500)
    );
    assert_eq!(m.axes.x.max_velocity_mm_s, 100.0);
    assert_eq!(m.axes.x.max_acceleration_mm_s2, 1000.0);
    assert_eq!(m.axes.x.max_jerk_mm_s3, 20000.0);
    assert_eq!(m.axes.z.max_rapid_mm_s, 50.0);
    assert_eq!(m.tools.len(), 3);
    assert_eq!(m.work_offsets[0][..3], [120.0, 80.0, -35.5]);
    assert_eq!(m.dynamics.norm, Machine::builtin().dynamics.norm);
}

#[test]
fn round_trip_builtin_and_samples() {
    let machines = [
        Machine::builtin(),
        Machine::load(sample("small-router.toml")).unwrap(),
        Machine::from_toml_str(
            "[axes.a]\nmax_velocity_mm_s = 360\nmax_acceleration_mm_s2 = 1e4\nmax_jerk_mm_s3 = 1e7\n\
             [work_offsets]\ng57 = [0.1, -0.2, 0.3, 45, 0, 0]\n",
            "m",
        )
        .unwrap(),
    ];
    for m in machines {
        let text = m.to_toml_string();
        let back =
            Machine::from_toml_str(&text, "written.toml").unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(back, m, "{text}");
    }
}

#[test]
fn written_file_is_complete() {
    let text = Machine::builtin().to_toml_string();
    for key in [
        "name",
        "period_us",
        "lookahead_blocks",
        "path_mm",
        "chord_mm",
        "[axes.x]",
        "[axes.y]",
        "[axes.z]",
        "max_rapid_mm_s",
        "DYNSEMIFIN",
        "g59",
        "arc_radius_tolerance_mm",
    ] {
        assert!(text.contains(key), "{key} missing from:\n{text}");
    }
}

#[test]
fn servo_section_sets_every_axis_and_overrides_one() {
    let m = Machine::from_toml_str(
        "[servo]\nkp_per_s = 20\ncoulomb_n = 0\n[servo.z]\ninertia_kg = 80\n",
        "m",
    )
    .unwrap();
    let common = ServoParams {
        kp_per_s: 20.0,
        coulomb_n: 0.0,
        ..ServoParams::default()
    };
    assert_eq!(m.servo[0], common);
    assert_eq!(m.servo[1], common);
    assert_eq!(
        m.servo[2],
        ServoParams {
            inertia_kg: 80.0,
            ..common
        }
    );
    assert_eq!(m.servo[3..], [common; 3]);
    assert_eq!(Machine::builtin().servo, [ServoParams::default(); 6]);
    let d = ServoParams::default();
    assert_eq!(
        (d.kp_per_s, d.kv_rad_s, d.ti_s, d.inertia_kg),
        (60.0, 600.0, 0.005, 50.0)
    );
    assert_eq!(
        (d.viscous_n_s_per_m, d.coulomb_n, d.force_limit_n),
        (100.0, 20.0, 10_000.0)
    );
    let text = m.to_toml_string();
    assert!(
        text.contains("[servo]") && text.contains("[servo.z]"),
        "{text}"
    );
    assert!(!text.contains("[servo.y]"), "{text}");
    assert_eq!(Machine::from_toml_str(&text, "w").unwrap(), m);
}
