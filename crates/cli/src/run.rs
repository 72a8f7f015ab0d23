//! `contour run`: plan a program, stream it through the real-time loop over iceoryx2 to a
//! spawned `contour axis-sim`, and print the combined summary.
//!
//! The program is planned completely first (as `contour simulate` plans it) and all pieces
//! are queued in the interpolator's ring before the loop starts, so the loop never starves.
//! The loop runs on its own thread (`contour-rt`, SCHED_FIFO and mlockall when permitted),
//! which also creates the iceoryx2 publisher (its ports are `!Send`): the daemon's thread,
//! [`spawn_rt_thread`]. Each cycle `k` is published as a [`contour_ipc::Setpoint`] with
//! `seq = k`, `t_ns = k·T`; the last one carries [`contour_ipc::FLAG_END_OF_PROGRAM`].
//!
//! Test hook: the hidden options `--inject-delay-us N --inject-every K` make the loop sleep
//! N µs after every K-th cycle (interp's `DelayHook`), forcing overruns and catch-up bursts;
//! `tests/cli_run.rs` checks that the stream stays gap-free and bit-identical with them.
//!
//! iceoryx2 0.10 allocates one small `Rc` per loaned sample inside
//! `SetpointPublisher::publish` (see `contour-ipc`; `send_copy` and `loan` do the same). The
//! real-time thread is marked for the real-time allocator (`contour_interp::rt_alloc`, the
//! `contour` binary's global allocator), so that `Rc` comes from a preallocated lock-free pool,
//! never from the system allocator; the summary's `alloc` reports the pool allocations and
//! any fallback to the system allocator (a nonzero `fallbacks` is printed as a warning).

use crate::planned::plan_file;
use crate::program::ProgramArgs;
use crate::rt_stats::{timing_json, warn_alloc};
use crate::{EXIT_FAILED, EXIT_USAGE};
use contour_engine::Timing;
use contour_engine::publish::spawn_rt_thread;
use contour_interp::{DelayHook, RtConfig, Runner, Stats, channel};
use contour_ipc::MAX_MACHINE_NAME_LEN;
use serde_json::{Value, json};
use std::path::{Path as FsPath, PathBuf};
use std::process::Stdio;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Options of `contour run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// The program.
    pub file: PathBuf,
    #[command(flatten)]
    pub program: ProgramArgs,
    /// Print one JSON object on stdout (timings in microseconds).
    #[arg(long)]
    pub json: bool,
    /// Do not spawn the axis simulator; publish on the machine's service to whoever
    /// subscribes.
    #[arg(long)]
    pub no_axis_sim: bool,
    /// Service (machine) name to publish on (tests).
    ///
    /// Default: `<machine>-run-<pid>` with the spawned axis-sim, the machine's name without
    /// it.
    #[arg(long, hide = true)]
    pub service_name: Option<String>,
    /// Trace file for the spawned axis-sim (`axis-sim --trace`).
    #[arg(long, hide = true)]
    pub axis_sim_trace: Option<PathBuf>,
    /// With --no-axis-sim: wait this long for a subscriber before streaming, s.
    #[arg(long, hide = true, default_value_t = 0.0)]
    pub wait_for_consumer_s: f64,
    /// Test hook: sleep this many µs inside the real-time loop every --inject-every
    /// cycles, to force overruns.
    #[arg(long, hide = true, default_value_t = 0)]
    pub inject_delay_us: u64,
    /// Test hook: cycles between two --inject-delay-us sleeps (0: never).
    #[arg(long, hide = true, default_value_t = 0)]
    pub inject_every: u64,
}

/// How long to wait for the spawned axis-sim to connect, and for it to finish afterwards.
const CHILD_TIMEOUT: Duration = Duration::from_secs(30);

/// What the real-time thread reports.
struct RtResult {
    stats: Stats,
    publish_errors: u64,
    unreached: u64,
}

/// What `contour run` needs of a planned program.
struct Planned {
    blocks: usize,
    path_length_mm: f64,
    duration_s: f64,
    pieces: Vec<contour_plan::Piece>,
    period_s: f64,
    period_us: u32,
    machine_name: String,
}

/// Reads and plans `file` as `contour simulate` does; `Err` is the exit code.
fn plan(file: &FsPath, args: &ProgramArgs) -> Result<Planned, u8> {
    let p = plan_file(file, args)?;
    Ok(Planned {
        blocks: p.moves,
        path_length_mm: p.programmed.length(),
        duration_s: p.plan.duration_s,
        pieces: p.plan.pieces,
        period_s: p.period_s,
        period_us: p.machine.interpolator.period_us,
        machine_name: p.machine.name,
    })
}

/// A service name unique to this process, derived from the machine's.
fn unique_service(machine: &str) -> String {
    let suffix = format!("-run-{}", std::process::id());
    let keep = MAX_MACHINE_NAME_LEN.saturating_sub(suffix.len());
    let base: String = machine.chars().take(keep).collect();
    format!("{}{suffix}", base.trim_end())
}

/// `contour run`: returns the exit code.
pub fn run(opts: &RunArgs) -> u8 {
    let (file, args) = (opts.file.as_path(), &opts.program);
    let p = match plan(file, args) {
        Ok(p) => p,
        Err(code) => return code,
    };
    let service = opts.service_name.clone().unwrap_or_else(|| {
        if opts.no_axis_sim {
            p.machine_name.clone()
        } else {
            unique_service(&p.machine_name)
        }
    });

    let mut child = None;
    if !opts.no_axis_sim {
        let exe = match std::env::current_exe() {
            Ok(e) => e,
            Err(e) => {
                eprintln!("contour: cannot find the contour executable: {e}");
                return EXIT_USAGE;
            }
        };
        let mut cmd = std::process::Command::new(exe);
        cmd.args(["axis-sim", "--json", "--service-name", &service]);
        if let Some(m) = &args.machine {
            cmd.arg("--machine").arg(m);
        }
        if let Some(t) = &opts.axis_sim_trace {
            cmd.arg("--trace").arg(t);
        }
        match cmd.stdout(Stdio::piped()).stdin(Stdio::null()).spawn() {
            Ok(c) => child = Some(c),
            Err(e) => {
                eprintln!("contour: cannot start axis-sim: {e}");
                return EXIT_USAGE;
            }
        }
    }

    // Queue the whole program: the loop never starves.
    let start = p
        .pieces
        .first()
        .map_or([0.0; 6], |piece| piece.sample(piece.t0_s).position);
    let (mut feeder, mut sampler) = channel(p.pieces.len() + 1, p.period_s, start);
    for piece in p.pieces {
        if feeder.push(piece).is_err() {
            unreachable!("the ring holds every piece");
        }
    }
    if feeder.end().is_err() {
        unreachable!("the ring holds the end too");
    }

    let abort = Arc::new(AtomicBool::new(false));
    let release = Arc::new(AtomicBool::new(false));
    let (tx, rx) = mpsc::channel::<Result<RtResult, String>>();
    let wait_for = if opts.no_axis_sim {
        Duration::from_secs_f64(opts.wait_for_consumer_s.max(0.0))
    } else {
        CHILD_TIMEOUT
    };
    let need_consumer = !opts.no_axis_sim;
    let delay = DelayHook {
        every: opts.inject_every,
        delay: Duration::from_micros(opts.inject_delay_us),
    };
    let period_ns = u64::from(p.period_us) * 1000;
    let rt = {
        let (abort, release) = (abort.clone(), release.clone());
        spawn_rt_thread(service.clone(), period_ns, move |mut sink| {
            let connected = sink.wait_for_consumer(&abort, Some(wait_for));
            if need_consumer && !connected {
                let _ = tx.send(Err("the axis-sim did not connect".into()));
                return sampler;
            }
            let mut runner = Runner::new(RtConfig::default());
            let stop = AtomicBool::new(false);
            let stats = if delay.every == 0 {
                runner.run(&mut sampler, &mut sink, &stop)
            } else {
                let mut delay = delay;
                runner.run_with_hook(&mut sampler, &mut sink, &stop, &mut delay)
            };
            sink.notify();
            let _ = tx.send(Ok(RtResult {
                stats,
                publish_errors: sink.errors,
                unreached: sink.unreached,
            }));
            // Keep the publisher (and its shared memory) until the consumer is done.
            let kept = Instant::now();
            while !release.load(Ordering::Relaxed) && kept.elapsed() < CHILD_TIMEOUT {
                std::thread::sleep(Duration::from_millis(2));
            }
            drop(sink);
            sampler
        })
    };
    let rt = match rt {
        Ok(h) => h,
        Err(e) => {
            if let Some(mut c) = child {
                let _ = c.kill();
                let _ = c.wait();
            }
            eprintln!("contour: run: {e}");
            return EXIT_USAGE;
        }
    };

    // Watch the child while the loop waits for it and runs.
    let result = loop {
        match rx.recv_timeout(Duration::from_millis(10)) {
            Ok(r) => break r,
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                break Err("the real-time thread ended without a result".into());
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {
                if let Some(c) = child.as_mut()
                    && let Ok(Some(status)) = c.try_wait()
                {
                    abort.store(true, Ordering::Relaxed);
                    // Its result (probably an error) follows at once.
                    if let Ok(r) = rx.recv_timeout(Duration::from_secs(5)) {
                        if r.is_err() {
                            break Err(format!("axis-sim exited early ({status})"));
                        }
                        break r;
                    }
                    break Err(format!("axis-sim exited early ({status})"));
                }
            }
        }
    };

    let (child_code, axis_sim) = match child {
        Some(c) => {
            if result.is_err() {
                abort.store(true, Ordering::Relaxed);
                let mut c = c;
                let _ = c.kill();
                let _ = c.wait();
                (None, Value::Null)
            } else {
                match wait_child(c) {
                    Ok((code, v)) => (code, v),
                    Err(e) => {
                        eprintln!("contour: axis-sim: {e}");
                        (None, Value::Null)
                    }
                }
            }
        }
        None => (Some(0), Value::Null),
    };
    release.store(true, Ordering::Relaxed);
    let sampler = rt.join();
    drop(feeder);
    drop(sampler);

    let r = match result {
        Ok(r) => r,
        Err(e) => {
            eprintln!("contour: run: {e}");
            return EXIT_USAGE;
        }
    };
    let st = &r.stats;
    let mut summary = timing_json(&Timing::from(st));
    let extra = json!({
        "blocks": p.blocks,
        "path_length_mm": p.path_length_mm,
        "duration_s": p.duration_s,
        "period_us": p.period_us,
        "service": service,
        "wakeups": st.wakeups,
        "rt": {
            "fifo_priority": st.rt.fifo_priority,
            "memory_locked": st.rt.memory_locked,
            "timer_slack_1ns": st.rt.timer_slack_1ns,
            "degraded": st.rt.degraded,
        },
        "publish_errors": r.publish_errors,
        "unreached": r.unreached,
        "axis_sim": axis_sim,
    });
    if let (Some(to), Value::Object(from)) = (summary.as_object_mut(), extra) {
        to.extend(from);
    }
    let failed = !opts.no_axis_sim
        && (child_code != Some(0)
            || summary["axis_sim"]["ok"] != true
            || summary["axis_sim"]["received"] != st.cycles);
    warn_alloc(&st.alloc);
    if opts.json {
        println!("{summary}");
    } else {
        println!(
            "{}: {} blocks, {:.3} mm, {:.3} s, {} cycles at {} us; compute p50 {:.1} us, p99 {:.1} us, max {:.1} us; latency p50 {:.1} us, p99 {:.1} us, max {:.1} us; {} overruns",
            file.display(),
            p.blocks,
            p.path_length_mm,
            p.duration_s,
            st.cycles,
            p.period_us,
            st.compute_ns.p50_ns as f64 * 1e-3,
            st.compute_ns.p99_ns as f64 * 1e-3,
            st.compute_ns.max_ns as f64 * 1e-3,
            st.latency_ns.p50_ns as f64 * 1e-3,
            st.latency_ns.p99_ns as f64 * 1e-3,
            st.latency_ns.max_ns as f64 * 1e-3,
            st.overruns,
        );
        if !axis_sim.is_null() {
            let a = &summary["axis_sim"];
            println!(
                "axis-sim: {} setpoints, {} gaps, {} duplicates, {} late, limit violation: {}, {}",
                a["received"],
                a["gaps"],
                a["duplicates"],
                a["late"],
                a["limit_violation"],
                if a["ok"] == true { "ok" } else { "FAILED" }
            );
        }
    }
    if failed { EXIT_FAILED } else { 0 }
}

/// Waits for the axis-sim child (at most [`CHILD_TIMEOUT`]) and parses its JSON summary.
fn wait_child(mut c: std::process::Child) -> Result<(Option<i32>, Value), String> {
    let started = Instant::now();
    loop {
        match c.try_wait() {
            Ok(Some(_)) => break,
            Ok(None) if started.elapsed() < CHILD_TIMEOUT => {
                std::thread::sleep(Duration::from_millis(5));
            }
            Ok(None) => {
                let _ = c.kill();
                break;
            }
            Err(e) => return Err(e.to_string()),
        }
    }
    let out = c.wait_with_output().map_err(|e| e.to_string())?;
    let text = String::from_utf8_lossy(&out.stdout);
    let value = serde_json::from_str(text.trim()).map_err(|e| format!("summary: {e}: {text}"))?;
    Ok((out.status.code(), value))
}
