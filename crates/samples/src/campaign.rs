//! Seeded random test cases for the planner's limit campaign: from one seed, a small program
//! (5-40 code lines) in one dialect, a random machine, and feed overrides and holds to apply
//! while it runs.
//!
//! The program mixes what the planner must keep within the limits: corners under `G64 P`
//! (ADIS, CTOL, the machine's tolerance) with segments of 0.01-50 mm, runs of short lines
//! (smoothing), arcs and helices in G17, G18 and G19 (centre and radius form, tangent or
//! cornered, full turns), NURBS of degree 2-5 (LinuxCNC G5.2/G5.3 and G5/G5.1, Fanuc G06.2
//! with non-uniform and repeated knots, Siemens BSPLINE with SD, PL and PW), dwells, exact
//! stops (G61, G61.1, G60, G9), path-mode, plane, distance-mode, units and feed-mode (G93)
//! changes, feed changes, rapids, events (M8, M1), and on Siemens BRISK/SOFT, DYN modes,
//! CYCLE832 and the compressor. The machine has per-axis velocity 50-500 mm/s, acceleration
//! 500-10 000 mm/s² and jerk 5 000-500 000 mm/s³ (log-uniform, so the jerk spans 100×), a
//! 125 or 250 µs period, and DYN factors at most 1 (the axis limits are the hard ones).
//!
//! ```
//! use contour_samples::campaign::case;
//!
//! let c = case(7);
//! assert_eq!(c.program, case(7).program);
//! assert!(c.code_lines >= 5 && c.code_lines <= 48);
//! let toml = c.machine.to_toml_string();
//! assert!(toml.contains("[axes.x]"));
//! ```
//!
//! Lengths are sized from an estimate of the motion time (each program aims at a random
//! budget of 0.05-0.6 s on its machine), so that ten thousand cases plan in a minute.
//! Determinism: the same seed gives the same bytes on the same platform (`f64` arithmetic and
//! the standard library's `sin`, `cos`, `powf`).

mod controls;
pub(crate) mod machine;
pub(crate) mod moves;
pub(crate) mod nurbs;
#[cfg(test)]
mod tests;
pub(crate) mod text;

use crate::cam::CamDialect;
use crate::rng::Rng;
use contour_machine::Machine;
use std::ops::RangeInclusive;

pub use controls::{Control, TimedControl};

/// Shortest and longest code-line target of a program (the last feature may run past the
/// target by up to 14 lines, a Fanuc NURBS of order 6 with its knot blocks).
pub const PROGRAM_LINES: RangeInclusive<usize> = 5..=40;

/// What a case contains, for coverage counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Feature {
    /// A run of G1 lines with random corners.
    Corners,
    /// A run of short, gently turning lines (what the smoothing collects).
    DenseLines,
    /// An arc in the plane (G17 = 0, G18 = 1, G19 = 2).
    Arc(u8),
    /// An arc with a lift along the plane's normal.
    Helix,
    /// An arc that starts along the tangent of the move before.
    TangentArc,
    /// An arc of one or more full turns.
    FullCircle,
    /// A NURBS of this degree.
    Nurbs(u8),
    /// A rational NURBS (not all weights 1).
    RationalNurbs,
    /// A Fanuc NURBS with a repeated interior knot.
    RepeatedKnot,
    /// A G5 cubic or G5.1 quadratic Bézier (LinuxCNC).
    Bezier,
    /// G4.
    Dwell,
    /// G9 or a modal exact stop (G61.1, G60).
    ExactStop,
    /// G61 exact path.
    ExactPath,
    /// A blending mode with a tolerance (G64 P, ADIS, CTOL, the machine's).
    Blending,
    /// A new feed.
    FeedChange,
    /// Inverse-time feed (G93).
    InverseTime,
    /// Inch units for a while.
    Inch,
    /// Incremental distance mode for a while.
    Incremental,
    /// A rapid move.
    Rapid,
    /// BRISK (Siemens).
    Brisk,
    /// SOFT after BRISK (Siemens).
    Soft,
    /// A DYN mode other than DYNNORM (Siemens).
    Dynamics,
    /// CYCLE832 (Siemens).
    Cycle832,
    /// Smoothing selected (COMPCAD, G05.1 Q1).
    Smoothing,
    /// An event between moves (M8/M9, M1).
    Event,
    /// Feed overrides or holds applied while the program runs.
    Controls,
}

/// One test case: program, dialect, machine, controls.
#[derive(Debug, Clone)]
pub struct Case {
    /// The seed it was drawn from.
    pub seed: u64,
    /// The dialect the program is written in (its header makes detection find it).
    pub dialect: CamDialect,
    /// The program text.
    pub program: String,
    /// Code lines of the program (not comments).
    pub code_lines: usize,
    /// The machine it runs on.
    pub machine: Machine,
    /// Overrides and holds to apply while it runs, in time order (empty for most cases).
    pub controls: Vec<TimedControl>,
    /// What the program contains.
    pub features: Vec<Feature>,
    /// The generator's estimate of the motion time without controls, s.
    pub estimate_s: f64,
}

/// The case of `seed`.
pub fn case(seed: u64) -> Case {
    let mut rng = Rng::new(seed, 0xCA3B_A16E);
    let machine = machine::machine(&mut rng, seed);
    let dialect = CamDialect::ALL[rng.below(3)];
    let target_lines = rng.pick(&PROGRAM_LINES);
    let budget_s = rng.log_range(0.04, 0.4);
    let mut w = text::Writer::new(dialect, &machine, seed, budget_s, target_lines);
    moves::program(&mut w, &mut rng);
    let controls = controls::controls(&mut rng, w.estimate_s);
    let mut features = w.features.clone();
    if !controls.is_empty() {
        features.push(Feature::Controls);
    }
    features.sort();
    features.dedup();
    let estimate_s = w.estimate_s;
    let written = w.finish(&controls);
    Case {
        seed,
        dialect,
        program: written.text,
        code_lines: written.code_lines,
        machine,
        controls,
        features,
        estimate_s,
    }
}
