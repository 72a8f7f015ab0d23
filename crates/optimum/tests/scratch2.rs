mod common;
use common::*;
use contour_optimum::{Settings, optimum};
use contour_plan::program_lower_bound;

#[test]
fn scratch2() {
    let text = "G21 G90 G17\nG1 F6000\nG5.2 P1 L4\nX10 Y15 P1\nX25 Y20 P2\nX40 Y5 P1\nX55 Y-10 P0.5\nX70 Y0 P1\nX80 Y15 P1\nG5.3\nM2\n";
    let huge = with_jerk(low_jerk(), 1e9);
    let inp = inputs(text, &huge);
    for g in [0.01, 0.002] {
        println!(
            "bound grid {g}: {:.6}",
            program_lower_bound(&inp, &huge, g).duration_s
        );
    }
    for cells in [1000, 2000, 4000] {
        let t0 = std::time::Instant::now();
        let o = optimum(
            &inp,
            &huge,
            &Settings {
                cells_per_section: cells,
                ..Settings::default()
            },
        )
        .unwrap();
        let s = &o.sections[0];
        println!(
            "cells {cells}: {:.6} solved {:.6} scale {:.6} peaks {:?} it {} in {:?}",
            o.duration_s,
            s.solved_s,
            s.checked.scale,
            s.checked.peaks,
            s.iterations,
            t0.elapsed()
        );
    }
}
