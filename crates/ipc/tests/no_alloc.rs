//! Allocations on the real-time path, counted by a global allocator after set-up and the
//! first connection: none on the receiving side; on the publishing side only the one that
//! iceoryx2 0.10 makes inside every loan, whichever of its publish paths is used.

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

/// iceoryx2 0.10's other publish paths allocate just the same: `send_copy` is `loan_uninit`,
/// `write_payload` and `send` inside, and `loan` adds a default write. Every path creates the
/// sample's `ChunkMutSharedState` (an `Rc` for `ipc::Service`, an `Arc` for the thread-safe
/// flavour), so switching `SetpointPublisher::publish` to another one would gain nothing.
#[test]
fn every_iceoryx2_publish_path_allocates_once_per_sample() {
    use contour_ipc::iceoryx2::prelude::*;

    let name = format!("contour/test-paths-{}/setpoints", std::process::id());
    let node = NodeBuilder::new()
        .config(&contour_ipc::iceoryx2::config::Config::default())
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<ipc::Service>()
        .expect("node");
    let service = node
        .service_builder(&name.as_str().try_into().expect("name"))
        .publish_subscribe::<Setpoint>()
        .subscriber_max_buffer_size(64)
        .open_or_create()
        .expect("service");
    let subscriber = service.subscriber_builder().create().expect("subscriber");
    let publisher = service
        .publisher_builder()
        .max_loaned_samples(1)
        .create()
        .expect("publisher");
    publisher.send_copy(Setpoint::default()).expect("connect");

    const N: u64 = 1000;
    let drain = || while subscriber.receive().expect("receive").is_some() {};
    let mut per_path = [0u64; 3];
    for seq in 0..N {
        let sp = Setpoint {
            seq,
            ..Setpoint::default()
        };
        per_path[0] += allocations_in(|| {
            publisher.send_copy(sp).expect("send_copy");
        });
        per_path[1] += allocations_in(|| {
            let sample = publisher.loan_uninit().expect("loan_uninit");
            sample.write_payload(sp).send().expect("send");
        });
        per_path[2] += allocations_in(|| {
            let mut sample = publisher.loan().expect("loan");
            *sample.payload_mut() = sp;
            sample.send().expect("send");
        });
        drain();
    }
    assert_eq!(
        per_path, [N; 3],
        "allocations per path (send_copy, loan_uninit, loan)"
    );
}
