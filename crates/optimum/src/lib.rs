//! The jerk-limited time-optimal traversal of a planned path: the reference that plans are
//! measured against.
//!
//! [`optimum`] takes the planner's inputs ([`contour_plan::offline::Input`]: segments with
//! their curves, feeds and modes, exact stops, dwells) and the machine
//! ([`contour_plan::ceiling::MachineLimits`]) and computes, offline, the shortest time in
//! which the path can be traversed within the programmed feed and every axis's velocity,
//! acceleration and (under SOFT) jerk limit, with the dynamics factors of each segment's
//! mode. It uses the conventions of [`contour_plan::program_lower_bound`] (the velocity- and
//! acceleration-only bound): the motion is at rest at the program's ends, at corners, exact
//! stops and dwells ([`section`]), feeds cap the path speed as there, and the chord-error cap
//! at the interpolation period applies. Where the curvature jumps (a knot of a degree-2
//! NURBS, a line-arc junction) the jerk is the sampled one the verifier checks
//! ([`reserve`]).
//!
//! **Method.** Each rest-to-rest section is solved alone, over the squared path speed
//! `b(s) = v²` at the nodes of an arc-length grid ([`grid`]: at least
//! [`Settings::cells_per_section`] cells, graded in time towards rest, shorter than a
//! quarter period there). Between the nodes the profile is the cubic Hermite interpolant of
//! `b` with finite-difference slopes ([`rows`]), so the path acceleration is continuous.
//! Velocity and acceleration limits are linear in `b`; the time is convex in `b`; the jerk
//! limits are not convex and are replaced, around the current profile, by an inner linear
//! approximation ([`problem`]). The resulting second-order cone programs are solved in
//! sequence (a convex-concave procedure: every iterate is feasible and no slower than the
//! last) until a step gains less than [`Settings::tolerance`] ([`solve`]). The motion between
//! the nodes is then sampled at the machine's period and checked with the verifier's finite
//! differences ([`check`]); a motion over a limit is slowed down uniformly until it passes,
//! so the reported duration is the time of a motion that passes the project's verification
//! (velocity and acceleration within 1e-6, jerk within 1 %).
//!
//! **Accuracy.** The constraints hold at the nodes and a few points inside the cells, and
//! the iteration stops at a local optimum of a non-convex problem, so the figure is an
//! estimate of the optimum from above. With the default 2000 cells: within 0.06 % of
//! Ruckig's time-optimal duration on straight moves of 0.01-500 mm, within 0.1 % of
//! [`contour_plan::program_lower_bound`] when the jerk limit is 1e9 mm/s³ on arcs, helices
//! and NURBS (`tests/`). **Speed.** One to four seconds per section on a smooth path (three
//! or four cone programs of a few thousand nodes); sections with curvature steps (line-arc
//! junctions, degree-2 NURBS) take ten to thirty iterations, tens of seconds. Sections are
//! solved on all cores. **Stalls.** When the cone solver stops short of its tolerances on a
//! subproblem, its last iterate is pulled inside the constraints and the iteration goes on
//! or, gaining less than the tolerance, ends; [`Optimum::stalls`] says where that happened
//! and how much the step before gained.
#![forbid(unsafe_code)]

pub mod check;
mod error;
pub mod estimate;
mod feasible;
pub mod grid;
pub mod limits;
pub mod node;
pub mod problem;
pub mod reserve;
pub mod rows;
pub mod section;
mod settings;
pub mod solve;
mod start;
pub mod timing;

use contour_plan::ceiling::MachineLimits;
use contour_plan::offline::Input;

pub use check::{Checked, Peaks};
pub use error::OptimumError;
pub use settings::{MIN_CELLS, Settings};
pub use solve::{ProfilePoint, SectionOptimum};

/// The jerk-limited optimum of a program.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// Total duration: the sections' motion plus the dwells, s.
    pub duration_s: f64,
    /// Time in motion, s.
    pub motion_s: f64,
    /// Time dwelling (G4), s.
    pub dwell_s: f64,
    /// Every rest-to-rest section in program order.
    pub sections: Vec<SectionOptimum>,
}

impl Optimum {
    /// Grid cells over all sections.
    pub fn cells(&self) -> usize {
        self.sections.iter().map(|s| s.cells).sum()
    }

    /// The sections whose iteration ended on a stalled solver
    /// ([`SectionOptimum::stalled_gain`]).
    pub fn stalls(&self) -> Stalls {
        let gains = self.sections.iter().filter_map(|s| s.stalled_gain);
        Stalls {
            sections: gains.clone().count(),
            largest_gain: gains.fold(0.0, f64::max),
        }
    }

    /// The largest slow-down any section needed to pass the sampled check (1 for none).
    pub fn worst_scale(&self) -> f64 {
        self.sections
            .iter()
            .map(|s| s.checked.scale)
            .fold(1.0, f64::max)
    }
}

/// How many sections ended on a stalled solver, and the largest relative gain of the step
/// before the stall (0 when none stalled; infinite when a first subproblem stalled): the
/// answer is within about that share of converged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stalls {
    /// Sections that ended on a stall.
    pub sections: usize,
    /// The largest relative gain of their last converged step.
    pub largest_gain: f64,
}

/// The jerk-limited time-optimal traversal of `inputs` on machine `m`, computed with
/// `settings`; see the crate documentation for the method and its conventions.
pub fn optimum(
    inputs: &[Input],
    m: &MachineLimits,
    settings: &Settings,
) -> Result<Optimum, OptimumError> {
    settings.validate()?;
    if !(m.period_s > 0.0 && m.period_s.is_finite()) {
        return Err(OptimumError::BadPeriod);
    }
    let split = section::split(inputs);
    let sections = solve_all(&split.sections, m, settings)?;
    let motion_s = sections.iter().map(|s| s.duration_s).sum();
    Ok(Optimum {
        duration_s: motion_s + split.dwell_s,
        motion_s,
        dwell_s: split.dwell_s,
        sections,
    })
}

/// Every section solved, on as many threads as the machine has cores (the sections are
/// independent, so the answer does not depend on the thread count); the first error in
/// program order wins.
fn solve_all(
    sections: &[section::Section],
    m: &MachineLimits,
    settings: &Settings,
) -> Result<Vec<SectionOptimum>, OptimumError> {
    let threads = std::thread::available_parallelism().map_or(1, usize::from);
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut answers: Vec<Option<Result<SectionOptimum, OptimumError>>> =
        (0..sections.len()).map(|_| None).collect();
    let solved = std::sync::Mutex::new(&mut answers);
    std::thread::scope(|scope| {
        for _ in 0..threads.min(sections.len()) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(section) = sections.get(i) else {
                        break;
                    };
                    let answer = solve::solve_section(section, m, settings);
                    let failed = answer.is_err();
                    solved.lock().unwrap_or_else(|e| e.into_inner())[i] = Some(answer);
                    if failed {
                        // Later sections cannot change the outcome.
                        next.fetch_max(sections.len(), std::sync::atomic::Ordering::Relaxed);
                    }
                }
            });
        }
    });
    answers
        .into_iter()
        .map_while(|a| a)
        .collect::<Result<Vec<_>, _>>()
}
