//! `contour_cycle` allocates and frees nothing: this test binary's global allocator
//! (`contour_interp::counting_alloc`) counts every allocator call of the thread, around each
//! cycle call, over whole programs (piece switches, segment changes, the end) planned a little
//! ahead.

mod common;

use common::*;
use contour_ffi::CONTOUR_FLAG_END;
use contour_interp::counting_alloc::{Counting, calls};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn the_cycle_call_never_allocates() {
    for file in ["pocket-arcs.ngc", "cam-contour.ngc", "siemens-bspline.mpf"] {
        let path = format!("{}/../../gcode-samples/{file}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(path).unwrap();
        let k = K::builtin(16);
        ok(k.program(&text));
        k.finish();
        let (mut planning, mut cycling, mut cycles) = (0, 0, 0u64);
        loop {
            let before = calls();
            ok(k.plan());
            planning += calls() - before;
            let before = calls();
            let sp = k.cycle(cycles);
            cycling += calls() - before;
            cycles += 1;
            if sp.flags & CONTOUR_FLAG_END != 0 {
                break;
            }
        }
        assert!(cycles > 1000, "{file}: {cycles} cycles");
        assert!(planning > 0, "the counter counts (planning allocates)");
        assert_eq!(
            cycling, 0,
            "{file}: allocator calls in {cycles} cycle calls"
        );
    }
}
