//! The lookahead planner end to end: every sample planned, sampled at k·T and verified
//! against the programmed path and the machine's limits.

mod common;

use common::{PERIOD, limits, machine};
use contour_gcode::config::InterpConfig;
use contour_gcode::{Output, Program};
use contour_plan::offline::{Builder, plan_all, sample, sample_count};
use contour_plan::{blend, lower_bound, verify};

/// Plans, samples and verifies `text`; returns (duration, lower bound, recovery steps).
fn run(text: &[u8], name: &str, window: usize) -> (f64, f64, u64) {
    run_as(text, name, window, false)
}

/// [`run`], with every segment under BRISK when `brisk` (acceleration-limited; jerk is not
/// verified there).
fn run_as(text: &[u8], name: &str, window: usize, brisk: bool) -> (f64, f64, u64) {
    let dialect = contour_gcode::dialect::detect(text);
    let mut b = Builder::default();
    for o in Program::new(text, dialect, InterpConfig::default()) {
        if let Output::Command(c) = o {
            b.command(&c, 0.028).unwrap();
        }
    }
    let (programmed, mut inputs) = b.finish();
    for input in inputs.iter_mut() {
        if let (true, contour_plan::offline::Input::Segment(s)) = (brisk, input) {
            s.modes.soft = false;
        }
    }
    let executed: contour_plan::Path = contour_plan::Path {
        segments: inputs
            .iter()
            .filter_map(|i| match i {
                contour_plan::offline::Input::Segment(s) => Some(s.clone()),
                _ => None,
            })
            .collect(),
    };
    let plan = plan_all(inputs, machine(), window).unwrap();
    let n = sample_count(plan.duration_s, PERIOD);
    let mut cursor = 0;
    let mut soft = Vec::new();
    let samples: Vec<[f64; 6]> = (0..n)
        .map(|k| {
            let position = sample(&plan.pieces, k, PERIOD, &mut cursor)
                .unwrap()
                .position;
            let piece = plan.pieces.get(cursor).or(plan.pieces.last()).unwrap();
            soft.push(piece.segment.modes.soft);
            position
        })
        .collect();
    let report = verify::verify_executed(&samples, &soft, PERIOD, &programmed, &limits());
    let tol = blend::max_tolerance(&programmed);
    if let Err(v) = report.within(1e-6, 1e-6, 0.01, tol + 1e-6, 1e-9) {
        panic!("{name}: {v:?}\n{report:?}");
    }
    let bound = lower_bound(&executed, &limits(), 0.05);
    (plan.duration_s, bound.duration_s, plan.stats.recovery_steps)
}

#[test]
fn every_sample_is_within_limits_and_tolerance() {
    for file in common::sample_programs() {
        let name = file.display().to_string();
        let (d, b, rec) = run(&std::fs::read(&file).unwrap(), &name, 1000);
        eprintln!(
            "{name}: {d:.4} s, bound {b:.4} s, ratio {:.3}, recovery {rec}",
            d / b
        );
    }
}

#[test]
fn every_sample_under_brisk_is_within_limits_and_tolerance() {
    for file in common::sample_programs() {
        let name = file.display().to_string();
        let (d, b, rec) = run_as(&std::fs::read(&file).unwrap(), &name, 1000, true);
        eprintln!("{name} (BRISK): {d:.4} s, bound {b:.4} s, recovery {rec}");
    }
}

/// A rapid runs into a slow feed move on the same line, which ends in a corner stop before a
/// NURBS (from Curva_Mazatrol_m2.ngc of the corpus): the braking from rapid speed must land
/// on the feed move's ceiling exactly, not give up the deceleration when it grazes it.
#[test]
fn rapid_into_a_slow_feed_move_lands_on_its_ceiling() {
    let program = b"G21 G90 G94\nG0 Z50\nX0 Y100\nZ1\nG1 Z-1 F100\nF290\n\
        G6.2 X0 Y100 R1 K0 P4 Q2\nX10 Y100 R1 K0\nX10 Y70.665 R1 K0\nX27.928 Y59.258 R1 K0\n\
        X34.093 Y56.935 R1 K1\nG6.2 K2\nG6.2 K2\nG6.2 K2\nG6.2 K2\nM2\n";
    let (_, _, recovery) = run(program, "rapid-into-feed", 1000);
    assert_eq!(recovery, 0, "the planner lost its braking plan");
}

#[test]
fn one_line_matches_the_closed_form_s_curve() {
    let (d, b, rec) = run(b"G21 G90 G1 X100 F30000\nM2\n", "line", 1000);
    eprintln!("line: {d} s, bound {b} s, recovery {rec}");
    let k = contour_plan::Kinematics {
        v_max: 500.0,
        a_max: 5000.0,
        j_max: 100_000.0,
    };
    let t = contour_plan::rest_to_rest(100.0, &k).duration();
    assert!((d - t).abs() <= PERIOD, "{d} vs closed form {t}");
}
