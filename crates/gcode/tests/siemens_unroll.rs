//! Random nests of Siemens structures, jumps and subprogram calls over R-parameter arithmetic
//! give the same moves as the same program written out flat (every loop unrolled, every
//! call replaced by its body `P` times, every condition and jump decided, every R parameter
//! replaced by its value).

use contour_gcode::command::{Axes, Command, Feed};
use contour_gcode::config::InterpConfig;
use contour_gcode::{Dialect, Output, Program};
use proptest::prelude::*;
use std::fmt::Write;

/// A piece of program.
#[derive(Debug, Clone)]
enum Node {
    /// `G1 X=R10+x Y=y` (incremental).
    Move(i8, i8),
    /// `R10=R10*m+a`.
    Set(i8, i8),
    /// `IF R10+a > b` then `ELSE` else `ENDIF`.
    If(i8, i8, Vec<Node>, Vec<Node>),
    /// A `WHILE` loop counting to `n`.
    While(u8, Vec<Node>),
    /// `FOR R=1 TO n`.
    For(u8, Vec<Node>),
    /// `REPEAT` ... `UNTIL` counting to `n` (runs at least once).
    Repeat(u8, Vec<Node>),
    /// `LOOP` left with `IF ... GOTOF` after `n` runs.
    Loop(u8, Vec<Node>),
    /// A label and `IF ... GOTOB` back to it (runs at least once).
    Back(u8, Vec<Node>),
    /// `GOTOF` over the nodes (they never run).
    Skip(Vec<Node>),
    /// Subprogram `k` (of those defined before) called `P` times.
    Call(usize, u8),
}

fn node(depth: u32, subs: usize) -> BoxedStrategy<Node> {
    let leaf = prop_oneof![
        4 => (-5i8..=5, -5i8..=5).prop_map(|(x, y)| Node::Move(x, y)),
        1 => (-1i8..=1, -3i8..=3).prop_map(|(m, a)| Node::Set(m, a)),
    ];
    let call = if subs > 0 {
        (0..subs, 0u8..3)
            .prop_map(|(k, p)| Node::Call(k, p))
            .boxed()
    } else {
        (-5i8..=5).prop_map(|x| Node::Move(x, 1)).boxed()
    };
    if depth == 0 {
        return prop_oneof![3 => leaf, 1 => call].boxed();
    }
    let body = move || prop::collection::vec(node(depth - 1, subs), 0..4);
    prop_oneof![
        4 => leaf,
        1 => call,
        1 => (-3i8..=3, -3i8..=3, body(), body()).prop_map(|(a, b, t, e)| Node::If(a, b, t, e)),
        1 => (0u8..4, body()).prop_map(|(n, b)| Node::While(n, b)),
        1 => (0u8..4, body()).prop_map(|(n, b)| Node::For(n, b)),
        1 => (0u8..3, body()).prop_map(|(n, b)| Node::Repeat(n, b)),
        1 => (0u8..3, body()).prop_map(|(n, b)| Node::Loop(n, b)),
        1 => (0u8..3, body()).prop_map(|(n, b)| Node::Back(n, b)),
        1 => body().prop_map(Node::Skip),
    ]
    .boxed()
}

/// Subprogram bodies (each may call the ones before it) and the main program.
fn program() -> impl Strategy<Value = (Vec<Vec<Node>>, Vec<Node>)> {
    (0usize..3).prop_flat_map(|n| {
        let subs: Vec<_> = (0..n)
            .map(|k| prop::collection::vec(node(2, k), 1..4))
            .collect();
        (subs, prop::collection::vec(node(3, n), 1..6))
    })
}

/// How nodes are written: loop counters of call level `base` (R30.. in the main program,
/// R40.. in subprogram 0, ...) at `depth`, and a counter for unique labels.
struct Writer {
    out: String,
    labels: u32,
}

impl Writer {
    fn structured(&mut self, nodes: &[Node], base: u32, depth: u32) {
        let c = base + depth;
        for n in nodes {
            self.labels += 1;
            let l = self.labels;
            let out = &mut self.out;
            match n {
                Node::Move(x, y) => writeln!(out, "G1 X=R10+{x} Y={y}").unwrap(),
                Node::Set(m, a) => writeln!(out, "R10=R10*{m}+({a})").unwrap(),
                Node::If(a, b, t, e) => {
                    writeln!(out, "IF R10+({a}) > {b}").unwrap();
                    self.structured(t, base, depth + 1);
                    writeln!(self.out, "ELSE").unwrap();
                    self.structured(e, base, depth + 1);
                    writeln!(self.out, "ENDIF").unwrap();
                }
                Node::While(k, b) => {
                    writeln!(out, "R{c}=0\nWHILE R{c}<{k}").unwrap();
                    self.structured(b, base, depth + 1);
                    writeln!(self.out, "R{c}=R{c}+1\nENDWHILE").unwrap();
                }
                Node::For(k, b) => {
                    writeln!(out, "FOR R{c}=1 TO {k}").unwrap();
                    self.structured(b, base, depth + 1);
                    writeln!(self.out, "ENDFOR").unwrap();
                }
                Node::Repeat(k, b) => {
                    writeln!(out, "R{c}=0\nREPEAT").unwrap();
                    self.structured(b, base, depth + 1);
                    writeln!(self.out, "R{c}=R{c}+1\nUNTIL R{c}>={k}").unwrap();
                }
                Node::Loop(k, b) => {
                    writeln!(out, "R{c}=0\nLOOP\nIF R{c}>={k} GOTOF OUT{l}").unwrap();
                    self.structured(b, base, depth + 1);
                    writeln!(self.out, "R{c}=R{c}+1\nENDLOOP\nOUT{l}:").unwrap();
                }
                Node::Back(k, b) => {
                    writeln!(out, "R{c}=0\nN{l} ; back here").unwrap();
                    self.structured(b, base, depth + 1);
                    writeln!(self.out, "R{c}=R{c}+1\nIF R{c}<{k} GOTOB N{l}").unwrap();
                }
                Node::Skip(b) => {
                    writeln!(out, "GOTOF OVER{l}").unwrap();
                    self.structured(b, base, depth + 1);
                    writeln!(self.out, "OVER{l}: ; landed").unwrap();
                }
                Node::Call(k, p) => writeln!(out, "SUB{k} P{p}").unwrap(),
            }
        }
    }
}

/// Writes nodes out flat, with `r10` the value of R10.
fn flat(out: &mut String, nodes: &[Node], subs: &[Vec<Node>], r10: &mut i64) {
    for n in nodes {
        match n {
            Node::Move(x, y) => writeln!(out, "G1 X{} Y{y}", *r10 + i64::from(*x)).unwrap(),
            Node::Set(m, a) => *r10 = *r10 * i64::from(*m) + i64::from(*a),
            Node::If(a, b, t, e) => {
                let taken = *r10 + i64::from(*a) > i64::from(*b);
                flat(out, if taken { t } else { e }, subs, r10);
            }
            Node::While(k, b) | Node::For(k, b) | Node::Loop(k, b) => {
                for _ in 0..*k {
                    flat(out, b, subs, r10);
                }
            }
            Node::Repeat(k, b) | Node::Back(k, b) => {
                for _ in 0..(*k).max(1) {
                    flat(out, b, subs, r10);
                }
            }
            Node::Skip(_) => {}
            Node::Call(k, p) => {
                for _ in 0..*p {
                    flat(out, &subs[*k], subs, r10);
                }
            }
        }
    }
}

/// The moves of a program (end and feed), which must run without diagnostics.
fn moves(src: &str) -> Vec<(Axes, Feed)> {
    let mut out = Vec::new();
    for o in Program::new(src.as_bytes(), Dialect::Siemens, InterpConfig::default()) {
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
    fn siemens_programs_move_as_written_out_flat((subs, main) in program()) {
        let mut w = Writer { out: String::from("G71 G91 F600\nR10=1\n"), labels: 0 };
        w.structured(&main, 30, 0);
        w.out.push_str("M30\n");
        for (k, body) in subs.iter().enumerate() {
            writeln!(w.out, "PROC SUB{k}").unwrap();
            w.structured(body, 40 + 10 * k as u32, 0);
            writeln!(w.out, "M17").unwrap();
        }
        let mut unrolled = String::from("G71 G91 F600\n");
        flat(&mut unrolled, &main, &subs, &mut 1);
        unrolled.push_str("M30\n");
        prop_assert_eq!(moves(&w.out), moves(&unrolled), "{}", w.out);
    }
}
