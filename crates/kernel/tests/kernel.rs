//! The kernel's input rules: a direct move waits for the next one until flushed, new input
//! continues from where the motion stands, warnings are kept for the caller, and a segment
//! the planner refuses stops the motion at the end of what came before it.

use contour_gcode::command::Feed;
use contour_kernel::{Cycle, Kernel, KernelError};
use contour_machine::Machine;

/// Plans and cycles from cycle `k` until the kernel is idle (or the end); the last setpoint.
fn run_until_idle(kernel: &mut Kernel, cycle: &mut Cycle, k: &mut u64) -> contour_kernel::Output {
    loop {
        kernel.plan_ahead().unwrap();
        let out = cycle.step(*k);
        *k += 1;
        if kernel.is_idle() || out.is_end() || *k > 1_000_000 {
            return out;
        }
    }
}

#[test]
fn a_direct_move_waits_for_the_next_until_flushed() {
    let (mut kernel, mut cycle) = Kernel::new(&Machine::builtin(), 16).unwrap();
    kernel
        .add_line([10.0, 0.0, 0.0, 0.0, 0.0, 0.0], Feed::Velocity(20.0), 1)
        .unwrap();
    assert_eq!(
        kernel.plan_ahead().unwrap(),
        0,
        "its end corner may still be blended"
    );
    kernel.flush().unwrap();
    let mut k = 0;
    let out = run_until_idle(&mut kernel, &mut cycle, &mut k);
    // At rest at the end of what was received (within a rounding error of the planner's
    // landing on the end of its window: only an exact stop lands exactly).
    assert!(
        (out.sample.position[0] - 10.0).abs() < 1e-6,
        "{:?}",
        out.sample.position
    );
    assert_eq!(out.sample.speed_mm_s, 0.0);
    assert_eq!(kernel.position(), [10.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    // More input later continues from there, then the end.
    kernel
        .add_line([10.0, 5.0, 0.0, 0.0, 0.0, 0.0], Feed::Velocity(20.0), 2)
        .unwrap();
    kernel.finish();
    let out = run_until_idle(&mut kernel, &mut cycle, &mut k);
    assert!(out.is_end(), "the end after finish");
    assert_eq!(out.sample.position[..2], [10.0, 5.0]);
    assert_eq!(kernel.controls().executing_line(), 2);
    assert!(kernel.controls().is_done());
    assert!(matches!(kernel.add_stop(3), Err(KernelError::State(_))));
}

#[test]
fn warnings_of_the_program_are_kept_for_the_caller() {
    let (mut kernel, mut cycle) = Kernel::new(&Machine::builtin(), 16).unwrap();
    kernel
        .push_program("G21 G90 G1 X5 F600\nG43 H1\nG1 X0\nM2\n", None)
        .unwrap();
    kernel.finish();
    let mut k = 0;
    assert!(run_until_idle(&mut kernel, &mut cycle, &mut k).is_end());
    let warning = kernel.take_warning().expect("a warning");
    assert!(
        warning.starts_with("2:1: warning[missing-word]: the machine has no tool table"),
        "{warning}"
    );
    assert_eq!(kernel.take_warning(), None);
}

#[test]
fn a_refused_segment_stops_the_motion_before_it() {
    let (mut kernel, mut cycle) = Kernel::new(&Machine::builtin(), 16).unwrap();
    // The built-in machine has no A axis.
    kernel
        .push_program("G21 G90 F600\nG1 X5\nM0\nG1 X8 A10\nG1 X0\n", None)
        .unwrap();
    kernel.finish();
    let mut k = 0;
    let err = loop {
        if let Err(e) = kernel.plan_ahead() {
            break e;
        }
        cycle.step(k);
        k += 1;
        assert!(k < 1_000_000);
    };
    assert!(
        matches!(err, KernelError::Plan(ref e) if e.line == 4),
        "{err}"
    );
    assert_eq!(
        err.to_string(),
        "line 4: cannot plan: an axis the machine does not have would move"
    );
    let out = run_until_idle(&mut kernel, &mut cycle, &mut k);
    assert!(out.is_end());
    assert_eq!(
        out.sample.position[0], 5.0,
        "at rest at the stop before line 4"
    );
}
