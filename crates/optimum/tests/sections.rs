//! The program's conventions: rest at corners, exact stops and dwells (whose seconds count),
//! bad input as errors, and every checked profile within the limits.

mod common;

use common::{inputs, low_jerk};
use contour_optimum::{OptimumError, Settings, optimum};

/// Few cells: these tests are about conventions, not accuracy.
fn coarse() -> Settings {
    Settings {
        cells_per_section: 200,
        ..Settings::default()
    }
}

#[test]
fn corners_stops_and_dwells_cut_sections_and_dwells_add_their_time() {
    let m = low_jerk();
    // A corner (X then Y), an exact stop (G9), a dwell of 0.5 s.
    let text = "G21 G90 G1 X5 F6000\nY5\nG9 X10\nG4 P0.5\nX15\nM2\n";
    let o = optimum(&inputs(text, &m), &m, &coarse()).unwrap();
    assert_eq!(o.sections.len(), 4, "{:?}", o.sections);
    assert_eq!(o.dwell_s, 0.5);
    let motion: f64 = o.sections.iter().map(|s| s.duration_s).sum();
    assert!((o.duration_s - motion - 0.5).abs() < 1e-12);
    for s in &o.sections {
        assert!(s.checked.peaks.pass(), "{:?}", s.checked);
        let first = s.profile.first().unwrap();
        let last = s.profile.last().unwrap();
        assert_eq!((first.v_mm_s, last.v_mm_s), (0.0, 0.0));
        assert!((last.s_mm - s.length_mm).abs() < 1e-9);
    }
}

#[test]
fn the_feed_caps_the_speed() {
    let m = low_jerk();
    // F600 = 10 mm/s over 20 mm: 2 s at 10 mm/s, plus 2 sqrt(v / J) to reach it from rest
    // and stop (the acceleration limit is not reached); never faster than 10 mm/s.
    let o = optimum(&inputs("G1 X20 F600\nM2\n", &m), &m, &coarse()).unwrap();
    let top = o.sections[0]
        .profile
        .iter()
        .map(|p| p.v_mm_s)
        .fold(0.0, f64::max);
    assert!(top <= 10.0 * (1.0 + 1e-6), "{top}");
    let exact = 2.0 + 2.0 * (10.0f64 / 50_000.0).sqrt();
    assert!(
        (o.duration_s / exact - 1.0).abs() < 2e-3,
        "{}",
        o.duration_s
    );
}

#[test]
fn bad_input_is_an_error() {
    let m = low_jerk();
    let inp = inputs("G1 X1 F600\nM2\n", &m);
    let few = Settings {
        cells_per_section: 3,
        ..Settings::default()
    };
    assert!(matches!(
        optimum(&inp, &m, &few),
        Err(OptimumError::BadSettings(_))
    ));
    let mut no_period = m;
    no_period.period_s = 0.0;
    assert_eq!(
        optimum(&inp, &no_period, &coarse()),
        Err(OptimumError::BadPeriod)
    );
    // Z has no limits on this machine: a Z move is refused.
    let mut no_z = m;
    no_z.limits.velocity[2] = 0.0;
    let err = optimum(&inputs("G1 Z1 F600\nM2\n", &no_z), &no_z, &coarse());
    assert_eq!(err, Err(OptimumError::MissingAxis { line: 1, axis: 2 }));
    // Nothing to do takes no time.
    let o = optimum(&[], &m, &coarse()).unwrap();
    assert_eq!((o.duration_s, o.sections.len()), (0.0, 0));
}

/// A solver that stalls short of its tolerances on a subproblem (Clarabel's insufficient
/// progress, on this section of the dense finishing pass: a raster's step-over into the next
/// pass) ends the section's iteration with the last profile made feasible, instead of failing
/// the optimum; the step before the stall gained little, so the answer is near converged.
#[test]
fn a_stalled_subproblem_ends_the_iteration_with_a_feasible_profile() {
    let m = common::builtin();
    let text = "G21 G90 G64 P0.01 G54\nG0 X59.8 Y2 Z-3.58\nG1 X60 Y2 Z-3.612 F2400\n\
                Y2.0833 Z-3.6220\nY2.1667 Z-3.6323\nY2.25 Z-3.6431\nX59.9543 Z-3.6353\n\
                X59.9089 Z-3.6278\nM2\n";
    let o = optimum(&inputs(text, &m), &m, &Settings::default()).unwrap();
    for s in &o.sections {
        assert!(s.checked.peaks.pass(), "line {}: {:?}", s.line, s.checked);
        assert!(
            s.stalled_gain.is_none_or(|g| g < 1e-3),
            "line {}: {:?}",
            s.line,
            s.stalled_gain
        );
    }
    assert!(o.stalls().largest_gain < 1e-3);
}
