//! Planned time against the jerk-limited optimum over seeded random smooth paths
//! ([`contour_samples::smooth`]: Fanuc, Siemens and LinuxCNC NURBS, arcs and helices,
//! chains of tangent arcs, each one rest-to-rest path on a random machine).
//!
//! Every case prints its seed, family, description, planned and optimum time, their ratio,
//! the optimum's worst check scale and stalls; every family prints the worst, median and
//! 90th percentile of planned/optimum. Asserted (what must always hold): the path is one
//! rest-to-rest section (the generator's promise); the optimum is not below the speed bound
//! (the time at the feed, axis velocity and chord caps, without acceleration), not above
//! the plan (the plan is feasible; up to the optimum's tolerance), and needed at most a 1 %
//! slow-down to pass the sampled check. The ratio itself is measured, not asserted.
//!
//! The velocity/acceleration bound ([`program_lower_bound`]) is printed and the cases where
//! the optimum is below it are counted, not failed: its centripetal cap is the constant-speed
//! one, `sqrt(A_i / |κN_i|)`, while the axis acceleration is `T_i s̈ + κN_i v²`, so a motion
//! that brakes where the tangent and the curvature load an axis in opposite directions may
//! pass above that cap within the limit (LinuxCNC seed 1: 198 mm/s at s = 54 mm where the cap
//! is 188 mm/s, X at 488 of 500 mm/s²), and the optimum then ends up to a few tenths of a
//! percent below the "bound".
//!
//! `SMOOTH_SEEDS` sets the cases per family (seeds 0..N; the default test otherwise takes a
//! short fixed list, the long variant 30), `SMOOTH_FAMILIES` which families (names as
//! `contour-samples smooth --family` takes them, comma-separated; default all),
//! `SMOOTH_THREADS` how many cases run at once (default 1: each case is one section, solved on one thread). The long
//! variant: `cargo test --release -p contour-optimum --test smooth_campaign -- --ignored
//! --nocapture`.

use contour_gcode::{Output, Program};
use contour_machine::Machine;
use contour_optimum::{Settings, optimum};
use contour_plan::ceiling::MachineLimits;
use contour_plan::offline::{Builder, Input, plan_all};
use contour_plan::program_lower_bound;
use contour_samples::smooth::{Family, SmoothCase, case};
use std::sync::Mutex;
use std::time::Instant;

/// The default test's cases: two per family in release, one in the dev profile, among the
/// first seeds those whose optimum solves in a few seconds (most take 10-100 s; the long
/// variant takes every seed).
const DEFAULT_CASES: &[(Family, u64)] = if cfg!(debug_assertions) {
    &[
        (Family::FanucNurbs, 1),
        (Family::SiemensBspline, 1),
        (Family::LinuxCncNurbs, 0),
        (Family::Arc, 1),
        (Family::ArcChain, 1),
    ]
} else {
    &[
        (Family::FanucNurbs, 1),
        (Family::FanucNurbs, 4),
        (Family::SiemensBspline, 0),
        (Family::SiemensBspline, 1),
        (Family::LinuxCncNurbs, 0),
        (Family::LinuxCncNurbs, 1),
        (Family::Arc, 0),
        (Family::Arc, 1),
        (Family::ArcChain, 1),
    ]
};
/// Cases per family of the long variant.
const LONG_SEEDS: u64 = 30;
/// Grid of the velocity/acceleration bound, mm.
const BOUND_GRID_MM: f64 = 0.01;

/// One case measured.
#[derive(Debug, Clone)]
struct Measured {
    seed: u64,
    family: Family,
    description: String,
    bound_s: f64,
    /// The speed bound: the velocity/acceleration bound on the machine with (practically)
    /// unlimited acceleration, s.
    speed_bound_s: f64,
    planned_s: f64,
    optimum_s: f64,
    sections: usize,
    worst_scale: f64,
    stalled_sections: usize,
    stalled_gain: f64,
    /// Wall time of the optimum, s.
    solve_s: f64,
}

impl Measured {
    fn ratio(&self) -> f64 {
        self.planned_s / self.optimum_s
    }

    /// True when the optimum is below the velocity/acceleration bound (see the module
    /// documentation).
    fn below_bound(&self) -> bool {
        self.optimum_s < self.bound_s * 0.999
    }

    /// The properties that must hold, as failure messages.
    fn violations(&self) -> Vec<String> {
        let mut out = Vec::new();
        if self.sections != 1 {
            out.push(format!("{} rest-to-rest sections", self.sections));
        }
        if self.optimum_s < self.speed_bound_s * 0.999 {
            out.push(format!(
                "optimum {:.6} s below the speed bound {:.6} s",
                self.optimum_s, self.speed_bound_s
            ));
        }
        if self.optimum_s > self.planned_s * 1.001 {
            out.push(format!(
                "optimum {:.6} s above the plan {:.6} s",
                self.optimum_s, self.planned_s
            ));
        }
        if self.worst_scale >= 1.01 {
            out.push(format!("check scale {:.4}", self.worst_scale));
        }
        out
    }
}

/// The planner inputs of a case as `contour plan` builds them (the campaign's `read`).
fn inputs(c: &SmoothCase) -> Result<Vec<Input>, String> {
    let m: &Machine = &c.machine;
    let text = c.program.as_bytes();
    let dialect = contour_gcode::dialect::detect(text);
    let mut b = Builder::for_machine(m.planner_limits());
    for o in Program::new(text, dialect, m.interp_config()) {
        match o {
            Output::Command(cmd) => b
                .command(&cmd, m.gcode.arc_radius_tolerance_mm)
                .map_err(|e| format!("line {}: {:?}", e.line, e.error))?,
            Output::Diagnostic(d) if d.is_error() => return Err(d.to_string()),
            Output::Diagnostic(_) => {}
        }
    }
    Ok(b.finish().1)
}

/// The smallest velocity, acceleration and jerk over the axes, and the period, as text.
fn slowest_axis(m: &Machine) -> String {
    let axes = [m.axes.x, m.axes.y, m.axes.z];
    let least = |f: fn(&contour_machine::AxisLimits) -> f64| {
        axes.iter().map(f).fold(f64::INFINITY, f64::min)
    };
    format!(
        "slowest axis {} mm/s, {} mm/s², {} mm/s³; {} µs",
        least(|a| a.max_velocity_mm_s),
        least(|a| a.max_acceleration_mm_s2),
        least(|a| a.max_jerk_mm_s3),
        m.interpolator.period_us
    )
}

/// `m` with every axis's acceleration a billion times larger.
fn unlimited_acceleration(mut m: MachineLimits) -> MachineLimits {
    for a in &mut m.limits.acceleration {
        *a *= 1e9;
    }
    m
}

/// Plans and solves one case.
fn measure(seed: u64, family: Family) -> Result<Measured, String> {
    let c = case(seed, family);
    let inp = inputs(&c)?;
    let m = c.machine.planner_limits();
    let planned = plan_all(
        inp.clone(),
        m,
        c.machine.interpolator.lookahead_blocks as usize,
    )
    .map_err(|e| format!("plan: {e:?}"))?;
    let start = Instant::now();
    let o = optimum(&inp, &m, &Settings::default()).map_err(|e| format!("optimum: {e}"))?;
    let solve_s = start.elapsed().as_secs_f64();
    let stalls = o.stalls();
    Ok(Measured {
        seed,
        family,
        description: format!("{}; {}", c.description, slowest_axis(&c.machine)),
        bound_s: program_lower_bound(&inp, &m, BOUND_GRID_MM).duration_s,
        speed_bound_s: program_lower_bound(&inp, &unlimited_acceleration(m), BOUND_GRID_MM)
            .duration_s,
        planned_s: planned.duration_s,
        optimum_s: o.duration_s,
        sections: o.sections.len(),
        worst_scale: o.worst_scale(),
        stalled_sections: stalls.sections,
        stalled_gain: stalls.largest_gain,
        solve_s,
    })
}

/// The value at fraction `q` of the sorted `values` (nearest rank).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let i = ((sorted.len() as f64 * q).ceil() as usize).clamp(1, sorted.len()) - 1;
    sorted[i]
}

/// Prints the worst, median and 90th percentile of planned/optimum over `cases`.
fn summary(name: &str, cases: &[&Measured]) {
    if cases.is_empty() {
        return;
    }
    let mut r: Vec<f64> = cases.iter().map(|m| m.ratio()).collect();
    r.sort_by(f64::total_cmp);
    println!(
        "summary {name:<10} count {:>3}  worst {:.4}  median {:.4}  p90 {:.4}  best {:.4}  \
         below the v/a bound {}",
        r.len(),
        r[r.len() - 1],
        quantile(&r, 0.5),
        quantile(&r, 0.9),
        r[0],
        cases.iter().filter(|m| m.below_bound()).count()
    );
}

/// Seeds `0..seeds` of every family (or of those `SMOOTH_FAMILIES` names, comma-separated),
/// seed by seed: a run cut short has about as many cases of each.
fn every_family(seeds: u64) -> Vec<(Family, u64)> {
    let chosen = std::env::var("SMOOTH_FAMILIES").ok();
    let families: Vec<Family> = Family::ALL
        .into_iter()
        .filter(|f| {
            chosen
                .as_deref()
                .is_none_or(|list| list.split(',').any(|n| n.trim() == f.name()))
        })
        .collect();
    (0..seeds)
        .flat_map(|s| families.iter().map(move |f| (*f, s)))
        .collect()
}

/// Measures `jobs` on `SMOOTH_THREADS` threads, prints every case and the summaries, and
/// fails on any case that breaks a property or could not be measured.
fn campaign(jobs: Vec<(Family, u64)>) {
    let threads: usize = std::env::var("SMOOTH_THREADS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1);
    let next = Mutex::new(jobs.into_iter());
    let results: Mutex<Vec<Result<Measured, String>>> = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1) {
            scope.spawn(|| {
                loop {
                    let job = next.lock().unwrap().next();
                    let Some((family, seed)) = job else { break };
                    let r = measure(seed, family)
                        .map_err(|e| format!("{} seed {seed}: {e}", family.name()));
                    if let Ok(m) = &r {
                        println!(
                            "case {:<9} seed {:>3}  planned {:>8.4} s  optimum {:>8.4} s  \
                             ratio {:.4}  bound {:.4} s{}  sections {}  scale {:.4}  \
                             stalls {} (gain {:.1e})  solve {:.1} s  {}",
                            m.family.name(),
                            m.seed,
                            m.planned_s,
                            m.optimum_s,
                            m.ratio(),
                            m.bound_s,
                            if m.below_bound() {
                                " (above the optimum)"
                            } else {
                                ""
                            },
                            m.sections,
                            m.worst_scale,
                            m.stalled_sections,
                            m.stalled_gain,
                            m.solve_s,
                            m.description
                        );
                    }
                    results.lock().unwrap().push(r);
                }
            });
        }
    });
    let results = results.into_inner().unwrap();
    let measured: Vec<&Measured> = results.iter().filter_map(|r| r.as_ref().ok()).collect();
    for f in Family::ALL {
        let of: Vec<&Measured> = measured.iter().copied().filter(|m| m.family == f).collect();
        summary(f.name(), &of);
    }
    summary("all", &measured);
    let mut worst = measured.clone();
    worst.sort_by(|a, b| b.ratio().total_cmp(&a.ratio()));
    for m in worst.iter().take(5) {
        println!(
            "worst {:.4}  {} seed {}: {}",
            m.ratio(),
            m.family.name(),
            m.seed,
            m.description
        );
    }
    let mut failures: Vec<String> = results.iter().filter_map(|r| r.clone().err()).collect();
    for m in &measured {
        for v in m.violations() {
            failures.push(format!("{} seed {}: {v}", m.family.name(), m.seed));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Cases per family from `SMOOTH_SEEDS`, if set.
fn seeds() -> Option<u64> {
    std::env::var("SMOOTH_SEEDS")
        .ok()
        .and_then(|v| v.parse().ok())
}

#[test]
fn smooth_paths_lie_between_the_bound_and_the_plan() {
    campaign(seeds().map_or_else(|| DEFAULT_CASES.to_vec(), every_family));
}

#[test]
#[ignore = "slow: 10-100 s per case; prints the distribution of planned/optimum"]
fn smooth_campaign_distribution() {
    campaign(every_family(seeds().unwrap_or(LONG_SEEDS)));
}
