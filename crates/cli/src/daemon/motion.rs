//! The motion thread: runs programs one at a time, in the order they were sent, and answers
//! the control requests.
//!
//! The thread asks for `SCHED_FIFO` priority [`PLANNER_PRIORITY`], below the real-time
//! loop's, so that ordinary load (builds) cannot make the planner fall behind the loop.
//!
//! It owns the running program's [`Lead`] (the lookahead planner, the rings to the real-time
//! thread and the means to cut them) and a [`PeerMonitor`] watching the consumer. Per
//! program:
//!
//! 1. the program's session is told to start, with the position the machine stands at (the
//!    interpreter starts there); its planner inputs arrive over a bounded channel, so the
//!    upload is paced by the planning and memory stays constant;
//! 2. the planner is topped up before every piece exactly as `contour simulate` tops it up
//!    (whole window, or the end of the program), and the first [`LEAD_TARGET_S`] of motion
//!    are queued before the real-time loop starts at cycle 0: with the input keeping up and
//!    no control request, the pieces, hence the setpoints, are those of `contour simulate`
//!    bit for bit;
//! 3. while the loop runs, planning stays [`LEAD_TARGET_S`] ahead of it; when the input falls
//!    behind and the planned motion ahead drops under [`LEAD_MIN_S`], the planner plans with
//!    what it has (its plans always end at rest on the last segment received, so a stalled
//!    upload stops the machine there, and it goes on when more arrives); while it has
//!    nothing to plan, the ring is kept filled at rest, so the loop never starves; before the
//!    loop starts, an input that stalls for [`START_STALL`] (an upload paused before the
//!    window filled) is planned with what has arrived, so the machine starts;
//! 4. hold, resume, override and abort cut the queued motion [`CUT_MARGIN_S`] after the
//!    loop's present and replace what follows (see [`super::lead`]); the reply tells the
//!    cycle from which the control acts. A consumer that disappears (killed) is a fault that
//!    holds the program until a consumer is back and `RESUME` is sent.

use super::lead::{CUT_MARGIN_S, Effect, Lead, Logged, first_cycle_at};
use super::protocol::{Refusal, err, ok};
use super::rt::{Live, Phase, RtDone, RtJob, RtThread};
use super::switch::TailSource;
use crate::rt_stats::{alloc_json, micros};
use contour_gcode::command::Axes;
use contour_ipc::{IpcConfig, PeerMonitor};
use contour_plan::ceiling::MachineLimits;
use contour_plan::lookahead::Planner;
use contour_plan::offline::Input;
use serde_json::{Value, json};
use std::collections::VecDeque;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender, TryRecvError};
use std::time::{Duration, Instant};

/// Motion planned ahead of the real-time loop, s.
pub const LEAD_TARGET_S: f64 = 0.5;
/// Below this much planned motion ahead the planner stops waiting for a full window, s.
pub const LEAD_MIN_S: f64 = 0.25;
/// How long the input may stall before the loop starts until the planner plans with what it
/// has.
pub const START_STALL: Duration = Duration::from_millis(100);
/// `SCHED_FIFO` priority of the motion thread (the real-time loop has 80).
pub const PLANNER_PRIORITY: i32 = 40;
/// How often the consumer is checked for (dead-node cleanup included).
const CONSUMER_CHECK: Duration = Duration::from_millis(20);

/// A request to the motion thread.
pub enum Request {
    /// A program to run after those before it.
    Program(Job),
    /// A control request and where its reply goes.
    Control(Control, Sender<Result<String, Refusal>>),
}

/// A control request.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// Feed override, percent.
    Override(f64),
    /// Feed hold.
    Hold,
    /// Continue after a hold.
    Resume,
    /// Controlled stop, dropping the rest of the program.
    Abort,
    /// The state as JSON.
    Status,
    /// A simulated input takes `value` from now on (for the running program at its
    /// present, for later programs from their start).
    Input {
        /// Which input.
        input: contour_gcode::command::Input,
        /// Its value.
        value: f64,
    },
}

/// A program as the motion thread sees it.
pub struct Job {
    /// Its name.
    pub name: String,
    /// Where the session learns its queue position and when to start.
    pub events: Sender<JobEvent>,
    /// The planner inputs, then [`Msg::End`].
    pub inputs: Receiver<Msg>,
    /// The completion report (one reply line).
    pub done: Sender<String>,
}

/// What the motion thread tells a program's session.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JobEvent {
    /// Accepted; this many programs run or wait before it.
    Queued(usize),
    /// Its turn: the machine stands at this position (machine coordinates, mm/degrees).
    Go(Axes),
}

/// What a session sends for its program.
#[allow(clippy::large_enum_variant)] // inputs are the stream; boxing them would cost more
pub enum Msg {
    /// The next planner input.
    Input(Input),
    /// The stream is over.
    End(Received),
}

/// How a program's stream went.
#[derive(Debug, Clone, PartialEq)]
pub struct Received {
    /// Move blocks read.
    pub blocks: usize,
    /// Length of the path as programmed, mm.
    pub path_length_mm: f64,
    /// How it ended.
    pub end: StreamEnd,
    /// The first warnings (diagnostics as JSON).
    pub warnings: Vec<Value>,
    /// Warnings in all.
    pub warnings_total: usize,
}

/// How a program's stream ended.
#[derive(Debug, Clone, PartialEq)]
pub enum StreamEnd {
    /// Its `END` line arrived.
    Complete,
    /// A program error (diagnostic as JSON): the program stops after the last valid block.
    Error(Value),
    /// The client went away before `END`: the program stops after the last block received.
    Disconnected,
}

/// The daemon's machine as the motion thread plans for it.
#[derive(Debug, Clone)]
pub struct Setup {
    /// Limits, dynamics, period and chord tolerance.
    pub limits: MachineLimits,
    /// Lookahead depth, segments.
    pub window_blocks: usize,
    /// Interpolation period, µs.
    pub period_us: u32,
    /// iceoryx2 service (machine) name.
    pub service: String,
    /// The daemon's socket, removed when it shuts down.
    pub socket: std::path::PathBuf,
    /// The simulated inputs M66 waits on (the machine's `[[io.input]]`).
    pub inputs: Arc<contour_plan::io::Inputs>,
}

/// The running program.
struct Active {
    name: String,
    /// `None` once the input is closed (ended, failed or dropped by an abort).
    inputs: Option<Receiver<Msg>>,
    done: Sender<String>,
    lead: Lead,
    /// Until the real-time loop takes it.
    source: Option<TailSource>,
    cancel_start: Arc<AtomicBool>,
    rt_started: bool,
    held: bool,
    aborted: bool,
    /// The fault holding the program, if any.
    fault: Option<String>,
    faults: Vec<String>,
    received: Option<Received>,
    plan_error: Option<Value>,
    last_check: Instant,
    /// The planner stalled short of the end (reported once).
    stall_reported: bool,
    /// Since when the input has been waited for in vain.
    input_stalled_since: Option<Instant>,
}

struct Motion {
    setup: Setup,
    period_s: f64,
    requests: Receiver<Request>,
    pending: VecDeque<Job>,
    rt: RtThread,
    live: Arc<Live>,
    monitor: PeerMonitor,
    override_factor: f64,
    position: Axes,
    last_report: Value,
    last_timing: Value,
    /// SIGTERM or SIGINT arrived: abort the running program, then exit.
    terminating: bool,
    last_signal_check: Instant,
}

/// Starts the motion thread; requests go to the returned sender.
pub fn spawn(setup: Setup, rt: RtThread, live: Arc<Live>) -> Result<Sender<Request>, String> {
    let (tx, requests) = mpsc::channel();
    let (ready_tx, ready) = mpsc::channel::<Result<(), String>>();
    std::thread::Builder::new()
        .name("contour-motion".into())
        .spawn(move || {
            contour_interp::rt::setup_current_thread(&contour_interp::RtConfig {
                fifo_priority: Some(PLANNER_PRIORITY),
                lock_memory: false,
                cpu: None,
                warn: false,
            });
            // The monitor's ports are !Send: it is created here.
            let monitor = match PeerMonitor::new(&setup.service, &IpcConfig::default()) {
                Ok(m) => m,
                Err(e) => {
                    let _ = ready_tx.send(Err(e.to_string()));
                    return;
                }
            };
            let _ = ready_tx.send(Ok(()));
            Motion {
                period_s: f64::from(setup.period_us) * 1e-6,
                setup,
                requests,
                pending: VecDeque::new(),
                rt,
                live,
                monitor,
                override_factor: 1.0,
                position: [0.0; 6],
                last_report: Value::Null,
                last_timing: Value::Null,
                terminating: false,
                last_signal_check: Instant::now(),
            }
            .run();
        })
        .map_err(|e| format!("cannot start the motion thread: {e}"))?;
    ready
        .recv()
        .map_err(|_| "the motion thread ended at start-up".to_owned())??;
    Ok(tx)
}

/// When a control acts, for its reply.
fn effect_text(e: &Effect) -> String {
    format!(
        "at cycle {} (t = {:.6} s), requested at cycle {}",
        e.cycle, e.t_s, e.request_cycle
    )
}

impl Motion {
    fn run(mut self) {
        loop {
            self.poll(None, Duration::from_millis(20));
            if self.terminating {
                let _ = std::fs::remove_file(&self.setup.socket);
                eprintln!("contour daemon: terminated");
                std::process::exit(0);
            }
            if let Some(job) = self.pending.pop_front() {
                self.run_job(job);
            }
        }
    }

    /// Handles the requests that arrive within `wait` (and any queued after them).
    fn poll(&mut self, mut active: Option<&mut Active>, wait: Duration) {
        if !self.terminating && self.last_signal_check.elapsed() >= CONSUMER_CHECK {
            self.last_signal_check = Instant::now();
            if self.monitor.termination_requested() {
                eprintln!("contour daemon: termination requested: aborting, then exiting");
                self.terminating = true;
                let _ = self.control(Control::Abort, active.as_deref_mut());
            }
        }
        let mut request = if wait.is_zero() {
            self.requests.try_recv().ok()
        } else {
            self.requests.recv_timeout(wait).ok()
        };
        while let Some(r) = request {
            match r {
                Request::Program(job) => {
                    let ahead = self.pending.len() + usize::from(active.is_some());
                    if job.events.send(JobEvent::Queued(ahead)).is_ok() {
                        self.pending.push_back(job);
                    }
                }
                Request::Control(c, reply) => {
                    let _ = reply.send(self.control(c, active.as_deref_mut()));
                    // Answered: now the new tail is planned to the usual depth at once.
                    if let Some(a) = active.as_deref_mut() {
                        a.lead.refill(LEAD_TARGET_S, a.rt_started);
                    }
                }
            }
            request = self.requests.try_recv().ok();
        }
    }

    fn control(&mut self, c: Control, active: Option<&mut Active>) -> Result<String, Refusal> {
        let idle = || Refusal::new("idle", "no program is running");
        match c {
            Control::Override(percent) => {
                let factor = percent / 100.0;
                self.override_factor = factor;
                match active.filter(|a| !a.aborted) {
                    Some(a) => {
                        let e = a.lead.control(|p| p.set_override(factor));
                        Ok(format!("override {percent}% {}", effect_text(&e)))
                    }
                    None => Ok(format!("override {percent}%")),
                }
            }
            Control::Status => Ok(self.status(active.as_deref()).to_string()),
            Control::Input { input, value } => {
                Arc::make_mut(&mut self.setup.inputs).set(input, value, 0.0);
                match active.filter(|a| !a.aborted) {
                    Some(a) => {
                        let e = a.lead.control(|p| p.set_input(input, value));
                        Ok(format!(
                            "input {} {value} {}",
                            input_name(input),
                            effect_text(&e)
                        ))
                    }
                    None => Ok(format!("input {} {value}", input_name(input))),
                }
            }
            Control::Hold => {
                let a = active.filter(|a| !a.aborted).ok_or_else(idle)?;
                if a.held {
                    return Ok("hold: already held".into());
                }
                let e = a.lead.control(Planner::hold);
                a.held = true;
                self.live.hold.store(true, Ordering::Relaxed);
                Ok(format!("hold {}", effect_text(&e)))
            }
            Control::Resume => {
                let a = active.filter(|a| !a.aborted).ok_or_else(idle)?;
                if !a.held {
                    return Err(Refusal::new("not-held", "the program is not held"));
                }
                if a.rt_started && self.monitor.check().subscribers == 0 {
                    return Err(Refusal::new(
                        "no-consumer",
                        "no consumer is subscribed: start the axis process, then resume",
                    ));
                }
                let mut e = a.lead.control(Planner::resume);
                a.held = false;
                a.fault = None;
                self.live.hold.store(false, Ordering::Relaxed);
                // Stopped already: the motion restarts from rest.
                if let Some(t_s) = a.lead.restart(a.rt_started) {
                    e.cycle = first_cycle_at(t_s, self.period_s);
                    e.t_s = t_s;
                }
                Ok(format!("resume {}", effect_text(&e)))
            }
            Control::Abort => {
                let a = active.filter(|a| !a.aborted).ok_or_else(idle)?;
                let e = a.lead.control(Planner::abort);
                a.aborted = true;
                a.held = false;
                a.inputs = None;
                a.cancel_start.store(true, Ordering::Relaxed);
                self.live.hold.store(false, Ordering::Relaxed);
                Ok(format!("abort {}", effect_text(&e)))
            }
        }
    }

    /// The real-time loop's present, s (0 until it runs).
    fn rt_time_s(&self) -> f64 {
        self.live.cycles() as f64 * self.period_s
    }

    fn run_job(&mut self, job: Job) {
        let Job {
            name,
            events,
            inputs,
            done,
        } = job;
        if events.send(JobEvent::Go(self.position)).is_err() {
            return; // the client left while waiting for its turn
        }
        self.live.reset_cycles();
        let mut planner = Planner::new(self.setup.limits, self.setup.window_blocks);
        planner.set_inputs(self.setup.inputs.clone());
        if self.override_factor != 1.0 {
            planner.set_override(self.override_factor);
        }
        let capacity = (2.0 * LEAD_TARGET_S / self.period_s).ceil() as usize + 64;
        let (lead, source) = Lead::new(
            planner,
            self.period_s,
            capacity,
            self.position,
            self.live.clone(),
        );
        let mut a = Active {
            name,
            inputs: Some(inputs),
            done,
            lead,
            source: Some(source),
            cancel_start: Arc::new(AtomicBool::new(false)),
            rt_started: false,
            held: false,
            aborted: false,
            fault: None,
            faults: Vec::new(),
            received: None,
            plan_error: None,
            last_check: Instant::now(),
            stall_reported: false,
            input_stalled_since: None,
        };
        eprintln!("contour daemon: program {}: started", a.name);
        let ran = self.drive(&mut a);
        self.report(a, ran);
    }

    /// Plans the program to its end and waits for the loop to publish it (see the module
    /// docs); `None` when the loop never ran it.
    fn drive(&mut self, a: &mut Active) -> Option<RtDone> {
        loop {
            self.poll(Some(a), Duration::ZERO);
            self.watch_consumer(a);
            a.lead.reclaim();
            if a.rt_started {
                match self.rt.done.try_recv() {
                    Ok(d) => return Some(d),
                    Err(TryRecvError::Disconnected) => return None,
                    Err(TryRecvError::Empty) => {}
                }
            }
            if !a.lead.over(a.held) {
                self.plan_step(a);
                continue;
            }
            if a.lead.stalled() && !a.stall_reported {
                a.stall_reported = true;
                eprintln!(
                    "contour daemon: program {}: the planner came to rest short of the end of \
                     the path with nothing left to plan: the program ends there",
                    a.name
                );
            }
            if !a.rt_started {
                if a.aborted || a.lead.queued_s() == 0.0 {
                    return None;
                }
                self.start_rt(a);
            }
            let running = self.live.phase() == Phase::Running;
            if !a.lead.ended() && (running || !a.cancel_start.load(Ordering::Relaxed)) {
                a.lead.end();
            }
            match self.rt.done.recv_timeout(Duration::from_millis(2)) {
                Ok(d) => return Some(d),
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => return None,
            }
        }
    }

    /// One planning step: a piece, pieces at rest, a restart, or a short wait.
    fn plan_step(&mut self, a: &mut Active) {
        let present = self.rt_time_s();
        let lead = a.lead.queued_s() - present;
        if !a.rt_started && lead >= LEAD_TARGET_S {
            self.start_rt(a);
        }
        if a.lead.resting() {
            self.top_up(a, true);
            // A held planner plans nothing until it is resumed (which restarts it).
            if !a.held {
                a.lead.restart(a.rt_started);
                a.lead.refill(LEAD_TARGET_S, a.rt_started);
            }
            if a.lead.resting() {
                if lead < LEAD_TARGET_S && a.lead.free_slots() > 0 {
                    a.lead.pad_rest(present + LEAD_TARGET_S);
                } else {
                    self.poll(Some(a), Duration::from_millis(1));
                }
            }
            return;
        }
        if lead >= LEAD_TARGET_S || a.lead.free_slots() == 0 {
            self.poll(Some(a), Duration::from_millis(1));
            return;
        }
        let starved = a.rt_started && a.lead.motion_s() - present < LEAD_MIN_S;
        let stalled = !a.rt_started
            && a.input_stalled_since
                .is_some_and(|t| t.elapsed() >= START_STALL);
        if !self.top_up(a, starved || stalled) {
            return;
        }
        let earliest = a.rt_started.then(|| self.rt_time_s() + CUT_MARGIN_S);
        a.lead.step(earliest);
    }

    /// Feeds the planner until its window is full or the input is over. Returns false when
    /// the next input has not arrived within a millisecond and it is not `urgent` to plan.
    fn top_up(&mut self, a: &mut Active, urgent: bool) -> bool {
        loop {
            if let Some(e) = a.lead.feed() {
                a.plan_error = Some(json!({
                    "line": e.line, "col": 1, "start": 0, "end": 0,
                    "severity": "error", "code": "plan",
                    "message": format!("cannot plan: {}", e.error),
                }));
                a.inputs = None;
                a.lead.receive(Logged::Finish);
                continue;
            }
            if !a.lead.wants_input() {
                return true;
            }
            let Some(rx) = a.inputs.as_ref() else {
                a.lead.receive(Logged::Finish);
                continue;
            };
            let msg = if urgent {
                match rx.try_recv() {
                    Ok(m) => Some(m),
                    Err(TryRecvError::Empty) => return true,
                    Err(TryRecvError::Disconnected) => None,
                }
            } else {
                match rx.recv_timeout(Duration::from_millis(1)) {
                    Ok(m) => Some(m),
                    Err(RecvTimeoutError::Timeout) => {
                        a.input_stalled_since.get_or_insert_with(Instant::now);
                        return false;
                    }
                    Err(RecvTimeoutError::Disconnected) => None,
                }
            };
            a.input_stalled_since = None;
            match msg {
                Some(Msg::Input(input)) => a.lead.receive(input.into()),
                Some(Msg::End(r)) => {
                    a.received = Some(r);
                    a.inputs = None;
                    a.lead.receive(Logged::Finish);
                }
                None => {
                    // The session went away without a word: as a disconnect.
                    a.inputs = None;
                    a.lead.receive(Logged::Finish);
                }
            }
        }
    }

    /// Hands the source to the real-time thread (which waits for a consumer first).
    fn start_rt(&mut self, a: &mut Active) {
        if let Some(source) = a.source.take() {
            let job = RtJob {
                source,
                cancel: a.cancel_start.clone(),
            };
            a.rt_started = self.rt.jobs.send(job).is_ok();
        }
    }

    /// Holds the program with a fault when the consumer has gone while the loop runs (not
    /// once it has published the end of the program: the consumer leaves then).
    fn watch_consumer(&mut self, a: &mut Active) {
        let running = self.live.phase() == Phase::Running && !self.live.ended();
        if !running || a.last_check.elapsed() < CONSUMER_CHECK {
            return;
        }
        a.last_check = Instant::now();
        if self.monitor.check().subscribers > 0 || a.fault.is_some() {
            return;
        }
        let fault = format!(
            "consumer lost at line {} (cycle {}): feed hold; resume once a consumer is back",
            self.live.line(),
            self.live.cycles()
        );
        eprintln!("contour daemon: program {}: {fault}", a.name);
        a.faults.push(fault.clone());
        a.fault = Some(fault);
        if !a.aborted && !a.held {
            a.lead.control(Planner::hold);
            a.lead.refill(LEAD_TARGET_S, a.rt_started);
            a.held = true;
            self.live.hold.store(true, Ordering::Relaxed);
        }
    }

    /// Sends the completion report and keeps it for status.
    fn report(&mut self, a: Active, ran: Option<RtDone>) {
        self.live.hold.store(false, Ordering::Relaxed);
        let stats = ran.as_ref().and_then(|d| d.stats);
        if let Some(last) = ran.as_ref().and_then(|d| d.last) {
            self.position = last.position;
        }
        let diagnostic = a.plan_error.clone().or_else(|| match &a.received {
            Some(Received {
                end: StreamEnd::Error(d),
                ..
            }) => Some(d.clone()),
            _ => None,
        });
        let outcome = if a.aborted {
            "aborted"
        } else if diagnostic.is_some() {
            "error"
        } else if matches!(
            a.received,
            Some(Received {
                end: StreamEnd::Complete,
                ..
            })
        ) {
            "completed"
        } else {
            "disconnected"
        };
        let timing = stats.map_or(Value::Null, |st| {
            json!({
                "cycles": st.cycles,
                "overruns": st.overruns,
                "late_cycles": st.late_cycles,
                "max_burst": st.max_burst,
                "starved_cycles": st.starved_cycles,
                "compute_us": micros(&st.compute_ns),
                "latency_us": micros(&st.latency_ns),
                "alloc": alloc_json(&st.alloc),
            })
        });
        let r = a.received.as_ref();
        let report = json!({
            "program": a.name,
            "outcome": outcome,
            "blocks": r.map(|r| r.blocks),
            "path_length_mm": r.map(|r| r.path_length_mm),
            "duration_s": a.lead.motion_s(),
            "cycles": stats.map_or(0, |s| s.cycles),
            "timing": timing,
            "publish_errors": ran.as_ref().map_or(0, |d| d.publish_errors),
            "faults": a.faults,
            "diagnostic": diagnostic,
            "warnings": r.map_or(Vec::new(), |r| r.warnings.clone()),
            "warnings_total": r.map_or(0, |r| r.warnings_total),
            "end_position_mm": self.position,
        });
        eprintln!(
            "contour daemon: program {}: {outcome} ({} cycles)",
            a.name, report["cycles"]
        );
        let text = report.to_string();
        let line = match outcome {
            "completed" => ok(&format!("done {text}")),
            "error" => err(&Refusal::new("program", text)),
            "aborted" => err(&Refusal::new("aborted", text)),
            _ => err(&Refusal::new("disconnected", text)),
        };
        let _ = a.done.send(line);
        if !timing.is_null() {
            self.last_timing = timing;
        }
        self.last_report = report;
        // The pieces still held are dropped here, off the real-time thread.
        if let Some(d) = ran {
            drop(d.source);
        }
    }

    fn status(&self, active: Option<&Active>) -> Value {
        let phase = self.live.phase();
        let state = match active {
            None => "idle",
            Some(a) if a.aborted => "aborting",
            Some(a) if !a.rt_started => "planning",
            Some(_) if phase == Phase::WaitingForConsumer => "waiting_for_consumer",
            Some(a) if a.held && self.live.speed_mm_s() > 0.0 => "holding",
            Some(a) if a.held => "held",
            Some(_) => "running",
        };
        let running = active.is_some() && phase == Phase::Running;
        json!({
            "state": state,
            "program": active.map(|a| a.name.clone()),
            "line": self.live.line(),
            "feed_mm_s": self.live.speed_mm_s(),
            "override_percent": self.override_factor * 100.0,
            "queue_depth": self.pending.len(),
            "fault": active.and_then(|a| a.fault.clone()),
            "faults": active.map_or(Vec::new(), |a| a.faults.clone()),
            "consumers": self.monitor.counts().subscribers,
            "cycles": self.live.cycles(),
            "planned_ahead_s": active.map(|a| a.lead.queued_s() - self.rt_time_s()),
            "planner_clones": active.map(|a| a.lead.snapshots()),
            "last_cut": active.map(|a| {
                let c = a.lead.cut_stats();
                json!({
                    "cuts": c.cuts,
                    "replayed_calls": c.replayed_calls,
                    "control_us": c.control_us,
                    "handover_ahead_s": c.handover_ahead_s,
                    "refilled_ahead_s": c.refilled_ahead_s,
                })
            }),
            "position_mm": if running { self.live.position() } else { self.position },
            "service": self.setup.service,
            "period_us": self.setup.period_us,
            "timing_us": if running { self.live.timing() } else { self.last_timing.clone() },
            "last_program": self.last_report,
        })
    }
}

/// `D3`, `A0`.
fn input_name(input: contour_gcode::command::Input) -> String {
    match input {
        contour_gcode::command::Input::Digital(n) => format!("D{n}"),
        contour_gcode::command::Input::Analog(n) => format!("A{n}"),
    }
}
