//! Every parsable program of the shared corpus (`../shared/gcode-corpus`: LinuxCNC's test and
//! example programs, CAMotics' examples) planned (built for the machine, and with every corner
//! blended), sampled at the machine period and verified
//! against the programmed path and the machine's limits: v and a at most 1 + 1e-6 of
//! their limits, j at most 1.01 of its limit under SOFT, deviation at most the tolerance
//! plus 1e-6 mm, end point exact to 1e-9 mm. Twice: on the built-in machine and on a
//! low-jerk one (X, Y 250 mm/s, 2000 mm/s², 50 000 mm/s³; Z 150, 1500, 30 000; 125 µs), each
//! with its list of known failures.
//!
//! Jerk is checked where the samples ran under SOFT, as the plan's pieces say
//! ([`verify::verify_executed`], as `contour simulate --verify` does).
//!
//! `CONTOUR_CORPUS` overrides the corpus location; without the corpus the corpus tests are
//! skipped (with a message), so that a fresh clone passes; `.ci/run` requires it.
//!
//! `CORPUS_ONLY=substring` restricts the run to the programs whose path (relative to the
//! corpus root) contains the substring, for working on one program.
//!
//! Programs the front end rejects are counted and listed; programs longer than
//! [`MAX_MOTION_S`] of motion are planned, sampled and verified only that far (listed as
//! long; the end point is not checked), so what is verified never depends on timing. A plan
//! cut while standing still piece after piece (not a dwell, which is one piece) fails: it
//! would never end. A failure of a program not in the machine's list ([`KNOWN_FAILURES`],
//! [`KNOWN_LOW_JERK_FAILURES`]) fails the test; a listed program that passes is printed so
//! that the list gets pruned.

mod common;

use common::machine;
use contour_gcode::config::InterpConfig;
use contour_gcode::{Output, Program};
use contour_plan::ceiling::MachineLimits;
use contour_plan::lookahead::Planner;
use contour_plan::offline::{Builder, Input, plan_all, sample, sample_count};
use contour_plan::{Piece, blend, verify};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Programs are verified on at most this much motion, s (CI time: planning and sampling cost
/// about in proportion to the motion; the trace holds 8000 samples a second).
const MAX_MOTION_S: f64 = 20.0;

/// Worker threads (CI has two cores).
const THREADS: usize = 2;

/// Corpus programs (relative to the corpus root) that fail today on the built-in machine, with
/// the violation. The planner is being fixed; remove an entry when its program passes.
const KNOWN_FAILURES: &[(&str, &str)] = &[];

/// Corpus programs that fail today on the low-jerk machine ([`low_jerk`]), with the violation
/// (built for the machine).
const KNOWN_LOW_JERK_FAILURES: &[(&str, &str)] = &[];

/// A machine the corpus runs on, with the programs known to fail on it.
struct CorpusMachine {
    name: &'static str,
    limits: MachineLimits,
    known_failures: &'static [(&'static str, &'static str)],
}

/// The built-in machine ([`common::machine`]).
fn builtin() -> CorpusMachine {
    CorpusMachine {
        name: "built-in",
        limits: machine(),
        known_failures: KNOWN_FAILURES,
    }
}

/// A gentle machine ([`common::low_jerk_machine`]): X, Y 250 mm/s, 2000 mm/s², 50 000 mm/s³;
/// Z 150, 1500, 30 000; 125 µs, no DYN factors, a 1 µm chord error.
fn low_jerk() -> CorpusMachine {
    CorpusMachine {
        name: "low-jerk",
        limits: common::low_jerk_machine(),
        known_failures: KNOWN_LOW_JERK_FAILURES,
    }
}

/// The corpus directory, `None` (with a message) when it is missing.
fn corpus() -> Option<PathBuf> {
    contour_samples::corpus::shared_corpus()
}

/// G-code files under `dir`, sorted (`auto-test` holds links to the other folders).
fn programs(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            if !p.ends_with("auto-test") {
                programs(&p, out);
            }
        } else if matches!(
            p.extension().and_then(|e| e.to_str()),
            Some("ngc" | "nc" | "gcode" | "gc")
        ) {
            out.push(p);
        }
    }
}

/// What became of one program.
enum Outcome {
    /// Within every bound: motion duration (verified), samples, whether that was all of it.
    Passed(f64, u64, bool),
    /// A bound broken or the plan refused.
    Failed(String),
    /// The front end (or the path builder) rejected the program.
    Rejected(String),
}

/// Reads, plans, samples and verifies one program on `m`, or, when it turns a rotary axis `m`
/// lacks, on `m` with rotary axes ([`with_rotary`]).
fn run(file: &Path, m: &MachineLimits) -> Outcome {
    let text = std::fs::read(file).unwrap();
    match check_on(&text, m) {
        Outcome::Rejected(why) if why.starts_with(LACKS_AN_AXIS) => {
            check_on(&text, &with_rotary(m))
        }
        other => other,
    }
}

/// The start of the rejection of a program that moves an axis the machine lacks.
const LACKS_AN_AXIS: &str = "the machine lacks an axis";

/// Limits of the rotary axes [`with_rotary`] adds: velocity deg/s, acceleration deg/s², jerk
/// deg/s³ (a small rotary table's).
const ROTARY: [f64; 3] = [180.0, 1800.0, 36_000.0];

/// `m` with rotary axes A, B and C of [`ROTARY`]'s limits.
fn with_rotary(m: &MachineLimits) -> MachineLimits {
    let mut r = *m;
    for k in 3..6 {
        r.limits.velocity[k] = ROTARY[0];
        r.limits.rapid[k] = ROTARY[0];
        r.limits.acceleration[k] = ROTARY[1];
        r.limits.jerk[k] = ROTARY[2];
    }
    r
}

/// Plans, samples and verifies the program `text` twice: built for the machine (corners
/// blended only where that is faster than stopping, as `contour plan` and the daemon build
/// it) and with every corner the tolerance allows blended (more tight blends to follow).
fn check(text: &[u8]) -> Outcome {
    check_on(text, &machine())
}

/// [`check`] on the machine `m`.
fn check_on(text: &[u8], m: &MachineLimits) -> Outcome {
    match check_built(text, Builder::for_machine(*m), m) {
        Outcome::Passed(..) => match check_built(text, Builder::default(), m) {
            Outcome::Failed(why) => Outcome::Failed(format!("every corner blended: {why}")),
            other => other,
        },
        Outcome::Failed(why) => Outcome::Failed(format!("built for the machine: {why}")),
        rejected => rejected,
    }
}

/// Plans, samples and verifies the program `text` as `b` builds it, on `m`.
fn check_built(text: &[u8], mut b: Builder, m: &MachineLimits) -> Outcome {
    let dialect = contour_gcode::dialect::detect(&text[..text.len().min(64 * 1024)]);
    for o in Program::new(text, dialect, InterpConfig::default()) {
        match o {
            Output::Command(c) => {
                if let Err(e) = b.command(&c, 0.028) {
                    return Outcome::Rejected(format!("line {}: path: {:?}", e.line, e.error));
                }
            }
            Output::Diagnostic(d) if d.is_error() => return Outcome::Rejected(d.to_string()),
            Output::Diagnostic(_) => {}
        }
    }
    let (programmed, inputs) = b.finish();
    // Planned as `offline::plan_all` does, stopping once the motion is too long.
    let mut planner = Planner::new(*m, 1000);
    let period_s = m.period_s;
    let mut pieces = Vec::new();
    let mut inputs = inputs.into_iter();
    let mut whole = true;
    while whole {
        while planner.wants_input() {
            match inputs.next() {
                Some(Input::Segment(s)) => {
                    if let Err(e) = planner.push_segment(s) {
                        // Rotary moves on an XYZ machine: [`run`] plans them again with rotary axes.
                        if matches!(e.error, contour_plan::ceiling::LimitError::MissingAxis) {
                            return Outcome::Rejected(format!("{LACKS_AN_AXIS}: {e:?}"));
                        }
                        return Outcome::Failed(format!("cannot plan: {e:?}"));
                    }
                }
                Some(other) => planner.push_input(other).unwrap(),
                None => planner.finish(),
            }
        }
        match planner.next_piece() {
            Some(p) => {
                whole = p.t1_s <= MAX_MOTION_S;
                pieces.push(p);
            }
            None => break,
        }
    }
    if pieces.is_empty() {
        // Nothing moves (every move has zero length): nothing to verify.
        return Outcome::Passed(0.0, 0, true);
    }
    let last = &pieces[pieces.len() - 1];
    let at_rest = |p: &Piece| p.v0_mm_s == 0.0 && p.a0_mm_s2 == 0.0 && p.jerk_mm_s3 == 0.0;
    if let [.., before, _] = &pieces[..]
        && !whole
        && at_rest(before)
        && at_rest(last)
        && before.s0_mm == last.s0_mm
        && Arc::ptr_eq(&before.segment, &last.segment)
    {
        // A dwell is one piece: standing still piece after piece, the planner is stuck.
        let left_mm = last.segment.curve.length() - last.s0_mm;
        return Outcome::Failed(format!(
            "standing {left_mm:.2e} mm before the end of line {} piece after piece at t = {:.4} s, \
             never done",
            last.segment.line, last.t0_s
        ));
    }
    let duration_s = last.t1_s;
    // A cut plan is sampled before the end of its last piece (which need not stop).
    let n = if whole {
        sample_count(duration_s, period_s)
    } else {
        (duration_s / period_s).ceil() as u64
    };
    let mut cursor = 0;
    // Whether each sample's piece ran under SOFT (jerk is checked only there).
    let mut soft = Vec::with_capacity(n as usize);
    let samples: Vec<[f64; 6]> = (0..n)
        .map(|k| {
            let position = sample(&pieces, k, period_s, &mut cursor).unwrap().position;
            let piece = pieces.get(cursor).or(pieces.last()).unwrap();
            soft.push(piece.segment.modes.soft);
            position
        })
        .collect();
    let report = verify::verify_executed(&samples, &soft, period_s, &programmed, &m.limits);
    let tolerance = blend::max_tolerance(&programmed) + 1e-6;
    // A program without motion has no end point to reach, a cut one has not reached it.
    let end = if programmed.segments.is_empty() || !whole {
        f64::INFINITY
    } else {
        1e-9
    };
    match report.within(1e-6, 1e-6, 0.01, tolerance, end) {
        Ok(()) => Outcome::Passed(duration_s, n, whole),
        Err(v) => Outcome::Failed(format!(
            "{:?} axis {:?}: {:.6} > {:.6} at t = {:.4} s",
            v.check,
            v.axis,
            v.value,
            v.allowed,
            v.sample as f64 * period_s
        )),
    }
}

#[test]
fn every_corpus_program_is_within_limits_and_tolerance() {
    corpus_within_limits(&builtin());
}

#[test]
fn every_corpus_program_is_within_the_low_jerk_machines_limits() {
    corpus_within_limits(&low_jerk());
}

/// Every corpus program within `m`'s limits and the tolerance, but for `m`'s known failures.
fn corpus_within_limits(m: &CorpusMachine) {
    let Some(root) = corpus() else { return };
    let mut files = Vec::new();
    for tree in ["linuxcnc", "camotics"] {
        programs(&root.join(tree), &mut files);
    }
    files.sort();
    assert!(files.len() >= 200, "only {} corpus programs", files.len());
    let only = std::env::var("CORPUS_ONLY").ok();
    if let Some(part) = &only {
        files.retain(|f| {
            f.strip_prefix(&root)
                .unwrap()
                .to_string_lossy()
                .contains(part)
        });
        eprintln!("corpus: CORPUS_ONLY={part}: {} programs", files.len());
    }

    // Largest files first, so that the two threads finish together.
    let mut order: Vec<(u64, usize)> = files
        .iter()
        .enumerate()
        .map(|(i, f)| (std::fs::metadata(f).unwrap().len(), i))
        .collect();
    order.sort_by(|a, b| b.cmp(a));
    let rel = |i: usize| {
        files[i]
            .strip_prefix(&root)
            .unwrap()
            .to_string_lossy()
            .into_owned()
    };
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, Outcome)>> = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..THREADS {
            s.spawn(|| {
                while let Some(&(_, i)) = order.get(next.fetch_add(1, Ordering::Relaxed)) {
                    let started = Instant::now();
                    let outcome = run(&files[i], &m.limits);
                    let secs = started.elapsed().as_secs_f64();
                    let what = match &outcome {
                        Outcome::Passed(d, n, true) => {
                            format!("pass: {d:.2} s of motion, {n} samples")
                        }
                        Outcome::Passed(d, n, false) => {
                            format!("pass (long): first {d:.2} s of motion, {n} samples")
                        }
                        Outcome::Failed(why) => format!("FAIL: {why}"),
                        Outcome::Rejected(why) => format!("rejected: {why}"),
                    };
                    eprintln!("{}: {}: {what} ({secs:.2} s)", m.name, rel(i));
                    results.lock().unwrap().push((i, outcome));
                }
            });
        }
    });
    let mut results = results.into_inner().unwrap();
    results.sort_by_key(|r| r.0);

    let known = |name: &str| m.known_failures.iter().any(|(f, _)| *f == name);
    let (mut passed, mut known_failed) = (0, 0);
    let (mut rejected, mut long, mut unexpected) = (Vec::new(), Vec::new(), Vec::new());
    let (mut motion_s, mut samples) = (0.0, 0u64);
    for (i, outcome) in &results {
        let name = rel(*i);
        match outcome {
            Outcome::Passed(d, n, whole) => {
                passed += 1;
                if !whole {
                    long.push(name.clone());
                }
                motion_s += d;
                samples += n;
                if known(&name) {
                    eprintln!(
                        "NOW PASSES on the {} machine: {name}: remove it from its list",
                        m.name
                    );
                }
            }
            Outcome::Failed(why) if known(&name) => {
                known_failed += 1;
                eprintln!("known failure: {name}: {why}");
            }
            Outcome::Failed(why) => unexpected.push(format!("{name}: {why}")),
            Outcome::Rejected(why) => rejected.push(format!("{name}: {why}")),
        }
    }
    eprintln!("rejected by the front end:\n  {}", rejected.join("\n  "));
    eprintln!(
        "long (verified on their first {MAX_MOTION_S} s):\n  {}",
        long.join("\n  ")
    );
    // (A filtered run holds only some of the listed programs.)
    for (f, _) in m.known_failures.iter().filter(|_| only.is_none()) {
        assert!(
            files.iter().any(|p| p.ends_with(f)),
            "the {} machine's known failures list {f}, not in the corpus",
            m.name
        );
    }
    eprintln!(
        "corpus on the {} machine: {passed} passed ({} of them long: on their first {MAX_MOTION_S} s; {motion_s:.1} s of motion, {samples} samples), {} failed ({known_failed} known), {} rejected, of {} programs",
        m.name,
        long.len(),
        known_failed + unexpected.len(),
        rejected.len(),
        files.len()
    );
    assert!(
        unexpected.is_empty(),
        "{} corpus programs fail on the {} machine that are not in its known failures:\n{}",
        unexpected.len(),
        m.name,
        unexpected.join("\n")
    );
}

/// Asserts that the corpus program `name` (relative to the corpus root) passes as in the
/// corpus test; skipped (by [`corpus`]) when the corpus is missing.
fn assert_corpus_program_passes(name: &str) {
    let Some(root) = corpus() else { return };
    match run(&root.join(name), &machine()) {
        Outcome::Passed(..) => {}
        Outcome::Failed(why) | Outcome::Rejected(why) => panic!("{name}: {why}"),
    }
}

/// Curva_Chitarra_m3_G5.ngc: a G5.2 curve opened at its zero-speed start has a knot where
/// the curvature jumps, capped at 0.37 mm/s. The landing on that cap rode the jerk limit of
/// the straight stretch before the knot up to it, and the acceleration step at the knot
/// added its share of the sampled jerk on top: jerk Y 1.0105 of the limit at t = 2.0954 s.
#[test]
fn the_path_near_a_knot_leaves_the_curvature_step_its_share_of_the_jerk() {
    assert_corpus_program_passes("linuxcnc/nurbs/G5/Curva_Chitarra_m3_G5.ngc");
}

/// la_peinture.gc: braking down a line into a tight 90° corner blend whose ceilings fall from
/// 2.28 to 0.80 mm/s within 8 µm, no jerk was safe; the recovery followed the shortest braking
/// to the blend's first ceiling, arriving there with zero acceleration where the next ones
/// could no longer be met, and braked on through the blend at the jerk of its first interval,
/// above the budgets of the next ones: jerk X 1.015 of the limit at t = 7.522 s.
#[test]
fn a_recovery_braking_arrives_where_the_next_ceilings_can_be_met() {
    assert_corpus_program_passes("camotics/la_peinture__la_peinture.gc");
}

/// Asserts that `text` plans within every bound and reaches its end.
fn assert_passes(text: &str) {
    match check(text.as_bytes()) {
        Outcome::Passed(_, _, true) => {}
        Outcome::Passed(d, _, false) => panic!("still moving after {d} s"),
        Outcome::Failed(why) | Outcome::Rejected(why) => panic!("{why}"),
    }
}

/// A G5.2 curve whose first point repeats the current position starts with zero parametric
/// speed, where its curvature is infinite (trident-*.ngc): it used to be crawled along for
/// 100 s and still broke the jerk limit by 1264 times.
#[test]
fn a_curve_starting_with_zero_speed_is_followed_within_the_limits() {
    assert_passes(
        "G21 G90 G64 P0.01 G0 X10 Y0 Z0\nG1 F600\nG5.2 P1 L4\nX10 Y0 P1\nX20 Y20 P1\n\
         X12 Y8 P1\nX10 Y20 P1\nG5.3\nM2\n",
    );
}

/// A G5 cubic through a cusp (its parametric speed vanishes and the tangent reverses in the
/// middle): split there and stopped at.
#[test]
fn a_cubic_through_a_cusp_is_stopped_at_the_cusp() {
    assert_passes("G21 G90 G64 P0.01 G0 X0 Y0 Z0\nG5 X10 Y0 I10 J10 P-10 Q10 F600\nM2\n");
}

/// A 1.4 µm zigzag of rounding noise between two short lines (line-contouring-xz.ngc): its two
/// blends were 1.3 µm long, and the feed through them broke the jerk limit 150 times.
#[test]
fn a_tiny_zigzag_line_is_followed_within_the_limits() {
    assert_passes(
        "G90 G21 G64 F100000\nG0 X9.502 Y-13.386 Z11.361\nG1 X8.933 Z11.65\nX8.179 Z12.029\n\
         X7.659 Z12.241\nX7.429 Z12.328\nX7.415 Z12.334\nX7.414 Z12.333\nX7.395 Z12.34\n\
         X7.331 Z12.372\nX7.32 Z12.376\nX7.314 Z12.382\nX7.292 Z12.39\nX6.724 Z12.583\nM2\n",
    );
}

/// The planner's recovery steps on `text` (braking at the limits because no jerk was safe:
/// on a static path, a planner failure).
fn recovery_steps(text: &str) -> u64 {
    plan_all(common::inputs(text.as_bytes()), machine(), 1000)
        .unwrap()
        .stats
        .recovery_steps
}

/// tort-sam-mach3.ngc: a helix whose ceilings rise and fall again (37.1, up to 38.9, back to
/// 37.1 mm/s) before an exact stop at the arc-rapid corner. The braking for the far 37.1
/// ramps the acceleration out at the helix's smallest jerk and rose above the 37.4 in
/// between, which no check saw while the motion was below 37.4; once there, no jerk was
/// safe, and 4074 recovery steps later the stop was overrun (jerk 8673 times the limit).
#[test]
fn a_braking_never_rises_above_a_ceiling_the_chain_skips() {
    let text = "G21\nG64 P0\nG0 X0 Y0 Z20\nG0 X5.394910 Y13.495489 Z20.332291\n\
                G19 G2 F12700 J5.656854 K5.656854 X10.394910 Y26.080547 Z29.989145\n\
                G19 G2 J-0.258819 K-0.965926 X6.894910 Y26.787653 Z29.282038\n\
                G17 G2 I-4.330127 J2.500000 X3.858878 Y24.458024 Z31.282038\n\
                G0 X0 Y0 Z20\nM30\n";
    assert_passes(text);
    assert_eq!(recovery_steps(text), 0);
}

/// A line into an R3 arc at F800 (incremental.ngc): the feed is the ceiling of every
/// interval of the arc while their jerk budgets fall. Braking for the next interval but one
/// ramped the acceleration out at its lower jerk and rose above the next one's ceiling (the
/// same speed) inside it; once there, no jerk was safe (14 recovery steps here, 112 on the
/// sample).
#[test]
fn a_braking_never_rises_above_a_ceiling_it_passes_on_the_way() {
    let text = "G21 G17 G90 G0 X10 Y10 Z0\nG1 X30 F800\nG3 X33 Y13 I0 J3\nG1 Y33\nM2\n";
    assert_passes(text);
    assert_eq!(recovery_steps(text), 0);
}

/// Braking down a line into a corner blend whose acceleration budget (1251 mm/s²) is below the
/// deceleration held on the line (3D_Chips.ngc, lines 493 to 512): the check let the
/// deceleration exceed the blend's as long as it could be ramped back before the blend, one
/// period early at the ceiling of the short line before it (500 mm/s, 62 µm a period) while
/// the motion ran at 14 mm/s. That margin passed one step and failed the next, and nothing was
/// safe (recovery steps, and a broken limit, here; jerk 1.015 times the limit in the program).
#[test]
fn a_deceleration_above_the_next_budget_is_ramped_back_in_time() {
    let text = "G21 G90 G64 P0.05\nG0 X21.5 Y-26.5 Z-9.15\nG1 F450000\nY-25.0045\nY-19.5045\n\
                Y-16.262\nY-16.192\nY-16.1335\nY-16.1175\nY-16.114 Z-2.7915\nY-16.098 Z-2.6067\n\
                Y-16.067 Z-2.3403\nY-16.059 Z-2.3037\nY-16.0515 Z-2.2758\nY-16.0355 Z-2.2317\n\
                Y-16.0045 Z-2.166\nY-15.8795 Z-1.9767\nY-15.7545 Z-1.7976\nY-15.6295 Z-1.6434\n\
                Y-15.5045 Z-1.5396\nY-15.0355 Z-1.2066\nY-15.0045 Z-1.1874\nY-14.7545 Z-1.0686\n\
                M2\n";
    assert_passes(text);
    assert_eq!(recovery_steps(text), 0);
}
