//! The crate's error type.

use core::fmt;
use std::sync::Arc;

use iceoryx2::port::listener::ListenerWaitError;
use iceoryx2::port::notifier::NotifierNotifyError;
use iceoryx2::port::{LoanError, ReceiveError, SendError};

/// Which port of a service could not be created.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PortKind {
    /// The setpoint publisher (interpolator side).
    Publisher,
    /// The setpoint subscriber (axis side).
    Subscriber,
    /// The wake-up notifier (interpolator side).
    Notifier,
    /// The wake-up listener (axis side).
    Listener,
}

impl fmt::Display for PortKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Publisher => "publisher",
            Self::Subscriber => "subscriber",
            Self::Notifier => "notifier",
            Self::Listener => "listener",
        })
    }
}

/// Everything that can go wrong in the transport.
///
/// Every variant past [`IpcError::InvalidMachineName`] names the iceoryx2 service involved.
/// Set-up errors carry iceoryx2's cause as text and, where the usual reason is known, a hint.
/// The run-time errors ([`IpcError::Loan`], [`IpcError::Send`], [`IpcError::Notify`],
/// [`IpcError::Receive`], [`IpcError::Wait`]) hold iceoryx2's `Copy` cause and a shared
/// (reference-counted) copy of the service name made at set-up, so returning one from the
/// real-time loop does not allocate.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum IpcError {
    /// The machine name cannot be part of an iceoryx2 service name.
    InvalidMachineName {
        /// The rejected name.
        machine: String,
        /// Which rule it breaks.
        reason: &'static str,
    },
    /// The iceoryx2 node (this process's handle on the shared-memory system) could not be
    /// created.
    Node {
        /// The service the node was meant to serve.
        service: Arc<str>,
        /// iceoryx2's cause.
        cause: String,
    },
    /// The service could not be opened or created.
    Service {
        /// The service.
        service: Arc<str>,
        /// iceoryx2's cause.
        cause: String,
        /// The usual reason and remedy, or an empty string.
        hint: &'static str,
    },
    /// A port of the service could not be created.
    Port {
        /// The service.
        service: Arc<str>,
        /// Which port.
        port: PortKind,
        /// iceoryx2's cause.
        cause: String,
        /// The usual reason and remedy, or an empty string.
        hint: &'static str,
    },
    /// No shared-memory sample could be loaned for a setpoint.
    Loan {
        /// The service.
        service: Arc<str>,
        /// iceoryx2's cause.
        cause: LoanError,
    },
    /// A setpoint could not be delivered.
    Send {
        /// The service.
        service: Arc<str>,
        /// iceoryx2's cause.
        cause: SendError,
    },
    /// The consumer could not be woken.
    Notify {
        /// The service.
        service: Arc<str>,
        /// iceoryx2's cause.
        cause: NotifierNotifyError,
    },
    /// A setpoint could not be received.
    Receive {
        /// The service.
        service: Arc<str>,
        /// iceoryx2's cause.
        cause: ReceiveError,
    },
    /// Waiting for a wake-up failed.
    Wait {
        /// The service.
        service: Arc<str>,
        /// iceoryx2's cause.
        cause: ListenerWaitError,
    },
}

impl IpcError {
    /// The service the error concerns (`None` for an invalid machine name).
    #[must_use]
    pub fn service(&self) -> Option<&str> {
        match self {
            Self::InvalidMachineName { .. } => None,
            Self::Node { service, .. }
            | Self::Service { service, .. }
            | Self::Port { service, .. }
            | Self::Loan { service, .. }
            | Self::Send { service, .. }
            | Self::Notify { service, .. }
            | Self::Receive { service, .. }
            | Self::Wait { service, .. } => Some(service),
        }
    }
}

fn hint(f: &mut fmt::Formatter<'_>, hint: &str) -> fmt::Result {
    if hint.is_empty() {
        Ok(())
    } else {
        write!(f, " ({hint})")
    }
}

impl fmt::Display for IpcError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidMachineName { machine, reason } => {
                write!(f, "invalid machine name {machine:?}: {reason}")
            }
            Self::Node { service, cause } => write!(
                f,
                "cannot create the iceoryx2 node for service \"{service}\": {cause}"
            ),
            Self::Service {
                service,
                cause,
                hint: h,
            } => {
                write!(f, "cannot open or create service \"{service}\": {cause}")?;
                hint(f, h)
            }
            Self::Port {
                service,
                port,
                cause,
                hint: h,
            } => {
                write!(
                    f,
                    "cannot create the {port} of service \"{service}\": {cause}"
                )?;
                hint(f, h)
            }
            Self::Loan { service, cause } => {
                write!(f, "cannot loan a sample on service \"{service}\": {cause}")
            }
            Self::Send { service, cause } => {
                write!(
                    f,
                    "cannot send a setpoint on service \"{service}\": {cause}"
                )
            }
            Self::Notify { service, cause } => {
                write!(
                    f,
                    "cannot wake the consumer on service \"{service}\": {cause}"
                )
            }
            Self::Receive { service, cause } => {
                write!(
                    f,
                    "cannot receive a setpoint on service \"{service}\": {cause}"
                )
            }
            Self::Wait { service, cause } => {
                write!(
                    f,
                    "cannot wait for a wake-up on service \"{service}\": {cause}"
                )
            }
        }
    }
}

impl std::error::Error for IpcError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Loan { cause, .. } => Some(cause),
            Self::Send { cause, .. } => Some(cause),
            Self::Notify { cause, .. } => Some(cause),
            Self::Receive { cause, .. } => Some(cause),
            Self::Wait { cause, .. } => Some(cause),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_service() {
        let service: Arc<str> = Arc::from("contour/m/setpoints");
        let e = IpcError::Port {
            service: Arc::clone(&service),
            port: PortKind::Publisher,
            cause: "PublisherCreateError::ExceedsMaxSupportedPublishers".into(),
            hint: "another interpolator publishes for this machine",
        };
        let text = e.to_string();
        assert!(text.contains("\"contour/m/setpoints\""), "{text}");
        assert!(text.contains("publisher"), "{text}");
        assert!(text.contains("another interpolator"), "{text}");
        assert_eq!(e.service(), Some("contour/m/setpoints"));

        let e = IpcError::Send {
            service,
            cause: SendError::ConnectionCorrupted,
        };
        assert!(e.to_string().contains("contour/m/setpoints"));
        assert!(std::error::Error::source(&e).is_some());
    }
}
