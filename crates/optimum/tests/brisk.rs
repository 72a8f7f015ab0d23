//! Under BRISK only velocity and acceleration bind: a straight move is the trapezoid.

mod common;

use common::{inputs, low_jerk};
use contour_optimum::{Settings, optimum};

#[test]
fn a_brisk_line_is_the_velocity_acceleration_trapezoid() {
    let m = low_jerk();
    // Siemens BRISK; 50 mm at X's 250 mm/s and 2000 mm/s²: 50/250 + 250/2000 = 0.325 s.
    let text = "N10 G90 G71 BRISK\nG1 X50 F60000\nM30\n";
    let o = optimum(&inputs(text, &m), &m, &Settings::default()).unwrap();
    let q = o.duration_s / 0.325;
    println!("BRISK 50 mm: {:.6} s (ratio {q:.5})", o.duration_s);
    assert!((1.0..1.005).contains(&q), "{}", o.duration_s);
}
