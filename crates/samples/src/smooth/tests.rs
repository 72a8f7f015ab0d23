use super::*;
use contour_gcode::{Dialect, Output, Program};

/// Seeds each family's checks draw (generation and interpretation only: fast).
const SEEDS: u64 = 300;

/// The interpreter's error diagnostics on a case's program, and its move count.
fn interpret(c: &SmoothCase) -> (Vec<String>, usize) {
    let dialect = Dialect::from_name(c.dialect.name()).unwrap();
    let (mut errors, mut moves) = (Vec::new(), 0);
    for o in Program::new(c.program.as_bytes(), dialect, c.machine.interp_config()) {
        match o {
            Output::Diagnostic(d) if d.is_error() => errors.push(d.to_string()),
            Output::Command(contour_gcode::command::Command::Move(_)) => moves += 1,
            _ => {}
        }
    }
    (errors, moves)
}

/// Every program of `family` is detected as its dialect and parses without an error into
/// at least one move; the same seed gives the same bytes and machine.
fn check(family: Family) {
    for seed in 0..SEEDS {
        let c = case(seed, family);
        let again = case(seed, family);
        assert_eq!(c.program, again.program, "seed {seed}");
        assert_eq!(c.machine, again.machine, "seed {seed}");
        let detected = contour_gcode::dialect::detect(c.program.as_bytes());
        assert_eq!(
            detected.name(),
            c.dialect.name(),
            "seed {seed}:\n{}",
            c.program
        );
        let (errors, moves) = interpret(&c);
        assert!(errors.is_empty(), "seed {seed}: {errors:?}\n{}", c.program);
        assert!(moves >= 1, "seed {seed}: no move\n{}", c.program);
    }
    assert_ne!(case(1, family).program, case(2, family).program);
}

#[test]
fn fanuc_nurbs_parse_and_repeat() {
    check(Family::FanucNurbs);
}

#[test]
fn siemens_bsplines_parse_and_repeat() {
    check(Family::SiemensBspline);
}

#[test]
fn linuxcnc_nurbs_parse_and_repeat() {
    check(Family::LinuxCncNurbs);
}

#[test]
fn arcs_parse_and_repeat() {
    check(Family::Arc);
}

#[test]
fn arc_chains_parse_and_repeat() {
    check(Family::ArcChain);
}

#[test]
fn families_cover_degrees_units_planes_and_dialects() {
    let all: Vec<SmoothCase> = Family::ALL
        .iter()
        .flat_map(|f| (0..SEEDS).map(|s| case(s, *f)))
        .collect();
    let has = |f: Family, text: &str| {
        all.iter()
            .any(|c| c.family == f && c.program.contains(text))
    };
    for degree in 2..=5 {
        assert!(has(Family::FanucNurbs, &format!("P{} K", degree + 1)));
        assert!(has(Family::LinuxCncNurbs, &format!("L{}", degree + 1)));
    }
    for sd in ["SD=2", "SD=3", "PW=", "PL="] {
        assert!(has(Family::SiemensBspline, sd), "{sd}");
    }
    for f in [Family::Arc, Family::ArcChain] {
        for code in [
            "G17", "G18", "G19", "G2 ", "G3 ", "O2000", "_MPF", "G20", "G700",
        ] {
            assert!(has(f, code), "{f:?} {code}");
        }
    }
    assert!(has(Family::Arc, " P3"), "a LinuxCNC arc of three turns");
    assert!(all.iter().any(|c| c.inch) && all.iter().any(|c| !c.inch));
    assert_eq!(Family::from_name("arc-chain"), Some(Family::ArcChain));
    assert!(
        Family::ALL
            .iter()
            .all(|f| Family::from_name(f.name()) == Some(*f))
    );
}
