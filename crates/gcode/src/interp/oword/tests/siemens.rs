//! Siemens R parameters, structured control flow, jumps and subprograms.

use super::*;
use std::{format, vec};

#[test]
fn r_parameters_are_set_in_order_and_read_by_axis_words() {
    let r = siemens_ok("G90 G1 F600\nR1=10 R2=R1*2+SIN(30)\nX=R2 Y=R1-4\nX=R1+5\nM30\n");
    let m = r.moves();
    assert_eq!(m.len(), 2);
    assert!((m[0].end[0] - 20.5).abs() < 1e-12);
    assert_eq!(m[0].end[1], 6.0);
    assert_eq!(m[1].end[0], 15.0);
}

#[test]
fn functions_and_operators_follow_siemens() {
    let cases = [
        ("POT(3)", 9.0),
        ("TRUNC(-2.7)", -2.0),
        ("ROUND(2.5)", 3.0),
        ("ATAN2(1,1)", 45.0),
        ("SQRT(16)+ABS(-1)", 5.0),
        ("ASIN(1)+ACOS(1)", 90.0),
        ("COS(60)*TAN(45)", 0.5),
        ("2*(3+4)", 14.0),
        ("7 MOD 4", 3.0),
        ("10/4", 2.5),
        ("1==1", 1.0),
        ("1<>1", 0.0),
        ("2>=2 AND 1<2", 1.0),
        ("NOT 1 OR 0", 0.0),
        ("1>2 OR 2<=1", 0.0),
        ("-(2)", -2.0),
    ];
    for (expr, want) in cases {
        let r = siemens_ok(&format!("G1 F600\nR5={expr}\nX=R5\nM30\n"));
        let got = r.moves()[0].end[0];
        assert!((got - want).abs() < 1e-9, "{expr}: {got}");
    }
}

#[test]
fn ac_and_ic_hold_for_one_word() {
    let r = siemens_ok("G90 G1 F600\nX10 Y10\nX=IC(5) Y=AC(3)\nG91\nX=AC(1) Y2\nM30\n");
    let m = r.moves();
    assert_eq!((m[1].end[0], m[1].end[1]), (15.0, 3.0));
    assert_eq!((m[2].end[0], m[2].end[1]), (1.0, 5.0));
}

#[test]
fn cr_gives_the_arc_radius() {
    let r = siemens_ok("G90 G17 G1 F600 X0 Y0\nG2 X20 Y0 CR=10\nG3 X0 Y0 CR=-10\nM30\n");
    let m = r.moves();
    assert_eq!(m.len(), 3);
    assert_eq!(m[1].end[0], 20.0);
}

#[test]
fn if_else_endif_takes_one_branch() {
    let src = "G1 F600\nR1=2\nIF R1==2\nX1\nELSE\nX2\nENDIF\nIF R1>5\nX3\nELSE\nX4\nENDIF\n\
               IF R1<>2\nX5\nENDIF\nX6\nM30\n";
    assert_eq!(siemens_ok(src).xs(), [1.0, 4.0, 6.0]);
}

#[test]
fn a_skipped_branch_skips_the_structures_inside_it() {
    let src = "G1 F600\nIF 0\nIF 1\nX1\nELSE\nX2\nENDIF\nELSE\nX3\nENDIF\nM30\n";
    assert_eq!(siemens_ok(src).xs(), [3.0]);
}

#[test]
fn loops_run_as_written() {
    let src = "G1 F600\nR1=0\nWHILE R1<3\nR1=R1+1\nX=R1\nENDWHILE\n\
               FOR R2=1 TO 2\nY=R2\nENDFOR\n\
               REPEAT\nR1=R1-1\nZ=-R1\nUNTIL R1<=1\n\
               FOR R3=5 TO 4\nX99\nENDFOR\nM30\n";
    let r = siemens_ok(src);
    let ends: Vec<[f64; 3]> = r
        .moves()
        .iter()
        .map(|m| [m.end[0], m.end[1], m.end[2]])
        .collect();
    assert_eq!(
        ends,
        [
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [3.0, 0.0, 0.0],
            [3.0, 1.0, 0.0],
            [3.0, 2.0, 0.0],
            [3.0, 2.0, -2.0],
            [3.0, 2.0, -1.0],
        ]
    );
}

#[test]
fn nested_structures_match_by_position() {
    let src = "G1 F600\nFOR R1=1 TO 3\nIF R1==2\nWHILE R2<2\nR2=R2+1\nX=R1*10+R2\nENDWHILE\n\
               ELSE\nIF R1==3\nX=R1\nENDIF\nENDIF\nENDFOR\nM30\n";
    assert_eq!(siemens_ok(src).xs(), [21.0, 22.0, 3.0]);
}

#[test]
fn jumps_go_to_labels_and_block_numbers() {
    let src = "G1 F600\nR1=0\nTOP: R1=R1+1\nX=R1\nIF R1<3 GOTOB TOP\nGOTOF N50\nX99\n\
               N50 Y1\nGOTO LATER\nBACK: Y3\nGOTOC NOWHERE\nM30\nLATER: Y2\nGOTO BACK\n";
    let r = siemens_ok(src);
    assert_eq!(r.xs(), [1.0, 2.0, 3.0, 3.0, 3.0, 3.0]);
    let ys: Vec<f64> = r.moves().iter().map(|m| m.end[1]).collect();
    assert_eq!(ys[3..], [1.0, 2.0, 3.0]);
}

#[test]
fn a_jump_leaves_loops() {
    let src = "G1 F600\nLOOP\nR1=R1+1\nX=R1\nIF R1>=3 GOTOF OUT\nENDLOOP\nOUT: Y1\nM30\n";
    assert_eq!(siemens_ok(src).xs(), [1.0, 2.0, 3.0, 3.0]);
}

#[test]
fn procs_after_m30_are_called_with_repeats() {
    let src = "G1 F600\nR1=0\nSTEP P3\nL100\nSTEP\nM30\nPROC STEP\nR1=R1+1\nX=R1\nM17\n\
               PROC L100\nY5\nRET\n";
    let r = siemens_ok(src);
    assert_eq!(r.xs(), [1.0, 2.0, 3.0, 3.0, 4.0]);
    assert_eq!(r.lines(), [9, 9, 9, 12, 9]);
}

#[test]
fn a_body_ends_at_the_next_proc_or_the_end_of_the_file() {
    // A name starts with two letters: A1 would be an axis word.
    let src = "G1 F600\nAA1\nBB\nM30\nPROC AA1\nX1\nPROC BB\nX2\n";
    assert_eq!(siemens_ok(src).xs(), [1.0, 2.0]);
}

#[test]
fn def_variables_are_local_to_their_subprogram() {
    let src = "DEF REAL DD=2, EE\nG1 F600\nFOR EE=1 TO 2\nX=DD*EE\nENDFOR\nINNER\nX=DD\nM30\n\
               PROC INNER\nDEF INT DD=7\nY=DD\n";
    let r = siemens_ok(src);
    assert_eq!(r.xs(), [2.0, 4.0, 4.0, 2.0]);
    assert_eq!(r.moves()[2].end[1], 7.0);
}

#[test]
fn m17_in_the_main_program_ends_it() {
    let r = siemens_ok("G1 F600 X1\nM17\nX2\n");
    assert_eq!(r.xs(), [1.0]);
}

#[test]
fn spf_files_are_found_on_the_path_in_any_case() {
    let dir = std::env::temp_dir().join(format!("contour-spf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("Pocket.spf"), "PROC POCKET\nG1 X=R1\nY=R1\nM17\n").unwrap();
    std::fs::write(dir.join("L7.SPF"), "G1 Z=-R1\nRET\n").unwrap();
    let config = InterpConfig {
        subroutine_path: vec![dir.to_string_lossy().into_owned()],
        ..InterpConfig::default()
    };
    let src = "F600\nR1=2\nPOCKET\nR1=3\nPOCKET P2\nL7\nM30\n";
    let r = run_with(Dialect::Siemens, src, config);
    assert!(r.diags.is_empty(), "{:?}", r.diags);
    assert_eq!(r.xs(), [2.0, 2.0, 3.0, 3.0, 3.0, 3.0, 3.0]);
    // Moves of a subprogram file carry the line of the call.
    assert_eq!(r.lines(), [3, 3, 5, 5, 5, 5, 6]);
    assert_eq!(r.moves()[6].end[2], -3.0);
}
