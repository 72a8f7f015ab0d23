//! `contour_cycle` allocates and frees nothing: a counting global allocator (this test
//! binary only) counts every allocator call of the thread, around each cycle call, over
//! whole programs (piece switches, segment changes, the end) planned a little ahead.

mod common;

use common::*;
use contour_ffi::CONTOUR_FLAG_END;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    /// Allocator calls of this thread (const-initialised, no destructor: reading it never
    /// allocates).
    static CALLS: Cell<u64> = const { Cell::new(0) };
}

fn count() {
    let _ = CALLS.try_with(|c| c.set(c.get() + 1));
}

fn calls() -> u64 {
    CALLS.with(Cell::get)
}

// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: forwarded unchanged.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: forwarded unchanged.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        count();
        // SAFETY: forwarded unchanged.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: forwarded unchanged.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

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
