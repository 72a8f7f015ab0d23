//! Parse + interpret throughput on the dense finishing sample (120 000 short G1 blocks).
//!
//! `cargo bench --bench parse`; the figure is bytes of G-code per second on one core.

use contour::gcode::command::Command;
use contour::gcode::parse::LineParser;
use contour::gcode::{Dialect, Output, Program, block::Block};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

fn dense() -> Vec<u8> {
    let mut data = Vec::new();
    contour_samples::dense_finishing(&mut data, 120_000).expect("generate");
    data
}

fn parse_and_interpret(c: &mut Criterion) {
    let data = dense();
    let mut g = c.benchmark_group("dense-finish");
    g.throughput(Throughput::Bytes(data.len() as u64));
    g.sample_size(20);
    g.bench_function("parse+interpret", |b| {
        b.iter(|| {
            let program = Program::new(black_box(&data[..]), Dialect::LinuxCnc, Default::default());
            let mut moves = 0usize;
            for item in program {
                if let Output::Command(Command::Move(m)) = item {
                    moves += 1;
                    black_box(m.end);
                }
            }
            assert!(moves >= 100_000);
            moves
        })
    });
    g.bench_function("parse-lines", |b| {
        let parser = LineParser::new(Dialect::LinuxCnc);
        let mut block = Block::default();
        b.iter(|| {
            let mut words = 0usize;
            for line in black_box(&data[..]).split(|&b| b == b'\n') {
                parser.parse(line, &mut block).expect("valid");
                words += block.words.len();
            }
            words
        })
    });
    g.finish();
}

criterion_group!(benches, parse_and_interpret);
criterion_main!(benches);
