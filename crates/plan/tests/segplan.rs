//! Blending plus the segment planner: inside the blend tolerance of the programmed path, within
//! every axis limit, faster than stopping at every corner, exact at the end.

mod common;

use common::{PERIOD, limits, programmed};
use contour_plan::{blend, segplan, stopgo, verify};

/// Plans with blending, samples, verifies against the programmed path; returns the duration.
fn run(text: &[u8], name: &str) -> f64 {
    let prog = programmed(text);
    let path = blend::split_curves(&blend::blend_corners(&prog));
    let plan = segplan::plan(&path, &limits(), PERIOD, 0.001).unwrap();
    let n = (plan.duration_s / PERIOD).ceil() as usize + 3;
    let mut cursor = 0;
    let samples: Vec<[f64; 6]> = (0..=n)
        .map(|k| plan.sample(&path, k as f64 * PERIOD, &mut cursor).0)
        .collect();
    let report = verify::verify(&samples, PERIOD, &prog, &limits());
    let tol = blend::max_tolerance(&prog);
    if let Err(v) = report.within(1e-6, 1e-6, 0.01, tol + 1e-6, 1e-9) {
        panic!("{name}: {v:?}");
    }
    plan.duration_s
}

#[test]
fn blended_dense_polyline_is_much_faster_than_stopping_and_stays_in_tolerance() {
    // CAM-like: 0.1 mm segments along a wave, turning a few degrees at every block.
    let mut text = Vec::new();
    dense_wave(&mut text);
    let blended = run(&text, "wave");
    let prog = programmed(&text);
    let stopping = stopgo::plan(&prog, &limits(), PERIOD, 0.001)
        .unwrap()
        .duration_s;
    assert!(
        blended < 0.5 * stopping,
        "blended {blended} s vs stop at every corner {stopping} s"
    );
}

#[test]
fn every_sample_with_blending_keeps_tolerance_and_limits() {
    for file in common::sample_programs() {
        run(&std::fs::read(&file).unwrap(), &file.display().to_string());
    }
}

/// A small dense finishing-like pass: 0.1 mm segments along a wave (600 blocks).
fn dense_wave(out: &mut Vec<u8>) {
    out.extend_from_slice(b"G21 G90 G64 P0.01 G1 X0 Y0 Z0 F2400\n");
    for i in 1..=600 {
        let x = i as f64 * 0.1;
        let z = (x / 3.0).sin();
        out.extend_from_slice(format!("X{x:.4} Z{z:.4}\n").as_bytes());
    }
    out.extend_from_slice(b"M2\n");
}

#[test]
fn split_curves_keep_the_geometry() {
    let text = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../gcode-samples/fanuc-nurbs.nc"
    ))
    .unwrap();
    let prog = programmed(&text);
    let split = blend::split_curves(&prog);
    assert!(
        split.segments.len() > prog.segments.len(),
        "the curves were cut"
    );
    assert!((split.length() - prog.length()).abs() < 1e-9 * prog.length());
    assert_eq!(split.end(), prog.end());
    // Every piece lies on the programmed path.
    for seg in &split.segments {
        for k in 0..=20 {
            let p = seg.curve.point_at_s(seg.curve.length() * k as f64 / 20.0);
            let d = prog
                .segments
                .iter()
                .map(|s| s.curve.closest_point(&p).distance)
                .fold(f64::INFINITY, f64::min);
            assert!(d < 1e-9, "{d}");
        }
    }
}

#[test]
fn a_raster_turnaround_with_a_sub_micron_segment_plans_and_verifies() {
    // From the dense generator: a 0.7 um move right before a 90 degree turn. Its blend has a
    // radius below the chord tolerance, where no chord limit applies.
    let text = b"G21 G90 G64 P0.01 G1 X1 Y27.25 Z-4.9 F2400\nX0.0007 Z-4.9999\nX0 Z-5\nY27.3333\nY27.4167\nM2\n";
    let t = run(text, "turnaround");
    assert!(t.is_finite() && t > 0.0);
}
