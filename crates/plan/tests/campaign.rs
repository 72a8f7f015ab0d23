//! The limit campaign: seeded random cases of `contour_samples::campaign` (a small program in
//! one of three dialects, a random machine whose jerk spans 100× across seeds, overrides and
//! holds for some), each planned, sampled and verified as `contour simulate --verify` does
//! (see [`run`]): no sample over a limit (v, a within 1 + 1e-6, j within 1.01 under SOFT; the
//! DYN modes' scaled limits too), deviation within the tolerance, end point exact, no refusal,
//! no panic, an end.
//!
//! [`ten_thousand_cases_keep_every_limit`] runs seeds `0..10_000` (about a minute in the dev
//! profile on two cores); [`two_hundred_thousand_cases_keep_every_limit`] (ignored) seeds
//! `0..200_000`, or the range in `CAMPAIGN_SEEDS=START..END`. Both skip exactly the seeds of
//! [`KNOWN_FAILURES`]; [`known_failures_still_fail`] (ignored) runs those and says which pass
//! now. A failure prints the seed, the machine and the program, and how to reproduce it:
//!
//! ```text
//! contour-samples campaign /tmp/c.ngc --seed N      # writes /tmp/c.ngc and /tmp/c.toml
//! contour simulate --verify --machine /tmp/c.toml /tmp/c.ngc
//! ```
//!
//! (`contour simulate` applies no overrides or holds and checks the axis limits only: a case
//! with controls or a DYN-scaled violation says whether the plain plan fails too.)
//!
//! The failures found are kept, shrunk, in `tests/campaign/regressions/` (program and
//! machine), one test each below; a case that still fails is ignored with its reason.

#[path = "campaign/run.rs"]
mod run;
#[path = "campaign/shrink.rs"]
mod shrink;

use contour_machine::Machine;
use contour_samples::campaign::{Case, Feature, case};
use run::{Failure, Passed, Peaks, check_caught};
use std::collections::BTreeMap;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

/// Worker threads (CI has two cores).
const THREADS: usize = 2;

/// Seeds that fail today, with the failure, the planner is being fixed for; skipped by the
/// campaign runs. Remove a seed when [`known_failures_still_fail`] reports it passing.
const KNOWN_FAILURES: &[(u64, &str)] = &[];

/// What became of one seed.
struct Outcome {
    seed: u64,
    result: Result<Passed, Failure>,
    /// For a failure with controls: what the plan without them gives.
    plain: String,
    features: Vec<Feature>,
}

/// For a case with controls that failed: whether the plain plan (no controls, what `contour
/// simulate --verify` checks) fails too. Empty without controls.
fn without_controls(c: &Case) -> String {
    if c.controls.is_empty() {
        return String::new();
    }
    match check_caught(&c.program, &c.machine, &[]) {
        Ok(_) => String::from(" [with controls; without them it passes]"),
        Err(f) => format!(" [with controls; without them: {f}]"),
    }
}

/// The failure of `c` with everything needed to reproduce it.
fn report(c: &Case, failure: &Failure, plain: &str) -> String {
    let ext = c.dialect.extension();
    let controls: Vec<String> = c.controls.iter().map(ToString::to_string).collect();
    format!(
        "seed {seed}: {failure}{plain}\ncontrols: [{}]\n\
         reproduce: contour-samples campaign /tmp/campaign-{seed}.{ext} --seed {seed} && \
         contour simulate --verify --machine /tmp/campaign-{seed}.toml /tmp/campaign-{seed}.{ext}\n\
         --- machine ---\n{}--- program ({}) ---\n{}",
        controls.join(", "),
        c.machine.to_toml_string(),
        c.dialect.name(),
        c.program,
        seed = c.seed,
    )
}

/// Runs the seeds of `seeds` not in [`KNOWN_FAILURES`] on [`THREADS`] threads; returns the
/// outcomes in seed order.
fn run_seeds(seeds: std::ops::Range<u64>) -> Vec<Outcome> {
    let next = AtomicU64::new(seeds.start);
    let out = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..THREADS {
            s.spawn(|| {
                loop {
                    let seed = next.fetch_add(1, Ordering::Relaxed);
                    if seed >= seeds.end {
                        break;
                    }
                    if KNOWN_FAILURES.iter().any(|(k, _)| *k == seed) {
                        continue;
                    }
                    let c = case(seed);
                    let result = check_caught(&c.program, &c.machine, &c.controls);
                    let mut plain = String::new();
                    if let Err(f) = &result {
                        plain = without_controls(&c);
                        eprintln!("FAIL {}", report(&c, f, &plain));
                    }
                    out.lock().unwrap().push(Outcome {
                        seed,
                        result,
                        plain,
                        features: c.features,
                    });
                }
            });
        }
    });
    let mut out = out.into_inner().unwrap();
    out.sort_by_key(|o| o.seed);
    out
}

/// Prints what the run covered and the worst ratios of the cases that passed, and fails with
/// the list of failures.
fn assert_all_pass(seeds: std::ops::Range<u64>) {
    let outcomes = run_seeds(seeds.clone());
    let (mut motion_s, mut samples, mut worst) = (0.0, 0u64, Peaks::default());
    let mut coverage: BTreeMap<Feature, usize> = BTreeMap::new();
    let mut failures = Vec::new();
    for o in &outcomes {
        for f in &o.features {
            *coverage.entry(*f).or_insert(0) += 1;
        }
        match &o.result {
            Ok(p) => {
                motion_s += p.duration_s;
                samples += p.samples;
                worst.velocity = worst.velocity.max(p.peaks.velocity);
                worst.acceleration = worst.acceleration.max(p.peaks.acceleration);
                worst.jerk = worst.jerk.max(p.peaks.jerk);
            }
            Err(f) => failures.push(format!("seed {}: {f}{}", o.seed, o.plain)),
        }
    }
    let cover: Vec<String> = coverage.iter().map(|(f, n)| format!("{f:?} {n}")).collect();
    eprintln!(
        "campaign: seeds {seeds:?}: {} run, {} skipped as known failures, {} failed; \
         {motion_s:.1} s of motion, {samples} samples; worst ratios of the passes: \
         v {:.7}, a {:.7}, j {:.5}\ncases with: {}",
        outcomes.len(),
        seeds.end - seeds.start - outcomes.len() as u64,
        failures.len(),
        worst.velocity,
        worst.acceleration,
        worst.jerk,
        cover.join(", ")
    );
    assert!(
        failures.is_empty(),
        "{} cases failed (details above):\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn ten_thousand_cases_keep_every_limit() {
    assert_all_pass(0..10_000);
}

/// The seed range of `CAMPAIGN_SEEDS=START..END`, else `default`.
fn seeds_from_env(default: std::ops::Range<u64>) -> std::ops::Range<u64> {
    let Ok(spec) = std::env::var("CAMPAIGN_SEEDS") else {
        return default;
    };
    let (a, b) = spec.split_once("..").expect("CAMPAIGN_SEEDS=START..END");
    a.parse().expect("START")..b.parse().expect("END")
}

#[test]
#[ignore = "long: 200 000 cases, about 20 minutes on two cores"]
fn two_hundred_thousand_cases_keep_every_limit() {
    assert_all_pass(seeds_from_env(0..200_000));
}

#[test]
#[ignore = "runs the known failures to see which pass now"]
fn known_failures_still_fail() {
    let mut now_pass = Vec::new();
    for (seed, why) in KNOWN_FAILURES {
        let c = case(*seed);
        match check_caught(&c.program, &c.machine, &c.controls) {
            Ok(_) => now_pass.push(*seed),
            Err(f) => eprintln!("seed {seed}: still fails: {f} (listed: {why})"),
        }
    }
    assert!(
        now_pass.is_empty(),
        "remove from KNOWN_FAILURES, they pass now: {now_pass:?}"
    );
}

/// Shrinks the failing case of `CAMPAIGN_SHRINK=SEED` and prints it (program, controls,
/// machine): the start of a kept regression case.
#[test]
#[ignore = "a tool: CAMPAIGN_SHRINK=SEED shrinks that seed's failing case"]
fn shrink_a_failing_seed() {
    let seed = std::env::var("CAMPAIGN_SHRINK")
        .expect("CAMPAIGN_SHRINK=SEED")
        .parse()
        .expect("a seed");
    let c = case(seed);
    let Some((program, controls, failure)) = shrink::shrink(&c.program, &c.machine, &c.controls)
    else {
        panic!("seed {seed} passes");
    };
    let controls: Vec<String> = controls.iter().map(ToString::to_string).collect();
    println!(
        "seed {seed}: {failure}\ncontrols: [{}]\n--- program ---\n{program}--- machine ---\n{}",
        controls.join(", "),
        c.machine.to_toml_string()
    );
}

/// Without controls the test's planning loop gives the pieces of `plan_all` (what `contour
/// simulate` calls), to the bit.
#[test]
fn the_campaign_plans_as_plan_all_does() {
    let mut compared = 0;
    for seed in 0..200 {
        let c = case(seed);
        if !c.controls.is_empty() {
            continue;
        }
        let Ok((_, inputs)) = run::read(&c.program, &c.machine) else {
            continue;
        };
        let m = run::machine_limits(&c.machine);
        let window = c.machine.interpolator.lookahead_blocks as usize;
        let ours = run::plan(inputs.clone(), m, window, &[]).unwrap();
        let theirs = contour_plan::offline::plan_all(inputs, m, window).unwrap();
        assert_eq!(ours.len(), theirs.pieces.len(), "seed {seed}");
        for (a, b) in ours.iter().zip(&theirs.pieces) {
            assert_eq!(
                (a.t0_s, a.t1_s, a.s0_mm, a.v0_mm_s, a.jerk_mm_s3),
                (b.t0_s, b.t1_s, b.s0_mm, b.v0_mm_s, b.jerk_mm_s3),
                "seed {seed}"
            );
        }
        compared += 1;
    }
    assert!(compared > 100, "{compared} cases compared");
}

/// A kept regression case: `tests/campaign/regressions/NAME.*` (the program) and
/// `NAME.toml` (its machine).
fn regression(name: &str) -> (String, Machine) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/campaign/regressions");
    let program = ["ngc", "nc", "mpf"]
        .iter()
        .find_map(|ext| std::fs::read_to_string(dir.join(format!("{name}.{ext}"))).ok())
        .unwrap_or_else(|| panic!("no program {name}.ngc/.nc/.mpf in {}", dir.display()));
    let machine = Machine::load(dir.join(format!("{name}.toml"))).unwrap();
    (program, machine)
}

/// Asserts that the kept case `name` passes.
#[allow(dead_code)]
fn assert_regression_passes(name: &str) {
    let (program, machine) = regression(name);
    if let Err(f) = check_caught(&program, &machine, &[]) {
        panic!("{name}: {f}\n{program}");
    }
}
