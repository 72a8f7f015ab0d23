//! Shrinks a failing case: drops program lines and controls one at a time while the case
//! still fails the same way (the same bound, as grossly, or the same kind of refusal), until
//! nothing more can go.

use super::run::{Failure, check_caught};
use contour_machine::Machine;
use contour_samples::campaign::TimedControl;
use std::mem::discriminant;

/// A bound broken by at least this factor is broken grossly (a planner failure, not a
/// margin).
const GROSS: f64 = 2.0;

/// True when `a` and `b` are the same kind of failure: the same bound broken (any axis), both
/// grossly or both not, or the same refusal.
fn same_kind(a: &Failure, b: &Failure) -> bool {
    let gross = |value: f64, allowed: f64| value >= GROSS * allowed;
    match (a, b) {
        (
            Failure::Limit {
                check: x,
                value: vx,
                allowed: ax,
                ..
            },
            Failure::Limit {
                check: y,
                value: vy,
                allowed: ay,
                ..
            },
        ) => x == y && gross(*vx, *ax) == gross(*vy, *ay),
        _ => discriminant(a) == discriminant(b),
    }
}

/// Lines a shrink keeps: the dialect's start and end markers (detection needs them).
fn kept(line: &str) -> bool {
    line == "%" || line.starts_with("%_N_") || line.starts_with(";$PATH") || line == "O1000"
}

/// A smaller case that fails like `program` with `controls` on `machine`, with the failure.
/// `None` when the case passes.
pub fn shrink(
    program: &str,
    machine: &Machine,
    controls: &[TimedControl],
) -> Option<(String, Vec<TimedControl>, Failure)> {
    let target = check_caught(program, machine, controls).err()?;
    let mut lines: Vec<String> = program.lines().map(str::to_owned).collect();
    let mut controls = controls.to_vec();
    let mut last = target.clone();
    let fails = |lines: &[String], controls: &[TimedControl]| {
        let text = lines.join("\n") + "\n";
        check_caught(&text, machine, controls)
            .err()
            .filter(|f| same_kind(f, &target))
    };
    loop {
        let mut shrunk = false;
        for i in (0..controls.len()).rev() {
            let mut fewer = controls.clone();
            fewer.remove(i);
            if let Some(f) = fails(&lines, &fewer) {
                (controls, last, shrunk) = (fewer, f, true);
            }
        }
        for i in (0..lines.len()).rev() {
            if i >= lines.len() || kept(&lines[i]) {
                continue;
            }
            let mut fewer = lines.clone();
            fewer.remove(i);
            if let Some(f) = fails(&fewer, &controls) {
                (lines, last, shrunk) = (fewer, f, true);
            }
        }
        if !shrunk {
            return Some((lines.join("\n") + "\n", controls, last));
        }
    }
}
