//! Allocations on the real-time path, after set-up and the first connection, counted per
//! thread at two layers of this binary's global allocator:
//!
//! - *requests*: every call the code makes (outermost layer, in front of the pool);
//! - *system calls*: what reaches the system allocator, under `contour_interp::rt_alloc`'s
//!   real-time pool (the `contour` binary's global allocator).
//!
//! What iceoryx2 0.10 itself does is unchanged: the receiving side makes no request, the
//! publishing side one per sample (an `Rc` inside every loan, on every publish path). On an
//! ordinary thread that request reaches the system allocator; on a thread marked real-time
//! the pool serves it, so publishing makes no system-allocator call at all and the pool ends
//! where it started.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::time::Duration;

use contour_interp::rt_alloc::{self, RtAlloc};
use contour_ipc::{IpcConfig, Setpoint, SetpointPublisher, SetpointSubscriber};

thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
    static REQUESTS: Cell<u64> = const { Cell::new(0) };
    static SYSTEM_CALLS: Cell<u64> = const { Cell::new(0) };
}

fn note(counter: &'static std::thread::LocalKey<Cell<u64>>) {
    if ARMED.with(Cell::get) {
        counter.with(|n| n.set(n.get() + 1));
    }
}

/// The system allocator, counting the calls that reach it.
struct CountingSystem;

// SAFETY: every call forwards to the system allocator unchanged; the bookkeeping touches
// only const-initialised thread-locals, which never allocate.
unsafe impl GlobalAlloc for CountingSystem {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(&SYSTEM_CALLS);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        note(&SYSTEM_CALLS);
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note(&SYSTEM_CALLS);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note(&SYSTEM_CALLS);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// The real-time pool over the counting system allocator, counting the requests (allocations,
/// not frees) made to it.
struct Requests(RtAlloc<CountingSystem>);

// SAFETY: every call forwards to the pool allocator unchanged; see `CountingSystem`.
unsafe impl GlobalAlloc for Requests {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(&REQUESTS);
        // SAFETY: same contract as the caller's.
        unsafe { self.0.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { self.0.dealloc(ptr, layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note(&REQUESTS);
        // SAFETY: same contract as the caller's.
        unsafe { self.0.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note(&REQUESTS);
        // SAFETY: same contract as the caller's.
        unsafe { self.0.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Requests = Requests(RtAlloc::with_backing(CountingSystem));

/// What `f` did on this thread.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
struct Counts {
    requests: u64,
    system_calls: u64,
}

impl core::ops::AddAssign for Counts {
    fn add_assign(&mut self, other: Counts) {
        self.requests += other.requests;
        self.system_calls += other.system_calls;
    }
}

fn counted(f: impl FnOnce()) -> Counts {
    REQUESTS.with(|n| n.set(0));
    SYSTEM_CALLS.with(|n| n.set(0));
    ARMED.with(|a| a.set(true));
    f();
    ARMED.with(|a| a.set(false));
    Counts {
        requests: REQUESTS.with(Cell::get),
        system_calls: SYSTEM_CALLS.with(Cell::get),
    }
}

const N: u64 = 10_000;

/// What the publishing loop did.
#[derive(Debug)]
struct Run {
    /// The counts of the `N` publishes.
    publishing: Counts,
    /// The counts of the receiving side.
    receiving: Counts,
    /// The pool's blocks in use just before and just after the loop.
    pool_in_use: (usize, usize),
    /// This thread's real-time allocator counts just before and just after the loop.
    thread: (rt_alloc::ThreadCounts, rt_alloc::ThreadCounts),
}

/// Sets up a subscriber and a publisher for `machine` on this thread and connects them, then
/// publishes `N` setpoints, receiving them every 100th on the same thread.
fn publish_and_receive(machine: &str) -> Run {
    let config = IpcConfig {
        buffer_size: 256,
        ..IpcConfig::default()
    };
    let mut sub = SetpointSubscriber::new(machine, &config).expect("subscriber");
    let mut publisher = SetpointPublisher::new(machine, &config).expect("publisher");
    // The first publish connects to the subscriber (maps its memory): set-up, not counted.
    let mut sp = Setpoint::default();
    assert_eq!(publisher.publish(&sp).expect("publish"), 1);
    assert!(sub.try_receive().expect("receive").is_some());
    let _ = sub.wait(Duration::ZERO).expect("wait");

    let mut received = 0u64;
    let mut publishing = Counts::default();
    let mut receiving = Counts::default();
    let pool_before = GLOBAL.0.pool().in_use();
    let thread_before = rt_alloc::thread_counts();
    for seq in 1..=N {
        sp.seq = seq;
        sp.t_ns = seq * 125_000;
        sp.pos[0] = seq as f64 * 0.01;
        sp.flags = u32::from(seq % 1000 == 0); // flag changes force wake-ups too
        publishing += counted(|| {
            publisher.publish(&sp).expect("publish");
        });
        if seq % 100 == 0 {
            receiving += counted(|| {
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
    let run = Run {
        publishing,
        receiving,
        pool_in_use: (pool_before, GLOBAL.0.pool().in_use()),
        thread: (thread_before, rt_alloc::thread_counts()),
    };
    assert_eq!(received, N);
    assert_eq!(sub.missed(), 0);
    run
}

#[test]
fn on_an_ordinary_thread_each_publish_reaches_the_system_allocator_once() {
    assert!(!rt_alloc::is_current_thread_marked());
    let run = publish_and_receive(&format!("test-no-alloc-{}", std::process::id()));
    assert_eq!(
        run.receiving,
        Counts::default(),
        "allocations on the receiving side"
    );
    // iceoryx2 0.10 allocates one small `Rc` per loan (the sample's shared state in
    // `SampleMutUninit::new`, single-threaded `ArcThreadSafetyPolicy`) and frees it on send;
    // this crate adds nothing. Unmarked, the pool stays out of it: the allocation and its
    // free both reach the system allocator. Change to 0 when iceoryx2 stops allocating.
    assert_eq!(run.publishing.requests, N, "allocations in {N} publishes");
    assert_eq!(
        run.publishing.system_calls,
        2 * N,
        "system calls in {N} publishes"
    );
    assert_eq!(
        run.thread.0, run.thread.1,
        "an unmarked thread used the pool"
    );
}

#[test]
fn a_marked_thread_publishes_from_the_pool_without_system_allocator_calls() {
    let machine = format!("test-no-alloc-rt-{}", std::process::id());
    let run = std::thread::scope(|s| {
        s.spawn(|| {
            rt_alloc::mark_current_thread();
            assert!(
                rt_alloc::serves_current_thread(),
                "the pool is not installed"
            );
            publish_and_receive(&machine)
        })
        .join()
        .unwrap()
    });
    assert_eq!(
        run.receiving,
        Counts::default(),
        "allocations on the receiving side"
    );
    // iceoryx2 still asks for its `Rc` every time; the pool serves each one.
    assert_eq!(run.publishing.requests, N, "allocations in {N} publishes");
    assert_eq!(
        run.publishing.system_calls, 0,
        "publishing reached the system allocator"
    );
    let (before, after) = run.thread;
    assert_eq!(after.pool_allocations - before.pool_allocations, N);
    assert_eq!(
        after.fallbacks, before.fallbacks,
        "fallbacks to the system allocator"
    );
    assert_eq!(run.pool_in_use.0, run.pool_in_use.1, "pool blocks leaked");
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

    const M: u64 = 1000;
    let drain = || while subscriber.receive().expect("receive").is_some() {};
    let mut per_path = [0u64; 3];
    for seq in 0..M {
        let sp = Setpoint {
            seq,
            ..Setpoint::default()
        };
        per_path[0] += counted(|| {
            publisher.send_copy(sp).expect("send_copy");
        })
        .requests;
        per_path[1] += counted(|| {
            let sample = publisher.loan_uninit().expect("loan_uninit");
            sample.write_payload(sp).send().expect("send");
        })
        .requests;
        per_path[2] += counted(|| {
            let mut sample = publisher.loan().expect("loan");
            *sample.payload_mut() = sp;
            sample.send().expect("send");
        })
        .requests;
        drain();
    }
    assert_eq!(
        per_path, [M; 3],
        "allocations per path (send_copy, loan_uninit, loan)"
    );
}
