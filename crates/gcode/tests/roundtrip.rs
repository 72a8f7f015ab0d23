//! Proptest: a random program printed as text in several styles parses back to the same moves,
//! bit for bit, and every straight move ends exactly where the program model says.

use contour_gcode::command::{Command, Geometry, Move};
use contour_gcode::config::InterpConfig;
use contour_gcode::{Dialect, Output, Program};
use proptest::prelude::*;

#[derive(Debug, Clone)]
enum Op {
    Rapid([f64; 3]),
    Line([f64; 3], f64),
    /// Arc in a plane to an end point, centre at the middle of the in-plane chord.
    Arc {
        plane: u8,
        cw: bool,
        end: [f64; 3],
        turns: u32,
    },
    Units(bool),
}

fn coord() -> impl Strategy<Value = f64> {
    // CAM-like values: up to 4 decimals, within ±1000.
    (-10_000_000i64..10_000_000).prop_map(|v| v as f64 / 10_000.0)
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        [coord(), coord(), coord()].prop_map(Op::Rapid),
        ([coord(), coord(), coord()], 1u32..20_000).prop_map(|(p, f)| Op::Line(p, f as f64)),
        (0u8..3, any::<bool>(), [coord(), coord(), coord()], 1u32..3).prop_map(
            |(plane, cw, end, turns)| Op::Arc {
                plane,
                cw,
                end,
                turns
            }
        ),
        any::<bool>().prop_map(Op::Units),
    ]
}

/// Text styles of one program.
#[derive(Debug, Clone, Copy)]
enum Style {
    Plain,
    /// Lower case, no blanks, leading zeros in codes, N numbers, comments.
    Compact,
    /// RS274 blanks inside words and numbers (LinuxCNC only).
    Spaced,
}

fn num(v: f64, style: Style) -> String {
    let s = format!("{v}");
    match style {
        Style::Spaced => s
            .chars()
            .map(|c| format!("{c} "))
            .collect::<String>()
            .trim_end()
            .to_string(),
        _ => s,
    }
}

fn print(ops: &[Op], style: Style) -> String {
    let mut out = String::from("G17 G21 G90 G94 F1000\n");
    let mut pos = [0.0f64; 3];
    for (n, op) in ops.iter().enumerate() {
        let (g, words) = match op {
            Op::Rapid(p) => {
                pos = *p;
                (
                    "G0",
                    format!(
                        "X{} Y{} Z{}",
                        num(p[0], style),
                        num(p[1], style),
                        num(p[2], style)
                    ),
                )
            }
            Op::Line(p, f) => {
                pos = *p;
                let f = num(*f, style);
                (
                    "G1",
                    format!(
                        "X{} Y{} Z{} F{f}",
                        num(p[0], style),
                        num(p[1], style),
                        num(p[2], style)
                    ),
                )
            }
            Op::Arc {
                plane,
                cw,
                end,
                turns,
            } => {
                let (a, b, letters, offs, pl) = match plane {
                    0 => (0, 1, ['X', 'Y', 'Z'], ['I', 'J'], "G17"),
                    1 => (2, 0, ['Z', 'X', 'Y'], ['K', 'I'], "G18"),
                    _ => (1, 2, ['Y', 'Z', 'X'], ['J', 'K'], "G19"),
                };
                let ca = (end[a] - pos[a]) / 2.0;
                let cb = (end[b] - pos[b]) / 2.0;
                let axial = 3 - a - b;
                let text = format!(
                    "{pl} {} {}{} {}{} {}{} {}{} {}{} P{turns}",
                    if *cw { "G2" } else { "G3" },
                    letters[0],
                    num(end[a], style),
                    letters[1],
                    num(end[b], style),
                    letters[2],
                    num(end[axial], style),
                    offs[0],
                    num(ca, style),
                    offs[1],
                    num(cb, style),
                );
                pos = *end;
                ("", text)
            }
            Op::Units(inch) => (if *inch { "G20" } else { "G21" }, String::new()),
        };
        let line = match style {
            Style::Compact => format!(
                "N{n}{}{}(step {n})",
                g.replace('G', "G0"),
                words.replace(' ', "")
            )
            .to_lowercase(),
            _ => format!("{g} {words}"),
        };
        out.push_str(&line);
        out.push('\n');
    }
    out.push_str("M2\n");
    out
}

fn moves(text: &str, dialect: Dialect) -> Vec<Move> {
    let fast = moves_with(text, dialect, true);
    assert_eq!(
        fast,
        moves_with(text, dialect, false),
        "fast and general paths differ\n{text}"
    );
    fast
}

/// The moves with their smoothing band cleared.
fn unsmoothed(mut moves: Vec<Move>) -> Vec<Move> {
    for m in &mut moves {
        m.modes.smoothing_mm = 0.0;
    }
    moves
}

fn moves_with(text: &str, dialect: Dialect, fast: bool) -> Vec<Move> {
    let mut v = Vec::new();
    for o in Program::new(text.as_bytes(), dialect, InterpConfig::default()).fast_path(fast) {
        match o {
            Output::Command(Command::Move(m)) => v.push(m),
            Output::Command(_) => {}
            Output::Diagnostic(d) => {
                // A half circle whose chord vanishes in the plane is rightly rejected; rounding
                // of the printed centre may also trip the radius check on tiny arcs.
                assert!(
                    d.message.contains("Zero-radius arc") || d.message.starts_with("Radius to end"),
                    "{d}\n{text}"
                );
            }
        }
    }
    v
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn styles_give_identical_moves(ops in prop::collection::vec(op(), 1..40)) {
        let plain = moves(&print(&ops, Style::Plain), Dialect::LinuxCnc);
        prop_assert_eq!(&plain, &moves(&print(&ops, Style::Compact), Dialect::LinuxCnc));
        prop_assert_eq!(&plain, &moves(&print(&ops, Style::Spaced), Dialect::LinuxCnc));
        // Each dialect selects smoothing by its own rule (LinuxCNC under G64, Fanuc and
        // Siemens only when programmed); everything else is the same.
        let plain = unsmoothed(plain);
        prop_assert_eq!(&plain, &moves(&print(&ops, Style::Plain), Dialect::Fanuc));
        prop_assert_eq!(&plain, &moves(&print(&ops, Style::Plain), Dialect::Siemens));
    }

    #[test]
    fn straight_moves_end_exactly_where_programmed(ops in prop::collection::vec(op(), 1..40)) {
        let got = moves(&print(&ops, Style::Plain), Dialect::LinuxCnc);
        let mut inch = false;
        let mut it = got.iter().peekable();
        for op in &ops {
            match op {
                Op::Units(i) => inch = *i,
                Op::Rapid(p) | Op::Line(p, _) => {
                    let m = it.next().expect("a move per straight op");
                    prop_assert_eq!(&m.geometry, &Geometry::Line);
                    let s = if inch { 25.4 } else { 1.0 };
                    for (got, want) in m.end.iter().zip(p) {
                        prop_assert_eq!(got.to_bits(), (want * s).to_bits());
                    }
                }
                Op::Arc { .. } => {
                    // One move unless the arc was rejected.
                    if it.peek().is_some_and(|m| matches!(m.geometry, Geometry::Arc(_))) {
                        it.next();
                    }
                }
            }
        }
        prop_assert!(it.next().is_none());
    }
}
