//! iceoryx2 shared-memory transport of interpolated setpoints, from the real-time
//! interpolator process to a separate axis-consumer process.
//!
//! # Design
//!
//! Each machine has two iceoryx2 services, named after it by [`ServiceNames`]:
//!
//! * `contour/<machine>/setpoints`, publish-subscribe, payload [`Setpoint`] (`#[repr(C)]`,
//!   168 bytes, type name `contour::Setpoint/v1`). One publisher at most, a few
//!   subscribers. **Safe overflow** is on: a subscriber buffers
//!   [`IpcConfig::buffer_size`] setpoints (32 768 by default, 4 s at 125 µs) and, when it falls further
//!   behind, loses the oldest, so the real-time publisher never blocks; the consumer sees the
//!   loss as a gap in `seq` ([`SetpointSubscriber::missed`]).
//! * `contour/<machine>/io`, publish-subscribe, payload [`IoEvent`] (48 bytes, type name
//!   `contour::IoEvent/v1`), with the setpoint service's settings: the I/O events (M62-M68,
//!   M100-M199), each published right after the setpoint it takes effect at and carrying
//!   its `seq`.
//! * `contour/<machine>/wake`, event: the publisher's notifier wakes the consumer after
//!   every [`IpcConfig::notify_every`]-th setpoint (and whenever the flags change); iceoryx2
//!   also emits events there when the publisher's notifier is created, dropped, or found
//!   dead, which [`SetpointSubscriber::wait`] reports as a [`Wakeup`].
//!
//! Both sides open the services with one shared builder (`open_or_create`), so either may
//! start first and their settings cannot drift apart; give both the same [`IpcConfig`].
//!
//! [`SetpointPublisher::publish`] loans a shared-memory sample, writes the setpoint and
//! sends it: no lock and no system call in the steady state except the wake-up, and no
//! allocation by this crate (iceoryx2 0.10 allocates one small `Rc` per loan internally, on
//! every one of its publish paths, `send_copy` included; the `contour` binary serves it on the
//! real-time thread from the lock-free pool of `contour_interp::rt_alloc`).
//! Errors returned on that path do not allocate either.
//!
//! # Dead peers
//!
//! iceoryx2 tracks each process's node with a file lock that the kernel releases when the
//! process dies, however it dies. A dead node's ports stay registered on the services until
//! some iceoryx2 process runs the dead-node cleanup, which removes them and their shared
//! memory. This crate runs it in [`SetpointPublisher::check_subscribers`],
//! [`SetpointSubscriber::check_publisher`] and [`PeerMonitor::check`] (and iceoryx2 runs it
//! whenever a node is created or a service opened, so a restart after a crash needs no
//! manual step). After it, the port counts are true and [`PeerState::Lost`] reports a
//! vanished peer; the subscriber also receives a `publisher_left` wake-up. The cleanup
//! costs about 150 µs, so the real-time loop reads only the cheap
//! [`SetpointPublisher::subscriber_state`] while a [`PeerMonitor`] in another thread cleans
//! up.
//!
//! The ports are `!Send`: create the publisher on the real-time thread itself.
//!
//! # Example
//!
//! ```no_run
//! use core::time::Duration;
//! use contour_ipc::{FLAG_END_OF_PROGRAM, IpcConfig, Setpoint, SetpointPublisher, SetpointSubscriber};
//!
//! # fn main() -> Result<(), contour_ipc::IpcError> {
//! let config = IpcConfig::default();
//! // Interpolator process:
//! let mut publisher = SetpointPublisher::new("mill-1", &config)?;
//! publisher.wait_for_subscribers(1, Duration::from_secs(5));
//! for k in 0..1000u64 {
//!     let flags = if k == 999 { FLAG_END_OF_PROGRAM } else { 0 };
//!     publisher.publish(&Setpoint { seq: k, t_ns: k * 125_000, flags, ..Setpoint::default() })?;
//! }
//!
//! // Axis process:
//! let mut subscriber = SetpointSubscriber::new("mill-1", &config)?;
//! loop {
//!     let wakeup = subscriber.wait(Duration::from_millis(10))?;
//!     while let Some(setpoint) = subscriber.try_receive()? {
//!         // drive the axes to setpoint.pos ...
//! #       let _ = setpoint;
//!     }
//!     if wakeup.is_timeout() && subscriber.check_publisher() == contour_ipc::PeerState::Lost {
//!         break; // the interpolator died or quit: stop the axes
//!     }
//! }
//! # Ok(())
//! # }
//! ```
#![forbid(unsafe_code)]

mod config;
mod error;
mod io_event;
mod monitor;
mod names;
mod publisher;
mod services;
mod setpoint;
mod subscriber;

pub use config::{DEFAULT_BUFFER_SIZE, DEFAULT_MAX_SUBSCRIBERS, IpcConfig};
pub use error::{IpcError, PortKind};
pub use io_event::{
    IO_ANALOG_OUT, IO_ANALOG_READ, IO_DIGITAL_OUT, IO_DIGITAL_WAIT, IO_USER_M, IoEvent,
};
pub use monitor::{PeerCounts, PeerMonitor, PeerState};
pub use names::{MAX_MACHINE_NAME_LEN, SERVICE_PREFIX, ServiceNames};
pub use publisher::SetpointPublisher;
pub use setpoint::{AXES, FLAG_END_OF_PROGRAM, FLAG_FAULT, FLAG_HOLD, Setpoint};
pub use subscriber::{SetpointSubscriber, Wakeup};

/// The iceoryx2 crate this transport is built on, for [`IpcConfig::iceoryx2`] and the
/// causes inside [`IpcError`].
pub use iceoryx2;
