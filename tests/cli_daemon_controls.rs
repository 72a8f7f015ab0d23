//! `contour ctl` against a running daemon, in cycles: overrides, holds, resumes and aborts act
//! at the cycle their reply states and leave the motion before it alone; a streamed program
//! of 200 000 blocks runs in constant memory. Same set-up as `cli_daemon.rs`.

mod common;
mod daemon_support;

use contour::gcode::Dialect;
use contour::gcode::command::Command as GCommand;
use contour::gcode::program::{Output as GOutput, Program};
use contour::machine::Machine;
use contour::plan::Path;
use daemon_support::*;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::os::unix::net::UnixStream;
use std::process::{Command, Stdio};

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
    let samples: Vec<[f64; 6]> = common::trace(trace)
        .rows
        .iter()
        .map(|r| r.position)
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
    let speed: Vec<f64> = common::trace(&trace)
        .rows
        .iter()
        .map(|r| r.speed_mm_s)
        .collect();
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
    let rows = common::trace(&trace).rows;
    let x = |k: u64| rows[k as usize].position[0];
    let speed = |k: u64| rows[k as usize].speed_mm_s;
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

    let rows = common::trace(&trace).rows;
    let speed = |k: u64| rows[k as usize].speed_mm_s;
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
