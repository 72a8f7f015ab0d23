//! A control request at cycle k cuts the queued motion at the first piece boundary past the
//! cut margin: the setpoints before that boundary's cycle are the queued ones, bit for bit,
//! and the tail is what a planner taking the control right after that piece plans.

use super::{
    ControlAfter, ControlFn, LINES_AND_ARCS, Sim, assert_continuous, assert_one_per_cycle,
    assert_same, program, reference, sampled,
};
use crate::CUT_MARGIN_S;
use crate::lead::first_cycle_at;
use contour_plan::lookahead::Planner;

fn half_feed(p: &mut Planner) {
    p.set_override(0.5);
}

fn feed_150(p: &mut Planner) {
    p.set_override(1.5);
}

/// A control request at a cycle.
struct Case {
    cycle: u64,
    control: ControlFn,
    /// It is a hold (the program does not end).
    holds: bool,
}

/// Requests at cycles while accelerating, cruising, on an arc, braking for the corner.
const CASES: [Case; 5] = [
    Case {
        cycle: 300,
        control: Planner::hold,
        holds: true,
    },
    Case {
        cycle: 4_000,
        control: half_feed,
        holds: false,
    },
    Case {
        cycle: 9_000,
        control: Planner::abort,
        holds: false,
    },
    Case {
        cycle: 12_500,
        control: feed_150,
        holds: false,
    },
    Case {
        cycle: 16_000,
        control: Planner::hold,
        holds: true,
    },
];

/// Cycles run after a hold (the program never ends while held).
const HELD_CYCLES: u64 = 8_000;

#[test]
fn a_control_cuts_at_the_first_boundary_past_the_margin_and_keeps_what_was_queued_before_it() {
    let p = program(LINES_AND_ARCS);
    let t = p.period_s();
    let plain = reference(&p, None);
    let plain_end = plain.last().unwrap().t1_s;
    for Case {
        cycle: k,
        control,
        holds,
    } in CASES
    {
        let what = format!("control at cycle {k}");
        let mut sim = Sim::start(&p);
        sim.run_to(k);
        assert_eq!(sim.out.len() as u64, k, "{what}");
        let e = sim.m.control(control);
        assert_eq!(e.request_cycle, k, "{what}");
        let cut = e.cut_s.expect("enough is queued to cut");
        let t_min = k as f64 * t + CUT_MARGIN_S;
        let boundary = plain.iter().map(|q| q.t1_s).find(|&end| end >= t_min);
        assert_eq!(
            Some(cut),
            boundary,
            "{what}: the first boundary past the margin"
        );
        if holds {
            sim.run(HELD_CYCLES);
        } else {
            sim.finish(2 * (plain_end / t) as u64);
        }
        assert_one_per_cycle(sim.out.iter().map(|o| o.k));
        sim.assert_fed();
        let got = sim.positions();
        let queued = sampled(&plain, t, got.len());
        let k_cut = first_cycle_at(cut, t) as usize;
        assert!(
            k_cut > k as usize,
            "{what}: the cut is ahead of the request"
        );
        assert_eq!(
            got[..k_cut],
            queued[..k_cut],
            "{what}: setpoints before the cut"
        );
        let expected_pieces = reference(
            &p,
            Some(ControlAfter {
                after_s: cut,
                control,
            }),
        );
        let expected = sampled(&expected_pieces, t, got.len());
        let compared = if holds {
            // The reference ends at rest; the lead holds there with pieces at rest.
            (expected_pieces.last().unwrap().t1_s / t) as usize
        } else {
            got.len()
        };
        assert_same(
            &got,
            &expected,
            k_cut..compared,
            &format!("{what}: the tail"),
        );
        let first_change = (0..got.len()).find(|&i| got[i] != queued[i]);
        if let Some(first) = first_change {
            assert!(
                first as u64 >= e.cycle,
                "{what}: the setpoints change at cycle {first}, before the effect's cycle {}",
                e.cycle
            );
        }
        assert_continuous(&p, &got, &what);
    }
}
