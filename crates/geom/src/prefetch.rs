//! Cache prefetch hints, for a real-time caller that knows which curve it will evaluate next
//! and wants the memory on its way before it needs it. A hint changes no result.

/// Bytes of a cache line (x86-64).
const CACHE_LINE_BYTES: usize = 64;

/// Asks the processor to bring the cache lines holding `*value` towards the core, without
/// waiting for them (x86-64 `prefetcht0`; nothing elsewhere). Never faults.
#[inline(always)]
pub fn prefetch<T: ?Sized>(value: &T) {
    lines(
        (value as *const T).cast::<u8>(),
        core::mem::size_of_val(value),
    );
}

/// [`prefetch`] for `bytes` bytes from `start`, which need not be a valid reference (a slot
/// of a ring not yet written, for instance): prefetching never faults.
#[inline(always)]
pub fn lines(start: *const u8, bytes: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        use core::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        let first = start as usize & !(CACHE_LINE_BYTES - 1);
        let end = start as usize + bytes;
        for line in (first..end).step_by(CACHE_LINE_BYTES) {
            // SAFETY: a prefetch is a hint: it reads nothing the program sees and never
            // faults, whatever the address.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(line as *const i8) };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (start, bytes);
}
