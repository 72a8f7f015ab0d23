//! The C ABI's calls: direct moves plan as the same G-code does, NURBS end on their last
//! control point within the limits, and every failure is a status with a message naming
//! what is wrong (never a crash).

mod common;

use common::*;
use contour_ffi::*;
use contour_gcode::command::{Command, Feed, Geometry, Move, Nurbs};
use contour_machine::Machine;
use contour_plan::Path;
use contour_plan::verify::verify;
use std::ffi::CStr;
use std::ptr::{null, null_mut};

fn trace(k: &K) -> Vec<(Vec<u64>, u32)> {
    k.run(1_000_000, |_, _| {})
        .iter()
        .map(|s| (s.position.iter().map(|x| x.to_bits()).collect(), s.line))
        .collect()
}

#[test]
fn direct_lines_and_arcs_plan_as_the_same_gcode() {
    let gcode = K::builtin(16);
    ok(gcode.program("G21 G90 G17 G64 P0.01\nG1 X40 F3000\nG3 X20 Y20 I-20 J0\nG1 X0 Y0\nM2\n"));
    gcode.finish();
    let direct = K::builtin(16);
    // SAFETY: a live handle, 6 doubles for every end, 3 for the centre.
    unsafe {
        ok(contour_set_path_control(direct.0, CONTOUR_PATH_BLEND, 0.01));
        ok(direct.line([40.0, 0.0, 0.0, 0.0, 0.0, 0.0], 50.0, 2));
        let end = [20.0, 20.0, 0.0, 0.0, 0.0, 0.0];
        let center = [20.0, 0.0, 0.0];
        ok(contour_add_arc(
            direct.0,
            end.as_ptr(),
            center.as_ptr(),
            CONTOUR_PLANE_XY,
            false,
            0,
            50.0,
            3,
        ));
        ok(direct.line([0.0; 6], 50.0, 4));
        ok(contour_add_stop(direct.0, 5));
    }
    direct.finish();
    let (a, b) = (trace(&gcode), trace(&direct));
    assert!(a.len() > 1000);
    assert!(
        a == b,
        "the traces differ ({} and {} cycles)",
        a.len(),
        b.len()
    );
}

#[test]
fn a_nurbs_ends_on_its_last_control_point_within_the_limits() {
    let points: [[f64; 6]; 5] = [
        [0.0; 6],
        [10.0, 20.0, 0.0, 0.0, 0.0, 0.0],
        [30.0, -10.0, 2.0, 0.0, 0.0, 0.0],
        [50.0, 15.0, 4.0, 0.0, 0.0, 0.0],
        [60.0, 0.0, 5.0, 0.0, 0.0, 0.0],
    ];
    let weights = [1.0, 2.0, 1.0, 0.5, 1.0];
    let k = K::builtin(16);
    let flat: Vec<f64> = points.iter().flatten().copied().collect();
    // SAFETY: a live handle; 5 points of 6 doubles, 5 weights, no knots.
    ok(unsafe {
        contour_add_nurbs(
            k.0,
            3,
            flat.as_ptr(),
            5,
            weights.as_ptr(),
            null(),
            0,
            40.0,
            7,
        )
    });
    k.finish();
    let run = k.run(1_000_000, |_, _| {});
    assert_eq!(run.last().unwrap().position, points[4]);
    assert!(
        run.iter()
            .all(|s| s.speed_mm_s <= 40.0 + 1e-9 && (s.line == 7))
    );
    let m = Machine::builtin();
    let mv = Move {
        line: 7,
        start: points[0],
        end: points[4],
        geometry: Geometry::Nurbs(Nurbs {
            degree: 3,
            knots: contour_gcode::interp::uniform_knots(5, 4),
            points: points.to_vec(),
            weights: weights.to_vec(),
        }),
        feed: Feed::Velocity(40.0),
        modes: contour_gcode::command::Modes {
            path: contour_gcode::command::PathControl::ExactPath,
            exact_stop_here: false,
            soft: true,
            dynamics: contour_gcode::command::Dynamics::Norm,
            feed_forward: false,
            smoothing_mm: 0.0,
        },
        programmed: None,
    };
    let _ = Command::Move(mv.clone());
    let mut path = Path::default();
    path.push(&mv, 1e-3).unwrap();
    let samples: Vec<[f64; 6]> = run.iter().map(|s| s.position).collect();
    let report = verify(
        &samples,
        m.planner_limits().period_s,
        &path,
        &m.axis_limits(),
    );
    if let Err(v) = report.within(1e-6, 1e-6, 0.01, 1e-6, 1e-9) {
        panic!("{v}");
    }
}

#[test]
fn failures_are_statuses_with_messages() {
    let (s, msg) = K::from_toml("[axes.x]\nmax_acel = 1\n", 8).err().unwrap();
    assert_eq!(s, ContourStatus::Machine);
    assert!(msg.contains("unknown key 'axes.x.max_acel'"), "{msg}");

    let mut limits = ContourMachineLimits {
        period_us: 1000,
        lookahead_blocks: 200,
        path_tolerance_mm: 0.01,
        chord_tolerance_mm: 0.001,
        ..ContourMachineLimits::default()
    };
    let mut h = null_mut();
    assert_eq!(
        // SAFETY: valid pointers.
        unsafe { contour_new(&limits, 8, null(), &mut h) },
        ContourStatus::Machine
    );
    assert!(
        last_error().contains("max_velocity_mm_s"),
        "{}",
        last_error()
    );
    let axis = ContourAxisLimits {
        max_velocity_mm_s: 100.0,
        max_acceleration_mm_s2: 1000.0,
        max_jerk_mm_s3: 50_000.0,
        max_rapid_mm_s: 100.0,
    };
    limits.axes[..3].fill(axis);
    // SAFETY: valid pointers; the handle is freed by `K`.
    ok(unsafe { contour_new(&limits, 8, null(), &mut h) });
    let k = K(h);
    // SAFETY: a live handle.
    assert_eq!(unsafe { contour_period_s(k.0) }, 1e-3);
    assert_eq!(
        k.line([1.0, 0.0, 0.0, 0.0, 0.0, 0.0], -1.0, 3),
        ContourStatus::Argument
    );
    assert!(last_error().contains("line 3"), "{}", last_error());
    let (end, center) = ([10.0, 0.0, 0.0, 0.0, 0.0, 0.0], [3.0, 0.0, 0.0]);
    // SAFETY: a live handle, 6 and 3 doubles.
    let s = unsafe {
        contour_add_arc(
            k.0,
            end.as_ptr(),
            center.as_ptr(),
            CONTOUR_PLANE_XY,
            true,
            0,
            10.0,
            4,
        )
    };
    assert_eq!(s, ContourStatus::Argument, "radii 3 and 7 mm");
    assert!(
        last_error().contains("line 4: the radius to the end"),
        "{}",
        last_error()
    );
    let flat = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 0.0];
    // SAFETY: a live handle, 2 points.
    let s = unsafe { contour_add_nurbs(k.0, 1, flat.as_ptr(), 2, null(), null(), 0, 10.0, 5) };
    assert_eq!(
        s,
        ContourStatus::Argument,
        "the first point is not the start"
    );
    k.finish();
    assert_eq!(k.line([1.0; 6], 10.0, 6), ContourStatus::State);
    // SAFETY: NULL handles and pointers are refused.
    unsafe {
        assert_eq!(
            contour_plan_ahead(null_mut(), null_mut()),
            ContourStatus::NullPointer
        );
        let mut sp = ContourSetpoint::default();
        assert_eq!(
            contour_cycle(null_mut(), 0, &mut sp),
            ContourStatus::NullPointer
        );
        assert_eq!(
            contour_cycle(k.0, 0, null_mut()),
            ContourStatus::NullPointer
        );
        assert!(!contour_is_done(null()));
        let text = CStr::from_ptr(contour_status_text(ContourStatus::Program));
        assert_eq!(text.to_str().unwrap(), "program error");
    }
}

#[test]
fn a_program_error_stops_planning_at_its_line() {
    let k = K::builtin(16);
    ok(k.program("G21 G90 F600\nG1 X10\nG2 X20 R0\nG1 X30\n"));
    k.finish();
    let mut status = ContourStatus::Ok;
    for c in 0..100_000 {
        status = k.plan();
        if status != ContourStatus::Ok {
            break;
        }
        k.cycle(c);
    }
    assert_eq!(status, ContourStatus::Program);
    let msg = last_error();
    assert!(msg.starts_with("program: 3:"), "{msg}");
    // The message is cut to fit a small buffer, NUL-terminated, with its full length.
    let mut buf = [0xffu8; 8];
    // SAFETY: a writable buffer of 8 bytes.
    let n = unsafe { contour_last_error(buf.as_mut_ptr().cast(), buf.len()) };
    assert_eq!(n, msg.len());
    assert_eq!(&buf, b"program\0");
}
