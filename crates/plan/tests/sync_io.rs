//! Motion-synchronised I/O through the builders and the planner: each event at the cycle
//! where it takes effect, the same from the offline and the streamed builder, none lost or
//! repeated; M66 waits against simulated inputs.

mod common;

use common::{PERIOD, machine};
use contour_gcode::command::Input as Channel;
use contour_gcode::config::InterpConfig;
use contour_gcode::{Dialect, Output, Program};
use contour_plan::io::{Inputs, IoEvent, IoKey, IoKind, SimInput};
use contour_plan::offline::{
    Builder, Input, Offline, io_events, plan_all_with_inputs, sample, sample_count,
};
use contour_plan::stream::StreamBuilder;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use std::sync::Arc;

/// The offline builder's inputs and the streamed builder's, for `text`.
fn both_inputs(text: &str) -> (Vec<Input>, Vec<Input>) {
    let mut builder = Builder::for_machine(machine());
    let mut stream = StreamBuilder::for_machine(machine());
    let mut streamed = Vec::new();
    for o in Program::new(text.as_bytes(), Dialect::LinuxCnc, InterpConfig::default()) {
        match o {
            Output::Command(c) => {
                builder.command(&c, 0.028).unwrap();
                stream.command(&c, 0.028).unwrap();
                streamed.extend(std::iter::from_fn(|| stream.pop()));
            }
            Output::Diagnostic(d) => assert!(!d.is_error(), "{d}\n{text}"),
        }
    }
    stream.finish();
    streamed.extend(std::iter::from_fn(|| stream.pop()));
    (builder.finish().1, streamed)
}

fn plan(inputs: Vec<Input>, sim: &Inputs) -> Offline {
    plan_all_with_inputs(inputs, machine(), 1000, Arc::new(sim.clone())).unwrap()
}

/// Source line of the setpoint of every cycle.
fn lines(plan: &Offline) -> Vec<u32> {
    let mut cursor = 0;
    (0..sample_count(plan.duration_s, PERIOD))
        .map(|k| sample(&plan.pieces, k, PERIOD, &mut cursor).unwrap().line)
        .collect()
}

/// Positions (X) of every cycle.
fn xs(plan: &Offline) -> Vec<f64> {
    let mut cursor = 0;
    (0..sample_count(plan.duration_s, PERIOD))
        .map(|k| {
            sample(&plan.pieces, k, PERIOD, &mut cursor)
                .unwrap()
                .position[0]
        })
        .collect()
}

fn keyed(events: &[(u64, IoEvent)]) -> Vec<(u64, IoKey)> {
    events.iter().map(|(k, e)| (*k, e.key())).collect()
}

/// The events of `text`, planned from the offline builder's inputs (checked equal to the
/// streamed builder's, bit for bit), with the plan.
fn events(text: &str, sim: &Inputs) -> (Vec<(u64, IoEvent)>, Offline) {
    let (offline, streamed) = both_inputs(text);
    let a = plan(offline, sim);
    let b = plan(streamed, sim);
    let (ea, eb) = (io_events(&a.pieces, PERIOD), io_events(&b.pieces, PERIOD));
    assert_eq!(
        keyed(&ea),
        keyed(&eb),
        "offline and streamed differ\n{text}"
    );
    (ea, a)
}

const START: &str = "G21 G90 G64 P0.05 F3000\n";

#[test]
fn a_synchronised_output_lands_at_the_first_setpoint_of_the_next_move() {
    let text = format!("{START}G1 X10\nM62 P1\nG1 X10 Y10\nG1 X20 Y10\nM2\n");
    let (ev, plan) = events(&text, &Inputs::default());
    assert_eq!(ev.len(), 1, "{ev:?}");
    let (k, e) = ev[0];
    assert_eq!(
        (e.kind, e.code, e.channel, e.value, e.line),
        (IoKind::DigitalOut, 62, 1, 1.0, 3)
    );
    let lines = lines(&plan);
    // The corner is blended: the setpoint before belongs to the first move's blend.
    assert_eq!(lines[k as usize], 4, "k {k}");
    assert_eq!(lines[k as usize - 1], 2, "k {k}");
    assert!(k > 100, "the motion ran before it: k {k}");
}

#[test]
fn an_immediate_output_keeps_its_place_before_a_dwell_a_synchronised_one_passes_it() {
    let text = format!("{START}G1 X10\nM64 P2\nM62 P3\nG4 P0.5\nM65 P4\nG1 X20\nM2\n");
    let (ev, plan) = events(&text, &Inputs::default());
    let got: Vec<(u16, u32)> = ev.iter().map(|(_, e)| (e.code, e.channel)).collect();
    assert_eq!(got, [(64, 2), (65, 4), (62, 3)], "{ev:?}");
    let xs = xs(&plan);
    let arrive = xs.iter().position(|&x| x == 10.0).unwrap() as u64;
    assert_eq!(
        ev[0].0, arrive,
        "M64 at the first setpoint at rest after X10"
    );
    // M65 after the dwell, M62 with the next move: both where the motion starts again,
    // half a second later.
    let leave = xs.iter().rposition(|&x| x == 10.0).unwrap() as u64 + 1;
    assert_eq!(ev[1].0, ev[2].0);
    assert!(
        ev[1].0 + 1 >= leave && ev[1].0 <= leave,
        "{} {leave}",
        ev[1].0
    );
    let dwell_cycles = (ev[1].0 - ev[0].0) as f64;
    assert!(
        (dwell_cycles * PERIOD - 0.5).abs() < 2.0 * PERIOD,
        "{dwell_cycles}"
    );
}

#[test]
fn outputs_after_the_last_move_go_out_at_its_end() {
    let text = format!("{START}G1 X10\nM65 P0\nM63 P1\nM68 E2 Q4.5\nM101 P7\nM2\n");
    let (ev, plan) = events(&text, &Inputs::default());
    assert_eq!(ev.len(), 4, "{ev:?}");
    let last = sample_count(plan.duration_s, PERIOD) - 1;
    assert!(ev.iter().all(|(k, _)| *k + 1 >= last), "{ev:?} {last}");
    let user = ev.iter().find(|(_, e)| e.kind == IoKind::UserM).unwrap().1;
    assert_eq!((user.code, user.value), (101, 7.0));
    assert!(user.q.is_nan());
}

fn rising(at_s: f64) -> Inputs {
    Inputs {
        list: vec![SimInput {
            input: Channel::Digital(0),
            value: 0.0,
            changes: vec![(at_s, 1.0)],
        }],
    }
}

#[test]
fn a_wait_holds_the_motion_until_the_input_rises() {
    // X2 takes well under 0.5 s; the motion resumes at the rise.
    let text = format!("{START}G1 X2\nM66 P0 L1 Q5\nG1 X4\nM2\n");
    let (ev, plan) = events(&text, &rising(0.5));
    assert_eq!(ev.len(), 1, "{ev:?}");
    let (k, e) = ev[0];
    assert_eq!(
        (e.kind, e.code, e.value, e.line),
        (IoKind::DigitalWait, 66, 1.0, 3)
    );
    assert_eq!(
        k,
        (0.5 / PERIOD).round() as u64,
        "the result comes with the rise"
    );
    let xs = xs(&plan);
    let moving_again = xs.iter().rposition(|&x| x == 2.0).unwrap() + 1;
    let t = moving_again as f64 * PERIOD;
    assert!(t > 0.5 && t < 0.5 + 2.0 * PERIOD, "resumes at {t} s");
    assert_eq!(*xs.last().unwrap(), 4.0);
}

#[test]
fn a_wait_that_times_out_gives_minus_one_and_goes_on() {
    let text = format!("{START}G1 X2\nM66 P0 L3 Q0.3\nG1 X4\nM2\n");
    let (ev, plan) = events(&text, &Inputs::default());
    let xs = xs(&plan);
    let arrive = xs.iter().position(|&x| x == 2.0).unwrap();
    let leave = xs.iter().rposition(|&x| x == 2.0).unwrap();
    let waited = (leave - arrive) as f64 * PERIOD;
    assert!((waited - 0.3).abs() < 2.0 * PERIOD, "waited {waited} s");
    assert_eq!(ev.len(), 1);
    assert_eq!(ev[0].1.value, -1.0);
    assert_eq!(*xs.last().unwrap(), 4.0);
    // Met at once: no wait, the level as the result.
    let (ev, _) = events(&text, &rising(0.0));
    assert_eq!(ev[0].1.value, 1.0);
}

#[test]
fn a_program_without_io_plans_as_before() {
    // The same program with and without its events: the motion of the one without is the
    // same as the one with, cycle for cycle, where no dwell or wait changes it.
    let plain = format!("{START}G1 X10\nG1 X10 Y10\nG2 X20 Y10 I5 J0\nG1 X30\nM2\n");
    let with = format!(
        "{START}G1 X10\nM62 P1\nG1 X10 Y10\nM64 P2\nM67 E0 Q3\nG2 X20 Y10 I5 J0\nM65 P1\nG1 X30\nM2\n"
    );
    let a = plan(both_inputs(&plain).0, &Inputs::default());
    let b = plan(both_inputs(&with).0, &Inputs::default());
    let (xa, xb) = (xs(&a), xs(&b));
    // One more period at rest at the end carries nothing after the last move here.
    assert_eq!(xa.len(), xb.len());
    assert!(xa.iter().zip(&xb).all(|(p, q)| p.to_bits() == q.to_bits()));
    assert!(io_events(&a.pieces, PERIOD).is_empty());
    assert_eq!(io_events(&b.pieces, PERIOD).len(), 4);
}

/// One step of a random program.
#[derive(Debug, Clone)]
enum Step {
    Line(i32, i32),
    Rapid(i32, i32),
    Io(u8, u8),
    Dwell,
    Wait(bool),
    Stop,
}

fn step() -> impl Strategy<Value = Step> {
    prop_oneof![
        4 => (-40..40i32, -40..40i32).prop_map(|(x, y)| Step::Line(x, y)),
        1 => (-40..40i32, -40..40i32).prop_map(|(x, y)| Step::Rapid(x, y)),
        4 => (0..8u8, 0..4u8).prop_map(|(c, n)| Step::Io(c, n)),
        1 => Just(Step::Dwell),
        1 => any::<bool>().prop_map(Step::Wait),
        1 => Just(Step::Stop),
    ]
}

/// The program text and the number of I/O events it must give.
fn program(steps: &[Step]) -> (String, usize) {
    let mut text = String::from(START);
    let mut expected = 0;
    for s in steps {
        let line = match s {
            Step::Line(x, y) => format!("G1 X{x} Y{y}"),
            Step::Rapid(x, y) => format!("G0 X{x} Y{y}"),
            Step::Io(code, n) => {
                expected += 1;
                match code {
                    0..=3 => format!("M6{} P{n}", 2 + code),
                    4 => format!("M67 E{n} Q{}", f64::from(*n) * 1.5),
                    5 => format!("M68 E{n} Q-{n}"),
                    6 => format!("M1{n:02} P{n} Q2"),
                    _ => format!("M66 P{n}"),
                }
            }
            Step::Dwell => "G4 P0.01".to_owned(),
            Step::Wait(rise) => {
                expected += 1;
                format!("M66 P0 L{} Q0.02", if *rise { 1 } else { 4 })
            }
            Step::Stop => "M0".to_owned(),
        };
        text.push_str(&line);
        text.push('\n');
    }
    // A last move that goes somewhere (no step reaches X41): events need motion to ride on.
    text.push_str("G1 X41 Y41\nM2\n");
    (text, expected)
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 48,
        rng_seed: RngSeed::Fixed(62),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn offline_and_streamed_give_the_same_events_none_lost_or_repeated(
        steps in prop::collection::vec(step(), 1..24),
    ) {
        let (text, expected) = program(&steps);
        let (ev, plan) = events(&text, &rising(0.01));
        prop_assert_eq!(ev.len(), expected, "{}", text);
        // In time order, every event within the plan's cycles.
        let last = sample_count(plan.duration_s, PERIOD);
        prop_assert!(ev.windows(2).all(|w| w[0].0 <= w[1].0), "{:?}", ev);
        prop_assert!(ev.iter().all(|(k, _)| *k < last));
        // Each source line's events once: an M66 gives its result, the others themselves.
        let mut lines: Vec<u32> = ev.iter().map(|(_, e)| e.line).collect();
        lines.sort_unstable();
        let before = lines.len();
        lines.dedup();
        prop_assert_eq!(lines.len(), before, "{}", text);
    }
}
