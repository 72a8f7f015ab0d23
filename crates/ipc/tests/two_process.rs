//! Two real processes over real shared memory.
//!
//! The test binary re-executes itself as the peer process: the child runs the test
//! `child_process_entry` with `CONTOUR_IPC_TEST_ROLE` naming its role. In the parent that
//! test does nothing. Parent and child talk about progress over the child's stdin/stdout
//! (lines starting with `@ipc `), never over the transport under test.

use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::thread;
use std::time::{Duration, Instant};

use contour_ipc::{
    DEFAULT_BUFFER_SIZE, FLAG_END_OF_PROGRAM, FLAG_HOLD, IpcConfig, IpcError, PeerMonitor,
    PeerState, PortKind, Setpoint, SetpointPublisher, SetpointSubscriber,
};

const ROLE_VAR: &str = "CONTOUR_IPC_TEST_ROLE";
const MACHINE_VAR: &str = "CONTOUR_IPC_TEST_MACHINE";
const COUNT_VAR: &str = "CONTOUR_IPC_TEST_COUNT";
const ISOLATED_VAR: &str = "CONTOUR_IPC_TEST_ISOLATED";
const CHILD_TEST: &str = "child_process_entry";

/// Setpoints per streaming test.
const STREAM_COUNT: u64 = 100_000;
/// At most this many setpoints in flight (half the default subscriber buffer), so a slow
/// consumer on a busy machine loses nothing in the lossless tests.
const WINDOW: u64 = DEFAULT_BUFFER_SIZE as u64 / 2;
/// The receiver acknowledges every this many setpoints.
const ACK_EVERY: u64 = 256;
/// Generous limit for anything that waits on the other process.
const PATIENCE: Duration = Duration::from_secs(60);

// ---------------------------------------------------------------------------------------
// Shared helpers
// ---------------------------------------------------------------------------------------

/// A machine name no other test (in this or another process) uses.
fn unique_machine(tag: &str) -> String {
    static COUNTER: AtomicU32 = AtomicU32::new(0);
    format!(
        "test-{tag}-{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    )
}

/// An iceoryx2 root directory of the machine's own. Every iceoryx2 node cleans up the dead
/// nodes it finds under its root when it is created, so tests that check what stays
/// registered after a SIGKILL use a root that no concurrently running test shares.
fn isolated_config(machine: &str) -> IpcConfig {
    let root = isolated_root(machine);
    let mut config = IpcConfig::default();
    use contour_ipc::iceoryx2::prelude::{Path, SemanticString};
    let path = Path::new(root.as_bytes()).expect("root path");
    config.iceoryx2.global.set_root_path(&path);
    config
}

fn isolated_root(machine: &str) -> String {
    format!(
        "{}/contour-ipc-tests/{machine}/",
        std::env::temp_dir().display()
    )
}

fn splitmix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

/// The setpoint with sequence number `seq` out of `total`: varied content, including raw
/// random bit patterns (NaNs with payloads, infinities, subnormals) and signed zeros, so
/// that only a bit-exact transport passes.
fn expected(seq: u64, total: u64) -> Setpoint {
    let mut r = splitmix(seq ^ 0x00c0_ffee);
    let mut next = || {
        r = splitmix(r);
        r
    };
    let mut value = |i: usize| -> f64 {
        let bits = next();
        match (seq + i as u64) % 7 {
            0 => f64::from_bits(bits),
            1 => (bits >> 11) as f64 * 1e-9 - 4000.0,
            2 => -((bits >> 40) as f64) / 3.0,
            3 => [
                -0.0,
                0.0,
                f64::MIN_POSITIVE / 8.0,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::from_bits(0x7ff8_dead_beef_0001),
                f64::MAX,
                f64::EPSILON,
            ][(bits % 8) as usize],
            _ => (seq as f64) * 0.001 + i as f64,
        }
    };
    let mut sp = Setpoint {
        seq,
        t_ns: seq * 125_000,
        line: (seq / 40) as u32 + 1,
        flags: 0,
        ..Setpoint::default()
    };
    for i in 0..6 {
        sp.pos[i] = value(i);
        sp.vel[i] = value(i + 6);
        sp.acc[i] = value(i + 12);
    }
    if (seq / 5000) % 7 == 3 {
        sp.flags |= FLAG_HOLD;
    }
    if seq + 1 == total {
        sp.flags |= FLAG_END_OF_PROGRAM;
    }
    sp
}

/// Receives `total` setpoints in order and bit-identical to [`expected`], calling `ack`
/// with the running count every [`ACK_EVERY`]. Returns an error text instead of panicking,
/// so the child can report it.
fn receive_all(
    sub: &mut SetpointSubscriber,
    total: u64,
    mut ack: impl FnMut(u64),
) -> Result<(), String> {
    let mut next = 0u64;
    let mut last_progress = Instant::now();
    loop {
        sub.wait(Duration::from_millis(100))
            .map_err(|e| format!("wait: {e}"))?;
        while let Some(sp) = sub.try_receive().map_err(|e| format!("receive: {e}"))? {
            if sp.seq != next {
                return Err(format!("expected seq {next}, got {}", sp.seq));
            }
            let want = expected(next, total);
            if !sp.bit_eq(&want) {
                return Err(format!(
                    "setpoint {next} differs: got {sp:?}, want {want:?}"
                ));
            }
            next += 1;
            last_progress = Instant::now();
            if next.is_multiple_of(ACK_EVERY) || next == total {
                ack(next);
            }
            if sp.has_flag(FLAG_END_OF_PROGRAM) {
                return if next == total && sub.missed() == 0 {
                    Ok(())
                } else {
                    Err(format!(
                        "end of program after {next} of {total}, missed {}",
                        sub.missed()
                    ))
                };
            }
        }
        if last_progress.elapsed() > PATIENCE {
            return Err(format!("no setpoint for {PATIENCE:?} after {next}"));
        }
    }
}

/// Publishes `total` setpoints, keeping at most [`WINDOW`] unacknowledged.
fn publish_all(
    publisher: &mut SetpointPublisher,
    total: u64,
    acked: &AtomicU64,
) -> Result<(), String> {
    for seq in 0..total {
        let start = Instant::now();
        while seq - acked.load(Ordering::Acquire).min(seq) >= WINDOW {
            if start.elapsed() > PATIENCE {
                return Err(format!("no acknowledgement for {PATIENCE:?} at {seq}"));
            }
            thread::sleep(Duration::from_micros(50));
        }
        let reached = publisher
            .publish(&expected(seq, total))
            .map_err(|e| format!("publish {seq}: {e}"))?;
        if reached != 1 {
            return Err(format!("setpoint {seq} reached {reached} subscribers"));
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// The child side
// ---------------------------------------------------------------------------------------

fn say(line: &str) {
    println!("@ipc {line}");
}

fn child_fail(what: &str) -> ! {
    say(&format!("fail {what}"));
    std::process::exit(3)
}

fn child_env(name: &str) -> String {
    std::env::var(name).unwrap_or_else(|_| child_fail(&format!("{name} not set")))
}

/// Sleeps until the parent kills the process (with a bound, should the parent die).
fn hang() -> ! {
    thread::sleep(Duration::from_secs(120));
    child_fail("was not killed within 120 s")
}

/// Entry point of the child process; a no-op in the parent.
#[test]
fn child_process_entry() {
    let Ok(role) = std::env::var(ROLE_VAR) else {
        return;
    };
    let machine = child_env(MACHINE_VAR);
    let count: u64 = child_env(COUNT_VAR)
        .parse()
        .unwrap_or_else(|_| child_fail("bad count"));
    let config = if std::env::var_os(ISOLATED_VAR).is_some() {
        isolated_config(&machine)
    } else {
        IpcConfig::default()
    };
    match role.as_str() {
        "receive_all" => {
            let mut sub = SetpointSubscriber::new(&machine, &config)
                .unwrap_or_else(|e| child_fail(&format!("subscriber: {e}")));
            say("ready");
            match receive_all(&mut sub, count, |n| say(&format!("ack {n}"))) {
                Ok(()) => say(&format!("done {count} missed {}", sub.missed())),
                Err(e) => child_fail(&e),
            }
        }
        "publish_all" => {
            let mut publisher = SetpointPublisher::new(&machine, &config)
                .unwrap_or_else(|e| child_fail(&format!("publisher: {e}")));
            if !publisher.wait_for_subscribers(1, PATIENCE) {
                child_fail("no subscriber");
            }
            let acked = Arc::new(AtomicU64::new(0));
            let acked_in = Arc::clone(&acked);
            thread::spawn(move || {
                for line in std::io::stdin().lock().lines().map_while(Result::ok) {
                    if let Some(n) = line.strip_prefix("ack ").and_then(|n| n.parse().ok()) {
                        acked_in.store(n, Ordering::Release);
                    }
                }
            });
            if let Err(e) = publish_all(&mut publisher, count, &acked) {
                child_fail(&e);
            }
            say("published");
            // Stay until the parent has everything, so the end is not a departure race.
            let start = Instant::now();
            while acked.load(Ordering::Acquire) < count && start.elapsed() < PATIENCE {
                thread::sleep(Duration::from_millis(1));
            }
            say("done");
        }
        "publish_then_hang" => {
            let mut publisher = SetpointPublisher::new(&machine, &config)
                .unwrap_or_else(|e| child_fail(&format!("publisher: {e}")));
            if !publisher.wait_for_subscribers(1, PATIENCE) {
                child_fail("no subscriber");
            }
            for seq in 0..count {
                // `count + 1`: none of these carries the end-of-program flag.
                if let Err(e) = publisher.publish(&expected(seq, count + 1)) {
                    child_fail(&e.to_string());
                }
            }
            say(&format!("published {count}"));
            hang();
        }
        "subscribe_then_hang" => {
            let _sub = SetpointSubscriber::new(&machine, &config)
                .unwrap_or_else(|e| child_fail(&format!("subscriber: {e}")));
            say("ready");
            hang();
        }
        other => child_fail(&format!("unknown role {other}")),
    }
}

// ---------------------------------------------------------------------------------------
// The parent side
// ---------------------------------------------------------------------------------------

/// A child process running one role; killed and reaped on drop.
struct Peer {
    child: Child,
    stdin: Option<ChildStdin>,
    lines: Receiver<String>,
    acked: Arc<AtomicU64>,
    stderr: Arc<std::sync::Mutex<String>>,
}

impl Peer {
    fn spawn(role: &str, machine: &str, count: u64) -> Peer {
        Self::spawn_with(role, machine, count, false)
    }

    fn spawn_isolated(role: &str, machine: &str, count: u64) -> Peer {
        Self::spawn_with(role, machine, count, true)
    }

    fn spawn_with(role: &str, machine: &str, count: u64, isolated: bool) -> Peer {
        let exe = std::env::current_exe().expect("test binary path");
        let mut command = Command::new(exe);
        if isolated {
            command.env(ISOLATED_VAR, "1");
        }
        let mut child = command
            .args([
                CHILD_TEST,
                "--exact",
                "--nocapture",
                "--test-threads=1",
                "-q",
            ])
            .env(ROLE_VAR, role)
            .env(MACHINE_VAR, machine)
            .env(COUNT_VAR, count.to_string())
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn the child process");
        let stdout = child.stdout.take().expect("child stdout");
        let mut stderr_pipe = child.stderr.take().expect("child stderr");
        let (tx, lines) = channel();
        let acked = Arc::new(AtomicU64::new(0));
        let acked_in = Arc::clone(&acked);
        thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                let Some(msg) = line.strip_prefix("@ipc ") else {
                    continue; // libtest's own output
                };
                if let Some(n) = msg.strip_prefix("ack ").and_then(|n| n.parse().ok()) {
                    acked_in.store(n, Ordering::Release);
                } else if tx.send(msg.to_owned()).is_err() {
                    break;
                }
            }
        });
        let stderr = Arc::new(std::sync::Mutex::new(String::new()));
        let stderr_in = Arc::clone(&stderr);
        thread::spawn(move || {
            let mut text = String::new();
            let _ = stderr_pipe.read_to_string(&mut text);
            *stderr_in.lock().unwrap() = text;
        });
        Peer {
            stdin: child.stdin.take(),
            child,
            lines,
            acked,
            stderr,
        }
    }

    /// The next message of the child; panics with the child's output on failure.
    fn expect_line(&mut self, prefix: &str) -> String {
        match self.lines.recv_timeout(PATIENCE) {
            Ok(line) if line.starts_with(prefix) => line,
            Ok(line) => self.fail(&format!("expected {prefix:?}, child said {line:?}")),
            Err(RecvTimeoutError::Timeout) => self.fail(&format!("no {prefix:?} from child")),
            Err(RecvTimeoutError::Disconnected) => {
                self.fail(&format!("child ended before {prefix:?}"))
            }
        }
    }

    fn send_ack(&mut self, n: u64) {
        if let Some(stdin) = self.stdin.as_mut() {
            let _ = writeln!(stdin, "ack {n}");
        }
    }

    fn fail(&mut self, what: &str) -> ! {
        let _ = self.child.kill();
        let _ = self.child.wait();
        thread::sleep(Duration::from_millis(100));
        let stderr = self.stderr.lock().unwrap().clone();
        panic!("{what}\n--- child stderr ---\n{stderr}");
    }

    fn kill_and_reap(&mut self) {
        self.child.kill().expect("SIGKILL the child");
        let status = self.child.wait().expect("reap the child");
        assert!(!status.success(), "the child was killed: {status}");
    }

    fn finish(&mut self) {
        let status = self.child.wait().expect("wait for the child");
        if !status.success() {
            self.fail(&format!("child exited with {status}"));
        }
    }
}

impl Drop for Peer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn stream_to_child(tag: &str, publisher_first: bool) {
    let machine = unique_machine(tag);
    let config = IpcConfig::default();
    let (mut publisher, mut peer) = if publisher_first {
        let publisher = SetpointPublisher::new(&machine, &config).expect("publisher");
        let mut peer = Peer::spawn("receive_all", &machine, STREAM_COUNT);
        peer.expect_line("ready");
        (publisher, peer)
    } else {
        let mut peer = Peer::spawn("receive_all", &machine, STREAM_COUNT);
        peer.expect_line("ready");
        let publisher = SetpointPublisher::new(&machine, &config).expect("publisher");
        (publisher, peer)
    };
    assert!(publisher.wait_for_subscribers(1, PATIENCE), "no subscriber");
    assert_eq!(publisher.check_subscribers(), PeerState::Connected(1));
    let acked = Arc::clone(&peer.acked);
    if let Err(e) = publish_all(&mut publisher, STREAM_COUNT, &acked) {
        peer.fail(&e);
    }
    let done = peer.expect_line("done");
    assert_eq!(done, format!("done {STREAM_COUNT} missed 0"));
    peer.finish();
}

#[test]
fn streams_100k_setpoints_to_a_subscriber_started_after_the_publisher() {
    stream_to_child("pub-first", true);
}

#[test]
fn streams_100k_setpoints_to_a_subscriber_started_before_the_publisher() {
    stream_to_child("sub-first", false);
}

#[test]
fn receives_100k_setpoints_from_a_publisher_process() {
    let machine = unique_machine("from-child");
    let mut sub = SetpointSubscriber::new(&machine, &IpcConfig::default()).expect("subscriber");
    assert_eq!(sub.check_publisher(), PeerState::NotYetConnected);
    let mut peer = Peer::spawn("publish_all", &machine, STREAM_COUNT);
    assert!(sub.wait_for_publisher(PATIENCE), "no publisher");
    // Acknowledge through the child's stdin while receiving.
    let mut stdin = peer.stdin.take().expect("child stdin");
    let result = receive_all(&mut sub, STREAM_COUNT, |n| {
        let _ = writeln!(stdin, "ack {n}");
    });
    peer.stdin = Some(stdin);
    if let Err(e) = result {
        peer.fail(&e);
    }
    peer.send_ack(STREAM_COUNT);
    peer.expect_line("published");
    peer.expect_line("done");
    peer.finish();
    assert_eq!(sub.missed(), 0);
}

#[test]
fn subscriber_detects_a_killed_publisher_and_a_new_one_takes_over() {
    const SENT: u64 = 1000;
    let machine = unique_machine("dead-pub");
    let config = isolated_config(&machine);
    let mut sub = SetpointSubscriber::new(&machine, &config).expect("subscriber");
    let mut peer = Peer::spawn_isolated("publish_then_hang", &machine, SENT);
    peer.expect_line(&format!("published {SENT}"));

    let mut next = 0;
    let start = Instant::now();
    while next < SENT {
        assert!(start.elapsed() < PATIENCE, "received only {next} of {SENT}");
        sub.wait(Duration::from_millis(100)).expect("wait");
        while let Some(sp) = sub.try_receive().expect("receive") {
            assert!(sp.bit_eq(&expected(next, SENT + 1)), "setpoint {next}");
            next += 1;
        }
    }
    assert_eq!(sub.check_publisher(), PeerState::Connected(1));

    peer.kill_and_reap();
    // Until some process cleans up, the dead publisher is still registered.
    assert_eq!(sub.publisher_count(), 1);
    assert_eq!(sub.check_publisher(), PeerState::Lost);
    assert_eq!(sub.publisher_count(), 0);
    // The cleanup announced the dead notifier to the listener.
    let wakeup = sub
        .wait(Duration::from_secs(5))
        .expect("wait after the kill");
    assert!(wakeup.publisher_left, "{wakeup:?}");
    assert_eq!(sub.try_receive().expect("receive after the kill"), None);

    // A new interpolator for the same machine starts without manual cleanup and the old
    // subscriber receives from it (seq restarts: not counted as a loss).
    let mut publisher = SetpointPublisher::new(&machine, &config).expect("new publisher");
    assert!(sub.wait_for_publisher(PATIENCE));
    for seq in 0..10 {
        assert_eq!(publisher.publish(&expected(seq, 10)).expect("publish"), 1);
    }
    for seq in 0..10 {
        let sp = sub.try_receive().expect("receive").expect("a setpoint");
        assert!(sp.bit_eq(&expected(seq, 10)));
    }
    assert_eq!(sub.missed(), 0);
    drop((publisher, sub, peer));
    let _ = std::fs::remove_dir_all(isolated_root(&machine));
}

#[test]
fn publisher_detects_a_killed_subscriber_without_blocking() {
    let machine = unique_machine("dead-sub");
    let config = isolated_config(&machine);
    let mut publisher = SetpointPublisher::new(&machine, &config).expect("publisher");
    assert_eq!(publisher.check_subscribers(), PeerState::NotYetConnected);
    let mut peer = Peer::spawn_isolated("subscribe_then_hang", &machine, 0);
    peer.expect_line("ready");
    assert!(publisher.wait_for_subscribers(1, PATIENCE));
    assert_eq!(publisher.check_subscribers(), PeerState::Connected(1));
    for seq in 0..100 {
        assert_eq!(publisher.publish(&expected(seq, 0)).expect("publish"), 1);
    }

    peer.kill_and_reap();
    // The dead subscriber's buffer overflows safely: far more than its 4096 slots.
    let start = Instant::now();
    for seq in 100..20_100 {
        publisher
            .publish(&expected(seq, 0))
            .expect("publish to a dead subscriber");
    }
    assert!(start.elapsed() < PATIENCE);
    assert_eq!(publisher.subscriber_state(), PeerState::Connected(1));

    // A monitor in a non-real-time thread cleans up; the cheap check then sees the loss.
    let monitor_machine = machine.clone();
    let counts = thread::spawn(move || {
        let mut monitor = PeerMonitor::new(&monitor_machine, &isolated_config(&monitor_machine))
            .expect("monitor");
        monitor.check()
    })
    .join()
    .expect("monitor thread");
    assert_eq!(counts.subscribers, 0);
    assert_eq!(counts.publishers, 1);
    assert_eq!(publisher.subscriber_state(), PeerState::Lost);
    assert_eq!(publisher.check_subscribers(), PeerState::Lost);
    assert_eq!(publisher.publish(&expected(20_100, 0)).expect("publish"), 0);
    drop((publisher, peer));
    let _ = std::fs::remove_dir_all(isolated_root(&machine));
}

// ---------------------------------------------------------------------------------------
// One process, two nodes (still real shared memory)
// ---------------------------------------------------------------------------------------

#[test]
fn publisher_without_subscriber_never_blocks() {
    let machine = unique_machine("no-sub");
    let mut publisher = SetpointPublisher::new(&machine, &IpcConfig::default()).expect("pub");
    let start = Instant::now();
    for seq in 0..20_000 {
        assert_eq!(publisher.publish(&expected(seq, 0)).expect("publish"), 0);
    }
    assert!(start.elapsed() < PATIENCE);
    assert_eq!(publisher.check_subscribers(), PeerState::NotYetConnected);
    assert!(!publisher.wait_for_subscribers(1, Duration::from_millis(20)));
}

#[test]
fn slow_subscriber_loses_the_oldest_and_counts_the_gap() {
    let machine = unique_machine("slow");
    let config = IpcConfig {
        buffer_size: 64,
        notify_every: 16,
        ..IpcConfig::default()
    };
    let mut sub = SetpointSubscriber::new(&machine, &config).expect("subscriber");
    let mut publisher = SetpointPublisher::new(&machine, &config).expect("publisher");
    assert_eq!(publisher.publish(&expected(0, 0)).expect("publish"), 1);
    assert_eq!(sub.try_receive().expect("receive").map(|s| s.seq), Some(0));
    for seq in 1..1000 {
        assert_eq!(publisher.publish(&expected(seq, 0)).expect("publish"), 1);
    }
    let wakeup = sub.wait(Duration::from_secs(1)).expect("wait");
    assert!(wakeup.setpoints, "{wakeup:?}");
    let mut got = Vec::new();
    while let Some(sp) = sub.try_receive().expect("receive") {
        assert!(sp.bit_eq(&expected(sp.seq, 0)));
        got.push(sp.seq);
    }
    assert_eq!(got, (1000 - 64..1000).collect::<Vec<_>>());
    assert_eq!(sub.missed(), 1000 - 64 - 1);
}

#[test]
fn clean_publisher_shutdown_wakes_the_subscriber() {
    let machine = unique_machine("clean");
    let config = IpcConfig::default();
    let mut sub = SetpointSubscriber::new(&machine, &config).expect("subscriber");
    let publisher = SetpointPublisher::new(&machine, &config).expect("publisher");
    let wakeup = sub.wait(Duration::from_secs(1)).expect("wait");
    assert!(wakeup.publisher_joined, "{wakeup:?}");
    assert_eq!(sub.check_publisher(), PeerState::Connected(1));
    drop(publisher);
    let wakeup = sub.wait(Duration::from_secs(1)).expect("wait");
    assert!(wakeup.publisher_left, "{wakeup:?}");
    assert_eq!(sub.check_publisher(), PeerState::Lost);
    let wakeup = sub.wait(Duration::from_millis(10)).expect("wait");
    assert!(wakeup.is_timeout(), "{wakeup:?}");
}

#[test]
fn a_second_publisher_for_the_same_machine_is_refused() {
    let machine = unique_machine("two-pubs");
    let config = IpcConfig::default();
    let _first = SetpointPublisher::new(&machine, &config).expect("first publisher");
    let err = SetpointPublisher::new(&machine, &config).expect_err("second publisher");
    assert!(
        matches!(
            err,
            IpcError::Port {
                port: PortKind::Publisher,
                ..
            }
        ),
        "{err:?}"
    );
    let text = err.to_string();
    assert!(
        text.contains(&format!("contour/{machine}/setpoints")),
        "{text}"
    );
    assert!(text.contains("another interpolator"), "{text}");
}

#[test]
fn mismatched_buffer_sizes_give_a_clear_error() {
    let machine = unique_machine("qos");
    let small = IpcConfig {
        buffer_size: 16,
        ..IpcConfig::default()
    };
    let _sub = SetpointSubscriber::new(&machine, &small).expect("subscriber");
    let err = SetpointPublisher::new(&machine, &IpcConfig::default()).expect_err("publisher");
    assert!(matches!(err, IpcError::Service { .. }), "{err:?}");
    let text = err.to_string();
    assert!(
        text.contains(&format!("contour/{machine}/setpoints")),
        "{text}"
    );
    assert!(text.contains("same IpcConfig"), "{text}");
}

#[test]
fn invalid_machine_names_are_errors_not_panics() {
    let config = IpcConfig::default();
    for bad in ["", "a/b", "caf\u{e9}", &"x".repeat(300)] {
        let err = SetpointPublisher::new(bad, &config).expect_err("publisher");
        assert!(
            matches!(err, IpcError::InvalidMachineName { .. }),
            "{err:?}"
        );
        let err = SetpointSubscriber::new(bad, &config).expect_err("subscriber");
        assert!(err.to_string().starts_with("invalid machine name"), "{err}");
    }
}
