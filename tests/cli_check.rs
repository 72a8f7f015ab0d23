//! `contour check` end to end: diagnostics format with source line and caret, all errors
//! reported, exit codes, `--json`.

mod common;

use common::{Ran, contour, write};
use std::process::Command;

#[test]
fn reports_every_error_with_line_and_caret() {
    let p = write(
        "bad.ngc",
        b"G21 G90\nG1 X1 F100\nG1 X1.2.3\nG2 X5 Y0\nG1 X[1+\nM2\n",
    );
    let Ran {
        code, stderr: err, ..
    } = contour(&["check", &p]);
    assert_eq!(code, 1);
    assert!(
        err.contains(&format!(
            "{p}:3:8: error[bad-char]: unexpected '.'\n    G1 X1.2.3\n           ^"
        )),
        "{err}"
    );
    assert!(
        err.contains(&format!(
            "{p}:4:1: error[arc-geometry]: R i j k words all missing for arc"
        )),
        "{err}"
    );
    assert!(err.contains(&format!("{p}:5:")), "{err}");
}

#[test]
fn clean_program_exits_zero_and_json_counts() {
    let p = write("ok.ngc", b"G21 G90 G1 X1 F100\nG2 X3 Y0 I1 J0\nM2\n");
    let Ran {
        code, stdout: out, ..
    } = contour(&["check", "--json", &p]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["errors"], 0);
    assert_eq!(v["files"][0]["moves"], 2);
    assert_eq!(v["files"][0]["dialect"], "linuxcnc");
}

#[test]
fn usage_and_io_errors_exit_two() {
    assert_eq!(contour(&["check", "/nonexistent/file.ngc"]).code, 2);
    assert_eq!(contour(&["check"]).code, 2);
    let p = write("d.ngc", b"G1 X1 F1\nM2\n");
    assert_eq!(contour(&["check", "--dialect", "heidenhain", &p]).code, 2);
    let m = write("m.toml", b"[axes.x]\nmax_acel = 5\n");
    let Ran {
        code, stderr: err, ..
    } = contour(&["check", "--machine", &m, &p]);
    assert_eq!(code, 2);
    assert!(err.contains("max_acel"), "{err}");
}

#[test]
fn strict_turns_unused_words_into_errors() {
    let p = write("u.ngc", b"G1 X1 F100 I3\nM2\n");
    assert_eq!(contour(&["check", &p]).code, 0);
    assert_eq!(contour(&["check", "--strict", &p]).code, 1);
}

#[test]
fn simulate_writes_the_trace_contract_and_verifies() {
    let p = write(
        "sim.ngc",
        b"G21 G90 G1 X10 F1200\nG2 X20 Y0 I5 J0\nG0 Z5\nM2\n",
    );
    let trace = write("sim.csv", b"");
    let Ran {
        code,
        stdout: out,
        stderr: err,
    } = contour(&["simulate", "--verify", "--json", "--trace", &trace, &p]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["blocks"], 3);
    assert_eq!(v["verify"]["ok"], true);
    let header = std::fs::read_to_string(&trace).unwrap();
    assert_eq!(header.lines().next(), Some("t,x,y,z,v,line"));
    let rows = common::trace(&trace).rows;
    assert_eq!(rows.len() as u64, v["samples"].as_u64().unwrap());
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(
            r.t_s.to_bits(),
            (k as f64 * 125e-6).to_bits(),
            "t = k*T from the integer k"
        );
    }
    let last = rows.last().unwrap();
    assert_eq!(
        (last.position[..3].to_vec(), last.speed_mm_s),
        (vec![20.0, 0.0, 5.0], 0.0)
    );
    assert_eq!((rows[0].line, last.line), (1, 3));
}

#[test]
fn plan_prints_the_summary() {
    let p = write("plan.ngc", b"G1 X100 F6000\nY100\nM2\n");
    let Ran {
        code, stdout: out, ..
    } = contour(&["plan", "--json", &p]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["blocks"], 2);
    assert!((v["path_length_mm"].as_f64().unwrap() - 200.0).abs() < 1e-9);
    let (t, bound) = (
        v["duration_s"].as_f64().unwrap(),
        v["lower_bound_s"].as_f64().unwrap(),
    );
    assert!(t >= bound && t < 1.5 * bound, "{t} vs {bound}");
}

/// A reader that stops early (`contour simulate F --trace /dev/stdout | head`) ends the
/// process by SIGPIPE, as for other command-line tools, not with a panic.
#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    use std::io::Read;
    use std::os::unix::process::ExitStatusExt;
    let mut child = Command::new(common::BIN)
        .args([
            "simulate",
            "gcode-samples/pocket-arcs.ngc",
            "--trace",
            "/dev/stdout",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut head = [0u8; 64];
    child.stdout.take().unwrap().read_exact(&mut head).unwrap();
    // The read end is closed here; the trace still has 650 000 rows to write.
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    const SIGPIPE: i32 = 13;
    assert_eq!(out.status.signal(), Some(SIGPIPE), "{:?}", out.status);
}

#[test]
fn an_endless_loop_stops_at_the_machines_block_limit() {
    let machine = write(
        "limit.toml",
        b"[gcode]\nmax_replayed_blocks = 20000\nsubroutine_path = [\"subs\"]\n",
    );
    let p = write(
        "endless.ngc",
        b"G21 G91 F600\no1 while [1]\nG1 X1\no1 endwhile\nM2\n",
    );
    let start = std::time::Instant::now();
    let Ran {
        code, stderr: err, ..
    } = contour(&["check", "--machine", &machine, &p]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains(&format!(
            "{p}:4:1: error[flow-limit]: more than 20000 blocks"
        )),
        "{err}"
    );
    assert!(start.elapsed().as_secs() < 30);
}

#[test]
fn file_subroutines_come_from_the_machines_subroutine_path() {
    let machine = write(
        "subs-machine.toml",
        b"[gcode]\nsubroutine_path = [\"subs\"]\n",
    );
    let dir = std::path::Path::new(&machine).with_file_name("subs");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("hole.ngc"),
        "o<hole> sub\nG0 X#1 Y#2\nG1 Z-1 F100\nG2 X1\nG0 Z1\no<hole> endsub\n",
    )
    .unwrap();
    let p = write(
        "holes.ngc",
        b"G21 G90\no<hole> call [1] [2]\no<hole> call [3] [4]\nM2\n",
    );
    let Ran {
        code, stderr: err, ..
    } = contour(&["check", "--machine", &machine, &p]);
    assert_eq!(code, 1);
    // The error inside the file is reported at each call, with the file's place.
    let sub = dir.join("hole.ngc");
    assert!(
        err.contains(&format!(
            "{p}:2:1: error[arc-geometry]: {}:4:1: R i j k words all missing for arc",
            sub.display()
        )),
        "{err}"
    );
    assert!(err.contains("o<hole> call [1] [2]"), "{err}");
    let Ran {
        code, stdout: out, ..
    } = contour(&["check", "--json", &p]);
    assert_eq!(code, 1);
    assert!(out.contains("undefined-sub"), "{out}");
}
