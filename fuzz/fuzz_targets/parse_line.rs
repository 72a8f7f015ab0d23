//! Every dialect's line parser over arbitrary bytes: it must never panic, and a syntax
//! error must point inside the line (offset at most the line's length).
#![no_main]

use contour_gcode::Dialect;
use contour_gcode::block::Block;
use contour_gcode::parse::LineParser;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut block = Block::default();
    for dialect in [Dialect::LinuxCnc, Dialect::Fanuc, Dialect::Siemens] {
        let parser = LineParser::new(dialect);
        // The whole input as one line (it may hold '\n' and any other byte).
        check(&parser, data, &mut block);
        // And each line as the program reader would hand it over (without '\n').
        if data.contains(&b'\n') {
            for line in data.split(|&b| b == b'\n') {
                check(&parser, line, &mut block);
            }
        }
    }
    // Dialect detection over the same bytes must not panic either.
    let _ = contour_gcode::dialect::detect(data);
});

fn check(parser: &LineParser, line: &[u8], block: &mut Block) {
    if let Err(e) = parser.parse(line, block) {
        assert!(
            e.offset <= line.len(),
            "{:?}: parse error offset {} past the end of a {}-byte line: {:?}",
            parser.dialect(),
            e.offset,
            line.len(),
            e
        );
    }
}
