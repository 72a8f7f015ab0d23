//! `Machine::planner_limits`: every axis limit in X Y Z A B C order (zero for a missing
//! rotary axis), the DYN factors in `DynamicsMode::ALL` order, period and chord tolerance.

use contour_machine::Machine;

const MACHINE: &str = "\
[interpolator]
period_us = 250
[tolerance]
chord_mm = 0.002
[axes.x]
max_velocity_mm_s = 100
max_acceleration_mm_s2 = 1000
max_jerk_mm_s3 = 20000
max_rapid_mm_s = 80
[axes.b]
max_velocity_mm_s = 90
max_acceleration_mm_s2 = 900
max_jerk_mm_s3 = 9000
[dynamics]
DYNROUGH = { acceleration = 1.0, jerk = 1.2 }
DYNFINISH = { acceleration = 0.5, jerk = 0.25 }
";

#[test]
fn the_planner_sees_every_axis_factor_and_the_period() {
    let m = Machine::from_toml_str(MACHINE, "m.toml").unwrap();
    let l = m.planner_limits();
    let y = Machine::builtin().axes.y;
    assert_eq!(
        l.limits.velocity,
        [
            100.0,
            y.max_velocity_mm_s,
            y.max_velocity_mm_s,
            0.0,
            90.0,
            0.0
        ]
    );
    assert_eq!(l.limits.rapid[..2], [80.0, y.max_rapid_mm_s]);
    assert_eq!(
        l.limits.rapid[4], 90.0,
        "the rapid defaults to the velocity"
    );
    assert_eq!(l.limits.acceleration[4], 900.0);
    assert_eq!(l.limits.jerk[0], 20000.0);
    assert_eq!(l.period_s, 250e-6);
    assert_eq!(l.chord_mm, 0.002);
    // DYNNORM, DYNPOS, DYNROUGH, DYNSEMIFIN, DYNFINISH.
    let modes: Vec<(f64, f64)> = contour_machine::DynamicsMode::ALL
        .iter()
        .map(|&mode| {
            let f = m.dynamics.factors(mode);
            (f.acceleration, f.jerk)
        })
        .collect();
    assert_eq!(l.dynamics.factors.to_vec(), modes);
    assert_eq!(l.dynamics.factors[2], (1.0, 1.2));
    assert_eq!(l.dynamics.factors[4], (0.5, 0.25));
    assert_eq!(m.axis_limits(), l.limits);
    assert!(m.has_rotary_axes() && !Machine::builtin().has_rotary_axes());
}
