//! Whole-program planning for simulation and tests: interpreter commands in, the executed
//! path and all pieces out, sampled at `t = k·T` exactly as the real-time loop samples them.

use crate::blend;
use crate::ceiling::MachineLimits;
use crate::compress::{Compressor, SmoothingStats};
use crate::io::{Inputs, IoCommand, IoEvent, Wait, io_command};
use crate::io_order::IoOrder;
use crate::lookahead::{PlanError, PlanStats, Planner};
use crate::path::{Path, PathError, Segment};
use crate::piece::{Piece, Sample};
use alloc::sync::Arc;
use alloc::vec::Vec;
use contour_gcode::command::{Command, Event};

/// One input of the planner.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // segments dominate the stream; boxing them costs more
pub enum Input {
    /// A segment of the executed path (corners already blended).
    Segment(Segment),
    /// An exact stop at the end of the path so far.
    Stop,
    /// An exact stop followed by a dwell, s.
    Dwell(f64),
    /// An I/O event at the first setpoint after the segments before it.
    Io(IoEvent),
    /// An exact stop followed by an M66 wait.
    Wait(Wait),
}

/// Turns interpreter commands into planner inputs: moves are collected into runs between
/// stops, dense lines fitted with splines, each run's corners blended and its long NURBS
/// split.
#[derive(Debug, Default)]
pub struct Builder {
    /// The path as programmed (what traces are checked against).
    pub programmed: Path,
    compressor: Compressor,
    run: Path,
    /// The inputs built so far.
    pub inputs: Vec<Input>,
    /// The machine, when corners are only blended where that is faster than stopping.
    machine: Option<MachineLimits>,
    /// I/O events of the run: index of the run segment they come before, event, sync.
    run_io: Vec<(usize, IoEvent, bool)>,
    io: IoOrder,
}

impl Builder {
    /// A builder that blends a corner only where that is faster than stopping at it on
    /// machine `m` ([`crate::corner::blend_pays`]); [`Builder::default`] blends every corner
    /// the tolerance allows.
    pub fn for_machine(m: MachineLimits) -> Builder {
        Builder {
            machine: Some(m),
            ..Builder::default()
        }
    }

    /// Takes one command. Moves that go nowhere are skipped.
    pub fn command(&mut self, c: &Command, arc_radius_tolerance_mm: f64) -> Result<(), PathError> {
        match c {
            Command::Move(m) => {
                if self.programmed.push(m, arc_radius_tolerance_mm)? {
                    let seg = self.programmed.segments.last().expect("pushed").clone();
                    self.compressor.push(seg);
                    while let Some(s) = self.compressor.pop() {
                        self.run.segments.push(s);
                    }
                }
            }
            Command::Event { event, line, .. } => match event {
                Event::Stop | Event::OptionalStop | Event::End | Event::ToolChange(_) => {
                    self.flush();
                    self.inputs.push(Input::Stop);
                }
                Event::Dwell(s) => {
                    self.flush();
                    self.inputs.push(Input::Dwell(*s));
                }
                e => {
                    // Smoothing never reaches across an event.
                    self.compressor.flush();
                    while let Some(s) = self.compressor.pop() {
                        self.run.segments.push(s);
                    }
                    match io_command(e, *line) {
                        Some(IoCommand::Event { event, sync }) => {
                            self.run_io.push((self.run.segments.len(), event, sync));
                        }
                        Some(IoCommand::Wait(w)) => {
                            self.flush();
                            self.inputs.push(Input::Wait(w));
                        }
                        None => {}
                    }
                }
            },
        }
        Ok(())
    }

    fn flush(&mut self) {
        self.compressor.flush();
        while let Some(s) = self.compressor.pop() {
            self.run.segments.push(s);
        }
        let mut run = core::mem::take(&mut self.run);
        let run_io = core::mem::take(&mut self.run_io);
        // Every output segment copies the line of the move it comes from (geometry never
        // depends on it): tagged with the move's index, it tells where the events go.
        let lines: Vec<u32> = run.segments.iter().map(|s| s.line).collect();
        let tagged = !run_io.is_empty();
        if tagged {
            for (i, s) in run.segments.iter_mut().enumerate() {
                s.line = i as u32;
            }
        }
        let executed = blend::split_curves(&blend::blend_corners(&run, self.machine.as_ref()));
        let mut events = run_io.into_iter().peekable();
        for mut seg in executed.segments {
            if tagged {
                let from = seg.line as usize;
                while let Some((_, e, sync)) = events.next_if(|x| x.0 <= from) {
                    self.io.place(e, sync, &mut self.inputs);
                }
                seg.line = lines[from];
            }
            self.io.segment(seg, &mut self.inputs);
        }
        for (_, e, sync) in events {
            self.io.place(e, sync, &mut self.inputs);
        }
    }

    /// What the smoothing of dense lines did so far.
    pub fn smoothing(&self) -> SmoothingStats {
        self.compressor.stats()
    }

    /// The programmed path and the planner inputs.
    pub fn finish(mut self) -> (Path, Vec<Input>) {
        self.flush();
        self.io.flush(&mut self.inputs);
        (self.programmed, self.inputs)
    }
}

/// A planned program.
#[derive(Debug, Clone)]
pub struct Offline {
    /// All pieces in time order.
    pub pieces: Vec<Piece>,
    /// The planner's counters.
    pub stats: PlanStats,
    /// Duration of the motion, s.
    pub duration_s: f64,
}

/// Plans `inputs` with a lookahead of `window_blocks` segments, feeding the planner as the
/// real daemon does: the window is topped up before every piece is taken.
pub fn plan_all(
    inputs: Vec<Input>,
    m: MachineLimits,
    window_blocks: usize,
) -> Result<Offline, PlanError> {
    plan_all_with_inputs(inputs, m, window_blocks, Arc::default())
}

/// [`plan_all`] with the simulated inputs M66 waits on.
pub fn plan_all_with_inputs(
    inputs: Vec<Input>,
    m: MachineLimits,
    window_blocks: usize,
    sim: Arc<Inputs>,
) -> Result<Offline, PlanError> {
    let mut planner = Planner::new(m, window_blocks);
    planner.set_inputs(sim);
    let mut pieces = Vec::new();
    let mut inputs = inputs.into_iter();
    loop {
        while planner.wants_input() {
            match inputs.next() {
                Some(input) => planner.push_input(input)?,
                None => planner.finish(),
            }
        }
        match planner.next_piece() {
            Some(p) => pieces.push(p),
            None => break,
        }
    }
    let duration_s = pieces.last().map_or(0.0, |p| p.t1_s);
    Ok(Offline {
        pieces,
        stats: planner.stats().clone(),
        duration_s,
    })
}

/// Samples `pieces` at cycle `k` of period `period_s`, moving `cursor` (start at 0) forward
/// past pieces that ended. `None` once the last piece has ended and its end was sampled.
pub fn sample(pieces: &[Piece], k: u64, period_s: f64, cursor: &mut usize) -> Option<Sample> {
    let t = k as f64 * period_s;
    while *cursor < pieces.len() && pieces[*cursor].t1_s <= t {
        *cursor += 1;
    }
    match pieces.get(*cursor) {
        Some(p) => Some(p.sample(t)),
        None => {
            let last = pieces.last()?;
            let first_after = libm::ceil(last.t1_s / period_s) as u64;
            (k <= first_after).then(|| last.sample(t))
        }
    }
}

/// The I/O events of `pieces`, each with the cycle whose setpoint it takes effect at, in
/// order. The rule is the real-time sampler's: it switches to a piece at the first cycle `k`
/// with `k·T` at or after the end of the piece before it (the first piece at cycle 0).
pub fn io_events(pieces: &[Piece], period_s: f64) -> Vec<(u64, IoEvent)> {
    let mut out = Vec::new();
    for (i, p) in pieces.iter().enumerate() {
        let k = match i.checked_sub(1) {
            Some(before) => first_cycle_at(pieces[before].t1_s, period_s),
            None => 0,
        };
        out.extend(p.io_events().iter().map(|e| (k, *e)));
    }
    out
}

/// The first cycle `k` with `k as f64 * period_s >= t_s`.
fn first_cycle_at(t_s: f64, period_s: f64) -> u64 {
    let mut k = libm::ceil(t_s / period_s).max(0.0) as u64;
    while k > 0 && (k - 1) as f64 * period_s >= t_s {
        k -= 1;
    }
    while (k as f64 * period_s) < t_s {
        k += 1;
    }
    k
}

/// Number of samples of a plan of `duration_s`: cycles `0..=ceil(duration / T)`.
pub fn sample_count(duration_s: f64, period_s: f64) -> u64 {
    libm::ceil(duration_s / period_s) as u64 + 1
}
