//! G33 and G33.1: the moves, their feeds and end points, the stops where synchronised motion
//! starts and ends, and each error at its line and column with the program going on.

use crate::command::{Command, Event, Feed, Move, SpindleDir};
use crate::config::InterpConfig;
use crate::diag::{Code, Diagnostic};
use crate::dialect::Dialect;
use crate::program::{Output, Program};
use std::format;
use std::vec::Vec;

const START: &str = "G21 G90 G17 G64 M3 S600\nG0 X0 Y0 Z10\n";

fn run(src: &str) -> (Vec<Command>, Vec<Diagnostic>) {
    let (mut cmds, mut diags) = (Vec::new(), Vec::new());
    for o in Program::new(src.as_bytes(), Dialect::LinuxCnc, InterpConfig::default()) {
        match o {
            Output::Command(c) => cmds.push(c),
            Output::Diagnostic(d) if d.code != Code::ProgramEnd => diags.push(d),
            Output::Diagnostic(_) => {}
        }
    }
    (cmds, diags)
}

fn ok(src: &str) -> Vec<Command> {
    let (c, diags) = run(src);
    assert!(diags.is_empty(), "{src}: {diags:?}");
    c
}

fn moves_at(c: &[Command], line: u32) -> Vec<Move> {
    c.iter()
        .filter_map(|c| match c {
            Command::Move(m) if m.line == line => Some(m.clone()),
            _ => None,
        })
        .collect()
}

/// The commands of `line` in order, a move as `None`, an event as itself.
fn sequence(c: &[Command], line: u32) -> Vec<Option<Event>> {
    c.iter()
        .filter_map(|c| match c {
            Command::Move(m) if m.line == line => Some(None),
            Command::Event { line: l, event, .. } if *l == line => Some(Some(event.clone())),
            _ => None,
        })
        .collect()
}

fn speed(m: &Move) -> f64 {
    match m.feed {
        Feed::Velocity(v) => v,
        f => panic!("not a velocity: {f:?}"),
    }
}

#[test]
fn g33_feeds_at_pitch_times_spindle_speed_after_a_stop() {
    let c = ok(&format!("{START}G33 Z0 K1.5\nM2\n"));
    let m = moves_at(&c, 3);
    assert_eq!(m.len(), 1);
    assert_eq!(m[0].end[2], 0.0);
    assert_eq!(speed(&m[0]), 1.5 * 600.0 / 60.0);
    assert!(!m[0].modes.exact_stop_here);
    assert_eq!(sequence(&c, 3), [Some(Event::Dwell(0.0)), None]);
}

#[test]
fn g33_pitch_is_in_program_units_per_revolution() {
    let c = ok("G20 G90 M3 S400\nG0 X1 Z0.1\nG33 Z-2 K0.025\nM2\n");
    let m = &moves_at(&c, 3)[0];
    assert!((m.end[2] + 2.0 * 25.4).abs() < 1e-9);
    assert!((speed(m) - 0.025 * 25.4 * 400.0 / 60.0).abs() < 1e-12);
}

#[test]
fn g33_moves_blend_with_each_other_and_stop_where_the_run_ends() {
    let src = format!("{START}G1 X1 F100\nG33 Z5 K1\nX2 Z0 K2\nG1 X3\nM2\n");
    let c = ok(&src);
    assert_eq!(sequence(&c, 4), [Some(Event::Dwell(0.0)), None]);
    // The block with only axis words and K continues G33, without a stop.
    assert_eq!(sequence(&c, 5), [None]);
    assert_eq!(speed(&moves_at(&c, 5)[0]), 2.0 * 600.0 / 60.0);
    assert_eq!(sequence(&c, 6), [Some(Event::Dwell(0.0)), None]);
    assert_eq!(speed(&moves_at(&c, 6)[0]), 100.0 / 60.0);
}

#[test]
fn a_canned_cycle_after_g33_starts_after_a_stop() {
    let c = ok(&format!("{START}G33 Z5 K1\nG81 X5 Z-1 R1 F100\nG80\nM2\n"));
    assert_eq!(sequence(&c, 4)[0], Some(Event::Dwell(0.0)));
}

#[test]
fn g33_ignores_the_feed_mode() {
    let c = ok(&format!("{START}G93 G33 Z5 K1\nG94\nM2\n"));
    assert_eq!(speed(&moves_at(&c, 3)[0]), 10.0);
}

#[test]
fn g33_1_taps_in_reverses_and_comes_back() {
    let c = ok(&format!("{START}G33.1 Z-5 K1\nG0 X5\nM2\n"));
    let m = moves_at(&c, 3);
    assert_eq!(m.len(), 2);
    assert_eq!((m[0].start[2], m[0].end[2]), (10.0, -5.0));
    assert_eq!((m[1].start[2], m[1].end[2]), (-5.0, 10.0));
    assert!(
        m.iter()
            .all(|m| speed(m) == 10.0 && m.modes.exact_stop_here)
    );
    assert_eq!(
        sequence(&c, 3),
        [
            Some(Event::Dwell(0.0)),
            None,
            Some(Event::Spindle(SpindleDir::CounterClockwise)),
            None,
            Some(Event::Spindle(SpindleDir::Clockwise)),
        ]
    );
    // The tool is back at the start: the next move starts there, without another stop.
    assert_eq!(sequence(&c, 4), [None]);
    assert_eq!(moves_at(&c, 4)[0].start, m[0].start);
}

#[test]
fn g33_1_with_i_retracts_faster_and_m4_reverses_to_clockwise() {
    let src = "G21 G90 M4 S300\nG0 X1 Y2 Z3\nG33.1 Z-3 K2 I1.5\nM2\n";
    let c = ok(src);
    let m = moves_at(&c, 3);
    assert_eq!((speed(&m[0]), speed(&m[1])), (10.0, 15.0));
    assert_eq!(
        sequence(&c, 3),
        [
            Some(Event::Dwell(0.0)),
            None,
            Some(Event::Spindle(SpindleDir::Clockwise)),
            Some(Event::SpindleSpeed(450.0)),
            None,
            Some(Event::Spindle(SpindleDir::CounterClockwise)),
            Some(Event::SpindleSpeed(300.0)),
        ]
    );
}

#[test]
fn errors_are_at_their_line_and_word_and_move_nothing() {
    use Code::*;
    let cases = [
        ("G33 Z0", 1, MissingWord, "K word missing with g33/g33.1"),
        (
            "G33 Z0 K1 F100",
            11,
            MissingWord,
            "F word used with a g33/g33.1",
        ),
        ("G33 Z0 K0", 8, NumberRange, "G33 needs a positive pitch K"),
        (
            "G33.1 Z0 K-1",
            10,
            NumberRange,
            "G33.1 needs a positive pitch K",
        ),
        ("M5 G33 Z0 K1", 1, NoFeed, "Spindle not turning in G33"),
        ("M5 G33.1 Z0 K1", 1, NoFeed, "Spindle not turning in G33.1"),
        (
            "S0 G33 Z0 K1",
            1,
            NoFeed,
            "G33 needs a spindle speed: S is 0",
        ),
        (
            "G33 K1",
            1,
            MissingWord,
            "All axes missing with motion code",
        ),
        (
            "G53 G33 Z0 K1",
            1,
            ModalConflict,
            "Must use g0 or g1 with g53",
        ),
        (
            "G33.1 Z0 K1 A5",
            13,
            Unsupported,
            "G33.1 moves X, Y and Z only",
        ),
        (
            "G33.1 Z0 K1 I0",
            13,
            NumberRange,
            "G33.1 needs a positive I",
        ),
    ];
    for (block, col, code, msg) in cases {
        let src = format!("{START}{block}\nG1 X7 F100\nM2\n");
        let (c, diags) = run(&src);
        let e = diags.iter().find(|d| d.is_error()).expect("an error");
        assert_eq!(
            (e.span.line, e.span.col, e.code),
            (3, col, code),
            "{block}: {}",
            e.message
        );
        assert!(e.message.starts_with(msg), "{block}: {}", e.message);
        assert!(
            moves_at(&c, 3).is_empty() && sequence(&c, 3).is_empty(),
            "{block}"
        );
        assert_eq!(moves_at(&c, 4).len(), 1, "{block}: the program goes on");
    }
}

#[test]
fn an_axis_only_block_after_g33_needs_its_k() {
    let src = format!("{START}G33 Z5 K1\nZ0\nM2\n");
    let (_, diags) = run(&src);
    let e = diags.iter().find(|d| d.is_error()).expect("an error");
    assert_eq!(e.span.line, 4);
    assert_eq!(e.message, "K word missing with g33/g33.1");
}

#[test]
fn g33_with_cutter_compensation_is_an_error() {
    let src = format!("{START}G41.1 D1 G1 X5 F100\nG33 X10 K1\nG40 G1 X0\nM2\n");
    let (_, diags) = run(&src);
    let e = diags.iter().find(|d| d.is_error()).expect("an error");
    assert_eq!(
        (e.span.line, e.code),
        (4, Code::CutterComp),
        "{}",
        e.message
    );
}
