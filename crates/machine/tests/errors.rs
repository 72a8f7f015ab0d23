//! Every error path of the loader; each test checks that the key path is in the message.

use contour_machine::{ErrorKind, Machine, MachineError};

fn load_err(text: &str) -> MachineError {
    match Machine::from_toml_str(text, "machine.toml") {
        Ok(m) => panic!("expected an error for {text:?}, got {m:?}"),
        Err(e) => e,
    }
}

/// Asserts the kind, the key path (also in the message) and a fragment of the message.
#[track_caller]
fn check(text: &str, kind: ErrorKind, key: &str, fragment: &str) -> MachineError {
    let e = load_err(text);
    let msg = e.to_string();
    assert_eq!(e.kind(), kind, "{msg}");
    assert_eq!(e.key(), Some(key), "{msg}");
    assert!(msg.starts_with("machine.toml:"), "{msg}");
    assert!(msg.contains(&format!("'{key}'")), "key missing from: {msg}");
    assert!(msg.contains(fragment), "{fragment:?} missing from: {msg}");
    e
}

// ---- unknown keys, at every level ----

#[test]
fn unknown_top_level_key() {
    check(
        "spindle = 1\n",
        ErrorKind::UnknownKey,
        "spindle",
        "expected one of 'name'",
    );
}

#[test]
fn unknown_servo_key_suggests_the_nearest() {
    let e = check(
        "[servo]\nkp_per_sec = 1.0\n",
        ErrorKind::UnknownKey,
        "servo.kp_per_sec",
        "did you mean 'kp_per_s'?",
    );
    assert_eq!(e.line_col(), Some((2, 1)));
}

#[test]
fn bad_servo_values_are_located() {
    let e = check(
        "[servo]\nkp_per_s = 60\nkv_rad_s = -5\n",
        ErrorKind::Invalid,
        "servo.kv_rad_s",
        "must be a number in (0, 100000], got -5",
    );
    assert_eq!(e.line_col(), Some((3, 1)));
    check(
        "[servo.z]\ncoulomb_n = -1\n",
        ErrorKind::Invalid,
        "servo.z.coulomb_n",
        "must be a number in [0, 1000000000], got -1",
    );
    check(
        "[servo]\nti_s = nan\n",
        ErrorKind::Invalid,
        "servo.ti_s",
        "got NaN",
    );
    check(
        "[servo.x]\ninertia = 3\n",
        ErrorKind::UnknownKey,
        "servo.x.inertia",
        "did you mean 'inertia_kg'?",
    );
    check(
        "[servo]\nforce_limit_n = \"big\"\n",
        ErrorKind::WrongType,
        "servo.force_limit_n",
        "expected a number",
    );
}

#[test]
fn unknown_key_in_interpolator_with_suggestion() {
    check(
        "[interpolator]\nperod_us = 125\n",
        ErrorKind::UnknownKey,
        "interpolator.perod_us",
        "did you mean 'period_us'?",
    );
}

#[test]
fn unknown_key_in_tolerance() {
    check(
        "[tolerance]\npath = 0.01\n",
        ErrorKind::UnknownKey,
        "tolerance.path",
        "did you mean 'path_mm'?",
    );
}

#[test]
fn unknown_axis_key_suggests_nearest_with_line_and_column() {
    let text = "[axes.x]\nmax_velocity_mm_s = 500\n  max_acel = 1000\n";
    let e = check(
        text,
        ErrorKind::UnknownKey,
        "axes.x.max_acel",
        "did you mean 'max_acceleration_mm_s2'?",
    );
    assert_eq!(e.line_col(), Some((3, 3)));
    assert_eq!(
        e.to_string(),
        "machine.toml:3:3: unknown key 'axes.x.max_acel' (did you mean 'max_acceleration_mm_s2'?)"
    );
}

#[test]
fn unknown_axis_name() {
    check(
        "[axes.w]\nmax_velocity_mm_s = 1\n",
        ErrorKind::UnknownKey,
        "axes.w",
        "expected one of 'x', 'y', 'z', 'a', 'b', 'c'",
    );
}

#[test]
fn unknown_axis_name_in_uppercase_suggests_lowercase() {
    check(
        "[axes.X]\nmax_velocity_mm_s = 1\n",
        ErrorKind::UnknownKey,
        "axes.X",
        "did you mean 'x'?",
    );
}

#[test]
fn bad_dynamics_mode_name() {
    check(
        "[dynamics]\nDYNFIN = { acceleration = 0.5, jerk = 0.5 }\n",
        ErrorKind::UnknownKey,
        "dynamics.DYNFIN",
        "did you mean 'DYNFINISH'?",
    );
    check(
        "[dynamics]\nTURBO = { acceleration = 2.0 }\n",
        ErrorKind::UnknownKey,
        "dynamics.TURBO",
        "expected one of 'DYNNORM', 'DYNPOS', 'DYNROUGH', 'DYNSEMIFIN', 'DYNFINISH'",
    );
}

#[test]
fn unknown_key_inside_dynamics_mode() {
    let e = check(
        "[dynamics]\nDYNNORM = { acceleration = 1.0, jrk = 1.0 }\n",
        ErrorKind::UnknownKey,
        "dynamics.DYNNORM.jrk",
        "did you mean 'jerk'?",
    );
    assert_eq!(e.line_col(), Some((2, 33)));
}

#[test]
fn unknown_work_offset() {
    check(
        "[work_offsets]\ng60 = [0, 0, 0]\n",
        ErrorKind::UnknownKey,
        "work_offsets.g60",
        "expected one of 'g54'",
    );
}

#[test]
fn unknown_tool_key() {
    check(
        "[[tools]]\nnumber = 1\n[[tools]]\nnumber = 2\nradius_mm = 3\n",
        ErrorKind::UnknownKey,
        "tools[1].radius_mm",
        "expected one of 'number', 'length_mm', 'diameter_mm'",
    );
}

#[test]
fn unknown_gcode_key() {
    check(
        "[gcode]\narc_tolerance_mm = 0.01\n",
        ErrorKind::UnknownKey,
        "gcode.arc_tolerance_mm",
        "did you mean 'arc_radius_tolerance_mm'?",
    );
}

// ---- wrong types ----

#[test]
fn string_where_number_belongs() {
    let e = check(
        "[axes.y]\nmax_velocity_mm_s = \"fast\"\n",
        ErrorKind::WrongType,
        "axes.y.max_velocity_mm_s",
        "expected a number, got string \"fast\"",
    );
    assert_eq!(e.line_col(), Some((2, 21)));
}

#[test]
fn float_where_integer_belongs() {
    check(
        "[interpolator]\nperiod_us = 125.5\n",
        ErrorKind::WrongType,
        "interpolator.period_us",
        "expected an integer",
    );
}

#[test]
fn number_where_table_belongs() {
    check(
        "[axes]\nx = 5\n",
        ErrorKind::WrongType,
        "axes.x",
        "expected a table",
    );
    check(
        "tolerance = 1\n",
        ErrorKind::WrongType,
        "tolerance",
        "expected a table",
    );
}

#[test]
fn tools_must_be_an_array_of_tables() {
    check(
        "[tools]\nnumber = 1\n",
        ErrorKind::WrongType,
        "tools",
        "expected an array",
    );
    check(
        "tools = [1]\n",
        ErrorKind::WrongType,
        "tools[0]",
        "expected a table",
    );
}

#[test]
fn name_must_be_a_string() {
    check(
        "name = 3\n",
        ErrorKind::WrongType,
        "name",
        "expected a string",
    );
}

#[test]
fn work_offset_element_must_be_a_number() {
    check(
        "[work_offsets]\ng55 = [1, \"a\", 3]\n",
        ErrorKind::WrongType,
        "work_offsets.g55[1]",
        "expected a number",
    );
}

#[test]
fn boolean_dynamics_factor() {
    check(
        "[dynamics]\nDYNPOS = { jerk = true }\n",
        ErrorKind::WrongType,
        "dynamics.DYNPOS.jerk",
        "got boolean `true`",
    );
}

// ---- out of range ----

#[test]
fn negative_jerk() {
    let e = check(
        "[axes.x]\nmax_jerk_mm_s3 = -5\n",
        ErrorKind::Invalid,
        "axes.x.max_jerk_mm_s3",
        "must be a positive finite number, got -5",
    );
    assert_eq!(
        e.to_string(),
        "machine.toml:2:1: key 'axes.x.max_jerk_mm_s3': must be a positive finite number, got -5"
    );
}

#[test]
fn every_axis_limit_must_be_positive_and_finite() {
    for key in [
        "max_velocity_mm_s",
        "max_acceleration_mm_s2",
        "max_jerk_mm_s3",
        "max_rapid_mm_s",
    ] {
        for bad in ["0", "-1.5", "inf", "nan"] {
            let text = format!("[axes.z]\n{key} = {bad}\n");
            check(
                &text,
                ErrorKind::Invalid,
                &format!("axes.z.{key}"),
                "positive finite number",
            );
        }
    }
}

#[test]
fn rapid_above_max_velocity() {
    check(
        "[axes.x]\nmax_velocity_mm_s = 100\nmax_rapid_mm_s = 200\n",
        ErrorKind::Invalid,
        "axes.x.max_rapid_mm_s",
        "must not exceed max_velocity_mm_s (100), got 200",
    );
}

#[test]
fn rotary_axis_needs_all_limits() {
    check(
        "[axes.a]\nmax_velocity_mm_s = 3600\nmax_acceleration_mm_s2 = 36000\n",
        ErrorKind::Invalid,
        "axes.a.max_jerk_mm_s3",
        "required for a rotary axis",
    );
}

#[test]
fn period_and_lookahead_ranges() {
    for (key, bad) in [
        ("period_us", "49"),
        ("period_us", "10001"),
        ("period_us", "-5"),
        ("lookahead_blocks", "199"),
        ("lookahead_blocks", "10001"),
    ] {
        let text = format!("[interpolator]\n{key} = {bad}\n");
        let e = check(
            &text,
            ErrorKind::Invalid,
            &format!("interpolator.{key}"),
            "must be an integer in",
        );
        assert!(e.to_string().ends_with(&format!("got {bad}")), "{e}");
    }
    // The bounds themselves are accepted.
    let ok = "[interpolator]\nperiod_us = 50\nlookahead_blocks = 10000\n";
    Machine::from_toml_str(ok, "machine.toml").unwrap();
}

#[test]
fn tolerance_ranges() {
    for key in ["path_mm", "chord_mm"] {
        for bad in ["0", "-0.01", "10.5", "inf", "nan"] {
            let text = format!("[tolerance]\n{key} = {bad}\n");
            check(
                &text,
                ErrorKind::Invalid,
                &format!("tolerance.{key}"),
                "must be a number in (0, 10]",
            );
        }
    }
    Machine::from_toml_str("[tolerance]\npath_mm = 10\n", "m").unwrap();
}

#[test]
fn dynamics_factor_ranges() {
    for bad in ["0", "-1", "10.01", "nan"] {
        let text = format!("[dynamics]\nDYNROUGH = {{ acceleration = {bad} }}\n");
        check(
            &text,
            ErrorKind::Invalid,
            "dynamics.DYNROUGH.acceleration",
            "must be a number in (0, 10]",
        );
    }
    Machine::from_toml_str("[dynamics]\nDYNROUGH = { jerk = 10 }\n", "m").unwrap();
}

#[test]
fn arc_radius_tolerance_range() {
    for bad in ["0.0009", "0.03", "0", "-1"] {
        let text = format!("[gcode]\narc_radius_tolerance_mm = {bad}\n");
        check(
            &text,
            ErrorKind::Invalid,
            "gcode.arc_radius_tolerance_mm",
            "must be a number in [0.001, ",
        );
    }
    for ok in ["0.001", "0.028284"] {
        let text = format!("[gcode]\narc_radius_tolerance_mm = {ok}\n");
        Machine::from_toml_str(&text, "m").unwrap();
    }
}

#[test]
fn gcode_flow_settings_ranges() {
    for bad in ["0", "-5", "1000000000001"] {
        let text = format!("[gcode]\nmax_replayed_blocks = {bad}\n");
        check(
            &text,
            ErrorKind::Invalid,
            "gcode.max_replayed_blocks",
            "must be an integer in [1, ",
        );
    }
    check(
        "[gcode]\nsubroutine_path = [\"subs\", \" \"]\n",
        ErrorKind::Invalid,
        "gcode.subroutine_path",
        "entries must be directory names",
    );
}

#[test]
fn bad_machine_name() {
    for bad in [
        "\"\"",
        "\"has space\"",
        "\"a.b\"",
        &format!("\"{}\"", "n".repeat(65)),
    ] {
        check(
            &format!("name = {bad}\n"),
            ErrorKind::Invalid,
            "name",
            "used in IPC service names",
        );
    }
}

// ---- work offsets and tools ----

#[test]
fn bad_work_offset_length() {
    check(
        "[work_offsets]\ng54 = [1, 2]\n",
        ErrorKind::Invalid,
        "work_offsets.g54",
        "must be an array of 3 to 6 numbers (x, y, z[, a, b, c]), got 2 numbers",
    );
    check(
        "[work_offsets]\ng59 = [1, 2, 3, 4, 5, 6, 7]\n",
        ErrorKind::Invalid,
        "work_offsets.g59",
        "got 7 numbers",
    );
}

#[test]
fn work_offset_values_must_be_finite() {
    check(
        "[work_offsets]\ng56 = [1, 2, inf]\n",
        ErrorKind::Invalid,
        "work_offsets.g56[2]",
        "must be a finite number, got inf",
    );
}

#[test]
fn duplicate_tool_number() {
    let text = "[[tools]]\nnumber = 1\n[[tools]]\nnumber = 2\n[[tools]]\nnumber = 1\n";
    let e = check(
        text,
        ErrorKind::Invalid,
        "tools[2].number",
        "duplicate tool number 1 (already used by tools[0])",
    );
    assert_eq!(e.line_col(), Some((6, 1)));
}

#[test]
fn tool_number_required_and_positive() {
    check(
        "[[tools]]\nlength_mm = 3\n",
        ErrorKind::Invalid,
        "tools[0].number",
        "required",
    );
    for bad in ["0", "-3", "4294967296"] {
        check(
            &format!("[[tools]]\nnumber = {bad}\n"),
            ErrorKind::Invalid,
            "tools[0].number",
            "must be an integer in [1, 4294967295]",
        );
    }
    check(
        "[[tools]]\nnumber = 1.5\n",
        ErrorKind::WrongType,
        "tools[0].number",
        "expected an integer",
    );
}

#[test]
fn tool_diameter_and_length() {
    check(
        "[[tools]]\nnumber = 1\ndiameter_mm = -1\n",
        ErrorKind::Invalid,
        "tools[0].diameter_mm",
        "must be a finite number >= 0, got -1",
    );
    check(
        "[[tools]]\nnumber = 1\nlength_mm = nan\n",
        ErrorKind::Invalid,
        "tools[0].length_mm",
        "must be a finite number",
    );
}

// ---- syntax and I/O ----

#[test]
fn syntax_error_has_line_and_column() {
    let e = load_err("[interpolator]\nperiod_us = = 1\n");
    assert_eq!(e.kind(), ErrorKind::Syntax);
    assert_eq!(e.line_col().map(|(line, _)| line), Some(2));
}

#[test]
fn duplicate_key_is_named() {
    let e = load_err("[tolerance]\npath_mm = 0.01\npath_mm = 0.02\n");
    assert_eq!(e.kind(), ErrorKind::Syntax);
    assert!(e.to_string().contains("duplicate key 'path_mm'"), "{e}");
    assert_eq!(e.line_col(), Some((3, 1)));
}

#[test]
fn missing_file_names_the_path() {
    let e = Machine::load("/nonexistent/contour/machine.toml").unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Io);
    assert!(
        e.to_string()
            .starts_with("/nonexistent/contour/machine.toml: cannot read file"),
        "{e}"
    );
}
