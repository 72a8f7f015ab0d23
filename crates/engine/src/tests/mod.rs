//! Unit tests of the engine's motion: the lead, its cuts and replays, and the hand-over to
//! the loop, driven in one thread cycle by cycle (no processes, no sockets, no clock).
//!
//! [`Planning`] plans as the motion thread does (the whole program in the log from the
//! start, [`LEAD_TARGET_S`] queued ahead of the loop's present); [`Sim`] adds the loop,
//! stepping its [`TailSource`] one cycle at a time and publishing the cycle count as the
//! real-time hook does (`threads` runs the real loop beside it instead). A reference planner ([`reference`]) plans the same inputs with no lead at all,
//! taking a control right after a given piece: what the daemon's setpoints must equal.

mod controls;
mod cut;
mod props;
mod replay;
mod threads;

use crate::CUT_MARGIN_S;
use crate::lead::{Effect, Lead, Logged, apply};
use crate::motion::LEAD_TARGET_S;
use crate::rt::Live;
use crate::switch::TailSource;
use contour_gcode::Dialect;
use contour_gcode::command::Command;
use contour_gcode::program::{Output as GOutput, Program as GProgram};
use contour_interp::{FLAG_END, Output, Piece, Source};
use contour_machine::Machine;
use contour_plan::lookahead::Planner;
use contour_plan::offline::Builder;
use contour_plan::{Limits, Path, verify};
use std::sync::Arc;

/// Cycles the loop runs between two planning rounds (1 ms at the built-in 125 µs).
const CYCLES_PER_ROUND: u64 = 8;

/// A program planned on the built-in machine.
pub(super) struct Program {
    machine: Machine,
    /// The programmed path, for the verifier.
    path: Path,
    /// The planner inputs, then the end.
    log: Vec<Logged>,
}

impl Program {
    /// Interpolation period, s.
    fn period_s(&self) -> f64 {
        f64::from(self.machine.interpolator.period_us) * 1e-6
    }

    /// The machine's per-axis limits.
    fn limits(&self) -> Limits {
        self.machine.axis_limits()
    }

    /// A planner set up as the motion thread sets one up.
    fn planner(&self) -> Planner {
        let mut p = Planner::new(
            self.machine.planner_limits(),
            self.machine.interpolator.lookahead_blocks as usize,
        );
        p.set_inputs(Arc::new(self.machine.sim_inputs()));
        p
    }
}

/// `text` (LinuxCNC) on the built-in machine.
pub(super) fn program(text: &str) -> Program {
    let machine = Machine::builtin();
    let mut builder = Builder::for_machine(machine.planner_limits());
    let mut path = Path::default();
    let tol = machine.gcode.arc_radius_tolerance_mm;
    for o in GProgram::new(text.as_bytes(), Dialect::LinuxCnc, machine.interp_config()) {
        match o {
            GOutput::Command(c) => {
                if let Command::Move(mv) = &c {
                    path.push(mv, tol).expect("a valid move");
                }
                builder.command(&c, tol).expect("a valid path");
            }
            GOutput::Diagnostic(d) => panic!("{d:?}"),
        }
    }
    let (_, inputs) = builder.finish();
    let mut log: Vec<Logged> = inputs.into_iter().map(Logged::from).collect();
    log.push(Logged::Finish);
    Program { machine, path, log }
}

/// Lines and arcs at 50 mm/s with a sharp corner, about 3 s.
pub(super) const LINES_AND_ARCS: &str =
    "G21 G90 G17 G1 X10 F3000\nG2 X30 Y0 I10 J0\nG1 X40\nG3 X40 Y20 I0 J10\nG1 X0\nM2\n";

/// A control taken by a planner.
pub(super) type ControlFn = fn(&mut Planner);

/// A control taken right after the piece that ends at a given time.
#[derive(Clone, Copy)]
pub(super) struct ControlAfter {
    /// End of that piece, s.
    pub(super) after_s: f64,
    /// The control.
    pub(super) control: ControlFn,
}

/// The pieces of `p` planned with no lead: the planner topped up before each piece as the
/// lead tops it up, taking the `control` when given. Ends when the planner is done or has
/// nothing to plan (held).
pub(super) fn reference(p: &Program, control: Option<ControlAfter>) -> Vec<Piece> {
    let mut planner = p.planner();
    let mut given = 0;
    let mut pieces = Vec::new();
    loop {
        while planner.wants_input() && given < p.log.len() {
            let _ = apply(&mut planner, &p.log[given]);
            given += 1;
        }
        let Some(piece) = planner.next_piece() else {
            return pieces;
        };
        let end = piece.t1_s;
        pieces.push(piece);
        if let Some(c) = control
            && end == c.after_s
        {
            (c.control)(&mut planner);
        }
    }
}

/// The setpoints of `pieces` at `k·T` for `k` in `0..cycles` (the last piece's end held
/// after it), as the loop samples them.
pub(super) fn sampled(pieces: &[Piece], period_s: f64, cycles: usize) -> Vec<[f64; 6]> {
    let mut cursor = 0;
    let last = pieces.last().map(|q| q.sample(q.t1_s));
    (0..cycles as u64)
        .map(|k| {
            contour_plan::offline::sample(pieces, k, period_s, &mut cursor)
                .or(last)
                .expect("a piece")
                .position
        })
        .collect()
}

/// The motion thread's side: the lead, planned as the motion thread plans it.
pub(super) struct Planning {
    pub(super) lead: Lead,
    live: Arc<Live>,
    held: bool,
    period_s: f64,
}

impl Planning {
    /// The program's lead, planned [`LEAD_TARGET_S`] ahead before the loop starts, and what
    /// the loop samples.
    pub(super) fn start(p: &Program) -> (Planning, TailSource) {
        let live = Arc::new(Live::default());
        let capacity = (2.0 * LEAD_TARGET_S / p.period_s()).ceil() as usize + 64;
        let (mut lead, source) =
            Lead::new(p.planner(), p.period_s(), capacity, [0.0; 6], live.clone());
        for item in &p.log {
            lead.receive(item.clone());
        }
        let mut planning = Planning {
            lead,
            live,
            held: false,
            period_s: p.period_s(),
        };
        planning.plan(false);
        (planning, source)
    }

    /// The loop's present, s.
    fn present_s(&self) -> f64 {
        self.live.cycles() as f64 * self.period_s
    }

    /// One planning round of the motion thread: tops the queue up to [`LEAD_TARGET_S`]
    /// ahead, restarts from rest when not held, queues the end once the motion is over.
    pub(super) fn plan(&mut self, rt_started: bool) {
        self.lead.reclaim();
        loop {
            let ahead = self.lead.queued_s() - self.present_s();
            if self.lead.over(self.held) {
                if !self.lead.ended() {
                    self.lead.end();
                }
                return;
            }
            let _ = self.lead.feed();
            if self.lead.resting() {
                if !self.held {
                    self.lead.restart(rt_started);
                    self.lead.refill(LEAD_TARGET_S, rt_started);
                }
                if self.lead.resting() {
                    if ahead < LEAD_TARGET_S && self.lead.free_slots() > 0 {
                        self.lead.pad_rest(self.present_s() + LEAD_TARGET_S);
                    }
                    return;
                }
                continue;
            }
            if ahead >= LEAD_TARGET_S || self.lead.free_slots() == 0 {
                return;
            }
            let earliest = rt_started.then(|| self.present_s() + CUT_MARGIN_S);
            self.lead.step(earliest);
        }
    }

    /// A control request now, answered as the motion thread answers it (the tail planned on
    /// to the usual depth at once).
    pub(super) fn control(&mut self, control: impl Fn(&mut Planner)) -> Effect {
        let e = self.lead.control(control);
        self.lead.refill(LEAD_TARGET_S, true);
        e
    }

    /// A feed hold.
    pub(super) fn hold(&mut self) -> Effect {
        self.held = true;
        self.control(Planner::hold)
    }

    /// A resume after a hold (restarting from rest when stopped).
    pub(super) fn resume(&mut self) -> Effect {
        self.held = false;
        let e = self.control(Planner::resume);
        self.lead.restart(true);
        self.lead.refill(LEAD_TARGET_S, true);
        e
    }

    /// An abort.
    pub(super) fn abort(&mut self) -> Effect {
        self.held = false;
        self.control(Planner::abort)
    }
}

/// The lead and the loop in one thread: the loop steps by hand, with no clock.
pub(super) struct Sim {
    pub(super) m: Planning,
    source: TailSource,
    /// Every cycle's output, in order.
    pub(super) out: Vec<Output>,
}

impl Sim {
    /// The program's lead, planned [`LEAD_TARGET_S`] ahead before the loop starts.
    pub(super) fn start(p: &Program) -> Sim {
        let (m, source) = Planning::start(p);
        Sim {
            m,
            source,
            out: Vec::new(),
        }
    }

    /// The loop's next cycle, stepped and published as the real-time hook publishes it.
    fn step(&mut self) {
        let k = self.out.len() as u64;
        self.out.push(self.source.step(k));
        self.m.live.set_cycles(k + 1);
    }

    /// Runs the loop for `cycles` cycles, planning between rounds.
    pub(super) fn run(&mut self, cycles: u64) {
        for _ in 0..cycles.div_ceil(CYCLES_PER_ROUND) {
            if self.ended() {
                return;
            }
            for _ in 0..CYCLES_PER_ROUND {
                self.step();
            }
            self.m.plan(true);
        }
    }

    /// Runs the loop until cycle `k` is next (or the program has ended).
    pub(super) fn run_to(&mut self, k: u64) {
        let now = self.out.len() as u64;
        let rounds = k.saturating_sub(now) / CYCLES_PER_ROUND;
        self.run(rounds * CYCLES_PER_ROUND);
        while (self.out.len() as u64) < k && !self.ended() {
            self.step();
        }
    }

    /// Runs the loop to the end of the program (at most `max_cycles` cycles).
    pub(super) fn finish(&mut self, max_cycles: u64) {
        self.run(max_cycles);
        assert!(self.ended(), "the program ended within {max_cycles} cycles");
    }

    /// The loop has published the end of the program.
    pub(super) fn ended(&self) -> bool {
        self.out.last().is_some_and(|o| o.flags & FLAG_END != 0)
    }

    /// The positions published, one per cycle.
    pub(super) fn positions(&self) -> Vec<[f64; 6]> {
        self.out.iter().map(|o| o.sample.position).collect()
    }

    /// The loop never starved and lost nothing.
    pub(super) fn assert_fed(&self) {
        assert_eq!(self.source.starved_cycles(), 0, "starved cycles");
        assert_eq!(self.source.lost_returns(), 0, "lost returns");
    }
}

/// The published positions of the cycles in `cycles` are `expected`'s, bit for bit (the
/// first difference is reported).
pub(super) fn assert_same(
    got: &[[f64; 6]],
    expected: &[[f64; 6]],
    cycles: std::ops::Range<usize>,
    what: &str,
) {
    if let Some(k) = cycles.clone().find(|&k| got[k] != expected[k]) {
        panic!(
            "{what}: cycle {k} of {cycles:?} is at {:?}, not {:?}",
            got[k], expected[k]
        );
    }
}

/// Every cycle `k` was published once, in order.
pub(super) fn assert_one_per_cycle(cycles: impl Iterator<Item = u64>) {
    for (i, k) in cycles.enumerate() {
        assert_eq!(k, i as u64, "cycle {i} published as {k}");
    }
}

/// The verifier's check of the published positions: velocity, acceleration, jerk (to 1 %)
/// per axis and the path tolerance; the end point when `ends`.
pub(super) fn assert_verified(p: &Program, positions: &[[f64; 6]], ends: bool, what: &str) {
    let report = verify::verify(positions, p.period_s(), &p.path, &p.limits());
    let end_mm = if ends { 1e-9 } else { f64::INFINITY };
    let tol = p.machine.tolerance.path_mm + 1e-6;
    if let Err(v) = report.within(1e-6, 1e-6, 0.01, tol, end_mm) {
        panic!("{what}: {v:?}");
    }
}

/// Position continuity: no axis moves more than its velocity limit allows in one period,
/// and no step differs from the one before by more than the acceleration limit allows (a
/// repeated or skipped setpoint while moving breaks it).
pub(super) fn assert_continuous(p: &Program, positions: &[[f64; 6]], what: &str) {
    let (l, t) = (p.limits(), p.period_s());
    let steps: Vec<[f64; 6]> = positions
        .windows(2)
        .map(|w| std::array::from_fn(|i| w[1][i] - w[0][i]))
        .collect();
    for (k, step) in steps.iter().enumerate() {
        let before = k.checked_sub(1).map(|b| steps[b]);
        for (i, &d) in step.iter().enumerate() {
            assert!(
                d.abs() <= l.velocity[i] * t * (1.0 + 1e-6) + 1e-12,
                "{what}: axis {i} jumps {d} mm at cycle {}",
                k + 1
            );
            if let Some(b) = before {
                let change = d - b[i];
                assert!(
                    change.abs() <= l.acceleration[i] * t * t * (1.0 + 1e-6) + 1e-12,
                    "{what}: axis {i} step changes by {change} mm at cycle {}",
                    k + 1
                );
            }
        }
    }
}
