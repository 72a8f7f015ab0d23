//! The optimum between the velocity/acceleration bound and the planner: never below the
//! bound (up to the bound's grid error), never above the planned duration by more than the
//! optimum's tolerance. The ratio planned/optimum is printed per path, not asserted (the
//! planner is known to leave time on the table).

mod common;

use common::{inputs, low_jerk};
use contour_optimum::{Settings, optimum};
use contour_plan::offline::plan_all;
use contour_plan::program_lower_bound;

const PATHS: &[(&str, &str)] = &[
    (
        "G06.2 cubic NURBS",
        "%\nO1234\nG21 G17 G90\nG01 X0. Y0. Z-3.5 F600.\n\
         G06.2 X0. Y0. Z-3.5 K0. F6000. P4\nX10. Y7.7306 Z-3.3164 K0.\n\
         X20. Y11.8254 Z-2.8105 K0.\nX30. Y10.3585 Z-2.1061 K0.\nX40. Y4.0199 Z-1.3758 K23.23\n\
         X50. Y-4.2094 Z-0.7983 K34.1672\nX60. Y-10.4589 Z-0.515 K45.8196\n\
         X70. Y-11.7894 Z-0.5953 K58.0268\nX80. Y-7.5752 Z-1.0195 K69.6426\n\
         K91.1601\nK91.1601\nK91.1601\nK91.1601\nM30\n%\n",
    ),
    (
        "BSPLINE",
        "N10 G17 G90 G71\nN20 G64 SOFT\nG1 X0. Y0. Z-3.5 F600\n\
         BSPLINE SD=3 X10. Y7.7306 Z-3.3164 PL=0. F6000\nX20. Y11.8254 Z-2.8105 PL=23.23\n\
         X30. Y10.3585 Z-2.1061 PL=10.9372\nX40. Y4.0199 Z-1.3758 PL=11.6524\n\
         X50. Y-4.2094 Z-0.7983 PL=12.2072\nX60. Y-10.4589 Z-0.515 PL=11.6158\n\
         X70. Y-11.7894 Z-0.5953 PL=21.5175\nX80. Y-7.5752 Z-1.0195 PL=0.\nM30\n",
    ),
    (
        "exact-path corner and a line-arc step",
        "G21 G90 G17 G61\nG1 X20 F6000\nY20\nG2 X40 Y20 I10 J0\nM2\n",
    ),
];

#[test]
fn the_optimum_lies_between_the_bound_and_the_plan() {
    let m = low_jerk();
    for (name, text) in PATHS {
        let inp = inputs(text, &m);
        let o = optimum(&inp, &m, &Settings::default()).unwrap();
        let bound = program_lower_bound(&inp, &m, 0.01);
        let planned = plan_all(inp, m, 1000).unwrap();
        println!(
            "{name}: bound {:.5} s, optimum {:.5} s, planned {:.5} s, planned/optimum {:.4}",
            bound.duration_s,
            o.duration_s,
            planned.duration_s,
            planned.duration_s / o.duration_s
        );
        assert!(o.duration_s >= bound.duration_s * 0.999, "{name}");
        assert!(o.duration_s <= planned.duration_s * 1.001, "{name}");
        assert!(o.worst_scale() < 1.01, "{name}: {}", o.worst_scale());
    }
}
