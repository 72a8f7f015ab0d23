//! A real-time-safe global allocator: a pool of fixed-size blocks for threads marked
//! real-time, the system allocator for everything else.
//!
//! The real-time loop itself allocates nothing, but the transport may: iceoryx2 0.10 builds an
//! `Rc` (48 bytes) for every sample it loans, whichever publish path is used, and frees it on
//! send. [`RtAlloc`] keeps that off the system allocator, whose `malloc` and `free` may take
//! an arena lock or make a system call (`brk`, `mmap`, `madvise`):
//!
//! - A thread calls [`mark_current_thread`] once, at its start (the runner calls it too). The
//!   mark is a const-initialised thread-local `Cell`: reading it is one TLS load, never an
//!   allocation.
//! - On a marked thread, a request of at most [`BLOCK_BYTES`] bytes aligned to at most
//!   [`BLOCK_ALIGN`] is served from a [`Pool`] of [`BLOCK_BYTES`]-byte blocks held inside the
//!   allocator value (a `static`, so the blocks are zero-initialised static memory, never
//!   returned to the system). Taking a block is an atomic `fetch_or` on a bitmap word; there
//!   is no lock and no system call, and the work is bounded (see [`Pool::alloc`]).
//! - Any thread frees by address: a pointer inside the pool goes back to the pool (one atomic
//!   `fetch_and`, wait-free), anything else to the system allocator.
//! - On a marked thread, a call the pool cannot serve (too large, over-aligned, the pool
//!   exhausted, or the free or reallocation of memory the system allocator gave) goes to the
//!   system allocator, and is counted: in a process-wide atomic ([`fallbacks`]) and per thread
//!   ([`thread_counts`]). The runner reports the count of its loop in
//!   [`Stats::alloc`](crate::Stats::alloc); a nonzero count is a warning, not an error.
//! - Unmarked threads go straight to the system allocator (after the one TLS load).
//!
//! Install it in a binary with
//!
//! ```ignore
//! #[global_allocator]
//! static GLOBAL: contour_interp::rt_alloc::RtAlloc = contour_interp::rt_alloc::RtAlloc::new();
//! ```
//!
//! The counters and the mark are per thread and process-wide, not per allocator value: a
//! process has one global allocator. The thread-local state is valid on Linux targets, where
//! `thread_local!` with a const initialiser and no destructor uses native TLS and never
//! allocates (anywhere else it could recurse into the allocator).

use core::alloc::{GlobalAlloc, Layout};
use core::cell::{Cell, UnsafeCell};
use core::ptr::{self, NonNull};
use core::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::alloc::System;
use std::thread_local;

/// Size of a pool block, bytes: the largest request the pool serves.
pub const BLOCK_BYTES: usize = 128;
/// Alignment of every pool block, bytes (a cache line): the largest alignment the pool serves.
pub const BLOCK_ALIGN: usize = 64;
/// Bitmap words of the default pool; each word holds 64 blocks (4096 blocks, 512 KiB).
pub const DEFAULT_WORDS: usize = 64;

/// Blocks per bitmap word.
const BITS: usize = 64;

/// One block of pool storage.
#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct Block([u8; BLOCK_BYTES]);

// The block layout the constants promise.
const _: () = assert!(core::mem::size_of::<Block>() == BLOCK_BYTES);
const _: () = assert!(core::mem::align_of::<Block>() == BLOCK_ALIGN);

/// A fixed pool of `WORDS × 64` blocks of [`BLOCK_BYTES`] bytes, with an atomic bitmap of the
/// blocks in use (bit set = taken). Shareable between threads; no lock anywhere.
pub struct Pool<const WORDS: usize> {
    blocks: UnsafeCell<[[Block; BITS]; WORDS]>,
    used: [AtomicU64; WORDS],
    /// The word the last allocation came from: where the next search starts.
    hint: AtomicUsize,
}

// SAFETY: the block storage is only reached through pointers handed out by `alloc`; the bitmap
// gives each block to one owner at a time (set by `fetch_or` with Acquire, cleared by
// `fetch_and` with Release), so no two threads ever use the same block at once.
unsafe impl<const WORDS: usize> Sync for Pool<WORDS> {}

impl<const WORDS: usize> Default for Pool<WORDS> {
    fn default() -> Pool<WORDS> {
        Pool::new()
    }
}

impl<const WORDS: usize> core::fmt::Debug for Pool<WORDS> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Pool")
            .field("capacity", &self.capacity())
            .field("in_use", &self.in_use())
            .finish()
    }
}

impl<const WORDS: usize> Pool<WORDS> {
    /// An empty pool (zeroed storage: in a `static` it takes no space in the binary).
    pub const fn new() -> Pool<WORDS> {
        const { assert!(WORDS > 0, "a pool needs at least one bitmap word") };
        Pool {
            blocks: UnsafeCell::new([[Block([0; BLOCK_BYTES]); BITS]; WORDS]),
            used: [const { AtomicU64::new(0) }; WORDS],
            hint: AtomicUsize::new(0),
        }
    }

    /// Number of blocks.
    pub const fn capacity(&self) -> usize {
        WORDS * BITS
    }

    /// Blocks taken now (a snapshot; exact when no other thread allocates or frees meanwhile).
    pub fn in_use(&self) -> usize {
        self.used
            .iter()
            .map(|w| w.load(Ordering::Relaxed).count_ones() as usize)
            .sum()
    }

    /// Whether `ptr` points into the pool's storage.
    #[inline]
    pub fn contains(&self, ptr: *const u8) -> bool {
        let base = self.blocks.get() as usize;
        let addr = ptr as usize;
        addr >= base && addr - base < WORDS * BITS * BLOCK_BYTES
    }

    /// Takes a free block ([`BLOCK_BYTES`] bytes, aligned to [`BLOCK_ALIGN`]), or `None` when
    /// every block is taken.
    ///
    /// Lock-free, no system call. The search starts at the word the last block came from and
    /// visits each word at most once, trying at most 64 bits in it; a try fails only when
    /// another thread took that very block in between. So the work is at most `WORDS` loads
    /// and `WORDS × 64` atomic read-modify-writes, and one load plus one `fetch_or` when the
    /// pool is used by one real-time thread allocating and freeing one block at a time (the
    /// pattern of iceoryx2's loans).
    #[inline]
    pub fn alloc(&self) -> Option<NonNull<u8>> {
        let start = self.hint.load(Ordering::Relaxed);
        for i in 0..WORDS {
            let w = (start + i) % WORDS;
            let word = &self.used[w];
            let mut bits = word.load(Ordering::Relaxed);
            let mut tries = 0;
            while bits != u64::MAX && tries < BITS {
                let bit = (!bits).trailing_zeros() as usize;
                let mask = 1u64 << bit;
                // Acquire: the previous owner's writes (before its Release free) happen before
                // ours.
                let previous = word.fetch_or(mask, Ordering::Acquire);
                if previous & mask == 0 {
                    if w != start {
                        self.hint.store(w, Ordering::Relaxed);
                    }
                    // SAFETY: `w < WORDS` and `bit < 64`, so the offset stays inside the
                    // contiguous `[[Block; 64]; WORDS]`. Raw pointer arithmetic only: no
                    // reference to storage other threads may be using is ever made.
                    let block = unsafe { self.blocks.get().cast::<Block>().add(w * BITS + bit) };
                    return NonNull::new(block.cast::<u8>());
                }
                bits = previous;
                tries += 1;
            }
        }
        None
    }

    /// Returns the block at `ptr` to the pool. Wait-free (one `fetch_and`), from any thread.
    ///
    /// # Safety
    ///
    /// `ptr` must have been returned by [`Pool::alloc`] of this pool and not freed since, and
    /// nothing may use the block afterwards.
    #[inline]
    pub unsafe fn free(&self, ptr: *mut u8) {
        debug_assert!(self.contains(ptr), "pointer outside the pool");
        let index = (ptr as usize - self.blocks.get() as usize) / BLOCK_BYTES;
        let mask = 1u64 << (index % BITS);
        // Release: our writes to the block happen before the next owner's Acquire.
        let previous = self.used[index / BITS].fetch_and(!mask, Ordering::Release);
        debug_assert!(previous & mask != 0, "pool block freed twice");
    }
}

/// What the allocator knows about the calling thread.
struct ThreadState {
    marked: Cell<bool>,
    pool_allocations: Cell<u64>,
    fallbacks: Cell<u64>,
}

thread_local! {
    /// Const-initialised and without a destructor: native TLS, no allocation, no lazy set-up.
    static THREAD: ThreadState = const {
        ThreadState {
            marked: Cell::new(false),
            pool_allocations: Cell::new(0),
            fallbacks: Cell::new(0),
        }
    };
}

/// Fallbacks to the system allocator on every marked thread of the process.
static FALLBACKS: AtomicU64 = AtomicU64::new(0);

/// Marks the calling thread real-time for the rest of its life: from now on its small
/// allocations come from the pool of the [`RtAlloc`] installed as global allocator (if any),
/// and every call that reaches the system allocator is counted. Idempotent; cheap (one
/// thread-local store).
pub fn mark_current_thread() {
    let _ = THREAD.try_with(|t| t.marked.set(true));
}

/// Whether the calling thread is marked real-time.
#[inline]
pub fn is_current_thread_marked() -> bool {
    THREAD.try_with(|t| t.marked.get()).unwrap_or(false)
}

/// What an [`RtAlloc`] did for the calling thread so far.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ThreadCounts {
    /// Allocations served from the pool.
    pub pool_allocations: u64,
    /// Calls that went to the system allocator while the thread was marked (allocations that
    /// did not fit or found the pool exhausted; frees and reallocations of system memory).
    pub fallbacks: u64,
}

/// The calling thread's counts (all zero on an unmarked thread, or when no [`RtAlloc`] is the
/// global allocator).
pub fn thread_counts() -> ThreadCounts {
    THREAD
        .try_with(|t| ThreadCounts {
            pool_allocations: t.pool_allocations.get(),
            fallbacks: t.fallbacks.get(),
        })
        .unwrap_or_default()
}

/// Fallbacks to the system allocator on all marked threads of the process so far.
pub fn fallbacks() -> u64 {
    FALLBACKS.load(Ordering::Relaxed)
}

/// Whether an [`RtAlloc`] serves the calling thread, which must be marked: probes with one
/// small allocation (served by the pool, or counted as a fallback when the pool is full).
pub fn serves_current_thread() -> bool {
    let before = thread_counts();
    drop(core::hint::black_box(std::boxed::Box::new(0u8)));
    thread_counts() != before
}

/// The allocation side of a real-time loop's statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct LoopAlloc {
    /// The loop's thread was served by an [`RtAlloc`] (false when the binary does not install
    /// it as global allocator; then every allocation went to the system allocator, uncounted).
    pub rt_alloc: bool,
    /// Allocations the loop took from the pool (with iceoryx2 0.10, one per published sample).
    pub pool_allocations: u64,
    /// Allocator calls in the loop that reached the system allocator: 0 in a healthy run; a
    /// nonzero count is a warning (a reconnecting consumer, an exhausted pool).
    pub fallbacks: u64,
}

impl LoopAlloc {
    /// The counts between `before` and `after` (two [`thread_counts`] of the loop's thread).
    pub fn between(rt_alloc: bool, before: ThreadCounts, after: ThreadCounts) -> LoopAlloc {
        LoopAlloc {
            rt_alloc,
            pool_allocations: after.pool_allocations - before.pool_allocations,
            fallbacks: after.fallbacks - before.fallbacks,
        }
    }
}

/// Counts one call of a marked thread to the system allocator.
#[inline]
fn note_fallback(t: &ThreadState) {
    t.fallbacks.set(t.fallbacks.get() + 1);
    FALLBACKS.fetch_add(1, Ordering::Relaxed);
}

/// Counts a system-allocator call when the calling thread is marked.
#[inline]
fn note_system_call() {
    let _ = THREAD.try_with(|t| {
        if t.marked.get() {
            note_fallback(t);
        }
    });
}

/// The global allocator: a [`Pool`] of `WORDS × 64` blocks for marked threads, `A` (the
/// system allocator by default) for the rest. See the [module docs](self).
pub struct RtAlloc<A = System, const WORDS: usize = DEFAULT_WORDS> {
    pool: Pool<WORDS>,
    backing: A,
}

impl RtAlloc {
    /// The pool allocator over the system allocator, with the default pool.
    pub const fn new() -> RtAlloc {
        RtAlloc::with_backing(System)
    }
}

impl Default for RtAlloc {
    fn default() -> RtAlloc {
        RtAlloc::new()
    }
}

impl<A, const WORDS: usize> core::fmt::Debug for RtAlloc<A, WORDS> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("RtAlloc").field("pool", &self.pool).finish()
    }
}

impl<A, const WORDS: usize> RtAlloc<A, WORDS> {
    /// The pool allocator over `backing` (tests wrap the system allocator in a counting
    /// layer).
    pub const fn with_backing(backing: A) -> RtAlloc<A, WORDS> {
        RtAlloc {
            pool: Pool::new(),
            backing,
        }
    }

    /// The pool.
    pub fn pool(&self) -> &Pool<WORDS> {
        &self.pool
    }

    /// A pool block for `layout` when the calling thread is marked and it fits; otherwise
    /// counts the fallback (marked threads only) and returns `None`.
    #[inline]
    fn pool_block(&self, layout: Layout) -> Option<NonNull<u8>> {
        THREAD
            .try_with(|t| {
                if !t.marked.get() {
                    return None;
                }
                let fits = layout.size() <= BLOCK_BYTES && layout.align() <= BLOCK_ALIGN;
                match if fits { self.pool.alloc() } else { None } {
                    Some(block) => {
                        t.pool_allocations.set(t.pool_allocations.get() + 1);
                        Some(block)
                    }
                    None => {
                        note_fallback(t);
                        None
                    }
                }
            })
            .ok()
            .flatten()
    }
}

// SAFETY: pool blocks are BLOCK_BYTES long and BLOCK_ALIGN-aligned and are handed out only for
// layouts that fit both; each block has one owner at a time (the bitmap); a pointer is freed
// to the pool exactly when it lies in the pool's storage, which `A` never hands out. Every
// other call is forwarded to `A` under the caller's contract. The thread-local bookkeeping
// never allocates (const-initialised, no destructor).
unsafe impl<A: GlobalAlloc, const WORDS: usize> GlobalAlloc for RtAlloc<A, WORDS> {
    #[inline]
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        match self.pool_block(layout) {
            Some(block) => block.as_ptr(),
            // SAFETY: the caller's contract.
            None => unsafe { self.backing.alloc(layout) },
        }
    }

    #[inline]
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        match self.pool_block(layout) {
            Some(block) => {
                // SAFETY: the block is ours and at least `layout.size()` bytes long.
                unsafe { ptr::write_bytes(block.as_ptr(), 0, layout.size()) };
                block.as_ptr()
            }
            // SAFETY: the caller's contract.
            None => unsafe { self.backing.alloc_zeroed(layout) },
        }
    }

    #[inline]
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        if self.pool.contains(ptr) {
            // SAFETY: a live pointer into the pool was handed out by `Pool::alloc`.
            unsafe { self.pool.free(ptr) };
        } else {
            note_system_call();
            // SAFETY: not a pool pointer, so `A` allocated it; the caller's contract.
            unsafe { self.backing.dealloc(ptr, layout) };
        }
    }

    #[inline]
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if !self.pool.contains(ptr) {
            note_system_call();
            // SAFETY: not a pool pointer, so `A` allocated it; the caller's contract.
            return unsafe { self.backing.realloc(ptr, layout, new_size) };
        }
        if new_size <= BLOCK_BYTES {
            return ptr;
        }
        // SAFETY: the caller guarantees `new_size`, rounded up to `layout.align()`, does not
        // overflow `isize`.
        let new_layout = unsafe { Layout::from_size_align_unchecked(new_size, layout.align()) };
        // SAFETY: `new_layout` has a nonzero size (> BLOCK_BYTES).
        let new = unsafe { self.alloc(new_layout) };
        if !new.is_null() {
            // SAFETY: both are valid for `layout.size()` (< new_size) bytes and distinct (the
            // old block is still taken); then the old block is ours to free.
            unsafe {
                ptr::copy_nonoverlapping(ptr, new, layout.size());
                self.pool.free(ptr);
            }
        }
        new
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::boxed::Box;
    use std::sync::Arc;
    use std::sync::atomic::AtomicBool;
    use std::vec::Vec;

    /// A small pool: 128 blocks.
    type Small = Pool<2>;

    /// Counts what reaches the system allocator, per thread.
    struct CountingSystem;

    thread_local! {
        static SYSTEM_CALLS: Cell<u64> = const { Cell::new(0) };
    }

    fn system_calls() -> u64 {
        SYSTEM_CALLS.with(Cell::get)
    }

    fn count() {
        SYSTEM_CALLS.with(|c| c.set(c.get() + 1));
    }

    // SAFETY: forwards to the system allocator; the counter is a const thread-local.
    unsafe impl GlobalAlloc for CountingSystem {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            count();
            // SAFETY: the caller's contract.
            unsafe { System.alloc(layout) }
        }
        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            count();
            // SAFETY: the caller's contract.
            unsafe { System.dealloc(ptr, layout) }
        }
    }

    /// An allocator with a 128-block pool, not installed globally: these tests call it
    /// directly, so the test harness's own allocations never touch it.
    static ALLOC: RtAlloc<CountingSystem, 2> = RtAlloc::with_backing(CountingSystem);

    fn layout(size: usize, align: usize) -> Layout {
        Layout::from_size_align(size, align).unwrap()
    }

    /// Runs `f` on a fresh marked thread.
    fn on_marked_thread<T: Send>(f: impl FnOnce() -> T + Send) -> T {
        std::thread::scope(|s| {
            s.spawn(|| {
                mark_current_thread();
                f()
            })
            .join()
            .unwrap()
        })
    }

    #[test]
    fn blocks_are_distinct_aligned_and_reused() {
        let pool = Small::new();
        assert_eq!(pool.capacity(), 128);
        let mut taken: Vec<usize> = (0..128)
            .map(|_| pool.alloc().expect("free block").as_ptr() as usize)
            .collect();
        assert_eq!(pool.in_use(), 128);
        assert!(pool.alloc().is_none(), "a full pool handed out a block");
        for &p in &taken {
            assert_eq!(p % BLOCK_ALIGN, 0);
            assert!(pool.contains(p as *const u8));
            assert!(pool.contains((p + BLOCK_BYTES - 1) as *const u8));
        }
        taken.sort_unstable();
        for w in taken.windows(2) {
            assert!(w[1] - w[0] >= BLOCK_BYTES, "overlapping blocks");
        }
        // A freed block is the next one handed out.
        let victim = taken[77] as *mut u8;
        // SAFETY: taken from this pool and not freed yet.
        unsafe { pool.free(victim) };
        assert_eq!(pool.in_use(), 127);
        assert_eq!(pool.alloc().map(NonNull::as_ptr), Some(victim));
        for &p in &taken {
            // SAFETY: each block was taken once and is freed once.
            unsafe { pool.free(p as *mut u8) };
        }
        assert_eq!(pool.in_use(), 0);
    }

    #[test]
    fn pointers_outside_the_pool_are_not_its() {
        let pool = Small::new();
        let outside = Box::new([0u8; 16]);
        assert!(!pool.contains(outside.as_ptr()));
        let end = pool.blocks.get() as usize + pool.capacity() * BLOCK_BYTES;
        assert!(!pool.contains(end as *const u8));
        assert!(pool.contains((end - 1) as *const u8));
    }

    #[test]
    fn unmarked_threads_use_the_system_allocator_uncounted() {
        let before = (system_calls(), thread_counts());
        let l = layout(32, 8);
        // SAFETY: valid layout; freed once with the same layout.
        unsafe {
            let p = ALLOC.alloc(l);
            assert!(!p.is_null());
            assert!(!ALLOC.pool().contains(p));
            ALLOC.dealloc(p, l);
        }
        assert_eq!(system_calls(), before.0 + 2);
        assert_eq!(thread_counts(), before.1);
        assert!(!is_current_thread_marked());
    }

    #[test]
    fn marked_threads_allocate_small_requests_from_the_pool() {
        let (counts, system, zeroed_ok) = on_marked_thread(|| {
            assert!(is_current_thread_marked());
            let system = system_calls();
            let mut ok = true;
            for size in [1, 8, 48, 100, BLOCK_BYTES] {
                for align in [1, 8, 16, BLOCK_ALIGN] {
                    let l = layout(size, align);
                    // SAFETY: valid layout; the block is written within its size, freed once.
                    unsafe {
                        let p = ALLOC.alloc(l);
                        ok &= ALLOC.pool().contains(p) && (p as usize).is_multiple_of(align);
                        p.write_bytes(0xA5, size);
                        ALLOC.dealloc(p, l);
                        let z = ALLOC.alloc_zeroed(l);
                        ok &= ALLOC.pool().contains(z);
                        ok &= core::slice::from_raw_parts(z, size).iter().all(|&b| b == 0);
                        ALLOC.dealloc(z, l);
                    }
                }
            }
            (thread_counts(), system_calls() - system, ok)
        });
        assert!(zeroed_ok, "misplaced, misaligned or dirty zeroed block");
        assert_eq!(system, 0, "calls reached the system allocator");
        assert_eq!(counts.pool_allocations, 40);
        assert_eq!(counts.fallbacks, 0);
    }

    #[test]
    fn oversized_and_overaligned_requests_fall_back_and_are_counted() {
        let (counts, system, global) = on_marked_thread(|| {
            let global = fallbacks();
            let system = system_calls();
            for l in [layout(BLOCK_BYTES + 1, 8), layout(16, 2 * BLOCK_ALIGN)] {
                // SAFETY: valid layout; freed once with the same layout.
                unsafe {
                    let p = ALLOC.alloc(l);
                    assert!(!p.is_null() && !ALLOC.pool().contains(p));
                    assert_eq!(p as usize % l.align(), 0);
                    ALLOC.dealloc(p, l);
                }
            }
            (
                thread_counts(),
                system_calls() - system,
                fallbacks() - global,
            )
        });
        assert_eq!(system, 4);
        assert_eq!(counts.fallbacks, 4, "two allocations and two frees");
        assert_eq!(counts.pool_allocations, 0);
        assert!(global >= 4, "the process-wide counter missed fallbacks");
    }

    #[test]
    fn an_exhausted_pool_falls_back_to_the_system_allocator() {
        // Its own pool: the other tests share `ALLOC`'s.
        static FULL: RtAlloc<CountingSystem, 1> = RtAlloc::with_backing(CountingSystem);
        let (counts, system) = on_marked_thread(|| {
            let l = layout(64, 8);
            let system = system_calls();
            // SAFETY: valid layouts; every pointer is freed once with its layout.
            let held: Vec<*mut u8> = (0..70).map(|_| unsafe { FULL.alloc(l) }).collect();
            let in_pool = held.iter().filter(|&&p| FULL.pool().contains(p)).count();
            assert_eq!(in_pool, 64, "the pool should hold 64 blocks");
            assert_eq!(FULL.pool().in_use(), 64);
            for p in held {
                // SAFETY: see above.
                unsafe { FULL.dealloc(p, l) };
            }
            assert_eq!(FULL.pool().in_use(), 0);
            (thread_counts(), system_calls() - system)
        });
        assert_eq!(counts.pool_allocations, 64);
        assert_eq!(counts.fallbacks, 12, "6 allocations and their 6 frees");
        assert_eq!(system, 12);
    }

    #[test]
    fn realloc_stays_in_the_block_while_it_fits_and_moves_out_after() {
        let (counts, moved_ok) = on_marked_thread(|| {
            let l = layout(16, 8);
            // SAFETY: valid layouts; contents written within the sizes; freed once.
            unsafe {
                let p = ALLOC.alloc(l);
                assert!(ALLOC.pool().contains(p));
                for i in 0..16 {
                    *p.add(i) = i as u8;
                }
                let same = ALLOC.realloc(p, l, BLOCK_BYTES);
                assert_eq!(same, p, "growing within the block moved it");
                let big = ALLOC.realloc(same, layout(BLOCK_BYTES, 8), 4 * BLOCK_BYTES);
                let ok = !ALLOC.pool().contains(big)
                    && (0..16).all(|i| *big.add(i) == i as u8)
                    && ALLOC.pool().in_use() == 0;
                ALLOC.dealloc(big, layout(4 * BLOCK_BYTES, 8));
                (thread_counts(), ok)
            }
        });
        assert!(moved_ok, "the contents did not move or the block leaked");
        assert_eq!(counts.pool_allocations, 1);
        assert_eq!(counts.fallbacks, 2, "the big allocation and its free");
    }

    #[test]
    fn blocks_are_freed_from_any_thread() {
        let pool = Arc::new(Small::new());
        let (tx, rx) = std::sync::mpsc::channel::<usize>();
        let taker = {
            let pool = Arc::clone(&pool);
            std::thread::spawn(move || {
                for _ in 0..1000 {
                    let mut p = pool.alloc();
                    while p.is_none() {
                        std::thread::yield_now();
                        p = pool.alloc();
                    }
                    let p = p.unwrap().as_ptr();
                    // SAFETY: the block is ours until sent.
                    unsafe { p.write_bytes(7, BLOCK_BYTES) };
                    tx.send(p as usize).unwrap();
                }
            })
        };
        let mut freed = 0;
        for p in rx {
            // SAFETY: the taker handed the block over and no longer uses it.
            unsafe {
                assert!(
                    core::slice::from_raw_parts(p as *const u8, BLOCK_BYTES)
                        .iter()
                        .all(|&b| b == 7)
                );
                pool.free(p as *mut u8);
            }
            freed += 1;
        }
        taker.join().unwrap();
        assert_eq!(freed, 1000);
        assert_eq!(pool.in_use(), 0);
    }

    #[test]
    fn many_threads_share_the_pool_without_handing_a_block_out_twice() {
        const THREADS: usize = 8;
        const ROUNDS: usize = 2000;
        let pool = Arc::new(Pool::<4>::new());
        let go = Arc::new(AtomicBool::new(false));
        let handles: Vec<_> = (0..THREADS)
            .map(|id| {
                let (pool, go) = (Arc::clone(&pool), Arc::clone(&go));
                std::thread::spawn(move || {
                    while !go.load(Ordering::Acquire) {
                        std::hint::spin_loop();
                    }
                    let tag = id as u8 + 1;
                    let mut held = Vec::with_capacity(16);
                    let mut full = 0;
                    for round in 0..ROUNDS {
                        match pool.alloc() {
                            Some(p) => {
                                // SAFETY: the block is ours until freed below.
                                unsafe { p.as_ptr().write_bytes(tag, BLOCK_BYTES) };
                                held.push(p.as_ptr());
                            }
                            None => full += 1,
                        }
                        if held.len() == 16 || round == ROUNDS - 1 {
                            for p in held.drain(..) {
                                // SAFETY: ours since we took it: no other thread wrote it.
                                unsafe {
                                    let block = core::slice::from_raw_parts(p, BLOCK_BYTES);
                                    assert!(block.iter().all(|&b| b == tag), "block shared");
                                    pool.free(p);
                                }
                            }
                        }
                    }
                    full
                })
            })
            .collect();
        go.store(true, Ordering::Release);
        for h in handles {
            // 8 threads holding at most 16 blocks each never exhaust 256 blocks.
            assert_eq!(h.join().unwrap(), 0, "the pool reported full");
        }
        assert_eq!(pool.in_use(), 0);
    }
}
