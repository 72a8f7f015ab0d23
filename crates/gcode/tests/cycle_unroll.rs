//! Random canned-cycle programs (every plane, G90 and G91, G98 and G99, repeats, sticky
//! blocks, cycles ended by G0) give the same moves and events as the program written out by
//! hand in G0, G1, G4 and M3/M4/M5, following LinuxCNC's description of each cycle.

use contour_gcode::command::{Axes, Command, Event, Feed, Geometry, Modes};
use contour_gcode::config::InterpConfig;
use contour_gcode::{Dialect, Output, Program};
use proptest::prelude::*;
use std::fmt::Write;

const CODES: [u8; 8] = [81, 82, 83, 73, 84, 85, 86, 89];

/// A cycle block with all its words; values are in quarter millimetres (exact in binary).
#[derive(Debug, Clone)]
struct Cycle {
    code: u8,
    a: i8,
    b: i8,
    r: i8,
    depth: u8,
    q: u8,
    p: u8,
    repeats: Option<u8>,
}

#[derive(Debug, Clone)]
enum Block {
    Cycle(Cycle),
    /// In-plane words only: the cycle again, or a G0 when none is in effect.
    Sticky(i8, i8),
    /// `G0` to a point (ends the cycle).
    Rapid(i8, i8, i8),
    /// G99 (true) or G98.
    Retract(bool),
}

fn block() -> impl Strategy<Value = Block> {
    let cycle = (
        prop::sample::select(CODES.to_vec()),
        -8i8..=8,
        -8i8..=8,
        -8i8..=8,
        0u8..=16,
        1u8..=8,
        0u8..=4,
        prop::option::of(1u8..=3),
    )
        .prop_map(|(code, a, b, r, depth, q, p, repeats)| {
            Block::Cycle(Cycle {
                code,
                a,
                b,
                r,
                depth,
                q,
                p,
                repeats,
            })
        });
    prop_oneof![
        3 => cycle,
        3 => (-8i8..=8, -8i8..=8).prop_map(|(a, b)| Block::Sticky(a, b)),
        1 => (-8i8..=8, -8i8..=8, -8i8..=8).prop_map(|(a, b, n)| Block::Rapid(a, b, n)),
        1 => any::<bool>().prop_map(Block::Retract),
    ]
}

fn q(v: i32) -> f64 {
    f64::from(v) / 4.0
}

/// The hand-written program: every move in G90 with all three coordinates.
struct Hand {
    text: String,
    at: Axes,
    axes: (usize, usize, usize),
}

impl Hand {
    /// A cycle's move: none when the tool is there (the expansion leaves those out).
    fn go(&mut self, to: Axes, feed: bool) {
        if to != self.at {
            self.line_to(to, feed);
        }
    }

    /// A programmed move, also of zero length.
    fn line_to(&mut self, to: Axes, feed: bool) {
        let g = if feed { 1 } else { 0 };
        writeln!(self.text, "G{g} X{} Y{} Z{}", to[0], to[1], to[2]).unwrap();
        self.at = to;
    }

    fn level(&mut self, level: f64, feed: bool) {
        let mut to = self.at;
        to[self.axes.2] = level;
        self.go(to, feed);
    }

    fn line(&mut self, s: &str) {
        writeln!(self.text, "{s}").unwrap();
    }
}

/// The sticky state of the model: the cycle in effect and its words.
#[derive(Clone)]
struct Active {
    code: u8,
    r: f64,
    depth: f64,
    q: f64,
    p: f64,
}

/// One cycle block written out (LinuxCNC's CYCLE_MACRO and convert_cycle_gNN).
fn drill(h: &mut Hand, c: &Active, step: [f64; 2], absolute: bool, g99: bool, repeats: u8) {
    let (a, b, n) = h.axes;
    let r = if absolute { c.r } else { h.at[n] + c.r };
    let bottom = if absolute { c.depth } else { r + c.depth };
    if h.at[n] < r {
        h.level(r, false);
    }
    let mut old = h.at[n];
    let clear = if g99 { r } else { old };
    let mut point = if absolute { step } else { [h.at[a], h.at[b]] };
    for _ in 0..repeats {
        if !absolute {
            point = [point[0] + step[0], point[1] + step[1]];
        }
        let mut to = h.at;
        to[a] = point[0];
        to[b] = point[1];
        to[n] = old;
        h.go(to, false);
        h.level(r, false);
        if c.code == 83 || c.code == 73 {
            let mut depth = r - c.q;
            while depth > bottom {
                h.level(depth, true);
                if c.code == 83 {
                    h.level(r, false);
                }
                h.level(depth + 0.254, false);
                depth -= c.q;
            }
        }
        h.level(bottom, true);
        match c.code {
            82 => h.line(&format!("G4 P{}", c.p)),
            84 => {
                h.line("M4");
                h.line(&format!("G4 P{}", c.p));
            }
            86 => {
                h.line(&format!("G4 P{}", c.p));
                h.line("M5");
            }
            89 => h.line(&format!("G4 P{}", c.p)),
            _ => {}
        }
        if matches!(c.code, 84 | 85 | 89) {
            h.level(r, true);
        }
        h.level(clear, false);
        if matches!(c.code, 84 | 86) {
            h.line("M3");
        }
        old = clear;
    }
}

/// The cycle program and its hand-written twin.
fn programs(plane: usize, absolute: bool, blocks: &[Block]) -> (String, String) {
    let axes = [(0, 1, 2), (2, 0, 1), (1, 2, 0)][plane];
    let letters = |i: usize| ["X", "Y", "Z"][i];
    let head = format!(
        "G21 G{} G61 F600 S1000 M3\nG0 X0 Y0 Z0\nG{}\n",
        [17, 18, 19][plane],
        if absolute { 90 } else { 91 }
    );
    let mut prog = head.clone();
    let mut hand = Hand {
        text: format!(
            "G21 G{} G61 F600 S1000 M3\nG0 X0 Y0 Z0\nG90\n",
            [17, 18, 19][plane]
        ),
        at: [0.0; 6],
        axes,
    };
    let (a, b, n) = axes;
    let mut active: Option<Active> = None;
    let mut g99 = false;
    for blk in blocks {
        match blk {
            Block::Cycle(c) => {
                let (r, depth) = if absolute {
                    (q(c.r.into()), q(c.r.into()) - q(c.depth.into()))
                } else {
                    (q(c.r.into()), -q(c.depth.into()))
                };
                let mut words = format!(
                    "G{} {}{} {}{} {}{} R{}",
                    c.code,
                    letters(a),
                    q(c.a.into()),
                    letters(b),
                    q(c.b.into()),
                    letters(n),
                    depth,
                    r
                );
                let state = Active {
                    code: c.code,
                    r,
                    depth,
                    q: q(c.q.into()),
                    p: q(c.p.into()),
                };
                if matches!(c.code, 83 | 73) {
                    write!(words, " Q{}", state.q).unwrap();
                }
                if matches!(c.code, 82 | 84 | 86 | 89) {
                    write!(words, " P{}", state.p).unwrap();
                }
                if let Some(l) = c.repeats {
                    write!(words, " L{l}").unwrap();
                }
                prog.push_str(&words);
                prog.push('\n');
                let step = [q(c.a.into()), q(c.b.into())];
                drill(
                    &mut hand,
                    &state,
                    step,
                    absolute,
                    g99,
                    c.repeats.unwrap_or(1),
                );
                active = Some(state);
            }
            Block::Sticky(x, y) => {
                let step = [q((*x).into()), q((*y).into())];
                writeln!(prog, "{}{} {}{}", letters(a), step[0], letters(b), step[1]).unwrap();
                match &active {
                    Some(c) => drill(&mut hand, &c.clone(), step, absolute, g99, 1),
                    None => {
                        let mut to = hand.at;
                        to[a] = if absolute { step[0] } else { to[a] + step[0] };
                        to[b] = if absolute { step[1] } else { to[b] + step[1] };
                        hand.line_to(to, false);
                    }
                }
            }
            Block::Rapid(x, y, z) => {
                let v = [q((*x).into()), q((*y).into()), q((*z).into())];
                writeln!(prog, "G0 X{} Y{} Z{}", v[0], v[1], v[2]).unwrap();
                let mut to = hand.at;
                for i in 0..3 {
                    to[i] = if absolute { v[i] } else { to[i] + v[i] };
                }
                hand.line_to(to, false);
                active = None;
            }
            Block::Retract(on) => {
                g99 = *on;
                prog.push_str(if *on { "G99\n" } else { "G98\n" });
            }
        }
    }
    prog.push_str("M2\n");
    hand.text.push_str("M2\n");
    (prog, hand.text)
}

/// A command without its source line.
#[derive(Debug, PartialEq)]
enum Item {
    Move(Box<(Axes, Axes, Geometry, Feed, Modes)>),
    Event(Event),
}

fn items(src: &str) -> Vec<Item> {
    Program::new(src.as_bytes(), Dialect::LinuxCnc, InterpConfig::default())
        .map(|o| match o {
            Output::Command(Command::Move(m)) => {
                Item::Move(Box::new((m.start, m.end, m.geometry, m.feed, m.modes)))
            }
            Output::Command(Command::Event { event, .. }) => Item::Event(event),
            Output::Diagnostic(d) => panic!("{src}\n{d}"),
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn cycles_move_as_written_out_by_hand(
        plane in 0usize..3,
        absolute in any::<bool>(),
        blocks in prop::collection::vec(block(), 1..8),
    ) {
        let (prog, hand) = programs(plane, absolute, &blocks);
        let got = items(&prog);
        let want = items(&hand);
        prop_assert!(got == want, "{prog}\n--- by hand ---\n{hand}\n{got:#?}\n{want:#?}");
    }
}
