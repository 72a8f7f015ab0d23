//! The interpolator side: publish setpoints and wake the consumer.

use core::time::Duration;
use std::time::Instant;

use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::{Publisher, PublisherCreateError};
use iceoryx2::port::update_connections::UpdateConnections;
use iceoryx2::prelude::*;

use crate::services::{self, EVENT_SETPOINTS, Events, IoPubSub, PubSub};
use crate::{IoEvent, IpcConfig, IpcError, PeerState, PortKind, ServiceNames, Setpoint};

/// Publishes [`Setpoint`]s for one machine (the real-time interpolator's end).
///
/// Created with [`SetpointPublisher::new`]; the set-up work (files, shared memory, mappings)
/// happens there. [`publish`](Self::publish) then loans a shared-memory sample, writes the
/// setpoint into it and sends it: no lock, no system call except the wake-up, and no
/// allocation added by this crate (iceoryx2 0.10 itself allocates one small `Rc` per loan,
/// see [`publish`](Self::publish)). Safe overflow is on, so a slow, stuck or dead consumer
/// never blocks it.
///
/// At most one publisher exists per machine (the service allows one): a second interpolator
/// for the same machine fails with [`IpcError::Port`].
///
/// The value is `!Send` (iceoryx2's inter-process ports are single-threaded): create it on
/// the thread that publishes.
#[derive(Debug)]
pub struct SetpointPublisher {
    // Ports first: fields drop in order, and the ports must go before their services and node.
    publisher: Publisher<ipc::Service, Setpoint, ()>,
    io_publisher: Publisher<ipc::Service, IoEvent, ()>,
    notifier: Notifier<ipc::Service>,
    setpoints: PubSub,
    _io: IoPubSub,
    _wake: Events,
    node: Node<ipc::Service>,
    names: ServiceNames,
    notify_every: u32,
    since_notify: u32,
    last_flags: u32,
    seen_subscriber: bool,
}

impl SetpointPublisher {
    /// Opens (or creates) the services of `machine` and creates the publisher and the
    /// wake-up notifier.
    ///
    /// Stale resources of processes that died (for instance a killed earlier interpolator)
    /// are cleaned up here by iceoryx2, so a restart after a crash needs no manual step.
    ///
    /// # Errors
    ///
    /// [`IpcError::InvalidMachineName`], or an [`IpcError::Node`], [`IpcError::Service`] or
    /// [`IpcError::Port`] naming the service (for instance when another publisher is already
    /// active for this machine, or the service exists with incompatible settings).
    pub fn new(machine: &str, config: &IpcConfig) -> Result<Self, IpcError> {
        let names = ServiceNames::new(machine)?;
        let node = services::create_node(&names, config, "publisher")?;
        let setpoints = services::open_setpoints(&node, &names, config)?;
        let wake = services::open_wake(&node, &names, config)?;
        let publisher = setpoints
            .publisher_builder()
            .max_loaned_samples(1)
            .create()
            .map_err(|e| IpcError::Port {
                service: names.setpoints_label(),
                port: PortKind::Publisher,
                cause: e.to_string(),
                hint: match e {
                    PublisherCreateError::ExceedsMaxSupportedPublishers => {
                        "another interpolator already publishes for this machine"
                    }
                    _ => "",
                },
            })?;
        // After the setpoint publisher: a second interpolator is refused there, by name.
        let io = services::open_io(&node, &names, config)?;
        let io_publisher = io
            .publisher_builder()
            .max_loaned_samples(1)
            .create()
            .map_err(|e| IpcError::Port {
                service: names.io_label(),
                port: PortKind::Publisher,
                cause: e.to_string(),
                hint: "",
            })?;
        let notifier = wake
            .notifier_builder()
            .default_event_id(EVENT_SETPOINTS)
            .create()
            .map_err(|e| IpcError::Port {
                service: names.wake_label(),
                port: PortKind::Notifier,
                cause: e.to_string(),
                hint: "",
            })?;
        Ok(Self {
            publisher,
            io_publisher,
            notifier,
            setpoints,
            _io: io,
            _wake: wake,
            node,
            names,
            notify_every: config.notify_every,
            since_notify: 0,
            last_flags: 0,
            seen_subscriber: false,
        })
    }

    /// Publishes one setpoint and, as configured by [`IpcConfig::notify_every`], wakes the
    /// consumer. Returns the number of subscribers the setpoint reached (0 when none is
    /// connected; publishing without a subscriber is not an error).
    ///
    /// Steady-state cost about 0.25 µs (release build) plus about 1 µs for a wake-up
    /// system call, which happens only when the consumer has taken the previous wake-up:
    /// no lock and no system call otherwise. One caveat: iceoryx2 0.10 heap-allocates a
    /// small `Rc` for every loaned sample (`SampleMutUninit::new`) and frees it on send;
    /// this crate allocates nothing itself. Every iceoryx2 0.10 publish path does the same
    /// (`send_copy`, `loan` and `loan_uninit` all build the sample's shared state), so no
    /// other path avoids it (`tests/no_alloc.rs` checks all of this). The `contour` binary's
    /// global allocator (`contour_interp::rt_alloc`) serves that `Rc` from a lock-free pool
    /// on the marked real-time thread, so the loop never reaches the system allocator. When a
    /// subscriber connects or disconnects, the next call maps or unmaps its shared memory
    /// (iceoryx2 updates connections inside `send`): count it as an expected overrun and
    /// connect the consumer before streaming ([`wait_for_subscribers`] then [`connect`]s).
    ///
    /// [`wait_for_subscribers`]: Self::wait_for_subscribers
    /// [`connect`]: Self::connect
    ///
    /// # Errors
    ///
    /// [`IpcError::Loan`], [`IpcError::Send`] or [`IpcError::Notify`]; building them does
    /// not allocate.
    pub fn publish(&mut self, setpoint: &Setpoint) -> Result<usize, IpcError> {
        let sample = self
            .publisher
            .loan_uninit()
            .map_err(|cause| IpcError::Loan {
                service: self.names.setpoints_label(),
                cause,
            })?;
        let reached = sample
            .write_payload(*setpoint)
            .send()
            .map_err(|cause| IpcError::Send {
                service: self.names.setpoints_label(),
                cause,
            })?;
        if reached > 0 {
            self.seen_subscriber = true;
        }
        self.since_notify = self.since_notify.saturating_add(1);
        let flags_changed = setpoint.flags != self.last_flags;
        self.last_flags = setpoint.flags;
        if flags_changed || (self.notify_every > 0 && self.since_notify >= self.notify_every) {
            self.notify()?;
        }
        Ok(reached)
    }

    /// Publishes one I/O event on `contour/<machine>/io`; call it right after publishing the
    /// setpoint whose `seq` it carries (the consumer is woken with that setpoint's wake-up).
    /// Real-time safe as [`publish`](Self::publish) is.
    ///
    /// # Errors
    ///
    /// [`IpcError::Loan`] or [`IpcError::Send`].
    pub fn publish_io(&mut self, event: &IoEvent) -> Result<usize, IpcError> {
        let sample = self
            .io_publisher
            .loan_uninit()
            .map_err(|cause| IpcError::Loan {
                service: self.names.io_label(),
                cause,
            })?;
        sample
            .write_payload(*event)
            .send()
            .map_err(|cause| IpcError::Send {
                service: self.names.io_label(),
                cause,
            })
    }

    /// Wakes the consumer now, whatever [`IpcConfig::notify_every`] says (for instance after
    /// the last setpoint of a burst). Returns the number of listeners notified.
    ///
    /// # Errors
    ///
    /// [`IpcError::Notify`].
    pub fn notify(&mut self) -> Result<usize, IpcError> {
        self.since_notify = 0;
        self.notifier.notify().map_err(|cause| IpcError::Notify {
            service: self.names.wake_label(),
            cause,
        })
    }

    /// Number of subscribers registered on the service. Cheap (reads shared memory) and
    /// real-time safe, but a subscriber whose process was killed still counts until the
    /// dead-node cleanup of [`check_subscribers`](Self::check_subscribers) (or of any other
    /// iceoryx2 process) removes it.
    #[must_use]
    pub fn subscriber_count(&self) -> usize {
        self.setpoints.dynamic_config().number_of_subscribers()
    }

    /// Removes the resources of dead iceoryx2 nodes (processes that ended without cleaning
    /// up, e.g. killed with SIGKILL) and then reports the subscribers that are left:
    /// [`PeerState::Lost`] means a consumer was connected before and none is now, which the
    /// interpolator should treat as a fault.
    ///
    /// Not real-time safe: it lists the node directory and probes file locks (about 150 µs
    /// in a release build with a handful of nodes, more with more nodes). Call it before
    /// streaming; while streaming, run a [`PeerMonitor`] in a non-real-time thread and read
    /// [`subscriber_state`](Self::subscriber_state) in the loop.
    ///
    /// [`PeerMonitor`]: crate::PeerMonitor
    pub fn check_subscribers(&mut self) -> PeerState {
        self.node.try_cleanup_dead_nodes();
        self.subscriber_state()
    }

    /// [`PeerState`] from [`subscriber_count`](Self::subscriber_count), without the dead-node
    /// cleanup: real-time safe. It reports [`PeerState::Lost`] for a killed consumer once
    /// some iceoryx2 process (a [`PeerMonitor`] in a non-real-time thread, the consumer's
    /// restart, or [`check_subscribers`](Self::check_subscribers)) has cleaned it up.
    ///
    /// [`PeerMonitor`]: crate::PeerMonitor
    pub fn subscriber_state(&mut self) -> PeerState {
        PeerState::from_count(self.subscriber_count(), &mut self.seen_subscriber)
    }

    /// Waits until at least `count` subscribers are connected, polling every millisecond and
    /// cleaning up dead nodes now and then, and then connects to them
    /// ([`connect`](Self::connect)). Returns whether they came within `timeout`.
    /// Not real-time safe; meant for start-up, before the real-time loop.
    pub fn wait_for_subscribers(&mut self, count: usize, timeout: Duration) -> bool {
        let start = Instant::now();
        let mut polls = 0u32;
        loop {
            let n = if polls.is_multiple_of(50) {
                match self.check_subscribers() {
                    PeerState::Connected(n) => n,
                    PeerState::NotYetConnected | PeerState::Lost => 0,
                }
            } else {
                self.subscriber_count()
            };
            if n >= count {
                self.seen_subscriber |= n > 0;
                self.connect();
                return true;
            }
            if start.elapsed() >= timeout {
                return false;
            }
            polls = polls.wrapping_add(1);
            std::thread::sleep(Duration::from_millis(1));
        }
    }

    /// Connects the publisher to the subscribers registered now and the notifier to their
    /// listeners (maps their shared memory, opens their sockets): the work the next
    /// [`publish`](Self::publish) would otherwise do inside the real-time loop, with
    /// allocations and system calls. Not real-time safe; [`wait_for_subscribers`] calls it.
    /// A failure is left for `publish` to report.
    ///
    /// [`wait_for_subscribers`]: Self::wait_for_subscribers
    pub fn connect(&mut self) {
        let _ = self.publisher.update_connections();
        let _ = self.io_publisher.update_connections();
        let _ = self.notifier.update_connections();
    }

    /// The service names of this publisher's machine.
    #[must_use]
    pub fn service_names(&self) -> &ServiceNames {
        &self.names
    }
}
