//! The premise of the budgets' reachable speed (`contour_plan::ceiling::Reach`): the path
//! acceleration `s̈ = a · T` never exceeds `|A|`, the norm of the axis acceleration limits,
//! so after resting at `s_rest` the path speed keeps `ṡ² ≤ 2 |A| (s − s_rest)`, whatever the
//! curve, the mode or the dynamics factors. Checked on every piece of the random campaign's
//! programs (`contour_samples::campaign`, planned as `contour plan` plans them), at both ends
//! and three points inside, and near a stop: the budgets of a curve that starts at rest are
//! those of the speed it can reach there, not of its ceiling.

use super::run::read;
use contour_machine::Machine;
use contour_plan::Piece;
use contour_plan::ceiling::{MachineLimits, Part, Reach, SegmentEnds, segment_intervals};
use contour_plan::offline::{Input, plan_all};
use contour_samples::campaign::case;
use std::sync::Arc;

/// The planner inputs of `program` on `machine`, as `contour plan` reads them.
fn inputs(program: &str, machine: &Machine) -> Vec<Input> {
    read(program, machine)
        .expect("the campaign's programs are accepted")
        .1
}

/// `|A|` of `m` under its largest dynamics factor, mm/s².
fn accel_norm(m: &MachineLimits) -> f64 {
    let factor = m.dynamics.factors.iter().fold(1.0, |f: f64, d| f.max(d.0));
    factor
        * m.limits
            .acceleration
            .iter()
            .map(|a| a * a)
            .sum::<f64>()
            .sqrt()
}

/// The largest `ṡ² / (2 |A| (s − s_rest))` over `pieces` (0 where the motion rests).
fn worst_reach_ratio(pieces: &[Piece], accel_mm_s2: f64) -> f64 {
    let (mut segment_start, mut rest_at, mut worst) = (0.0, 0.0, 0.0f64);
    for (k, p) in pieces.iter().enumerate() {
        if k > 0 && !Arc::ptr_eq(&pieces[k - 1].segment, &p.segment) {
            segment_start += pieces[k - 1].segment.curve.length();
        }
        let s0 = segment_start + p.s0_mm;
        if p.v0_mm_s <= 0.0 {
            rest_at = s0;
        }
        let span = p.t1_s - p.t0_s;
        for f in [0.0, 0.25, 0.5, 0.75, 1.0] {
            let t = f * span;
            let v = p.v0_mm_s + p.a0_mm_s2 * t + 0.5 * p.jerk_mm_s3 * t * t;
            let s = s0 + p.v0_mm_s * t + 0.5 * p.a0_mm_s2 * t * t + p.jerk_mm_s3 * t * t * t / 6.0;
            let room = 2.0 * accel_mm_s2 * (s - rest_at);
            if v > 1e-9 {
                worst = worst.max(v * v / room);
            }
        }
    }
    worst
}

/// Rule: on 400 random programs (lines, arcs, helices, NURBS in three dialects, BRISK and
/// SOFT, DYN modes, exact stops and dwells, random machines), no piece is faster than the
/// speed reachable from where the motion last rested.
#[test]
fn no_motion_outruns_the_speed_reachable_from_rest() {
    let seeds = if cfg!(debug_assertions) { 150 } else { 400 };
    let mut worst = (0.0, 0);
    for seed in 0..seeds {
        let c = case(seed);
        let m = c.machine.planner_limits();
        let window = c.machine.interpolator.lookahead_blocks as usize;
        let plan = plan_all(inputs(&c.program, &c.machine), m, window).unwrap();
        let ratio = worst_reach_ratio(&plan.pieces, accel_norm(&m));
        if ratio > worst.0 {
            worst = (ratio, seed);
        }
    }
    println!(
        "largest ṡ² / (2 |A| (s − s_rest)): {:.4} (seed {})",
        worst.0, worst.1
    );
    assert!(worst.0 <= 1.0 + 1e-6, "seed {}: {}", worst.1, worst.0);
}

/// Rule: the intervals of a tight NURBS that starts at rest keep budgets for the speed the
/// motion can reach there: near the stop more tangential acceleration than the same curve
/// planned without the path before it, the same where the reachable speed passes the
/// budget speed.
#[test]
fn budgets_near_a_stop_hold_for_the_reachable_speed() {
    let m = Machine::builtin().planner_limits();
    let program =
        "G21 G90 G17 G64 F6000\nG5.2 P1 L4\nX1 Y2 P1\nX3 Y2 P1\nX4 Y0 P1\nX5 Y-2 P1\nG5.3\nM2\n";
    let curve = inputs(program, &Machine::builtin())
        .into_iter()
        .find_map(|i| match i {
            Input::Segment(s) => Some(s),
            _ => None,
        })
        .unwrap();
    let build = |reach: &Reach| {
        let mut out = Vec::new();
        segment_intervals(
            &curve,
            0.0,
            &m,
            &SegmentEnds::default(),
            reach,
            Part::Whole,
            &mut out,
        )
        .unwrap();
        out
    };
    let unbounded = build(&Reach::UNBOUNDED);
    let reached = build(&Reach::after_stop(0.0, &m));
    assert_eq!(unbounded.len(), reached.len());
    let first = (&unbounded[0], &reached[0]);
    assert!(
        first.1.accel_mm_s2 > 1.5 * first.0.accel_mm_s2,
        "{} against {} mm/s²",
        first.1.accel_mm_s2,
        first.0.accel_mm_s2
    );
    let reach = Reach::after_stop(0.0, &m);
    for (u, r) in unbounded.iter().zip(&reached) {
        assert!(r.budget_mm_s <= reach.speed_at(r.s1) * (1.0 + 1e-12));
        // Beyond the stop's reach the budgets stay (to the budget speed's search, which
        // starts from the lower of the two).
        if reach.speed_at(r.s1) >= u.budget_mm_s {
            let close = |x: f64, y: f64| (x - y).abs() <= 1e-3 * y;
            assert!(
                close(r.budget_mm_s, u.budget_mm_s)
                    && close(r.accel_mm_s2, u.accel_mm_s2)
                    && close(r.jerk_mm_s3, u.jerk_mm_s3),
                "{r:?} against {u:?}"
            );
        }
    }
}
