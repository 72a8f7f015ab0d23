//! Fanuc-style numbered subprograms: M98 / M99.

use super::*;

const F: Dialect = Dialect::Fanuc;

fn fanuc(src: &str) -> Run {
    run_with(F, src, InterpConfig::default())
}

#[test]
fn m98_calls_a_later_program_with_repeats() {
    let src =
        "%\nO1000 (MAIN)\nG21 G91 F600\nM98 P100 L3\nG1 Y1\nM98 P100\nM30\nO100\nG1 X1\nM99\n%\n";
    let r = fanuc(src);
    assert!(r.diags.is_empty(), "{:?}", r.diags);
    assert_eq!(r.lines(), [9, 9, 9, 5, 9]);
    let ys: Vec<f64> = r.moves().iter().map(|m| m.end[1]).collect();
    assert_eq!(ys, [0.0, 0.0, 0.0, 1.0, 1.0]);
}

#[test]
fn fanuc_packed_repeat_count_and_nesting() {
    // P30010: three times O10; O10 calls O20 twice. #1 is shared.
    let src = "%\nO1\n#1=0\nG91 F600\nM98 P30010\nG1 Y#1\nM30\nO10\nM98 P20 L2\nM99\nO20\n\
               #1=[#1+1]\nG1 X1\nM99\n%\n";
    let r = fanuc(src);
    assert!(r.diags.is_empty(), "{:?}", r.diags);
    assert_eq!(r.moves().len(), 7);
    assert_eq!(r.moves()[6].end[1], 6.0);
    // In the LinuxCNC dialect P is the number as written.
    let r = run("G91 F600\nM98 P30010\nM2\nO30010\nG1 X1\nM99\n");
    assert!(r.diags.is_empty(), "{:?}", r.diags);
    assert_eq!(r.xs(), [1.0]);
}

#[test]
fn l0_does_not_run_and_a_missing_program_is_reported() {
    let r = fanuc("%\nO1\nG91 F600\nM98 P5 L0\nG1 X1\nM30\nO5\nG1 Y1\nM99\n%\n");
    assert_eq!(r.xs(), [1.0]);
    let r = fanuc("%\nO1\nG91 F600\nM98 P7\nG1 X1\nM30\n%\n");
    assert_eq!(r.errors(), [(4, Code::UndefinedSub)]);
    assert_eq!(r.xs(), [1.0]);
}

#[test]
fn an_earlier_program_is_called_without_searching() {
    let r = fanuc("%\nG91 F600\nM98 P5\nM98 P5\nM30\nO5\nG1 X1\nM99\n%\n");
    assert!(r.diags.is_empty(), "{:?}", r.diags);
    assert_eq!(r.xs(), [1.0, 2.0]);
}

#[test]
fn block_deleted_m99_does_not_end_a_program() {
    let src = "%\nO1\nG91 F600\nM98 P5\nM30\nO5\nG1 X1\n/M99\nG1 Y1\nM99\n%\n";
    let r = fanuc(src);
    assert_eq!(r.moves().len(), 1, "{:?}", r.diags);
    let r: Vec<Output> = Program::new(src.as_bytes(), F, InterpConfig::default())
        .block_delete(true)
        .collect();
    let moves = r
        .iter()
        .filter(|o| matches!(o, Output::Command(Command::Move(_))))
        .count();
    assert_eq!(moves, 2);
}

#[test]
fn m99_in_the_main_program_restarts_it_until_the_limit() {
    let config = InterpConfig {
        max_replayed_blocks: 100,
        ..InterpConfig::default()
    };
    let r = run_with(F, "%\nO1\nG91 F600\nG1 X1\nM99\n%\n", config.clone());
    assert_eq!(r.errors(), [(2, Code::FlowLimit)], "{:?}", r.diags);
    // 4 lines a pass: 25 passes and a bit.
    assert!(r.moves().len() >= 25, "{}", r.moves().len());
    // A pass that ends as the one before: reported at once, after two passes.
    let r = fanuc("%\nO1\nG90 F600\nG1 X1\nG1 X0\nM99\n%\n");
    assert_eq!(r.errors(), [(6, Code::FlowLimit)], "{:?}", r.diags);
    assert_eq!(r.moves().len(), 4);
    // A counter makes each pass differ until it ends the program.
    let r = run("G91 F600\nG1 X1\n#1=[#1+1]\nM98 P9 L[#1 GE 3]\nM99\nO9\nM30\nM99\n");
    assert!(r.diags.is_empty(), "{:?}", r.diags);
    assert_eq!(r.moves().len(), 3);
    // With block delete on, /M99 is skipped and the program ends.
    let r: Vec<Output> = Program::new(
        "%\nO1\nG91 F600\nG1 X1\n/M99\nM30\n%\n".as_bytes(),
        F,
        config,
    )
    .block_delete(true)
    .collect();
    assert_eq!(r.len(), 2, "{r:?}");
}

#[test]
fn styles_do_not_mix() {
    let r = run("o100 sub\no100 endsub\nM98 P100\nO200\nM99\no200 call\nM2\n");
    assert_eq!(r.errors(), [(3, Code::ControlFlow), (6, Code::ControlFlow)]);
    let r = run("o1 sub\nM99\no1 endsub\no1 call\nM98 P2\nM2\nO2\no1 return\nM99\n");
    assert_eq!(r.errors(), [(2, Code::ControlFlow), (8, Code::ControlFlow)]);
}

#[test]
fn m98_needs_a_program_number() {
    let r = fanuc("%\nM98 L2\nM98 P-1\nM99 P10\nM30\n%\n");
    assert_eq!(
        r.errors(),
        [
            (2, Code::MissingWord),
            (3, Code::MissingWord),
            (4, Code::Unsupported)
        ]
    );
}

#[test]
fn main_lines_read_ahead_run_after_the_call() {
    // The search for O100 passes G1 X1 and O200; both are there afterwards.
    let r = run(
        "G91 F600\nM98 P100\nG1 X1\nM98 P200\nO200\nG1 Z1\nM99\nO100\nG1 Y1\nM99\n\
                 G1 X2\nM2\n",
    );
    assert!(r.diags.is_empty(), "{:?}", r.diags);
    assert_eq!(r.lines(), [9, 3, 6, 11]);
}

#[test]
fn numbered_programs_called_from_o_subs() {
    let r = run("G91 F600\no1 sub\nM98 P5 L2\no1 endsub\no1 call\nM2\nO5\nG1 X1\nM99\n");
    assert!(r.diags.is_empty(), "{:?}", r.diags);
    assert_eq!(r.xs(), [1.0, 2.0]);
}

#[test]
fn a_long_main_program_cannot_restart() {
    let mut src = String::from("%\nO1\nG91 F600\n");
    for _ in 0..40_000 {
        src.push_str("G1 X1\n");
    }
    src.push_str("M99\n%\n");
    let r = fanuc(&src);
    assert_eq!(r.errors(), [(40_004, Code::FlowLimit)]);
    assert_eq!(r.moves().len(), 40_000);
}

#[test]
fn a_program_without_m99_is_reported_and_still_returns() {
    let r = fanuc("%\nO1\nG91 F600\nM98 P5\nG1 Y1\nM30\nO5\nG1 X1\nO6\nG1 Z1\nM99\n%\n");
    assert_eq!(r.errors(), [(7, Code::ControlFlow)]);
    assert_eq!(r.lines(), [8, 5]);
}
