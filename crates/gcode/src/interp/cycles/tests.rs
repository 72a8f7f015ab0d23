//! Canned cycles: the moves of every cycle, planes, distance modes, repeats, sticky words,
//! the Fanuc forms and the lazy expansion.

use crate::command::{Command, Event, Feed, Move, PathControl, SpindleDir};
use crate::config::InterpConfig;
use crate::diag::{Code, Diagnostic};
use crate::dialect::Dialect;
use crate::program::{Output, Program};
use std::string::String;
use std::vec::Vec;

pub(super) const L: Dialect = Dialect::LinuxCnc;

/// Commands and diagnostics of `src` (the missing-program-end warning left out).
pub(super) fn run(d: Dialect, src: &str) -> (Vec<Command>, Vec<Diagnostic>) {
    let mut cmds = Vec::new();
    let mut diags = Vec::new();
    for o in Program::new(src.as_bytes(), d, InterpConfig::default()) {
        match o {
            Output::Command(c) => cmds.push(c),
            Output::Diagnostic(x) if x.code != Code::ProgramEnd => diags.push(x),
            Output::Diagnostic(_) => {}
        }
    }
    (cmds, diags)
}

/// The commands of a program that must run without diagnostics.
pub(super) fn ok(d: Dialect, src: &str) -> Vec<Command> {
    let (c, diags) = run(d, src);
    assert!(diags.is_empty(), "{diags:?}");
    c
}

pub(super) fn moves(c: &[Command]) -> Vec<Move> {
    c.iter()
        .filter_map(|c| match c {
            Command::Move(m) => Some(m.clone()),
            _ => None,
        })
        .collect()
}

/// The moves of `line` as `(end X, Y, Z, rapid)`.
pub(super) fn ends(c: &[Command], line: u32) -> Vec<(f64, f64, f64, bool)> {
    moves(c)
        .iter()
        .filter(|m| m.line == line)
        .map(|m| (m.end[0], m.end[1], m.end[2], m.feed == Feed::Rapid))
        .collect()
}

/// The events of `line`.
pub(super) fn events(c: &[Command], line: u32) -> Vec<Event> {
    c.iter()
        .filter_map(|c| match c {
            Command::Event { line: l, event, .. } if *l == line => Some(event.clone()),
            _ => None,
        })
        .collect()
}

const START: &str = "G21 G90 G17 F600 S1000 M3\nG0 X0 Y0 Z10\n";

fn prog(body: &str) -> String {
    let mut s = String::from(START);
    s.push_str(body);
    s.push_str("\nM2\n");
    s
}

const R: bool = true;
const F: bool = false;

#[test]
fn g81_drills_and_sticky_blocks_drill_again() {
    let c = ok(L, &prog("G98 G81 X10 Y5 Z-3 R2\nX20\nY7 Z-4"));
    assert_eq!(
        ends(&c, 3),
        [
            (10.0, 5.0, 10.0, R),
            (10.0, 5.0, 2.0, R),
            (10.0, 5.0, -3.0, F),
            (10.0, 5.0, 10.0, R)
        ]
    );
    assert_eq!(
        ends(&c, 4),
        [
            (20.0, 5.0, 10.0, R),
            (20.0, 5.0, 2.0, R),
            (20.0, 5.0, -3.0, F),
            (20.0, 5.0, 10.0, R)
        ]
    );
    assert_eq!(ends(&c, 5)[2], (20.0, 7.0, -4.0, F));
    let m = moves(&c);
    assert!(
        m.iter()
            .filter(|m| m.line >= 3)
            .all(|m| m.modes.path == PathControl::ExactPath)
    );
    assert_eq!(m.last().unwrap().feed, Feed::Rapid);
    assert!(matches!(m[3].feed, Feed::Velocity(v) if (v - 10.0).abs() < 1e-12));
}

#[test]
fn g99_retracts_to_r_and_g98_to_the_level_of_the_block() {
    let c = ok(L, &prog("G99 G81 X10 Z-3 R2\nX20\nG98 X30"));
    assert_eq!(ends(&c, 3).last(), Some(&(10.0, 0.0, 2.0, R)));
    assert_eq!(
        ends(&c, 4),
        [
            (20.0, 0.0, 2.0, R),
            (20.0, 0.0, -3.0, F),
            (20.0, 0.0, 2.0, R)
        ]
    );
    // G98 after G99: the block starts at R, so it returns to R (LinuxCNC).
    assert_eq!(ends(&c, 5).last(), Some(&(30.0, 0.0, 2.0, R)));
}

#[test]
fn a_tool_below_r_rises_to_r_first() {
    let c = ok(L, &prog("G0 Z0\nG81 X10 Z-3 R2"));
    assert_eq!(
        ends(&c, 4),
        [
            (0.0, 0.0, 2.0, R),
            (10.0, 0.0, 2.0, R),
            (10.0, 0.0, -3.0, F),
            (10.0, 0.0, 2.0, R)
        ]
    );
}

#[test]
fn g82_dwells_at_the_bottom_and_keeps_p() {
    let c = ok(L, &prog("G82 X1 Z-1 R1 P0.5\nX2"));
    assert_eq!(events(&c, 3), [Event::Dwell(0.5)]);
    assert_eq!(events(&c, 4), [Event::Dwell(0.5)]);
    let order: Vec<bool> = c
        .iter()
        .filter_map(|c| match c {
            Command::Move(m) if m.line == 3 => Some(false),
            Command::Event { line: 3, .. } => Some(true),
            _ => None,
        })
        .collect();
    // rapid, rapid, feed, dwell, rapid.
    assert_eq!(&order[..5], [false, false, false, true, false]);
}

#[test]
fn g83_pecks_out_to_r_and_back_near_the_last_depth() {
    let c = ok(L, &prog("G83 X0 Y0 Z-5 R1 Q2"));
    let z: Vec<(f64, bool)> = ends(&c, 3).iter().map(|e| (e.2, e.3)).collect();
    let back = |d: f64| d + super::PECK_CLEARANCE_MM;
    assert_eq!(
        z,
        [
            (1.0, R),
            (-1.0, F),
            (1.0, R),
            (back(-1.0), R),
            (-3.0, F),
            (1.0, R),
            (back(-3.0), R),
            (-5.0, F),
            (10.0, R)
        ]
    );
}

#[test]
fn g73_breaks_chips_with_a_short_retract() {
    let c = ok(L, &prog("G73 X0 Y0 Z-5 R1 Q2"));
    let z: Vec<(f64, bool)> = ends(&c, 3).iter().map(|e| (e.2, e.3)).collect();
    let back = |d: f64| d + super::PECK_CLEARANCE_MM;
    assert_eq!(
        z,
        [
            (1.0, R),
            (-1.0, F),
            (back(-1.0), R),
            (-3.0, F),
            (back(-3.0), R),
            (-5.0, F),
            (10.0, R)
        ]
    );
}

#[test]
fn tapping_reverses_the_spindle_at_the_bottom_and_feeds_out() {
    let c = ok(L, &prog("G84 X1 Z-4 R1 P0.2"));
    assert_eq!(
        events(&c, 3),
        [
            Event::Spindle(SpindleDir::CounterClockwise),
            Event::Dwell(0.2),
            Event::Spindle(SpindleDir::Clockwise)
        ]
    );
    assert_eq!(
        ends(&c, 3),
        [
            (1.0, 0.0, 10.0, R),
            (1.0, 0.0, 1.0, R),
            (1.0, 0.0, -4.0, F),
            (1.0, 0.0, 1.0, F),
            (1.0, 0.0, 10.0, R)
        ]
    );
    let c = ok(L, &prog("M4\nG74 X1 Z-4 R1"));
    assert_eq!(
        events(&c, 4),
        [
            Event::Spindle(SpindleDir::Clockwise),
            Event::Spindle(SpindleDir::CounterClockwise)
        ]
    );
}

#[test]
fn boring_cycles_feed_out_or_stop_the_spindle() {
    let c = ok(L, &prog("G85 X1 Z-4 R1"));
    assert_eq!(
        &ends(&c, 3)[2..],
        [(1.0, 0.0, -4.0, F), (1.0, 0.0, 1.0, F), (1.0, 0.0, 10.0, R)]
    );
    let c = ok(L, &prog("G89 X1 Z-4 R1 P1"));
    assert_eq!(events(&c, 3), [Event::Dwell(1.0)]);
    assert_eq!(ends(&c, 3)[3], (1.0, 0.0, 1.0, F));
    let c = ok(L, &prog("G86 X1 Z-4 R1 P1"));
    assert_eq!(
        events(&c, 3),
        [
            Event::Dwell(1.0),
            Event::Spindle(SpindleDir::Off),
            Event::Spindle(SpindleDir::Clockwise)
        ]
    );
    assert_eq!(
        &ends(&c, 3)[2..],
        [(1.0, 0.0, -4.0, F), (1.0, 0.0, 10.0, R)]
    );
}

#[test]
fn incremental_repeats_step_in_the_plane() {
    // G91: R is relative to the level the block starts at (10 - 8 = 2), Z to R (2 - 5 = -3).
    let c = ok(L, &prog("G91 G81 X10 Y1 Z-5 R-8 L3"));
    let m = ends(&c, 3);
    assert_eq!(m.len(), 12);
    for (k, hole) in m.chunks(4).enumerate() {
        let x = 10.0 * (k + 1) as f64;
        let y = (k + 1) as f64;
        assert_eq!(
            hole,
            [
                (x, y, 10.0, R),
                (x, y, 2.0, R),
                (x, y, -3.0, F),
                (x, y, 10.0, R)
            ]
        );
    }
    // Absolute repeats drill the same hole again.
    let c = ok(L, &prog("G81 X5 Z-1 R1 L2"));
    assert_eq!(ends(&c, 3).len(), 7);
}

#[test]
fn the_drilling_axis_is_the_planes_normal() {
    let c = ok(L, &prog("G0 Y10\nG18 G81 X5 Z6 Y-3 R2"));
    assert_eq!(
        ends(&c, 4),
        [
            (5.0, 10.0, 6.0, R),
            (5.0, 2.0, 6.0, R),
            (5.0, -3.0, 6.0, F),
            (5.0, 10.0, 6.0, R)
        ]
    );
    let c = ok(L, &prog("G0 X10\nG19 G81 Y5 Z6 X-3 R2"));
    assert_eq!(
        ends(&c, 4),
        [
            (10.0, 5.0, 6.0, R),
            (2.0, 5.0, 6.0, R),
            (-3.0, 5.0, 6.0, F),
            (10.0, 5.0, 6.0, R)
        ]
    );
}

#[test]
fn inch_programs_scale_every_level_and_the_peck() {
    let c = ok(L, "G20 G90 F10\nG0 X0 Y0 Z1\nG83 X1 Z-0.2 R0.1 Q0.1\nM2");
    let z: Vec<f64> = ends(&c, 3).iter().map(|e| e.2).collect();
    let mm = |v: f64| v * 25.4;
    // In the plane at 1 in, down to R, the first peck one Q below R, out to R, back in.
    assert_eq!(
        z[..5],
        [mm(1.0), mm(0.1), mm(0.1) - mm(0.1), mm(0.1), 0.254]
    );
    assert_eq!(z[5], -mm(0.1));
    assert_eq!(*z.last().unwrap(), mm(1.0));
}

#[test]
fn work_offsets_apply_to_r_and_z() {
    let mut config = InterpConfig::default();
    config.work_offsets[0] = [100.0, 0.0, -50.0, 0.0, 0.0, 0.0];
    let src = "G90 F100\nG0 X0 Y0 Z10\nG81 X1 Z-1 R1\nM2";
    let c: Vec<Command> = Program::new(src.as_bytes(), L, config)
        .filter_map(|o| match o {
            Output::Command(c) => Some(c),
            Output::Diagnostic(_) => None,
        })
        .collect();
    assert_eq!(
        ends(&c, 3),
        [
            (101.0, 0.0, -40.0, R),
            (101.0, 0.0, -49.0, R),
            (101.0, 0.0, -51.0, F),
            (101.0, 0.0, -40.0, R)
        ]
    );
}

#[test]
fn another_motion_code_ends_the_cycle() {
    let c = ok(
        L,
        &prog("G81 X1 Z-1 R1\nG0 X5\nG1 X6\nG81 X7 Z-2 R1\nG80\nG0 X0"),
    );
    assert_eq!(ends(&c, 4), [(5.0, 0.0, 10.0, R)]);
    assert_eq!(ends(&c, 5), [(6.0, 0.0, 10.0, F)]);
    assert_eq!(ends(&c, 6).len(), 4);
    let (_, d) = run(L, &prog("G81 X1 Z-1 R1\nG80\nX2"));
    assert_eq!((d[0].code, d[0].span.line), (Code::NoMotionMode, 5));
}

#[test]
fn a_new_cycle_needs_its_words_again() {
    let (_, d) = run(L, &prog("G81 X1 Z-1 R1\nG82 X2 P1"));
    assert_eq!((d[0].code, d[0].span.line), (Code::MissingWord, 4));
    assert_eq!(
        d[0].message,
        "R clearance plane unspecified in canned cycle"
    );
    let (_, d) = run(L, &prog("G81 X1 Z-1 R1\nG83 X2 R1 Z-2"));
    assert_eq!(d[0].message, "Q word missing with G83");
}

#[test]
fn fanuc_dwells_in_milliseconds_and_repeats_with_k() {
    let f = Dialect::Fanuc;
    let c = ok(
        f,
        "G21 G90 F100\nG0 X0 Y0 Z10\nG82 X1 Z-1 R1 P500\nG91 G81 X5 Z-2 R-9 K2\nM30",
    );
    assert_eq!(events(&c, 3), [Event::Dwell(0.5)]);
    let holes: Vec<f64> = ends(&c, 4).iter().filter(|e| !e.3).map(|e| e.0).collect();
    assert_eq!(holes, [6.0, 11.0]);
    // K0 stores the words and drills nothing.
    let c = ok(f, "G21 G90 F100\nG0 X0 Y0 Z10\nG81 X1 Z-1 R1 K0\nX2\nM30");
    assert!(ends(&c, 3).is_empty());
    assert_eq!(ends(&c, 4).len(), 4);
}

#[test]
fn every_command_of_the_cycle_carries_its_line_and_stops_follow_it() {
    let c = ok(L, &prog("G82 X1 Z-1 R1 P1 M0"));
    let tail: Vec<&Command> = c.iter().skip(4).collect();
    assert!(tail.iter().take(tail.len() - 1).all(|c| match c {
        Command::Move(m) => m.line == 3,
        Command::Event { line, .. } => *line == 3,
    }));
    let stop = c.iter().position(|c| {
        matches!(
            c,
            Command::Event {
                event: Event::Stop,
                ..
            }
        )
    });
    let last_move = c
        .iter()
        .rposition(|c| matches!(c, Command::Move(m) if m.line == 3));
    assert!(stop > last_move);
}

#[test]
fn cycles_run_in_subroutines_and_loops() {
    let src = prog("o100 sub\nG81 X#1 Z-1 R1\no100 endsub\no100 call [3]\no100 call [4]");
    let c = ok(L, &src);
    let holes: Vec<f64> = moves(&c)
        .iter()
        .filter(|m| m.feed != Feed::Rapid)
        .map(|m| m.end[0])
        .collect();
    assert_eq!(holes, [3.0, 4.0]);
}

#[test]
fn the_expansion_is_made_while_the_commands_are_taken() {
    use crate::block::Block;
    use crate::interp::Interpreter;
    use crate::parse::LineParser;
    let mut interp = Interpreter::new(L, InterpConfig::default());
    let parser = LineParser::new(L);
    let mut block = Block::default();
    let mut diags = Vec::new();
    for (i, line) in ["G0 Z10 F100", "G91 G83 X1 Z-20 R-9 Q0.5 L5000"]
        .iter()
        .enumerate()
    {
        parser.parse(line.as_bytes(), &mut block).unwrap();
        block.line = i as u32 + 1;
        interp.execute(&block, &mut diags).unwrap();
    }
    // Nothing of the cycle is queued up front.
    assert_eq!(interp.commands().len(), 1);
    let mut n = 0;
    let mut last = None;
    while let Some(c) = interp.pop_command() {
        n += 1;
        last = Some(c);
    }
    // Per hole: two rapids in, 39 pecks of three moves, the feed to the bottom, the rapid out.
    assert_eq!(n, 1 + 5000 * (2 + 39 * 3 + 2));
    match last {
        Some(Command::Move(m)) => assert_eq!(m.end[0], 5000.0),
        other => panic!("{other:?}"),
    }
    assert_eq!(interp.position()[0], 5000.0);
}

#[test]
fn a_cycle_in_a_subroutine_file_is_reported_at_the_call() {
    let dir = std::env::temp_dir().join(std::format!("contour-cycles-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("drill.ngc"),
        "o<drill> sub\nG98 G83 X#1 Z-5 R1 Q1 L2\nG80\no<drill> endsub\n",
    )
    .unwrap();
    let config = InterpConfig {
        subroutine_path: std::vec![dir.to_string_lossy().into_owned()],
        ..InterpConfig::default()
    };
    let src = "G21 G90 F600\nG0 X0 Y0 Z10\no<drill> call [5]\nG0 X0\nM2\n";
    let c: Vec<Command> = Program::new(src.as_bytes(), L, config)
        .map(|o| match o {
            Output::Command(c) => c,
            Output::Diagnostic(d) => panic!("{d}"),
        })
        .collect();
    let m = moves(&c);
    // The same hole twice (G90, L2), five pecks of three moves each, all on the call's line 3;
    // the second hole has no move in the plane.
    assert_eq!(
        m.iter().filter(|m| m.line == 3).count(),
        (2 + 5 * 3 + 2) + (1 + 5 * 3 + 2)
    );
    assert!(m.iter().all(|m| [2, 3, 4].contains(&m.line)));
    std::fs::remove_dir_all(&dir).unwrap();
}
