//! Random nests of subroutines, loops and conditionals give the same moves as the same program
//! written out flat (every loop unrolled, every call replaced by its body, every condition
//! decided).

use contour_gcode::command::{Axes, Command, Feed};
use contour_gcode::config::InterpConfig;
use contour_gcode::{Dialect, Output, Program};
use proptest::prelude::*;
use std::fmt::Write;

/// A piece of program.
#[derive(Debug, Clone)]
enum Node {
    /// `G1 X.. Y..` (incremental).
    Move(i8, i8),
    /// `G1 X#1` inside a subroutine: the call's first argument.
    MoveArg,
    /// `repeat [n]`.
    Repeat(u8, Vec<Node>),
    /// A `while` loop counting to `n`.
    While(u8, Vec<Node>),
    /// A `do` loop counting to `n` (runs at least once).
    DoWhile(u8, Vec<Node>),
    /// `if [a GT b]` then / else.
    If(i8, i8, Vec<Node>, Vec<Node>),
    /// A call of subroutine `k` (of those defined before) with an argument.
    Call(usize, i8),
}

fn node(depth: u32, subs: usize, in_sub: bool) -> BoxedStrategy<Node> {
    let leaf = prop_oneof![
        4 => (-5i8..=5, -5i8..=5).prop_map(|(x, y)| Node::Move(x, y)),
        1 => Just(if in_sub { Node::MoveArg } else { Node::Move(1, 0) }),
    ];
    let call = if subs > 0 {
        (0..subs, -5i8..=5)
            .prop_map(|(k, a)| Node::Call(k, a))
            .boxed()
    } else {
        (-5i8..=5).prop_map(|x| Node::Move(x, 1)).boxed()
    };
    if depth == 0 {
        return prop_oneof![3 => leaf, 1 => call].boxed();
    }
    let body = move || prop::collection::vec(node(depth - 1, subs, in_sub), 0..4);
    prop_oneof![
        4 => leaf,
        1 => call,
        1 => (0u8..4, body()).prop_map(|(n, b)| Node::Repeat(n, b)),
        1 => (0u8..4, body()).prop_map(|(n, b)| Node::While(n, b)),
        1 => (0u8..3, body()).prop_map(|(n, b)| Node::DoWhile(n, b)),
        1 => (-3i8..=3, -3i8..=3, body(), body()).prop_map(|(a, b, t, e)| Node::If(a, b, t, e)),
    ]
    .boxed()
}

/// Subroutine bodies (each may call the ones before it) and the main program.
fn program() -> impl Strategy<Value = (Vec<Vec<Node>>, Vec<Node>)> {
    (0usize..3).prop_flat_map(|n| {
        let subs: Vec<_> = (0..n)
            .map(|k| prop::collection::vec(node(2, k, true), 1..4))
            .collect();
        (subs, prop::collection::vec(node(3, n, false), 1..6))
    })
}

/// Writes nodes with O words; `labels` numbers the constructs.
fn structured(out: &mut String, nodes: &[Node], labels: &mut u32) {
    for n in nodes {
        *labels += 1;
        let l = *labels;
        match n {
            Node::Move(x, y) => writeln!(out, "G1 X{x} Y{y}").unwrap(),
            Node::MoveArg => writeln!(out, "G1 X#1").unwrap(),
            Node::Repeat(k, b) => {
                writeln!(out, "o{l} repeat [{k}]").unwrap();
                structured(out, b, labels);
                writeln!(out, "o{l} endrepeat").unwrap();
            }
            Node::While(k, b) => {
                writeln!(out, "#<_w{l}> = 0\no{l} while [#<_w{l}> LT {k}]").unwrap();
                structured(out, b, labels);
                writeln!(out, "#<_w{l}> = [#<_w{l}> + 1]\no{l} endwhile").unwrap();
            }
            Node::DoWhile(k, b) => {
                writeln!(out, "#<_d{l}> = 0\no{l} do").unwrap();
                structured(out, b, labels);
                writeln!(
                    out,
                    "#<_d{l}> = [#<_d{l}> + 1]\no{l} while [#<_d{l}> LT {k}]"
                )
                .unwrap();
            }
            Node::If(a, b, t, e) => {
                writeln!(out, "o{l} if [{a} GT {b}]").unwrap();
                structured(out, t, labels);
                writeln!(out, "o{l} else").unwrap();
                structured(out, e, labels);
                writeln!(out, "o{l} endif").unwrap();
            }
            Node::Call(k, a) => writeln!(out, "o<s{k}> call [{a}]").unwrap(),
        }
    }
}

/// Writes nodes out flat: `arg` is the value of `#1` in the running subroutine.
fn flat(out: &mut String, nodes: &[Node], subs: &[Vec<Node>], arg: i8) {
    for n in nodes {
        match n {
            Node::Move(x, y) => writeln!(out, "G1 X{x} Y{y}").unwrap(),
            Node::MoveArg => writeln!(out, "G1 X{arg}").unwrap(),
            Node::Repeat(k, b) | Node::While(k, b) => {
                for _ in 0..*k {
                    flat(out, b, subs, arg);
                }
            }
            Node::DoWhile(k, b) => {
                for _ in 0..(*k).max(1) {
                    flat(out, b, subs, arg);
                }
            }
            Node::If(a, b, t, e) => flat(out, if a > b { t } else { e }, subs, arg),
            Node::Call(k, a) => flat(out, &subs[*k], subs, *a),
        }
    }
}

/// The moves of a program (end and feed), which must run without diagnostics.
fn moves(src: &str) -> Vec<(Axes, Feed)> {
    let mut out = Vec::new();
    for o in Program::new(src.as_bytes(), Dialect::LinuxCnc, InterpConfig::default()) {
        match o {
            Output::Command(Command::Move(m)) => out.push((m.end, m.feed)),
            Output::Command(_) => {}
            Output::Diagnostic(d) => panic!("{d}\n{src}"),
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn structured_programs_move_as_written_out_flat((subs, main) in program()) {
        let mut labels = 0;
        let mut src = String::from("G21 G91 F600\n");
        for (k, body) in subs.iter().enumerate() {
            writeln!(src, "o<s{k}> sub").unwrap();
            structured(&mut src, body, &mut labels);
            writeln!(src, "o<s{k}> endsub").unwrap();
        }
        structured(&mut src, &main, &mut labels);
        src.push_str("M2\n");
        let mut unrolled = String::from("G21 G91 F600\n");
        flat(&mut unrolled, &main, &subs, 0);
        unrolled.push_str("M2\n");
        prop_assert_eq!(moves(&src), moves(&unrolled), "{}", src);
    }
}
