mod common;
use common::*;
use contour_optimum::{Settings, optimum};

#[test]
fn scratch() {
    let m = low_jerk();
    for cells in [2000] {
        for len in [0.01, 0.3, 5.0, 100.0, 500.0] {
            let text = format!("G1 X{len} F60000\nM2\n");
            let t0 = std::time::Instant::now();
            let st = Settings {
                cells_per_section: cells,
                ..Settings::default()
            };
            let o = optimum(&inputs(&text, &m), &m, &st);
            let Ok(o) = o else {
                println!("cells {cells} len {len}: {o:?}");
                continue;
            };
            let s = &o.sections[0];
            println!(
                "cells {cells} len {len}: {:.6} s solved {:.6} cells {} it {} scale {:.6} peaks {:?} in {:?}",
                o.duration_s,
                s.solved_s,
                s.cells,
                s.iterations,
                s.checked.scale,
                s.checked.peaks,
                t0.elapsed()
            );
        }
    }
}
