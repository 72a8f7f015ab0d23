//! Feed override, hold, resume and abort through the C ABI keep every setpoint within the
//! machine's limits (the project's verifier: velocity and acceleration to 1e-6, jerk to 1 %,
//! the path within the blend tolerance), act within the queue's reach, and the program still
//! ends exactly at its end point (after an abort: at rest, and new input runs from there).

mod common;

use common::*;
use contour_ffi::ContourSetpoint;
use contour_gcode::{Output, Program};
use contour_machine::Machine;
use contour_plan::verify::verify;
use contour_plan::{Path, blend};

/// Lines and arcs at F6000 (100 mm/s), corners blended within 0.01 mm.
const PROGRAM: &str = "\
G21 G90 G17 G64 P0.01 F6000
G1 X80
G1 X80 Y40
G3 X40 Y80 I-40 J0
G1 X0 Y80
G1 X0 Y0
M2
";
/// Queue capacity, pieces (each at most 2 ms: 16 cycles of 125 µs).
const CAPACITY: usize = 32;
/// A control acts within the queue plus the pieces the planner holds, cycles.
const REACH: u64 = (CAPACITY as u64 + 4) * 16;

fn programmed() -> Path {
    let m = Machine::builtin();
    let mut path = Path::default();
    for o in Program::new(
        PROGRAM.as_bytes(),
        contour_gcode::Dialect::LinuxCnc,
        m.interp_config(),
    ) {
        if let Output::Command(contour_gcode::command::Command::Move(mv)) = o {
            path.push(&mv, m.gcode.arc_radius_tolerance_mm).unwrap();
        }
    }
    path
}

/// Checks the limits (and, when `path` is given, the deviation and the end point).
fn assert_within_limits(trace: &[ContourSetpoint], path: Option<&Path>) {
    let m = Machine::builtin();
    let samples: Vec<[f64; 6]> = trace.iter().map(|s| s.position).collect();
    let period_s = m.planner_limits().period_s;
    let whole = programmed();
    let report = verify(&samples, period_s, path.unwrap_or(&whole), &m.axis_limits());
    let (deviation, end) = match path {
        Some(p) => (blend::max_tolerance(p) + 1e-6, 1e-9),
        None => (f64::INFINITY, f64::INFINITY),
    };
    if let Err(v) = report.within(1e-6, 1e-6, 0.01, deviation, end) {
        panic!("{v}");
    }
}

fn first_rest_after(trace: &[ContourSetpoint], k: u64) -> u64 {
    trace[k as usize..]
        .iter()
        .find(|s| s.speed_mm_s == 0.0)
        .expect("comes to rest")
        .k
}

#[test]
fn overrides_slow_down_and_speed_up_within_the_limits() {
    let k = K::builtin(CAPACITY);
    ok(k.program(PROGRAM));
    k.finish();
    let trace = k.run(200_000, |k, c| match c {
        4000 => {
            // SAFETY: a live handle.
            ok(unsafe { contour_ffi::contour_set_feed_override(k.0, 0.3) })
        }
        16000 => {
            // SAFETY: a live handle.
            ok(unsafe { contour_ffi::contour_set_feed_override(k.0, 1.5) })
        }
        _ => {}
    });
    assert!(k.is_done());
    assert_within_limits(&trace, Some(&programmed()));
    let speed = |c: u64| trace[c as usize].speed_mm_s;
    assert!(speed(4000) > 99.0);
    assert!(
        (speed(4000 + REACH + 800) - 30.0).abs() < 1e-6,
        "{}",
        speed(4000 + REACH + 800)
    );
    assert!(
        trace.iter().any(|s| (s.speed_mm_s - 150.0).abs() < 1e-6),
        "150 % reached"
    );
}

#[test]
fn a_hold_stops_along_the_path_and_resume_finishes_the_program() {
    let k = K::builtin(CAPACITY);
    ok(k.program(PROGRAM));
    k.finish();
    let trace = k.run(200_000, |k, c| match c {
        5000 => {
            // SAFETY: a live handle.
            ok(unsafe { contour_ffi::contour_hold(k.0) })
        }
        9000 => {
            // SAFETY: a live handle.
            ok(unsafe { contour_ffi::contour_resume(k.0) })
        }
        _ => {}
    });
    assert!(k.is_done());
    assert_within_limits(&trace, Some(&programmed()));
    let stopped = first_rest_after(&trace, 5000);
    assert!(stopped < 5000 + REACH + 800, "at rest at {stopped}");
    assert!(
        trace[stopped as usize..9000]
            .iter()
            .all(|s| s.speed_mm_s == 0.0)
    );
    let fastest = trace[9000..9000 + REACH as usize + 2000]
        .iter()
        .map(|s| s.speed_mm_s)
        .fold(0.0, f64::max);
    assert!(
        fastest > 50.0,
        "moving again after the resume: {fastest} mm/s"
    );
}

#[test]
fn an_abort_stops_and_new_input_runs_from_where_it_stopped() {
    let k = K::builtin(CAPACITY);
    ok(k.program(PROGRAM));
    k.finish();
    let mut trace = Vec::new();
    for c in 0..20_000u64 {
        if c == 6000 {
            // SAFETY: a live handle.
            ok(unsafe { contour_ffi::contour_abort(k.0) });
        }
        ok(k.plan());
        trace.push(k.cycle(c));
    }
    assert!(!k.is_done(), "an abort is not the end of the program");
    let stopped = first_rest_after(&trace, 6000);
    assert!(stopped < 6000 + REACH + 800, "at rest at {stopped}");
    assert!(
        trace[stopped as usize..]
            .iter()
            .all(|s| s.speed_mm_s == 0.0)
    );
    let mut idle = false;
    // SAFETY: a live handle and a writable bool.
    ok(unsafe { contour_ffi::contour_is_idle(k.0, &mut idle) });
    assert!(idle);
    let at = trace.last().unwrap().position;
    let mut from = [0.0; 6];
    // SAFETY: a live handle and 6 writable doubles.
    ok(unsafe { contour_ffi::contour_position(k.0, &mut from) });
    assert_eq!(from, at, "new input starts where the motion stopped");
    // Back to the origin with a direct move, then the end.
    ok(k.line([0.0; 6], 50.0, 100));
    k.finish();
    let mut tail = Vec::new();
    for c in 20_000..200_000u64 {
        ok(k.plan());
        let sp = k.cycle(c);
        tail.push(sp);
        if sp.flags & contour_ffi::CONTOUR_FLAG_END != 0 {
            break;
        }
    }
    assert!(k.is_done());
    assert_eq!(tail.last().unwrap().position, [0.0; 6]);
    assert!(tail.iter().all(|s| s.line == 100 || s.speed_mm_s == 0.0));
    trace.extend(tail);
    assert_within_limits(&trace, None);
}
