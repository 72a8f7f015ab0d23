mod common;
use common::*;
use contour_optimum::{Settings, optimum};
use contour_plan::offline::plan_all;
use contour_plan::program_lower_bound;

const PATHS: &[(&str, &str)] = &[
    (
        "arc",
        "G21 G90 G17\nG1 X0 Y0 F6000\nG2 X20 Y0 I10 J0\nG2 X0 Y0 I-10 J0\nM2\n",
    ),
    (
        "line-arc",
        "G21 G90 G17\nG1 X10 F6000\nG3 X20 Y10 I0 J10\nG1 Y30\nM2\n",
    ),
    (
        "helix",
        "G21 G90 G17\nG1 X10 F3000\nG3 X10 Y0 Z-3 I-10 J0 P3\nM2\n",
    ),
    (
        "g52-rational",
        "G21 G90 G17\nG1 F6000\nG5.2 P1 L4\nX10 Y15 P1\nX25 Y20 P2\nX40 Y5 P1\nX55 Y-10 P0.5\nX70 Y0 P1\nX80 Y15 P1\nG5.3\nM2\n",
    ),
    (
        "g52-quadratic",
        "G21 G90 G17\nG1 F6000\nG5.2 P1 L3\nX10 Y15 P1\nX25 Y20 P1\nX40 Y5 P1\nX55 Y-10 P1\nX70 Y0 P1\nX80 Y15 P1\nG5.3\nM2\n",
    ),
    (
        "g06.2",
        "%\nO1234\nG21 G17 G90\nG01 X0. Y0. Z-3.5 F600.\nG06.2 X0. Y0. Z-3.5 K0. F6000. P4\nX10. Y7.7306 Z-3.3164 K0.\nX20. Y11.8254 Z-2.8105 K0.\nX30. Y10.3585 Z-2.1061 K0.\nX40. Y4.0199 Z-1.3758 K23.23\nX50. Y-4.2094 Z-0.7983 K34.1672\nX60. Y-10.4589 Z-0.515 K45.8196\nX70. Y-11.7894 Z-0.5953 K58.0268\nX80. Y-7.5752 Z-1.0195 K69.6426\nK91.1601\nK91.1601\nK91.1601\nK91.1601\nG01 X90. F6000.\nM30\n%\n",
    ),
    (
        "bspline",
        "N10 G17 G90 G71\nN60 G64 SOFT\nG1 X0. Y0. Z-3.5 F600\nBSPLINE SD=3 X10. Y7.7306 Z-3.3164 PL=0. F6000\nX20. Y11.8254 Z-2.8105 PL=23.23\nX30. Y10.3585 Z-2.1061 PL=10.9372\nX40. Y4.0199 Z-1.3758 PL=11.6524\nX50. Y-4.2094 Z-0.7983 PL=12.2072\nX60. Y-10.4589 Z-0.515 PL=11.6158\nX70. Y-11.7894 Z-0.5953 PL=21.5175\nX80. Y-7.5752 Z-1.0195 PL=0.\nG1 X90\nM30\n",
    ),
    (
        "exact-path",
        "G21 G90 G17 G61\nG1 X20 F6000\nY20\nG2 X40 Y20 I10 J0\nG1 Y0\nM2\n",
    ),
];

#[test]
fn scratch() {
    for (mname, m) in [("low-jerk", low_jerk()), ("builtin", builtin())] {
        for (name, text) in PATHS {
            let inp = inputs(text, &m);
            let t0 = std::time::Instant::now();
            let o = optimum(&inp, &m, &Settings::default());
            let el = t0.elapsed();
            let Ok(o) = o else {
                println!("{mname} {name}: {o:?}");
                continue;
            };
            let plan = plan_all(inp.clone(), m, 1000).unwrap();
            let bound = program_lower_bound(&inp, &m, 0.01);
            let huge = with_jerk(m, 1e9);
            let oh = optimum(&inputs(text, &huge), &huge, &Settings::default()).unwrap();
            let bh = program_lower_bound(&inputs(text, &huge), &huge, 0.01);
            println!(
                "{mname} {name}: opt {:.5} (sections {}, cells {}, scale {:.5}, {:?}) planned {:.5} ratio {:.4} | va-bound {:.5} opt/bound {:.4} | huge-J opt {:.5} bound {:.5} ratio {:.5}",
                o.duration_s,
                o.sections.len(),
                o.cells(),
                o.worst_scale(),
                el,
                plan.duration_s,
                plan.duration_s / o.duration_s,
                bound.duration_s,
                o.duration_s / bound.duration_s,
                oh.duration_s,
                bh.duration_s,
                oh.duration_s / bh.duration_s
            );
        }
    }
}
