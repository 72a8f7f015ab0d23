//! The real-time thread that owns an iceoryx2 publisher, and the sink that publishes each
//! cycle through it: the one home of both for `contour run` and the daemon.
//!
//! The publisher's ports are `!Send`, so the thread creates it. The thread is marked for the
//! real-time allocator ([`contour_interp::rt_alloc`]) before that, so that what iceoryx2
//! allocates per sample comes from its pool.

use contour_interp::{FLAG_END, Sample, Sink};
use contour_ipc::{FLAG_END_OF_PROGRAM, IoEvent, IpcConfig, Setpoint, SetpointPublisher};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How long one wait for a consumer lasts before the cancel flag is looked at again.
const CONSUMER_WAIT_SLICE: Duration = Duration::from_millis(50);

/// The setpoint of cycle `k` (`seq = k`, `t_ns = k·T`), with [`FLAG_END_OF_PROGRAM`] when
/// the loop's `flags` mark the end of the program.
#[inline]
pub fn to_setpoint(k: u64, period_ns: u64, sample: &Sample, flags: u32) -> Setpoint {
    Setpoint {
        seq: k,
        t_ns: k.saturating_mul(period_ns),
        pos: sample.position,
        vel: sample.velocity,
        acc: sample.acceleration,
        line: sample.line,
        flags: if flags & FLAG_END != 0 {
            FLAG_END_OF_PROGRAM
        } else {
            0
        },
    }
}

/// The I/O event `e` at the setpoint of cycle `k`, as the transport carries it.
#[inline]
pub fn to_io_event(k: u64, period_ns: u64, e: &contour_plan::io::IoEvent) -> IoEvent {
    IoEvent {
        seq: k,
        t_ns: k.saturating_mul(period_ns),
        value: e.value,
        q: e.q,
        channel: e.channel,
        line: e.line,
        code: e.code,
        kind: e.kind as u8,
        reserved: [0; 5],
    }
}

/// Publishes each cycle over iceoryx2. Failures are counted, never waited on.
pub struct PublisherSink {
    publisher: SetpointPublisher,
    period_ns: u64,
    /// Setpoints and events the transport failed to publish.
    pub errors: u64,
    /// Setpoints published while no consumer was subscribed.
    pub unreached: u64,
}

impl PublisherSink {
    /// Publishes the setpoint of cycle `k` with `extra_flags` (transport flags such as
    /// [`contour_ipc::FLAG_HOLD`]) added to those the loop's `flags` give.
    #[inline]
    pub fn publish_with(&mut self, k: u64, sample: &Sample, flags: u32, extra_flags: u32) {
        let mut setpoint = to_setpoint(k, self.period_ns, sample, flags);
        setpoint.flags |= extra_flags;
        match self.publisher.publish(&setpoint) {
            Ok(0) => self.unreached += 1,
            Ok(_) => {}
            Err(_) => self.errors += 1,
        }
    }

    /// Waits until a consumer subscribes: true when one did, false when `cancel` was raised
    /// or, with `give_up_after`, that much time passed first.
    pub fn wait_for_consumer(
        &mut self,
        cancel: &AtomicBool,
        give_up_after: Option<Duration>,
    ) -> bool {
        let waited = Instant::now();
        while !cancel.load(Ordering::Relaxed) {
            let slice = give_up_after.map_or(CONSUMER_WAIT_SLICE, |g| CONSUMER_WAIT_SLICE.min(g));
            if self.publisher.wait_for_subscribers(1, slice) {
                return true;
            }
            if give_up_after.is_some_and(|g| waited.elapsed() >= g) {
                return false;
            }
        }
        false
    }

    /// Wakes the consumers (after the last setpoint of a run).
    pub fn notify(&mut self) {
        let _ = self.publisher.notify();
    }
}

impl Sink for PublisherSink {
    #[inline]
    fn publish(&mut self, k: u64, sample: &Sample, flags: u32) {
        self.publish_with(k, sample, flags, 0);
    }

    #[inline]
    fn publish_io(&mut self, k: u64, events: &[contour_plan::io::IoEvent]) {
        for e in events {
            if self
                .publisher
                .publish_io(&to_io_event(k, self.period_ns, e))
                .is_err()
            {
                self.errors += 1;
            }
        }
    }
}

/// Why the real-time thread did not start.
#[derive(Debug)]
pub enum RtSpawnError {
    /// The thread could not be created.
    Thread(std::io::Error),
    /// The publisher could not be created (for instance another process publishes for this
    /// machine): the transport's message.
    Publisher(String),
}

impl std::fmt::Display for RtSpawnError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RtSpawnError::Thread(e) => write!(f, "cannot start the real-time thread: {e}"),
            RtSpawnError::Publisher(e) => f.write_str(e),
        }
    }
}

impl std::error::Error for RtSpawnError {}

/// Starts the real-time thread `contour-rt`: marks it for the real-time allocator, creates
/// the publisher on `service` (setpoints of `period_ns` apart), then runs `body` with the
/// sink. Returns once the publisher exists (or failed to).
pub fn spawn_rt_thread<R, F>(
    service: String,
    period_ns: u64,
    body: F,
) -> Result<RtThread<R>, RtSpawnError>
where
    R: Send + 'static,
    F: FnOnce(PublisherSink) -> R + Send + 'static,
{
    let (ready_tx, ready) = mpsc::channel::<Result<(), String>>();
    let handle = std::thread::Builder::new()
        .name("contour-rt".into())
        .spawn(move || {
            contour_interp::rt_alloc::mark_current_thread();
            let publisher = match SetpointPublisher::new(&service, &IpcConfig::default()) {
                Ok(p) => p,
                Err(e) => {
                    let _ = ready_tx.send(Err(e.to_string()));
                    return None;
                }
            };
            let _ = ready_tx.send(Ok(()));
            Some(body(PublisherSink {
                publisher,
                period_ns,
                errors: 0,
                unreached: 0,
            }))
        })
        .map_err(RtSpawnError::Thread)?;
    match ready.recv() {
        Ok(Ok(())) => {}
        Ok(Err(e)) => return Err(RtSpawnError::Publisher(e)),
        Err(_) => {
            return Err(RtSpawnError::Publisher(
                "the real-time thread ended at start-up".into(),
            ));
        }
    }
    Ok(RtThread { handle })
}

/// A running real-time thread started by [`spawn_rt_thread`].
pub struct RtThread<R> {
    handle: JoinHandle<Option<R>>,
}

impl<R> RtThread<R> {
    /// Waits for the thread to end; its body's result, `None` when it panicked.
    pub fn join(self) -> Option<R> {
        self.handle.join().ok().flatten()
    }
}
