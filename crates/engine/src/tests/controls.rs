//! What the controls do to the published motion: a hold brakes to rest within the limits
//! and stays there until a resume, which runs the program to its end; an abort stops it
//! for good; an override scales the feed. The hand-over to each tail is seamless.

use super::{
    LINES_AND_ARCS, Program, Sim, assert_continuous, assert_one_per_cycle, assert_verified, program,
};
use crate::lead::first_cycle_at;
use contour_plan::lookahead::Planner;

/// Cycles of 125 µs in one second.
const CYCLES_PER_S: u64 = 8_000;

/// Longest jerk-limited braking from `v_mm_s` on the slowest axis's limits, s, doubled (on
/// curves the path's budget is smaller than an axis's), plus the cut margin and a piece.
fn braking_bound_s(p: &Program, v_mm_s: f64) -> f64 {
    let l = p.limits();
    let a = l.acceleration[0].min(l.acceleration[1]);
    let j = l.jerk[0].min(l.jerk[1]);
    2.0 * (v_mm_s / a + a / j) + crate::CUT_MARGIN_S + 0.002
}

/// The speed of every cycle.
fn speeds(sim: &Sim) -> Vec<f64> {
    sim.out.iter().map(|o| o.sample.speed_mm_s).collect()
}

/// The motion, at `v_mm_s` when a control came at cycle `from`, reaches rest within
/// [`braking_bound_s`] and stays there; returns the first cycle at rest.
fn assert_brakes_to_rest(p: &Program, sim: &Sim, from: usize, v_mm_s: f64, what: &str) -> usize {
    let speed = speeds(sim);
    let rest = (from..speed.len())
        .find(|&i| speed[i] == 0.0)
        .unwrap_or_else(|| panic!("{what}: reaches rest"));
    let took_s = (rest - from) as f64 * p.period_s();
    assert!(
        took_s <= braking_bound_s(p, v_mm_s),
        "{what}: rest after {took_s} s from {v_mm_s} mm/s"
    );
    assert!(
        speed[rest..].iter().all(|&s| s == 0.0),
        "{what}: stays at rest"
    );
    rest
}

#[test]
fn a_hold_brakes_to_rest_within_the_limits_stays_there_and_a_resume_runs_to_the_end() {
    let p = program(LINES_AND_ARCS);
    for k in [2_000, 9_000, 14_000] {
        let what = format!("hold at cycle {k}");
        let mut sim = Sim::start(&p);
        sim.run_to(k);
        let v = sim.out.last().unwrap().sample.speed_mm_s;
        assert!(v > 1.0, "{what}: moving ({v} mm/s)");
        sim.m.hold();
        sim.run(CYCLES_PER_S);
        let rest = assert_brakes_to_rest(&p, &sim, k as usize, v, &what);
        let at_rest = sim.out[rest].sample.position;
        assert!(
            sim.out[rest..].iter().all(|o| o.sample.position == at_rest),
            "{what}: stays put"
        );
        let positions = sim.positions();
        assert_verified(&p, &positions, false, &what);
        let resumed = sim.m.resume();
        assert!(
            resumed.cycle >= sim.out.len() as u64,
            "{what}: the resume acts ahead"
        );
        sim.finish(6 * CYCLES_PER_S);
        sim.assert_fed();
        assert_one_per_cycle(sim.out.iter().map(|o| o.k));
        let positions = sim.positions();
        assert_continuous(&p, &positions, &what);
        assert_verified(&p, &positions, true, &what);
    }
}

#[test]
fn an_abort_stops_the_motion_within_the_limits_and_ends_the_program_there() {
    let p = program(LINES_AND_ARCS);
    let k = 8_000;
    let mut sim = Sim::start(&p);
    sim.run_to(k);
    let v = sim.out.last().unwrap().sample.speed_mm_s;
    let e = sim.m.abort();
    sim.finish(2 * CYCLES_PER_S);
    sim.assert_fed();
    assert_one_per_cycle(sim.out.iter().map(|o| o.k));
    assert_brakes_to_rest(&p, &sim, e.request_cycle as usize, v, "abort");
    let end = sim.out.last().unwrap().sample.position;
    let programmed_end = [0.0, 20.0];
    let off = (end[0] - programmed_end[0]).hypot(end[1] - programmed_end[1]);
    assert!(off > 1.0, "stopped short of the program's end ({off} mm)");
    let positions = sim.positions();
    assert_continuous(&p, &positions, "abort");
    assert_verified(&p, &positions, false, "abort");
}

#[test]
fn an_override_scales_the_feed_from_its_cycle_and_the_tail_takes_over_seamlessly() {
    fn half(p: &mut Planner) {
        p.set_override(0.5);
    }
    let p = program(LINES_AND_ARCS);
    // Cruising at 50 mm/s on the first line.
    let k = 1_000;
    let mut sim = Sim::start(&p);
    sim.run_to(k);
    assert!(
        (sim.out.last().unwrap().sample.speed_mm_s - 50.0).abs() < 1e-6,
        "cruising"
    );
    let e = sim.m.control(half);
    let cut = first_cycle_at(e.cut_s.expect("a cut"), p.period_s()) as usize;
    sim.run(CYCLES_PER_S / 2);
    let speed = speeds(&sim);
    // Seamless: the step across the switch continues the steps before it.
    let x = |i: usize| sim.out[i].sample.position[0];
    let (before, across) = (x(cut - 1) - x(cut - 2), x(cut) - x(cut - 1));
    assert!(
        (across - before).abs() < 1e-9,
        "the step at the switch ({across} mm) continues the one before ({before} mm)"
    );
    let settled = e.cycle as usize + (braking_bound_s(&p, 25.0) / p.period_s()) as usize;
    assert!(settled < speed.len());
    assert!(
        (speed[settled] - 25.0).abs() < 1e-6,
        "half the feed after the braking: {} mm/s",
        speed[settled]
    );
    sim.finish(10 * CYCLES_PER_S);
    sim.assert_fed();
    let positions = sim.positions();
    assert_continuous(&p, &positions, "override");
    assert_verified(&p, &positions, true, "override");
}
