//! Random control requests at random cycles: the published motion stays continuous, one
//! setpoint per cycle, within every limit (the verifier, as the planner's tests use it), and
//! reaches the program's end unless aborted.

use super::{
    LINES_AND_ARCS, Sim, assert_continuous, assert_one_per_cycle, assert_verified, program,
};
use proptest::prelude::*;

/// A control request.
#[derive(Debug, Clone, Copy)]
enum Kind {
    Hold,
    Resume,
    /// Feed override, percent.
    Override(u32),
    Abort,
}

fn kind() -> impl Strategy<Value = Kind> {
    prop_oneof![
        3 => Just(Kind::Hold),
        3 => Just(Kind::Resume),
        3 => (10u32..=200).prop_map(Kind::Override),
        1 => Just(Kind::Abort),
    ]
}

/// A request at a cycle.
#[derive(Debug, Clone, Copy)]
struct Request {
    cycle: u64,
    kind: Kind,
}

fn requests() -> impl Strategy<Value = Vec<Request>> {
    prop::collection::vec(
        (0u64..24_000, kind()).prop_map(|(cycle, kind)| Request { cycle, kind }),
        1..5,
    )
    .prop_map(|mut r| {
        r.sort_by_key(|q| q.cycle);
        r
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    #[test]
    fn random_controls_keep_the_motion_continuous_and_within_the_limits(rs in requests()) {
        let p = program(LINES_AND_ARCS);
        let mut sim = Sim::start(&p);
        let (mut held, mut aborted) = (false, false);
        for r in &rs {
            sim.run_to(r.cycle);
            if sim.ended() || aborted {
                break;
            }
            match r.kind {
                Kind::Hold if !held => {
                    sim.m.hold();
                    held = true;
                }
                Kind::Resume if held => {
                    sim.m.resume();
                    held = false;
                }
                Kind::Override(percent) => {
                    let factor = f64::from(percent) / 100.0;
                    sim.m.control(|p| p.set_override(factor));
                }
                Kind::Abort => {
                    sim.m.abort();
                    aborted = true;
                }
                Kind::Hold | Kind::Resume => {}
            }
        }
        if held {
            sim.run(4_000);
            sim.m.resume();
        }
        sim.finish(400_000);
        sim.assert_fed();
        assert_one_per_cycle(sim.out.iter().map(|o| o.k));
        let positions = sim.positions();
        let what = format!("{rs:?}");
        assert_continuous(&p, &positions, &what);
        assert_verified(&p, &positions, !aborted, &what);
    }
}
