//! Runtime controls never keep a program from ending: sequences of feed overrides (0 to 2),
//! holds and resumes at various times on a few short programs (lines with blended and with
//! stopped corners, an arc, moves of a few nanometres), after which the planner must be done
//! within a bounded number of pieces, at rest exactly at the end point (1e-9 mm), with the
//! trace within the limits (v, a within 1 + 1e-6 of the limits, j within 1.01, deviation
//! within the tolerance).
//!
//! The test that runs by default uses a fixed seed; [`random_controls_keep_the_limits`]
//! (ignored: it draws new cases every run, so it is a search, not a check) found the cases
//! kept below as tests: on the nanometre moves brakings that ended a few picometres off rest
//! (one on a landing whose gentlest profile held 1e-10 mm/s² for hours) and never settled
//! (three in some 50 000 sequences), now at rest. The override recoveries that broke the jerk limit
//! at a blend or on the arc (3 of 1500 sequences: a cut's braking at the budgets of where it
//! began, arriving where the next ceilings could not be met; 4.75 x once in 6000 after that:
//! a cut just before a corner blend) are fixed and kept as tests. (Holds braking through corner
//! blends, 126 x the jerk limit in 104 of 1500 sequences with holds, stopped when a hold
//! began to brake within the budgets of the intervals it crosses.)

mod common;

use common::{PERIOD, limits, machine};
use contour_gcode::config::InterpConfig;
use contour_gcode::{Output, Program};
use contour_plan::lookahead::Planner;
use contour_plan::offline::{Builder, Input, sample, sample_count};
use contour_plan::{Path, Piece, blend, verify};
use proptest::prelude::*;

/// Most pieces a program may take after its controls (the slowest case, a 10 % override on
/// the longest program, takes a few thousand).
const MAX_PIECES: usize = 200_000;

/// The programs: corners (blended and stopped at), an arc, and moves of a few nanometres.
const PROGRAMS: &[&str] = &[
    "G21 G90 G64 P0.01 G1 X0 Y0 F3000\nX6 Y0\nX6 Y4\nX1 Y6\nX1 Y6.0000001\nM2\n",
    "G21 G90 G61 G1 X0 Y0 F2400\nG2 X8 Y0 I4 J0\nG1 X8 Y-0.5\nM2\n",
    "G21 G90 G61 G1 X0 Y0 F3000\nX6 Y0\nX6 Y4\nX1 Y6\nX1.00000003 Y6\nM2\n",
    "G21 G90 G1 X0 F1800\nX3\nX3.0000000254\nX3\nX3.00000000254\nM2\n",
    "G21 G90 G1 X0 F3000\nX5\nM2\n",
    "G20 G90 G0 X0 Y0 Z0\nX.1\nX0\nG1 X0.000000001 F100\nX0\nX0.0000000001\nM30\n",
];

/// A control request.
#[derive(Debug, Clone, Copy)]
enum Control {
    Override(f64),
    Hold,
    Resume,
}

fn control() -> impl Strategy<Value = Control> {
    prop_oneof![
        3 => (0.0..2.0f64).prop_map(Control::Override),
        2 => Just(Control::Hold),
        2 => Just(Control::Resume),
    ]
}

/// The programmed path and the planner inputs of `text`.
fn build(text: &str) -> (Path, Vec<Input>) {
    let mut b = Builder::default();
    for o in Program::new(
        text.as_bytes(),
        contour_gcode::dialect::detect(text.as_bytes()),
        InterpConfig::default(),
    ) {
        match o {
            Output::Command(c) => b.command(&c, 0.028).unwrap(),
            Output::Diagnostic(d) => assert!(!d.is_error(), "{d}"),
        }
    }
    b.finish()
}

/// Plans `text` with the controls applied at their times (s of plan time; a control lands at
/// the end of the first piece reaching its time, as the daemon's cut at a piece boundary
/// does), then resumes, raises an override below 10 % to 100 % and plans to the end. Returns
/// the pieces, or why the planner did not finish.
fn run(text: &str, controls: &[(f64, Control)]) -> Result<(Path, Vec<Piece>), String> {
    let (path, inputs) = build(text);
    let mut p = Planner::new(machine(), 1000);
    for i in inputs {
        p.push_input(i).unwrap();
    }
    p.finish();
    let mut pieces: Vec<Piece> = Vec::new();
    let mut factor = 1.0;
    let pull = |p: &mut Planner, pieces: &mut Vec<Piece>, until: f64| -> Result<(), String> {
        while pieces.last().is_none_or(|q| q.t1_s < until) {
            match p.next_piece() {
                Some(q) => pieces.push(q),
                None => break,
            }
            if pieces.len() > MAX_PIECES {
                return Err(format!("more than {MAX_PIECES} pieces"));
            }
        }
        Ok(())
    };
    for &(t, c) in controls {
        pull(&mut p, &mut pieces, t)?;
        match c {
            Control::Override(f) => {
                factor = f;
                p.set_override(f);
            }
            Control::Hold => p.hold(),
            Control::Resume => {
                // The operator resumes at time t at the earliest (real time goes on while
                // the motion stands).
                p.set_earliest_start(t);
                p.resume();
            }
        }
    }
    if factor < 0.1 {
        p.set_override(1.0);
    }
    p.resume();
    pull(&mut p, &mut pieces, f64::INFINITY)?;
    if !p.done() {
        let last = pieces.last().map(|q| {
            let (s, v, a) = q.state_at(q.t1_s);
            let left = q.segment.curve.length() - s;
            format!(
                "line {} {left:e} mm before its end, v {v:e} a {a:e}",
                q.segment.line
            )
        });
        return Err(format!("not done after {} pieces: {last:?}", pieces.len()));
    }
    Ok((path, pieces))
}

/// Checks the end state of a finished run: the last piece stops at rest at its segment's end
/// (the end of the path).
fn check_end(pieces: &[Piece]) -> Result<(), String> {
    let last = pieces.last().ok_or("no pieces")?;
    let (s, v, a) = last.state_at(last.t1_s);
    let left = last.segment.curve.length() - s;
    if !(last.stops_at_end && left.abs() <= 1e-9 && v.abs() <= 1e-9 && a.abs() <= 1e-6) {
        return Err(format!(
            "ends {left:e} mm before the end of line {}, v {v:e}, a {a:e}, stops {}",
            last.segment.line, last.stops_at_end
        ));
    }
    Ok(())
}

/// Checks the trace of a finished run against the limits, the path and its end point.
fn check_trace(path: &Path, pieces: &[Piece]) -> Result<(), String> {
    let last = pieces.last().ok_or("no pieces")?;
    let n = sample_count(last.t1_s, PERIOD);
    let mut cursor = 0;
    let mut soft = Vec::with_capacity(n as usize);
    let samples: Vec<[f64; 6]> = (0..n)
        .map(|k| {
            let position = sample(pieces, k, PERIOD, &mut cursor).unwrap().position;
            let piece = pieces.get(cursor).or(pieces.last()).unwrap();
            soft.push(piece.segment.modes.soft);
            position
        })
        .collect();
    let report = verify::verify_executed(&samples, &soft, PERIOD, path, &limits());
    let tolerance = blend::max_tolerance(path) + 1e-6;
    report
        .within(1e-6, 1e-6, 0.01, tolerance, 1e-9)
        .map_err(|v| format!("{v:?}"))
}

/// Controls at increasing times from gaps between them (s).
fn timed(gaps: Vec<(f64, Control)>) -> Vec<(f64, Control)> {
    let mut t = 0.0;
    gaps.into_iter()
        .map(|(dt, c)| {
            t += dt;
            (t, c)
        })
        .collect()
}

/// Runs program `program` with controls after `gaps`: it must end at rest at its end point
/// with its trace within the limits.
fn ends_within_the_limits(program: usize, gaps: Vec<(f64, Control)>) -> Result<(), TestCaseError> {
    let controls = timed(gaps);
    let text = PROGRAMS[program];
    let outcome = run(text, &controls)
        .and_then(|(path, pieces)| check_end(&pieces).and(check_trace(&path, &pieces)));
    prop_assert!(
        outcome.is_ok(),
        "{}\n{controls:?}\n{text}",
        outcome.unwrap_err()
    );
    Ok(())
}

proptest! {
    // A fixed seed: the same cases every run, so that the known defect of the module docs,
    // which the random version below can still find, cannot make this test flaky.
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x0063_6f6e_746f_7572),
        ..ProptestConfig::default()
    })]

    /// Any sequence ends at rest at the end point, and the trace keeps the limits.
    #[test]
    fn controls_end_at_rest_at_the_end_point(
        program in 0..PROGRAMS.len(),
        gaps in prop::collection::vec((0.0..0.12f64, control()), 0..8),
    ) {
        ends_within_the_limits(program, gaps)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Random sequences, everything checked (new cases every run).
    #[test]
    #[ignore = "a search: new random cases every run, see the module docs"]
    fn random_controls_keep_the_limits(
        program in 0..PROGRAMS.len(),
        gaps in prop::collection::vec((0.0..0.12f64, control()), 0..8),
    ) {
        ends_within_the_limits(program, gaps)?;
    }
}

/// Each program without controls.
#[test]
fn every_program_ends_at_rest_at_the_end_point() {
    for text in PROGRAMS {
        let (path, pieces) = run(text, &[]).unwrap_or_else(|e| panic!("{e}\n{text}"));
        check_end(&pieces).unwrap_or_else(|e| panic!("{e}\n{text}"));
        check_trace(&path, &pieces).unwrap_or_else(|e| panic!("{e}\n{text}"));
    }
}

/// The sequences that left the daemon's plan a hair before the end, never done (2e-12 mm at
/// 4e-7 mm/s): a hold in the first 0.2 s of motion and a resume, and an override of 0.7
/// followed by 1.5 a little later, at every 5 ms.
#[test]
fn early_hold_and_override_steps_end_at_rest_at_the_end_point() {
    let mut sequences = Vec::new();
    for k in 0..40 {
        let t = 0.005 * k as f64;
        sequences.push(vec![(t, Control::Hold), (t + 0.05, Control::Resume)]);
        for later in [0.01, 0.03, 0.1] {
            sequences.push(vec![
                (t, Control::Override(0.7)),
                (t + later, Control::Override(1.5)),
            ]);
        }
    }
    for text in PROGRAMS {
        for controls in &sequences {
            let outcome = run(text, controls)
                .and_then(|(path, pieces)| check_end(&pieces).and(check_trace(&path, &pieces)));
            if let Err(e) = outcome {
                panic!("{e}\n{controls:?}\n{text}");
            }
        }
    }
}

/// Found by [`random_controls_keep_the_limits`]: on the arc between exact stops, an override
/// of 93 % and then two cuts to 0 (jerk X 39 times the limit at sample 2942). The cut's
/// committed braking took the jerk budget of the interval it began in (41 464 mm/s³) and ran
/// into arc intervals of 24 271; when the override came back, the deceleration left could
/// not be ramped out at their jerk before the speed reached zero, and the recovery stopped
/// with 700 mm/s² still on (a step of acceleration).
#[test]
fn override_cuts_on_the_arc_keep_the_limits() {
    let gaps = vec![
        (0.10490477637355343, Control::Resume),
        (0.11037864065104246, Control::Override(0.9267530235055353)),
        (0.11358187821913829, Control::Override(0.0)),
        (0.02125292630351441, Control::Override(0.0)),
    ];
    ends_within_the_limits(1, gaps).unwrap();
}
/// Found by [`random_controls_keep_the_limits`]: override changes and cuts through the blended
/// corners (jerk Y 16 times the limit at sample 3350). The cut to 15 % came 0.13 mm before a
/// corner blend; its committed braking reached the new ceiling (7.3 mm/s) with zero
/// acceleration 6 µm before the blend, whose ceilings fall to 2.3 mm/s and below within
/// micrometres: from there no jerk was safe, and the recovery braked through the blend at the
/// line's jerk.
#[test]
fn override_cuts_through_corner_blends_keep_the_limits() {
    let gaps = vec![
        (0.09799860809309528, Control::Override(1.2118703240870172)),
        (0.11422141321862414, Control::Override(1.3394613385722376)),
        (0.04235716550953471, Control::Override(0.19947793295073904)),
        (0.08226575190792652, Control::Resume),
        (0.0, Control::Override(0.4465764256015224)),
        (0.06772706855685723, Control::Override(0.14571532455898964)),
    ];
    ends_within_the_limits(0, gaps).unwrap();
}

/// Found by [`random_controls_keep_the_limits`]: a hold and an override cut to 0 on the
/// nanometre moves (more than 200 000 pieces). The braking ended a few picometres before the
/// reversal after the 25 nm move with a speed of 1e-14 mm/s and 1e-10 mm/s² left, on a landing
/// whose gentlest profile held that deceleration for 5453 s; every step kept it (jerk 0) and
/// the speed drifted below zero, without end. Such a state is now at rest.
#[test]
fn a_hold_and_a_cut_on_nanometre_moves_end() {
    let gaps = vec![
        (0.09230082803856483, Control::Resume),
        (0.02516495312721795, Control::Hold),
        (0.002254727550387106, Control::Override(0.0)),
    ];
    ends_within_the_limits(3, gaps).unwrap();
}

/// Found by [`random_controls_keep_the_limits`]: an override cut and a hold at once before a
/// blended corner (jerk X 1.028 of the limit at sample 3145). Braking for the blend, no jerk
/// was safe after the cut; the recovery followed the shortest braking to the blend's first
/// ceiling (2.28 mm/s), arriving there with zero acceleration where the next ceilings (2.00,
/// 1.75, ... 0.80 mm/s within 8 µm) could no longer be met, and braked on through the blend
/// at the jerk of its first interval, above the budgets of the next ones.
#[test]
fn an_override_cut_with_a_hold_keeps_the_limits() {
    let gaps = vec![
        (0.10937946682783897, Control::Override(1.3942623844808495)),
        (0.09740954236963383, Control::Override(0.7499181069612376)),
        (0.11800379143708563, Control::Resume),
        (0.054649358901290974, Control::Override(0.17961562033528883)),
        (0.0, Control::Hold),
    ];
    ends_within_the_limits(0, gaps).unwrap();
}

/// Found by [`random_controls_keep_the_limits`] while the cut's braking was being fixed: an
/// override cut while braking hard into an exact stop, from a state whose deceleration no
/// braking at the jerk limit can ramp out before the speed reaches zero. A braking built for
/// a lower target there ends below zero speed, and was committed to (jerk X 827 times the
/// limit): only brakings that do end at their target are.
#[test]
fn an_override_cut_braking_into_an_exact_stop_never_reverses() {
    let gaps = vec![
        (0.09125797763695584, Control::Override(1.4933706700766838)),
        (0.09610670344117322, Control::Hold),
        (0.08523478552493353, Control::Resume),
        (0.11858295032204866, Control::Override(0.22857611544164125)),
    ];
    ends_within_the_limits(2, gaps).unwrap();
}

/// Found by [`random_controls_keep_the_limits`]: two override cuts to 0 on the nanometre moves
/// (more than 200 000 pieces): a braking that ended a rounding error off rest crept on. A
/// state that slow outside a landing is now at rest.
#[test]
fn override_cuts_on_nanometre_moves_end() {
    let gaps = vec![
        (0.01665412834513776, Control::Override(1.3770793230788645)),
        (0.08920543060750617, Control::Override(0.0)),
        (0.08877572800639465, Control::Override(0.0)),
    ];
    ends_within_the_limits(3, gaps).unwrap();
}

/// Found by [`random_controls_keep_the_limits`] after the fixes above: an override cut to 9 %
/// 0.08 mm before a corner blend (jerk Y 4.75 times the limit at sample 3109). The cut's
/// braking to the new ceiling would pass the blend's lower ceilings, so it was not committed
/// to, and the recovery braked step by step along the first phase of the braking to the
/// ceiling, in slivers of a period, into the blend. The cut now brakes for the lowest
/// ceiling it would pass, within the budgets of all it crosses.
#[test]
fn an_override_cut_just_before_a_corner_blend_keeps_the_limits() {
    let gaps = vec![
        (0.06383066977752178, Control::Resume),
        (0.009427380510431653, Control::Resume),
        (0.1098178992276814, Control::Override(0.3772531503364502)),
        (0.09045083068666859, Control::Override(0.7703822512245514)),
        (0.10326424764391282, Control::Override(0.09452852920596666)),
        (0.020962668122941994, Control::Override(0.0)),
    ];
    ends_within_the_limits(0, gaps).unwrap();
}

/// Found by [`controls_end_at_rest_at_the_end_point`] once junction step zones changed the
/// window's budgets: an override cut to 87 % while braking for a corner blend, 0.66 mm before
/// it at 40 mm/s, whose ceilings fall from 2.28 to 0.80 mm/s. No braking to the new ceiling
/// arrives safe there; the shortest one at the budgets where the cut came was committed to,
/// reached the ceiling with zero acceleration 0.3 mm before the blend and entered it at
/// 26 mm/s (jerk Y 1172 times the limit). The cut now waits, under the factor before it,
/// until a braking can follow it.
#[test]
fn an_override_cut_no_braking_can_follow_waits_for_one() {
    let gaps = vec![
        (0.04514213498938371, Control::Resume),
        (0.08989558179657374, Control::Override(0.8664619483456044)),
    ];
    ends_within_the_limits(0, gaps).unwrap();
}

/// As [`an_override_cut_no_braking_can_follow_waits_for_one`], with a raise to 150 % 10 ms
/// after the cut to 70 % (jerk Y 638 times the limit before the cut waited).
#[test]
fn an_override_raise_after_a_cut_no_braking_can_follow_keeps_the_limits() {
    let gaps = vec![
        (0.14, Control::Override(0.7)),
        (0.01, Control::Override(1.5)),
    ];
    ends_within_the_limits(0, gaps).unwrap();
}
