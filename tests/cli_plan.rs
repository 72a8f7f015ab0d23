//! `contour plan --optimum` end to end: the jerk-limited optimum in the summary line and in
//! the JSON, on a straight move whose optimum is the closed-form rest-to-rest S-curve.

mod common;

use common::{Ran, contour, write};
use contour_plan::scurve::{Kinematics, rest_to_rest};

#[test]
fn plan_reports_the_jerk_limited_optimum_and_the_ratio_to_it() {
    let p = write("line.ngc", b"G21 G90 G1 X20 F6000\nM2\n");
    let Ran {
        code,
        stdout: out,
        stderr: err,
    } = contour(&["plan", "--json", "--optimum", &p]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let planned = v["duration_s"].as_f64().unwrap();
    let optimum = v["optimum_s"].as_f64().unwrap();
    let ratio = v["ratio_to_optimum"].as_f64().unwrap();
    // The built-in machine: 100 mm/s (F6000) under X's 500 mm/s, 5000 mm/s², 1e5 mm/s³.
    let exact = rest_to_rest(
        20.0,
        &Kinematics {
            v_max: 100.0,
            a_max: 5000.0,
            j_max: 100_000.0,
        },
    )
    .duration();
    assert!((optimum / exact - 1.0).abs() < 1e-3, "{optimum} vs {exact}");
    assert!((ratio - planned / optimum).abs() < 1e-12);
    assert!(ratio >= 0.999, "{ratio}");
    // The human summary has the line; without the option there is neither it nor the keys.
    let Ran {
        code, stdout: out, ..
    } = contour(&["plan", "--optimum", &p]);
    assert_eq!(code, 0);
    assert!(
        out.contains(&format!(
            "  jerk-limited optimum {optimum:.3} s (planned/optimum {ratio:.3})"
        )),
        "{out}"
    );
    let Ran { stdout: out, .. } = contour(&["plan", "--json", &p]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v.get("optimum_s").is_none() && v.get("ratio_to_optimum").is_none());
}
