//! `contour bench` end to end: the JSON report and the table have their fields, the loop ran,
//! and the percentiles are ordered. Latency values are never asserted (they depend on the
//! machine).

mod common;

use common::{Ran, contour};

/// The percentiles of `v[key]` exist, are numbers and are ordered.
fn ordered(v: &serde_json::Value, key: &str) {
    let s = &v[key];
    let names = ["p50", "p99", "p99_9", "p99_99", "max"];
    let values: Vec<f64> = names
        .iter()
        .map(|n| {
            s[n].as_f64()
                .unwrap_or_else(|| panic!("{key}.{n} missing or not a number: {s}"))
        })
        .collect();
    for (w, n) in values.windows(2).zip(names.windows(2)) {
        assert!(w[0] <= w[1], "{key}: {} {} > {} {}", n[0], w[0], n[1], w[1]);
    }
    assert!(values[0] >= 0.0, "{key}: {s}");
}

#[test]
fn bench_json_reports_ordered_percentiles() {
    let Ran {
        code,
        stdout: out,
        stderr: err,
    } = contour(&["bench", "--seconds", "1", "--json"]);
    assert_eq!(code, 0, "stderr: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"));
    assert!(v["blocks"].as_u64().unwrap() > 0, "{v}");
    assert!(v["path_length_mm"].as_f64().unwrap() > 0.0, "{v}");
    assert!(v["duration_s"].as_f64().unwrap() > 0.0, "{v}");
    assert!(v["period_us"].as_f64().unwrap() > 0.0, "{v}");
    assert!(v["cycles"].as_u64().unwrap() > 0, "{v}");
    assert!(v["overruns"].is_u64(), "{v}");
    assert!(v["starved_cycles"].is_u64(), "{v}");
    assert!(v["late_cycles"].is_u64(), "{v}");
    assert!(v["rt"]["memory_locked"].is_boolean(), "{v}");
    ordered(&v, "compute_us");
    ordered(&v, "latency_us");
    let cycles = v["cycles"].as_u64().unwrap();
    assert_eq!(v["compute_us"]["count"].as_u64(), Some(cycles), "{v}");
    assert!(
        v["compute_cpu_us"].is_null(),
        "CPU time without --cpu-time: {v}"
    );
    assert!(
        v["breakdown"].is_null(),
        "breakdown without --breakdown: {v}"
    );
    // The loop sleeps between cycles: each sleep gives the CPU up.
    assert!(
        v["context_switches"]["voluntary"].as_u64().unwrap() > 0,
        "{v}"
    );
    assert!(v["context_switches"]["involuntary"].is_u64(), "{v}");
    // The binary installs the real-time allocator, and the benchmark's loop (sampler and a
    // sink keeping the last setpoint) allocates nothing at all.
    assert_eq!(v["alloc"]["rt_alloc"], true, "{v}");
    assert_eq!(v["alloc"]["pool_allocations"], 0, "{v}");
    assert_eq!(v["alloc"]["fallbacks"], 0, "{v}");
    assert!(
        v["target"]["cycles_over"].as_u64().unwrap() <= cycles,
        "{v}"
    );
    assert!(v["target"]["met"].is_boolean(), "{v}");
    let noise = &v["noise"];
    assert!(noise["spin_s"].as_f64().unwrap() >= 0.25, "{noise}");
    let gaps = noise["interruption_us"]["count"].as_u64().unwrap();
    assert!(noise["over_target"].as_u64().unwrap() <= gaps, "{noise}");
    if gaps > 0 {
        ordered(noise, "interruption_us");
        assert!(
            noise["interruption_us"]["min"].as_f64().unwrap() >= 1.0,
            "{noise}"
        );
    }
    let lost = noise["lost_share"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&lost), "{noise}");
    assert!(
        noise["expected_cycles_over_target"].as_f64().unwrap() >= 0.0,
        "{noise}"
    );
}

#[test]
fn bench_measures_cpu_time_when_asked() {
    let Ran {
        code,
        stdout: out,
        stderr: err,
    } = contour(&["bench", "--seconds", "0.5", "--json", "--cpu-time"]);
    assert_eq!(code, 0, "stderr: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"));
    ordered(&v, "compute_cpu_us");
    assert_eq!(v["compute_cpu_us"]["count"], v["cycles"], "{v}");
    ordered(&v, "compute_us");
}

#[test]
fn bench_breaks_the_compute_down_by_kind_of_cycle() {
    let Ran {
        code,
        stdout: out,
        stderr: err,
    } = contour(&["bench", "--seconds", "0.5", "--json", "--breakdown"]);
    assert_eq!(code, 0, "stderr: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"));
    let b = &v["breakdown"];
    let kinds = [
        "plain",
        "prefetching",
        "switch_same_segment",
        "switch_new_segment",
        "catch_up",
    ];
    let counted: u64 = kinds
        .iter()
        .map(|k| b[k]["count"].as_u64().unwrap_or_else(|| panic!("{k}: {b}")))
        .sum();
    assert_eq!(Some(counted), v["cycles"].as_u64(), "{v}");
    assert!(b["plain"]["count"].as_u64().unwrap() > 0, "{b}");
    // The built-in program switches pieces every few cycles and segments within a second.
    assert!(
        b["switch_same_segment"]["count"].as_u64().unwrap() > 0,
        "{b}"
    );
    assert!(
        b["switch_new_segment"]["count"].as_u64().unwrap() > 0,
        "{b}"
    );
    let over: u64 = kinds
        .iter()
        .map(|k| b[k]["over_target"].as_u64().unwrap())
        .sum();
    assert_eq!(Some(over), v["target"]["cycles_over"].as_u64(), "{v}");
    let Ran {
        code,
        stdout: out,
        stderr: err,
    } = contour(&["bench", "--seconds", "0.2", "--breakdown"]);
    assert_eq!(code, 0, "stderr: {err}");
    assert!(out.contains("\nswitch, new segment "), "{out}");
}

#[test]
fn bench_table_has_its_rows() {
    let Ran {
        code,
        stdout: out,
        stderr: err,
    } = contour(&["bench", "--seconds", "0.5", "--cpu-time"]);
    assert_eq!(code, 0, "stderr: {err}");
    let starts = |prefix: &str| out.lines().any(|l| l.starts_with(prefix));
    for prefix in [
        "µs ",
        "compute ",
        "compute, CPU time ",
        "wake-up latency ",
        "context switches of the loop's thread: ",
        "allocations in the loop: 0 from the real-time pool, 0 reached the system allocator",
        "target compute p99.99 <= 2.000 µs: ",
        "machine noise: spinning 0.250 s",
    ] {
        assert!(starts(prefix), "no line starting with {prefix:?}:\n{out}");
    }
    let header: Vec<&str> = out
        .lines()
        .find(|l| l.starts_with("µs "))
        .unwrap()
        .split_whitespace()
        .collect();
    assert_eq!(header, ["µs", "p50", "p99", "p99.9", "p99.99", "max"]);
}

#[test]
fn bench_rejects_a_bad_duration() {
    let Ran {
        code, stderr: err, ..
    } = contour(&["bench", "--seconds", "0"]);
    assert_eq!(code, 2, "{err}");
}
