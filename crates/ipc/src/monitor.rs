//! Peer liveness: the shared state type and a monitor for a non-real-time thread.

use iceoryx2::prelude::*;

use crate::services::{self, PubSub};
use crate::{IpcConfig, IpcError, ServiceNames};

/// Whether the other side of the transport is there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PeerState {
    /// No peer has been seen yet (the usual state at start-up).
    NotYetConnected,
    /// This many peers are registered on the service.
    Connected(usize),
    /// A peer was seen before and none is registered now: it shut down, or it died and a
    /// dead-node cleanup removed it. For the interpolator a lost consumer is a fault.
    Lost,
}

impl PeerState {
    pub(crate) fn from_count(count: usize, seen: &mut bool) -> Self {
        if count > 0 {
            *seen = true;
            Self::Connected(count)
        } else if *seen {
            Self::Lost
        } else {
            Self::NotYetConnected
        }
    }
}

/// Numbers of ports registered on a machine's setpoint service.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PeerCounts {
    /// Publishers (0 or 1).
    pub publishers: usize,
    /// Subscribers.
    pub subscribers: usize,
}

/// Watches a machine's setpoint service from a thread of its own, so that the dead-node
/// cleanup (directory listing, file-lock probes) stays out of the real-time thread.
///
/// The real-time thread reads the cheap [`SetpointPublisher::subscriber_state`]; this
/// monitor, called every few tens of milliseconds in a non-real-time thread, removes
/// processes that died, after which that count drops and the publisher sees
/// [`PeerState::Lost`]. It opens the service without a port, so it neither publishes nor
/// subscribes. Like the ports it is `!Send`: create it in the thread that uses it.
///
/// [`SetpointPublisher::subscriber_state`]: crate::SetpointPublisher::subscriber_state
#[derive(Debug)]
pub struct PeerMonitor {
    setpoints: PubSub,
    node: Node<ipc::Service>,
    names: ServiceNames,
}

impl PeerMonitor {
    /// Opens (or creates) the setpoint service of `machine` for watching.
    ///
    /// # Errors
    ///
    /// As [`SetpointPublisher::new`](crate::SetpointPublisher::new), without the port errors.
    pub fn new(machine: &str, config: &IpcConfig) -> Result<Self, IpcError> {
        let names = ServiceNames::new(machine)?;
        let node = services::create_node(&names, config, "monitor")?;
        let setpoints = services::open_setpoints(&node, &names, config)?;
        Ok(Self {
            setpoints,
            node,
            names,
        })
    }

    /// Cleans up dead iceoryx2 nodes (of every service, as iceoryx2 does) and returns the
    /// ports left on this machine's setpoint service.
    pub fn check(&mut self) -> PeerCounts {
        self.node.try_cleanup_dead_nodes();
        self.counts()
    }

    /// The ports registered now, without any cleanup.
    #[must_use]
    pub fn counts(&self) -> PeerCounts {
        let dynamic = self.setpoints.dynamic_config();
        PeerCounts {
            publishers: dynamic.number_of_publishers(),
            subscribers: dynamic.number_of_subscribers(),
        }
    }

    /// Whether the process was asked to terminate (SIGTERM or SIGINT: iceoryx2's signal
    /// handler catches them, so a long-running service polls this to shut down).
    pub fn termination_requested(&self) -> bool {
        self.node.wait(core::time::Duration::ZERO).is_err()
    }

    /// The service names of the watched machine.
    #[must_use]
    pub fn service_names(&self) -> &ServiceNames {
        &self.names
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lost_needs_a_peer_seen_before() {
        let mut seen = false;
        assert_eq!(
            PeerState::from_count(0, &mut seen),
            PeerState::NotYetConnected
        );
        assert_eq!(PeerState::from_count(2, &mut seen), PeerState::Connected(2));
        assert_eq!(PeerState::from_count(0, &mut seen), PeerState::Lost);
        assert_eq!(PeerState::from_count(1, &mut seen), PeerState::Connected(1));
    }
}
