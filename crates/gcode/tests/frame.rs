//! LinuxCNC's coordinate-system rotation (G10 L2 R), polar words (@ ^) and the running tool
//! table (G10 L1/L10): the machine coordinates they give, and their errors at the line.

use contour_gcode::command::{Arc, Command, Geometry, Move, Plane};
use contour_gcode::config::{InterpConfig, Tool};
use contour_gcode::{Code, Diagnostic, Dialect, Output, Program, Severity};
use proptest::prelude::*;
use std::fmt::Write;

struct Run {
    moves: Vec<Move>,
    errors: Vec<Diagnostic>,
    warnings: Vec<Diagnostic>,
}

fn run_with(src: &str, config: InterpConfig) -> Run {
    let mut r = Run {
        moves: Vec::new(),
        errors: Vec::new(),
        warnings: Vec::new(),
    };
    for o in Program::new(src.as_bytes(), Dialect::LinuxCnc, config) {
        match o {
            Output::Command(Command::Move(m)) => r.moves.push(m),
            Output::Command(_) => {}
            Output::Diagnostic(d) if d.severity == Severity::Error => r.errors.push(d),
            Output::Diagnostic(d) => r.warnings.push(d),
        }
    }
    r
}

fn run(src: &str) -> Run {
    run_with(src, InterpConfig::default())
}

/// The moves of a program that must give no error.
fn moves(src: &str) -> Vec<Move> {
    let r = run(src);
    assert!(r.errors.is_empty(), "{src}\n{:?}", r.errors);
    r.moves
}

/// The one error of a program: its line, code and message.
fn error(src: &str) -> (u32, Code, String) {
    let r = run(src);
    assert_eq!(r.errors.len(), 1, "{src}\n{:?}", r.errors);
    let e = &r.errors[0];
    (e.span.line, e.code, e.message.clone())
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

fn assert_xy(m: &Move, x: f64, y: f64) {
    assert!(
        close(m.end[0], x) && close(m.end[1], y),
        "end {:?}, expected ({x}, {y})",
        m.end
    );
}

fn arc(m: &Move) -> &Arc {
    match &m.geometry {
        Geometry::Arc(a) => a,
        g => panic!("not an arc: {g:?}"),
    }
}

#[test]
fn rotation_turns_program_xy_about_the_work_origin() {
    let m = moves("G10 L2 P1 X10 Y5 R90\nG0 X1 Y0 Z2\nG1 X1 Y1 F100\nG91 X1\nG90 Z0");
    assert_xy(&m[0], 10.0, 6.0);
    assert!(close(m[0].end[2], 2.0));
    assert_xy(&m[1], 9.0, 6.0);
    // Incremental X runs along the turned X axis: machine -Y.
    assert_xy(&m[2], 9.0, 7.0);
    // A Z move leaves X Y where they are, exactly.
    assert_eq!([m[3].end[0], m[3].end[1]], [m[2].end[0], m[2].end[1]]);
}

#[test]
fn rotation_belongs_to_its_system() {
    let m = moves("G10 L2 P2 R90\nG55 G0 X1 Y0\nG54 G0 X1 Y0\nG55 G0 X0 Y2");
    assert_xy(&m[0], 0.0, 1.0);
    assert_xy(&m[1], 1.0, 0.0);
    assert_xy(&m[2], -2.0, 0.0);
}

#[test]
fn g10_without_r_keeps_the_rotation_and_r0_removes_it() {
    let m = moves("G10 L2 P1 R90\nG10 L2 P1 X5\nG0 X1 Y0\nG10 L2 P0 R0\nG0 X1 Y0");
    assert_xy(&m[0], 5.0, 1.0);
    assert_xy(&m[1], 6.0, 0.0);
}

#[test]
fn g92_shifts_before_the_rotation() {
    // machine = R(program + g92) + work: G92 makes the current point (2, 0) in program terms.
    let m = moves("G10 L2 P1 X10 R90\nG0 X0 Y0\nG92 X2 Y0\nG0 X2 Y0\nG0 X3 Y0");
    assert_xy(&m[0], 10.0, 0.0);
    assert_xy(&m[1], 10.0, 0.0);
    assert_xy(&m[2], 10.0, 1.0);
}

#[test]
fn g10_l20_in_a_rotated_system_gives_the_current_point_the_coordinates() {
    let m = moves("G10 L2 P1 R30\nG0 X3 Y4\nG10 L20 P1 X1\nG0 X1\nG0 X0 Y0");
    let here = m[0].end;
    // The point stays where it is when programmed with its new coordinates.
    assert!(
        close(m[1].end[0], here[0]) && close(m[1].end[1], here[1]),
        "{m:?}"
    );
    // The new origin lies at (-1, -4) from the point in the turned axes.
    let (s, c) = 30f64.to_radians().sin_cos();
    assert_xy(&m[2], here[0] - (c - 4.0 * s), here[1] - (s + 4.0 * c));
    assert!(close(
        (m[2].end[0] - here[0]).hypot(m[2].end[1] - here[1]),
        (1.0f64 + 16.0).sqrt()
    ));
}

#[test]
fn an_xy_arc_turns_with_the_system() {
    let m = moves("G10 L2 P1 X1 R90\nG0 X1 Y0\nG3 X-1 Y0 I-1 J0 F100");
    let a = arc(&m[1]);
    assert_xy(&m[1], 1.0, -1.0);
    assert!(close(a.center[0], 1.0) && close(a.center[1], 0.0), "{a:?}");
    assert_eq!(a.xy_rotation_deg, 0.0);
    assert_eq!(a.axis(), [0.0, 0.0, 1.0]);
    assert!(close(a.start_radius_mm, 1.0) && close(a.end_radius_mm, 1.0));
}

#[test]
fn an_xz_arc_in_a_rotated_system_lies_in_the_turned_plane() {
    let m = moves("G10 L2 P1 R90\nG18 G0 X1 Y0 Z0\nG2 X-1 Z0 I-1 K0 F100");
    let a = arc(&m[1]);
    assert_eq!(a.plane, Plane::Zx);
    assert_eq!(a.xy_rotation_deg, 90.0);
    // Program X is machine Y: the arc runs in the machine's YZ plane about -X... (G2 about -Y
    // turned by 90 degrees is about +X).
    let axis = a.axis();
    assert!(
        close(axis[0], 1.0) && close(axis[1], 0.0) && close(axis[2], 0.0),
        "{axis:?}"
    );
    assert_xy(&m[1], 0.0, -1.0);
    assert!(close(a.center[0], 0.0) && close(a.center[1], 0.0) && close(a.center[2], 0.0));
}

#[test]
fn rotation_errors_at_their_line() {
    assert_eq!(error("G0 X1\nG10 L20 P1 X0 R5").0, 2);
    assert_eq!(error("G10 L20 P1 X0 R5").2, "R not allowed in G10 L20");
    let (line, code, msg) = error("G10 L2 P1 R10\nG0 Z5\nG81 X1 Y1 Z-1 R1 F100");
    assert_eq!((line, code), (3, Code::Unsupported), "{msg}");
    let (line, code, _) = error("G10 L2 P1 R10\nG5.2 X1 Y1 L3 F100");
    assert_eq!((line, code), (2, Code::Unsupported));
    let (line, code, _) = error("G10 L2 P1 R10\nG5 X1 Y1 I0 J1 P0 Q1 F100");
    assert_eq!((line, code), (2, Code::Unsupported));
    // Fanuc's G10 has no rotation.
    let r = Program::new(
        "G10 L2 P1 R10\n".as_bytes(),
        Dialect::Fanuc,
        InterpConfig::default(),
    )
    .filter(|o| matches!(o, Output::Diagnostic(d) if d.code == Code::Unsupported))
    .count();
    assert_eq!(r, 1);
}

#[test]
fn polar_words_place_the_xy_point() {
    let m = moves("G0 @10 ^90\nG0 ^0\nG0 @5\nG91 G0 @-1\nG0 ^90\nG90 G0 @2 ^180 Z1");
    assert_xy(&m[0], 0.0, 10.0);
    assert_xy(&m[1], 10.0, 0.0);
    assert_xy(&m[2], 5.0, 0.0);
    assert_xy(&m[3], 4.0, 0.0);
    // G91 ^ turns about the program origin, not the current point.
    assert_xy(&m[4], 0.0, 4.0);
    assert_xy(&m[5], -2.0, 0.0);
    assert!(close(m[5].end[2], 1.0));
}

#[test]
fn polar_words_follow_units_offsets_and_rotation() {
    let m = moves("G20 G10 L2 P1 X10 R90\nG0 @1 ^0");
    assert_xy(&m[0], 254.0, 25.4);
    let m = moves("G10 L2 P1 X10\nG0 X0 Y0\nG3 @1 ^180 I-0.5 J0 F100");
    // The arc ends at (-1, 0) in program terms from the start at the program origin.
    assert_xy(&m[1], 9.0, 0.0);
    assert!(close(arc(&m[1]).center[0], 9.5));
}

#[test]
fn polar_errors_are_linuxcncs() {
    assert_eq!(
        error("G0 X1 @1").2,
        "Cannot specify X or Y words with polar coordinate"
    );
    assert_eq!(
        error("G0 @1").2,
        "Must specify angle in polar coordinate if at the origin"
    );
    assert_eq!(
        error("G91 G0 @1").2,
        "Incremental motion with polar coordinates is indeterminate when at the origin"
    );
    assert_eq!(
        error("G91 G0 ^1").2,
        "G91 motion with polar coordinates is indeterminate when at the origin"
    );
    assert_eq!(
        error("G53 G0 @1 ^0").2,
        "Cannot use polar coordinates with G53"
    );
    assert_eq!(error("G0 X1\nG81 @1 ^0 Z-1 R1 F10").1, Code::Unsupported);
}

fn tool_config() -> InterpConfig {
    InterpConfig {
        tools: vec![Tool {
            number: 1,
            length_mm: 10.0,
            diameter_mm: 4.0,
        }],
        ..InterpConfig::default()
    }
}

#[test]
fn g10_l1_sets_the_running_tool_table() {
    let src = "G10 L1 P1 Z5 R3\nT1 M6 G43\nG0 X0 Y0 Z0\nG41 D1\nG1 X10 F100\nX20\nG40\nM2";
    let r = run_with(src, tool_config());
    assert!(
        r.errors.is_empty() && r.warnings.is_empty(),
        "{:?}",
        r.errors
    );
    assert!(
        close(r.moves[0].end[2], 5.0),
        "the new length: {:?}",
        r.moves[0]
    );
    // The entry move ends 3 mm to the left of the programmed line (the new radius).
    assert!(close(r.moves[1].end[1], 3.0), "{:?}", r.moves[1]);
}

#[test]
fn g10_l1_changes_the_length_in_use_only_at_the_next_g43() {
    let m = run_with("T1 M6 G43\nG10 L1 P1 Z2\nG0 Z0\nG43\nG0 Z0", tool_config()).moves;
    assert!(close(m[0].end[2], 10.0));
    assert!(close(m[1].end[2], 2.0));
}

#[test]
fn g10_l10_sets_the_length_from_the_current_point() {
    // At machine Z 7 without a length offset, L10 Z2 makes that point Z2 under tool 1.
    let m = run_with("G0 Z7\nG10 L10 P1 Z2\nT1 M6 G43\nG0 Z2", tool_config()).moves;
    assert!(close(m[1].end[2], 7.0), "{m:?}");
}

#[test]
fn g10_l1_errors_leave_the_table_as_it_was() {
    let e = |src: &str| {
        let r = run_with(src, tool_config());
        assert_eq!(r.errors.len(), 1, "{src}: {:?}", r.errors);
        r.errors[0].message.clone()
    };
    assert_eq!(e("G10 L1 P1"), "G10 L1 without offsets has no effect");
    assert_eq!(
        e("G10 L1 P2 R1"),
        "tool 2 is not in the machine's tool table"
    );
    assert_eq!(e("G10 L1 P1 R1 Q1.5"), "Q number in G10 is not an integer");
    assert_eq!(e("G10 L1 P1 R1 Q10"), "Invalid tool orientation");
    assert!(e("G10 L1 P1 X1").contains("only a length"));
    // A block that fails after G10 L1 has no effect: the radius stays 2.
    let src = "G10 L1 P1 R3 M99\nG0 X0 Y0\nG41 D1\nG1 X10 F100\nX20\nG40";
    let r = run_with(src, tool_config());
    assert_eq!(r.errors.len(), 1, "{:?}", r.errors);
    assert!(close(r.moves[1].end[1], 2.0), "{:?}", r.moves[1]);
}

#[test]
fn g10_l1_without_a_machine_tool_table_adds_the_tool() {
    let r = run("G10 L1 P1 R0.5\nT1 M6\nG0 X0 Y0\nG41\nG1 X10 F100\nX20\nG40\nM2");
    assert!(r.errors.is_empty(), "{:?}", r.errors);
    assert_eq!(r.warnings.len(), 1);
    assert!(close(r.moves[1].end[1], 0.5), "{:?}", r.moves[1]);
}

/// A random step: a line to a point, or a centre-format arc in plane G17, G18 or G19, in G90
/// or G91.
#[derive(Debug, Clone)]
enum Step {
    Line {
        to: [i32; 3],
        incremental: bool,
    },
    Arc {
        plane: usize,
        centre: [i32; 2],
        sweep_deg: i32,
        ccw: bool,
        incremental: bool,
    },
}

/// The planes' (first, second) axes and their G codes: G3 turns from first towards second.
const PLANES: [(usize, usize, u8); 3] = [(0, 1, 17), (2, 0, 18), (1, 2, 19)];

fn step() -> impl Strategy<Value = Step> {
    let point = prop::array::uniform3(-400i32..400);
    let arc = (
        0usize..3,
        prop::array::uniform2(-200i32..200),
        10i32..350,
        any::<bool>(),
        any::<bool>(),
    );
    prop_oneof![
        (point, any::<bool>()).prop_map(|(to, incremental)| Step::Line { to, incremental }),
        arc.prop_map(|(plane, centre, sweep_deg, ccw, incremental)| Step::Arc {
            plane,
            centre,
            sweep_deg,
            ccw,
            incremental
        }),
    ]
}

/// The program text (quarter millimetres and 1e-4 mm arc ends, tracked as written).
fn program(steps: &[Step]) -> String {
    let mut s = String::from("G0 X1 Y2 Z3\nF600\n");
    let mut at = [1.0f64, 2.0, 3.0];
    let round = |v: f64| (v * 1e4).round() / 1e4;
    for st in steps {
        match st {
            Step::Line { to, incremental } => {
                let to = to.map(|v| f64::from(v) / 4.0);
                if *incremental {
                    let d: Vec<f64> = (0..3).map(|i| round(to[i] - at[i])).collect();
                    writeln!(s, "G91 G1 X{} Y{} Z{}", d[0], d[1], d[2]).unwrap();
                    for i in 0..3 {
                        at[i] += d[i];
                    }
                } else {
                    writeln!(s, "G90 G1 X{} Y{} Z{}", to[0], to[1], to[2]).unwrap();
                    at = to;
                }
            }
            Step::Arc {
                plane,
                centre,
                sweep_deg,
                ccw,
                incremental,
            } => {
                let (p, q, code) = PLANES[*plane];
                let off = centre.map(|v| f64::from(v) / 4.0);
                if off[0].hypot(off[1]) < 1.0 {
                    continue;
                }
                let c = [at[p] + off[0], at[q] + off[1]];
                let turn = f64::from(*sweep_deg).to_radians() * if *ccw { 1.0 } else { -1.0 };
                let (sn, cs) = turn.sin_cos();
                let (rp, rq) = (at[p] - c[0], at[q] - c[1]);
                let mut end = at;
                end[p] = round(c[0] + rp * cs - rq * sn);
                end[q] = round(c[1] + rp * sn + rq * cs);
                let g = if *ccw { 3 } else { 2 };
                let (lp, lq) = (b"XYZ"[p] as char, b"XYZ"[q] as char);
                let (op, oq) = (b"IJK"[p] as char, b"IJK"[q] as char);
                let (mode, wp, wq) = if *incremental {
                    (91, round(end[p] - at[p]), round(end[q] - at[q]))
                } else {
                    (90, end[p], end[q])
                };
                let (ip, iq) = (off[0], off[1]);
                writeln!(
                    s,
                    "G{code} G{mode} G{g} {lp}{wp} {lq}{wq} {op}{ip} {oq}{iq}"
                )
                .unwrap();
                if *incremental {
                    at[p] += wp;
                    at[q] += wq;
                } else {
                    at = end;
                }
            }
        }
    }
    s
}

fn turned(p: [f64; 6], origin: [f64; 2], deg: f64) -> [f64; 3] {
    let (s, c) = deg.to_radians().sin_cos();
    [
        origin[0] + p[0] * c - p[1] * s,
        origin[1] + p[0] * s + p[1] * c,
        p[2],
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    /// A program in a rotated system makes the moves of the same program unrotated, turned
    /// about the work origin: ends, starts, arc centres and axes (G18, G19 arcs turn out of
    /// their plane) within 1e-9 mm, radii equal.
    #[test]
    fn a_rotated_program_makes_the_turned_moves(
        steps in prop::collection::vec(step(), 1..12),
        deg in -360.0f64..360.0,
        origin in prop::array::uniform2(-50i32..50),
    ) {
        let body = program(&steps);
        let plain = moves(&body);
        let head = format!("G10 L2 P1 X{} Y{} R{deg}\n", origin[0], origin[1]);
        let rotated = moves(&format!("{head}{body}"));
        prop_assert_eq!(plain.len(), rotated.len());
        let o = origin.map(f64::from);
        let near = |a: [f64; 3], b: &[f64; 6]| (0..3).all(|i| (a[i] - b[i]).abs() < 1e-9);
        for (k, (p, r)) in plain.iter().zip(&rotated).enumerate() {
            prop_assert!(near(turned(p.end, o, deg), &r.end), "{:?} / {:?}", p.end, r.end);
            // The first move starts where the machine stands, in both.
            prop_assert!(k == 0 || near(turned(p.start, o, deg), &r.start));
            match (&p.geometry, &r.geometry) {
                (Geometry::Line, Geometry::Line) => {}
                (Geometry::Arc(pa), Geometry::Arc(ra)) => {
                    prop_assert!(near(turned(pa.center, o, deg), &ra.center));
                    prop_assert!((pa.start_radius_mm - ra.start_radius_mm).abs() < 1e-9);
                    prop_assert!((pa.end_radius_mm - ra.end_radius_mm).abs() < 1e-9);
                    prop_assert_eq!(pa.clockwise, ra.clockwise);
                    let (pn, rn) = (pa.axis(), ra.axis());
                    let axis = |v: [f64; 3]| [v[0], v[1], v[2], 0.0, 0.0, 0.0];
                    prop_assert!(near(turned(axis(pn), [0.0; 2], deg), &axis(rn)));
                    prop_assert_eq!(pa.extra_turns, ra.extra_turns);
                }
                (a, b) => prop_assert!(false, "{:?} became {:?}", a, b),
            }
        }
    }
}

#[test]
fn g7_reads_x_words_as_diameters_from_its_block() {
    let m = moves(
        "G7 G0 X10 Z1\nG0 X4\nG91 G0 X2\nG8 G90 G0 X10\nG7 G18 G0 X0 Z0\nG2 X4 Z0 I1 K0 F100",
    );
    let x: Vec<f64> = m.iter().map(|m| m.end[0]).collect();
    assert_eq!(x, [5.0, 2.0, 3.0, 10.0, 0.0, 2.0]);
    // I stays a radius: the centre sits at X 1, on the circle through both ends.
    let a = arc(&m[5]);
    assert_eq!(a.center[0], 1.0);
    assert_eq!((a.start_radius_mm, a.end_radius_mm), (1.0, 1.0));
}
