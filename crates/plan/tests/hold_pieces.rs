//! A feed hold's braking comes out in pieces of at most 2 ms (the planner's longest piece), so
//! that a resume, an abort or an override during the braking acts as soon as anywhere else:
//! the daemon cuts its queued motion at piece boundaries. The split changes nothing but the
//! boundaries: the pieces of one braking phase continue one cubic.

mod common;

use common::{PERIOD, limits, loaded, pull_all, pull_until, samples};
use contour_plan::offline::sample;
use contour_plan::{Piece, verify};

/// The planner's longest piece, s.
const MAX_PIECE_S: f64 = 0.002;

/// 200 mm at 100 mm/s, at 40 mm/s, and as a rapid (500 mm/s); lines and arcs at 50 mm/s.
const PROGRAMS: [&[u8]; 4] = [
    b"G21 G90 G1 X200 F6000\nM2\n",
    b"G21 G90 G1 X200 F2400\nM2\n",
    b"G21 G90 G0 X400\nM2\n",
    b"G21 G90 G17 G1 X10 F3000\nG2 X30 Y0 I10 J0\nG1 X40\nG3 X40 Y20 I0 J10\nG1 X0\nM2\n",
];

/// Hold times, s: while accelerating, at the feed, in the arcs, and braking for the sharp
/// corner at the end of the first arc.
const HOLD_AT_S: [f64; 4] = [0.03, 0.13, 0.5, 0.9];

/// Velocity, acceleration and jerk (to 1 %) within the limits; the end point too when `ends`.
fn assert_dynamics(pieces: &[Piece], path: &contour_plan::Path, ends: bool, name: &str) {
    let (pos, _) = samples(pieces);
    let r = verify::verify(&pos, PERIOD, path, &limits());
    if ends {
        if let Err(v) = r.within(1e-6, 1e-6, 0.01, 1e-6, 1e-9) {
            panic!("{name}: {v:?}");
        }
        return;
    }
    let worst = |peaks: &[verify::Peak; 6]| peaks.iter().map(|x| x.ratio).fold(0.0, f64::max);
    assert!(worst(&r.velocity) <= 1.0 + 1e-6, "{name}: velocity");
    assert!(worst(&r.acceleration) <= 1.0 + 1e-6, "{name}: acceleration");
    assert!(worst(&r.jerk) <= 1.01, "{name}: jerk");
}

#[test]
fn a_holds_braking_comes_in_pieces_of_at_most_2_ms_and_ends_at_rest() {
    for (i, text) in PROGRAMS.iter().enumerate() {
        for t_hold in HOLD_AT_S {
            let name = format!("program {i}, hold at {t_hold} s");
            let (mut p, path) = loaded(text);
            let mut pieces = Vec::new();
            if !pull_until(&mut p, &mut pieces, t_hold) {
                continue;
            }
            let from = pieces.len();
            let (_, v_hold, _) = pieces[from - 1].state_at(pieces[from - 1].t1_s);
            assert!(v_hold > 1.0, "{name}: moving at the hold ({v_hold} mm/s)");
            p.hold();
            pull_all(&mut p, &mut pieces);
            let held = &pieces[from..];
            assert!(held.len() >= 2, "{name}: {} pieces", held.len());
            for q in held {
                let len = q.t1_s - q.t0_s;
                assert!(
                    len <= MAX_PIECE_S * (1.0 + 1e-9),
                    "{name}: a piece of {len} s at {} s",
                    q.t0_s
                );
            }
            // Contiguous, and the last one ends at rest.
            assert!(held.windows(2).all(|w| w[0].t1_s == w[1].t0_s), "{name}");
            let last = held.last().unwrap();
            let (_, v_end, a_end) = last.state_at(last.t1_s);
            assert!(
                v_end.abs() < 1e-9 && a_end.abs() < 1e-6,
                "{name}: {v_end} {a_end}"
            );
            assert!(p.idle() && !p.done(), "{name}: held, not finished");
            assert_dynamics(&pieces, &path, false, &name);
        }
    }
}

#[test]
fn the_pieces_of_a_braking_phase_continue_one_cubic() {
    let (mut p, _) = loaded(PROGRAMS[0]);
    let mut pieces = Vec::new();
    pull_until(&mut p, &mut pieces, 0.5);
    let from = pieces.len();
    p.hold();
    pull_all(&mut p, &mut pieces);
    // Each run of pieces with one jerk on one segment, evaluated from the run's first piece,
    // gives the positions of its pieces at every cycle.
    let held = &pieces[from..];
    let mut runs = 0;
    let mut start = 0;
    while start < held.len() {
        let first = &held[start];
        let mut end = start + 1;
        while end < held.len()
            && held[end].jerk_mm_s3 == first.jerk_mm_s3
            && std::sync::Arc::ptr_eq(&held[end].segment, &first.segment)
        {
            end += 1;
        }
        if end - start >= 2 {
            runs += 1;
            let whole = Piece {
                t1_s: held[end - 1].t1_s,
                ..first.clone()
            };
            let k0 = (first.t0_s / PERIOD).ceil() as u64;
            let k1 = (whole.t1_s / PERIOD).floor() as u64;
            let mut cursor = 0;
            for k in k0..=k1 {
                let split = sample(&held[start..end], k, PERIOD, &mut cursor).unwrap();
                let one = whole.sample(k as f64 * PERIOD);
                let d = (split.position[0] - one.position[0]).abs();
                assert!(d < 1e-9, "cycle {k}: {d} mm apart");
                assert!(
                    (split.speed_mm_s - one.speed_mm_s).abs() < 1e-9,
                    "cycle {k}"
                );
            }
        }
        start = end;
    }
    assert!(runs >= 2, "the braking's phases are split ({runs} runs)");
}

#[test]
fn a_resume_during_the_braking_acts_within_a_piece_and_finishes_within_the_limits() {
    for (i, text) in PROGRAMS.iter().enumerate() {
        let name = format!("program {i}");
        let (mut p, path) = loaded(text);
        let mut pieces = Vec::new();
        pull_until(&mut p, &mut pieces, 0.5);
        p.hold();
        // 10 ms into the braking.
        let t_hold = pieces.last().unwrap().t1_s;
        pull_until(&mut p, &mut pieces, t_hold + 0.010);
        let t_resume = pieces.last().unwrap().t1_s;
        assert!(t_resume <= t_hold + 0.010 + MAX_PIECE_S, "{name}");
        let (_, v, _) = pieces.last().unwrap().state_at(t_resume);
        assert!(v > 1.0, "{name}: still braking at the resume ({v} mm/s)");
        p.resume();
        // The planner had planned at most one piece past the last one handed out: from there
        // on, the acceleration rises (the braking is given up).
        assert!(
            p.time_s() <= t_resume + MAX_PIECE_S * (1.0 + 1e-9),
            "{name}"
        );
        pull_all(&mut p, &mut pieces);
        assert!(p.done(), "{name}: finished");
        let (_, speed) = samples(&pieces);
        let k_resume = ((t_resume + MAX_PIECE_S) / PERIOD).ceil() as usize;
        // The speed falls for as long as the deceleration built in the braking (10 ms at
        // most) takes to ramp out, then rises.
        let k_rise = (k_resume..speed.len() - 1)
            .find(|&k| speed[k + 1] > speed[k])
            .expect("the speed rises again");
        assert!(
            k_rise <= k_resume + (0.012 / PERIOD) as usize,
            "{name}: the speed rises at {} s, the resume was at {t_resume} s",
            k_rise as f64 * PERIOD
        );
        assert_dynamics(&pieces, &path, true, &name);
    }
}

#[test]
fn an_abort_during_the_braking_keeps_the_braking_and_stops() {
    let (mut held, _) = loaded(PROGRAMS[0]);
    let mut before = Vec::new();
    pull_until(&mut held, &mut before, 0.5);
    let mut aborted = held.clone();
    let mut want = Vec::new();
    held.hold();
    pull_all(&mut held, &mut want);
    let mut got = Vec::new();
    aborted.hold();
    pull_until(&mut aborted, &mut got, 0.510);
    aborted.abort();
    pull_all(&mut aborted, &mut got);
    assert!(aborted.done(), "aborted: done");
    let key = |x: &Piece| (x.t0_s, x.t1_s, x.s0_mm, x.jerk_mm_s3);
    let got: Vec<_> = got.iter().map(key).collect();
    let want: Vec<_> = want.iter().map(key).collect();
    assert_eq!(got, want, "the abort follows the hold's braking");
}

#[test]
fn a_hold_while_braking_for_a_sharp_corner_stops_on_the_path_before_it() {
    // The first arc ends at (30, 0) going -Y; the line after it goes +X: the planner stops
    // there. A hold's braking at the window's smallest budgets would run past the corner.
    let text = PROGRAMS[3];
    let mut held = 0;
    for n in 0..60 {
        let t_hold = 0.80 + 0.0025 * n as f64;
        let name = format!("hold at {t_hold} s");
        let (mut p, path) = loaded(text);
        let mut pieces = Vec::new();
        pull_until(&mut p, &mut pieces, t_hold);
        let last = pieces.last().unwrap();
        let (_, v, _) = last.state_at(last.t1_s);
        if last.segment.line != 2 || v < 1.0 {
            continue;
        }
        held += 1;
        p.hold();
        pull_all(&mut p, &mut pieces);
        let end = pieces.last().unwrap();
        assert_eq!(end.segment.line, 2, "{name}: stopped on the arc");
        let at = end.sample(end.t1_s).position;
        assert!(at[0] <= 30.0 + 1e-9, "{name}: stopped at {at:?}");
        assert_dynamics(&pieces, &path, false, &name);
    }
    assert!(held >= 20, "{held} holds on the arc");
}

/// A hold anywhere in the sample programs stays within the limits: its braking takes the
/// budgets of the intervals it crosses (not the smallest of the whole window, which made it
/// run through corners), and lands on an exact stop, a sharp corner or a lower ceiling it
/// would otherwise cross too fast.
#[test]
fn holds_in_the_sample_programs_stay_within_the_limits() {
    let mut held = 0;
    for f in common::sample_programs() {
        let text = std::fs::read(&f).unwrap();
        for t_hold in [0.03, 0.05, 0.13, 0.31, 0.5, 0.77, 1.0, 1.7] {
            let (mut p, path) = loaded(&text);
            let mut pieces = Vec::new();
            if !pull_until(&mut p, &mut pieces, t_hold) {
                continue;
            }
            held += 1;
            p.hold();
            pull_all(&mut p, &mut pieces);
            let name = format!("{} held at {t_hold} s", f.display());
            assert_dynamics(&pieces, &path, false, &name);
        }
    }
    assert!(held >= 60, "{held} holds");
}
