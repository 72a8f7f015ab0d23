//! Conditionals and loops.

use super::*;
use std::format;
use std::vec;

#[test]
fn if_takes_the_first_true_branch_only() {
    let prog = |v: &str| {
        format!(
            "G21 G90 F600\n#1 = {v}\no102 if [#1 GT 5]\nG1 X1\no102 elseif [#1 LT 2]\nG1 X2\n\
             o102 elseif [#1 LT 3]\nG1 X3\no102 else\nG1 X4\no102 endif\nG1 X9\nM2\n"
        )
    };
    assert_eq!(ok(&prog("6")).xs(), [1.0, 9.0]);
    assert_eq!(ok(&prog("1")).xs(), [2.0, 9.0]);
    assert_eq!(ok(&prog("2.5")).xs(), [3.0, 9.0]);
    assert_eq!(ok(&prog("4")).xs(), [4.0, 9.0]);
    // Without else, nothing.
    let r = ok("F600\no1 if [0]\nG1 X1\no1 endif\nG1 X2\nM2\n");
    assert_eq!(r.xs(), [2.0]);
}

#[test]
fn nested_conditionals_and_named_labels() {
    let r = ok(
        "F600\n#1=1\no<outer> if [#1]\n o<inner> if [0]\n  G1 X1\n o<inner> else\n  \
                G1 X2\n o<inner> endif\no<outer> else\n G1 X3\no<outer> endif\nM2\n",
    );
    assert_eq!(r.xs(), [2.0]);
}

#[test]
fn while_loops_test_first_and_keep_their_lines() {
    let r = ok(
        "G21 F600\n#1 = 0\no101 while [#1 LT 3]\nG1 X#1\n#1 = [#1+1]\no101 endwhile\n\
                G1 X9\nM2\n",
    );
    assert_eq!(r.xs(), [0.0, 1.0, 2.0, 9.0]);
    // Every move keeps the line of the block that produced it.
    assert_eq!(r.lines(), [4, 4, 4, 7]);
    let r = ok("F600\no1 while [0]\nG1 X1\no1 endwhile\nG1 X2\nM2\n");
    assert_eq!(r.xs(), [2.0]);
}

#[test]
fn do_while_runs_once_before_testing() {
    let r = ok("F600\n#1=5\no100 do\nG1 X#1\n#1=[#1+1]\no100 while [#1 LT 3]\nM2\n");
    assert_eq!(r.xs(), [5.0]);
    let r = ok("F600\n#1=0\no100 do\nG1 X#1\n#1=[#1+1]\no100 while [#1 LT 3]\nG1 X9\nM2\n");
    assert_eq!(r.xs(), [0.0, 1.0, 2.0, 9.0]);
}

#[test]
fn repeat_runs_its_count() {
    let r = ok("G91 F600\no103 repeat [3]\nG1 X1\no103 endrepeat\nG90\nM2\n");
    assert_eq!(r.xs(), [1.0, 2.0, 3.0]);
    let r = ok("F600\no1 repeat [0]\nG1 X1\no1 endrepeat\nG1 X2\nM2\n");
    assert_eq!(r.xs(), [2.0]);
    // Counts are rounded; a computed count.
    let r = ok("G91 F600\n#2=1.6\no1 repeat [#2]\nG1 X1\no1 endrepeat\nM2\n");
    assert_eq!(r.xs(), [1.0, 2.0]);
}

#[test]
fn break_and_continue() {
    let r = ok(
        "F600\n#1=0\no1 while [#1 LT 10]\n#1=[#1+1]\no2 if [#1 EQ 2]\no1 continue\n\
                o2 endif\no3 if [#1 EQ 4]\no1 break\no3 endif\nG1 X#1\no1 endwhile\nG1 X9\nM2\n",
    );
    assert_eq!(r.xs(), [1.0, 3.0, 9.0]);
    // continue in a do loop goes to the test; in repeat to the count.
    let r = ok(
        "F600\n#1=0\no1 do\n#1=[#1+1]\no2 if [#1 LT 3]\no1 continue\no2 endif\nG1 X#1\n\
                o1 while [#1 LT 4]\nM2\n",
    );
    assert_eq!(r.xs(), [3.0, 4.0]);
    let r = ok(
        "G91 F600\n#1=0\no1 repeat [4]\n#1=[#1+1]\no2 if [#1 EQ 2]\no1 continue\n\
                o2 endif\nG1 X1\no1 endrepeat\nM2\n",
    );
    assert_eq!(r.xs(), [1.0, 2.0, 3.0]);
    // break out of an inner repeat from an if.
    let r = ok(
        "G91 F600\no1 repeat [2]\no2 repeat [5]\nG1 X1\no2 break\no2 endrepeat\n\
                G1 Y1\no1 endrepeat\nM2\n",
    );
    assert_eq!(r.moves().len(), 4);
}

#[test]
fn nested_loops_unroll() {
    let r = ok(
        "G21 F600\n#1=0\no1 while [#1 LT 2]\n#2=0\no2 while [#2 LT 3]\n\
                G1 X[#1*10+#2]\n#2=[#2+1]\no2 endwhile\n#1=[#1+1]\no1 endwhile\nM2\n",
    );
    assert_eq!(r.xs(), [0.0, 1.0, 2.0, 10.0, 11.0, 12.0]);
}

#[test]
fn computed_labels() {
    let r = ok(
        "F600\n#1=5\no[#1+2] if [1]\nG1 X1\no7 endif\no#1 repeat [2]\nG1 X2\n\
                o5 endrepeat\nM2\n",
    );
    assert_eq!(r.xs(), [1.0, 2.0, 2.0]);
}

#[test]
fn a_window_is_dropped_after_the_loop() {
    // Loops far apart: the lines between them run once, in order.
    let mut src = String::from("G91 F600\n");
    for i in 0..3 {
        src.push_str(&format!("o{i} repeat [2]\nG1 X1\no{i} endrepeat\nG1 Y1\n"));
    }
    src.push_str("M2\n");
    let r = ok(&src);
    let ys: Vec<f64> = r.moves().iter().map(|m| m.end[1]).collect();
    assert_eq!(ys, [0.0, 0.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 3.0]);
}

#[test]
fn errors_inside_loops_are_given_once() {
    let r = run("F600\no1 repeat [3]\nG1 X1 Q1\nG2 X5\no1 endrepeat\nM2\n");
    let codes: Vec<(u32, Code)> = r.diags.iter().map(|d| (d.span.line, d.code)).collect();
    assert_eq!(
        codes,
        vec![(3, Code::UnusedWord), (4, Code::ArcGeometry)],
        "{:?}",
        r.diags
    );
}

#[test]
fn skips_pass_over_other_labels() {
    let r = ok(
        "F600\no1 if [0]\no2 if [1]\nG1 X1\no2 else\nG1 X2\no2 endif\no1 else\nG1 X3\n\
                o1 endif\nM2\n",
    );
    assert_eq!(r.xs(), [3.0]);
}

#[test]
fn a_definition_inside_a_loop_is_read_once() {
    let r = ok(
        "G91 F600\no1 repeat [3]\no100 sub\nG1 Y1\no100 endsub\no100 call\nG1 X1\n\
                o1 endrepeat\nM2\n",
    );
    assert_eq!(r.moves().len(), 6);
    assert_eq!(r.lines(), [4, 7, 4, 7, 4, 7]);
}

#[test]
fn a_definition_in_a_skipped_branch_is_still_read() {
    let r = ok("F600\no1 if [0]\no100 sub\nG1 X1\no100 endsub\no1 endif\no100 call\nM2\n");
    assert_eq!(r.xs(), [1.0]);
}

#[test]
fn loops_after_a_long_program_start() {
    // More than the restart tape keeps: the window is dropped, then kept again for a loop.
    let mut src = String::from("G21 G91 F600\n");
    for _ in 0..40_000 {
        src.push_str("G1 X0.001\n");
    }
    src.push_str("o1 repeat [3]\nG1 Y1\no1 endrepeat\nG1 Z1\nM2\n");
    let r = ok(&src);
    let m = r.moves();
    assert_eq!(m.len(), 40_004);
    assert_eq!(r.lines()[40_000..], [40_003, 40_003, 40_003, 40_005]);
    assert!((m[40_003].end[0] - 40.0).abs() < 1e-6);
    assert_eq!(m[40_003].end[1], 3.0);
}

#[test]
fn return_from_inside_loops() {
    let r = ok(
        "G91 F600\no1 sub\no2 while [1]\no3 repeat [5]\nG1 X1\no4 if [#<_x> GE 2]\n\
                o1 return [7]\no4 endif\n#<_x>=[#<_x>+1]\no3 endrepeat\no2 endwhile\no1 endsub\n\
                #<_x>=0\no1 call\nG1 Y#<_value>\nM2\n",
    );
    assert_eq!(r.moves().len(), 4);
    assert_eq!(r.moves()[3].end[1], 7.0);
}
