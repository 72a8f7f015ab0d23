//! The per-cycle work allocates and frees nothing: this test binary's global allocator
//! (`contour_interp::counting_alloc`) counts, per thread, every allocation, reallocation and
//! deallocation.

mod common;

use common::*;
use contour_interp::counting_alloc::{Counting, calls};
use contour_interp::{Hook, RtConfig, Runner, Sink, StopReason, VecSink, channel};
use std::sync::atomic::AtomicBool;

#[global_allocator]
static GLOBAL: Counting = Counting;

const T: f64 = 125e-6;

#[test]
fn sampler_and_sink_allocate_nothing_per_cycle() {
    // The counter works: building a program allocates.
    let before = calls();
    let segments = program_segments();
    let pieces = program(&segments);
    assert!(calls() > before);

    let (mut feeder, mut sampler) = channel(4, T, [0.0; 6]);
    let mut sink = VecSink::with_capacity(20_000);
    let mut queue = pieces.iter().cloned();
    let mut per_cycle = 0;
    let mut cycles = 0;
    let mut starved = 0;
    let mut ended = false;
    let mut k = 0;
    loop {
        // Non-real-time side, not counted: top the ring up (and drop returned pieces), except
        // for a while in the middle, to go through starvation too.
        if !(1000..4000).contains(&k) {
            while feeder.free_slots() > 0 && !ended {
                match queue.next() {
                    Some(p) => feeder.push(p).unwrap(),
                    None => {
                        feeder.end().unwrap();
                        ended = true;
                    }
                }
            }
        }
        // The real-time work of one cycle.
        let c0 = calls();
        let out = sampler.step(k);
        sink.publish(k, &out.sample, out.flags);
        per_cycle += calls() - c0;

        cycles += 1;
        starved += u64::from(out.is_starved());
        k += 1;
        if out.is_end() {
            break;
        }
    }
    // After the end too.
    let c0 = calls();
    for k in k..k + 1000 {
        let out = sampler.step(k);
        sink.publish(k, &out.sample, out.flags);
    }
    per_cycle += calls() - c0;

    assert!(cycles > 5000, "only {cycles} cycles");
    assert!(starved > 0, "the starvation phase did not happen");
    assert_eq!(sink.dropped(), 0);
    assert_eq!(per_cycle, 0, "allocator calls in {cycles} cycles");
}

/// Records the thread's allocator-call count at the first and the last cycle.
#[derive(Default)]
struct Probe {
    first: Option<u64>,
    last: u64,
}

impl Hook for Probe {
    fn after_cycle(&mut self, _k: u64) {
        let c = calls();
        self.first.get_or_insert(c);
        self.last = c;
    }
}

#[test]
fn the_loop_allocates_nothing_after_setup() {
    // Everything between the hook of cycle 0 and the hook of the last cycle: sleeping, the
    // clock, the histograms, the sampler and the sink, on the loop's own thread.
    let segments = program_segments();
    let pieces = program(&segments);
    let (mut feeder, mut sampler) = channel(pieces.len() + 1, 1e-3, [0.0; 6]);
    for p in &pieces {
        feeder.push(p.clone()).unwrap();
    }
    feeder.end().unwrap();
    let mut sink = VecSink::with_capacity(5000);
    let mut probe = Probe::default();
    let stop = AtomicBool::new(false);
    let mut runner = Runner::new(RtConfig::unprivileged());
    let stats = std::thread::scope(|s| {
        s.spawn(|| runner.run_with_hook(&mut sampler, &mut sink, &stop, &mut probe))
            .join()
            .unwrap()
    });
    assert_eq!(stats.stop, StopReason::End);
    assert!(stats.cycles > 500);
    assert_eq!(
        probe.last - probe.first.unwrap(),
        0,
        "the loop allocated: {stats:?}"
    );
}
