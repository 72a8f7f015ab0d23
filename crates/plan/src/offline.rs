//! Whole-program planning for simulation and tests: interpreter commands in, the executed
//! path and all pieces out, sampled at `t = k·T` exactly as the real-time loop samples them.

use crate::blend;
use crate::ceiling::MachineLimits;
use crate::compress::{Compressor, SmoothingStats};
use crate::lookahead::{PlanError, PlanStats, Planner};
use crate::path::{Path, PathError, Segment};
use crate::piece::{Piece, Sample};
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
            Command::Event { event, .. } => match event {
                Event::Stop | Event::OptionalStop | Event::End | Event::ToolChange(_) => {
                    self.flush();
                    self.inputs.push(Input::Stop);
                }
                Event::Dwell(s) => {
                    self.flush();
                    self.inputs.push(Input::Dwell(*s));
                }
                _ => {
                    // Smoothing never reaches across an event.
                    self.compressor.flush();
                    while let Some(s) = self.compressor.pop() {
                        self.run.segments.push(s);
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
        let run = core::mem::take(&mut self.run);
        let executed = blend::split_curves(&blend::blend_corners(&run, self.machine.as_ref()));
        self.inputs
            .extend(executed.segments.into_iter().map(Input::Segment));
    }

    /// What the smoothing of dense lines did so far.
    pub fn smoothing(&self) -> SmoothingStats {
        self.compressor.stats()
    }

    /// The programmed path and the planner inputs.
    pub fn finish(mut self) -> (Path, Vec<Input>) {
        self.flush();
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
    let mut planner = Planner::new(m, window_blocks);
    let mut pieces = Vec::new();
    let mut inputs = inputs.into_iter();
    loop {
        while planner.wants_input() {
            match inputs.next() {
                Some(Input::Segment(s)) => planner.push_segment(s)?,
                Some(Input::Stop) => planner.push_stop(),
                Some(Input::Dwell(d)) => planner.push_dwell(d),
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

/// Number of samples of a plan of `duration_s`: cycles `0..=ceil(duration / T)`.
pub fn sample_count(duration_s: f64, period_s: f64) -> u64 {
    libm::ceil(duration_s / period_s) as u64 + 1
}
