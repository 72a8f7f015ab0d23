//! Rest-to-rest straight moves take the time-optimal jerk-limited duration within one
//! interpolation period: the closed-form
//! S-curve ([`rest_to_rest`], checked against Ruckig's unit case in `scurve.rs`) within the
//! path limits a line's direction leaves of the axis limits, from 0.01 mm to 500 mm, along
//! one axis and diagonals, on the built-in machine and on a low-jerk one, and every sample
//! within the limits.

mod common;

use contour_gcode::config::InterpConfig;
use contour_gcode::{Output, Program};
use contour_plan::ceiling::MachineLimits;
use contour_plan::offline::{Builder, plan_all, sample, sample_count};
use contour_plan::{Kinematics, Limits, rest_to_rest, verify};

/// The built-in machine, and one with X, Y 250 mm/s, 2000 mm/s², 50 000 mm/s³ and Z 150 mm/s,
/// 1500 mm/s², 30 000 mm/s³.
fn machines() -> [MachineLimits; 2] {
    [common::machine(), common::low_jerk_machine()]
}

/// The limits along unit direction `t`: each axis's limit over its share of the direction.
fn path_limits(l: &Limits, t: [f64; 3]) -> Kinematics {
    let along = |axis: &[f64; 6]| {
        (0..3)
            .filter(|&i| t[i].abs() > 1e-12)
            .map(|i| axis[i] / t[i].abs())
            .fold(f64::INFINITY, f64::min)
    };
    Kinematics {
        v_max: along(&l.velocity),
        a_max: along(&l.acceleration),
        j_max: along(&l.jerk),
    }
}

/// Plans one G1 of `length_mm` along `t` from rest to rest on `m` at a feed above every
/// limit, verifies its samples, and returns its planned duration, s.
fn planned_s(m: &MachineLimits, t: [f64; 3], length_mm: f64) -> f64 {
    let text = format!(
        "G21 G90 G1 X{:.9} Y{:.9} Z{:.9} F60000\nM2\n",
        length_mm * t[0],
        length_mm * t[1],
        length_mm * t[2]
    );
    let mut b = Builder::for_machine(*m);
    let program = Program::new(
        text.as_bytes(),
        contour_gcode::Dialect::LinuxCnc,
        InterpConfig::default(),
    );
    for o in program {
        if let Output::Command(c) = o {
            b.command(&c, 0.028).unwrap();
        }
    }
    let (programmed, inputs) = b.finish();
    let plan = plan_all(inputs, *m, 1000).unwrap();
    let n = sample_count(plan.duration_s, m.period_s);
    let mut cursor = 0;
    let samples: Vec<[f64; 6]> = (0..n)
        .map(|k| {
            sample(&plan.pieces, k, m.period_s, &mut cursor)
                .unwrap()
                .position
        })
        .collect();
    let soft = vec![true; samples.len()];
    let report = verify::verify_executed(&samples, &soft, m.period_s, &programmed, &m.limits);
    if let Err(v) = report.within(1e-6, 1e-6, 0.01, 1e-6, 1e-9) {
        panic!("{length_mm} mm along {t:?}: {v:?}");
    }
    plan.duration_s
}

#[test]
fn rest_to_rest_lines_take_the_time_optimal_duration() {
    let s3 = 1.0 / 3f64.sqrt();
    let directions = [
        [1.0, 0.0, 0.0],
        [0.6, 0.8, 0.0],
        [s3, s3, -s3],
        [0.0, 0.0, 1.0],
    ];
    let mut worst: f64 = 0.0;
    let lengths: Vec<f64> = (0..=20)
        .map(|k| 0.01 * 50_000f64.powf(k as f64 / 20.0))
        .collect();
    for m in machines() {
        for t in directions {
            let k = path_limits(&m.limits, t);
            for &length_mm in &lengths {
                let planned = planned_s(&m, t, length_mm);
                let optimum = rest_to_rest(length_mm, &k).duration();
                let periods = (planned - optimum) / m.period_s;
                worst = worst.max(periods);
                assert!(
                    (-1e-3..=1.0).contains(&periods),
                    "{length_mm} mm along {t:?}: {planned} s planned, {optimum} s optimal ({periods:.2} periods more)"
                );
            }
        }
    }
    eprintln!("rest-to-rest lines: at most {worst:.2} periods over the optimum");
}
