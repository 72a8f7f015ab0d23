//! Corners are blended only where that is faster than stopping at them: a blend inside a
//! small tolerance is a curve so tight that crawling through it takes longer than an exact
//! stop (under SOFT its ceiling is the jerk of the curvature changing along it).

mod common;

use common::{inputs, machine, machine_inputs, sample_programs};
use contour_plan::offline::{Input, plan_all};

fn duration(inputs: Vec<Input>) -> f64 {
    plan_all(inputs, machine(), 1000).unwrap().duration_s
}

fn blends(inputs: &[Input]) -> usize {
    inputs
        .iter()
        .filter(|i| {
            matches!(i, Input::Segment(s) if s.curve.piece_count() == 1
            && !matches!(s.curve.geometry(), contour_geom::Geometry::Line(_)))
        })
        .count()
}

#[test]
fn a_fast_corner_in_a_small_tolerance_stops_instead_of_crawling() {
    // 26.6° at 500 mm/s in the default 0.01 mm: the blend's ceiling is a few mm/s.
    let text = b"G21 G90 G17 G64\nG1 X100 Y50 F30000\nG1 X200\nM2\n";
    let (all, chosen) = (inputs(text), machine_inputs(text));
    assert_eq!(blends(&all), 1);
    assert_eq!(blends(&chosen), 0);
    let (blended, stopped) = (duration(all), duration(chosen));
    assert!(
        stopped < blended - 0.1,
        "stopped {stopped} s, blended {blended} s"
    );
}

#[test]
fn a_corner_whose_blend_is_fast_stays_blended() {
    // The same corner at 50 mm/s in 0.5 mm: the blend passes at the feed.
    let text = b"G21 G90 G17 G64 P0.5\nG1 X100 Y50 F3000\nG1 X200\nM2\n";
    let chosen = machine_inputs(text);
    assert_eq!(blends(&chosen), 1);
    assert!(duration(chosen) <= duration(inputs(text)) + 1e-9);
}

#[test]
fn choosing_never_makes_a_sample_slower() {
    for file in sample_programs() {
        let text = std::fs::read(&file).unwrap();
        let (blended, chosen) = (duration(inputs(&text)), duration(machine_inputs(&text)));
        println!(
            "{}: {blended:.4} s blended, {chosen:.4} s chosen",
            file.display()
        );
        assert!(
            chosen <= blended * (1.0 + 1e-6),
            "{}: {chosen} > {blended}",
            file.display()
        );
    }
}
