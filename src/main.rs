//! The `contour` command-line tool; all logic lives in `contour-cli`.

use contour_interp::rt_alloc::RtAlloc;

/// The real-time allocator: threads marked real-time (the interpolation loop's) take small
/// allocations from a preallocated lock-free pool instead of the system allocator; every other
/// thread uses the system allocator as usual.
#[global_allocator]
static GLOBAL: RtAlloc = RtAlloc::new();

fn main() -> std::process::ExitCode {
    contour_cli::main()
}
