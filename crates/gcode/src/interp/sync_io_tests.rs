//! M62-M68 and M100-M199: each code's event, each error at its line, and the program going on
//! after a rejected block.

use crate::command::{Command, Event, Input, WaitMode};
use crate::config::InterpConfig;
use crate::diag::{Code, Diagnostic};
use crate::dialect::Dialect;
use crate::program::{Output, Program};
use std::format;
use std::string::String;
use std::vec::Vec;

const START: &str = "G21 G90 F600\nG1 X1\n";

/// The events and diagnostics of `START` + `body` + a last move.
fn run(d: Dialect, body: &str) -> (Vec<(u32, Event)>, Vec<Diagnostic>, usize) {
    let src = format!("{START}{body}\nG1 X2\nM2\n");
    let (mut events, mut diags, mut moves) = (Vec::new(), Vec::new(), 0);
    for o in Program::new(src.as_bytes(), d, InterpConfig::default()) {
        match o {
            Output::Command(Command::Event { line, event, .. }) => events.push((line, event)),
            Output::Command(Command::Move(_)) => moves += 1,
            Output::Diagnostic(x) if x.code != Code::ProgramEnd => diags.push(x),
            Output::Diagnostic(_) => {}
        }
    }
    (events, diags, moves)
}

/// The one I/O event of `block` (at line 3), without diagnostics.
fn event(block: &str) -> Event {
    let (events, diags, _) = run(Dialect::LinuxCnc, block);
    assert!(diags.is_empty(), "{block}: {diags:?}");
    let io: Vec<_> = events
        .into_iter()
        .filter(|(_, e)| !matches!(e, Event::End))
        .collect();
    assert_eq!(io.len(), 1, "{block}: {io:?}");
    assert_eq!(io[0].0, 3, "{block}");
    io[0].1.clone()
}

/// The first error of `block`: code, line, column, message; the program goes on after it.
fn error(d: Dialect, block: &str) -> (Code, u32, u32, String) {
    let (_, diags, moves) = run(d, block);
    let e = diags.iter().find(|x| x.is_error()).expect("an error");
    assert_eq!(moves, 2, "{block}: the moves around the bad block run");
    (e.code, e.span.line, e.span.col, e.message.clone())
}

#[test]
fn each_code_gives_its_event() {
    let digital = |channel, on, sync| Event::DigitalOut { channel, on, sync };
    assert_eq!(event("M62 P3"), digital(3, true, true));
    assert_eq!(event("M63 P3"), digital(3, false, true));
    assert_eq!(event("M64 P0"), digital(0, true, false));
    assert_eq!(event("M65 P65535"), digital(65_535, false, false));
    assert_eq!(
        event("M67 E2 Q-1.5"),
        Event::AnalogOut {
            channel: 2,
            value: -1.5,
            sync: true
        }
    );
    assert_eq!(
        event("M68 E0 Q[2*3]"),
        Event::AnalogOut {
            channel: 0,
            value: 6.0,
            sync: false
        }
    );
    let wait = |input, mode, timeout_s| Event::WaitInput {
        input,
        mode,
        timeout_s,
    };
    assert_eq!(
        event("M66 P1 L1 Q2.5"),
        wait(Input::Digital(1), WaitMode::Rise, 2.5)
    );
    assert_eq!(
        event("M66 P1 L2 Q1"),
        wait(Input::Digital(1), WaitMode::Fall, 1.0)
    );
    assert_eq!(
        event("M66 P0 L3 Q1"),
        wait(Input::Digital(0), WaitMode::High, 1.0)
    );
    assert_eq!(
        event("M66 P0 L4 Q1"),
        wait(Input::Digital(0), WaitMode::Low, 1.0)
    );
    assert_eq!(
        event("M66 P4"),
        wait(Input::Digital(4), WaitMode::Immediate, 0.0)
    );
    assert_eq!(
        event("M66 E1 L0 Q3"),
        wait(Input::Analog(1), WaitMode::Immediate, 0.0)
    );
    assert_eq!(
        event("M101 P2 Q7.5"),
        Event::UserM {
            code: 101,
            p: Some(2.0),
            q: Some(7.5)
        }
    );
    assert_eq!(
        event("M199"),
        Event::UserM {
            code: 199,
            p: None,
            q: None
        }
    );
}

#[test]
fn io_events_keep_their_place_between_moves() {
    let (events, diags, moves) = run(Dialect::LinuxCnc, "M62 P1 G1 X5\nM65 P2");
    assert!(diags.is_empty(), "{diags:?}");
    assert_eq!(moves, 3);
    let lines: Vec<u32> = events.iter().map(|e| e.0).collect();
    assert_eq!(lines, [3, 4, 6], "{events:?}");
}

#[test]
fn bad_io_words_are_errors_at_their_line() {
    let l = Dialect::LinuxCnc;
    let cases: &[(&str, Code, u32, &str)] = &[
        ("M62", Code::MissingWord, 1, "M62 needs a P word"),
        ("M64 P1.5", Code::MissingWord, 5, "must be an integer"),
        ("M63 P-1", Code::MissingWord, 5, "must be an integer"),
        ("M65 P70000", Code::MissingWord, 5, "from 0 to 65535"),
        ("G1 X3 E2", Code::UnknownWord, 7, "G76 and M66-M68"),
        ("M62 P1 E2", Code::UnknownWord, 8, "G76 and M66-M68"),
        ("M66 P1 E2 L0", Code::MissingWord, 8, "not both"),
        ("M66 L3 Q1", Code::MissingWord, 1, "needs a P word"),
        ("M66 P1 L5 Q1", Code::MissingWord, 8, "the L word"),
        ("M66 P1 L1.5 Q1", Code::MissingWord, 8, "the L word"),
        (
            "M66 P1 L3 Q-1",
            Code::MissingWord,
            11,
            "must not be negative",
        ),
        (
            "M66 P1 L0 Q-1",
            Code::MissingWord,
            11,
            "must not be negative",
        ),
        ("M66 P1 L3", Code::MissingWord, 1, "needs a Q word"),
        ("M66 P1 L3 Q0", Code::MissingWord, 11, "positive Q"),
        ("M66 E0 L3 Q1", Code::MissingWord, 8, "only L0"),
        ("M67 Q1", Code::MissingWord, 1, "needs an E word"),
        ("M68 E1", Code::MissingWord, 1, "needs a Q word"),
        ("M62 P1 M65", Code::ModalConflict, 8, "M62 and M65"),
        ("M100 M101", Code::ModalConflict, 6, "M100 and M101"),
    ];
    for &(block, code, col, why) in cases {
        let (c, line, column, m) = error(l, block);
        assert_eq!((c, line, column), (code, 3, col), "{block}: {m}");
        assert!(m.contains(why), "{block}: {m}");
    }
}

#[test]
fn other_dialects_do_not_know_the_io_codes() {
    for (d, block) in [
        (Dialect::Fanuc, "M62 P1"),
        (Dialect::Fanuc, "M67 E1 Q2"),
        (Dialect::Fanuc, "M100 P1"),
    ] {
        let (c, line, _, m) = error(d, block);
        assert_eq!((c, line), (Code::Unsupported, 3), "{block}: {m}");
    }
}

#[test]
fn a_rejected_io_block_gives_no_event() {
    let (events, _, _) = run(Dialect::LinuxCnc, "M66 P1 L3 G1 X4");
    assert!(
        events
            .iter()
            .all(|(_, e)| !matches!(e, Event::WaitInput { .. })),
        "{events:?}"
    );
}
