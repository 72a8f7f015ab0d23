//! The axis side: receive setpoints, wait for wake-ups, watch the publisher.

use core::time::Duration;
use std::time::Instant;

use iceoryx2::port::listener::{Listener, ListenerWaitError};
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;

use crate::services::{
    self, EVENT_PUBLISHER_DIED, EVENT_PUBLISHER_JOINED, EVENT_PUBLISHER_LEFT, EVENT_SETPOINTS,
    Events, IoPubSub, PubSub,
};
use crate::{IoEvent, IpcConfig, IpcError, PeerState, PortKind, ServiceNames, Setpoint};

/// What woke a [`SetpointSubscriber::wait`]. All fields false means the wait timed out (or
/// was interrupted by a signal). Whatever the outcome, drain
/// [`SetpointSubscriber::try_receive`] afterwards: setpoints may be waiting in any case.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Wakeup {
    /// Setpoints are waiting (a wake-up arrived, or the buffer was not empty).
    pub setpoints: bool,
    /// A publisher appeared (its notifier was created).
    pub publisher_joined: bool,
    /// The publisher went away: it shut down cleanly, or it died and the dead-node cleanup
    /// (of any iceoryx2 process) removed it.
    pub publisher_left: bool,
}

impl Wakeup {
    /// Whether nothing happened before the timeout.
    #[must_use]
    pub fn is_timeout(&self) -> bool {
        *self == Self::default()
    }
}

/// Receives the [`Setpoint`]s of one machine (the axis process's end).
///
/// It may be created before or after the [`SetpointPublisher`](crate::SetpointPublisher):
/// whichever comes first creates the services. It buffers up to
/// [`IpcConfig::buffer_size`] setpoints; if it falls further behind, the oldest are lost
/// (the publisher never waits), which shows as a gap in `seq` and is counted by
/// [`missed`](Self::missed).
///
/// The value is `!Send` (iceoryx2's inter-process ports are single-threaded).
#[derive(Debug)]
pub struct SetpointSubscriber {
    subscriber: Subscriber<ipc::Service, Setpoint, ()>,
    io_subscriber: Subscriber<ipc::Service, IoEvent, ()>,
    listener: Listener<ipc::Service>,
    setpoints: PubSub,
    _io: IoPubSub,
    _wake: Events,
    node: Node<ipc::Service>,
    names: ServiceNames,
    next_seq: Option<u64>,
    missed: u64,
    seen_publisher: bool,
}

impl SetpointSubscriber {
    /// Opens (or creates) the services of `machine` and creates the subscriber and the
    /// wake-up listener. A missing publisher is not an error.
    ///
    /// # Errors
    ///
    /// [`IpcError::InvalidMachineName`], or an [`IpcError::Node`], [`IpcError::Service`] or
    /// [`IpcError::Port`] naming the service (for instance when the service exists with a
    /// smaller buffer than `config` asks for, or has its maximum of subscribers).
    pub fn new(machine: &str, config: &IpcConfig) -> Result<Self, IpcError> {
        let names = ServiceNames::new(machine)?;
        let node = services::create_node(&names, config, "subscriber")?;
        let setpoints = services::open_setpoints(&node, &names, config)?;
        let wake = services::open_wake(&node, &names, config)?;
        let io = services::open_io(&node, &names, config)?;
        let io_subscriber = io
            .subscriber_builder()
            .buffer_size(config.buffer_size.max(1))
            .create()
            .map_err(|e| IpcError::Port {
                service: names.io_label(),
                port: PortKind::Subscriber,
                cause: format!("{e:?}"),
                hint: "",
            })?;
        // The listener first: a publisher that sees the subscriber (and connects to it before
        // its real-time loop, `SetpointPublisher::connect`) then finds the listener too, so
        // connecting to it never falls to a wake-up inside the loop.
        let listener = wake
            .listener_builder()
            .create()
            .map_err(|e| IpcError::Port {
                service: names.wake_label(),
                port: PortKind::Listener,
                cause: e.to_string(),
                hint: "",
            })?;
        let subscriber = setpoints
            .subscriber_builder()
            .buffer_size(config.buffer_size.max(1))
            .create()
            .map_err(|e| IpcError::Port {
                service: names.setpoints_label(),
                port: PortKind::Subscriber,
                cause: format!("{e:?}"),
                hint: "",
            })?;
        Ok(Self {
            subscriber,
            io_subscriber,
            listener,
            setpoints,
            _io: io,
            _wake: wake,
            node,
            names,
            next_seq: None,
            missed: 0,
            seen_publisher: false,
        })
    }

    /// Takes the oldest buffered I/O event, if any (see [`IoEvent`]). Never blocks. An event
    /// is published after its setpoint: drain the setpoints first, then the events up to
    /// the last `seq` received.
    ///
    /// # Errors
    ///
    /// [`IpcError::Receive`].
    pub fn try_receive_io(&mut self) -> Result<Option<IoEvent>, IpcError> {
        let sample = self
            .io_subscriber
            .receive()
            .map_err(|cause| IpcError::Receive {
                service: self.names.io_label(),
                cause,
            })?;
        Ok(sample.map(|s| *s.payload()))
    }

    /// Takes the oldest buffered setpoint, if any, copying it out of shared memory and
    /// releasing the sample at once. Never blocks.
    ///
    /// # Errors
    ///
    /// [`IpcError::Receive`] (no allocation).
    pub fn try_receive(&mut self) -> Result<Option<Setpoint>, IpcError> {
        let sample = self
            .subscriber
            .receive()
            .map_err(|cause| IpcError::Receive {
                service: self.names.setpoints_label(),
                cause,
            })?;
        let Some(sample) = sample else {
            return Ok(None);
        };
        let setpoint = *sample.payload();
        drop(sample);
        self.seen_publisher = true;
        if let Some(expected) = self.next_seq
            && setpoint.seq > expected
        {
            self.missed = self.missed.saturating_add(setpoint.seq - expected);
        }
        // A smaller seq means a new publisher started counting again: not a loss.
        self.next_seq = Some(setpoint.seq.wrapping_add(1));
        Ok(Some(setpoint))
    }

    /// Whether setpoints are waiting to be taken with [`try_receive`](Self::try_receive).
    /// Setpoints of a publisher that has left stay readable until taken, so check this
    /// before treating a lost publisher as the end of the stream: a wake-up can come too
    /// late for a [`wait`](Self::wait) (for instance when the publisher stalled, then
    /// published its last setpoints and left while the consumer was looking at its state).
    ///
    /// # Errors
    ///
    /// [`IpcError::Receive`].
    pub fn has_pending(&mut self) -> Result<bool, IpcError> {
        self.subscriber
            .has_samples()
            .map_err(|cause| IpcError::Receive {
                service: self.names.setpoints_label(),
                cause: cause.into(),
            })
    }

    /// Waits up to `timeout` for a wake-up from the publisher (or for the publisher to
    /// arrive or leave) and reports what happened. Returns at once when setpoints are
    /// already buffered; `Duration::ZERO` only polls.
    ///
    /// # Errors
    ///
    /// [`IpcError::Receive`] or [`IpcError::Wait`]. An interrupting signal is not an error:
    /// it returns an empty [`Wakeup`] like a timeout.
    pub fn wait(&mut self, timeout: Duration) -> Result<Wakeup, IpcError> {
        let mut wakeup = Wakeup::default();
        let buffered = self.has_pending()?;
        let mut record = |activation: EventActivation| {
            let id = activation.id;
            if id == EVENT_SETPOINTS {
                wakeup.setpoints = true;
            } else if id == EVENT_PUBLISHER_JOINED {
                wakeup.publisher_joined = true;
            } else if id == EVENT_PUBLISHER_LEFT || id == EVENT_PUBLISHER_DIED {
                wakeup.publisher_left = true;
            }
        };
        let result = if buffered || timeout.is_zero() {
            self.listener.try_wait(&mut record)
        } else {
            self.listener.timed_wait(&mut record, timeout)
        };
        match result {
            Ok(_) | Err(ListenerWaitError::InterruptSignal) => {}
            Err(cause) => {
                return Err(IpcError::Wait {
                    service: self.names.wake_label(),
                    cause,
                });
            }
        }
        wakeup.setpoints |= buffered;
        if wakeup.publisher_joined || wakeup.setpoints {
            self.seen_publisher = true;
        }
        Ok(wakeup)
    }

    /// Number of publishers registered on the service (0 or 1). Cheap, but a publisher
    /// whose process was killed still counts until a dead-node cleanup removes it (see
    /// [`check_publisher`](Self::check_publisher)).
    #[must_use]
    pub fn publisher_count(&self) -> usize {
        self.setpoints.dynamic_config().number_of_publishers()
    }

    /// Removes the resources of dead iceoryx2 nodes (processes that ended without cleaning
    /// up, e.g. a publisher killed with SIGKILL) and reports the publisher's state:
    /// [`PeerState::Lost`] means a publisher was there before and is gone now. The cleanup
    /// also delivers a `publisher_left` [`Wakeup`] to the listeners.
    ///
    /// Costs a directory listing and file-lock probes: call it when a
    /// [`wait`](Self::wait) times out, not for every setpoint.
    pub fn check_publisher(&mut self) -> PeerState {
        self.node.try_cleanup_dead_nodes();
        PeerState::from_count(self.publisher_count(), &mut self.seen_publisher)
    }

    /// Waits until a publisher is connected, polling every millisecond and cleaning up dead
    /// nodes now and then. Returns whether one came within `timeout`.
    pub fn wait_for_publisher(&mut self, timeout: Duration) -> bool {
        let start = Instant::now();
        let mut polls = 0u32;
        loop {
            let connected = if polls.is_multiple_of(50) {
                matches!(self.check_publisher(), PeerState::Connected(_))
            } else {
                self.publisher_count() > 0
            };
            if connected {
                self.seen_publisher = true;
                return true;
            }
            if start.elapsed() >= timeout {
                return false;
            }
            polls = polls.wrapping_add(1);
            std::thread::sleep(Duration::from_millis(1));
        }
    }

    /// Number of setpoints lost so far, from the gaps in `seq` (a slow consumer's buffer
    /// overflowed). A `seq` that goes backwards is taken as a new publisher, not a loss.
    #[must_use]
    pub fn missed(&self) -> u64 {
        self.missed
    }

    /// The service names of this subscriber's machine.
    #[must_use]
    pub fn service_names(&self) -> &ServiceNames {
        &self.names
    }
}
