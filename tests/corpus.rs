//! Every program of the shared corpus (`../shared/gcode-corpus`, real programs from LinuxCNC and
//! CAMotics) goes through the front end:
//! - programs LinuxCNC accepts give no errors but `unsupported` ones (and what follows them);
//! - the programs LinuxCNC rejects fail, with the code named in `LINUXCNC_REJECTS`;
//! - exactly those and the `UNSUPPORTED` ones fail: `CHECK_CLEAN` programs outside `bad/`
//!   check clean;
//! - `interp/bad` files fail; the arc and cutter compensation ones with exactly the message
//!   on their first line;
//! - `interp/good` files pass, with the arc centre of LinuxCNC's expected canon output;
//! - the programs with O-word subroutines and loops in `O_WORD_PROGRAMS` check clean.
//!
//! `CONTOUR_CORPUS` overrides the corpus location; without the corpus every test here is
//! skipped (with a message), so that a fresh clone passes; `.ci/run` requires it.

use contour::gcode::command::{Command, Geometry};
use contour::gcode::program::detect;
use contour::gcode::{Code, Diagnostic, Dialect, Output, Program};
use contour::machine::Machine;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

/// The corpus directory, `None` (with a message) when it is missing.
fn corpus() -> Option<PathBuf> {
    contour_samples::corpus::shared_corpus()
}

/// Programs that LinuxCNC itself rejects, with the error contour must give.
const LINUXCNC_REJECTS: &[(&str, Code)] = &[
    // No F word anywhere before the first G1 (CAMotics assumes a default feed).
    ("camotics/compass__mt_kazbegi_2013.ngc", Code::NoFeed),
    ("camotics/compass__sworn_brothers_llc.ngc", Code::NoFeed),
    // G2.2 is not a G code.
    (
        "linuxcnc/nurbs/G5/Curva_Stella_m1_G5.ngc",
        Code::UnknownCode,
    ),
    // Planner diagnostics that program spirals beyond the arc-radius tolerance on purpose.
    (
        "linuxcnc/trajectory-planner/diagnostic/bad_spirals_1.ngc",
        Code::ArcRadius,
    ),
    (
        "linuxcnc/trajectory-planner/diagnostic/bad_spirals_lathe.ngc",
        Code::ArcRadius,
    ),
    (
        "linuxcnc/trajectory-planner/diagnostic/bad_spirals_comp.ngc",
        Code::ArcRadius,
    ),
    (
        "linuxcnc/trajectory-planner/diagnostic/spiral_aggressive.ngc",
        Code::ArcRadius,
    ),
];

/// Programs outside `bad/` that use what contour does not implement, with the start of their
/// first error (an `unsupported` one).
const UNSUPPORTED: &[(&str, &str)] = &[
    // The W axis (130207L.ngc after its M111, a user M code).
    (
        "linuxcnc/trajectory-planner/wz-tests/130207L.ngc",
        "axis W is not supported",
    ),
    (
        "linuxcnc/trajectory-planner/wz-tests/130207LZW.ngc",
        "axis W is not supported",
    ),
    (
        "linuxcnc/trajectory-planner/wz-tests/xw.ngc",
        "axis W is not supported",
    ),
];

/// How many corpus programs outside `bad/` check without errors (all but `LINUXCNC_REJECTS`
/// and `UNSUPPORTED`): at least 95 % of them is the target.
const CHECK_CLEAN: usize = 245;

/// Programs with O-word subroutines, loops and conditionals that check clean, with their
/// number of moves.
const O_WORD_PROGRAMS: &[(&str, usize)] = &[
    ("camotics/genes-encoder__genes-encoder.ngc", 5002),
    (
        "linuxcnc/trajectory-planner/quick-tests/straight_segments.ngc",
        2005,
    ),
    (
        "linuxcnc/trajectory-planner/diagnostic/default_tolerance_check.ngc",
        50,
    ),
    ("linuxcnc/trajectory-planner/diagnostic/lineno-test.ngc", 20),
    (
        "linuxcnc/trajectory-planner/spindle/straight_spindleon.ngc",
        2002,
    ),
];

struct Result {
    diags: Vec<Diagnostic>,
    commands: Vec<Command>,
}

fn run(path: &Path, strict: bool) -> Result {
    let mut reader = BufReader::with_capacity(64 * 1024, File::open(path).unwrap());
    let dialect = detect(&mut reader).unwrap();
    let program = Program::new(reader, dialect, Machine::builtin().interp_config()).strict(strict);
    let mut r = Result {
        diags: Vec::new(),
        commands: Vec::new(),
    };
    for item in program {
        match item {
            Output::Diagnostic(d) => r.diags.push(d),
            Output::Command(c) => r.commands.push(c),
        }
    }
    r
}

fn programs(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            // `auto-test` holds links to the other folders, not programs.
            if !p.ends_with("auto-test") {
                out.extend(programs(&p));
            }
        } else if matches!(
            p.extension().and_then(|e| e.to_str()),
            Some("ngc" | "nc" | "gcode" | "gc")
        ) {
            out.push(p);
        }
    }
    out.sort();
    out
}

#[test]
fn accepted_programs_have_only_unsupported_errors() {
    let Some(root) = corpus() else { return };
    let mut checked = 0;
    let mut moves = 0;
    let mut failing = Vec::new();
    for path in programs(&root) {
        let rel = path
            .strip_prefix(&root)
            .unwrap()
            .to_string_lossy()
            .into_owned();
        if rel.contains("/bad/") {
            continue;
        }
        let r = run(&path, false);
        let errors: Vec<&Diagnostic> = r.diags.iter().filter(|d| d.is_error()).collect();
        if let Some(first) = errors.first() {
            failing.push((rel.clone(), (*first).clone()));
        }
        if let Some((_, code)) = LINUXCNC_REJECTS.iter().find(|(f, _)| *f == rel) {
            assert!(
                errors.iter().any(|d| d.code == *code),
                "{rel}: expected {code:?}, got {errors:?}"
            );
        } else {
            // Once a block was rejected as unsupported, the program's state downstream is not
            // what its author meant (the block's modal settings did not happen), so only errors
            // before the first unsupported construct count.
            let first_unsupported = errors
                .iter()
                .position(|d| d.code == Code::Unsupported)
                .unwrap_or(errors.len());
            let wrong: Vec<_> = errors[..first_unsupported].iter().collect();
            assert!(
                wrong.is_empty(),
                "{rel}: {}",
                wrong
                    .iter()
                    .map(|d| d.to_string())
                    .collect::<Vec<_>>()
                    .join("\n")
            );
        }
        moves += r
            .commands
            .iter()
            .filter(|c| matches!(c, Command::Move(_)))
            .count();
        checked += 1;
    }
    // `cargo test --test corpus -- --nocapture` shows the share and the first error of each.
    let clean = checked - failing.len();
    println!(
        "{clean} of {checked} corpus programs outside bad/ check clean ({:.1} %); the others, \
         with their first error:",
        100.0 * clean as f64 / checked as f64
    );
    for (rel, first) in &failing {
        println!("  {rel}: {first}");
    }
    // Exactly the listed programs fail: a program that starts failing, or one that now passes
    // (take it off its list and raise `CHECK_CLEAN`), fails this test.
    for (rel, first) in &failing {
        let listed = LINUXCNC_REJECTS.iter().any(|(f, _)| f == rel)
            || UNSUPPORTED.iter().any(|(f, why)| {
                f == rel && first.code == Code::Unsupported && first.message.starts_with(why)
            });
        assert!(listed, "{rel} fails and is not listed: {first}");
    }
    let listed = LINUXCNC_REJECTS.iter().map(|r| r.0);
    for f in listed.chain(UNSUPPORTED.iter().map(|u| u.0)) {
        assert!(
            failing.iter().any(|(rel, _)| rel == f),
            "{f} is listed as failing but checks clean"
        );
    }
    assert_eq!(clean, CHECK_CLEAN, "programs that check clean");
    assert!(checked >= 150, "only {checked} programs found");
    assert!(moves > 300_000, "only {moves} moves");
}

#[test]
fn oword_programs_check_clean() {
    let Some(root) = corpus() else { return };
    for &(rel, expected) in O_WORD_PROGRAMS {
        let r = run(&root.join(rel), false);
        let errors: Vec<String> = r
            .diags
            .iter()
            .filter(|d| d.is_error())
            .map(|d| d.to_string())
            .collect();
        assert!(errors.is_empty(), "{rel}: {errors:#?}");
        let moves = r
            .commands
            .iter()
            .filter(|c| matches!(c, Command::Move(_)))
            .count();
        assert_eq!(moves, expected, "{rel}");
    }
}

#[test]
fn linuxcnc_bad_programs_fail_with_their_arc_and_cutter_comp_messages() {
    let Some(root) = corpus() else { return };
    let dir = root.join("linuxcnc/interp/bad");
    let (mut arcs, mut comps) = (0, 0);
    for path in programs(&dir) {
        let first = std::fs::read_to_string(&path)
            .unwrap()
            .lines()
            .next()
            .unwrap()
            .to_string();
        let expected = first
            .trim_start_matches(';')
            .trim_start_matches('(')
            .trim_end_matches(')');
        let r = run(&path, true);
        let errors: Vec<&Diagnostic> = r.diags.iter().filter(|d| d.is_error()).collect();
        assert!(!errors.is_empty(), "{}: accepted", path.display());
        if expected.starts_with("Radius to end of arc differs") {
            assert_eq!(errors[0].message, expected, "{}", path.display());
            assert_eq!(errors[0].code, Code::ArcRadius);
            arcs += 1;
        }
        if path
            .file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with("ccomp-"))
        {
            assert_eq!(errors[0].message, expected, "{}", path.display());
            assert_eq!(errors[0].code, Code::CutterComp);
            comps += 1;
        }
    }
    assert_eq!(arcs, 6);
    assert_eq!(comps, 2);
}

#[test]
fn linuxcnc_good_arcs_pass_with_linuxcnc_centres() {
    let Some(root) = corpus() else { return };
    let dir = root.join("linuxcnc/interp/good");
    let mut checked = 0;
    for path in programs(&dir) {
        let r = run(&path, true);
        assert!(
            r.diags.iter().all(|d| !d.is_error()),
            "{}: {:?}",
            path.display(),
            r.diags
        );
        let expected = std::fs::read_to_string(path.with_extension("ngc.expected")).unwrap();
        let line = expected.lines().find(|l| l.contains("ARC_FEED(")).unwrap();
        let args: Vec<f64> = line
            .split('(')
            .nth(1)
            .unwrap()
            .trim_end_matches(')')
            .split(',')
            .map(|v| v.trim().parse().unwrap())
            .collect();
        let arc = r
            .commands
            .iter()
            .find_map(|c| match c {
                Command::Move(m) => match &m.geometry {
                    Geometry::Arc(a) => Some((m.end, a.center)),
                    _ => None,
                },
                _ => None,
            })
            .unwrap();
        let inch = std::fs::read_to_string(&path).unwrap().contains("g20");
        let scale = if inch { 25.4 } else { 1.0 };
        // LinuxCNC prints program units with 4 decimals.
        assert!(
            (arc.0[0] / scale - args[0]).abs() < 5e-5,
            "{}: end x",
            path.display()
        );
        assert!(
            (arc.1[0] / scale - args[2]).abs() < 5e-5,
            "{}: centre x {} vs {}",
            path.display(),
            arc.1[0] / scale,
            args[2]
        );
        assert!((arc.1[1] / scale - args[3]).abs() < 5e-5);
        checked += 1;
    }
    assert_eq!(checked, 6);
}

#[test]
fn nurbs_corpus_becomes_curves() {
    let Some(root) = corpus() else { return };
    let root = root.join("linuxcnc/nurbs");
    let mut curves = 0;
    for path in programs(&root) {
        let r = run(&path, false);
        for c in &r.commands {
            if let Command::Move(m) = c
                && let Geometry::Nurbs(n) = &m.geometry
            {
                assert_eq!(n.knots.len(), n.points.len() + n.degree + 1);
                assert_eq!(m.end, *n.points.last().unwrap());
                curves += 1;
            }
        }
    }
    assert!(curves >= 50, "only {curves} NURBS curves");
}

#[test]
fn dialect_detection_on_corpus_is_linuxcnc() {
    // Every corpus program is RS274/LinuxCNC or plain CAM output.
    let Some(root) = corpus() else { return };
    for path in programs(&root) {
        let mut reader = BufReader::with_capacity(64 * 1024, File::open(&path).unwrap());
        assert_eq!(
            detect(&mut reader).unwrap(),
            Dialect::LinuxCnc,
            "{}",
            path.display()
        );
    }
}
