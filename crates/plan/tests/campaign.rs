//! The limit campaign: seeded random cases of `contour_samples::campaign` (a small program in
//! one of three dialects, a random machine whose jerk spans 100× across seeds, overrides and
//! holds for some), each planned, sampled and verified as `contour simulate --verify` does
//! (see [`run`]): no sample over a limit (v, a within 1 + 1e-6, j within 1.01 under SOFT; the
//! DYN modes' scaled limits too), deviation within the tolerance, end point exact, no refusal,
//! no panic, an end.
//!
//! [`ten_thousand_cases_keep_every_limit`] runs seeds `0..10_000` (about 85 s of CPU in the
//! dev profile, 45 s on two idle cores); [`two_hundred_thousand_cases_keep_every_limit`]
//! (ignored) seeds `0..200_000`, or the range in `CAMPAIGN_SEEDS=START..END`. Both skip exactly
//! the seeds of [`KNOWN_FAILURES`] (none today; of seeds `10_000..100_000`, 3 fail, 0.003 %);
//! [`known_failures_still_fail`] (ignored) runs those and says which pass now. A failure
//! prints the seed, the machine and the program, and how to reproduce it:
//!
//! ```text
//! contour-samples campaign /tmp/c.ngc --seed N      # writes /tmp/c.ngc and /tmp/c.toml
//! contour simulate --verify --machine /tmp/c.toml /tmp/c.ngc
//! ```
//!
//! (`contour simulate` applies no overrides or holds and checks the axis limits only: a case
//! with controls or a DYN-scaled violation says whether the plain plan fails too.)
//!
//! The failures found are kept, shrunk ([`shrink_a_failing_seed`]), in
//! `tests/campaign/regressions/` (program and machine), one test each below; a case that still
//! fails is ignored with its reason. The kinds:
//! - a corner passed at speed after an override change
//!   ([`an_override_on_a_rapid_keeps_the_corner_stop`],
//!   [`an_override_on_feed_lines_keeps_the_corner_stop`],
//!   [`an_override_to_zero_the_motion_cannot_brake_for_waits`],
//!   [`an_override_raise_keeps_the_landing_on_a_stop`],
//!   [`a_deferred_override_cut_keeps_the_landing_it_dropped`],
//!   [`override_cuts_in_a_row_keep_no_stale_landing`]), or without controls
//!   ([`a_nurbs_into_a_line_stops_at_the_corner`], [`a_rapid_into_an_arc_stops_at_the_corner`]);
//! - a recovery braking (no safe jerk) that runs past a stop or the end
//!   ([`a_rest_to_rest_arc_stops_at_its_end`],
//!   [`a_rapid_blended_into_a_short_last_line_stops_at_its_end`],
//!   [`brisk_corner_lines_stop_at_their_end`], [`a_hold_on_an_arc_stops_at_its_end`],
//!   [`a_tiny_helix_with_falling_ceilings_stops_at_its_end`],
//!   [`arcs_into_a_tiny_arc_stop_at_the_end`],
//!   [`a_cruise_into_a_short_last_line_stops_at_its_end`]), or a resume during a hold's
//!   braking that gives the braking up where nothing else is safe
//!   ([`a_resume_during_a_holds_braking_keeps_the_corner_stop`],
//!   [`a_resume_during_a_holds_braking_on_rapids_keeps_the_corner_stop`]);
//! - jerk over the limit on NURBS ([`a_degree_2_bspline_keeps_the_jerk_limit`],
//!   [`a_hold_before_falling_ceilings_keeps_the_jerk_limit`],
//!   [`a_degree_4_nurbs_with_a_double_knot_keeps_the_jerk_limit`],
//!   [`a_g5_2_of_degree_2_keeps_the_jerk_limit`],
//!   [`a_bspline_after_an_exact_stop_keeps_the_jerk_limit`]) and on lines
//!   ([`cornered_lines_keep_the_jerk_limit`], [`an_override_on_short_lines_keeps_the_jerk_limit`],
//!   [`an_override_to_zero_then_a_raise_on_inch_lines_keeps_the_limits`]);
//! - acceleration over the limit under BRISK ([`brisk_curves_keep_the_acceleration_limit`]);
//! - a plan that never ends after a resume ([`a_resume_during_a_holds_braking_ends`],
//!   [`a_landing_to_rest_from_creep_ends`]).

#[path = "campaign/known.rs"]
mod known;
#[path = "campaign/reach.rs"]
mod reach;
#[path = "campaign/run.rs"]
mod run;
#[path = "campaign/shrink.rs"]
mod shrink;

use contour_machine::Machine;
use contour_samples::campaign::{Case, Control, Feature, TimedControl, case};
use known::KNOWN_FAILURES;
use run::{Failure, Passed, Peaks, check_caught};
use std::collections::BTreeMap;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

/// Worker threads (CI has two cores).
const THREADS: usize = 2;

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
        let m = c.machine.planner_limits();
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

/// Asserts that the kept case `name` passes with `controls`.
fn assert_regression_passes(name: &str, controls: &[TimedControl]) {
    let (program, machine) = regression(name);
    if let Err(f) = check_caught(&program, &machine, controls) {
        panic!("{name}: {f}\n{program}");
    }
}

/// An override of `factor` at `at_s`.
fn overridden(at_s: f64, factor: f64) -> TimedControl {
    TimedControl {
        at_s,
        control: Control::Override(factor),
    }
}

/// A hold at `at_s`.
fn hold_at(at_s: f64) -> TimedControl {
    TimedControl {
        at_s,
        control: Control::Hold,
    }
}

/// A hold at `hold_s` and a resume at `resume_s`.
fn held(hold_s: f64, resume_s: f64) -> [TimedControl; 2] {
    [
        hold_at(hold_s),
        TimedControl {
            at_s: resume_s,
            control: Control::Resume,
        },
    ]
}

/// Seed 4231: override 0 then 5.6 % while braking on a G0 for the corner at its end (the
/// next G1 turns by 90°); the braking is given up and the corner passed at 2.5 mm/s, -680
/// mm/s²: jerk Y 382 x the limit at t = 0.0318 s.
#[test]
fn an_override_on_a_rapid_keeps_the_corner_stop() {
    assert_regression_passes(
        "override_on_a_rapid_misses_the_corner",
        &[
            overridden(0.013652067798195054, 0.0),
            overridden(0.027034129728643146, 0.056212399035560426),
        ],
    );
}

/// Seed 3626 (jerk 5000 mm/s³): override 8 % then 131 % while braking for the 142° corner
/// between two G1 lines; the corner is passed at 0.16 mm/s: jerk Y 3257 x at t = 0.1956 s.
#[test]
fn an_override_on_feed_lines_keeps_the_corner_stop() {
    assert_regression_passes(
        "override_on_feed_lines_misses_the_corner",
        &[
            overridden(0.13545113610028214, 0.08123978919433168),
            overridden(0.14567677791640668, 1.3071048097280162),
        ],
    );
}

/// Seed 13287: an override to 0 (then 199 %) while a G0 accelerates towards a G2 arc of
/// radius 0.05 mm that it joins at speed; the arc's ceiling 0 made the junction a stop the
/// motion could no longer brake for, and the recovery braking passed it at 19.7 mm/s: jerk Y
/// 3159 x at t = 0.030 s. The cut now waits until the motion can follow it.
#[test]
fn an_override_to_zero_the_motion_cannot_brake_for_waits() {
    assert_regression_passes(
        "override_to_zero_before_an_arc",
        &[
            overridden(0.013520736152130085, 0.0),
            overridden(0.03749225369472941, 1.9939745762504455),
        ],
    );
}

/// Seed 12737 (inch, jerk 8880 mm/s³): an override cut to 36 % while a G0 accelerates on a
/// landing, 0.39 mm before a 76° corner into a G1; no step was safe from there, the cut was
/// deferred but the landing it had dropped was not taken up again, and the recovery braked
/// for a stop past the corner, which it passed at 7.8 mm/s: jerk X 36 269 x at t = 0.068 s.
/// A deferred cut now goes on with the braking it dropped.
#[test]
fn a_deferred_override_cut_keeps_the_landing_it_dropped() {
    assert_regression_passes(
        "override_cut_while_accelerating_into_a_corner",
        &[overridden(0.0205, 0.363)],
    );
}

/// Seed 1134: two override cuts 20 ms apart on a G0 that brakes to its end. A cut counts as
/// followed after the first step (here a landing on the stop): kept as fresh, the second
/// cut took up the first one's stale landing, and the motion reversed: jerk X 1631 x at
/// t = 0.086 s.
#[test]
fn override_cuts_in_a_row_keep_no_stale_landing() {
    assert_regression_passes(
        "override_cuts_in_a_row_on_a_rapid",
        &[overridden(0.0395, 0.841), overridden(0.0595, 0.584)],
    );
}

/// Seed 5250: an override raise to 104 % while a G0 accelerates along a landing on the exact
/// stop after the first G61 line; the raise dropped the landing, which the budgets at the
/// stop could not rebuild, and the recovery braking passed the stops of four lines at
/// 11 mm/s: jerk Y 4927 x at t = 0.040 s. A raise now keeps the braking being followed.
#[test]
fn an_override_raise_keeps_the_landing_on_a_stop() {
    assert_regression_passes(
        "override_raise_while_landing_on_a_stop",
        &[overridden(0.012_1, 1.039)],
    );
}

/// Seed 6939: a G3 arc of radius 0.215 mm from rest to rest (after a G0); three recovery
/// steps (no safe jerk) at 0.088 and 0.136 s, then a braking at constant deceleration that
/// runs 1.4 µm past the end at 0.9 mm/s, where the samples stop: jerk Y 902 x at t = 0.2085 s.
#[test]
fn a_rest_to_rest_arc_stops_at_its_end() {
    assert_regression_passes("rest_to_rest_arc_overruns_its_end", &[]);
}

/// Seed 3017: a G0 blended into a 0.06 mm G1 that ends the program; two recovery steps at
/// 0.045 s, then a braking at -168 mm/s² and zero jerk runs 1.5 µm past the end: jerk Z 276 x
/// at t = 0.0724 s.
#[test]
fn a_rapid_blended_into_a_short_last_line_stops_at_its_end() {
    assert_regression_passes("rapid_blend_into_a_short_line_overruns_the_end", &[]);
}

/// Seed 84884: a G18 helix of radius 0.104 mm whose ceilings fall towards its end faster than
/// a braking from zero acceleration follows them. Having missed one by a hair, the search for
/// a speed to brake to found none that arrives safe (the bisection's low speeds end past the
/// end of the program), and the braking to rest at the budgets of the interval it was in
/// passed the end: jerk X 470 x, acceleration 8.5 x.
#[test]
fn a_tiny_helix_with_falling_ceilings_stops_at_its_end() {
    assert_regression_passes("tiny_helix_falling_ceilings_overrun_the_end", &[]);
}

/// Seed 70409: a G18 arc into a G19 arc of radius 0.05 mm, the end of the program. The
/// ceilings fall towards the junction faster than a braking at the arc's tangential budget
/// (127 mm/s²) follows them; no speed arrives safe, and the braking to rest at that budget
/// passed the end by 0.026 mm: jerk Y 262 x, acceleration 16 x. A braking to rest that would
/// pass a stop or the end now brakes as hard as each interval allows, under SOFT as under
/// BRISK.
#[test]
fn arcs_into_a_tiny_arc_stop_at_the_end() {
    assert_regression_passes("arcs_into_a_tiny_arc_overrun_the_end", &[]);
}

/// Seed 91758 (jerk 220 000 mm/s³, 125 µs): ten G1 lines, the last one 0.015 mm, every
/// interval's ceiling the feed (3.93 mm/s). A cruise ended one step before the last line,
/// whose braking from the feed to the end fits with 0.2 µm to spare when it starts exactly
/// where the line does; the steps reach that point only on their grid, braking could not
/// start in time, and the motion passed the end and reversed: jerk X 47 x at t = 0.131 s.
/// The last member of the chain now dominates the end only when its braking fits started a
/// period late.
#[test]
fn a_cruise_into_a_short_last_line_stops_at_its_end() {
    assert_regression_passes("cruise_into_a_short_last_line_overruns_the_end", &[]);
}

/// Seed 59496: a hold on a G06.2 P4 NURBS whose ceilings fall towards a knot faster than a
/// braking from zero acceleration follows them (1.207 mm/s, then 1.188 mm/s 0.14 µm later).
/// The hold's braking landed on the first at zero acceleration, where no braking met the
/// second, and the braking to rest from there crossed the knot too fast: jerk Z 97 x at
/// t = 0.7045 s. Where the hold's braking would do that, the hold now takes the plan's
/// lowest safe jerk for a period and tries again.
#[test]
fn a_hold_before_falling_ceilings_keeps_the_jerk_limit() {
    assert_regression_passes(
        "hold_before_falling_ceilings_on_a_nurbs",
        &[hold_at(0.6721)],
    );
}

/// Seed 5615: four G1 lines under BRISK and G641 ADIS=0.4157. The motion falls off the
/// braking for the end inside a blend whose budgets are a quarter of the line's after it; the
/// shortest braking at the blend's budgets passed the end (acceleration Y 1.70 x at the end);
/// braking as hard as each interval allows stops in time.
#[test]
fn brisk_corner_lines_stop_at_their_end() {
    assert_regression_passes("brisk_corner_lines_overrun_the_end", &[]);
}

/// Seed 7324 (Y jerk 5480 mm/s³): a hold at 0.228 s and a resume at 0.272 s on a G2 arc; the
/// end is overrun by 1.7 µm at 1.2 mm/s: jerk Y 13 366 x at t = 0.3929 s.
#[test]
fn a_hold_on_an_arc_stops_at_its_end() {
    assert_regression_passes(
        "hold_on_an_arc_overruns_the_end",
        &held(0.22793448384187376, 0.27175529094641865),
    );
}

/// Seed 10387 (250 µs): a hold at 14 ms while a G1 accelerates towards a sharp corner 0.17 mm
/// on, a resume at 25 ms during the hold's braking. Given up there, the braking left a state
/// from which no step was safe, and the recovery, at the jerk of the corner's intervals
/// (4045 mm/s³, a fifth of the line's), passed the corner at 3.8 mm/s: jerk Y 1381 x at
/// t = 0.061 s. Where no step is safe after a resume, the hold's braking now goes on.
#[test]
fn a_resume_during_a_holds_braking_keeps_the_corner_stop() {
    assert_regression_passes(
        "resume_during_a_holds_braking_before_a_stop",
        &held(0.0142, 0.0247),
    );
}

/// Seed 29623: the same on three G0 lines with corners between them: jerk X 8416 x at
/// t = 0.102 s.
#[test]
fn a_resume_during_a_holds_braking_on_rapids_keeps_the_corner_stop() {
    assert_regression_passes(
        "resume_during_a_holds_braking_on_rapids",
        &held(0.0258, 0.0452),
    );
}

/// Seed 6983: a rational BSPLINE SD=2 of four blocks at F145 (a curvature step at each knot):
/// jerk Y 1.0226 x at t = 0.1384 s.
#[test]
fn a_degree_2_bspline_keeps_the_jerk_limit() {
    assert_regression_passes("degree_2_bspline_jerk", &[]);
}

/// Seed 1484: a rational Fanuc G06.2 P5 (degree 4) with a double interior knot: jerk Y
/// 1.0202 x at t = 0.1013 s (two recovery steps at 0.070 s).
#[test]
fn a_degree_4_nurbs_with_a_double_knot_keeps_the_jerk_limit() {
    assert_regression_passes("fanuc_degree_4_repeated_knot_jerk", &[]);
}

/// Seed 9309: override 0 at 0.039 s, then 116 % at 0.070 s, on four short G1 lines (one
/// recovery step): jerk Y 1.17 x at t = 0.0505 s, before the blends' budgets kept a share of
/// the jerk free.
#[test]
fn an_override_on_short_lines_keeps_the_jerk_limit() {
    assert_regression_passes(
        "override_on_short_lines_jerk",
        &[
            overridden(0.038833430403367473, 0.0),
            overridden(0.07020243722373266, 1.1566481199236875),
        ],
    );
}

/// Seed 3735 (DYNPOS): a hold at 0.168 s and a resume at 0.191 s during the hold's braking
/// before a corner; the motion settles 0.06 µm before the corner at v = 5e-16 mm/s with
/// a = 2.2e-13 mm/s² and crawls there piece after piece: still not done after 60 s.
#[test]
fn a_resume_during_a_holds_braking_ends() {
    assert_regression_passes(
        "hold_on_lines_never_ends",
        &held(0.16766059668900457, 0.19129838932599696),
    );
}

/// Seed 82587: an override cut, then a hold and a resume during its braking near the end of
/// a BSPLINE; the motion crept up to the end, and the landing on it from 0.2 µm/s cruised at
/// 1e-13 mm/s for 775 000 s: still not done after 60 s. A landing to rest from creep ends at
/// rest, and a move from rest reaches the stop.
#[test]
fn a_landing_to_rest_from_creep_ends() {
    let mut controls = vec![overridden(0.2231, 0.774)];
    controls.extend(held(0.3019, 0.3310));
    assert_regression_passes("resume_near_the_end_creeps_onto_it", &controls);
}

/// Seed 18950: a G06.2 P4 into a G1 that turns by 110°; one recovery step at 0.147 s, whose
/// braking landed beyond the corner, passing it at 11.8 mm/s: jerk X 5320 x at t = 0.166 s.
#[test]
fn a_nurbs_into_a_line_stops_at_the_corner() {
    assert_regression_passes("nurbs_into_a_line_misses_the_corner", &[]);
}

/// Seed 16851: G0 moves under CYCLE832 into a G2 arc (a 55° corner); a recovery at 0.104 s,
/// then a braking at -94 mm/s² and zero jerk passes the corner at 0.15 mm/s: jerk X 11.5 x at
/// t = 0.1389 s.
#[test]
fn a_rapid_into_an_arc_stops_at_the_corner() {
    assert_regression_passes("rapid_into_an_arc_misses_the_corner", &[]);
}

/// Seed 15615: a LinuxCNC G5.2 L3 (degree 2, weights 1) after a G1: jerk X 1.077 x at
/// t = 0.2323 s.
#[test]
fn a_g5_2_of_degree_2_keeps_the_jerk_limit() {
    assert_regression_passes("linuxcnc_g5_2_jerk", &[]);
}

/// Seed 13508: a rational BSPLINE SD=2 under DYNSEMIFIN after a G9 stop; two recovery steps
/// at 0.114 s: jerk X 2.67 x at t = 0.123 s.
#[test]
fn a_bspline_after_an_exact_stop_keeps_the_jerk_limit() {
    assert_regression_passes("bspline_after_exact_stop_jerk", &[]);
}

/// Seed 24067: four G1 lines at F21364 with corners; 35 recovery steps from 0.0825 s: jerk Y
/// 1.036 x at t = 0.0826 s.
#[test]
fn cornered_lines_keep_the_jerk_limit() {
    assert_regression_passes("corner_lines_jerk", &[]);
}

/// Seed 25668: under BRISK, a G19 G3 arc, a BSPLINE SD=2 and three G1 lines; 67 recovery steps
/// from 0.094 s: acceleration X 1.037 x at t = 0.096 s. It passes since the axis speed limits
/// bound the tangent between samples.
#[test]
fn brisk_curves_keep_the_acceleration_limit() {
    assert_regression_passes("brisk_arc_and_bspline_acceleration", &[]);
}

/// Seed 25668 whole, with the campaign's hold, resume and raise to 136.8 %: acceleration X
/// 1.026 x at t = 0.108 s, where a recovery came to rest at the acceleration budget of the
/// constraint ahead, above those of the blends it crossed.
#[test]
fn brisk_curves_with_a_hold_and_a_raise_keep_the_acceleration_limit() {
    let [hold, resume] = held(0.0277, 0.0369);
    assert_regression_passes(
        "brisk_curves_with_a_hold_and_a_raise",
        &[hold, resume, overridden(0.0479, 1.368)],
    );
}

/// Seed 49899: Siemens G1 lines blended at G641 after a rapid from rest; a recovery at
/// 0.076 s came to rest at -583 mm/s² through blends whose budget is 206 mm/s²:
/// acceleration X 1.027 x at t = 0.0925 s. A recovery's braking to rest now keeps the
/// acceleration budgets of every interval it crosses.
#[test]
fn a_recovery_to_rest_keeps_the_acceleration_budgets_it_crosses() {
    assert_regression_passes("blended_lines_after_a_rapid_from_rest", &[]);
}

/// Seed 76181: G1 lines blended at G64 after a G19 arc; a recovery at 0.2135 s decelerating
/// at -532 mm/s², the budget of its line, followed the shortest braking to a ceiling beyond
/// a blend whose budget is 498 mm/s²: the shortest braking held the deceleration it had
/// into the blend, acceleration Y 1.032 x at t = 0.2185 s. A braking within the budgets it
/// crosses now brings a deceleration beyond them back first.
#[test]
fn a_braking_into_a_blend_comes_within_its_budget_first() {
    assert_regression_passes("braking_into_a_blend_beyond_its_budget", &[]);
}

/// Seed 24302: a rational degree-2 G06.2 whose parametric speed vanishes at its end, where
/// the ceilings fall to 0.6 mm/s over the last 5 µm before a stop. A recovery landed on
/// 0.284 mm/s 0.37 µm before the stop, a speed it can brake from only within 0.38 µm: the
/// arrival was checked with the jerk of the interval it lands in, where the step after it
/// reaches the next, lower one. The motion came to rest 20 nm short at -187 mm/s² and
/// crept on: jerk X 2.04 x at t = 0.0855 s.
#[test]
fn a_landing_before_a_vanishing_curve_end_stops_on_it() {
    assert_regression_passes("rational_g06_2_with_a_vanishing_end_speed", &[]);
}

/// Seed 14324 (shrunk to lines alone: in mm, then in inch): an override to 0 and, 20 ms
/// later, to 129.5 % while the motion brakes on the first inch line: jerk X 488 x at
/// t = 0.1235 s. The full seed passed while its arcs kept shares of the floors; the shrunk
/// case has no arc and fails either way.
#[test]
#[ignore = "fails: jerk X 488 x the limit after an override to 0 and a raise on inch lines"]
fn an_override_to_zero_then_a_raise_on_inch_lines_keeps_the_limits() {
    assert_regression_passes(
        "override_zero_then_raise_on_inch_lines",
        &[overridden(0.1018, 0.0), overridden(0.1219, 1.295)],
    );
}

/// Seeds 67524 and 82718: a BRISK G18 arc at F50643 (velocity Z 1.0000034 x at t = 0.0968 s)
/// and a BRISK BSPLINE SD=3 (velocity X 1.000003 x at t = 0.1353 s): the axis speed limits
/// took `|T_i|` from five samples an interval, and the tangent peaked between two of them.
#[test]
fn curves_keep_the_axis_speed_limits_between_samples() {
    assert_regression_passes("brisk_xz_arc_axis_speed", &[]);
    assert_regression_passes("brisk_bspline_axis_speed", &[]);
}

/// Seed 56017 (inch lines blended at G64): an override to 0 while braking at -125 mm/s² for
/// a 2.70 mm/s blend ceiling 0.2 mm ahead, which the plan meets only at the next line's
/// larger budget. Under the cut every ceiling is 0, so the braking to rest at the budget it
/// was in looked clear, and it entered the blend at 3.54 mm/s: jerk X 1.34 x at t = 0.172 s.
/// A braking after a cut now keeps every geometric ceiling it crosses (else the cut waits).
#[test]
fn an_override_to_zero_keeps_the_blend_ceilings_ahead() {
    assert_regression_passes(
        "override_to_zero_braking_into_a_blend",
        &[overridden(0.1461, 0.0), overridden(0.1636, 0.433)],
    );
}

/// Seed 57152 (inch lines, G64, no controls): a recovery committed to the braking to the
/// binding constraint's speed, which entered a blend between it and the constraint above
/// the blend's ceiling: jerk Y 1.019 x at t = 0.114 s.
#[test]
fn a_recovery_braking_keeps_the_blend_ceilings_on_its_way() {
    assert_regression_passes("recovery_braking_into_a_blend_on_inch_lines", &[]);
}

/// Seed 75885 (Siemens lines blended at G64, DYNNORM): accelerating at 95 mm/s² in a blend
/// of ceiling 2.17 mm/s whose next lower ceiling lay beyond the longest braking, the check
/// pruned the walk before testing the ramp-out, which at the next blends' 4 000 mm/s³ tops
/// out at 2.7 mm/s, above a 2.38 mm/s blend between: the motion entered it at 2.77 mm/s,
/// jerk X 1.05 x at t = 0.195 s. The ramp-out is now checked before the walk is pruned.
#[test]
fn a_ramp_out_keeps_the_blend_ceilings_before_the_pruned_chain() {
    assert_regression_passes("ramp_out_past_the_pruned_chain_into_blends", &[]);
}

/// Seed 51149 (Fanuc lines blended at G64): a hold while accelerating at 52 mm/s² at
/// 1.83 mm/s, 0.12 mm before a blend of ceiling 2.04 mm/s. The hold's braking looked only
/// at ceilings below the speed it started at, but ramping the acceleration out first took
/// the speed to 2.40 mm/s, and the braking (taken up again after the resume) entered the
/// blend at 2.38 mm/s: jerk Y 1.02 x at t = 0.167 s. It now looks at ceilings below the
/// braking's peak speed.
#[test]
fn a_hold_while_accelerating_keeps_the_blend_ceilings_ahead() {
    assert_regression_passes(
        "hold_while_accelerating_into_a_lower_blend",
        &[
            held(0.06874737299898923, 0.1082762364024431),
            held(0.127158767308434, 0.150158275582178),
        ]
        .concat(),
    );
}
