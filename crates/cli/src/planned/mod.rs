//! A program turned into planner inputs and planned, the one way every subcommand that plans
//! offline does it (`plan`, `simulate`, `plot`, `run`, `bench`).
//!
//! [`read`] takes the program's commands into [`Builder::for_machine`] as the daemon's
//! streamed builder takes them, printing every diagnostic; [`Read::plan`] runs the lookahead
//! planner over the whole program with the machine's window and its simulated inputs.

pub(crate) mod contour;

use crate::program::ProgramArgs;
use crate::report::render;
use crate::{EXIT_FAILED, EXIT_USAGE};
use contour::Contour;
use contour_gcode::command::Command;
use contour_gcode::program::{Output, Program};
use contour_gcode::{Diagnostic, Severity};
use contour_machine::Machine;
use contour_plan::compress::SmoothingStats;
use contour_plan::offline::{Builder, Input, Offline, plan_all_with_inputs, sample, sample_count};
use contour_plan::{Limits, Path, Sample};
use std::io::BufRead;
use std::path::Path as FsPath;
use std::sync::Arc;

/// Where a program came from, for its diagnostics.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Origin<'a> {
    /// A file: diagnostics show its line with a caret.
    File(&'a FsPath),
    /// A program the command builds in (`contour bench` without a file).
    BuiltIn,
}

impl Origin<'_> {
    /// The name diagnostics start with.
    pub fn name(self) -> String {
        match self {
            Origin::File(f) => f.display().to_string(),
            Origin::BuiltIn => "<built-in>".to_owned(),
        }
    }

    /// Prints the diagnostic `d` on stderr.
    fn report(self, d: &Diagnostic) {
        match self {
            Origin::File(f) => eprintln!("{}", render(f, d)),
            Origin::BuiltIn => eprintln!("{}:{d}", self.name()),
        }
    }
}

/// A program read and turned into planner inputs.
pub(crate) struct Read {
    /// The machine it runs on.
    pub machine: Machine,
    /// Move blocks read.
    pub blocks: usize,
    /// The path as programmed.
    pub programmed: Path,
    /// The planner's inputs (blended segments, stops, dwells, I/O).
    pub inputs: Vec<Input>,
    /// What the smoothing of dense lines did.
    pub smoothing: SmoothingStats,
    /// The contour as programmed behind cutter-compensated moves.
    pub contour: Contour,
}

/// A planned program.
pub(crate) struct Planned {
    /// The machine it was planned for.
    pub machine: Machine,
    /// The path as programmed (what the trace is checked against).
    pub programmed: Path,
    /// The path as executed (corners blended).
    pub path: Path,
    /// The pieces and the planner's counters.
    pub plan: Offline,
    /// Move blocks read.
    pub moves: usize,
    /// The machine's axis limits.
    pub limits: Limits,
    /// Interpolation period, s.
    pub period_s: f64,
    /// The machine has rotary axes (traces carry six positions).
    pub rotary: bool,
    /// Lookahead window, segments.
    pub window: usize,
    /// What the smoothing of dense lines did.
    pub smoothing: SmoothingStats,
    /// The contour as programmed behind cutter-compensated moves.
    pub contour: Contour,
}

/// One setpoint of a planned program.
pub(crate) struct Sampled {
    /// k·T, s.
    pub t_s: f64,
    /// The setpoint.
    pub sample: Sample,
    /// The piece it was sampled on.
    pub piece: usize,
}

impl Planned {
    /// Setpoints from `t = 0` to the end of the plan.
    pub fn steps(&self) -> u64 {
        sample_count(self.plan.duration_s, self.period_s)
    }

    /// The setpoints at `t = k·T`, `k = 0, 1, …`, as the real-time loop samples them.
    pub fn samples(&self) -> impl Iterator<Item = Sampled> + '_ {
        let mut cursor = 0;
        (0..self.steps()).map_while(move |k| {
            let sample = sample(&self.plan.pieces, k, self.period_s, &mut cursor)?;
            Some(Sampled {
                t_s: k as f64 * self.period_s,
                sample,
                piece: cursor,
            })
        })
    }
}

/// Reads `program` from `origin` into planner inputs on `machine`, printing every
/// diagnostic; `Err` carries the exit code.
pub(crate) fn read<R: BufRead>(
    program: Program<R>,
    origin: Origin<'_>,
    machine: Machine,
) -> Result<Read, u8> {
    let tolerance_mm = machine.gcode.arc_radius_tolerance_mm;
    let mut builder = Builder::for_machine(machine.planner_limits());
    let mut blocks = 0;
    let mut failed = false;
    let mut contour = Contour::default();
    for item in program {
        match item {
            Output::Command(c) => {
                if let Command::Move(mv) = &c {
                    blocks += 1;
                    contour.push(mv, tolerance_mm);
                }
                if let Err(e) = builder.command(&c, tolerance_mm) {
                    eprintln!(
                        "{}:{}: error: cannot build the path: {}",
                        origin.name(),
                        e.line,
                        e.error
                    );
                    failed = true;
                }
            }
            Output::Diagnostic(d) => {
                origin.report(&d);
                failed |= d.severity == Severity::Error;
            }
        }
    }
    if failed {
        return Err(EXIT_FAILED);
    }
    let smoothing = builder.smoothing();
    let (programmed, inputs) = builder.finish();
    Ok(Read {
        machine,
        blocks,
        programmed,
        inputs,
        smoothing,
        contour,
    })
}

/// Reads the program `file` on the machine of `args` (see [`read`]).
pub(crate) fn read_file(file: &FsPath, args: &ProgramArgs) -> Result<Read, u8> {
    let usage = |e: String| {
        eprintln!("contour: {e}");
        EXIT_USAGE
    };
    let machine = args.machine().map_err(usage)?;
    let (program, _) = args.open(file, &machine).map_err(usage)?;
    read(program, Origin::File(file), machine)
}

/// Reads and plans the program `file`; `Err` carries the exit code.
pub(crate) fn plan_file(file: &FsPath, args: &ProgramArgs) -> Result<Planned, u8> {
    read_file(file, args)?.plan(Origin::File(file))
}

impl Read {
    /// Plans the inputs with the machine's window and simulated inputs, reporting an error
    /// as coming from `origin`; `Err` carries the exit code.
    pub fn plan(self, origin: Origin<'_>) -> Result<Planned, u8> {
        let path = Path {
            segments: self
                .inputs
                .iter()
                .filter_map(|i| match i {
                    Input::Segment(s) => Some(s.clone()),
                    _ => None,
                })
                .collect(),
        };
        let machine = self.machine;
        let limits = machine.planner_limits();
        let window = machine.interpolator.lookahead_blocks as usize;
        let planned = {
            let _planning = crate::progress::busy("planning");
            plan_all_with_inputs(self.inputs, limits, window, Arc::new(machine.sim_inputs()))
        };
        let plan = planned.map_err(|e| {
            eprintln!(
                "{}:{}: error: cannot plan: {}",
                origin.name(),
                e.line,
                e.error
            );
            EXIT_FAILED
        })?;
        Ok(Planned {
            rotary: machine.has_rotary_axes(),
            machine,
            programmed: self.programmed,
            path,
            plan,
            moves: self.blocks,
            limits: limits.limits,
            period_s: limits.period_s,
            window,
            smoothing: self.smoothing,
            contour: self.contour,
        })
    }
}
