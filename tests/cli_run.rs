//! `contour run` and `contour axis-sim` end to end: the real-time loop publishes every
//! setpoint over iceoryx2, the axis simulator receives them all without gaps, and what it
//! received is bit for bit what `contour simulate` computes offline.

mod common;

use common::{BIN, Ran, contour, json, temp, write};
use contour::trace::TraceLayout;
use std::process::{Command, Stdio};

/// Checks that the axis-sim trace carries the simulator's trace: t, positions and line
/// identical bit for bit, `v` (the norm of the velocity vector there, the path speed here)
/// equal to rounding, and the following errors small.
fn assert_same_trace(axis_sim: &str, simulate: &str) {
    let (a, s) = (common::trace(axis_sim), common::trace(simulate));
    assert_eq!(a.layout, TraceLayout::new(false, true));
    assert_eq!(s.layout, TraceLayout::new(false, false));
    assert_eq!(a.rows.len(), s.rows.len(), "same number of rows");
    let bits = |xs: &[f64]| xs.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    for (k, (ra, rs)) in a.rows.iter().zip(&s.rows).enumerate() {
        assert_eq!(ra.t_s.to_bits(), rs.t_s.to_bits(), "row {k}: t");
        assert_eq!(bits(&ra.position), bits(&rs.position), "row {k}: position");
        assert_eq!(ra.line, rs.line, "row {k}: line");
        let (va, vs) = (ra.speed_mm_s, rs.speed_mm_s);
        assert!(
            (va - vs).abs() <= 1e-12 * vs.abs().max(1.0),
            "row {k}: speed {va} vs {vs}"
        );
        for e in &ra.following_error[..3] {
            assert!(e.abs() < 0.1, "row {k}: following error {e} mm");
        }
    }
}

#[test]
fn run_streams_every_setpoint_to_the_axis_sim_bit_for_bit() {
    let program = "gcode-samples/params-expressions.ngc";
    let trace = temp("run-axis-sim.csv");
    let Ran {
        code,
        stdout: out,
        stderr: err,
    } = contour(&["run", program, "--json", "--axis-sim-trace", &trace]);
    assert_eq!(code, 0, "{out}\n{err}");
    let v = json(&out);
    let cycles = v["cycles"].as_u64().unwrap();
    let a = &v["axis_sim"];
    assert_eq!(a["ok"], true, "{a}");
    assert_eq!(a["received"].as_u64(), Some(cycles));
    assert_eq!(
        (a["gaps"].as_u64(), a["duplicates"].as_u64()),
        (Some(0), Some(0))
    );
    assert_eq!(a["first_seq"].as_u64(), Some(0));
    assert_eq!(a["last_seq"].as_u64(), Some(cycles - 1));
    assert_eq!(a["end_of_program"], true);
    assert_eq!(a["limit_violation"], false);
    assert_eq!(v["starved_cycles"], 0);
    assert_eq!(v["publish_errors"], 0);
    for key in ["blocks", "path_length_mm", "duration_s", "overruns"] {
        assert!(v[key].is_number(), "{key}: {v}");
    }
    assert!(v["compute_us"]["p99"].is_number() && v["latency_us"]["max"].is_number());
    // The loop's thread takes iceoryx2 0.10's one allocation per publish (an `Rc` inside
    // every loan) from the real-time pool; nothing reaches the system allocator, since the
    // consumer was connected before the loop started.
    let alloc = &v["alloc"];
    assert_eq!(alloc["rt_alloc"], true, "{alloc}");
    assert_eq!(alloc["pool_allocations"].as_u64(), Some(cycles), "{alloc}");
    assert_eq!(alloc["fallbacks"], 0, "{alloc}");

    let sim_trace = temp("run-simulate.csv");
    let Ran {
        code,
        stdout: out,
        stderr: err,
    } = contour(&["simulate", program, "--json", "--trace", &sim_trace]);
    assert_eq!(code, 0, "{err}");
    let s = json(&out);
    assert_eq!(s["samples"].as_u64(), Some(cycles));
    assert_eq!(s["blocks"], v["blocks"]);
    assert_eq!(s["path_length_mm"], v["path_length_mm"]);
    assert_eq!(s["duration_s"], v["duration_s"]);
    assert_same_trace(&trace, &sim_trace);
}

/// `contour run --no-axis-sim` ends and drops its publisher as soon as the last setpoint is
/// out, often while the separately started axis-sim is still behind, and a stalled real-time
/// thread makes the axis-sim's wait time out just before the last burst arrives. Everything
/// published must still be received and checked: this once lost one setpoint now and then
/// (the axis-sim took a setpoint off the buffer to see whether any were left, and dropped it).
#[test]
fn axis_sim_alone_receives_from_run_without_axis_sim() {
    let program = write(
        "short.ngc",
        b"G21 G90 G1 X10 Y5 F3000\nG2 X20 Y5 I5 J0\nG0 Z5\nM2\n",
    );
    let service = format!("cli-run-test-{}", std::process::id());
    let trace = temp("alone.csv");
    let sim = Command::new(BIN)
        .args([
            "axis-sim",
            "--json",
            "--service-name",
            &service,
            "--trace",
            &trace,
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let Ran {
        code,
        stdout: out,
        stderr: err,
    } = contour(&[
        "run",
        &program,
        "--no-axis-sim",
        "--service-name",
        &service,
        "--wait-for-consumer-s",
        "20",
    ]);
    let sim = sim.wait_with_output().unwrap();
    let sim_out = String::from_utf8_lossy(&sim.stdout);
    assert_eq!(code, 0, "{out}\n{err}");
    assert_eq!(sim.status.code(), Some(0), "{sim_out}");
    let a = json(&sim_out);
    assert_eq!(a["ok"], true);
    assert_eq!(a["gaps"], 0);
    assert_eq!(a["service"], service.as_str());
    assert!(a["axes"]["x"]["following_error_max_mm"].as_f64().unwrap() > 0.0);

    let sim_trace = temp("alone-simulate.csv");
    let Ran {
        code, stderr: err, ..
    } = contour(&["simulate", &program, "--trace", &sim_trace]);
    assert_eq!(code, 0, "{err}");
    assert_same_trace(&trace, &sim_trace);
    assert_eq!(
        a["received"].as_u64().unwrap() as usize,
        common::trace(&sim_trace).rows.len()
    );
}

/// The real-time thread sleeps 2 ms (16 periods) after every 500th cycle: each sleep is an
/// overrun followed by a catch-up burst, and what the axis-sim receives is still every
/// setpoint, bit for bit the simulator's.
#[test]
fn forced_overruns_keep_the_stream_bit_identical() {
    let program = "gcode-samples/params-expressions.ngc";
    let trace = temp("overrun-axis-sim.csv");
    let Ran {
        code,
        stdout: out,
        stderr: err,
    } = contour(&[
        "run",
        program,
        "--json",
        "--axis-sim-trace",
        &trace,
        "--inject-delay-us",
        "2000",
        "--inject-every",
        "500",
    ]);
    assert_eq!(code, 0, "{out}\n{err}");
    let v = json(&out);
    let cycles = v["cycles"].as_u64().unwrap();
    let overruns = v["overruns"].as_u64().unwrap();
    assert!(cycles > 2000, "{v}");
    // Each sleep leaves at least the next 15 cycles starting more than a period late.
    let delays = cycles / 500;
    assert!(overruns >= delays, "{overruns} overruns in {cycles} cycles");
    assert!(v["late_cycles"].as_u64().unwrap() >= 15 * delays, "{v}");
    assert!(v["max_burst"].as_u64().unwrap() > 16, "{v}");
    assert_eq!(
        (v["publish_errors"].as_u64(), v["unreached"].as_u64()),
        (Some(0), Some(0))
    );
    let a = &v["axis_sim"];
    assert_eq!(a["ok"], true, "{a}");
    assert_eq!(a["received"].as_u64(), Some(cycles));
    assert_eq!(
        (a["gaps"].as_u64(), a["duplicates"].as_u64()),
        (Some(0), Some(0))
    );

    let sim_trace = temp("overrun-simulate.csv");
    let Ran {
        code, stderr: err, ..
    } = contour(&["simulate", program, "--trace", &sim_trace]);
    assert_eq!(code, 0, "{err}");
    assert_same_trace(&trace, &sim_trace);
}

/// The axis-sim runs the servo parameters of the machine file: lower gains, larger
/// following error, for the same program and the same setpoints.
#[test]
fn servo_gains_from_the_machine_file_change_the_following_error() {
    let program = "gcode-samples/params-expressions.ngc";
    let soft = write("soft-servo.toml", b"[servo]\nkp_per_s = 6\nkv_rad_s = 60\n");
    let following_error = |extra: &[&str]| {
        let mut args = vec!["run", program, "--json"];
        args.extend_from_slice(extra);
        let Ran {
            code,
            stdout: out,
            stderr: err,
        } = contour(&args);
        assert_eq!(code, 0, "{out}\n{err}");
        let v = json(&out);
        let x = &v["axis_sim"]["axes"]["x"];
        (
            x["following_error_max_mm"].as_f64().unwrap(),
            x["servo"]["kp_per_s"].as_f64().unwrap(),
            v["cycles"].as_u64().unwrap(),
        )
    };
    let (stiff_error, stiff_kp, stiff_cycles) = following_error(&[]);
    let (soft_error, soft_kp, soft_cycles) = following_error(&["--machine", &soft]);
    assert_eq!((stiff_kp, soft_kp), (60.0, 6.0));
    assert_eq!(stiff_cycles, soft_cycles, "same plan");
    assert!(
        soft_error > 2.0 * stiff_error,
        "soft {soft_error} mm vs stiff {stiff_error} mm"
    );
}

#[test]
fn bad_servo_value_is_a_located_error() {
    let bad = write("bad-servo.toml", b"[servo]\nkp_per_s = 60\nkv_rad_s = 0\n");
    let Ran {
        code, stderr: err, ..
    } = contour(&["axis-sim", "--machine", &bad, "--timeout-s", "0.2"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("bad-servo.toml:3:1:"), "{err}");
    assert!(err.contains("'servo.kv_rad_s'"), "{err}");
    assert!(err.contains("got 0"), "{err}");
}

#[test]
fn axis_sim_without_publisher_is_an_error() {
    let Ran {
        code, stderr: err, ..
    } = contour(&[
        "axis-sim",
        "--service-name",
        &format!("cli-run-nobody-{}", std::process::id()),
        "--timeout-s",
        "0.2",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no publisher"), "{err}");
}

/// Dense CAM code (the generator's finishing pass, fitted with splines by the planner) runs
/// through the real-time loop and iceoryx2 without a gap or a duplicate from the first
/// setpoint to the last, and the axis-sim finds no limit violation.
#[test]
fn dense_finishing_pass_streams_without_a_gap() {
    let mut text = Vec::new();
    contour_samples::dense_finishing(&mut text, 2000).unwrap();
    let program = write("run-dense.ngc", &text);
    let Ran {
        code,
        stdout: out,
        stderr: err,
    } = contour(&["run", &program, "--json"]);
    assert_eq!(code, 0, "{out}\n{err}");
    let v = json(&out);
    let cycles = v["cycles"].as_u64().unwrap();
    assert!(cycles > 8_000, "{cycles} cycles");
    let a = &v["axis_sim"];
    assert_eq!(a["received"].as_u64(), Some(cycles), "{a}");
    assert_eq!(
        (a["gaps"].as_u64(), a["duplicates"].as_u64()),
        (Some(0), Some(0)),
        "{a}"
    );
    assert_eq!(a["last_seq"].as_u64(), Some(cycles - 1));
    assert_eq!(a["limit_violation"], false, "{a}");
    assert_eq!(v["publish_errors"], 0);
}
