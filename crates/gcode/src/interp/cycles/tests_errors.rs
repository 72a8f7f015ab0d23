//! Canned-cycle errors and the constructs that stay unsupported: each diagnostic at its line,
//! the rejected block moving nothing, the program going on after it.

use super::tests::{L, ends, run};
use crate::diag::Code;
use crate::dialect::Dialect;
use std::format;
use std::string::String;

const START: &str = "G21 G90 G17 F600 S1000 M3\nG0 X0 Y0 Z10\n";

/// The first error of `START` + `body` + a drilling block: its code, line and message;
/// the last block must still drill.
fn error(d: Dialect, body: &str) -> (Code, u32, String) {
    let (drill, moves) = if d == Dialect::Siemens {
        ("CYCLE81(10, 0, 1, -1)", 3)
    } else {
        ("G81 X50 Z-1 R1", 4)
    };
    let src = format!("{START}{body}\nG0 X0\n{drill}\nM2\n");
    let (c, diags) = run(d, &src);
    let e = diags.iter().find(|x| x.is_error()).expect("an error");
    let last = src.lines().count() as u32 - 1;
    assert_eq!(ends(&c, last).len(), moves, "{src}: the program goes on");
    (e.code, e.span.line, e.message.clone())
}

#[test]
fn missing_words_are_errors_at_their_line() {
    let cases = [
        (
            "G81 X1 Z-1",
            "R clearance plane unspecified in canned cycle",
        ),
        ("G81 X1 R1", "Z value unspecified in XY plane canned cycle"),
        (
            "G18 G81 X1 Z1 R1",
            "Y value unspecified in XZ plane canned cycle",
        ),
        (
            "G19 G81 Y1 Z1 R1",
            "X value unspecified in YZ plane canned cycle",
        ),
        ("G83 X1 Z-1 R1", "Q word missing with G83"),
        ("G73 X1 Z-1 R1", "Q word missing with G73"),
        ("G82 X1 Z-1 R1", "Dwell time P word missing with G82"),
        ("G86 X1 Z-1 R1", "Dwell time P word missing with G86"),
        ("G89 X1 Z-1 R1", "Dwell time P word missing with G89"),
    ];
    for (block, msg) in cases {
        let (code, line, m) = error(L, &format!("G0 Z5\n{block}"));
        assert_eq!(
            (code, line, m.as_str()),
            (Code::MissingWord, 4, msg),
            "{block}"
        );
    }
}

#[test]
fn impossible_cycles_are_canned_cycle_errors() {
    let cases = [
        ("G81 X1 Z2 R1", "R less than Z in cycle in XY plane"),
        ("G91 G81 X1 Z1 R-1", "R less than Z in cycle in XY plane"),
        ("G83 X1 Z-1 R1 Q0", "Negative or zero Q value used"),
        ("G73 X1 Z-1 R1 Q-1", "Negative or zero Q value used"),
        ("G81 X1 Z-1 R1 L0", "Cannot do zero repeats of cycle"),
        (
            "G81 X1 Z-1 R1 L1.5",
            "L (the number of repeats) must be a non-negative integer",
        ),
        ("G81 X1 Z-1 R1 A90", "Cannot put an a in canned cycle"),
        ("G81 X1 Z-1 R1 C90", "Cannot put a c in canned cycle"),
        ("G82 X1 Z-1 R1 P-1", "Dwell time must not be negative"),
        (
            "G93 G81 X1 Z-1 R1 F10",
            "Cannot use inverse time feed with canned cycles",
        ),
        ("M4\nG84 X1 Z-1 R1", "Spindle not turning clockwise in G84"),
        (
            "G74 X1 Z-1 R1",
            "Spindle not turning counterclockwise in G74",
        ),
        ("M5\nG86 X1 Z-1 R1 P1", "Spindle not turning in G86"),
    ];
    for (block, msg) in cases {
        let line = 3 + block.lines().count() as u32;
        let (code, at, m) = error(L, &format!("G0 Z5\n{block}\nG94 M3"));
        assert_eq!(
            (code, at, m.as_str()),
            (Code::CannedCycle, line, msg),
            "{block}"
        );
    }
}

#[test]
fn a_rotary_word_alone_in_cycle_mode_is_an_error() {
    // LinuxCNC's tests/interp/bad/a-in-canned-cycle.ngc.
    let (code, line, m) = error(L, "G81 X0 Y0 Z-1 R0 F12\nA90");
    assert_eq!((code, line), (Code::CannedCycle, 4));
    assert_eq!(m, "Cannot put an a in canned cycle");
}

#[test]
fn a_cycle_without_feed_is_a_no_feed_error() {
    let (_, diags) = run(L, "G0 Z5\nG81 X1 Z-1 R1\nM2");
    assert_eq!((diags[0].code, diags[0].span.line), (Code::NoFeed, 2));
}

#[test]
fn too_many_moves_stop_at_the_flow_limit() {
    let (code, line, _) = error(L, "G83 X1 Z-1000 R1 Q0.00001");
    assert_eq!((code, line), (Code::FlowLimit, 3));
}

#[test]
fn a_rejected_cycle_block_leaves_the_state_as_it_was() {
    // The bad block does not start the cycle: the next plain XY block is a G0 as before.
    let (c, diags) = run(L, &format!("{START}G81 X1 Z-1\nX2\nM2\n"));
    assert_eq!(diags.len(), 1, "{diags:?}");
    assert!(ends(&c, 3).is_empty());
    assert_eq!(ends(&c, 4), [(2.0, 0.0, 10.0, true)]);
}

#[test]
fn known_codes_that_stay_unsupported_say_why() {
    let cases = [
        (L, "G87 X1 Z-1 R1 I1 J0 K-0.5", "oriented spindle stop"),
        (L, "G88 X1 Z-1 R1 P1", "by hand"),
        (
            L,
            "G76 P0.05 Z-1 I-0.075 J0.008 K0.045",
            "spindle synchronisation",
        ),
        (Dialect::Fanuc, "G33 Z-1 K0.1", "LinuxCNC's threading"),
        (Dialect::Fanuc, "G33.1 Z-1 K0.1", "LinuxCNC's threading"),
        (L, "G70 Q1", "lathe cycles"),
        (L, "G71 Q1", "lathe cycles"),
        (L, "G72 Q1", "lathe cycles"),
        (L, "G38.2 Z-1 F10", "probing"),
        (Dialect::Fanuc, "M190 P3", "M190"),
        (Dialect::Fanuc, "M65 P0", "M65"),
        (L, "M70", "M70"),
        (Dialect::Fanuc, "M68 E0 Q1", "M68"),
        (Dialect::Fanuc, "M66 P0 L3 Q5", "M66"),
        (L, "G76 P0.05 Z-1 E0.045", "G76"),
        (L, "G70 Q1 E0", "lathe cycles"),
        (L, "G0 X#<_hal[motion.spindle-speed]>", "HAL pins"),
        (L, "#1 = #<_ini[traj]max_velocity>", "INI"),
        (Dialect::Siemens, "G81 X1 Z-1", "CYCLE81"),
        (
            Dialect::Fanuc,
            "G76 X1 Z-1 R1 Q0.1",
            "oriented spindle stop",
        ),
    ];
    for (d, block, why) in cases {
        let (code, line, m) = error(d, block);
        assert_eq!((code, line), (Code::Unsupported, 3), "{block}: {m}");
        assert!(m.contains(why), "{block}: {m}");
    }
}

#[test]
fn an_e_word_without_its_code_is_an_unknown_word() {
    let (code, line, m) = error(L, "G1 X1 E5");
    assert_eq!((code, line), (Code::UnknownWord, 3));
    assert!(m.contains("G76 and M66-M68"), "{m}");
}

#[test]
fn a_cycle_with_cutter_compensation_on_is_an_error_at_its_line() {
    let src = format!("{START}G41.1 D2 G1 X20 Y0\nG81 X30 Y0 Z-1 R1\nG40 G1 X0 Y10\nM2\n");
    let (_, diags) = run(Dialect::LinuxCnc, &src);
    let e = diags.iter().find(|x| x.is_error()).expect("an error");
    assert_eq!(e.code, Code::CutterComp, "{}", e.message);
    assert_eq!(e.span.line, 4, "{}", e.message);
}
