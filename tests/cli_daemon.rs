//! `contour daemon`, `contour send`, `contour ctl` end to end: real processes, a real Unix
//! socket, real iceoryx2 shared memory to a separately started `contour axis-sim`. Each test
//! has its own socket and service name, so they could run side by side; they take turns
//! (`SERIAL`) because a 2-core VM cannot plan and interpolate a dozen programs in real time
//! at once in a debug build: the planners would fall behind their real-time loops (counted as
//! starved cycles) and the bit-for-bit comparison would be meaningless.
//!
//! Control requests are checked in cycles, never in wall-clock time: a reply states the cycle
//! at the request and the cycle the control acts from, and the received setpoints are compared
//! with `contour simulate`'s and run through the verifier (`contour_plan::verify`).

mod common;
mod daemon_support;

use daemon_support::*;
use std::io::{BufRead, BufReader, Write};
use std::os::unix::net::UnixStream;
use std::process::Command;

#[test]
fn a_sent_program_reaches_the_axis_sim_complete_and_bit_identical_to_simulate() {
    let d = Daemon::start("bits");
    let program = "gcode-samples/params-expressions.ngc";
    let trace = d.path("axis-sim.csv");
    let sim = d.axis_sim(&["--trace", &trace]);
    let (code, out, err) = finish(d.send(program));
    assert_eq!(code, 0, "{out}\n{err}");
    let report = json(&out);
    assert_eq!(report["outcome"], "completed");
    let cycles = report["cycles"].as_u64().unwrap();
    let (code, out, err) = finish(sim);
    assert_eq!(code, 0, "{out}\n{err}");
    let a = &summaries(&out)[0];
    assert_gap_free(a);
    assert_eq!(a["first_seq"], 0);
    assert_eq!(a["received"].as_u64(), Some(cycles));
    assert_eq!(report["timing"]["starved_cycles"], 0, "{report}");
    assert_eq!(report["publish_errors"], 0);

    let sim_trace = d.path("simulate.csv");
    let out = Command::new(BIN)
        .args(["simulate", program, "--json", "--trace", &sim_trace])
        .output()
        .unwrap();
    let (code, out, err) = text(out);
    assert_eq!(code, 0, "{err}");
    let s = json(&out);
    assert_eq!(s["samples"].as_u64(), Some(cycles));
    for key in ["blocks", "path_length_mm", "duration_s"] {
        assert_eq!(s[key], report[key], "{key}");
    }
    let (got, want) = (shared_columns(&trace), shared_columns(&sim_trace));
    assert_eq!(got.len(), want.len());
    if let Some(k) = (0..got.len()).find(|&k| got[k] != want[k]) {
        panic!("row {k}: axis-sim {} vs simulate {}", got[k], want[k]);
    }

    let st = d.status();
    assert_eq!(st["state"], "idle");
    assert_eq!(st["last_program"]["outcome"], "completed");
    assert_eq!(st["override_percent"], 100.0);
    assert_eq!(st["queue_depth"], 0);
    assert!(st["line"].is_u64() && st["feed_mm_s"].is_f64(), "{st}");
    for key in ["p50", "p99", "p99_99", "max"] {
        assert!(st["timing_us"]["compute_us"][key].is_f64(), "{key}: {st}");
        assert!(st["timing_us"]["latency_us"][key].is_f64(), "{key}: {st}");
    }
    assert!(st["timing_us"]["overruns"].is_u64());
}

#[test]
fn a_program_ending_in_a_dwell_runs_the_dwell_as_simulate_does() {
    let d = Daemon::start("dwell");
    let sim = d.axis_sim(&[]);
    let file = d.write("dwell.ngc", "G21 G90\nG1 X10 F1200\nG4 P0.5\nM2\n");
    let (code, out, err) = finish(d.send(&file));
    assert_eq!(code, 0, "{out}\n{err}");
    let report = json(&out);
    let (code, out, err) = finish(sim);
    assert_eq!(code, 0, "{out}\n{err}");
    assert_gap_free(&summaries(&out)[0]);
    let out = Command::new(BIN)
        .args(["simulate", &file, "--json"])
        .output()
        .unwrap();
    let (code, out, err) = text(out);
    assert_eq!(code, 0, "{err}");
    assert_eq!(json(&out)["samples"], report["cycles"]);
}

#[test]
fn programs_sent_one_after_another_run_in_order() {
    let d = Daemon::start("order");
    let sim = d.axis_sim(&["--programs", "2"]);
    let first = d.write("first.ngc", LONG);
    let second = d.write("second.ngc", "G21 G90\nG0 Z5\nG1 X20 Y10 F3000\nM2\n");
    let a = d.send(&first);
    wait_for_motion(&d);
    let b = d.send(&second);
    wait_until("the second program waits", || {
        d.status()["queue_depth"] == 1
    });
    let (code_a, out_a, err_a) = finish(a);
    let (code_b, out_b, err_b) = finish(b);
    assert_eq!((code_a, code_b), (0, 0), "{err_a}\n{err_b}");
    let (ra, rb) = (json(&out_a), json(&out_b));
    // The second starts where the first ended.
    assert_eq!(ra["end_position_mm"][0], 200.0);
    assert_eq!(
        rb["end_position_mm"],
        serde_json::json!([20.0, 10.0, 5.0, 0.0, 0.0, 0.0])
    );
    let (code, out, err) = finish(sim);
    assert_eq!(code, 0, "{out}\n{err}");
    let s = summaries(&out);
    assert_eq!(s.len(), 2, "{out}");
    s.iter().for_each(assert_gap_free);
    assert_eq!(s[0]["received"], ra["cycles"]);
    assert_eq!(s[1]["received"], rb["cycles"]);
    assert_ne!(ra["cycles"], rb["cycles"]);
}

#[test]
fn override_hold_resume_and_abort_through_ctl() {
    let d = Daemon::start("ctl");
    let sim = d.axis_sim(&[]);
    let file = d.write("long.ngc", LONG);
    let send = d.send(&file);
    let before = wait_for_motion(&d)["feed_mm_s"].as_f64().unwrap();
    assert!(before <= 40.0 + 1e-9, "{before}");
    let (code, out, err) = d.ctl(&["override", "50"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("50"), "{out}");
    wait_until("the override acts", || {
        let f = d.status()["feed_mm_s"].as_f64().unwrap();
        f > 1.0 && f <= 20.0 + 1e-6
    });
    for bad in ["250", "-5", "NaN"] {
        let (code, _, err) = d.ctl(&["override", bad]);
        assert_eq!(code, 1, "{bad}: {err}");
        assert!(err.contains("bad-value"), "{err}");
    }
    assert_eq!(d.ctl(&["hold"]).0, 0);
    wait_until("the hold stops the axes", || {
        let s = d.status();
        s["state"] == "held" && s["feed_mm_s"] == 0.0
    });
    let (code, _, err) = d.ctl(&["hold"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(d.ctl(&["resume"]).0, 0);
    wait_for_motion(&d);
    let (code, _, err) = d.ctl(&["resume"]);
    assert_eq!(code, 1, "resume when not held: {err}");
    assert_eq!(d.ctl(&["abort"]).0, 0);
    let (code, out, err) = finish(send);
    assert_eq!(code, 1, "{out}\n{err}");
    let r = json(&out);
    assert_eq!(r["outcome"], "aborted");
    let x = r["end_position_mm"][0].as_f64().unwrap();
    assert!(x > 0.0 && x < 200.0, "{x}");
    let (code, out, err) = finish(sim);
    assert_eq!(code, 0, "{out}\n{err}");
    assert_gap_free(&summaries(&out)[0]);
    let st = d.status();
    assert_eq!(st["state"], "idle");
    assert_eq!(st["override_percent"], 50.0);
    assert_eq!(st["last_program"]["outcome"], "aborted");
    let (code, _, err) = d.ctl(&["abort"]);
    assert_eq!(code, 1, "abort when idle: {err}");
}

#[test]
fn malformed_oversized_and_absurd_requests_are_refused_and_the_daemon_carries_on() {
    let d = Daemon::start("proto");
    let mut bytes = b"FLY\nOVERRIDE 201\nOVERRIDE NaN\nOVERRIDE\nHOLD\nX\xff\n".to_vec();
    bytes.extend(std::iter::repeat_n(b'A', 100_000));
    bytes.extend(b"\nPROGRAM a b c\nSTATUS\n");
    let r = d.talk(&bytes, 9);
    let codes: Vec<&str> = r
        .iter()
        .map(|l| l.split(' ').take(2).last().unwrap())
        .collect();
    assert_eq!(
        codes[..8],
        [
            "unknown-command",
            "bad-value",
            "bad-value",
            "malformed",
            "idle",
            "malformed",
            "line-too-long",
            "malformed",
        ]
    );
    assert!(r[..8].iter().all(|l| l.starts_with("ERR ")), "{r:?}");
    assert!(r[6].contains("100000 bytes"), "{}", r[6]);
    assert!(r[8].starts_with("OK {"), "{}", r[8]);
    assert_eq!(json(&r[8][3..])["state"], "idle");
    // A second daemon on the same socket is refused while this one lives.
    let out = Command::new(BIN)
        .args([
            "daemon",
            "--socket",
            &d.socket,
            "--service-name",
            "dmn-proto-2",
        ])
        .output()
        .unwrap();
    let (code, _, err) = text(out);
    assert_eq!(code, 2);
    assert!(err.contains("already listening"), "{err}");
}

#[test]
fn a_program_error_stops_at_the_last_valid_block_with_the_diagnostic() {
    let d = Daemon::start("error");
    let sim = d.axis_sim(&[]);
    let file = d.write(
        "bad.ngc",
        "G21 G90 F3000\nG1 X10\nG1 X10 Y10\nG1 X20 Y10 Q\nG1 X30\nM2\n",
    );
    let (code, out, err) = finish(d.send(&file));
    assert_eq!(code, 1, "{out}\n{err}");
    assert!(err.contains(&format!("{file}:4:")), "{err}");
    assert!(err.contains(": error["), "{err}");
    let r = json(&out);
    assert_eq!(r["outcome"], "error");
    assert_eq!(r["diagnostic"]["line"], 4);
    assert_eq!(
        r["end_position_mm"],
        serde_json::json!([10.0, 10.0, 0.0, 0.0, 0.0, 0.0])
    );
    let (code, out, err) = finish(sim);
    assert_eq!(code, 0, "{out}\n{err}");
    assert_gap_free(&summaries(&out)[0]);
    assert_eq!(d.status()["state"], "idle");
}

#[test]
fn a_client_that_disconnects_mid_stream_stops_at_the_last_block_received() {
    let d = Daemon::start("gone");
    let sim = d.axis_sim(&[]);
    {
        let stream = UnixStream::connect(&d.socket).unwrap();
        (&stream).write_all(b"PROGRAM cut linuxcnc\n").unwrap();
        let mut line = String::new();
        BufReader::new(&stream).read_line(&mut line).unwrap();
        assert_eq!(line.trim_end(), "OK queued 0");
        (&stream)
            .write_all(b"G21 G90 F3000\nG1 X10\nG1 X10 Y10\nG1 X40 Y4")
            .unwrap();
    }
    wait_until("the program has ended", || {
        d.status()["last_program"]["outcome"] == "disconnected"
    });
    let last = d.status()["last_program"].clone();
    assert_eq!(last["blocks"], 2, "{last}");
    assert_eq!(
        last["end_position_mm"],
        serde_json::json!([10.0, 10.0, 0.0, 0.0, 0.0, 0.0])
    );
    let (code, out, err) = finish(sim);
    assert_eq!(code, 0, "{out}\n{err}");
    assert_gap_free(&summaries(&out)[0]);
}

#[test]
fn a_killed_consumer_holds_with_a_fault_and_a_restarted_one_resumes() {
    let d = Daemon::start("kill");
    let mut first = d.axis_sim(&[]);
    let file = d.write("long.ngc", LONG);
    let send = d.send(&file);
    wait_for_cruise(&d, 40.0);
    first.kill().unwrap();
    let _ = first.wait();
    wait_until("the fault holds the program", || {
        let s = d.status();
        s["fault"].is_string() && s["state"] == "held"
    });
    let (code, _, err) = d.ctl(&["resume"]);
    assert_eq!(code, 1);
    assert!(err.contains("no-consumer"), "{err}");
    let second = d.axis_sim(&[]);
    wait_until("the new consumer subscribes", || {
        d.status()["consumers"].as_u64() > Some(0)
    });
    let (code, _, err) = d.ctl(&["resume"]);
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = finish(send);
    assert_eq!(code, 0, "{out}\n{err}");
    let r = json(&out);
    assert_eq!(r["outcome"], "completed");
    assert_eq!(r["end_position_mm"][0], 200.0);
    assert!(
        r["faults"][0].as_str().unwrap().contains("consumer lost"),
        "{r}"
    );
    assert!(err.contains("fault: consumer lost"), "{err}");
    let (code, out, err) = finish(second);
    assert_eq!(code, 0, "{out}\n{err}");
    let a = &summaries(&out)[0];
    assert_gap_free(a);
    assert!(a["first_seq"].as_u64().unwrap() > 0, "{a}");
}

#[test]
fn motion_starts_before_the_upload_ends() {
    let d = Daemon::start("early");
    let sim = d.axis_sim(&[]);
    let stream = UnixStream::connect(&d.socket).unwrap();
    (&stream)
        .write_all(b"PROGRAM big linuxcnc\nG21 G90 F6000\n")
        .unwrap();
    let mut replies = BufReader::new(&stream);
    let mut line = String::new();
    replies.read_line(&mut line).unwrap();
    assert_eq!(line.trim_end(), "OK queued 0");
    // More than the 1000-block window, then a pause before the rest.
    let mut part = String::new();
    for i in 1..=1500 {
        part.push_str(&format!("G1 X{}\n", f64::from(i) * 0.5));
    }
    (&stream).write_all(part.as_bytes()).unwrap();
    wait_for_motion(&d);
    assert_eq!(d.status()["program"], "big");
    assert_eq!(d.ctl(&["abort"]).0, 0);
    (&stream).write_all(b"G1 X0\nEND\n").unwrap();
    line.clear();
    replies.read_line(&mut line).unwrap();
    assert!(line.starts_with("ERR aborted {"), "{line}");
    let (code, out, err) = finish(sim);
    assert_eq!(code, 0, "{out}\n{err}");
    assert_gap_free(&summaries(&out)[0]);
}
