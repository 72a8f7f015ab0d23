//! Inputs the fuzzer found (`fuzz/crashes/`), replayed with the fuzz target's checks: no panic,
//! no non-finite coordinate leaves the interpreter, diagnostics have a place. The first byte of
//! each file picks the dialect as in `fuzz/fuzz_targets/program.rs`.

use contour_gcode::command::{Command, Geometry};
use contour_gcode::config::InterpConfig;
use contour_gcode::{Code, Dialect, Output, Program};

fn replay(data: &[u8]) -> Vec<Code> {
    let (&selector, src) = data.split_first().expect("selector byte");
    let dialect = match selector % 4 {
        0 => Dialect::LinuxCnc,
        1 => Dialect::Fanuc,
        2 => Dialect::Siemens,
        _ => contour_gcode::dialect::detect(src),
    };
    let mut codes = Vec::new();
    for out in Program::new(src, dialect, InterpConfig::default()) {
        match out {
            Output::Command(Command::Move(m)) => {
                assert!(m.start.iter().chain(&m.end).all(|v| v.is_finite()), "{m:?}");
                if let Geometry::Nurbs(n) = &m.geometry {
                    assert!(
                        n.points
                            .iter()
                            .flatten()
                            .chain(&n.knots)
                            .chain(&n.weights)
                            .all(|v| v.is_finite())
                    );
                }
                if let Geometry::Arc(a) = &m.geometry {
                    assert!(a.center.iter().all(|v| v.is_finite()));
                }
            }
            Output::Command(_) => {}
            Output::Diagnostic(d) => {
                assert!(d.span.line >= 1 && d.span.col >= 1, "{d:?}");
                codes.push(d.code);
            }
        }
    }
    codes
}

#[test]
fn crashes_found_by_the_fuzzer_are_diagnosed() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fuzz/crashes");
    let mut replayed = 0;
    for entry in std::fs::read_dir(dir).expect("fuzz/crashes") {
        let path = entry.unwrap().path();
        let codes = replay(&std::fs::read(&path).unwrap());
        assert!(
            codes.contains(&Code::NumberRange),
            "{}: {codes:?}",
            path.display()
        );
        replayed += 1;
    }
    assert!(replayed >= 8, "only {replayed} inputs");
}

#[test]
fn huge_values_are_out_of_range_everywhere() {
    let big = "1".to_string() + &"0".repeat(300);
    for (dialect, src) in [
        (Dialect::LinuxCnc, format!("G20 G1 X{big} F1\nM2\n")),
        (Dialect::LinuxCnc, "G1 X[10**300] F1\nM2\n".to_string()),
        (
            Dialect::LinuxCnc,
            "G91 G0 X999999999\n".repeat(2000) + "M2\n",
        ),
        (
            Dialect::Siemens,
            format!("G1 X0 F1\nBSPLINE X{big} Y1\nX2 Y2\nX3 Y0\nG1 X4\nM30\n"),
        ),
    ] {
        let mut data = vec![0u8];
        data[0] = match dialect {
            Dialect::LinuxCnc => 0,
            Dialect::Fanuc => 1,
            Dialect::Siemens => 2,
        };
        data.extend_from_slice(src.as_bytes());
        assert!(
            replay(&data).contains(&Code::NumberRange),
            "{}",
            &src[..src.len().min(80)]
        );
    }
}

#[test]
fn own_seeds_replay_with_their_checks() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fuzz/corpus/program");
    let mut seeds = 0;
    for entry in std::fs::read_dir(dir).expect("fuzz/corpus/program") {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if !name.starts_with("seed-") {
            continue;
        }
        let codes = replay(&std::fs::read(&path).unwrap());
        if name == "seed-oword-linuxcnc" {
            // The stray `o4 endif` and the call of an undefined subroutine.
            assert_eq!(codes, [Code::ControlFlow, Code::UndefinedSub], "{name}");
        }
        if name == "seed-m98-fanuc" {
            assert!(codes.is_empty(), "{name}: {codes:?}");
        }
        if name == "seed-siemens-flow.mpf" {
            // The stray ENDIF that GOTO jumps back to.
            assert_eq!(codes, [Code::ControlFlow], "{name}");
        }
        seeds += 1;
    }
    assert!(seeds >= 18, "only {seeds} seeds");
}
