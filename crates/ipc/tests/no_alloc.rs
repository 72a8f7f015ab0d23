//! Allocations on the real-time path, counted by a global allocator after set-up and the
//! first connection: none on the receiving side; on the publishing side only the one that
//! iceoryx2 0.10 makes inside every loan.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::time::Duration;

use contour_ipc::{IpcConfig, Setpoint, SetpointPublisher, SetpointSubscriber};

struct Counting;

thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn note() {
    if ARMED.with(Cell::get) {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
    }
}

// SAFETY: every call forwards to the system allocator unchanged; the bookkeeping touches
// only const-initialised thread-locals, which never allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by `f` on this thread.
fn allocations_in(f: impl FnOnce()) -> u64 {
    ALLOCATIONS.with(|n| n.set(0));
    ARMED.with(|a| a.set(true));
    f();
    ARMED.with(|a| a.set(false));
    ALLOCATIONS.with(Cell::get)
}

#[test]
fn real_time_path_allocates_only_inside_iceoryx2s_loan() {
    let machine = format!("test-no-alloc-{}", std::process::id());
    let config = IpcConfig {
        buffer_size: 256,
        ..IpcConfig::default()
    };
    let mut sub = SetpointSubscriber::new(&machine, &config).expect("subscriber");
    let mut publisher = SetpointPublisher::new(&machine, &config).expect("publisher");
    // The first publish connects to the subscriber (maps its memory): set-up, not counted.
    let mut sp = Setpoint::default();
    assert_eq!(publisher.publish(&sp).expect("publish"), 1);
    assert!(sub.try_receive().expect("receive").is_some());
    let _ = sub.wait(Duration::ZERO).expect("wait");

    const N: u64 = 10_000;
    let mut received = 0u64;
    let mut publish_allocations = 0;
    let mut receive_allocations = 0;
    for seq in 1..=N {
        sp.seq = seq;
        sp.t_ns = seq * 125_000;
        sp.pos[0] = seq as f64 * 0.01;
        sp.flags = u32::from(seq % 1000 == 0); // flag changes force wake-ups too
        publish_allocations += allocations_in(|| {
            publisher.publish(&sp).expect("publish");
        });
        if seq % 100 == 0 {
            receive_allocations += allocations_in(|| {
                let wakeup = sub.wait(Duration::from_millis(100)).expect("wait");
                assert!(wakeup.setpoints);
                while let Some(got) = sub.try_receive().expect("receive") {
                    assert_eq!(got.seq, received + 1);
                    received += 1;
                }
                let _ = publisher.subscriber_count();
                let _ = sub.publisher_count();
                let _ = publisher.subscriber_state();
            });
        }
    }
    assert_eq!(received, N);
    assert_eq!(sub.missed(), 0);
    assert_eq!(receive_allocations, 0, "allocations on the receiving side");
    // iceoryx2 0.10 itself allocates one small `Rc` per loan (the sample's shared state in
    // `SampleMutUninit::new`, single-threaded `ArcThreadSafetyPolicy`); this crate adds
    // nothing. Tighten to 0 when iceoryx2 stops doing so.
    assert!(
        publish_allocations <= N,
        "{publish_allocations} allocations in {N} publishes"
    );
}
