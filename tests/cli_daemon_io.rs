//! The daemon with motion-synchronised I/O: the events of a streamed program reach a
//! separately started `contour axis-sim` over iceoryx2 at the cycles `contour simulate
//! --events` gives, and `contour ctl input` ends an M66 wait at the cycle its reply states.
//! Real processes, a real Unix socket; each test has its own socket and service name.
//! Same set-up as `cli_daemon.rs` (`daemon_support`).

mod common;
mod daemon_support;

use daemon_support::*;
use serde_json::Value;
use std::process::Command;

#[test]
fn io_events_reach_the_axis_sim_at_the_cycles_simulate_gives() {
    let d = Daemon::start("io");
    let program = "gcode-samples/sync-io.ngc";
    let sim = d.axis_sim(&[]);
    let (code, out, err) = finish(d.send(program));
    assert_eq!(code, 0, "{out}\n{err}");
    let (code, out, err) = finish(sim);
    assert_eq!(code, 0, "{out}\n{err}");
    let a = &summaries(&out)[0];
    assert_gap_free(a);
    let events = d.path("events.csv");
    let (code, _, err) = text(
        Command::new(BIN)
            .args(["simulate", program, "--events", &events])
            .output()
            .unwrap(),
    );
    assert_eq!(code, 0, "{err}");
    let want: Vec<String> = std::fs::read_to_string(&events)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            format!("{} {} {} {}", c[0], c[3], c[5], c[2])
        })
        .collect();
    let got: Vec<String> = a["io_events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            format!(
                "{} {} {} {}",
                e["seq"],
                e["code"].as_str().unwrap(),
                e["channel"],
                e["line"]
            )
        })
        .collect();
    assert_eq!(got.len(), 10);
    assert_eq!(got, want);
    assert_eq!(a["outputs"]["digital"]["0"], 0.0, "{a}");
}

#[test]
fn an_input_set_through_ctl_ends_a_wait_where_the_reply_says() {
    let d = Daemon::start("input");
    let sim = d.axis_sim(&[]);
    // Wait up to 30 s for input 0 to rise, then move on.
    let file = d.write(
        "wait.ngc",
        "G21 G90\nG1 X5 F1200\nM66 P0 L1 Q30\nM64 P1\nG1 X10\nM2\n",
    );
    let send = d.send(&file);
    // At rest at X5, waiting.
    let mut st = Value::Null;
    wait_until("the motion waits at X5", || {
        st = d.status();
        st["position_mm"][0] == 5.0 && st["cycles"].as_u64().unwrap_or(0) > 8000
    });
    let (code, out, err) = d.ctl(&["input", "D0", "1"]);
    assert_eq!(code, 0, "{out}\n{err}");
    let cycle: u64 = out
        .split("at cycle ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{out}"));
    let (code, out, err) = finish(send);
    assert_eq!(code, 0, "{out}\n{err}");
    let report = json(&out);
    assert!(report["duration_s"].as_f64().unwrap() < 10.0, "{report}");
    let (code, out, err) = finish(sim);
    assert_eq!(code, 0, "{out}\n{err}");
    let a = &summaries(&out)[0];
    assert_gap_free(a);
    let events = a["io_events"].as_array().unwrap();
    assert_eq!(events.len(), 2, "{a}");
    // The wait's result, the input's level, where the control acts; M64 with it.
    assert_eq!(
        (events[0]["code"].as_str(), events[0]["value"].as_f64()),
        (Some("M66"), Some(1.0))
    );
    let seq = events[0]["seq"].as_u64().unwrap();
    assert!(seq >= cycle && seq <= cycle + 1, "{seq} vs {cycle}");
    assert_eq!(events[1]["seq"].as_u64(), Some(seq));
    assert_eq!(
        d.ctl(&["input", "D0", "2"]).0,
        1,
        "a digital input is 0 or 1"
    );
}
