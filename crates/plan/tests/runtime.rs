//! Runtime control through the planner API: feed override, feed hold and resume, abort. Every
//! scenario is sampled at k·T and checked by the same verifier as the programs.

mod common;

use common::{PERIOD, limits, loaded, pull_all, pull_until, samples};
use contour_plan::lookahead::Planner;
use contour_plan::offline::Input;
use contour_plan::verify;

fn assert_within_limits(pos: &[[f64; 6]], path: &contour_plan::Path, name: &str) {
    let r = verify::verify(pos, PERIOD, path, &limits());
    if let Err(v) = r.within(1e-6, 1e-6, 0.01, 1e-6, 1e-9) {
        panic!("{name}: {v:?}");
    }
}

const LINE: &[u8] = b"G21 G90 G1 X200 F6000\nM2\n";

#[test]
fn override_cut_takes_effect_within_10_ms_and_keeps_the_limits() {
    let (mut p, path) = loaded(LINE);
    let mut pieces = Vec::new();
    pull_until(&mut p, &mut pieces, 0.5);
    let t_cut = pieces.last().unwrap().t1_s;
    p.set_override(0.5);
    pull_all(&mut p, &mut pieces);
    let (pos, v) = samples(&pieces);
    assert_within_limits(&pos, &path, "override");
    let k_cut = (t_cut / PERIOD).ceil() as usize;
    let v_cut = v[k_cut];
    // The approach to a flat ceiling settles on it exactly.
    assert!(
        (v_cut - 100.0).abs() < 1e-9,
        "cruising at F6000 before: {v_cut}"
    );
    // Within 10 ms of motion time the speed is already falling.
    let k10 = k_cut + (0.010 / PERIOD) as usize;
    assert!(
        v[k10] < v_cut - 1e-3,
        "no effect after 10 ms: {} -> {}",
        v_cut,
        v[k10]
    );
    // It settles at exactly half the feed until the final braking.
    let k_settled = k_cut + (0.2 / PERIOD) as usize;
    assert!((v[k_settled] - 50.0).abs() < 1e-9, "{}", v[k_settled]);
}

#[test]
fn override_raise_is_jerk_limited_and_capped_by_the_axes() {
    let (mut p, path) = loaded(LINE);
    let mut pieces = Vec::new();
    pull_until(&mut p, &mut pieces, 0.3);
    p.set_override(2.0);
    pull_all(&mut p, &mut pieces);
    let (pos, v) = samples(&pieces);
    assert_within_limits(&pos, &path, "override 200 %");
    let top = v.iter().copied().fold(0.0, f64::max);
    assert!((top - 200.0).abs() < 1e-9, "200 % of F6000: {top}");
}

#[test]
fn hold_stops_on_the_path_within_the_limits_and_resume_finishes_exactly() {
    let (mut p, path) = loaded(LINE);
    let mut pieces = Vec::new();
    pull_until(&mut p, &mut pieces, 0.5);
    p.hold();
    pull_all(&mut p, &mut pieces);
    assert!(
        p.idle() && !p.done(),
        "held, not finished: idle {} done {}",
        p.idle(),
        p.done()
    );
    let held_at = pieces.last().unwrap().t1_s;
    // Standing still: the last piece ends at rest.
    let last = pieces.last().unwrap();
    let (_, v_end, a_end) = last.state_at(last.t1_s);
    assert!(v_end.abs() < 1e-9 && a_end.abs() < 1e-6, "{v_end} {a_end}");
    p.resume();
    pull_all(&mut p, &mut pieces);
    assert!(p.done());
    assert!(pieces.last().unwrap().t1_s > held_at);
    let (pos, _) = samples(&pieces);
    assert_within_limits(&pos, &path, "hold and resume");
}

#[test]
fn abort_stops_in_a_controlled_way_and_drops_the_rest() {
    let (mut p, path) = loaded(LINE);
    let mut pieces = Vec::new();
    pull_until(&mut p, &mut pieces, 0.5);
    p.abort();
    pull_all(&mut p, &mut pieces);
    assert!(p.done(), "aborted planner is done");
    let last = pieces.last().unwrap();
    let (s, v, _) = last.state_at(last.t1_s);
    assert!(
        v.abs() < 1e-9,
        "{v} at {} (piece {}..{}, j {})",
        s,
        last.t0_s,
        last.t1_s,
        last.jerk_mm_s3
    );
    assert!(s < 200.0 - 1.0, "stopped well before the end: {s}");
    // Limits hold up to the stop (the end point is not reached, so only the dynamics).
    let (pos, _) = samples(&pieces);
    let r = verify::verify(&pos, PERIOD, &path, &limits());
    let worst = |peaks: &[verify::Peak; 6]| peaks.iter().map(|x| x.ratio).fold(0.0, f64::max);
    assert!(worst(&r.velocity) <= 1.0 + 1e-6);
    assert!(worst(&r.acceleration) <= 1.0 + 1e-6);
    assert!(worst(&r.jerk) <= 1.01);
}

#[test]
fn a_clone_taken_mid_program_plans_the_same_rest() {
    // The daemon replans from clones (snapshots): a clone must carry the whole state, the
    // window's intervals after the executed ones included, and nothing of what it dropped.
    // A dense program through a 200-segment window drops (and compacts) many intervals.
    let mut text = Vec::new();
    contour_samples::dense_finishing(&mut text, 3000).unwrap();
    let inputs = common::inputs(&text);
    let mut p = Planner::new(common::machine(), 200);
    let mut next = 0;
    // Feeds from input `next` on as the planner asks; the next piece.
    let step = |p: &mut Planner, next: &mut usize| {
        while p.wants_input() {
            match inputs.get(*next) {
                Some(Input::Segment(s)) => p.push_segment(s.clone()).unwrap(),
                Some(other) => p.push_input(other.clone()).unwrap(),
                None => p.finish(),
            }
            *next += 1;
        }
        p.next_piece()
    };
    let mut t = 0.0;
    while t < 3.0 {
        t = step(&mut p, &mut next).expect("the program is longer").t1_s;
    }
    let (mut copy, mut copy_next) = (p.clone(), next);
    let mut compared = 0;
    while let Some(a) = step(&mut p, &mut next) {
        let b = step(&mut copy, &mut copy_next).expect("the copy ends with the original");
        assert_eq!(
            (a.t0_s, a.t1_s, a.s0_mm, a.v0_mm_s, a.a0_mm_s2, a.jerk_mm_s3),
            (b.t0_s, b.t1_s, b.s0_mm, b.v0_mm_s, b.a0_mm_s2, b.jerk_mm_s3)
        );
        compared += 1;
    }
    assert!(step(&mut copy, &mut copy_next).is_none());
    assert!(compared > 1000, "{compared} pieces after the clone");
}
