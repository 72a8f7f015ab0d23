//! Where setpoints go: the transport (iceoryx2 in `contour-ipc`) implements [`Sink`].

use alloc::vec::Vec;
use contour_plan::Sample;
use contour_plan::io::IoEvent;

/// Receives one setpoint per cycle, on the real-time thread.
///
/// Implementations must not allocate, free, lock or block; a transport that cannot deliver
/// counts the loss itself (the loop never waits for a sink).
pub trait Sink {
    /// Publishes the setpoint of cycle `k` with its flags ([`FLAG_END`](crate::FLAG_END),
    /// [`FLAG_STARVED`](crate::FLAG_STARVED), [`FLAG_LATE`](crate::FLAG_LATE)).
    fn publish(&mut self, k: u64, sample: &Sample, flags: u32);

    /// The I/O events that take effect at the setpoint of cycle `k` (called right after its
    /// [`Sink::publish`], only when there are some). The default drops them.
    fn publish_io(&mut self, k: u64, events: &[IoEvent]) {
        let _ = (k, events);
    }
}

impl<S: Sink + ?Sized> Sink for &mut S {
    #[inline]
    fn publish(&mut self, k: u64, sample: &Sample, flags: u32) {
        (**self).publish(k, sample, flags);
    }

    #[inline]
    fn publish_io(&mut self, k: u64, events: &[IoEvent]) {
        (**self).publish_io(k, events);
    }
}

/// One published setpoint, as recorded by [`VecSink`] and [`LastSink`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Published {
    /// Cycle index.
    pub k: u64,
    /// The setpoint.
    pub sample: Sample,
    /// Its flags.
    pub flags: u32,
}

/// A sink that keeps the last setpoint only, as a transport copies a setpoint out and
/// returns (benchmarks read it after the run, so the sampling cannot be optimised away).
#[derive(Debug, Clone, Copy, Default)]
pub struct LastSink {
    /// The last setpoint published (the default before the first).
    pub last: Published,
}

impl Sink for LastSink {
    #[inline]
    fn publish(&mut self, k: u64, sample: &Sample, flags: u32) {
        self.last = Published {
            k,
            sample: *sample,
            flags,
        };
    }
}

/// A sink recording into storage allocated up front: publishing never allocates. Setpoints
/// beyond the capacity are counted in [`VecSink::dropped`], not stored.
#[derive(Debug, Clone, Default)]
pub struct VecSink {
    records: Vec<Published>,
    dropped: u64,
}

impl VecSink {
    /// A sink with room for at least `capacity` setpoints.
    pub fn with_capacity(capacity: usize) -> VecSink {
        VecSink {
            records: Vec::with_capacity(capacity),
            dropped: 0,
        }
    }

    /// The recorded setpoints, in publishing order.
    pub fn records(&self) -> &[Published] {
        &self.records
    }

    /// The recorded setpoints, by value.
    pub fn into_records(self) -> Vec<Published> {
        self.records
    }

    /// Setpoints not recorded for lack of room.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// Forgets the records (keeping the storage) and the drop count.
    pub fn clear(&mut self) {
        self.records.clear();
        self.dropped = 0;
    }
}

impl Sink for VecSink {
    #[inline]
    fn publish(&mut self, k: u64, sample: &Sample, flags: u32) {
        if self.records.len() < self.records.capacity() {
            self.records.push(Published {
                k,
                sample: *sample,
                flags,
            });
        } else {
            self.dropped += 1;
        }
    }
}
