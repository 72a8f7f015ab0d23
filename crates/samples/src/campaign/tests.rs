use super::*;
use contour_gcode::{Dialect, Output, Program};
use std::collections::BTreeMap;

/// Seeds the checks below draw (generation only: fast).
const SEEDS: u64 = 2000;

/// The interpreter's errors on a case's program (with the machine's settings).
fn errors(c: &Case) -> Vec<String> {
    let dialect = Dialect::from_name(c.dialect.name()).unwrap();
    Program::new(c.program.as_bytes(), dialect, c.machine.interp_config())
        .filter_map(|o| match o {
            Output::Diagnostic(d) if d.is_error() => Some(d.to_string()),
            _ => None,
        })
        .collect()
}

#[test]
fn a_seed_always_gives_the_same_case() {
    for seed in [0, 1, 77, u64::MAX] {
        let (a, b) = (case(seed), case(seed));
        assert_eq!(a.program, b.program);
        assert_eq!(a.machine, b.machine);
        assert_eq!(a.controls, b.controls);
    }
    assert_ne!(case(1).program, case(2).program);
}

#[test]
fn every_program_is_accepted_and_detected_as_its_dialect() {
    for seed in 0..SEEDS {
        let c = case(seed);
        let detected = contour_gcode::dialect::detect(c.program.as_bytes());
        assert_eq!(
            detected.name(),
            c.dialect.name(),
            "seed {seed}:\n{}",
            c.program
        );
        let e = errors(&c);
        assert!(e.is_empty(), "seed {seed}: {e:?}\n{}", c.program);
        let (lo, hi) = (*PROGRAM_LINES.start(), *PROGRAM_LINES.end());
        assert!(
            (lo..=hi + moves::LONGEST_FEATURE_LINES).contains(&c.code_lines),
            "seed {seed}: {} code lines",
            c.code_lines
        );
    }
}

#[test]
fn the_machine_file_loads_back_equal() {
    for seed in 0..200 {
        let m = case(seed).machine;
        let text = m.to_toml_string();
        assert_eq!(
            Machine::from_toml_str(&text, "m.toml").unwrap(),
            m,
            "seed {seed}"
        );
    }
}

#[test]
fn the_machines_span_the_ranges() {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    let mut periods = BTreeMap::new();
    for seed in 0..SEEDS {
        let m = case(seed).machine;
        for (_, a) in m.axes.iter() {
            assert!((50.0..=500.0).contains(&a.max_velocity_mm_s));
            assert!((500.0..=10_000.0).contains(&a.max_acceleration_mm_s2));
            assert!(a.max_rapid_mm_s <= a.max_velocity_mm_s);
            lo = lo.min(a.max_jerk_mm_s3);
            hi = hi.max(a.max_jerk_mm_s3);
        }
        *periods.entry(m.interpolator.period_us).or_insert(0) += 1;
    }
    assert!(lo < 6_000.0 && hi > 400_000.0, "jerk {lo}..{hi}");
    assert_eq!(periods.keys().copied().collect::<Vec<_>>(), [125, 250]);
}

#[test]
fn every_feature_appears_in_every_dialect_that_has_it() {
    let mut seen: BTreeMap<(&str, Feature), usize> = BTreeMap::new();
    for seed in 0..SEEDS {
        let c = case(seed);
        for f in &c.features {
            *seen.entry((c.dialect.name(), *f)).or_insert(0) += 1;
        }
    }
    let common = [
        Feature::Corners,
        Feature::DenseLines,
        Feature::Arc(0),
        Feature::Arc(1),
        Feature::Arc(2),
        Feature::Helix,
        Feature::TangentArc,
        Feature::FullCircle,
        Feature::Nurbs(2),
        Feature::Nurbs(3),
        Feature::RationalNurbs,
        Feature::Dwell,
        Feature::ExactStop,
        Feature::ExactPath,
        Feature::Blending,
        Feature::FeedChange,
        Feature::Incremental,
        Feature::Rapid,
        Feature::Event,
        Feature::Controls,
    ];
    let own: &[(&str, &[Feature])] = &[
        (
            "linuxcnc",
            &[
                Feature::Nurbs(4),
                Feature::Nurbs(5),
                Feature::Bezier,
                Feature::InverseTime,
                Feature::Inch,
            ],
        ),
        (
            "fanuc",
            &[
                Feature::Nurbs(4),
                Feature::Nurbs(5),
                Feature::RepeatedKnot,
                Feature::Inch,
                Feature::Smoothing,
            ],
        ),
        (
            "siemens",
            &[
                Feature::Brisk,
                Feature::Soft,
                Feature::Dynamics,
                Feature::Cycle832,
                Feature::Smoothing,
            ],
        ),
    ];
    for (dialect, features) in own {
        for f in common.iter().chain(features.iter()) {
            assert!(
                seen.get(&(*dialect, *f)).is_some_and(|&n| n >= 3),
                "{dialect}: {f:?} in {:?} of {SEEDS} cases",
                seen.get(&(*dialect, *f))
            );
        }
    }
}
