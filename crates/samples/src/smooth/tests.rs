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

/// The arc moves of a case's program, as the interpreter reads them.
fn arc_moves(c: &SmoothCase) -> Vec<contour_gcode::command::Move> {
    let dialect = Dialect::from_name(c.dialect.name()).unwrap();
    Program::new(c.program.as_bytes(), dialect, c.machine.interp_config())
        .filter_map(|o| match o {
            Output::Command(contour_gcode::command::Command::Move(m))
                if matches!(m.geometry, contour_gcode::command::Geometry::Arc(_)) =>
            {
                Some(m)
            }
            _ => None,
        })
        .collect()
}

#[test]
fn chained_arcs_meet_tangent_and_end_on_their_circles() {
    use contour_gcode::command::Geometry;
    for seed in 0..SEEDS {
        let c = case(seed, Family::ArcChain);
        let moves = arc_moves(&c);
        assert!(moves.len() >= 2, "seed {seed}");
        let arc = |m: &contour_gcode::command::Move| match &m.geometry {
            Geometry::Arc(a) => *a,
            _ => unreachable!(),
        };
        for m in &moves {
            let a = arc(m);
            let gap = (a.start_radius_mm - a.end_radius_mm).abs();
            assert!(
                gap < 1e-9 * a.start_radius_mm.max(1.0),
                "seed {seed}: {gap}"
            );
        }
        for pair in moves.windows(2) {
            let (first, second) = (arc(&pair[0]), arc(&pair[1]));
            let (i, j, _) = first.plane.axes();
            // The tangents at the junction: the radius vectors turned by ±90° with the sense.
            let tangent = |r: [f64; 2], cw: bool| {
                let n = r[0].hypot(r[1]);
                if cw {
                    [r[1] / n, -r[0] / n]
                } else {
                    [-r[1] / n, r[0] / n]
                }
            };
            let r1 = [
                pair[0].end[i] - first.center[i],
                pair[0].end[j] - first.center[j],
            ];
            let r2 = [
                pair[1].start[i] - second.center[i],
                pair[1].start[j] - second.center[j],
            ];
            let (t1, t2) = (tangent(r1, first.clockwise), tangent(r2, second.clockwise));
            let sine = t1[0] * t2[1] - t1[1] * t2[0];
            assert!(t1[0] * t2[0] + t1[1] * t2[1] > 0.0, "seed {seed}: reversal");
            assert!(
                sine.abs() < 1e-9,
                "seed {seed}: sine {sine:e}\n{}",
                c.program
            );
        }
    }
}
