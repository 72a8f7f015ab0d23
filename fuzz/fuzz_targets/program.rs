//! A whole program through `Program` with the default `InterpConfig`, but at most
//! [`MAX_REPLAYED_BLOCKS`] replayed lines or cycle moves (a loop or a tiny peck that runs for
//! millions of blocks is the flow-limit error's job, not a slow input's).
//!
//! The first byte picks the dialect (0 LinuxCNC, 1 Fanuc, 2 Siemens, 3 auto-detect with
//! `dialect::detect`, by `byte % 4`); the rest is the program. Every output is consumed.
//! Checks: no panic; every `Command::Move` has finite `start` and `end` and, for NURBS, finite
//! control points, knots and weights and, for arcs, a finite centre and radii; every
//! diagnostic has line >= 1 and col >= 1.
#![no_main]

use contour_gcode::command::{Axes, Command, Geometry};
use contour_gcode::config::InterpConfig;
use contour_gcode::{Dialect, Output, Program};
use libfuzzer_sys::fuzz_target;

/// The fuzzed programs' limit on replayed blocks.
const MAX_REPLAYED_BLOCKS: u64 = 10_000;

fuzz_target!(|data: &[u8]| {
    let Some((&selector, src)) = data.split_first() else {
        return;
    };
    let dialect = match selector % 4 {
        0 => Dialect::LinuxCnc,
        1 => Dialect::Fanuc,
        2 => Dialect::Siemens,
        _ => contour_gcode::dialect::detect(src),
    };
    let config = InterpConfig {
        max_replayed_blocks: MAX_REPLAYED_BLOCKS,
        ..InterpConfig::default()
    };
    for (i, out) in Program::new(src, dialect, config).enumerate() {
        match out {
            Output::Command(Command::Move(m)) => {
                finite_axes("start", &m.start, i, &m);
                finite_axes("end", &m.end, i, &m);
                if let Geometry::Arc(a) = &m.geometry {
                    assert!(
                        a.center.iter().all(|v| v.is_finite())
                            && a.start_radius_mm.is_finite()
                            && a.end_radius_mm.is_finite(),
                        "output {i}: arc centre or radius not finite in {m:?}"
                    );
                }
                if let Geometry::Nurbs(n) = &m.geometry {
                    for (j, p) in n.points.iter().enumerate() {
                        assert!(
                            p.iter().all(|v| v.is_finite()),
                            "output {i}: NURBS control point {j} not finite: {p:?} in {m:?}"
                        );
                    }
                    for (j, k) in n.knots.iter().enumerate() {
                        assert!(k.is_finite(), "output {i}: NURBS knot {j} not finite: {k} in {m:?}");
                    }
                    for (j, w) in n.weights.iter().enumerate() {
                        assert!(w.is_finite(), "output {i}: NURBS weight {j} not finite: {w} in {m:?}");
                    }
                }
            }
            Output::Command(Command::Event { .. }) => {}
            Output::Diagnostic(d) => {
                assert!(
                    d.span.line >= 1 && d.span.col >= 1,
                    "output {i}: diagnostic at line {} col {}: {d:?}",
                    d.span.line,
                    d.span.col
                );
            }
        }
    }
});

fn finite_axes(what: &str, a: &Axes, i: usize, m: &contour_gcode::command::Move) {
    assert!(
        a.iter().all(|v| v.is_finite()),
        "output {i}: move {what} not finite: {a:?} in {m:?}"
    );
}
