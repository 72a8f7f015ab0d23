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

use contour::gcode::Dialect;
use contour::gcode::command::Command as GCommand;
use contour::gcode::program::{Output as GOutput, Program};
use contour::machine::Machine;
use contour::plan::Path;
use serde_json::Value;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::os::unix::net::UnixStream;
use std::process::{Child, Command, Output, Stdio};
use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_contour");
/// Generous: the VM is shared and noisy.
const TIMEOUT: Duration = Duration::from_secs(60);
/// One daemon test at a time (see the module docs).
static SERIAL: Mutex<()> = Mutex::new(());

fn dir(test: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("contour-daemon-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A daemon on its own socket and service; killed when dropped.
struct Daemon {
    child: Child,
    socket: String,
    service: String,
    dir: std::path::PathBuf,
    _turn: MutexGuard<'static, ()>,
}

impl Daemon {
    fn start(test: &str) -> Daemon {
        let turn = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
        let dir = dir(test);
        let socket = dir.join("d.sock").to_string_lossy().into_owned();
        let service = format!("dmn-{test}-{}", std::process::id());
        let child = Command::new(BIN)
            .args(["daemon", "--socket", &socket, "--service-name", &service])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let d = Daemon {
            child,
            socket,
            service,
            dir,
            _turn: turn,
        };
        wait_until("the daemon listens", || {
            UnixStream::connect(&d.socket).is_ok()
        });
        d
    }

    fn path(&self, name: &str) -> String {
        self.dir.join(name).to_string_lossy().into_owned()
    }

    fn write(&self, name: &str, text: &str) -> String {
        let p = self.path(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    /// `contour axis-sim` on this daemon's service, JSON summaries on stdout.
    fn axis_sim(&self, extra: &[&str]) -> Child {
        Command::new(BIN)
            .args(["axis-sim", "--json", "--timeout-s", "120"])
            .args(["--service-name", &self.service])
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    }

    fn send(&self, file: &str) -> Child {
        Command::new(BIN)
            .args(["send", file, "--json", "--socket", &self.socket])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    }

    fn ctl(&self, args: &[&str]) -> (i32, String, String) {
        let out = Command::new(BIN)
            .arg("ctl")
            .args(args)
            .args(["--socket", &self.socket])
            .output()
            .unwrap();
        text(out)
    }

    fn status(&self) -> Value {
        let (code, out, err) = self.ctl(&["status"]);
        assert_eq!(code, 0, "{err}");
        json(&out)
    }

    /// Raw protocol: writes `bytes`, then reads `replies` reply lines.
    fn talk(&self, bytes: &[u8], replies: usize) -> Vec<String> {
        let stream = UnixStream::connect(&self.socket).unwrap();
        stream.set_read_timeout(Some(TIMEOUT)).unwrap();
        (&stream).write_all(bytes).unwrap();
        let mut r = BufReader::new(&stream);
        (0..replies)
            .map(|_| {
                let mut line = String::new();
                r.read_line(&mut line).unwrap();
                line.trim_end().to_owned()
            })
            .collect()
    }
}

impl Drop for Daemon {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn wait_until(what: &str, mut cond: impl FnMut() -> bool) {
    let start = Instant::now();
    while !cond() {
        assert!(start.elapsed() < TIMEOUT, "timed out waiting until {what}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn text(out: Output) -> (i32, String, String) {
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn finish(child: Child) -> (i32, String, String) {
    text(child.wait_with_output().unwrap())
}

fn json(text: &str) -> Value {
    serde_json::from_str(text.trim()).unwrap_or_else(|e| panic!("{e}: {text}"))
}

/// The axis-sim's summaries, one per program.
fn summaries(out: &str) -> Vec<Value> {
    out.lines().map(json).collect()
}

fn assert_gap_free(a: &Value) {
    assert_eq!(a["ok"], true, "{a}");
    assert_eq!(
        (a["gaps"].as_u64(), a["duplicates"].as_u64()),
        (Some(0), Some(0)),
        "{a}"
    );
    assert_eq!(a["end_of_program"], true, "{a}");
    assert_eq!(a["limit_violation"], false, "{a}");
}

/// The columns both traces share, except the speed (`t,x,y,z` and `line`), per row.
fn shared_columns(path: &str) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            format!("{},{},{},{},{}", c[0], c[1], c[2], c[3], c[5])
        })
        .collect()
}

/// 200 mm in X at 40 mm/s: about 5 s of motion to act on.
const LONG: &str = "G21 G90 G17\nG1 X100 F2400\nG1 X200\nM2\n";

fn wait_for_motion(d: &Daemon) -> Value {
    let mut s = Value::Null;
    wait_until("the program moves", || {
        s = d.status();
        s["state"] == "running" && s["feed_mm_s"].as_f64().unwrap() > 1.0
    });
    s
}

/// Waits until the program cruises at `feed_mm_s` (where a control changes the motion at
/// once: accelerating, the first moments of a braking can coincide with the plan).
fn wait_for_cruise(d: &Daemon, feed_mm_s: f64) -> Value {
    let mut s = Value::Null;
    wait_until("the program cruises", || {
        s = d.status();
        s["state"] == "running" && s["feed_mm_s"].as_f64() == Some(feed_mm_s)
    });
    s
}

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

/// Interpolation period of the built-in machine, s.
const PERIOD_S: f64 = 125e-6;
/// Longest delay, s of motion, from the loop's cycle at a control request to the cycle the
/// control acts from.
const MAX_EFFECT_DELAY_S: f64 = 0.020;

/// A control reply's cycles: (the cycle the control acts from, the loop's cycle when the
/// request was handled).
fn effect(reply: &str) -> (u64, u64) {
    let after = |key: &str| -> u64 {
        reply
            .split(key)
            .nth(1)
            .and_then(|r| r.split(|c: char| !c.is_ascii_digit()).next())
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("no '{key}' in the reply '{reply}'"))
    };
    (after(" at cycle "), after("requested at cycle "))
}

/// Sends a control request and checks that it acts within [`MAX_EFFECT_DELAY_S`] of motion
/// after the request; returns the cycle it acts from.
fn control_acts_soon(d: &Daemon, args: &[&str]) -> u64 {
    let (code, out, err) = d.ctl(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    let (acts, asked) = effect(&out);
    assert!(
        acts >= asked && (acts - asked) as f64 * PERIOD_S <= MAX_EFFECT_DELAY_S,
        "{args:?}: {out}"
    );
    acts
}

/// A trace's columns as numbers, per row.
fn columns(path: &str) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect()
}

/// `contour simulate`'s trace of `program`, without any control request.
fn simulated(d: &Daemon, program: &str) -> String {
    let sim_trace = d.path("simulate.csv");
    let out = Command::new(BIN)
        .args(["simulate", program, "--trace", &sim_trace])
        .output()
        .unwrap();
    let (code, _, err) = text(out);
    assert_eq!(code, 0, "{err}");
    sim_trace
}

/// Checks the received trace against the run without control requests: equal bit for bit
/// before cycle `acts`, different from there on (within two cycles: at `acts` the state can
/// still be the same).
fn departs_at(received: &str, reference: &str, acts: u64) {
    let (got, want) = (shared_columns(received), shared_columns(reference));
    let first = (0..got.len().min(want.len()))
        .find(|&k| got[k] != want[k])
        .expect("the control changed nothing");
    let acts = acts as usize;
    assert!(
        first >= acts && first <= acts + 2,
        "the setpoints depart from the uncontrolled run at cycle {first}, the reply said {acts}"
    );
}

/// Runs the verifier over the received trace of `program` (on the built-in machine): every
/// limit (jerk to 1 %), the path tolerance and, when `ends` is set, the end point.
fn assert_verified(program: &str, trace: &str, ends: bool) {
    let m = Machine::builtin();
    let mut path = Path::default();
    for o in Program::new(program.as_bytes(), Dialect::LinuxCnc, m.interp_config()) {
        if let GOutput::Command(GCommand::Move(mv)) = o {
            path.push(&mv, m.gcode.arc_radius_tolerance_mm).unwrap();
        }
    }
    let samples: Vec<[f64; 6]> = columns(trace)
        .iter()
        .map(|c| [c[1], c[2], c[3], 0.0, 0.0, 0.0])
        .collect();
    let report = contour::plan::verify::verify(&samples, PERIOD_S, &path, &m.axis_limits());
    let end_mm = if ends { 1e-9 } else { f64::INFINITY };
    if let Err(v) = report.within(1e-6, 1e-6, 0.01, m.tolerance.path_mm + 1e-6, end_mm) {
        panic!("{v:?}");
    }
}

#[test]
fn an_override_acts_at_the_cycle_its_reply_states_and_leaves_the_motion_before_it_alone() {
    let d = Daemon::start("override-cut");
    let trace = d.path("axis-sim.csv");
    let sim = d.axis_sim(&["--trace", &trace]);
    let file = d.write("long.ngc", LONG);
    let send = d.send(&file);
    wait_for_cruise(&d, 40.0);
    let slower = control_acts_soon(&d, &["override", "50"]);
    wait_until("the override acts", || {
        let f = d.status()["feed_mm_s"].as_f64().unwrap();
        f > 1.0 && f <= 20.0 + 1e-6
    });
    let faster = control_acts_soon(&d, &["override", "100"]);
    let (code, out, err) = finish(send);
    assert_eq!(code, 0, "{out}\n{err}");
    let report = json(&out);
    assert_eq!(report["outcome"], "completed");
    assert_eq!(report["timing"]["starved_cycles"], 0, "{report}");
    let (code, out, err) = finish(sim);
    assert_eq!(code, 0, "{out}\n{err}");
    assert_gap_free(&summaries(&out)[0]);

    departs_at(&trace, &simulated(&d, &file), slower);
    let speed: Vec<f64> = columns(&trace).iter().map(|c| c[4]).collect();
    // The first override has settled (20 mm/s) when the second acts, which brings the feed
    // back to 40 mm/s.
    let before = speed[faster as usize - 1];
    assert!((before - 20.0).abs() < 1e-6, "{before}");
    assert!(
        speed[faster as usize..]
            .iter()
            .any(|&v| (v - 40.0).abs() < 1e-6)
    );
    assert!(speed.iter().all(|&v| v <= 40.0 + 1e-6));
    assert_verified(LONG, &trace, true);
}

#[test]
fn a_hold_acts_at_the_cycle_its_reply_states_resume_continues_on_the_path_abort_stops() {
    let d = Daemon::start("hold-cut");
    let trace = d.path("axis-sim.csv");
    let sim = d.axis_sim(&["--trace", &trace]);
    let file = d.write("long.ngc", LONG);
    let send = d.send(&file);
    let moving = wait_for_cruise(&d, 40.0);
    // Status shows the running program's position and timing, not the last program's.
    assert!(moving["position_mm"][0].as_f64().unwrap() > 0.0, "{moving}");
    assert!(
        moving["timing_us"]["cycles"].as_u64().unwrap() > 0,
        "{moving}"
    );
    assert!(
        moving["timing_us"]["compute_us"]["p99"].is_f64(),
        "{moving}"
    );

    let held = control_acts_soon(&d, &["hold"]);
    wait_until("the hold stops the axes", || {
        let s = d.status();
        s["state"] == "held" && s["feed_mm_s"] == 0.0
    });
    let resumed = control_acts_soon(&d, &["resume"]);
    wait_for_cruise(&d, 40.0);
    let aborted = control_acts_soon(&d, &["abort"]);
    let (code, out, err) = finish(send);
    assert_eq!(code, 1, "{out}\n{err}");
    let report = json(&out);
    assert_eq!(report["outcome"], "aborted");
    assert_eq!(report["timing"]["starved_cycles"], 0, "{report}");
    // Switching rings allocates nothing in the loop (the transport's per-sample allocation
    // comes from the real-time pool).
    let alloc = &report["timing"]["alloc"];
    assert_eq!(alloc["fallbacks"], 0, "{report}");
    assert!(
        alloc["pool_allocations"].as_u64() <= report["cycles"].as_u64(),
        "{report}"
    );
    let (code, out, err) = finish(sim);
    assert_eq!(code, 0, "{out}\n{err}");
    assert_gap_free(&summaries(&out)[0]);

    departs_at(&trace, &simulated(&d, &file), held);
    let rows = columns(&trace);
    let (x, speed) = (|k: u64| rows[k as usize][1], |k: u64| rows[k as usize][4]);
    // The hold brakes to a standstill, which lasts until the resume acts; the abort brakes
    // to a standstill too, where the program ends.
    let stopped = (held..resumed)
        .find(|&k| speed(k) == 0.0)
        .expect("the hold stops");
    assert!((held..stopped).all(|k| speed(k + 1) <= speed(k) + 1e-9));
    assert!((stopped..resumed).all(|k| speed(k) == 0.0 && x(k) == x(stopped)));
    assert!(speed(resumed + 80) > 0.0 && x(resumed + 80) > x(stopped));
    let last = rows.len() as u64 - 1;
    assert!((aborted..last).all(|k| speed(k + 1) <= speed(k) + 1e-9));
    assert!(speed(last) < 1e-9, "{}", speed(last));
    assert!(x(last) < 200.0 && report["end_position_mm"][0] == x(last));
    assert_verified(LONG, &trace, false);
}

/// A memory figure of a process (`VmRSS`, `VmHWM`: the peak), kB.
fn mem_kb(pid: u32, key: &str) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    status
        .lines()
        .find_map(|l| l.strip_prefix(key)?.strip_prefix(':'))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .expect(key)
}

#[test]
fn a_streamed_200_000_block_program_runs_in_constant_memory() {
    const BLOCKS: u32 = 200_000;
    /// Program lines before the first block.
    const HEADER: u32 = 2;
    /// The upload pauses after these blocks, so that the daemon's memory is measured at a
    /// standstill: the planner clones it keeps for the motion queued ahead come and go with
    /// that motion (up to 1 MB each with a full window of dense lines), and how much motion is
    /// queued while the machine moves depends on how fast the planning runs beside the other
    /// work of the machine.
    const PAUSES: [u32; 2] = [BLOCKS / 4, BLOCKS / 4 * 3];
    let d = Daemon::start("memory");
    let sim = d.axis_sim(&[]);
    let mut send = Command::new(BIN)
        .args(["send", "-", "--json", "--socket", &d.socket])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let pipe = send.stdin.take().unwrap();
    let (go_on, paused) = std::sync::mpsc::channel::<()>();
    // 2 m in 0.01 mm lines at 100 mm/s: 20 s of motion, more where the planning of a debug
    // build on a loaded machine cannot keep up (the machine then slows, it never starves).
    let writer = std::thread::spawn(move || {
        let mut w = BufWriter::new(pipe);
        writeln!(w, "G21 G90 G17 G94\nF6000").unwrap();
        for i in 1..=BLOCKS {
            writeln!(w, "G1 X{:.2}", f64::from(i) * 0.01).unwrap();
            if PAUSES.contains(&i) {
                w.flush().unwrap();
                paused.recv().unwrap();
            }
        }
        writeln!(w, "M2").unwrap();
    });
    let status = UnixStream::connect(&d.socket).unwrap();
    let mut replies = BufReader::new(&status);
    let mut status = || {
        (&status).write_all(b"STATUS\n").unwrap();
        let mut reply = String::new();
        replies.read_line(&mut reply).unwrap();
        json(&reply[3..])
    };
    let mut rss = Vec::new();
    // The most planner clones status showed.
    let mut clones = 0;
    for pause in PAUSES {
        // The last blocks before a pause wait in `contour send`'s buffer (64 KiB) and in the
        // path builder (which fits runs of up to 1000 lines) until more arrive: the machine
        // stops some thousand lines before the pause.
        let near = u64::from(HEADER + pause - 10_000);
        let (mut still, mut line) = (0, 0);
        wait_until("the machine stands at the pause", || {
            let s = status();
            clones = clones.max(s["planner_clones"].as_u64().unwrap_or(0));
            let at = s["line"].as_u64().unwrap();
            let standing = at >= near && at == line && s["feed_mm_s"] == 0.0;
            (still, line) = (if standing { still + 1 } else { 0 }, at);
            still >= 25
        });
        rss.push(mem_kb(d.child.id(), "VmRSS"));
        go_on.send(()).unwrap();
    }
    writer.join().unwrap();
    // The figures, for `--nocapture`.
    eprintln!(
        "daemon memory: VmRSS {} kB and {} kB at the pauses, peak VmHWM {} kB; at most {clones} \
         planner clones",
        rss[0],
        rss[1],
        mem_kb(d.child.id(), "VmHWM")
    );
    let (code, out, err) = text(send.wait_with_output().unwrap());
    assert_eq!(code, 0, "{out}\n{err}");
    let report = json(&out);
    assert_eq!(report["blocks"], BLOCKS);
    assert_eq!(report["timing"]["starved_cycles"], 0, "{report}");
    let (code, out, err) = finish(sim);
    assert_eq!(code, 0, "{out}\n{err}");
    assert_gap_free(&summaries(&out)[0]);
    assert!(
        rss[1] <= rss[0] + 3072,
        "VmRSS grew from {} kB after a quarter of the program to {} kB after three quarters",
        rss[0],
        rss[1]
    );
}

/// 400 mm in X at 100 mm/s: a hold's braking from there lasts 65 ms.
const FAST: &str = "G21 G90 G17\nG1 X400 F6000\nM2\n";

/// One request on an open protocol connection; its reply line.
fn request(stream: &UnixStream, replies: &mut BufReader<&UnixStream>, line: &str) -> String {
    let mut w = stream;
    w.write_all(format!("{line}\n").as_bytes()).unwrap();
    let mut reply = String::new();
    replies.read_line(&mut reply).unwrap();
    assert!(reply.starts_with("OK "), "{line}: {reply}");
    reply.trim_end().to_owned()
}

#[test]
fn a_resume_during_a_holds_braking_acts_within_12_ms_and_the_motion_goes_on() {
    /// 12 ms and one piece (2 ms) of motion, cycles.
    const SOON: u64 = 112;
    let d = Daemon::start("resume-braking");
    let trace = d.path("axis-sim.csv");
    let sim = d.axis_sim(&["--trace", &trace]);
    let file = d.write("fast.ngc", FAST);
    let send = d.send(&file);
    wait_for_cruise(&d, 100.0);
    let stream = UnixStream::connect(&d.socket).unwrap();
    stream.set_read_timeout(Some(TIMEOUT)).unwrap();
    let mut replies = BufReader::new(&stream);
    // The resume follows the hold's reply at once: a millisecond or two of motion later, while
    // the queued motion brakes.
    let (held, hold_asked) = effect(&request(&stream, &mut replies, "HOLD"));
    let (resumed, resume_asked) = effect(&request(&stream, &mut replies, "RESUME"));
    let status = json(&request(&stream, &mut replies, "STATUS")[3..]);
    for (acts, asked) in [(held, hold_asked), (resumed, resume_asked)] {
        assert!(
            acts >= asked && acts - asked <= SOON,
            "acts at {acts}, asked at {asked}"
        );
    }
    assert!(
        resumed > held,
        "the resume acts after the hold: {held}, {resumed}"
    );
    // Right after the cut the new tail was planned to the usual depth (not only the 10 ms it
    // is handed over with).
    let cut = &status["last_cut"];
    assert!(cut["handover_ahead_s"].as_f64().unwrap() > 0.0, "{status}");
    assert!(cut["refilled_ahead_s"].as_f64().unwrap() >= 0.2, "{status}");

    let (code, out, err) = finish(send);
    assert_eq!(code, 0, "{out}\n{err}");
    let report = json(&out);
    assert_eq!(report["outcome"], "completed");
    assert_eq!(report["timing"]["starved_cycles"], 0, "{report}");
    assert_eq!(report["end_position_mm"][0], 400.0);
    let (code, out, err) = finish(sim);
    assert_eq!(code, 0, "{out}\n{err}");
    assert_gap_free(&summaries(&out)[0]);

    let rows = columns(&trace);
    let speed = |k: u64| rows[k as usize][4];
    assert!(
        (speed(held - 1) - 100.0).abs() < 1e-9,
        "cruising at the hold"
    );
    // The hold brakes from its cycle; the speed rises again within 12 ms and a piece of the
    // resume's cycle (once the deceleration built until then is ramped out), never stopping.
    let rise = (held..resumed + SOON)
        .find(|&k| speed(k + 1) > speed(k) + 1e-9)
        .expect("the speed rises again within 12 ms and a piece of the resume");
    assert!(rise >= resumed - 1, "rises at {rise}, resumed at {resumed}");
    assert!(
        speed(rise) < 100.0 - 1e-3,
        "the hold braked: {}",
        speed(rise)
    );
    assert!((held..rise).all(|k| speed(k) > 1.0), "never stopped");
    assert_verified(FAST, &trace, true);
}
