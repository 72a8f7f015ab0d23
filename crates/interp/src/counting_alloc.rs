//! A global allocator that counts the allocator calls of each thread, for tests that check
//! that code allocates and frees nothing (feature `test-support`).
//!
//! ```ignore
//! use contour_interp::counting_alloc::{Counting, calls};
//!
//! #[global_allocator]
//! static GLOBAL: Counting = Counting;
//!
//! let before = calls();
//! step(); // the code under test
//! assert_eq!(calls() - before, 0);
//! ```

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting every call (allocation, zeroed allocation, reallocation,
/// deallocation) of the calling thread.
pub struct Counting;

std::thread_local! {
    /// Allocator calls made by this thread (const-initialised, no destructor: reading it
    /// never allocates).
    static CALLS: Cell<u64> = const { Cell::new(0) };
}

fn count() {
    let _ = CALLS.try_with(|c| c.set(c.get() + 1));
}

/// The allocator calls the calling thread has made so far through [`Counting`].
pub fn calls() -> u64 {
    CALLS.with(Cell::get)
}

// SAFETY: every call is forwarded unchanged to the system allocator; the count touches only
// a const-initialised thread-local, which never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: forwarded unchanged to the system allocator, under the caller's contract.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: forwarded unchanged to the system allocator, under the caller's contract.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        count();
        // SAFETY: forwarded unchanged to the system allocator, under the caller's contract.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: forwarded unchanged to the system allocator, under the caller's contract.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}
