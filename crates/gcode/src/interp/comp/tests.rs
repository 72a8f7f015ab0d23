//! Cutter radius compensation: each rule and each error at its line.

use crate::command::{Command, Event, Feed, Geometry, Move};
use crate::config::{InterpConfig, Tool};
use crate::diag::{Code, Diagnostic};
use crate::dialect::Dialect;
use crate::program::{Output, Program};
use std::string::String;
use std::vec::Vec;

/// A machine with tool 1 (diameter 2 mm) and tool 2 (diameter 6 mm).
fn config() -> InterpConfig {
    let tool = |number, diameter_mm| Tool {
        number,
        length_mm: 0.0,
        diameter_mm,
    };
    InterpConfig {
        tools: std::vec![tool(1, 2.0), tool(2, 6.0)],
        ..InterpConfig::default()
    }
}

fn run(src: &str) -> (Vec<Command>, Vec<Diagnostic>) {
    let mut cmds = Vec::new();
    let mut diags = Vec::new();
    for o in Program::new(src.as_bytes(), Dialect::LinuxCnc, config()) {
        match o {
            Output::Command(c) => cmds.push(c),
            Output::Diagnostic(d) if d.code != Code::ProgramEnd => diags.push(d),
            Output::Diagnostic(_) => {}
        }
    }
    (cmds, diags)
}

fn moves(cmds: &[Command]) -> Vec<Move> {
    cmds.iter()
        .filter_map(|c| match c {
            Command::Move(m) => Some(m.clone()),
            _ => None,
        })
        .collect()
}

/// The moves of a program that must be clean.
fn ok(src: &str) -> Vec<Move> {
    let (cmds, diags) = run(src);
    assert!(diags.is_empty(), "{diags:?}");
    let m = moves(&cmds);
    for w in m.windows(2) {
        assert_eq!(
            w[0].end, w[1].start,
            "moves do not chain at line {}",
            w[1].line
        );
    }
    m
}

/// The first error: its line and message.
fn error(src: &str) -> (u32, String) {
    let (_, diags) = run(src);
    let d = diags
        .into_iter()
        .find(Diagnostic::is_error)
        .expect("an error");
    assert_eq!(d.code, Code::CutterComp, "{d}");
    (d.span.line, d.message)
}

fn close(a: [f64; 2], m: &[f64; 6]) -> bool {
    (a[0] - m[0]).abs() < 1e-9 && (a[1] - m[1]).abs() < 1e-9
}

fn assert_at(what: &str, m: &[f64; 6], xy: [f64; 2]) {
    assert!(close(xy, m), "{what}: {m:?}, expected {xy:?}");
}

/// A 10 mm square, counter-clockwise from the origin, entered from (-5, -5).
const SQUARE: &str = "G0 X-5 Y-5\n{side} D1\nG1 X0 Y0 F600\nX10\nY10\nX0\nY0\nG40 G1 X-5 Y-5\nM2\n";

#[test]
fn outside_corners_are_arcs_round_the_programmed_corner() {
    let m = ok(&SQUARE.replace("{side}", "G42"));
    // Rapid, entry, three sides with an arc before each of the next three, the last side,
    // exit.
    assert_eq!(m.len(), 10, "{m:#?}");
    let h = 1.0 - 2f64.sqrt();
    // The entry ends where the offsets of the entry and of the first side cross.
    assert_at("entry", &m[1].start, [-5.0, -5.0]);
    assert_at("entry end", &m[1].end, [-h, -1.0]);
    assert_at("side 1", &m[2].end, [10.0, -1.0]);
    let Geometry::Arc(a) = &m[3].geometry else {
        panic!("no corner arc: {:?}", m[3]);
    };
    assert!(!a.clockwise && (a.center[0] - 10.0).abs() < 1e-12 && a.center[1].abs() < 1e-12);
    assert_eq!(m[3].line, 5, "the arc carries the next move's line");
    assert_at("corner", &m[3].end, [11.0, 0.0]);
    assert_at("side 2", &m[4].end, [11.0, 10.0]);
    assert_at("corner", &m[5].end, [10.0, 11.0]);
    assert_at("side 3", &m[6].end, [0.0, 11.0]);
    assert_at("corner", &m[7].end, [-1.0, 10.0]);
    // G40 lets the last side end perpendicular to it; the exit goes back to the programmed point.
    assert_at("side 4", &m[8].end, [-1.0, 0.0]);
    assert_at("exit", &m[9].end, [-5.0, -5.0]);
    assert!(m[9].programmed.is_some());
    let p = m[4].programmed.as_ref().expect("programmed");
    assert_eq!(
        (p.start[0], p.start[1], p.end[0], p.end[1]),
        (10.0, 0.0, 10.0, 10.0)
    );
}

#[test]
fn inside_corners_are_trimmed() {
    let m = ok(&SQUARE.replace("{side}", "G41"));
    // Rapid, entry, the arc round the outside corner from the entry into side 1, four
    // sides, exit.
    assert_eq!(m.len(), 8, "{m:#?}");
    let h = core::f64::consts::FRAC_1_SQRT_2;
    assert_at("entry", &m[1].end, [-h, h]);
    assert!(matches!(m[2].geometry, Geometry::Arc(_)));
    assert!(m[3..].iter().all(|m| m.geometry == Geometry::Line));
    assert_at("side 1", &m[3].start, [0.0, 1.0]);
    assert_at("side 1", &m[3].end, [9.0, 1.0]);
    assert_at("side 2", &m[4].end, [9.0, 9.0]);
    assert_at("side 3", &m[5].end, [1.0, 9.0]);
    // The last side ends perpendicular: no corner follows it.
    assert_at("side 4", &m[6].end, [1.0, 0.0]);
}

#[test]
fn line_arc_corners_follow_the_arc_direction() {
    // A slot: two sides and two half circles, outside (G42 going counter-clockwise).
    let src = "G0 X0 Y-10\nG42 D1\nG1 Y0 F600\nX10\nG3 X10 Y10 I0 J5\nG1 X0\nG3 X0 Y0 I0 J-5\nG40 G1 X0 Y-10\n";
    let m = ok(src);
    let arcs: Vec<_> = m
        .iter()
        .filter_map(|m| match &m.geometry {
            Geometry::Arc(a) => Some((a, m)),
            _ => None,
        })
        .collect();
    // The two programmed half circles, offset outwards by 1 mm; tangent joints need no arc.
    assert_eq!(arcs.len(), 2, "{m:#?}");
    for (a, mv) in &arcs {
        assert!((a.start_radius_mm - 6.0).abs() < 1e-9, "{a:?}");
        assert!((a.end_radius_mm - 6.0).abs() < 1e-9, "{a:?}");
        assert!(!a.clockwise);
        assert!(mv.programmed.is_some());
    }
    assert_at("first arc", &arcs[0].1.start, [10.0, -1.0]);
    assert_at("first arc", &arcs[0].1.end, [10.0, 11.0]);
    // Inside the same slot (G41): arcs of radius 4.
    let m = ok(&src.replace("G42", "G41"));
    let radii: Vec<f64> = m
        .iter()
        .filter_map(|m| match &m.geometry {
            Geometry::Arc(a) if m.line == 5 || m.line == 7 => Some(a.end_radius_mm),
            _ => None,
        })
        .collect();
    assert_eq!(radii.len(), 2);
    assert!(radii.iter().all(|r| (r - 4.0).abs() < 1e-9), "{radii:?}");
}

#[test]
fn arc_to_arc_inside_corner_is_where_the_offset_circles_cross() {
    // Two arcs meeting in a cusp pointing into the material of the tool's side.
    let src =
        "G0 X-10 Y-5\nG41 D1\nG1 X-10 Y0 F600\nG2 X0 Y0 I5 J0\nG2 X10 Y0 I5 J0\nG40 G1 X10 Y-5\n";
    let m = ok(src);
    // Entry, the two arcs joined where their offset circles (radius 6 round (-5,0), (5,0))
    // cross: (0, sqrt(11)), exit.
    let joint = m.iter().position(|m| m.line == 5).expect("second arc");
    assert_at("joint", &m[joint].start, [0.0, 11f64.sqrt()]);
    assert_at("joint", &m[joint - 1].end, [0.0, 11f64.sqrt()]);
}

#[test]
fn z_only_moves_and_events_wait_behind_the_pending_move() {
    let src = "G0 X-5 Y-5\nG41 D1\nG1 X0 Y0 F600\nX10\nM8\nG1 Z-1\nY10\nG40 G1 X20 Y20\n";
    let (cmds, diags) = run(src);
    assert!(diags.is_empty(), "{diags:?}");
    // Order: rapid, entry, the arc into side 1, side 1 (trimmed at the inside corner), M8,
    // the Z move, side 2, exit.
    let kinds: Vec<String> = cmds
        .iter()
        .map(|c| match c {
            Command::Move(m) => std::format!("move {}", m.line),
            Command::Event { event, line, .. } => std::format!("{event:?} {line}"),
        })
        .collect();
    assert_eq!(
        kinds,
        [
            "move 1",
            "move 3",
            "move 4",
            "move 4",
            "Coolant { mist: false, flood: true } 5",
            "move 6",
            "move 7",
            "move 8"
        ]
    );
    let m = moves(&cmds);
    assert_at("side 1 trimmed", &m[3].end, [9.0, 1.0]);
    assert_at("Z move at the trimmed point", &m[4].start, [9.0, 1.0]);
    assert_at("Z move at the trimmed point", &m[4].end, [9.0, 1.0]);
    assert_eq!(m[4].end[2], -1.0);
    assert_eq!(m[5].start[2], -1.0);
}

#[test]
fn streaming_holds_one_move_back() {
    let mut interp = crate::Interpreter::new(Dialect::LinuxCnc, config());
    let parser = crate::parse::LineParser::new(Dialect::LinuxCnc);
    let mut block = crate::block::Block::default();
    let lines = ["G0 X-5 Y-5", "G41 D1", "G1 X0 Y0 F600", "X10", "Y10", "X0"];
    let mut given = Vec::new();
    for (i, text) in lines.iter().enumerate() {
        parser.parse(text.as_bytes(), &mut block).unwrap();
        block.line = i as u32 + 1;
        interp.execute(&block, &mut Vec::new()).unwrap();
        let mut n = 0;
        while interp.pop_command().is_some() {
            n += 1;
        }
        given.push(n);
    }
    // The rapid goes out at once; each offset move when the next arrives (with the arc
    // round the corner between them).
    assert_eq!(given, [1, 0, 0, 2, 1, 1]);
    interp.finish(6).unwrap();
    assert!(interp.pop_command().is_some());
}

#[test]
fn a_rejected_block_leaves_the_pending_move_as_it_was() {
    let good = "G0 X-5 Y-5\nG41 D1\nG1 X0 Y0 F600\nX10\nY10\nG40 G1 X20 Y20\n";
    let bad = "G0 X-5 Y-5\nG41 D1\nG1 X0 Y0 F600\nX10\nG19\nY10\nG40 G1 X20 Y20\n";
    let (cmds, diags) = run(bad);
    assert_eq!(diags.len(), 1);
    assert_eq!(diags[0].span.line, 5);
    let lines_moved: Vec<Move> = moves(&cmds)
        .into_iter()
        .map(|mut m| {
            m.line -= u32::from(m.line > 5);
            m
        })
        .collect();
    assert_eq!(lines_moved, ok(good));
}

#[test]
fn zero_radius_and_direct_diameters() {
    // D0 (no tool) keeps the path; G41.1 D gives the diameter, in the program's units.
    let plain = ok("G1 X10 F600\nY10\n");
    let d0 = ok("G41 D0\nG1 X10 F600\nY10\nG40\n");
    assert_eq!(
        d0.iter().map(|m| m.end).collect::<Vec<_>>(),
        plain.iter().map(|m| m.end).collect::<Vec<_>>()
    );
    let m = ok("G0 X-5\nG41.1 D2\nG1 X0 F600\nX10\nG40\n");
    assert_at("G41.1 D2", &m[2].end, [10.0, 1.0]);
    let m = ok("G20\nG0 X-5\nG42.1 D0.1\nG1 X0 F600\nX10\nG40\n");
    assert_at("inch D", &m[2].end, [254.0, -1.27]);
    // A negative diameter puts the tool on the other side.
    let m = ok("G0 X-5\nG41.1 D-2\nG1 X0 F600\nX10\nG40\n");
    assert_at("negative D", &m[2].end, [10.0, -1.0]);
    // Without D: the tool in the spindle (T2 M6: 6 mm).
    let m = ok("T2 M6\nG0 X-5\nG41\nG1 X0 F600\nX10\nG40\n");
    assert_at("tool in spindle", &m[2].end, [10.0, 3.0]);
}

#[test]
fn xz_plane_offsets_in_z_and_x() {
    // G18: the plane is (Z, X); left of travel along +Z is +X... seen from +Y.
    let m = ok("G18\nG0 Z-5\nG41 D1\nG1 Z0 F600\nZ10\nG40\n");
    assert_eq!(m[2].end[2], 10.0);
    assert!((m[2].end[0] - 1.0).abs() < 1e-12, "{:?}", m[2].end);
    assert_eq!(m[2].end[1], 0.0);
}

#[test]
fn rapids_go_round_outside_corners_in_a_straight_line() {
    let m = ok("G0 X-5 Y-5\nG42 D1\nG0 X0 Y0\nX10\nY10\nG40\n");
    assert!(
        m.iter()
            .all(|m| m.geometry == Geometry::Line && m.feed == Feed::Rapid)
    );
    assert_at("corner", &m[3].end, [11.0, 0.0]);
}

#[test]
fn inverse_time_becomes_the_programmed_speed() {
    let m = ok("G0 X-5 Y-5\nG42 D1\nG93\nG1 X0 Y0 F1\nX10 F2\nY10 F2\nG94\nG40 G1 X20 Y20 F600\n");
    // 10 mm in 0.5 min: 20 mm/min on the offset side and on the arc before the next side.
    assert_eq!(m[2].feed, Feed::Velocity(10.0 / 30.0));
    assert_eq!(m[3].feed, Feed::Velocity(10.0 / 30.0));
}

#[test]
fn stops_let_the_pending_move_go_out_and_end_compensation() {
    let (cmds, diags) = run("G0 X-5 Y-5\nG41 D1\nG1 X0 Y0 F600\nX10\nM2\n");
    assert!(diags.is_empty(), "{diags:?}");
    let m = moves(&cmds);
    assert_at("flushed at M2", &m[3].end, [10.0, 1.0]);
    assert!(matches!(
        cmds.last(),
        Some(Command::Event {
            event: Event::End,
            ..
        })
    ));
    // At the end of the input without M2.
    let m = ok("G0 X-5 Y-5\nG41 D1\nG1 X0 Y0 F600\nX10\n");
    assert_at("flushed at the end", &m[3].end, [10.0, 1.0]);
    // After M0 the move before a corner went out: an inside corner cannot be trimmed.
    let src = "G0 X-5 Y-5\nG41 D1\nG1 X0 Y0 F600\nX10\nM0\nY10\n";
    assert_eq!(error(src).0, 6);
}

#[test]
fn each_error_is_at_its_line() {
    let cases: &[(&str, u32, &str)] = &[
        (
            "G41 D1\nG42 D1\n",
            2,
            "Cannot turn cutter radius comp on when on",
        ),
        ("G19\nG41 D1\n", 2, "allowed only in XY, XZ planes"),
        ("G41 D1\nG18\n", 2, "Cannot change planes"),
        ("G41 D1\nG17\nG0 X-5\n", 0, ""),
        ("G41 D7\n", 1, "tool 7 is not in the machine's tool table"),
        ("G41 D-1\n", 1, "Negative D word"),
        ("G41 D1.5\n", 1, "G41 requires D word to be a whole number"),
        ("G41.1\n", 1, "G41.1 with no D word"),
        (
            "G41.1 D1 L2\n",
            1,
            "G41.1 with L word, but plane is not G18",
        ),
        (
            "G41 D1\nG1 X0.5 F600\n",
            2,
            "entry move is not greater than the tool radius",
        ),
        (
            "G41 D1\nG1 Z-1 F600\n",
            2,
            "entry move is not greater than the tool radius",
        ),
        (
            "G41 D1\nG3 X1 I0.5 F600\n",
            2,
            "entry arc is not greater than the tool radius",
        ),
        ("G41 D1\nG53 G0 X0\n", 2, "G53"),
        ("G41 D1\nG28\n", 2, "G28 or G30"),
        ("G41 D1\nG92 X0\n", 2, "axis offsets"),
        ("G41 D1\nG55\n", 2, "coordinate systems"),
        ("G41 D1\nG10 L2 P0 X1\n", 2, "active coordinate system"),
        ("G41 D1\nG61\n", 2, "control mode"),
        ("G41 D1\nG98\n", 2, "retract mode"),
        ("G41 D1\nT2 M6\n", 2, "Cannot change tools"),
        ("G41 D1\nM48\n", 2, "overrides"),
        ("G41 D1\nG5.2 X1 Y1 P1\n", 2, "splines or NURBS"),
        (
            "G0 X-5\nG41 D1\nG1 X0 F600\nX10\nG40\nG2 X15 I2.5\n",
            6,
            "must be straight, not an arc",
        ),
        (
            "G0 X-5\nG41 D2\nG1 X0 F600\nX10\nG3 X10 Y2 I0 J1\n",
            5,
            "Tool radius not less than arc radius with comp",
        ),
        (
            "G0 X0 Y0\nG41.1 D.25\nG1 X1 F1\nX2\nY.1\nX1\nG40\nX2\n",
            5,
            "Straight feed in concave corner cannot be reached by the tool without gouging",
        ),
        (
            "G0 X-5\nG41 D1\nG1 X0 F600\nX10\nX0 Y0.8\n",
            5,
            "Straight feed in concave corner cannot be reached by the tool without gouging",
        ),
        (
            "G0 X-5\nG41 D1\nG0 X0\nX10\nX0 Y0.8\n",
            5,
            "Straight traverse in concave corner cannot be reached by the tool without gouging",
        ),
        (
            "G0 X-10 Y-5\nG41 D1\nG1 X-10 Y0 F600\nG2 X0 Y0 I5 J0\nG3 X1.5 Y0 I0.75 J0\n",
            5,
            "Tool radius not less than arc radius with comp",
        ),
    ];
    for &(src, line, msg) in cases {
        if line == 0 {
            let (_, diags) = run(src);
            assert!(diags.is_empty(), "{src}: {diags:?}");
            continue;
        }
        let (_, diags) = run(src);
        let d = diags.iter().find(|d| d.is_error()).expect(src);
        let (at, text) = (d.span.line, &d.message);
        assert_eq!(d.code, Code::CutterComp, "{src}: {text}");
        assert_eq!(at, line, "{src}: {text}");
        assert!(text.contains(msg), "{src}: {text}");
    }
}

#[test]
fn fast_path_and_general_path_agree_under_compensation() {
    let src = SQUARE.replace("{side}", "G42");
    let fast: Vec<Output> = Program::new(src.as_bytes(), Dialect::LinuxCnc, config()).collect();
    let slow: Vec<Output> = Program::new(src.as_bytes(), Dialect::LinuxCnc, config())
        .fast_path(false)
        .collect();
    assert_eq!(fast, slow);
}

#[test]
fn line_into_an_arc_bending_away_is_trimmed_on_its_offset_circle() {
    // Left of travel, outside a clockwise arc that starts turning left: an inside corner.
    let h = 5.0 * core::f64::consts::FRAC_1_SQRT_2;
    let src = std::format!(
        "G0 X-5\nG41 D1\nG1 X0 F600\nX10\nG2 X{:?} Y0 I{h:?} J{:?}\nG40 G1 X30\n",
        10.0 + 2.0 * h,
        -h
    );
    let m = ok(&src);
    let arc = m.iter().find(|m| m.line == 5).expect("the arc");
    let Geometry::Arc(a) = &arc.geometry else {
        panic!("{arc:?}");
    };
    // The offset line y = 1 meets the offset circle (radius 6) before the corner.
    let at = arc.start;
    assert!((at[1] - 1.0).abs() < 1e-12 && at[0] < 10.0, "{at:?}");
    let r = libm::hypot(at[0] - a.center[0], at[1] - a.center[1]);
    assert!((r - 6.0).abs() < 1e-9, "{r}");
    assert!((a.start_radius_mm - 6.0).abs() < 1e-9);
}
