//! The real-time loop's statistics in the summaries of `contour run`, `contour bench` and
//! `contour daemon` (its reports and status): the loop's timing as JSON, histograms in
//! microseconds, the real-time allocator's counts, and the warning when the loop reached the
//! system allocator.

use contour_engine::Timing;
use contour_interp::Summary;
use contour_interp::rt_alloc::LoopAlloc;
use serde_json::{Value, json};

/// A histogram summary in microseconds.
pub fn micros(s: &Summary) -> Value {
    let us = |ns: u64| ns as f64 * 1e-3;
    json!({
        "count": s.count,
        "min": us(s.min_ns),
        "mean": s.mean_ns * 1e-3,
        "p50": us(s.p50_ns),
        "p99": us(s.p99_ns),
        "p99_9": us(s.p99_9_ns),
        "p99_99": us(s.p99_99_ns),
        "max": us(s.max_ns),
    })
}

/// The loop's timing: cycles, overruns, late and starved cycles, the longest burst, compute
/// and latency in µs, and the allocations when known.
pub fn timing_json(t: &Timing) -> Value {
    let mut v = json!({
        "cycles": t.cycles,
        "overruns": t.overruns,
        "late_cycles": t.late_cycles,
        "max_burst": t.max_burst,
        "starved_cycles": t.starved_cycles,
        "compute_us": micros(&t.compute_ns),
        "latency_us": micros(&t.latency_ns),
    });
    if let Some(a) = &t.alloc {
        v["alloc"] = alloc_json(a);
    }
    v
}

/// The real-time allocator's counts of a loop, as JSON.
pub fn alloc_json(a: &LoopAlloc) -> Value {
    json!({
        "rt_alloc": a.rt_alloc,
        "pool_allocations": a.pool_allocations,
        "fallbacks": a.fallbacks,
    })
}

/// Warns on stderr when the loop reached the system allocator, or ran without the real-time
/// allocator.
pub fn warn_alloc(a: &LoopAlloc) {
    if !a.rt_alloc {
        eprintln!(
            "contour: warning: the real-time allocator is not installed: allocations in the \
             real-time loop went to the system allocator"
        );
    } else if a.fallbacks > 0 {
        eprintln!(
            "contour: warning: {} allocator calls in the real-time loop reached the system \
             allocator (pool too small, or a consumer connected mid-run)",
            a.fallbacks
        );
    }
}
