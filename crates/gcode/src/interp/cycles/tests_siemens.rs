//! Siemens CYCLE81-CYCLE83, called once and with MCALL, in the forms NX and Fusion 360 posts
//! write, and their errors.

use super::tests::{ends, events, ok, run};
use crate::command::{Event, Feed};
use crate::diag::Code;
use crate::dialect::Dialect;
use std::format;
use std::string::String;
use std::vec::Vec;

const S: Dialect = Dialect::Siemens;
const R: bool = true;
const F: bool = false;

fn prog(body: &str) -> String {
    format!("G71 G90 G17 F600 S1000 M3\nG0 X0 Y0 Z20\n{body}\nM30\n")
}

#[test]
fn cycle81_drills_once_at_the_current_point() {
    // RTP 10, RFP 0, SDIS 2 (R = 2), DP -5.
    let c = ok(S, &prog("G0 X5 Y5\nCYCLE81(10, 0, 2, -5)"));
    assert_eq!(
        ends(&c, 4),
        [(5.0, 5.0, 2.0, R), (5.0, 5.0, -5.0, F), (5.0, 5.0, 10.0, R)]
    );
    // DPR (depth below RFP) wins over DP.
    let c = ok(S, &prog("CYCLE81(10, 0, 2, -5, 3)"));
    assert_eq!(ends(&c, 3)[1], (0.0, 0.0, -3.0, F));
}

#[test]
fn mcall_drills_after_every_positioning_block_until_mcall_alone() {
    let body = "MCALL CYCLE82(10, 0, 2, -5, , 0.5)\nX10 Y10\nX20\nMCALL\nX30";
    let c = ok(S, &prog(body));
    assert!(ends(&c, 3).is_empty());
    assert_eq!(
        ends(&c, 4),
        [
            (10.0, 10.0, 20.0, R),
            (10.0, 10.0, 2.0, R),
            (10.0, 10.0, -5.0, F),
            (10.0, 10.0, 10.0, R)
        ]
    );
    assert_eq!(events(&c, 4), [Event::Dwell(0.5)]);
    assert_eq!(ends(&c, 5)[0], (20.0, 10.0, 10.0, R));
    assert_eq!(ends(&c, 5).len(), 4);
    assert_eq!(ends(&c, 7), [(30.0, 10.0, 10.0, R)]);
}

#[test]
fn cycle83_chip_breaking_feeds_back_by_vrt() {
    // The Fusion 360 form: FDEP -2 (2 mm per peck), VARI 0, _VRT 0 (1 mm), _DTD 0.
    let c = ok(
        S,
        &prog("CYCLE83(10, 0, 2, -5, , -2, , 0, , , 1, 0, , 2, 0, 0, 0)"),
    );
    let z: Vec<(f64, bool)> = ends(&c, 3).iter().map(|e| (e.2, e.3)).collect();
    assert_eq!(
        z,
        [
            (2.0, R),
            (-2.0, F),
            (-1.0, F),
            (-4.0, F),
            (-3.0, F),
            (-5.0, F),
            (10.0, R)
        ]
    );
}

#[test]
fn cycle83_chip_removal_leaves_the_hole_and_returns_near_the_depth() {
    // VARI 1, FRF 0.5 on the first infeed, DTB 0.25 at every depth, DTS 1 at the safety plane,
    // _DIS1 0.5.
    let c = ok(
        S,
        &prog("CYCLE83(10, 0, 2, -5, , , 3, 0, 0.25, 1, 0.5, 1, , , , , 0.5)"),
    );
    let m: Vec<(f64, bool)> = ends(&c, 3).iter().map(|e| (e.2, e.3)).collect();
    assert_eq!(
        m,
        [
            (2.0, R),
            (-3.0, F),
            (2.0, R),
            (-2.5, R),
            (-5.0, F),
            (10.0, R)
        ]
    );
    assert_eq!(
        events(&c, 3),
        [Event::Dwell(0.25), Event::Dwell(1.0), Event::Dwell(0.25)]
    );
    let feeds: Vec<Feed> = super::tests::moves(&c)
        .iter()
        .filter(|m| m.line == 3 && m.feed != Feed::Rapid)
        .map(|m| m.feed)
        .collect();
    assert_eq!(feeds, [Feed::Velocity(5.0), Feed::Velocity(10.0)]);
}

#[test]
fn dwells_in_spindle_turns_use_the_spindle_speed() {
    // DTB -2: two turns at 1000 rpm.
    let c = ok(S, &prog("CYCLE82(10, 0, 2, -5, , -2)"));
    assert_eq!(events(&c, 3), [Event::Dwell(0.12)]);
}

#[test]
fn siemens_cycle_errors_are_at_their_line() {
    let cases = [
        ("CYCLE81(, 0, 2, -5)", Code::MissingWord, "RTP"),
        ("CYCLE81(10, , 2, -5)", Code::MissingWord, "RFP"),
        ("CYCLE81(10, 0, 2)", Code::MissingWord, "DP or DPR"),
        (
            "CYCLE81(10, 0, 2, 5)",
            Code::CannedCycle,
            "below the reference plane",
        ),
        (
            "CYCLE81(-1, 0, 2, -5)",
            Code::CannedCycle,
            "retraction plane",
        ),
        (
            "CYCLE81(10, 0, 2, -5, 1, 2)",
            Code::MissingWord,
            "at most 5",
        ),
        ("CYCLE81(10, 0, _X, -5)", Code::Unsupported, "only numbers"),
        ("CYCLE83(10, 0, 2, -5)", Code::MissingWord, "FDEP or FDPR"),
        (
            "CYCLE83(10, 0, 2, -5, , -2, , 1)",
            Code::Unsupported,
            "degression",
        ),
        (
            "CYCLE83(10, 0, 2, -5, , -2, , , , , , 2)",
            Code::Unsupported,
            "VARI=2",
        ),
        (
            "CYCLE83(10, 0, 2, -5, , -2, , , , , , , 1)",
            Code::Unsupported,
            "_AXN",
        ),
        (
            "CYCLE83(10, 0, 2, -5, , -2, , , , , 2)",
            Code::CannedCycle,
            "FRF",
        ),
        (
            "G93\nCYCLE81(10, 0, 2, -5)",
            Code::CannedCycle,
            "inverse-time",
        ),
        (
            "CYCLE81(10, 0, 2, -5) CYCLE82(10, 0, 2, -5)",
            Code::CannedCycle,
            "one drilling",
        ),
    ];
    for (body, code, why) in cases {
        let (c, d) = run(S, &prog(body));
        let line = 2 + body.lines().count() as u32;
        let e = d.iter().find(|d| d.is_error()).expect(body);
        assert_eq!((e.code, e.span.line), (code, line), "{body}: {}", e.message);
        assert!(e.message.contains(why), "{body}: {}", e.message);
        assert!(ends(&c, line).is_empty(), "{body}");
    }
}
