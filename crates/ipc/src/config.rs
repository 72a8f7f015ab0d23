//! Transport settings shared by both sides.

/// Default number of setpoints a subscriber buffers: about 4 s at a 125 µs period, so an
/// axis process starved by a loaded machine for a few seconds loses nothing.
pub const DEFAULT_BUFFER_SIZE: usize = 32_768;

/// Default maximum number of subscribers per machine (axis process plus monitors).
pub const DEFAULT_MAX_SUBSCRIBERS: usize = 4;

/// Settings of the setpoint transport.
///
/// The service-wide fields ([`buffer_size`](Self::buffer_size),
/// [`history_size`](Self::history_size), [`max_subscribers`](Self::max_subscribers)) become
/// the service's properties when the first side creates it; the other side must then ask for
/// no more than that, so give both processes the same `IpcConfig` (iceoryx2 treats the
/// settings of an existing service as the upper limits a newcomer may request).
#[derive(Debug, Clone)]
pub struct IpcConfig {
    /// How many setpoints each subscriber buffers (`subscriber_max_buffer_size` of the
    /// service, and the buffer of every subscriber). With safe overflow on, a subscriber that
    /// falls this far behind loses its oldest setpoints; the publisher never blocks. At
    /// least 1 (0 is taken as 1).
    pub buffer_size: usize,
    /// How many of the most recent setpoints a subscriber that connects late receives (on the
    /// publisher's next publish). 0 (the default) keeps that delivery work out of the
    /// real-time loop; connect the consumer before streaming starts instead.
    pub history_size: usize,
    /// Maximum number of subscribers (and wake-up listeners) per machine; at least 1.
    pub max_subscribers: usize,
    /// Wake the consumer after every `notify_every`-th publish. 1 (the default) wakes after
    /// each setpoint for the lowest latency; a wake-up costs a system call (a few µs) only
    /// when the consumer has consumed the previous one. 0 disables the periodic wake-up. A
    /// setpoint whose flags differ from the previous one always wakes the consumer.
    pub notify_every: u32,
    /// The iceoryx2 configuration (root directory, shared-memory prefix, cleanup policy).
    /// Defaults to iceoryx2's built-in defaults without any config-file lookup; both
    /// processes must use the same root path and prefix.
    pub iceoryx2: iceoryx2::config::Config,
}

impl Default for IpcConfig {
    fn default() -> Self {
        Self {
            buffer_size: DEFAULT_BUFFER_SIZE,
            history_size: 0,
            max_subscribers: DEFAULT_MAX_SUBSCRIBERS,
            notify_every: 1,
            iceoryx2: iceoryx2::config::Config::default(),
        }
    }
}
