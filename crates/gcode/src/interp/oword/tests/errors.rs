//! Every misuse gets its diagnostic at its line, and the program goes on.

use super::*;
use std::format;

fn errors(src: &str) -> Vec<(u32, Code)> {
    run(src).errors()
}

#[test]
fn closing_words_without_their_opening() {
    assert_eq!(errors("o1 endif\nM2\n"), [(1, Code::ControlFlow)]);
    assert_eq!(errors("o1 else\nM2\n"), [(1, Code::ControlFlow)]);
    assert_eq!(errors("o1 elseif [1]\nM2\n"), [(1, Code::ControlFlow)]);
    assert_eq!(errors("o1 endwhile\nM2\n"), [(1, Code::ControlFlow)]);
    assert_eq!(errors("o1 endrepeat\nM2\n"), [(1, Code::ControlFlow)]);
    assert_eq!(errors("o1 endsub\nM2\n"), [(1, Code::ControlFlow)]);
    assert_eq!(errors("o1 return\nM2\n"), [(1, Code::ControlFlow)]);
}

#[test]
fn break_and_continue_outside_a_loop() {
    assert_eq!(errors("o1 break\nM2\n"), [(1, Code::ControlFlow)]);
    assert_eq!(errors("o1 continue\nM2\n"), [(1, Code::ControlFlow)]);
    assert_eq!(
        errors("o1 if [1]\no1 break\no1 endif\nM2\n"),
        [(2, Code::ControlFlow)]
    );
}

#[test]
fn mismatched_labels() {
    // The endif names another label: reported there, and o100 is still open at the end.
    assert_eq!(
        errors("o100 if [1]\no101 endif\nM2\n"),
        [(2, Code::ControlFlow)]
    );
    assert_eq!(
        errors("o100 if [1]\no101 endif\no100 endif\nM2\n"),
        [(2, Code::ControlFlow)]
    );
    // endwhile of an if; endif of a while.
    assert_eq!(
        errors("o1 if [1]\no1 endwhile\no1 endif\nM2\n"),
        [(2, Code::ControlFlow)]
    );
    // An inner construct left open when the outer one closes.
    assert_eq!(
        errors("o1 if [1]\no2 if [1]\no1 endif\nM2\n"),
        [(2, Code::ControlFlow)]
    );
    // return naming another subroutine.
    assert_eq!(
        errors("o1 sub\no2 return\no1 endsub\no1 call\nM2\n"),
        [(2, Code::ControlFlow)]
    );
}

#[test]
fn labels_are_not_reused() {
    assert_eq!(
        errors("o1 if [1]\no1 endif\no1 repeat [1]\no1 endrepeat\nM2\n"),
        [(3, Code::ControlFlow), (4, Code::ControlFlow)]
    );
    assert_eq!(
        errors("o1 while [0]\no1 endwhile\no1 if [1]\no1 endif\nM2\n"),
        [(3, Code::ControlFlow), (4, Code::ControlFlow)]
    );
    assert_eq!(
        errors("o1 sub\no1 endsub\no1 sub\no1 endsub\nM2\n"),
        [(3, Code::ControlFlow)]
    );
}

#[test]
fn constructs_left_open_at_the_end() {
    assert_eq!(errors("o1 if [1]\nG0 X1\nM2\n"), []);
    assert_eq!(errors("o1 if [1]\nG0 X1\n"), [(1, Code::ControlFlow)]);
    assert_eq!(errors("o1 if [0]\nG0 X1\n"), [(1, Code::ControlFlow)]);
    assert_eq!(errors("o7 while [1]\nG0 X1\n"), [(1, Code::ControlFlow)]);
    assert_eq!(errors("o7 do\nG0 X1\n"), [(1, Code::ControlFlow)]);
    assert_eq!(errors("o100 sub\nG0 X1\n"), [(1, Code::ControlFlow)]);
    assert_eq!(
        errors("o100 sub\no1 if [1]\no100 endsub\no100 call\nM2\n"),
        [(2, Code::ControlFlow)]
    );
}

#[test]
fn definitions_do_not_nest() {
    let r = run("o1 sub\no2 sub\no2 endsub\no1 endsub\no1 call\no2 call\nM2\n");
    assert_eq!(
        r.errors(),
        [
            (2, Code::ControlFlow),
            (3, Code::ControlFlow),
            (6, Code::UndefinedSub)
        ],
        "{:?}",
        r.diags
    );
}

#[test]
fn undefined_subroutines() {
    assert_eq!(errors("o100 call\nM2\n"), [(1, Code::UndefinedSub)]);
    // Defined after the call: not yet defined at the call.
    assert_eq!(
        errors("o100 call\no100 sub\no100 endsub\nM2\n"),
        [(1, Code::UndefinedSub)]
    );
}

#[test]
fn bad_expressions_skip_the_construct() {
    // The condition fails to evaluate: reported, the body skipped, the endif still matches.
    let r = run("F600\no1 if [#<nope>]\nG1 X1\no1 endif\nG1 X2\nM2\n");
    assert_eq!(r.errors(), [(2, Code::ParamUndefined)]);
    assert_eq!(r.xs(), [2.0]);
    let r = run("F600\no1 while [1/0]\nG1 X1\no1 endwhile\nG1 X2\nM2\n");
    assert_eq!(r.errors(), [(2, Code::MathDomain)]);
    assert_eq!(r.xs(), [2.0]);
    assert_eq!(errors("o[1.5] if [1]\nM2\n"), [(1, Code::ControlFlow)]);
}

#[test]
fn an_endless_loop_stops_at_the_limit() {
    let config = InterpConfig {
        max_replayed_blocks: 1000,
        ..InterpConfig::default()
    };
    let r = run_with(
        Dialect::LinuxCnc,
        "G91 F600\no1 while [1]\nG1 X1\no1 endwhile\nM2\n",
        config.clone(),
    );
    assert_eq!(r.errors(), [(3, Code::FlowLimit)], "{:?}", r.diags);
    assert!(r.moves().len() > 300);
    // Infinite recursion stops at the depth limit instead.
    let r = run_with(
        Dialect::LinuxCnc,
        "o1 sub\no1 call\no1 endsub\no1 call\nM2\n",
        config,
    );
    assert_eq!(r.errors(), [(2, Code::FlowLimit)]);
}

#[test]
fn errors_in_subroutine_bodies_point_inside() {
    let r = run("o1 sub\nG2 X1\no1 endsub\no1 call\no1 call\nM2\n");
    // Given once although it ran twice.
    assert_eq!(r.errors(), [(2, Code::ArcGeometry)]);
}

#[test]
fn kept_lines_have_a_limit() {
    let config = InterpConfig {
        max_kept_bytes: 2000,
        ..InterpConfig::default()
    };
    let body = "G1 X0.001 Y0.001\n".repeat(100);
    // A subroutine body.
    let r = run_with(
        Dialect::LinuxCnc,
        &format!("G91 F600\no1 sub\n{body}o1 endsub\no1 call\nM2\n"),
        config.clone(),
    );
    assert_eq!(r.errors().len(), 1, "{:?}", r.diags);
    let (line, code) = r.errors()[0];
    assert_eq!(code, Code::FlowLimit);
    assert!(line > 3 && line < 100, "{line}");
    assert!(r.moves().is_empty());
    // A loop body, past the first MiB that is kept for a restart anyway.
    let start = "G1 X0.001\n".repeat(40_000);
    let r = run_with(
        Dialect::LinuxCnc,
        &format!("G91 F600\n{start}o1 repeat [2]\n{body}o1 endrepeat\nM2\n"),
        config,
    );
    assert_eq!(r.errors().len(), 1, "{:?}", r.diags);
    assert_eq!(r.errors()[0].1, Code::FlowLimit);
    assert!(r.moves().len() < 40_100);
}
