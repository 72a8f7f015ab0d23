//! `contour bench` end to end: the JSON report has its fields, the loop ran, and the
//! percentiles are ordered. Latency values are never asserted (they depend on the machine).

use std::process::Command;

fn contour(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_contour"))
        .args(args)
        .output()
        .expect("run contour");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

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
    let (code, out, err) = contour(&["bench", "--seconds", "1", "--json"]);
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
}

#[test]
fn bench_rejects_a_bad_duration() {
    let (code, _, err) = contour(&["bench", "--seconds", "0"]);
    assert_eq!(code, 2, "{err}");
}
