//! Fixed-size log-linear histograms of durations in nanoseconds.
//!
//! Values below 32 ns have a bucket each; above, every power of two `[2^e, 2^(e+1))` is split
//! into 32 equal buckets, so a bucket is at most 1/32 (3.1 %) of its values wide. The last
//! bucket also takes every value of 2^40 ns (18 minutes) and more; the exact maximum is kept
//! separately.
//! Recording is a few integer operations on a fixed array: no allocation, ever.
//! [`SharedHistogram`] is the same in atomics, for a histogram read while it is written.

#[cfg(target_has_atomic = "64")]
use core::sync::atomic::{AtomicU64, Ordering::Relaxed};

/// Bits of linear resolution inside each power of two.
const SUB_BITS: u32 = 5;
const SUB: u64 = 1 << SUB_BITS;
/// Values of `2^MAX_EXP` ns and more go to the last bucket.
const MAX_EXP: u32 = 40;

/// Number of buckets.
pub const BUCKETS: usize = ((MAX_EXP - SUB_BITS + 1) as usize) << SUB_BITS;

/// Bucket of value `v`.
#[inline]
fn index(v: u64) -> usize {
    if v < SUB {
        return v as usize;
    }
    let e = 63 - v.leading_zeros();
    if e >= MAX_EXP {
        return BUCKETS - 1;
    }
    let mantissa = v >> (e - SUB_BITS); // in [SUB, 2·SUB)
    (((e - SUB_BITS + 1) as usize) << SUB_BITS) + (mantissa - SUB) as usize
}

/// Largest value in bucket `i` (`u64::MAX` for the last one).
fn bucket_high(i: usize) -> u64 {
    if i == BUCKETS - 1 {
        return u64::MAX;
    }
    let block = (i >> SUB_BITS) as u32;
    let m = (i as u64) & (SUB - 1);
    if block == 0 {
        return i as u64;
    }
    let shift = block - 1;
    ((SUB + m) << shift) + (1u64 << shift) - 1
}

/// A histogram of nanosecond values.
#[derive(Clone)]
pub struct Histogram {
    counts: [u64; BUCKETS],
    count: u64,
    sum: u128,
    min: u64,
    max: u64,
}

impl core::fmt::Debug for Histogram {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Histogram")
            .field("summary", &self.summary())
            .finish()
    }
}

impl Default for Histogram {
    fn default() -> Histogram {
        Histogram::new()
    }
}

impl Histogram {
    /// An empty histogram.
    pub const fn new() -> Histogram {
        Histogram {
            counts: [0; BUCKETS],
            count: 0,
            sum: 0,
            min: u64::MAX,
            max: 0,
        }
    }

    /// Records one value (ns).
    #[inline]
    pub fn record(&mut self, ns: u64) {
        self.counts[index(ns)] += 1;
        self.count += 1;
        self.sum += u128::from(ns);
        self.min = self.min.min(ns);
        self.max = self.max.max(ns);
    }

    /// Empties the histogram.
    pub fn reset(&mut self) {
        *self = Histogram::new();
    }

    /// Number of values recorded.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Smallest value (0 when empty).
    pub fn min(&self) -> u64 {
        if self.count == 0 { 0 } else { self.min }
    }

    /// Largest value, exact (0 when empty).
    pub fn max(&self) -> u64 {
        self.max
    }

    /// Mean value (0 when empty).
    pub fn mean(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            self.sum as f64 / self.count as f64
        }
    }

    /// Number of values above `ns`, to the bucket: values in the bucket holding `ns` are not
    /// counted, so values less than 1/32 above `ns` may be missed.
    pub fn count_above(&self, ns: u64) -> u64 {
        self.counts[index(ns) + 1..].iter().sum()
    }

    /// The value at quantile `q` in `[0, 1]`: the upper edge of the bucket holding the
    /// `⌈q·n⌉`-th smallest value (at least the first), capped at the exact maximum. It
    /// overstates the true quantile by less than 1/32 of it; 0 when empty.
    pub fn quantile(&self, q: f64) -> u64 {
        if self.count == 0 {
            return 0;
        }
        let q = if q.is_nan() { 1.0 } else { q.clamp(0.0, 1.0) };
        let r = q * self.count as f64;
        let mut rank = r as u64;
        if (rank as f64) < r {
            rank += 1;
        }
        let rank = rank.clamp(1, self.count);
        let mut seen = 0;
        for (i, &c) in self.counts.iter().enumerate() {
            seen += c;
            if seen >= rank {
                return bucket_high(i).min(self.max);
            }
        }
        self.max
    }

    /// The usual percentiles.
    pub fn summary(&self) -> Summary {
        Summary {
            count: self.count,
            min_ns: self.min(),
            mean_ns: self.mean(),
            p50_ns: self.quantile(0.5),
            p99_ns: self.quantile(0.99),
            p99_9_ns: self.quantile(0.999),
            p99_99_ns: self.quantile(0.9999),
            max_ns: self.max,
        }
    }
}

/// Percentiles of a [`Histogram`], ns.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Summary {
    /// Number of values.
    pub count: u64,
    /// Smallest value.
    pub min_ns: u64,
    /// Mean.
    pub mean_ns: f64,
    /// Median.
    pub p50_ns: u64,
    /// 99th percentile.
    pub p99_ns: u64,
    /// 99.9th percentile.
    pub p99_9_ns: u64,
    /// 99.99th percentile.
    pub p99_99_ns: u64,
    /// Largest value (exact).
    pub max_ns: u64,
}

/// A [`Histogram`] that one thread records into while other threads read it (live
/// statistics of a running loop): the same buckets, in relaxed atomics.
///
/// Recording is a few relaxed loads and stores, no read-modify-write: there must be one
/// writer at a time. A reader's [`SharedHistogram::snapshot`] may catch a record half-way
/// (a bucket counted, the sum not yet), never a torn number.
#[cfg(target_has_atomic = "64")]
pub struct SharedHistogram {
    counts: [AtomicU64; BUCKETS],
    sum: AtomicU64,
    min: AtomicU64,
    max: AtomicU64,
}

#[cfg(target_has_atomic = "64")]
impl core::fmt::Debug for SharedHistogram {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("SharedHistogram")
            .field("summary", &self.snapshot().summary())
            .finish()
    }
}

#[cfg(target_has_atomic = "64")]
impl Default for SharedHistogram {
    fn default() -> SharedHistogram {
        SharedHistogram::new()
    }
}

#[cfg(target_has_atomic = "64")]
impl SharedHistogram {
    /// An empty histogram.
    pub const fn new() -> SharedHistogram {
        SharedHistogram {
            counts: [const { AtomicU64::new(0) }; BUCKETS],
            sum: AtomicU64::new(0),
            min: AtomicU64::new(u64::MAX),
            max: AtomicU64::new(0),
        }
    }

    /// Records one value (ns). The writer's side: one thread at a time.
    #[inline]
    pub fn record(&self, ns: u64) {
        let bump = |a: &AtomicU64, by: u64| a.store(a.load(Relaxed).wrapping_add(by), Relaxed);
        bump(&self.counts[index(ns)], 1);
        bump(&self.sum, ns);
        if ns < self.min.load(Relaxed) {
            self.min.store(ns, Relaxed);
        }
        if ns > self.max.load(Relaxed) {
            self.max.store(ns, Relaxed);
        }
    }

    /// Empties the histogram. The writer's side.
    pub fn reset(&self) {
        for c in &self.counts {
            c.store(0, Relaxed);
        }
        self.sum.store(0, Relaxed);
        self.min.store(u64::MAX, Relaxed);
        self.max.store(0, Relaxed);
    }

    /// A copy of the values recorded so far (any thread). Its count is the sum of the
    /// buckets read, so its quantiles are consistent with them.
    pub fn snapshot(&self) -> Histogram {
        let mut h = Histogram::new();
        for (to, from) in h.counts.iter_mut().zip(&self.counts) {
            *to = from.load(Relaxed);
            h.count += *to;
        }
        h.sum = u128::from(self.sum.load(Relaxed));
        h.min = self.min.load(Relaxed);
        h.max = self.max.load(Relaxed);
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buckets_are_contiguous_and_bounded() {
        let mut prev = 0;
        for i in 0..BUCKETS - 1 {
            let hi = bucket_high(i);
            assert_eq!(index(hi), i, "upper edge of bucket {i}");
            assert_eq!(index(hi + 1), i + 1, "value after bucket {i}");
            if i > 0 {
                assert_eq!(index(prev + 1), i);
                let width = hi - prev;
                assert!(
                    width * SUB <= hi.max(SUB),
                    "bucket {i} too wide: {width} at {hi}"
                );
            }
            prev = hi;
        }
        assert_eq!(index(u64::MAX), BUCKETS - 1);
        assert_eq!(index(1 << MAX_EXP), BUCKETS - 1);
        assert_eq!(index((1 << MAX_EXP) - 1), BUCKETS - 1);
    }

    #[test]
    fn quantiles_of_a_uniform_spread() {
        let mut h = Histogram::new();
        for v in 1..=100_000u64 {
            h.record(v);
        }
        let s = h.summary();
        assert_eq!(s.count, 100_000);
        assert_eq!(s.min_ns, 1);
        assert_eq!(s.max_ns, 100_000);
        for (q, got) in [(0.5, s.p50_ns), (0.99, s.p99_ns), (0.999, s.p99_9_ns)] {
            let exact = q * 100_000.0;
            assert!(got as f64 >= exact && (got as f64) <= exact * (1.0 + 1.0 / 32.0) + 1.0);
        }
        assert_eq!(s.p99_99_ns, h.quantile(0.9999));
        assert!((s.mean_ns - 50_000.5).abs() < 1e-9);
        assert_eq!(h.quantile(1.0), 100_000);
        assert_eq!(h.quantile(0.0), 1);
    }

    #[test]
    fn counts_above_a_value_to_the_bucket() {
        let mut h = Histogram::new();
        assert_eq!(h.count_above(0), 0);
        for v in [10, 2000, 2100, 2200, 50_000, u64::MAX] {
            h.record(v);
        }
        assert_eq!(h.count_above(5), 6);
        assert_eq!(h.count_above(10), 5);
        // 2000 lies in the bucket [1984, 2015], so 2000 itself is not above it.
        assert_eq!(h.count_above(2000), 4);
        assert_eq!(h.count_above(2150), 3);
        assert_eq!(h.count_above(49_000), 2);
        assert_eq!(h.count_above(u64::MAX), 0);
    }

    #[test]
    fn empty_and_single() {
        let mut h = Histogram::new();
        assert_eq!(h.summary(), Summary::default());
        h.record(123_456_789);
        let s = h.summary();
        assert_eq!(
            (s.min_ns, s.p50_ns, s.p99_99_ns, s.max_ns),
            (123_456_789, 123_456_789, 123_456_789, 123_456_789)
        );
        h.reset();
        assert_eq!(h.count(), 0);
    }

    #[test]
    fn a_shared_histogram_reads_as_the_plain_one() {
        let (mut plain, shared) = (Histogram::new(), SharedHistogram::new());
        for ns in [0, 7, 31, 32, 1000, 125_000, 3_000_000, u64::MAX / 4] {
            plain.record(ns);
            shared.record(ns);
        }
        assert_eq!(shared.snapshot().summary(), plain.summary());
        shared.reset();
        assert_eq!(shared.snapshot().summary(), Histogram::new().summary());
    }
}
