//! Every parsable program of the shared corpus (`../shared/gcode-corpus`: LinuxCNC's test and
//! example programs, CAMotics' examples) planned, sampled at the machine period and verified
//! against the programmed path and the built-in machine's limits: v and a at most 1 + 1e-6 of
//! their limits, j at most 1.01 of its limit under SOFT, deviation at most the tolerance
//! + 1e-6 mm, end point exact to 1e-9 mm.
//!
//! Programs the front end rejects are counted and listed; programs longer than
//! [`MAX_MOTION_S`] of motion are planned, sampled and verified only that far (listed as
//! long; the end point is not checked), so what is verified never depends on timing. A failure
//! of a program not in [`KNOWN_FAILURES`] fails the test; a listed program that passes is
//! printed so that the list gets pruned.

mod common;

use common::{PERIOD, limits};
use contour_gcode::config::InterpConfig;
use contour_gcode::{Output, Program};
use contour_plan::ceiling::{DynamicsTable, MachineLimits};
use contour_plan::lookahead::Planner;
use contour_plan::offline::{Builder, Input, sample, sample_count};
use contour_plan::{blend, verify};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Programs are verified on at most this much motion, s (CI time: planning and sampling cost
/// about in proportion to the motion; the trace holds 8000 samples a second).
const MAX_MOTION_S: f64 = 20.0;

/// Worker threads (CI has two cores).
const THREADS: usize = 2;

/// Corpus programs (relative to the corpus root) that fail today, with the violation. The
/// planner is being fixed; remove an entry when its program passes.
const KNOWN_FAILURES: &[(&str, &str)] = &[
    (
        "camotics/la_peinture__la_peinture.gc",
        "jerk X 1.015 of the limit at t = 7.399 s",
    ),
    (
        "linuxcnc/nurbs/G5/trident-xy.ngc",
        "jerk Y 1264 x the limit at t = 0.991 s (G5 cubic through a cusp)",
    ),
    (
        "linuxcnc/nurbs/G5/trident-yz.ngc",
        "jerk Z 1264 x the limit at t = 0.991 s (G5 cubic through a cusp)",
    ),
    (
        "linuxcnc/nurbs/G5/trident-zx.ngc",
        "jerk X 1264 x the limit at t = 0.991 s (G5 cubic through a cusp)",
    ),
    (
        "linuxcnc/trajectory-planner/arc-intersections/tort-sam-mach3.ngc",
        "jerk Z 8829 x the limit at t = 1.337 s",
    ),
    (
        "linuxcnc/trajectory-planner/performance/tort-sam-mach3.ngc",
        "jerk Z 8829 x the limit at t = 1.337 s",
    ),
    (
        "linuxcnc/trajectory-planner/performance/3D_Chips.ngc",
        "jerk Y 1.014 of the limit at t = 2.656 s",
    ),
    (
        "linuxcnc/trajectory-planner/performance/LHchips4.ngc",
        "jerk X 1.019 of the limit at t = 13.769 s",
    ),
    (
        "linuxcnc/trajectory-planner/performance/line-contouring-xz.ngc",
        "jerk Z 155 x the limit at t = 7.920 s (tiny corner blends)",
    ),
    (
        "linuxcnc/trajectory-planner/performance/wheels.ngc",
        "jerk X 4.07 of the limit at t = 2.837 s (where a fitted spline ends)",
    ),
];

fn corpus() -> Option<PathBuf> {
    let dir = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/gcode-corpus"
    ));
    dir.is_dir().then(|| dir.to_path_buf())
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

fn machine() -> MachineLimits {
    MachineLimits {
        limits: limits(),
        dynamics: DynamicsTable::default(),
        period_s: PERIOD,
        chord_mm: 0.001,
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

/// Reads, plans, samples and verifies one program.
fn run(file: &Path) -> Outcome {
    let text = std::fs::read(file).unwrap();
    let dialect = contour_gcode::dialect::detect(&text[..text.len().min(64 * 1024)]);
    let mut b = Builder::default();
    for o in Program::new(&text[..], dialect, InterpConfig::default()) {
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
    let mut planner = Planner::new(machine(), 1000);
    let mut pieces = Vec::new();
    let mut inputs = inputs.into_iter();
    let mut whole = true;
    while whole {
        while planner.wants_input() {
            match inputs.next() {
                Some(Input::Segment(s)) => {
                    if let Err(e) = planner.push_segment(s) {
                        // Rotary moves on the built-in XYZ machine are not this test's subject.
                        if matches!(e.error, contour_plan::ceiling::LimitError::MissingAxis) {
                            return Outcome::Rejected(format!("the machine lacks an axis: {e:?}"));
                        }
                        return Outcome::Failed(format!("cannot plan: {e:?}"));
                    }
                }
                Some(Input::Stop) => planner.push_stop(),
                Some(Input::Dwell(d)) => planner.push_dwell(d),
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
    let duration_s = pieces.last().map_or(0.0, |p| p.t1_s);
    // A cut plan is sampled before the end of its last piece (which need not stop).
    let n = if whole {
        sample_count(duration_s, PERIOD)
    } else {
        (duration_s / PERIOD).ceil() as u64
    };
    let mut cursor = 0;
    let samples: Vec<[f64; 6]> = (0..n)
        .map(|k| sample(&pieces, k, PERIOD, &mut cursor).unwrap().position)
        .collect();
    let report = verify::verify(&samples, PERIOD, &programmed, &limits());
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
            v.sample as f64 * PERIOD
        )),
    }
}

#[test]
fn every_corpus_program_is_within_limits_and_tolerance() {
    let Some(root) = corpus() else {
        eprintln!("corpus: ../shared/gcode-corpus is missing: skipped");
        return;
    };
    let mut files = Vec::new();
    for tree in ["linuxcnc", "camotics"] {
        programs(&root.join(tree), &mut files);
    }
    files.sort();
    assert!(files.len() >= 200, "only {} corpus programs", files.len());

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
                    let outcome = run(&files[i]);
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
                    eprintln!("{}: {what} ({secs:.2} s)", rel(i));
                    results.lock().unwrap().push((i, outcome));
                }
            });
        }
    });
    let mut results = results.into_inner().unwrap();
    results.sort_by_key(|r| r.0);

    let known = |name: &str| KNOWN_FAILURES.iter().any(|(f, _)| *f == name);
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
                    eprintln!("NOW PASSES: {name}: remove it from KNOWN_FAILURES");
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
    for (f, _) in KNOWN_FAILURES {
        assert!(
            files.iter().any(|p| p.ends_with(f)),
            "KNOWN_FAILURES lists {f}, not in the corpus"
        );
    }
    eprintln!(
        "corpus: {passed} passed ({} of them long: on their first {MAX_MOTION_S} s; {motion_s:.1} s of motion, {samples} samples), {} failed ({known_failed} known), {} rejected, of {} programs",
        long.len(),
        known_failed + unexpected.len(),
        rejected.len(),
        files.len()
    );
    assert!(
        unexpected.is_empty(),
        "{} corpus programs fail that are not in KNOWN_FAILURES:\n{}",
        unexpected.len(),
        unexpected.join("\n")
    );
}
