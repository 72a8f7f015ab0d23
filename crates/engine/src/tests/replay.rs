//! Replaying the journal from any snapshot reproduces the pieces the planner handed out, bit
//! for bit (the planner is deterministic: what a cut relies on), for the program's first
//! timeline and for a tail's.

use super::{ControlAfter, LINES_AND_ARCS, Sim, program, reference};
use crate::lead::Replay;
use contour_interp::Piece;
use contour_plan::lookahead::Planner;

/// The same piece: times, motion, stop, events and the segment's geometry.
fn assert_same_piece(a: &Piece, b: &Piece, what: &str) {
    assert_eq!(a.t0_s, b.t0_s, "{what}: t0");
    assert_eq!(a.t1_s, b.t1_s, "{what}: t1");
    assert_eq!(a.s0_mm, b.s0_mm, "{what}: s0");
    assert_eq!(a.v0_mm_s, b.v0_mm_s, "{what}: v0");
    assert_eq!(a.a0_mm_s2, b.a0_mm_s2, "{what}: a0");
    assert_eq!(a.jerk_mm_s3, b.jerk_mm_s3, "{what}: jerk");
    assert_eq!(a.stops_at_end, b.stops_at_end, "{what}: stop");
    assert_eq!(a.io, b.io, "{what}: events");
    assert_eq!(
        a.segment.curve.length(),
        b.segment.curve.length(),
        "{what}: segment"
    );
    assert_eq!(a.sample(a.t0_s), b.sample(b.t0_s), "{what}: start");
    assert_eq!(a.sample(a.t1_s), b.sample(b.t1_s), "{what}: end");
}

/// Replays `sim`'s live timeline from each of its snapshots to its last call and compares
/// every piece with `expected` (indexed by call).
fn assert_replays(sim: &Sim, expected: &[Piece], what: &str) -> usize {
    let line = &sim.m.lead.line;
    let mut replayed = 0;
    for snap in &line.snapshots {
        let mut r = Replay::from_snapshot(snap);
        for call in snap.call..line.next_call() {
            assert_eq!(
                r.run_through(line, &sim.m.lead.log, sim.m.lead.log_base, call),
                1
            );
            let journal = line.calls[(call - line.calls_base) as usize];
            let got = r.last.as_ref().expect("every call made a piece");
            assert_eq!(
                Some(got.t1_s),
                journal.piece_end_s,
                "{what}: journal {call}"
            );
            assert_same_piece(
                got,
                &expected[call as usize],
                &format!("{what}: call {call}"),
            );
            replayed += 1;
        }
    }
    replayed
}

#[test]
fn a_replay_from_any_snapshot_reproduces_the_journalled_pieces_bit_for_bit() {
    let p = program(LINES_AND_ARCS);
    let plain = reference(&p, None);
    let mut sim = Sim::start(&p);
    sim.run(6_000);
    assert!(
        sim.m.lead.line.snapshots.len() >= 3,
        "snapshots to replay from"
    );
    let replayed = assert_replays(&sim, &plain, "first timeline");
    assert!(replayed > 100, "{replayed} calls replayed");
}

#[test]
fn a_tails_replays_reproduce_the_controlled_plan() {
    fn slower(p: &mut Planner) {
        p.set_override(0.6);
    }
    let p = program(LINES_AND_ARCS);
    let mut sim = Sim::start(&p);
    sim.run(5_000);
    let cut = sim.m.control(slower).cut_s.expect("a cut");
    sim.run(3_000);
    assert_eq!(sim.m.lead.cut_stats().cuts, 1);
    let controlled = reference(
        &p,
        Some(ControlAfter {
            after_s: cut,
            control: slower,
        }),
    );
    let replayed = assert_replays(&sim, &controlled, "tail");
    assert!(replayed > 100, "{replayed} calls replayed");
}
