//! Shared by the tests of the smoothing of dense CAM lines (`smoothing.rs`, `ripple.rs`):
//! the generated programs of `contour_samples::cam` read and planned as `contour plan` /
//! `contour simulate --verify` do it (the dialect's interpreter with the machine's settings,
//! [`Builder::for_machine`] with the machine's arc radius tolerance, [`plan_all`] with the
//! machine's window), the machines they run on, the plan sampled at `k·T`, and paths looked
//! up by arc length. (Not every test file uses every helper.)
#![allow(dead_code)]

use crate::common;
use contour_gcode::command::Feed;
use contour_gcode::config::{DEFAULT_ARC_RADIUS_TOLERANCE_MM, InterpConfig};
use contour_gcode::{Dialect, Output, Program};
use contour_geom::{Curve, Point};
use contour_plan::Path;
use contour_plan::ceiling::{DynamicsTable, MachineLimits};
use contour_plan::compress::SmoothingStats;
use contour_plan::offline::{Builder, Input, Offline, plan_all, sample, sample_count};
use contour_plan::path::segment_starts;
use contour_samples::cam::{CamDialect, CamSpec, Family, cam_program};

/// Path blocks of the generated programs: small, so that a debug build stays fast.
pub const BLOCKS: usize = 400;

/// The acceleration and jerk factors of the built-in machine's DYNNORM, DYNPOS, DYNROUGH,
/// DYNSEMIFIN, DYNFINISH (`contour_machine::Dynamics::default`, which the command line
/// applies and [`common::machine`] leaves out): Siemens `CYCLE832(…,_FINISH)` runs under
/// DYNFINISH.
pub const BUILTIN_DYNAMICS: DynamicsTable = DynamicsTable {
    factors: [(1.0, 1.0), (1.0, 1.0), (1.0, 1.5), (0.8, 0.6), (0.6, 0.3)],
};

/// A machine as the command line plans on it.
#[derive(Clone, Copy)]
pub struct Machine {
    pub name: &'static str,
    pub limits: MachineLimits,
    pub window_blocks: usize,
}

/// The built-in machine: [`common::machine`] with its DYN factors, a 1000-block window.
pub fn builtin() -> Machine {
    let mut limits = common::machine();
    limits.dynamics = BUILTIN_DYNAMICS;
    Machine {
        name: "builtin",
        limits,
        window_blocks: 1000,
    }
}

/// A gentle machine: X, Y 250 mm/s, 2000 mm/s², 50 000 mm/s³; Z 150, 1500, 30 000; 125 µs.
pub fn low_jerk() -> Machine {
    let limits = MachineLimits {
        limits: common::low_jerk_limits(),
        ..builtin().limits
    };
    Machine {
        name: "low-jerk",
        limits,
        window_blocks: 1000,
    }
}

/// A small program of `family` and `seed`: rounded, mm, LinuxCNC, F3000, [`BLOCKS`] blocks.
pub fn spec(family: Family, seed: u64) -> CamSpec {
    CamSpec {
        blocks_hint: BLOCKS,
        ..CamSpec::new(family, seed)
    }
}

/// `spec` in inch when `inch`.
pub fn in_units(spec: CamSpec, inch: bool) -> CamSpec {
    CamSpec { inch, ..spec }
}

pub fn units(spec: &CamSpec) -> &'static str {
    if spec.inch { "inch" } else { "mm" }
}

pub fn dialect(d: CamDialect) -> Dialect {
    match d {
        CamDialect::LinuxCnc => Dialect::LinuxCnc,
        CamDialect::Fanuc => Dialect::Fanuc,
        CamDialect::Siemens => Dialect::Siemens,
    }
}

/// A program planned as `contour plan` plans it.
pub struct Planned {
    /// The path as programmed (what the trace is verified against).
    pub programmed: Path,
    /// The path as executed: smoothed, corners blended.
    pub executed: Path,
    pub plan: Offline,
    pub smoothing: SmoothingStats,
}

/// Reads and plans the program of `spec` on `m`.
pub fn plan(spec: &CamSpec, m: &Machine) -> Planned {
    plan_text(&cam_program(spec), spec.dialect, m)
}

/// Reads and plans `text`, in dialect `d`, on `m`.
pub fn plan_text(text: &str, d: CamDialect, m: &Machine) -> Planned {
    let mut b = Builder::for_machine(m.limits);
    for o in Program::new(text.as_bytes(), dialect(d), InterpConfig::default()) {
        match o {
            Output::Command(c) => b.command(&c, DEFAULT_ARC_RADIUS_TOLERANCE_MM).unwrap(),
            Output::Diagnostic(d) => assert!(!d.is_error(), "{d}"),
        }
    }
    let smoothing = b.smoothing();
    let (programmed, inputs) = b.finish();
    let segments = inputs.iter().filter_map(|i| match i {
        Input::Segment(s) => Some(s.clone()),
        _ => None,
    });
    let executed = Path {
        segments: segments.collect(),
    };
    let plan = plan_all(inputs, m.limits, m.window_blocks).unwrap();
    Planned {
        programmed,
        executed,
        plan,
        smoothing,
    }
}

/// The widest smoothing band of the program, mm.
pub fn band_mm(p: &Planned) -> f64 {
    let bands = p.programmed.segments.iter().map(|s| s.modes.smoothing_mm);
    bands.fold(0.0, f64::max)
}

/// The plan sampled at `k·T` as `contour simulate` samples it, with what each sample ran on.
pub struct Trace {
    pub positions: Vec<[f64; 6]>,
    pub speeds_mm_s: Vec<f64>,
    /// The programmed feed of the segment of each sample's piece.
    pub feeds: Vec<Feed>,
    /// Whether that piece ran under SOFT (the verifier checks jerk only there).
    pub soft: Vec<bool>,
}

pub fn trace(p: &Planned, period_s: f64) -> Trace {
    let pieces = &p.plan.pieces;
    let n = sample_count(p.plan.duration_s, period_s) as usize;
    let mut t = Trace {
        positions: Vec::with_capacity(n),
        speeds_mm_s: Vec::with_capacity(n),
        feeds: Vec::with_capacity(n),
        soft: Vec::with_capacity(n),
    };
    let mut cursor = 0;
    for k in 0..n as u64 {
        let Some(s) = sample(pieces, k, period_s, &mut cursor) else {
            break;
        };
        let piece = pieces.get(cursor).or(pieces.last()).unwrap();
        t.positions.push(s.position);
        t.speeds_mm_s.push(s.speed_mm_s);
        t.feeds.push(piece.segment.feed);
        t.soft.push(piece.segment.modes.soft);
    }
    t
}

/// A path looked up by arc length from its start.
pub struct Along<'a> {
    pub path: &'a Path,
    /// Arc length at the start of each segment, and at the end.
    pub starts: Vec<f64>,
}

impl<'a> Along<'a> {
    pub fn new(path: &'a Path) -> Along<'a> {
        Along {
            path,
            starts: segment_starts(&path.segments),
        }
    }

    pub fn length(&self) -> f64 {
        *self.starts.last().unwrap()
    }

    /// `f` of the curve at arc length `s` of the path, and the arc length along that curve.
    pub fn on_curve<T>(&self, s: f64, f: impl Fn(&Curve, f64) -> T) -> T {
        let last = self.path.segments.len();
        let i = self.starts.partition_point(|&x| x <= s).clamp(1, last) - 1;
        let curve = &self.path.segments[i].curve;
        f(curve, (s - self.starts[i]).clamp(0.0, curve.length()))
    }

    pub fn curvature(&self, s: f64) -> f64 {
        self.on_curve(s, |c, u| c.curvature_at_s(u))
    }

    pub fn point(&self, s: f64) -> Point {
        self.on_curve(s, |c, u| c.point_at_s(u))
    }
}

/// Runs `job` on every item on two threads (CI has two cores); results in item order.
pub fn parallel<T: Sync, R: Send>(items: &[T], job: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(item) = items.get(i) else { break };
                    let r = job(item);
                    results.lock().unwrap().push((i, r));
                }
            });
        }
    });
    let mut results = results.into_inner().unwrap();
    results.sort_by_key(|r| r.0);
    results.into_iter().map(|r| r.1).collect()
}

/// A program and the machine it is planned on.
pub struct Case {
    pub spec: CamSpec,
    pub machine: Machine,
}

impl Case {
    pub fn name(&self) -> String {
        let s = &self.spec;
        let (family, dialect) = (s.family.name(), s.dialect.name());
        format!(
            "{family:<13} {:<4} {:<8} {dialect:<8} seed {}",
            units(s),
            self.machine.name,
            s.seed
        )
    }
}
