//! One case of the campaign, planned and verified as `contour simulate --verify` does: the
//! detected dialect's interpreter with the machine's settings, [`Builder::for_machine`] with
//! the machine's arc radius tolerance, the planner fed as [`plan_all`] feeds it with the
//! machine's window, samples at `t = k·T`, [`verify_executed`] against the axis limits (v and
//! a within 1 + 1e-6, j within 1.01 where the samples ran under SOFT, deviation within the
//! largest blend tolerance + 1e-6 mm, end point within 1e-9 mm).
//!
//! Two things `contour simulate` does not do: the case's overrides and holds are applied at
//! piece boundaries while planning (as the daemon cuts its queue), and the samples that ran
//! under a DYN mode other than DYNNORM are checked again, run by run, against the axis limits
//! scaled by that mode's factors.
//!
//! [`plan_all`]: contour_plan::offline::plan_all

use contour_gcode::command::Dynamics;
use contour_gcode::{Output, Program};
use contour_machine::Machine;
use contour_plan::ceiling::MachineLimits;
use contour_plan::lookahead::Planner;
use contour_plan::offline::{Builder, Input, sample, sample_count};
use contour_plan::verify::{Check, verify_executed};
use contour_plan::{Limits, Path, Piece, blend};
use contour_samples::campaign::{Control, TimedControl};
use std::fmt;

/// Plan time after which a case counts as never ending, s (cases aim at well under 1 s).
pub const MAX_MOTION_S: f64 = 60.0;
/// Axis names for the reports.
const AXIS_NAMES: [&str; 6] = ["X", "Y", "Z", "A", "B", "C"];

/// Which limits a violation broke.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scope {
    /// The machine's axis limits (what `contour simulate --verify` checks).
    Axes,
    /// The axis limits scaled by a DYN mode's factors, on the samples run under it.
    Dynamics(Dynamics),
}

/// Why a case failed.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// The interpreter or the path builder refused the program.
    Rejected(String),
    /// The planner refused a segment.
    CannotPlan(String),
    /// The plan did not come to rest at the end within [`MAX_MOTION_S`].
    NeverEnds(String),
    /// Planning, sampling or verifying panicked.
    Panicked(String),
    /// A bound was broken.
    Limit {
        /// The bound.
        check: Check,
        /// The axis of a kinematic bound.
        axis: Option<usize>,
        /// The measured ratio to the limit (mm for deviation and end point).
        value: f64,
        /// What was allowed, same unit.
        allowed: f64,
        /// Time of the sample, s.
        t_s: f64,
        /// Program line executing at that sample.
        line: u32,
        /// Which limits.
        scope: Scope,
    },
}

impl Failure {
    /// A short name of the kind of failure: `jerk Y`, `deviation`, `never ends`...
    pub fn kind(&self) -> String {
        match self {
            Failure::Rejected(_) => String::from("rejected"),
            Failure::CannotPlan(_) => String::from("cannot plan"),
            Failure::NeverEnds(_) => String::from("never ends"),
            Failure::Panicked(_) => String::from("panic"),
            Failure::Limit {
                check, axis, scope, ..
            } => {
                let name = match check {
                    Check::Velocity => "velocity",
                    Check::Acceleration => "acceleration",
                    Check::Jerk => "jerk",
                    Check::Deviation => "deviation",
                    Check::EndPoint => "end point",
                };
                let axis = axis.map_or("", |a| AXIS_NAMES[a]);
                let scope = match scope {
                    Scope::Axes => String::new(),
                    Scope::Dynamics(d) => format!(" under {d:?}"),
                };
                format!("{name} {axis}{scope}").replace("  ", " ")
            }
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Rejected(why)
            | Failure::CannotPlan(why)
            | Failure::NeverEnds(why)
            | Failure::Panicked(why) => write!(f, "{}: {why}", self.kind()),
            Failure::Limit {
                check,
                value,
                allowed,
                t_s,
                line,
                ..
            } => {
                let unit = if matches!(check, Check::Deviation | Check::EndPoint) {
                    " mm"
                } else {
                    " x the limit"
                };
                write!(
                    f,
                    "{}: {value:.6}{unit} (allowed {allowed:.6}) at t = {t_s:.5} s, line {line}",
                    self.kind()
                )
            }
        }
    }
}

/// The worst ratios of a trace that passed, over all axes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Peaks {
    /// Largest |v| / v_max.
    pub velocity: f64,
    /// Largest |a| / a_max.
    pub acceleration: f64,
    /// Largest |j| / j_max (SOFT samples).
    pub jerk: f64,
}

/// A case that kept every bound.
#[derive(Debug, Clone, Copy)]
pub struct Passed {
    /// Motion time, s.
    pub duration_s: f64,
    /// Samples verified.
    pub samples: u64,
    /// The worst ratios.
    pub peaks: Peaks,
}

/// The programmed path and the planner inputs of `program` on `machine`, as `contour
/// simulate` reads it.
pub fn read(program: &str, machine: &Machine) -> Result<(Path, Vec<Input>), Failure> {
    let text = program.as_bytes();
    let dialect = contour_gcode::dialect::detect(text);
    let mut b = Builder::for_machine(machine.planner_limits());
    for o in Program::new(text, dialect, machine.interp_config()) {
        match o {
            Output::Command(c) => b
                .command(&c, machine.gcode.arc_radius_tolerance_mm)
                .map_err(|e| Failure::Rejected(format!("line {}: {:?}", e.line, e.error)))?,
            Output::Diagnostic(d) if d.is_error() => return Err(Failure::Rejected(d.to_string())),
            Output::Diagnostic(_) => {}
        }
    }
    Ok(b.finish())
}

/// Applies one control to the planner at plan time `t_s`.
fn apply(planner: &mut Planner, c: &TimedControl, t_s: f64, factor: &mut f64) {
    match c.control {
        Control::Override(f) => {
            *factor = f;
            planner.set_override(f);
        }
        Control::Hold => planner.hold(),
        Control::Resume => {
            // Real time goes on while the motion stands: it resumes at the control's time.
            planner.set_earliest_start(t_s.max(c.at_s));
            planner.resume();
        }
    }
}

/// Plans `inputs` as [`contour_plan::offline::plan_all`] does (the window topped up before
/// every piece), applying `controls` at the end of the first piece that reaches their time;
/// once they are all applied and the planner stands, it is resumed (and an override below
/// 10 % raised to 100 %) so that it can end.
pub fn plan(
    inputs: Vec<Input>,
    m: MachineLimits,
    window_blocks: usize,
    controls: &[TimedControl],
) -> Result<Vec<Piece>, Failure> {
    let mut planner = Planner::new(m, window_blocks);
    let mut pieces: Vec<Piece> = Vec::new();
    let mut inputs = inputs.into_iter();
    let (mut next, mut factor, mut released) = (0, 1.0, false);
    loop {
        while planner.wants_input() {
            match inputs.next() {
                Some(Input::Segment(s)) => planner
                    .push_segment(s)
                    .map_err(|e| Failure::CannotPlan(format!("line {}: {:?}", e.line, e.error)))?,
                Some(other) => planner
                    .push_input(other)
                    .map_err(|e| Failure::CannotPlan(format!("line {}: {:?}", e.line, e.error)))?,
                None => planner.finish(),
            }
        }
        let t_s = pieces.last().map_or(0.0, |p| p.t1_s);
        while let Some(c) = controls.get(next).filter(|c| c.at_s <= t_s) {
            apply(&mut planner, c, t_s, &mut factor);
            next += 1;
        }
        if t_s > MAX_MOTION_S {
            return Err(Failure::NeverEnds(format!(
                "still planning after {t_s:.1} s, {} pieces",
                pieces.len()
            )));
        }
        match planner.next_piece() {
            Some(p) => pieces.push(p),
            // Standing (held, or stopped by a zero override) with controls still to come.
            None if next < controls.len() => {
                apply(&mut planner, &controls[next], t_s, &mut factor);
                next += 1;
            }
            None if !planner.done() && !released => {
                released = true;
                if factor < 0.1 {
                    planner.set_override(1.0);
                }
                planner.set_earliest_start(t_s);
                planner.resume();
            }
            None => break,
        }
    }
    if !planner.done() {
        return Err(Failure::NeverEnds(format!(
            "the planner stands after {} pieces without being done",
            pieces.len()
        )));
    }
    Ok(pieces)
}

/// The samples at `k·T` of a plan, with each sample's piece.
struct Trace {
    positions: Vec<[f64; 6]>,
    soft: Vec<bool>,
    piece: Vec<usize>,
    lines: Vec<u32>,
}

fn trace(pieces: &[Piece], period_s: f64) -> Trace {
    let n = sample_count(pieces.last().map_or(0.0, |p| p.t1_s), period_s);
    let mut t = Trace {
        positions: Vec::with_capacity(n as usize),
        soft: Vec::with_capacity(n as usize),
        piece: Vec::with_capacity(n as usize),
        lines: Vec::with_capacity(n as usize),
    };
    let mut cursor = 0;
    for k in 0..n {
        let Some(s) = sample(pieces, k, period_s, &mut cursor) else {
            break;
        };
        let at = cursor.min(pieces.len() - 1);
        t.positions.push(s.position);
        t.soft.push(pieces[at].segment.modes.soft);
        t.piece.push(at);
        t.lines.push(s.line);
    }
    t
}

/// `limits` with acceleration and jerk scaled by `(fa, fj)`.
fn scaled(limits: &Limits, (fa, fj): (f64, f64)) -> Limits {
    let mut l = *limits;
    for (a, j) in l.acceleration.iter_mut().zip(l.jerk.iter_mut()) {
        *a *= fa;
        *j *= fj;
    }
    l
}

/// Checks the samples run under each DYN mode other than DYNNORM, run by run, against the
/// limits scaled by its factors (kinematics only: the whole trace's check covers the rest).
fn check_dynamics(
    tr: &Trace,
    pieces: &[Piece],
    programmed: &Path,
    ml: &MachineLimits,
) -> Result<(), Failure> {
    let mode_at = |k: usize| pieces[tr.piece[k]].segment.modes.dynamics;
    let mut k0 = 0;
    while k0 < tr.positions.len() {
        let mode = mode_at(k0);
        let mut k1 = k0;
        while k1 < tr.positions.len() && mode_at(k1) == mode {
            k1 += 1;
        }
        let index = mode.index();
        if mode != Dynamics::Norm && k1 - k0 >= 4 {
            let limits = scaled(&ml.limits, ml.dynamics.factors[index]);
            let report = verify_executed(
                &tr.positions[k0..k1],
                &tr.soft[k0..k1],
                ml.period_s,
                programmed,
                &limits,
            );
            if let Err(v) = report.within(1e-6, 1e-6, 0.01, f64::INFINITY, f64::INFINITY) {
                return Err(Failure::Limit {
                    check: v.check,
                    axis: v.axis,
                    value: v.value,
                    allowed: v.allowed,
                    t_s: (k0 + v.sample) as f64 * ml.period_s,
                    line: tr.lines[k0 + v.sample],
                    scope: Scope::Dynamics(mode),
                });
            }
        }
        k0 = k1;
    }
    Ok(())
}

/// Plans, samples and verifies `program` on `machine` with `controls`.
pub fn check(
    program: &str,
    machine: &Machine,
    controls: &[TimedControl],
) -> Result<Passed, Failure> {
    let (programmed, inputs) = read(program, machine)?;
    let ml = machine.planner_limits();
    let window = machine.interpolator.lookahead_blocks as usize;
    let pieces = plan(inputs, ml, window, controls)?;
    if pieces.is_empty() {
        return Ok(Passed {
            duration_s: 0.0,
            samples: 0,
            peaks: Peaks::default(),
        });
    }
    let tr = trace(&pieces, ml.period_s);
    let report = verify_executed(
        &tr.positions,
        &tr.soft,
        ml.period_s,
        &programmed,
        &ml.limits,
    );
    let tolerance = blend::max_tolerance(&programmed) + 1e-6;
    let end = if programmed.segments.is_empty() {
        f64::INFINITY
    } else {
        1e-9
    };
    if let Err(v) = report.within(1e-6, 1e-6, 0.01, tolerance, end) {
        return Err(Failure::Limit {
            check: v.check,
            axis: v.axis,
            value: v.value,
            allowed: v.allowed,
            t_s: v.sample as f64 * ml.period_s,
            line: tr.lines.get(v.sample).copied().unwrap_or(0),
            scope: Scope::Axes,
        });
    }
    if pieces
        .iter()
        .any(|p| p.segment.modes.dynamics != Dynamics::Norm)
    {
        check_dynamics(&tr, &pieces, &programmed, &ml)?;
    }
    let worst = |peaks: &[contour_plan::Peak; 6]| peaks.iter().map(|p| p.ratio).fold(0.0, f64::max);
    Ok(Passed {
        duration_s: pieces.last().map_or(0.0, |p| p.t1_s),
        samples: tr.positions.len() as u64,
        peaks: Peaks {
            velocity: worst(&report.velocity),
            acceleration: worst(&report.acceleration),
            jerk: worst(&report.jerk),
        },
    })
}

/// [`check`], with a panic turned into [`Failure::Panicked`].
pub fn check_caught(
    program: &str,
    machine: &Machine,
    controls: &[TimedControl],
) -> Result<Passed, Failure> {
    std::panic::catch_unwind(|| check(program, machine, controls)).unwrap_or_else(|e| {
        let why = e
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| e.downcast_ref::<&str>().map(|s| (*s).to_owned()))
            .unwrap_or_default();
        Err(Failure::Panicked(why))
    })
}
