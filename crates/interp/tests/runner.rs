//! The real-time loop on real threads and the real clock. Nothing here asserts on wall-clock
//! latency (a shared VM wakes up milliseconds late); the assertions are on counts and data.

mod common;

use common::*;
use contour_interp::{
    DelayHook, FLAG_END, FLAG_LATE, FLAG_STARVED, NoHook, Published, RtConfig, Runner, Sample,
    Sink, StopReason, VecSink, channel, spawn,
};
use contour_plan::Piece;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Duration;

/// 1 ms: the test programs last about 1 s.
const T: f64 = 1e-3;

#[test]
fn late_wakeups_publish_every_cycle_once_and_bit_identical() {
    let segments = program_segments();
    let pieces = program(&segments);
    let (mut feeder, sampler) = channel(pieces.len() + 1, T, [0.0; 6]);
    for p in &pieces {
        feeder.push(p.clone()).unwrap();
    }
    feeder.end().unwrap();
    let n = end_cycle(&pieces, T) + 1;
    // Every 40th cycle takes 4.5 periods: each forces an overrun and a catch-up burst.
    let hook = DelayHook {
        every: 40,
        delay: Duration::from_micros(4500),
    };
    let stop = Arc::new(AtomicBool::new(false));
    let sink = VecSink::with_capacity(n as usize + 10);
    let handle = spawn(RtConfig::unprivileged(), sampler, sink, hook, stop).unwrap();
    let (stats, sampler, sink) = handle.join().unwrap();

    assert_eq!(stats.stop, StopReason::End);
    assert_eq!(stats.cycles, n);
    assert_eq!(sink.dropped(), 0);
    let records = sink.records();
    assert_eq!(records.len() as u64, n);
    assert_contiguous(records);
    assert!(
        stats.overruns > 0,
        "delays did not cause overruns: {stats:?}"
    );
    assert!(
        stats.late_cycles > 0 && stats.max_burst > 1,
        "no catch-up: {stats:?}"
    );
    assert!(stats.wakeups < stats.cycles);
    assert_eq!(stats.starved_cycles, 0);
    assert_eq!(stats.lost_returns, 0);
    assert_eq!(stats.compute_ns.count, n);
    assert_eq!(stats.latency_ns.count, stats.wakeups);
    let late = records.iter().filter(|r| r.flags & FLAG_LATE != 0).count() as u64;
    assert_eq!(late, stats.late_cycles);
    for r in records {
        assert_bits_eq(
            &r.sample,
            &offline(&pieces, r.k, T),
            &format!("cycle {}", r.k),
        );
        assert_eq!(
            r.flags & !FLAG_LATE,
            if r.k == n - 1 { FLAG_END } else { 0 }
        );
    }
    let end = records.last().unwrap();
    assert!(same_point(&end.sample.position, &segments[2].end));
    assert!(sampler.is_ended());
    eprintln!("late wake-ups: {stats:#?}");
}

/// Counts what it publishes, for the feeder thread to watch.
struct CountingSink {
    inner: VecSink,
    published: Arc<AtomicU64>,
}

impl Sink for CountingSink {
    fn publish(&mut self, k: u64, sample: &Sample, flags: u32) {
        self.inner.publish(k, sample, flags);
        self.published.store(k + 1, Ordering::Release);
    }
}

#[test]
fn late_feeding_starves_then_continues_without_gaps() {
    let segments = program_segments();
    let first = rest_to_rest(&segments[0], 0.0);
    let t_first = first.last().unwrap().t1_s;
    // What the planner sends late starts with a 2 s dwell where the first segment stopped,
    // long enough to cover the wait below however slow the machine is.
    let mut rest = vec![dwell(&segments[1], t_first, 2.0)];
    for seg in &segments[1..] {
        let t0 = rest.last().unwrap().t1_s;
        rest.extend(rest_to_rest(seg, t0));
    }
    let all: Vec<Piece> = first.iter().chain(&rest).cloned().collect();
    let n = end_cycle(&all, T) + 1;

    let (mut feeder, sampler) = channel(64, T, [0.0; 6]);
    for p in &first {
        feeder.push(p.clone()).unwrap();
    }
    let published = Arc::new(AtomicU64::new(0));
    let sink = CountingSink {
        inner: VecSink::with_capacity(n as usize + 10),
        published: published.clone(),
    };
    let stop = Arc::new(AtomicBool::new(false));
    let handle = spawn(RtConfig::unprivileged(), sampler, sink, NoHook, stop).unwrap();

    // Feed the rest only once the loop has starved for at least 30 cycles.
    let k_stop = end_cycle(&first, T);
    let starve_at_least = 30;
    while published.load(Ordering::Acquire) < k_stop + starve_at_least {
        std::thread::sleep(Duration::from_millis(1));
    }
    for p in &rest {
        feeder.push(p.clone()).unwrap();
    }
    feeder.end().unwrap();
    let (stats, _sampler, sink) = handle.join().unwrap();
    feeder.reclaim();

    assert_eq!(stats.stop, StopReason::End);
    let records = sink.inner.records();
    assert_eq!(records.len() as u64, n);
    assert_contiguous(records);
    assert!(stats.starved_cycles >= starve_at_least, "{stats:?}");
    let starved: Vec<&Published> = records
        .iter()
        .filter(|r| r.flags & FLAG_STARVED != 0)
        .collect();
    assert_eq!(starved.len() as u64, stats.starved_cycles);
    // The starved cycles are one run, right after the first segment ended.
    assert_eq!(starved[0].k, k_stop);
    assert_eq!(starved.last().unwrap().k, k_stop + stats.starved_cycles - 1);
    for r in &starved {
        assert!(same_point(&r.sample.position, &segments[0].end));
        assert_eq!(r.sample.velocity, [0.0; 6]);
        assert_eq!(r.sample.acceleration, [0.0; 6]);
    }
    for r in records.iter().filter(|r| r.flags & FLAG_STARVED == 0) {
        assert_bits_eq(&r.sample, &offline(&all, r.k, T), &format!("cycle {}", r.k));
    }
    let end = records.last().unwrap();
    assert!(end.flags & FLAG_END != 0 && same_point(&end.sample.position, &segments[2].end));
}

#[test]
fn the_stop_flag_ends_the_loop() {
    let seg = line(1, [0.0; 6], [1000.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let (mut feeder, mut sampler) = channel(4, T, [0.0; 6]);
    feeder.push(dwell(&seg, 0.0, 1e6)).unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let stopper = {
        let stop = stop.clone();
        std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(50));
            stop.store(true, Ordering::Relaxed);
        })
    };
    let mut sink = VecSink::with_capacity(100_000);
    let mut runner = Runner::new(RtConfig::unprivileged());
    let stats = runner.run(&mut sampler, &mut sink, &stop);
    stopper.join().unwrap();
    assert_eq!(stats.stop, StopReason::Stopped);
    assert!(stats.cycles > 0);
    assert_eq!(sink.records().len() as u64, stats.cycles);
    assert_contiguous(sink.records());
    assert!(sink.records().iter().all(|r| r.flags & !FLAG_LATE == 0));
    assert_eq!(runner.compute_histogram().count(), stats.cycles);
    assert_eq!(runner.latency_histogram().count(), stats.wakeups);
}

#[test]
fn rt_setup_reports_what_this_machine_permits() {
    let segments = program_segments();
    let pieces = rest_to_rest(&segments[0], 0.0);
    let (mut feeder, mut sampler) = channel(16, T, [0.0; 6]);
    for p in &pieces {
        feeder.push(p.clone()).unwrap();
    }
    feeder.end().unwrap();
    let config = RtConfig {
        fifo_priority: Some(50),
        lock_memory: true,
        cpu: Some(0),
        warn: true,
    };
    let stop = AtomicBool::new(false);
    let mut sink = VecSink::with_capacity(1000);
    // On a thread of its own: the scheduling class stays with the thread.
    let stats = std::thread::scope(|s| {
        s.spawn(|| Runner::new(config).run(&mut sampler, &mut sink, &stop))
            .join()
            .unwrap()
    });
    eprintln!("real-time setup on this machine: {:?}", stats.rt);
    eprintln!(
        "latency p50 {} ns, p99 {} ns, max {} ns; compute p50 {} ns, max {} ns; {} overruns in {} wake-ups",
        stats.latency_ns.p50_ns,
        stats.latency_ns.p99_ns,
        stats.latency_ns.max_ns,
        stats.compute_ns.p50_ns,
        stats.compute_ns.max_ns,
        stats.overruns,
        stats.wakeups
    );
    assert_eq!(stats.stop, StopReason::End);
    assert_contiguous(sink.records());
    assert_eq!(
        stats.rt.degraded,
        stats.rt.fifo_priority.is_none() || !stats.rt.memory_locked || stats.rt.cpu.is_none()
    );
}

#[test]
fn cpu_time_and_context_switches_are_measured_per_run() {
    let segments = program_segments();
    let pieces = rest_to_rest(&segments[0], 0.0);
    let run = |cpu_time: bool| {
        let (mut feeder, mut sampler) = channel(pieces.len() + 1, T, [0.0; 6]);
        for p in &pieces {
            feeder.push(p.clone()).unwrap();
        }
        feeder.end().unwrap();
        let mut sink = VecSink::with_capacity(5000);
        let stop = AtomicBool::new(false);
        std::thread::scope(|s| {
            s.spawn(|| {
                let mut runner = Runner::new(RtConfig::unprivileged()).measure_cpu_time(cpu_time);
                let stats = runner.run(&mut sampler, &mut sink, &stop);
                (stats, runner.compute_cpu_histogram().count())
            })
            .join()
            .unwrap()
        })
    };
    let (plain, recorded) = run(false);
    assert_eq!(plain.stop, StopReason::End);
    assert_eq!(plain.compute_cpu_ns, None);
    assert_eq!(recorded, 0);
    let (measured, recorded) = run(true);
    assert_eq!(measured.cycles, plain.cycles);
    let cpu = measured.compute_cpu_ns.expect("CPU time asked for");
    assert_eq!((cpu.count, recorded), (measured.cycles, measured.cycles));
    // The thread CPU clock advances while the cycle computes (it includes its own read).
    assert!(cpu.min_ns > 0 && cpu.max_ns >= cpu.p50_ns, "{cpu:?}");
    // Every sleep to a deadline still ahead gives the CPU up: a voluntary switch.
    for stats in [plain, measured] {
        let s = stats.context_switches;
        assert!(
            s.voluntary > 0 && s.voluntary <= stats.wakeups + 1,
            "{stats:?}"
        );
    }
    // This test binary keeps the system allocator: the loop says so, and counts nothing.
    assert!(!measured.alloc.rt_alloc);
    assert_eq!(
        (measured.alloc.pool_allocations, measured.alloc.fallbacks),
        (0, 0)
    );
}
