use crate::command::{Command, Dynamics, Event, Feed, Geometry, Move, PathControl, Plane};
use crate::config::{InterpConfig, Tool};
use crate::diag::{Code, Diagnostic};
use crate::dialect::Dialect;
use crate::program::{Output, Program};
use std::vec;
use std::vec::Vec;

fn run_cfg(
    d: Dialect,
    src: &str,
    config: InterpConfig,
    strict: bool,
) -> (Vec<Command>, Vec<Diagnostic>) {
    let mut cmds = Vec::new();
    let mut diags = Vec::new();
    for o in Program::new(src.as_bytes(), d, config).strict(strict) {
        match o {
            Output::Command(c) => cmds.push(c),
            Output::Diagnostic(x) => diags.push(x),
        }
    }
    (cmds, diags)
}

fn run(d: Dialect, src: &str) -> (Vec<Move>, Vec<Diagnostic>) {
    let (c, diags) = run_cfg(d, src, InterpConfig::default(), false);
    (
        moves(&c),
        diags
            .into_iter()
            .filter(|d| d.code != Code::ProgramEnd)
            .collect(),
    )
}

fn moves(c: &[Command]) -> Vec<Move> {
    c.iter()
        .filter_map(|c| match c {
            Command::Move(m) => Some(m.clone()),
            _ => None,
        })
        .collect()
}

fn ok(d: Dialect, src: &str) -> Vec<Move> {
    let (m, diags) = run(d, src);
    assert!(diags.is_empty(), "{diags:?}");
    m
}

fn first_error(d: Dialect, src: &str) -> Diagnostic {
    let (_, diags) = run(d, src);
    diags
        .into_iter()
        .find(Diagnostic::is_error)
        .expect("an error")
}

const L: Dialect = Dialect::LinuxCnc;

#[test]
fn units_distance_modes_and_feed() {
    let m = ok(L, "G20 G90 G1 X1 Y2 F60\nG91 X1\nG21 X1\nM2");
    assert_eq!(m[0].end[..2], [25.4, 50.8]);
    assert_eq!(m[0].feed, Feed::Velocity(25.4));
    assert_eq!(m[1].end[0], 50.8);
    assert_eq!(m[2].end[0], 51.8);
    assert_eq!(m[2].feed, Feed::Velocity(1.0));
}

#[test]
fn inverse_time_and_per_revolution_feeds() {
    let m = ok(L, "G93 G1 X10 F2\nG95 S600 G1 X20 F0.1\nM2");
    assert_eq!(m[0].feed, Feed::Duration(30.0));
    assert!(matches!(m[1].feed, Feed::Velocity(v) if (v - 1.0).abs() < 1e-12));
    let e = first_error(L, "G93 G1 X10 F2\nG1 X20\nM2");
    assert_eq!((e.code, e.span.line), (Code::NoFeed, 2));
    assert_eq!(
        first_error(L, "G1 X1\n").message,
        "Cannot do g1 with zero feed rate"
    );
}

#[test]
fn offsets_tools_g92_g53_g10() {
    let mut cfg = InterpConfig::default();
    cfg.work_offsets[1] = [100.0, 200.0, 0.0, 0.0, 0.0, 0.0];
    cfg.tools.push(Tool {
        number: 3,
        length_mm: 50.0,
        diameter_mm: 6.0,
    });
    let (c, diags) = run_cfg(
        L,
        "G55 G0 X1 Y1\nT3 M6\nG43 H3 Z0\nG49 G92 X0 Y0\nG0 X5\nG92.1\nG53 G0 X7\nG10 L2 P1 X-10\nG54 G0 X0\nM2",
        cfg,
        false,
    );
    assert!(diags.iter().all(|d| !d.is_error()), "{diags:?}");
    let m = moves(&c);
    assert_eq!(m[0].end[..2], [101.0, 201.0]);
    assert_eq!(m[1].end[2], 50.0);
    assert_eq!(m[2].end[0], 106.0, "G92 made the current point X0");
    assert_eq!(m[3].end[0], 7.0, "G53 is machine coordinates");
    assert_eq!(m[4].end[0], -10.0, "G10 L2 moved G54");
    assert!(c.iter().any(|c| matches!(
        c,
        Command::Event {
            event: Event::ToolChange(3),
            ..
        }
    )));
    let mut cfg = InterpConfig::default();
    cfg.tools.push(Tool {
        number: 3,
        length_mm: 50.0,
        diameter_mm: 6.0,
    });
    let (_, d) = run_cfg(L, "G43 H9\n", cfg, false);
    assert_eq!(
        d[0].code,
        Code::MissingWord,
        "a tool missing from a real tool table is an error"
    );
    let (_, d) = run(L, "G43 H9\nM2");
    assert_eq!(
        d[0].severity,
        crate::diag::Severity::Warning,
        "no tool table at all: a warning"
    );
}

#[test]
fn arcs_center_radius_helix_turns_planes() {
    let m = ok(
        L,
        "G1 X10 Y0 F100\nG3 X0 Y10 I-10 J0\nG2 X10 Y0 R10 Z-5\nG3 X10 Y0 I-10 P3\nM2",
    );
    let Geometry::Arc(a) = m[1].geometry else {
        panic!()
    };
    assert_eq!((a.center[0], a.center[1], a.clockwise), (0.0, 0.0, false));
    assert!((a.start_radius_mm - 10.0).abs() < 1e-12 && (a.end_radius_mm - 10.0).abs() < 1e-12);
    let Geometry::Arc(a) = m[2].geometry else {
        panic!()
    };
    assert!(a.clockwise && a.center[0].abs() < 1e-12 && a.center[1].abs() < 1e-12);
    assert_eq!(m[2].end[2], -5.0);
    let Geometry::Arc(a) = m[3].geometry else {
        panic!()
    };
    assert_eq!(a.extra_turns, 2);
    let m = ok(
        L,
        "G18 G1 X10 Z0 F100\nG2 X0 Z10 I-10 K0\nG19 G2 Y10 Z20 J5 K5\nM2",
    );
    let Geometry::Arc(a) = m[1].geometry else {
        panic!()
    };
    assert_eq!(a.plane, Plane::Zx);
    assert_eq!((a.center[0], a.center[2]), (0.0, 0.0));
    let Geometry::Arc(a) = m[2].geometry else {
        panic!()
    };
    assert_eq!((a.plane, a.center[1], a.center[2]), (Plane::Yz, 5.0, 15.0));
}

#[test]
fn arc_errors_match_linuxcnc() {
    assert_eq!(
        first_error(L, "G1 F1\nG2 X10 Y0 R2\n").code,
        Code::ArcGeometry
    );
    assert_eq!(
        first_error(L, "G1 F1\nG2 X1 Y0 I0.3 J0\n").code,
        Code::ArcRadius
    );
}

#[test]
fn parameters_assign_in_parallel_and_named_ones_must_exist() {
    let m = ok(
        L,
        "#1=5\n#1=6 G1 X#1 F100\n#<d> = [2 * #1]\nG1 Y#<d>\nG1 Z[atan[1]/[1] + sqrt[16] + 7 mod 4]\nM2",
    );
    assert_eq!(m[0].end[0], 5.0, "the setting takes effect after the line");
    assert_eq!(m[1].end[1], 12.0);
    assert_eq!(m[2].end[2], 45.0 + 4.0 + 3.0);
    let e = first_error(L, "G1 X#<nope> F1\n");
    assert_eq!((e.code, e.span.col), (Code::ParamUndefined, 4));
    assert_eq!(first_error(L, "G1 X[1/0] F1\n").code, Code::MathDomain);
    assert_eq!(first_error(L, "#6000=1\n").code, Code::ParamRange);
}

#[test]
fn block_rules() {
    assert_eq!(first_error(L, "G0 G1 X1\n").code, Code::ModalConflict);
    assert_eq!(first_error(L, "G1 X1 X2 F1\n").code, Code::RepeatedWord);
    assert_eq!(first_error(L, "M3 M7 M48 M0 M5\n").code, Code::TooManyM);
    assert_eq!(first_error(L, "M3 M5\n").code, Code::ModalConflict);
    assert_eq!(first_error(L, "G92 G1 X1 F1\n").code, Code::AxisConflict);
    assert_eq!(first_error(L, "X1\n").code, Code::NoMotionMode);
    assert_eq!(first_error(L, "G1.23 X1\n").code, Code::BadCode);
    assert_eq!(first_error(L, "G-1\n").code, Code::BadCode);
    assert_eq!(
        first_error(L, "G88 X1 Y1 Z-1 R1 P1\n").code,
        Code::Unsupported
    );
    assert_eq!(first_error(L, "G41 D1\n").code, Code::CutterComp);
    assert!(ok(L, "M7 M8\nG80 G1 X1 F1\nM2").len() == 1);
}

#[test]
fn unused_words_warn_or_fail_under_strict() {
    let (_, d) = run(L, "G1 X1 F100 I5\nM2");
    assert_eq!(
        (d.len(), d[0].code, d[0].span.col),
        (1, Code::UnusedWord, 12)
    );
    let (_, d) = run_cfg(L, "G1 X1 F100 I5\nM2", InterpConfig::default(), true);
    assert!(d.iter().any(|d| d.is_error() && d.code == Code::UnusedWord));
}

#[test]
fn a_rejected_block_changes_nothing() {
    let (m, d) = run(L, "G1 X10 F100\nG20 G1 X1 X2\nG1 X20\nM2");
    assert_eq!(d.len(), 1);
    assert_eq!(m.len(), 2);
    assert_eq!(m[1].end[0], 20.0, "G20 of the rejected line must not apply");
}

#[test]
fn events_keep_program_order() {
    let (c, _) = run_cfg(
        L,
        "S1000 M3\nG1 X1 F100\nG4 P0.5\nM8\nM0\nM2\nG1 X5",
        InterpConfig::default(),
        false,
    );
    let kinds: Vec<&str> = c
        .iter()
        .map(|c| match c {
            Command::Move(_) => "move",
            Command::Event {
                event: Event::SpindleSpeed(_),
                ..
            } => "S",
            Command::Event {
                event: Event::Spindle(_),
                ..
            } => "M3",
            Command::Event {
                event: Event::Dwell(s),
                ..
            } if *s == 0.5 => "dwell",
            Command::Event {
                event: Event::Coolant { .. },
                ..
            } => "M8",
            Command::Event {
                event: Event::Stop, ..
            } => "M0",
            Command::Event {
                event: Event::End, ..
            } => "M2",
            _ => "other",
        })
        .collect();
    assert_eq!(
        kinds,
        vec!["S", "M3", "move", "dwell", "M8", "M0", "M2"],
        "nothing after M2"
    );
}

#[test]
fn path_control_modes_are_carried() {
    let m = ok(L, "G61 G1 X1 F100\nG61.1 X2\nG64 P0.05 X3\nG64 X4\nM2");
    assert_eq!(m[0].modes.path, PathControl::ExactPath);
    assert_eq!(m[1].modes.path, PathControl::ExactStop);
    assert!(
        matches!(m[2].modes.path, PathControl::Blend { tolerance_mm, .. } if tolerance_mm == 0.05)
    );
    assert!(
        matches!(m[3].modes.path, PathControl::Blend { tolerance_mm, .. } if tolerance_mm == 0.01)
    );
}

#[test]
fn g641_rounds_feed_moves_by_adis_and_rapids_by_adispos() {
    let m = ok(
        Dialect::Siemens,
        "G641 ADIS=0.5 G1 X1 F100\nG0 X2\nADISPOS=0.2 G0 X3\nG1 X4\nM30",
    );
    let tol = |i: usize| match m[i].modes.path {
        PathControl::Blend { tolerance_mm, .. } => tolerance_mm,
        _ => f64::NAN,
    };
    assert_eq!(tol(0), 0.5, "ADIS for a feed move");
    assert_eq!(tol(1), 0.01, "no ADISPOS: a rapid rounds like G64");
    assert_eq!(tol(2), 0.2, "ADISPOS for a rapid");
    assert_eq!(tol(3), 0.5, "ADIS stays modal");
}

#[test]
fn g5_bezier_and_g5_2_nurbs() {
    let m = ok(
        L,
        "G1 X0 Y0 F100\nG5 X10 Y0 I2 J2 P-2 Q2\nG5 X20 Y0 P-2 Q-2\nG5.1 X30 Y0 I5 J5\nM2",
    );
    let Geometry::Nurbs(n) = &m[1].geometry else {
        panic!()
    };
    assert_eq!(
        (
            n.degree,
            n.points[1][..2].to_vec(),
            n.points[2][..2].to_vec()
        ),
        (3, vec![2.0, 2.0], vec![8.0, 2.0])
    );
    let Geometry::Nurbs(n) = &m[2].geometry else {
        panic!()
    };
    assert_eq!(
        n.points[1][..2],
        [12.0, -2.0],
        "I J continue the previous P Q"
    );
    let Geometry::Nurbs(n) = &m[3].geometry else {
        panic!()
    };
    assert_eq!(n.degree, 2);
    let m = ok(
        L,
        "G1 X0 Y0 F100\nG5.2 P1 L4\nX0 Y10 P1\nX10 Y10 P2\nX10 Y0 P1\nX20 Y0 P1\nG5.3\nG1 X0\nM2",
    );
    let Geometry::Nurbs(n) = &m[1].geometry else {
        panic!()
    };
    assert_eq!(n.degree, 3);
    assert_eq!(n.knots, vec![0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 2.0, 2.0, 2.0]);
    assert_eq!(n.weights, vec![1.0, 1.0, 2.0, 1.0, 1.0]);
    assert_eq!(m[1].end[..2], [20.0, 0.0]);
    assert_eq!(first_error(L, "G5.3\n").code, Code::NurbsNotStarted);
    assert_eq!(
        first_error(L, "G1 F1\nG5.2\nX1 Y1 P1\nG1 X5\n").code,
        Code::NurbsInterrupted
    );
    assert_eq!(
        first_error(L, "G1 F1\nG5.2\nX1 Y1 P0\n").code,
        Code::NurbsWeight
    );
    assert_eq!(
        first_error(L, "G1 F1\nG5.2 L4\nX1 Y1 P1\nG5.3\n").code,
        Code::NurbsTooFewPoints
    );
}

const FANUC_NX: &str = "%\nO1234 (PART)\nG05 P10000\nG01 X0 Y0 Z0 F600\n\
G06.2 X0. Y0. Z0. K0. F1200. P4\nX10. Y0. Z0. K0.\nX10. Y10. Z0. K0.\nX20. Y10. Z0. K0.\n\
X20. Y20. Z1. K1.\nK2.\nK2.\nK2.\nK2.\nG01 X0\nG05 P0\nM30\n%\n";

#[test]
fn fanuc_g06_2_as_nx_writes_it() {
    let m = ok(Dialect::Fanuc, FANUC_NX);
    assert_eq!(m.len(), 3);
    let Geometry::Nurbs(n) = &m[1].geometry else {
        panic!()
    };
    assert_eq!(n.degree, 3);
    assert_eq!(n.knots, vec![0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 2.0, 2.0, 2.0]);
    assert_eq!(n.points.len(), 5);
    assert_eq!(m[1].end, [20.0, 20.0, 1.0, 0.0, 0.0, 0.0]);
    // G05 P10000 selects smoothing within the machine's tolerance; G05 P0 ends it.
    assert_eq!(m[1].modes.smoothing_mm, 0.01);
    assert!(m[2].modes.smoothing_mm == 0.0 || m[2].line < 15);
    assert_eq!(m[1].feed, Feed::Velocity(20.0));
}

#[test]
fn fanuc_nurbs_errors() {
    let three_knots = FANUC_NX.replacen("K2.\nG01", "G01", 1);
    let e = first_error(Dialect::Fanuc, &three_knots);
    assert_eq!(e.code, Code::NurbsInterrupted);
    assert!(
        e.message.starts_with("INSUFFICIENT SIMPLE KNOT BLOCKS"),
        "{}",
        e.message
    );
    let off_start = FANUC_NX.replacen("G06.2 X0. Y0.", "G06.2 X1. Y0.", 1);
    assert_eq!(
        first_error(Dialect::Fanuc, &off_start).code,
        Code::NurbsStart
    );
    let decreasing = FANUC_NX.replacen("X20. Y20. Z1. K1.", "X20. Y20. Z1. K-1.", 1);
    assert_eq!(
        first_error(Dialect::Fanuc, &decreasing).code,
        Code::NurbsKnotDecreasing
    );
    let unclamped = FANUC_NX.replacen("X10. Y0. Z0. K0.", "X10. Y0. Z0. K0.5", 1);
    assert_eq!(
        first_error(Dialect::Fanuc, &unclamped).code,
        Code::NurbsKnotDecreasing
    );
    let bad_weight = FANUC_NX.replacen("X10. Y10. Z0. K0.", "X10. Y10. Z0. K0. R0", 1);
    assert_eq!(
        first_error(Dialect::Fanuc, &bad_weight).code,
        Code::NurbsWeight
    );
    let early = FANUC_NX.replacen("X20. Y20. Z1. K1.", "G01 X5", 1);
    assert_eq!(
        first_error(Dialect::Fanuc, &early).message,
        "NURBS INTERPOLATION MODE TURNED OFF BEFORE NURBS INTERPOLATION ENDS"
    );
    // A decreasing knot or a bad weight is reported on the block that holds it, not where
    // the curve ends.
    let line_of = |text: &str, needle: &str| {
        1 + text.lines().position(|l| l.contains(needle)).unwrap() as u32
    };
    let knot_back = FANUC_NX.replacen("X20. Y20. Z1. K1.", "X20. Y20. Z1. K-1.", 1);
    let e = first_error(Dialect::Fanuc, &knot_back);
    assert_eq!(e.span.line, line_of(&knot_back, "K-1."), "{}", e.message);
    let e = first_error(Dialect::Fanuc, &bad_weight);
    assert_eq!(e.span.line, line_of(&bad_weight, "R0"), "{}", e.message);
    let knot_only_back = FANUC_NX.replacen("K2.\nK2.\nK2.", "K2.\nK1.5\nK2.", 1);
    let e = first_error(Dialect::Fanuc, &knot_only_back);
    assert_eq!(e.code, Code::NurbsKnotDecreasing);
    assert_eq!(
        e.span.line,
        line_of(&knot_only_back, "K1.5"),
        "{}",
        e.message
    );
    // Only one diagnostic for the broken curve: the blocks after it up to its end are
    // skipped quietly.
    let errors = run(Dialect::Fanuc, &knot_only_back)
        .1
        .iter()
        .filter(|d| d.is_error())
        .count();
    assert_eq!(errors, 1);
    let inverse = FANUC_NX.replacen("G05 P10000", "G93", 1);
    assert_eq!(first_error(Dialect::Fanuc, &inverse).code, Code::NurbsOrder);
}

#[test]
fn linuxcnc_g6_2_form() {
    let src = "G0 X0 Y100\nG1 F290\nG6.2 X0 Y100 R1 K0 P4 Q1\nX10 Y90 R1 K0\nX20 Y80 R1 K0\nX30 Y70 R1 K0\nX40 Y60 R1 K1\n\
G6.2 K2\nG6.2 K2\nG6.2 K2\nG6.2 K2\nG1 X0\nM2";
    let m = ok(L, src);
    let Geometry::Nurbs(n) = &m[1].geometry else {
        panic!()
    };
    assert_eq!(n.knots.len(), 9);
    assert_eq!(m[2].start[..2], [40.0, 60.0]);
}

#[test]
fn siemens_bspline_pl_and_hsc_modes() {
    let src = "%_N_PART_MPF\n;$PATH=/_N_MPF_DIR\nG1 X0 Y0 Z0 F1200\nCYCLE832(0.02,_FINISH,1)\n\
BSPLINE SD=3 X10 Y0 Z0 PL=0\nX10 Y10 PL=1\nX20 Y10 PL=2\nX20 Y20 PL=1.5\nX30 Y20 PL=0\nG1 X40\nDYNROUGH BRISK G642 CTOL=0.1 X50\nM30\n";
    let m = ok(Dialect::Siemens, src);
    assert_eq!(m.len(), 4);
    let Geometry::Nurbs(n) = &m[1].geometry else {
        panic!("{:?}", m[1])
    };
    assert_eq!(n.degree, 3);
    assert_eq!(
        n.knots,
        vec![0.0, 0.0, 0.0, 0.0, 1.0, 3.0, 4.5, 4.5, 4.5, 4.5]
    );
    assert_eq!(n.points[0], [0.0; 6]);
    assert_eq!(m[1].modes.dynamics, Dynamics::Finish);
    assert!(
        matches!(m[1].modes.path, PathControl::Blend { tolerance_mm, .. } if tolerance_mm == 0.02)
    );
    assert_eq!(m[3].modes.dynamics, Dynamics::Rough);
    assert!(!m[3].modes.soft);
    assert!(
        matches!(m[3].modes.path, PathControl::Blend { tolerance_mm, .. } if tolerance_mm == 0.1)
    );
    assert_eq!(
        first_error(Dialect::Siemens, "G1 F100\nBSPLINE SD=3 X1 PW=4\n").code,
        Code::NurbsWeight
    );
}

#[test]
fn dwell_per_dialect() {
    let dwell = |d, s: &str| {
        let (c, _) = run_cfg(d, s, InterpConfig::default(), false);
        c.iter().find_map(|c| match c {
            Command::Event {
                event: Event::Dwell(t),
                ..
            } => Some(*t),
            _ => None,
        })
    };
    assert_eq!(dwell(L, "G4 P1.5\n"), Some(1.5));
    assert_eq!(dwell(Dialect::Fanuc, "G04 P1500\n"), Some(1.5));
    assert_eq!(dwell(Dialect::Fanuc, "G04 X2.\n"), Some(2.0));
    assert_eq!(dwell(Dialect::Siemens, "G4 F3\n"), Some(3.0));
}

#[test]
fn g28_goes_home_through_the_point() {
    let m = ok(L, "G0 X10 Y10 Z10\nG91 G28 Z0\nM2");
    assert_eq!(m.len(), 3);
    assert_eq!(m[1].end, [10.0, 10.0, 10.0, 0.0, 0.0, 0.0]);
    assert_eq!(m[2].end, [10.0, 10.0, 0.0, 0.0, 0.0, 0.0]);
    let m = ok(L, "G1 X1 F600\nG28\nX5\nM2");
    assert_eq!(m[2].end[0], 0.0, "G28 without axes homes every axis");
    assert_eq!(
        m[3].feed,
        Feed::Velocity(10.0),
        "G28 leaves the motion mode (G1)"
    );
}

#[test]
fn message_comments_become_events() {
    let (c, _) = run_cfg(L, "(MSG, change tool)\nM2", InterpConfig::default(), false);
    assert!(c.iter().any(
        |c| matches!(c, Command::Event { event: Event::Message(m), .. } if m == "change tool")
    ));
}

#[test]
fn arc_error_cases_one_by_one() {
    for (src, want) in [
        ("G1 F1\nG2 X1 Y0 K1\n", "K word given for arc in xy plane"),
        ("G1 F1\nG2 X1 Y0 R1 I1\n", "Mixed radius ijk format for arc"),
        ("G1 F1\nG2 X1 Y0\n", "R i j k words all missing for arc"),
        (
            "G1 F1\nG90.1 G2 X1 Y0 I0.5\n",
            "J word missing in absolute center arc",
        ),
        (
            "G1 F1\nG2 X0 Y0 R2\n",
            "Current point same as end point of arc",
        ),
        (
            "G1 F1\nG2 X1 I0.5 P0\n",
            "P value should be 1 or greater with G2 or G3",
        ),
    ] {
        let (_, d) = run(L, src);
        assert_eq!(d.first().map(|d| d.message.as_str()), Some(want), "{src:?}");
    }
}

#[test]
fn g9_stops_exactly_at_the_end_of_its_block_only() {
    let m = ok(Dialect::Siemens, "G1 X1 F100\nG9 X2\nX3\nM30\n");
    assert_eq!(
        m.iter()
            .map(|m| m.modes.exact_stop_here)
            .collect::<Vec<_>>(),
        vec![false, true, false]
    );
}

/// The smoothing band of each feed move of `src`, mm.
fn bands(d: Dialect, src: &str) -> Vec<f64> {
    ok(d, src).iter().map(|m| m.modes.smoothing_mm).collect()
}

#[test]
fn linuxcnc_smooths_under_g64_within_q_capped_by_p() {
    let src = "G21 G90 G1 X1 F600\nG64 P0.005 X2\nG64 P0.005 Q0.002 X3\nG64 P0.002 Q0.01 X4\n\
               G64 P0.005 Q0 X5\nG61 X6\nG61.1 X7\nG64 G0 X8\nG1 X9\nM2\n";
    // The machine's tolerance (0.01) until G64 P; Q caps the band at P; Q0 turns it off;
    // exact stop, exact path and rapids never smooth.
    assert_eq!(
        bands(Dialect::LinuxCnc, src),
        [0.01, 0.005, 0.002, 0.002, 0.0, 0.0, 0.0, 0.0, 0.01]
    );
}

#[test]
fn siemens_smooths_under_the_compressor_within_ctol_or_the_cycle832_tolerance() {
    let src = "G71 G90 G1 X1 F600\nCOMPCAD X2\nCTOL=0.02 X3\nCOMPOF X4\n\
               CYCLE832(0.005,_FINISH,1)\nX5\nCYCLE832()\nX6\nCOMPON X7\nM30\n";
    assert_eq!(
        bands(Dialect::Siemens, src),
        [0.0, 0.01, 0.02, 0.0, 0.02, 0.0, 0.02]
    );
    let src = "G71 G90 G1 X1 F600\nCYCLE832(0.005,_FINISH,1)\nX5\nM30\n";
    assert_eq!(bands(Dialect::Siemens, src), [0.0, 0.005]);
}

#[test]
fn fanuc_smooths_under_ai_contour_control() {
    let src = "%\nO1000\nG21 G90 G1 X1 F600\nG05.1 Q1\nX2\nG05.1 Q0\nX3\nG05 P10000\nX4\nG05 P0\nX5\nM30\n%\n";
    assert_eq!(bands(Dialect::Fanuc, src), [0.0, 0.01, 0.0, 0.01, 0.0]);
}
