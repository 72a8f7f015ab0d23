//! Siemens control-flow errors, each at its line and column.

use super::*;
use std::format;

#[test]
fn mismatched_and_stray_closers_are_reported_at_their_line() {
    assert_eq!(
        siemens_errors("G1 F600\nENDIF\nWHILE R1<1\nR1=1\nENDFOR\nENDWHILE\nM30\n"),
        [(2, 1, Code::ControlFlow), (5, 1, Code::ControlFlow)]
    );
    assert_eq!(
        siemens_errors("N10 G1 F600\nN20 UNTIL R1>0\nN30 ENDLOOP\nN40 ELSE\nM30\n"),
        [
            (2, 5, Code::ControlFlow),
            (3, 5, Code::ControlFlow),
            (4, 5, Code::ControlFlow)
        ]
    );
}

#[test]
fn unclosed_structures_are_reported_at_their_opening() {
    assert_eq!(
        siemens_errors("G1 F600\nIF R1==1\nX1\nM30\n"),
        [(2, 1, Code::ControlFlow)]
    );
    assert_eq!(
        siemens_errors("G1 F600\nFOR R1=1 TO 2\n  X1\n"),
        [(2, 1, Code::ControlFlow)]
    );
    assert_eq!(
        siemens_errors("G1 F600\nSUB\nM30\nPROC SUB\nREPEAT\nX1\n"),
        [(5, 1, Code::ControlFlow)]
    );
}

#[test]
fn missing_targets_are_errors_except_for_gotoc() {
    assert_eq!(
        siemens_errors("G1 F600\nGOTOF END1\nX1\nM30\n"),
        [(2, 1, Code::ControlFlow)]
    );
    assert_eq!(
        siemens_errors("G1 F600\n  GOTOB N5\nM30\n"),
        [(2, 3, Code::ControlFlow)]
    );
    assert_eq!(siemens_errors("G1 F600\nGOTOC N5\nX1\nM30\n"), []);
    // The program goes on after a jump whose target is not found.
    let r = run_with(
        Dialect::Siemens,
        "G1 F600\nGOTOC N5\nX1\nGOTOF NONE\nX2\nSUB\nM30\nPROC SUB\nGOTO NONE\nY1\n",
        InterpConfig::default(),
    );
    assert_eq!(r.errors(), [(4, Code::ControlFlow), (9, Code::ControlFlow)]);
    assert_eq!(r.xs(), [1.0, 2.0, 2.0]);
}

#[test]
fn a_jump_into_a_structure_is_an_error() {
    let src = "G1 F600\nGOTOF IN\nIF R1==1\nIN: X1\nENDIF\nIN: X2\nM30\n";
    assert_eq!(siemens_errors(src), [(2, 1, Code::ControlFlow)]);
}

#[test]
fn an_endless_loop_is_stopped_by_the_block_limit() {
    let config = InterpConfig {
        max_replayed_blocks: 1000,
        ..InterpConfig::default()
    };
    let r = run_with(
        Dialect::Siemens,
        "G1 F600\nLOOP\nX1\nX2\nENDLOOP\nM30\n",
        config,
    );
    assert_eq!(r.errors().last().map(|e| e.1), Some(Code::FlowLimit));
}

#[test]
fn recursion_is_limited() {
    let errors = siemens_errors("DEEP\nM30\nPROC DEEP\nDEEP\n");
    assert!(errors.contains(&(4, 1, Code::FlowLimit)), "{errors:?}");
}

#[test]
fn unknown_names_and_unsupported_forms_are_named() {
    let run = |src: &str| run_with(Dialect::Siemens, src, InterpConfig::default());
    let r = run("G1 F600\nMYSTERY\nL12\nM30\n");
    let found: Vec<(u32, Code)> = r.errors();
    assert_eq!(found, [(2, Code::Unsupported), (3, Code::UndefinedSub)]);
    assert!(
        r.diags[0].message.contains("MYSTERY"),
        "{}",
        r.diags[0].message
    );
    for (src, col, code) in [
        ("PROC P1(REAL A)\n", 8, Code::Unsupported),
        ("TRAORI\n", 1, Code::Unsupported),
        ("G1 IF R1>0\n", 4, Code::ControlFlow),
        ("R100=1\n", 1, Code::Unsupported),
        ("X=$AA_IM[X]\n", 3, Code::Unsupported),
        ("I=AC(1)\n", 3, Code::Unsupported),
        ("DEF STRING[8] S\n", 5, Code::Unsupported),
        ("IF R1=1 GOTOF A\n", 6, Code::ExprSyntax),
        ("WHILE R1<1 X1\n", 12, Code::ControlFlow),
        ("DEPTH=3\n", 1, Code::Unsupported),
        ("DEF REAL B\n", 10, Code::ExprSyntax),
        ("RET\n", 1, Code::ControlFlow),
        ("X=R1 +\n", 7, Code::MissingValue),
        ("R1=SIN(1,2)\n", 9, Code::ExprSyntax),
    ] {
        let errors = siemens_errors(&format!("{src}M30\n"));
        assert_eq!(errors, [(1, col, code)], "{src}");
    }
}

#[test]
fn a_failed_block_leaves_its_settings_undone() {
    let r = run_with(
        Dialect::Siemens,
        "G1 F600\nR1=5 R2=1/0\nX=R1\nM30\n",
        InterpConfig::default(),
    );
    assert_eq!(r.errors(), [(2, Code::MathDomain)]);
    assert_eq!(r.xs(), [0.0]);
}
