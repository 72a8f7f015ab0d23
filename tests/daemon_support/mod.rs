//! Shared by the daemon's end-to-end tests (beside `tests/common`): a daemon on its own
//! socket and service, the client processes, replies and summaries. (Not every test file uses every helper.)
#![allow(dead_code)]

use serde_json::Value;
use std::io::{BufRead, BufReader, Write};
use std::os::unix::net::UnixStream;
use std::process::{Child, Command, Output, Stdio};
use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

pub use crate::common::BIN;
/// Generous: the VM is shared and noisy.
pub const TIMEOUT: Duration = Duration::from_secs(60);
/// One daemon test at a time (see the module docs).
pub static SERIAL: Mutex<()> = Mutex::new(());

pub fn dir(test: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("contour-daemon-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A daemon on its own socket and service; killed when dropped.
pub struct Daemon {
    pub child: Child,
    pub socket: String,
    pub service: String,
    pub dir: std::path::PathBuf,
    pub _turn: MutexGuard<'static, ()>,
}

impl Daemon {
    pub fn start(test: &str) -> Daemon {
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

    pub fn path(&self, name: &str) -> String {
        self.dir.join(name).to_string_lossy().into_owned()
    }

    pub fn write(&self, name: &str, text: &str) -> String {
        let p = self.path(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    /// `contour axis-sim` on this daemon's service, JSON summaries on stdout.
    pub fn axis_sim(&self, extra: &[&str]) -> Child {
        Command::new(BIN)
            .args(["axis-sim", "--json", "--timeout-s", "120"])
            .args(["--service-name", &self.service])
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    }

    pub fn send(&self, file: &str) -> Child {
        Command::new(BIN)
            .args(["send", file, "--json", "--socket", &self.socket])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    }

    pub fn ctl(&self, args: &[&str]) -> (i32, String, String) {
        let out = Command::new(BIN)
            .arg("ctl")
            .args(args)
            .args(["--socket", &self.socket])
            .output()
            .unwrap();
        text(out)
    }

    pub fn status(&self) -> Value {
        let (code, out, err) = self.ctl(&["status"]);
        assert_eq!(code, 0, "{err}");
        json(&out)
    }

    /// Raw protocol: writes `bytes`, then reads `replies` reply lines.
    pub fn talk(&self, bytes: &[u8], replies: usize) -> Vec<String> {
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

pub fn wait_until(what: &str, mut cond: impl FnMut() -> bool) {
    let start = Instant::now();
    while !cond() {
        assert!(start.elapsed() < TIMEOUT, "timed out waiting until {what}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

pub fn text(out: Output) -> (i32, String, String) {
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

pub fn finish(child: Child) -> (i32, String, String) {
    text(child.wait_with_output().unwrap())
}

pub fn json(text: &str) -> Value {
    serde_json::from_str(text.trim()).unwrap_or_else(|e| panic!("{e}: {text}"))
}

/// The axis-sim's summaries, one per program.
pub fn summaries(out: &str) -> Vec<Value> {
    out.lines().map(json).collect()
}

pub fn assert_gap_free(a: &Value) {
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
pub fn shared_columns(path: &str) -> Vec<String> {
    crate::common::trace(path)
        .rows
        .iter()
        .map(|r| {
            let [x, y, z, ..] = r.position;
            format!("{},{x},{y},{z},{}", r.t_s, r.line)
        })
        .collect()
}

/// 200 mm in X at 40 mm/s: about 5 s of motion to act on.
pub const LONG: &str = "G21 G90 G17\nG1 X100 F2400\nG1 X200\nM2\n";

pub fn wait_for_motion(d: &Daemon) -> Value {
    let mut s = Value::Null;
    wait_until("the program moves", || {
        s = d.status();
        s["state"] == "running" && s["feed_mm_s"].as_f64().unwrap() > 1.0
    });
    s
}

/// Waits until the program cruises at `feed_mm_s` (where a control changes the motion at
/// once: accelerating, the first moments of a braking can coincide with the plan).
pub fn wait_for_cruise(d: &Daemon, feed_mm_s: f64) -> Value {
    let mut s = Value::Null;
    wait_until("the program cruises", || {
        s = d.status();
        s["state"] == "running" && s["feed_mm_s"].as_f64() == Some(feed_mm_s)
    });
    s
}
