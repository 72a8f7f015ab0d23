//! The hand-over with the real loop running beside the planning: [`Runner`] samples the
//! lead's source every 125 µs on its own thread, publishing its cycle count through the
//! real-time thread's hook, while this thread plans every millisecond and sends controls.
//! Whichever boundary a cut picks (that depends on where the loop is by then), the
//! setpoints before it are the queued ones, the tail is the reference's, every cycle is
//! published once, and the motion stays continuous and within the limits.

use super::{
    ControlAfter, LINES_AND_ARCS, Planning, assert_continuous, assert_one_per_cycle, assert_same,
    assert_verified, program, reference, sampled,
};
use crate::lead::first_cycle_at;
use crate::rt::{CycleHook, Phase};
use contour_interp::{RtConfig, Runner, Source, VecSink};
use contour_plan::lookahead::Planner;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Longest the run may take, wall clock.
const TIMEOUT: Duration = Duration::from_secs(60);

fn slower(p: &mut Planner) {
    p.set_override(0.7);
}

#[test]
fn with_the_loop_running_beside_it_a_cut_hands_over_at_its_cycle_bit_for_bit() {
    let p = program(LINES_AND_ARCS);
    let t = p.period_s();
    let plain = reference(&p, None);
    let cycles_max = 4 * (plain.last().unwrap().t1_s / t) as usize;
    let (mut m, mut source) = Planning::start(&p);
    let live = m.live.clone();
    live.set_phase(Phase::Running);
    let stop = AtomicBool::new(false);
    let (sink, effect, starved) = std::thread::scope(|s| {
        let looped = s.spawn(|| {
            let mut sink = VecSink::with_capacity(cycles_max);
            let mut hook = CycleHook::new(&live);
            let mut runner = Runner::new(RtConfig::unprivileged());
            runner.run_with_hook(&mut source, &mut sink, &stop, &mut hook);
            live.set_phase(Phase::Idle);
            (sink, source.starved_cycles())
        });
        let started = Instant::now();
        let mut effect = None;
        let (mut held, mut resumed) = (false, false);
        while live.phase() == Phase::Running {
            if started.elapsed() > TIMEOUT {
                stop.store(true, Ordering::Relaxed);
            }
            m.plan(true);
            let k = live.cycles();
            if effect.is_none() && k >= 6_000 {
                effect = Some(m.control(slower));
            } else if !held && k >= 12_000 {
                m.hold();
                held = true;
            } else if held && !resumed && k >= 16_000 {
                m.resume();
                resumed = true;
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        let (sink, starved) = looped.join().expect("the loop");
        (sink, effect.expect("the override was sent"), starved)
    });
    assert!(
        !stop.load(Ordering::Relaxed),
        "the program ended within {TIMEOUT:?}"
    );
    assert_eq!(sink.dropped(), 0);
    assert_eq!(starved, 0, "starved cycles");
    let records = sink.records();
    assert_one_per_cycle(records.iter().map(|r| r.k));
    let got: Vec<[f64; 6]> = records.iter().map(|r| r.sample.position).collect();
    let queued = sampled(&plain, t, got.len());
    let k_cut = effect.cut_s.map_or(effect.cycle, |c| first_cycle_at(c, t)) as usize;
    assert!(
        k_cut as u64 > effect.request_cycle,
        "the cut is ahead of the request"
    );
    assert_same(&got, &queued, 0..k_cut, "before the cut");
    if let Some(cut) = effect.cut_s {
        // The hold follows 0.75 s later: compare the tail up to half way there.
        let expected = sampled(
            &reference(
                &p,
                Some(ControlAfter {
                    after_s: cut,
                    control: slower,
                }),
            ),
            t,
            got.len(),
        );
        let until = k_cut + 3_000;
        assert_same(&got, &expected, k_cut..until, "the tail");
    }
    assert_continuous(&p, &got, "threads");
    assert_verified(&p, &got, true, "threads");
}
