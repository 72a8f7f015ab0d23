mod common;
use common::*;
use contour_optimum::{Settings, optimum};

#[test]
fn scratch() {
    let m = low_jerk();
    for cells in [1000] {
    for len in [5.0] {
        let text = format!("G1 X{len} F60000\nM2\n");
        let st = Settings { cells_per_section: cells, ..Settings::default() };
        let o = optimum(&inputs(&text, &m), &m, &st).unwrap();
        let s = &o.sections[0];
        let j = 5e4f64;
        let p = &s.profile;
        for i in 1..30 {
            let cap = 0.25 * j * j * (6.0 * p[i].s_mm / j).powf(4.0 / 3.0);
            let tp = (6.0 * p[i].s_mm / j).cbrt();
            // FD acceleration from neighbours in time
            let a = if i + 1 < p.len() { (p[i+1].v_mm_s - p[i-1].v_mm_s) / (p[i+1].t_s - p[i-1].t_s) } else { 0.0 };
            println!("{i} s {:.4e} v/vcap {:.5} t {:.4e} t_pure {:.4e} a {:.4e} a_pure {:.4e}", p[i].s_mm, p[i].v_mm_s * s.checked.scale / cap.sqrt(), p[i].t_s / s.checked.scale, tp, a * s.checked.scale.powi(2), j * tp);
        }
    }
    }
}
