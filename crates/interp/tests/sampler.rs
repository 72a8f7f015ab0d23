//! The sampler alone, stepped by hand (no thread, no clock): exact counts and bits.

mod common;

use common::*;
use contour_interp::{FLAG_END, FLAG_STARVED, Output, Sampler, channel};
use contour_plan::Piece;
use std::sync::Arc;

const T: f64 = 125e-6;

/// Steps until the end of the program (with a safety bound).
fn run_to_end(sampler: &mut Sampler, mut k: u64, out: &mut Vec<Output>) -> u64 {
    loop {
        let o = sampler.step(k);
        out.push(o);
        k += 1;
        if o.is_end() {
            return k;
        }
        assert!(k < 10_000_000, "no end of program");
    }
}

#[test]
fn samples_are_bit_identical_to_offline() {
    let segments = program_segments();
    let pieces = program(&segments);
    let (mut feeder, mut sampler) = channel(pieces.len() + 1, T, [0.0; 6]);
    for p in &pieces {
        feeder.push(p.clone()).unwrap();
    }
    feeder.end().unwrap();
    let mut out = Vec::new();
    let n = run_to_end(&mut sampler, 0, &mut out);
    assert_eq!(n, end_cycle(&pieces, T) + 1);
    for (k, o) in out.iter().enumerate() {
        assert_eq!(o.k, k as u64);
        assert_bits_eq(&o.sample, &offline(&pieces, o.k, T), &format!("cycle {k}"));
        let want = if k as u64 == n - 1 { FLAG_END } else { 0 };
        assert_eq!(o.flags, want, "flags of cycle {k}");
    }
    assert_eq!(sampler.starved_cycles(), 0);
    // The motion really moves: the middle of the program is far from the start.
    assert!(out[out.len() / 2].sample.speed_mm_s > 1.0);
}

#[test]
fn end_of_program_is_the_programmed_end_point() {
    // The last segment is an arc, whose curve end is computed (cos/sin) and so may differ
    // from the programmed end in the last bits: the end setpoint must be the programmed one.
    let segments = vec![
        line(1, [0.0; 6], [3.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        arc(
            2,
            [3.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [
                1.0 + 2.0 * 2.5_f64.cos(),
                2.0 * 2.5_f64.sin(),
                0.3,
                0.0,
                0.0,
                0.0,
            ],
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            false,
        ),
    ];
    let last = segments.last().unwrap().clone();
    let pieces = program(&segments);
    let (mut feeder, mut sampler) = channel(64, T, [0.0; 6]);
    for p in &pieces {
        feeder.push(p.clone()).unwrap();
    }
    feeder.end().unwrap();
    let mut out = Vec::new();
    let n = run_to_end(&mut sampler, 0, &mut out);
    let end = out.last().unwrap();
    assert_eq!(end.k, n - 1);
    assert_eq!(end.flags, FLAG_END);
    assert!(
        same_point(&end.sample.position, &last.end),
        "end {:?} is not the programmed {:?}",
        end.sample.position,
        last.end
    );
    assert_eq!(end.sample.velocity, [0.0; 6]);
    assert_eq!(end.sample.acceleration, [0.0; 6]);
    assert_eq!(end.sample.speed_mm_s, 0.0);
    assert_eq!(end.sample.line, 2);
    // Every later cycle repeats the end, at rest.
    for k in n..n + 100 {
        let o = sampler.step(k);
        assert_eq!(o.flags, FLAG_END);
        assert!(same_point(&o.sample.position, &last.end));
        assert_eq!(o.sample.velocity, [0.0; 6]);
    }
    // The cycle before the end was still moving toward it.
    assert!(out[out.len() - 2].flags == 0);
}

#[test]
fn starvation_holds_position_then_resumes() {
    let segments = program_segments();
    let first = rest_to_rest(&segments[0], 0.0);
    let t_first = first.last().unwrap().t1_s;
    // The planner was behind: what it sends next starts with a dwell where it had stopped.
    let mut rest = vec![dwell(&segments[1], t_first, 0.05)];
    for seg in &segments[1..] {
        let t0 = rest.last().unwrap().t1_s;
        rest.extend(rest_to_rest(seg, t0));
    }
    let all: Vec<Piece> = first.iter().chain(&rest).cloned().collect();

    let (mut feeder, mut sampler) = channel(64, T, [0.0; 6]);
    for p in &first {
        feeder.push(p.clone()).unwrap();
    }
    let k_stop = end_cycle(&first, T);
    let starve = 200;
    let mut out = Vec::new();
    for k in 0..k_stop + starve {
        out.push(sampler.step(k));
    }
    for o in &out[..k_stop as usize] {
        assert_eq!(o.flags, 0, "cycle {} starved early", o.k);
        assert_bits_eq(&o.sample, &offline(&all, o.k, T), "before starvation");
    }
    for o in &out[k_stop as usize..] {
        assert_eq!(o.flags, FLAG_STARVED, "cycle {}", o.k);
        assert!(same_point(&o.sample.position, &segments[0].end));
        assert_eq!(o.sample.velocity, [0.0; 6]);
        assert_eq!(o.sample.acceleration, [0.0; 6]);
        assert_eq!(o.sample.speed_mm_s, 0.0);
    }
    assert_eq!(sampler.starved_cycles(), starve);

    for p in &rest {
        feeder.push(p.clone()).unwrap();
    }
    feeder.end().unwrap();
    let n = run_to_end(&mut sampler, k_stop + starve, &mut out);
    assert_eq!(n, end_cycle(&all, T) + 1);
    assert_eq!(
        sampler.starved_cycles(),
        starve,
        "starved again after feeding"
    );
    for (k, o) in out.iter().enumerate() {
        assert_eq!(o.k, k as u64, "gap or duplicate");
        if !o.is_starved() {
            assert_bits_eq(&o.sample, &offline(&all, o.k, T), &format!("cycle {k}"));
        }
    }
    let last = out.last().unwrap();
    assert!(last.is_end() && same_point(&last.sample.position, &segments[2].end));
}

#[test]
fn used_pieces_go_back_to_the_feeder_to_be_dropped() {
    let segments = program_segments();
    let pieces = program(&segments);
    let (mut feeder, mut sampler) = channel(3, T, [0.0; 6]);
    let mut queue = pieces.clone().into_iter().peekable();
    let mut ended = false;
    let mut k = 0;
    let mut last = None;
    while last.is_none_or(|o: Output| !o.is_end()) {
        // The planner keeps the ring topped up (push drains the return ring first).
        while feeder.free_slots() > 0 {
            match queue.next() {
                Some(p) => feeder.push(p).unwrap(),
                None if !ended => {
                    feeder.end().unwrap();
                    ended = true;
                }
                None => break,
            }
        }
        feeder.reclaim();
        let o = sampler.step(k);
        assert!(!o.is_starved(), "cycle {k} starved with a full ring");
        assert_bits_eq(&o.sample, &offline(&pieces, k, T), "fed piecewise");
        last = Some(o);
        k += 1;
    }
    assert_eq!(sampler.lost_returns(), 0);
    // The sampler dropped nothing: every piece is either back in the return ring or was
    // dropped by the feeder; the segments are still referenced until the feeder reclaims.
    let held_by_test = 1 + pieces
        .iter()
        .filter(|p| Arc::ptr_eq(&p.segment, &segments[2]))
        .count();
    assert!(Arc::strong_count(&segments[2]) > held_by_test);
    assert!(feeder.reclaim() > 0);
    assert_eq!(Arc::strong_count(&segments[2]), held_by_test);
    drop(pieces);
    for seg in &segments {
        assert_eq!(Arc::strong_count(seg), 1);
    }
}

#[test]
fn before_the_first_piece_the_start_is_held() {
    let start = [1.0, 2.0, 3.0, 0.0, 0.0, 0.0];
    let (mut feeder, mut sampler) = channel(4, T, start);
    for k in 0..10 {
        let o = sampler.step(k);
        assert_eq!(o.flags, FLAG_STARVED);
        assert!(same_point(&o.sample.position, &start));
    }
    feeder.end().unwrap();
    let o = sampler.step(10);
    assert_eq!(o.flags, FLAG_END);
    assert!(same_point(&o.sample.position, &start));
    assert_eq!(sampler.starved_cycles(), 10);
    assert!(sampler.is_ended());
}

#[test]
fn a_full_ring_gives_the_piece_back() {
    let segments = program_segments();
    let pieces = program(&segments);
    let (mut feeder, sampler) = channel(2, T, [0.0; 6]);
    assert_eq!(feeder.capacity(), 2);
    feeder.push(pieces[0].clone()).unwrap();
    feeder.push(pieces[1].clone()).unwrap();
    let back = feeder.push(pieces[2].clone()).unwrap_err();
    assert_eq!(back.t0_s, pieces[2].t0_s);
    assert!(feeder.end().is_err());
    assert_eq!(sampler.queued(), 2);
    drop(sampler);
    assert!(feeder.is_abandoned());
}
