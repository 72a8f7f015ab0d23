//! The I/O events through the C ABI: `contour_cycle` flags the setpoints that carry some,
//! and `contour_cycle_io` reads them, as `contour simulate --events` lists them.

mod common;

use common::*;
use contour_ffi::*;
use contour_machine::Machine;
use contour_plan::offline::{Builder, io_events, plan_all_with_inputs};
use std::ptr::null_mut;
use std::sync::Arc;

const PROGRAM: &str = "G21 G90 G64 P0.02 F3000\nG1 X10\nM62 P1\nG1 X10 Y10\nM65 P2\n\
    M67 E3 Q4.5\nG4 P0.1\nG1 X20\nM101 P6\nM2\n";

/// `(k, code, channel, value bits, line)` of every event the C ABI reports.
fn through_the_abi() -> Vec<(u64, u16, u32, u64, u32)> {
    let mut got = Vec::new();
    let mut buf = [ContourIoEvent::default(); 1];
    let k2 = K::builtin(64);
    ok(k2.program(PROGRAM));
    k2.finish();
    for cycle in 0..1_000_000u64 {
        ok(k2.plan());
        let sp = k2.cycle(cycle);
        let mut count = usize::MAX;
        // SAFETY: a live handle, one writable event, a writable count.
        ok(unsafe { contour_cycle_io(k2.0, buf.as_mut_ptr(), buf.len(), &mut count) });
        assert_eq!(sp.flags & CONTOUR_FLAG_IO != 0, count > 0, "cycle {cycle}");
        assert!(count <= 2, "cycle {cycle}: {count}");
        if count > 1 {
            // More than the buffer holds: the count says so; read them all.
            let mut two = [ContourIoEvent::default(); 2];
            // SAFETY: as above, two events.
            ok(unsafe { contour_cycle_io(k2.0, two.as_mut_ptr(), 2, null_mut()) });
            assert_eq!(two[0], buf[0]);
            got.extend(
                two.iter()
                    .map(|e| (cycle, e.code, e.channel, e.value.to_bits(), e.line)),
            );
        } else if count == 1 {
            let e = buf[0];
            got.push((cycle, e.code, e.channel, e.value.to_bits(), e.line));
        }
        if sp.flags & CONTOUR_FLAG_END != 0 {
            break;
        }
    }
    got
}

#[test]
fn the_abi_reports_each_event_at_the_cycle_simulate_gives() {
    let got = through_the_abi();
    let m = Machine::builtin();
    let mut b = Builder::for_machine(m.planner_limits());
    for o in contour_gcode::program::Program::new(
        PROGRAM.as_bytes(),
        contour_gcode::Dialect::LinuxCnc,
        m.interp_config(),
    ) {
        if let contour_gcode::program::Output::Command(c) = o {
            b.command(&c, m.gcode.arc_radius_tolerance_mm).unwrap();
        }
    }
    let plan =
        plan_all_with_inputs(b.finish().1, m.planner_limits(), 1000, Arc::default()).unwrap();
    let want: Vec<_> = io_events(&plan.pieces, m.planner_limits().period_s)
        .iter()
        .map(|(k, e)| (*k, e.code, e.channel, e.value.to_bits(), e.line))
        .collect();
    assert_eq!(want.len(), 4);
    assert_eq!(got, want);
}

#[test]
fn a_null_buffer_is_refused_unless_empty() {
    let k = K::builtin(8);
    let mut count = 7;
    // SAFETY: a live handle; no buffer, no room.
    ok(unsafe { contour_cycle_io(k.0, null_mut(), 0, &mut count) });
    assert_eq!(count, 0);
    // SAFETY: a live handle; NULL with room claimed is refused before any write.
    let s = unsafe { contour_cycle_io(k.0, null_mut(), 4, null_mut()) };
    assert_eq!(s, ContourStatus::NullPointer);
}
