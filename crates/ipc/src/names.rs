//! Service names: one pair of iceoryx2 services per machine.

use std::sync::Arc;

use iceoryx2::prelude::ServiceName;
use iceoryx2::service::service_name::ServiceNameError;

use crate::error::IpcError;

/// Longest machine name accepted, in bytes. It keeps every derived iceoryx2 name (service
/// names up to 255 bytes, node names up to 128 bytes) within iceoryx2's limits.
pub const MAX_MACHINE_NAME_LEN: usize = 100;

/// Prefix shared by every service of this crate.
pub const SERVICE_PREFIX: &str = "contour";

/// The iceoryx2 names derived from one machine name.
///
/// * `contour/<machine>/setpoints`: the publish-subscribe service carrying [`Setpoint`]s;
/// * `contour/<machine>/wake`: the event service that wakes the consumer and reports the
///   publisher's arrival, departure and death.
///
/// Different machine names never share a service, so several machines (or tests) run side by
/// side on one host.
///
/// [`Setpoint`]: crate::Setpoint
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ServiceNames {
    machine: String,
    setpoints: ServiceName,
    wake: ServiceName,
    io: ServiceName,
    // Shared copies for error values, so that building an error does not allocate.
    setpoints_label: Arc<str>,
    wake_label: Arc<str>,
    io_label: Arc<str>,
}

impl ServiceNames {
    /// Builds the service names of `machine`.
    ///
    /// A machine name is 1 to [`MAX_MACHINE_NAME_LEN`] printable ASCII characters (letters,
    /// digits, punctuation and inner spaces) without `/` (which separates the levels of the
    /// name) and without leading or trailing spaces.
    ///
    /// # Errors
    ///
    /// [`IpcError::InvalidMachineName`] naming the machine and the rule it breaks; this
    /// includes anything iceoryx2 itself rejects.
    pub fn new(machine: &str) -> Result<Self, IpcError> {
        validate_machine(machine)?;
        let setpoints = service_name(machine, "setpoints")?;
        let wake = service_name(machine, "wake")?;
        let io = service_name(machine, "io")?;
        Ok(Self {
            machine: machine.to_owned(),
            setpoints_label: Arc::from(setpoints.as_str()),
            wake_label: Arc::from(wake.as_str()),
            io_label: Arc::from(io.as_str()),
            setpoints,
            wake,
            io,
        })
    }

    /// The machine name these services belong to.
    #[must_use]
    pub fn machine(&self) -> &str {
        &self.machine
    }

    /// `contour/<machine>/setpoints`, the publish-subscribe service.
    #[must_use]
    pub fn setpoints(&self) -> &ServiceName {
        &self.setpoints
    }

    /// `contour/<machine>/wake`, the event service.
    #[must_use]
    pub fn wake(&self) -> &ServiceName {
        &self.wake
    }

    /// `contour/<machine>/io`, the publish-subscribe service of I/O events.
    #[must_use]
    pub fn io(&self) -> &ServiceName {
        &self.io
    }

    /// The I/O service's name for an error value (no allocation).
    pub(crate) fn io_label(&self) -> Arc<str> {
        Arc::clone(&self.io_label)
    }

    /// The setpoint service's name for an error value (no allocation).
    pub(crate) fn setpoints_label(&self) -> Arc<str> {
        Arc::clone(&self.setpoints_label)
    }

    /// The wake service's name for an error value (no allocation).
    pub(crate) fn wake_label(&self) -> Arc<str> {
        Arc::clone(&self.wake_label)
    }

    /// The iceoryx2 node name used by one side (`role` is `publisher` or `subscriber`).
    pub(crate) fn node_name(&self, role: &str) -> String {
        format!("{SERVICE_PREFIX}/{}/{role}", self.machine)
    }
}

fn invalid(machine: &str, reason: &'static str) -> IpcError {
    IpcError::InvalidMachineName {
        machine: machine.to_owned(),
        reason,
    }
}

fn validate_machine(machine: &str) -> Result<(), IpcError> {
    if machine.is_empty() {
        return Err(invalid(machine, "the machine name is empty"));
    }
    if machine.len() > MAX_MACHINE_NAME_LEN {
        return Err(invalid(
            machine,
            "the machine name is longer than 100 bytes (MAX_MACHINE_NAME_LEN)",
        ));
    }
    if machine.contains('/') {
        return Err(invalid(
            machine,
            "the machine name contains '/', which separates the levels of a service name",
        ));
    }
    if !machine.bytes().all(|b| (0x20..0x7f).contains(&b)) {
        return Err(invalid(
            machine,
            "the machine name contains a character that is not printable ASCII \
             (iceoryx2 names are ASCII only)",
        ));
    }
    if machine.starts_with(' ') || machine.ends_with(' ') {
        return Err(invalid(
            machine,
            "the machine name starts or ends with a space",
        ));
    }
    Ok(())
}

fn service_name(machine: &str, leaf: &str) -> Result<ServiceName, IpcError> {
    let full = format!("{SERVICE_PREFIX}/{machine}/{leaf}");
    ServiceName::new(&full).map_err(|e| {
        invalid(
            machine,
            match e {
                ServiceNameError::ExceedsMaximumLength => {
                    "iceoryx2 rejects the service name as too long"
                }
                ServiceNameError::InvalidContent => "iceoryx2 rejects the service name",
            },
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_carry_the_machine() {
        let n = ServiceNames::new("mill-3").unwrap();
        assert_eq!(n.machine(), "mill-3");
        assert_eq!(n.setpoints().as_str(), "contour/mill-3/setpoints");
        assert_eq!(n.wake().as_str(), "contour/mill-3/wake");
        assert_eq!(n.io().as_str(), "contour/mill-3/io");
        assert_eq!(n.node_name("publisher"), "contour/mill-3/publisher");
        assert!(ServiceNames::new("Haas VF-2 (bay 4)").is_ok());
    }

    #[test]
    fn longest_name_fits_iceoryx2() {
        let m = "m".repeat(MAX_MACHINE_NAME_LEN);
        let n = ServiceNames::new(&m).unwrap();
        assert!(iceoryx2::prelude::NodeName::new(&n.node_name("subscriber")).is_ok());
    }

    #[test]
    fn bad_names_are_rejected_with_a_reason() {
        let long = "x".repeat(MAX_MACHINE_NAME_LEN + 1);
        for (bad, needle) in [
            ("", "empty"),
            ("a/b", "'/'"),
            ("m\u{e4}hle", "ASCII"),
            ("tab\there", "ASCII"),
            ("nul\0", "ASCII"),
            (" lead", "space"),
            ("trail ", "space"),
            (long.as_str(), "longer"),
        ] {
            let err = ServiceNames::new(bad).unwrap_err();
            let text = err.to_string();
            assert!(
                matches!(err, IpcError::InvalidMachineName { .. }),
                "{bad:?}: {err:?}"
            );
            assert!(text.contains(needle), "{bad:?}: {text}");
        }
    }
}
