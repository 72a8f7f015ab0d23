//! The planning side: input to the planner, the planner to the ring, control requests.

use crate::cycle::Cycle;
use crate::error::KernelError;
use crate::input::InputStage;
use crate::moves::default_modes;
use crate::shared::{Controls, Shared};
use contour_gcode::Dialect;
use contour_gcode::command::{Axes, Command, Modes};
use contour_interp::{Feeder, channel};
use contour_machine::Machine;
use contour_plan::Piece;
use contour_plan::ceiling::MachineLimits;
use contour_plan::io::Inputs;
use contour_plan::lookahead::Planner;
use contour_plan::offline::Input;
use std::sync::Arc;
use std::sync::atomic::Ordering;

/// The control requests as last applied to the planner.
#[derive(Debug, Clone, Copy)]
struct Applied {
    override_bits: u64,
    hold: bool,
    aborts: u64,
}

/// The planning side of the motion kernel (see the crate docs): program text and moves in,
/// planned pieces into the ring its [`Cycle`] samples. Runs on one ordinary thread.
pub struct Kernel {
    pub(crate) input: InputStage,
    /// The modes of direct moves.
    pub(crate) modes: Modes,
    limits: MachineLimits,
    /// The simulated inputs M66 waits on (the machine's `[io]`).
    inputs: Arc<Inputs>,
    window_blocks: usize,
    rotary: bool,
    planner: Planner,
    feeder: Feeder,
    /// A planned piece the ring had no room for.
    pending: Option<Piece>,
    /// The last piece planned (where an abort stops).
    last_piece: Option<Piece>,
    /// The end of the program is in the ring.
    end_queued: bool,
    /// The last `plan_ahead` found nothing more to plan.
    drained: bool,
    /// An abort is braking; the planner restarts once at rest.
    aborting: bool,
    /// Pieces start no earlier than this, s: the end of the motion queued before a restart.
    floor_s: f64,
    /// The programmed end of the last segment the planner took.
    planned_end: Axes,
    shared: Arc<Shared>,
    applied: Applied,
}

impl Kernel {
    /// A kernel for `machine` whose ring holds `capacity` pieces (at least 1), starting at
    /// the origin; the [`Cycle`] goes to the real-time thread.
    pub fn new(machine: &Machine, capacity: usize) -> Result<(Kernel, Cycle), KernelError> {
        Kernel::with_start(machine, capacity, [0.0; 6])
    }

    /// [`Kernel::new`] starting at `start`, machine coordinates.
    pub fn with_start(
        machine: &Machine,
        capacity: usize,
        start: Axes,
    ) -> Result<(Kernel, Cycle), KernelError> {
        if capacity == 0 || capacity > 1 << 24 {
            return Err(KernelError::Argument(
                "the queue capacity must be 1 to 16777216 pieces".into(),
            ));
        }
        if !start.iter().all(|x| x.is_finite()) {
            return Err(KernelError::Argument("the start must be finite".into()));
        }
        let limits = machine.planner_limits();
        if !(limits.period_s.is_finite() && limits.period_s > 0.0) {
            return Err(KernelError::Argument("the period must be positive".into()));
        }
        let window_blocks = machine.interpolator.lookahead_blocks as usize;
        let (feeder, sampler) = channel(capacity, limits.period_s, start);
        let inputs = Arc::new(machine.sim_inputs());
        let mut planner = Planner::new(limits, window_blocks);
        planner.set_inputs(inputs.clone());
        let shared = Shared::new();
        let kernel = Kernel {
            input: InputStage::new(
                limits,
                machine.interp_config(),
                machine.gcode.arc_radius_tolerance_mm,
                start,
            ),
            modes: default_modes(machine.tolerance.path_mm),
            limits,
            inputs,
            window_blocks,
            rotary: machine.has_rotary_axes(),
            planner,
            feeder,
            pending: None,
            last_piece: None,
            end_queued: false,
            drained: false,
            aborting: false,
            floor_s: 0.0,
            planned_end: start,
            applied: Applied {
                override_bits: shared.override_bits.load(Ordering::Relaxed),
                hold: false,
                aborts: 0,
            },
            shared: shared.clone(),
        };
        Ok((kernel, Cycle::new(sampler, shared)))
    }

    /// Queues a program text; it is read while planning, block by block, and starts where
    /// the input so far ends. `None` detects the dialect as `contour simulate` does.
    pub fn push_program(
        &mut self,
        text: impl Into<Vec<u8>>,
        dialect: Option<Dialect>,
    ) -> Result<(), KernelError> {
        self.input.push_program(text.into(), dialect)
    }

    /// Takes one interpreter command (a move must start where the input so far ends).
    pub fn push_command(&mut self, c: &Command) -> Result<(), KernelError> {
        self.input.push_command(c)
    }

    /// Ends the direct moves received with an exact stop, so that they are planned at once:
    /// the last one no longer waits for the next (whose corner with it could be blended),
    /// and the motion lands exactly on its end. Moves pushed later start from rest there.
    pub fn flush(&mut self) -> Result<(), KernelError> {
        self.input.flush()
    }

    /// No input follows: once everything received has run, the cycle outputs the end.
    pub fn finish(&mut self) {
        self.input.finish();
    }

    /// Plans until the ring is full or nothing more can be planned now; returns the pieces
    /// queued. The planner is topped up before every piece as `contour simulate` does, so
    /// a program plans exactly as there. Applies the control requests first.
    pub fn plan_ahead(&mut self) -> Result<usize, KernelError> {
        self.feeder.reclaim();
        self.apply_controls();
        let next_cycle = self.shared.next_cycle.load(Ordering::Relaxed);
        // After a standstill, motion starts no earlier than the cycle's present (nor, after
        // an abort, before the motion queued ends).
        let present_s = next_cycle as f64 * self.limits.period_s;
        self.planner.set_earliest_start(present_s.max(self.floor_s));
        let mut queued = 0;
        loop {
            if let Some(piece) = self.pending.take() {
                if let Err(piece) = self.feeder.push(piece) {
                    self.pending = Some(piece);
                    return Ok(queued);
                }
                queued += 1;
            }
            if self.end_queued {
                return Ok(queued);
            }
            self.top_up()?;
            match self.planner.next_piece() {
                Some(piece) => {
                    self.drained = false;
                    self.last_piece = Some(piece.clone());
                    self.pending = Some(piece);
                }
                None => {
                    self.drained = true;
                    if self.planner.done() {
                        self.at_end();
                    }
                    return Ok(queued);
                }
            }
        }
    }

    /// Fills the planner's window from the input, as `plan_all` does.
    fn top_up(&mut self) -> Result<(), KernelError> {
        while self.planner.wants_input() {
            match self.input.next()? {
                Some(Input::Segment(s)) => {
                    let end = s.end;
                    if let Err(e) = self.planner.push_segment(s) {
                        // Nothing after the segment runs; the motion stops before it.
                        let finished = self.input.is_finished();
                        self.input.restart_at(self.planned_end, finished);
                        self.planner.push_stop();
                        return Err(e.into());
                    }
                    self.planned_end = end;
                }
                Some(other) => self.planner.push_input(other)?,
                None => {
                    if self.input.is_finished() {
                        self.planner.finish();
                    }
                    return Ok(());
                }
            }
        }
        Ok(())
    }

    /// The planner is done: after an abort a new one takes input from where the motion
    /// stopped; else the end of the program goes into the ring.
    fn at_end(&mut self) {
        if self.aborting {
            let stopped = self
                .last_piece
                .as_ref()
                .map_or(self.input.position(), |p| p.sample(p.t1_s).position);
            self.input.restart_at(stopped, false);
            self.planned_end = stopped;
            self.floor_s = self.planner.time_s();
            let mut planner = Planner::new(self.limits, self.window_blocks);
            planner.set_earliest_start(self.floor_s);
            planner.set_inputs(self.inputs.clone());
            self.planner = planner;
            self.aborting = false;
            // The override and a hold still requested apply to the new planner.
            self.applied.hold = false;
            self.applied.override_bits = 1.0f64.to_bits();
            self.apply_controls();
        } else if self.feeder.end().is_ok() {
            self.end_queued = true;
        }
    }

    fn apply_controls(&mut self) {
        let s = &self.shared;
        let aborts = s.aborts.load(Ordering::Relaxed);
        if aborts != self.applied.aborts {
            self.applied.aborts = aborts;
            if !self.end_queued {
                self.planner.abort();
                // Input is refused until the motion has stopped.
                self.input.restart_at(self.input.position(), true);
                self.aborting = true;
            }
        }
        let bits = s.override_bits.load(Ordering::Relaxed);
        if bits != self.applied.override_bits {
            self.applied.override_bits = bits;
            self.planner.set_override(f64::from_bits(bits));
        }
        let hold = s.hold.load(Ordering::Relaxed);
        if hold != self.applied.hold && !self.aborting {
            self.applied.hold = hold;
            if hold {
                self.planner.hold();
            } else {
                self.planner.resume();
            }
        }
    }

    /// Feed override, hold, resume and abort, for any thread.
    pub fn controls(&self) -> Controls {
        Controls {
            shared: self.shared.clone(),
        }
    }

    /// Items in the ring not yet taken by the cycle.
    pub fn queue_depth(&self) -> usize {
        self.feeder.capacity() - self.feeder.free_slots()
    }

    /// The end of the input received so far, machine coordinates (where the next direct
    /// move starts).
    pub fn position(&self) -> Axes {
        self.input.position()
    }

    /// True when the machine has rotary axes (the trace then has six positions).
    pub fn has_rotary_axes(&self) -> bool {
        self.rotary
    }

    /// The interpolation period T, s.
    pub fn period_s(&self) -> f64 {
        self.limits.period_s
    }

    /// Once the end of the program is queued: the number of cycles `contour simulate`
    /// samples for it, `0..n` (`ceil(duration / T) + 1`; 0 without motion).
    pub fn motion_cycles(&self) -> Option<u64> {
        if !self.end_queued {
            return None;
        }
        Some(self.last_piece.as_ref().map_or(0, |p| {
            contour_plan::offline::sample_count(p.t1_s, self.limits.period_s)
        }))
    }

    /// True when everything received has been planned and executed and the machine is at
    /// rest (moves not made final by [`Kernel::flush`] do not count).
    pub fn is_idle(&self) -> bool {
        let flags = self.shared.flags.load(Ordering::Relaxed);
        let resting = flags & (contour_interp::FLAG_STARVED | contour_interp::FLAG_END) != 0;
        self.drained && self.pending.is_none() && self.queue_depth() == 0 && resting
    }

    /// The oldest warning of the program text not yet taken (at most 64 are kept).
    pub fn take_warning(&mut self) -> Option<String> {
        self.input.take_warning()
    }
}
