//! Seeded random smooth paths for measuring planned time against the jerk-limited optimum:
//! from one seed and a [`Family`], one program that is a single smooth rest-to-rest path
//! (it starts at the origin, where the machine starts, and has no corner, stop or dwell),
//! and a random machine.
//!
//! The families: NURBS in Fanuc G06.2 (degree 2-5, non-uniform clamped knots), Siemens
//! BSPLINE (SD 2 or 3, the degrees the interpreter takes; PL intervals, PW weights) and
//! LinuxCNC G5.2/G5.3 (degree 2-5 via L, P weights), rational half the time with weights
//! 0.5-2; single arcs and helices in G17, G18 or G19 (partial or full, radius 0.5-100 mm
//! log-uniform); and chains of two to six tangent arcs with their own radii (S-curves). The
//! machine is drawn as the limit campaign's ([`crate::campaign`]: per-axis velocity
//! 50-500 mm/s, acceleration 500-10 000 mm/s², jerk 5 000-500 000 mm/s³, log-uniform; 125 or
//! 250 µs); the feed is 3-2000 mm/s (log-uniform: from a feed that binds to far above what
//! the machine reaches). A quarter of the programs are in inch (G20; Siemens G700).
//! LinuxCNC runs under G61 (exact path), Fanuc under G64, Siemens under G64 SOFT: the path
//! has no corner to round.
//!
//! ```
//! use contour_samples::smooth::{Family, case};
//!
//! let c = case(7, Family::FanucNurbs);
//! assert_eq!(c.program, case(7, Family::FanucNurbs).program);
//! assert!(c.program.contains("G06.2"));
//! assert!(c.machine.to_toml_string().contains("[axes.x]"));
//! ```
//!
//! Determinism: the same seed and family give the same bytes on the same platform (`f64`
//! arithmetic and the standard library's `sin`, `cos`, `atan2`, `powf`).

mod arcs;
mod program;
mod spline;
#[cfg(test)]
mod tests;

use crate::cam::CamDialect;
use crate::rng::{Rng, Span};
use contour_machine::Machine;
use program::Program;

/// Feeds drawn, mm/s.
const FEED_MM_S: Span = Span {
    lo: 3.0,
    hi: 2000.0,
};
/// Share of programs in inch.
const INCH: f64 = 0.25;

/// What kind of smooth path a case is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Family {
    /// Fanuc G06.2, degree 2-5, non-uniform knots.
    FanucNurbs,
    /// Siemens BSPLINE, SD 2 or 3, PL and PW.
    SiemensBspline,
    /// LinuxCNC G5.2/G5.3, degree 2-5, P weights.
    LinuxCncNurbs,
    /// One arc or helix (any dialect).
    Arc,
    /// Tangent arcs of different radii in a row (any dialect).
    ArcChain,
}

impl Family {
    /// Every family.
    pub const ALL: [Family; 5] = [
        Family::FanucNurbs,
        Family::SiemensBspline,
        Family::LinuxCncNurbs,
        Family::Arc,
        Family::ArcChain,
    ];

    /// The command-line name: `fanuc`, `siemens`, `linuxcnc`, `arc`, `arc-chain`.
    pub fn name(self) -> &'static str {
        match self {
            Family::FanucNurbs => "fanuc",
            Family::SiemensBspline => "siemens",
            Family::LinuxCncNurbs => "linuxcnc",
            Family::Arc => "arc",
            Family::ArcChain => "arc-chain",
        }
    }

    /// The family of a command-line name.
    pub fn from_name(name: &str) -> Option<Family> {
        Family::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// One smooth case: program, dialect, machine.
#[derive(Debug, Clone)]
pub struct SmoothCase {
    /// The seed it was drawn from.
    pub seed: u64,
    /// Its family.
    pub family: Family,
    /// The dialect the program is written in (its header makes detection find it).
    pub dialect: CamDialect,
    /// The program text.
    pub program: String,
    /// The machine it runs on.
    pub machine: Machine,
    /// The programmed feed, mm/s.
    pub feed_mm_s: f64,
    /// Inch units.
    pub inch: bool,
    /// What the path is, in a few words (form, degree, radii, feed, units).
    pub description: String,
}

/// The case of `seed` in `family`.
pub fn case(seed: u64, family: Family) -> SmoothCase {
    let mut rng = Rng::new(seed, 0x5300_7400 + family as u64);
    let mut machine = crate::campaign::machine::machine(&mut rng, seed);
    machine.name = format!("smooth-{}-{seed}", family.name());
    let dialect = match family {
        Family::FanucNurbs => CamDialect::Fanuc,
        Family::SiemensBspline => CamDialect::Siemens,
        Family::LinuxCncNurbs => CamDialect::LinuxCnc,
        Family::Arc | Family::ArcChain => CamDialect::ALL[rng.below(3)],
    };
    let inch = rng.chance(INCH);
    let feed_mm_s = rng.log_in(FEED_MM_S);
    let mut p = Program::new(dialect, inch);
    p.feed(feed_mm_s);
    let (path, plane) = match family {
        Family::FanucNurbs => (spline::fanuc(&mut p, &mut rng), crate::words::Plane::Xy),
        Family::SiemensBspline => (spline::siemens(&mut p, &mut rng), crate::words::Plane::Xy),
        Family::LinuxCncNurbs => (spline::linuxcnc(&mut p, &mut rng), crate::words::Plane::Xy),
        Family::Arc => arcs::arc(&mut p, &mut rng),
        Family::ArcChain => arcs::chain(&mut p, &mut rng),
    };
    let units = if inch { "inch" } else { "mm" };
    let description = format!("{path}, F {feed_mm_s:.1} mm/s, {units}");
    let comment = format!(
        "contour-samples smooth --family {} --seed {seed}: {} program, machine {}",
        family.name(),
        dialect.name(),
        machine.name
    );
    let name = format!("SMOOTH_{seed}");
    SmoothCase {
        seed,
        family,
        dialect,
        program: p.finish(&name, &comment, plane),
        machine,
        feed_mm_s,
        inch,
        description,
    }
}
