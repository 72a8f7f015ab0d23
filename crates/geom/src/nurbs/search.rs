//! Span search in (almost always) constant time: a bucket table over the
//! domain plus a few branch-free comparisons.
//!
//! With `f(u) = min(⌊(u - a) · scale⌋, M - 1)` (monotone in `u`, since the
//! rounded subtraction, multiplication and conversion all are), a span start
//! `s` with `f(s) < f(u)` is `< u` and one with `f(s) > f(u)` is `> u`. So
//! the span index, `#{i ≥ 1 : s_i ≤ u}`, is `first[f(u)]` (the number of
//! starts in lower buckets) plus the comparisons with the starts in bucket
//! `f(u)` only: exactly the result of a binary search, whatever the rounding.
//! `M` is chosen so that a bucket holds at most a few starts; the comparisons
//! run over a fixed count (padded with NaN), so no branch depends on `u`.

use alloc::vec::Vec;

/// Most starts per bucket for the branch-free count; denser clusters fall
/// back to a binary search inside the bucket.
const MAX_OCC: usize = 4;
/// Occupancy aimed at when choosing the bucket count.
const TARGET_OCC: usize = 2;

#[derive(Clone, Debug)]
pub(crate) struct SpanSearch {
    a: f64,
    scale: f64,
    /// Last bucket index, `M - 1`.
    last: usize,
    /// `first[j]`: number of starts `s_i` (`i ≥ 1`) in buckets below `j`,
    /// `j = 0..=M`.
    first: Vec<u32>,
    /// `s_1, s_2, ...` followed by `MAX_OCC` NaNs (comparing
    /// with starts of later buckets, or with NaN, adds nothing).
    cand: Vec<f64>,
    /// Largest number of starts in one bucket.
    occ: usize,
}

impl SpanSearch {
    /// `starts`: the start of every non-empty span, increasing, `starts[0]`
    /// the domain start; `b`: the domain end.
    pub(crate) fn new(starts: &[f64], b: f64) -> SpanSearch {
        let a = starts[0];
        let inner = &starts[1..];
        let n = starts.len();
        let mut m = 2 * n;
        loop {
            let s = SpanSearch::with_buckets(a, b, inner, m);
            if s.occ <= TARGET_OCC || m >= 64 * n {
                return s;
            }
            m *= 2;
        }
    }

    fn with_buckets(a: f64, b: f64, inner: &[f64], m: usize) -> SpanSearch {
        let scale = m as f64 / (b - a);
        let mut s = SpanSearch {
            a,
            scale,
            last: m - 1,
            first: alloc::vec![0; m + 1],
            cand: Vec::new(),
            occ: 0,
        };
        let mut count = alloc::vec![0usize; m];
        for &x in inner {
            count[s.bucket(x)] += 1;
        }
        let mut acc = 0;
        for (f, &n) in s.first.iter_mut().zip(&count) {
            *f = acc as u32;
            acc += n;
        }
        s.first[m] = acc as u32;
        s.occ = count.iter().copied().max().unwrap_or(0);
        s.cand = inner.to_vec();
        s.cand.extend(core::iter::repeat_n(f64::NAN, MAX_OCC));
        s
    }

    #[inline(always)]
    fn bucket(&self, u: f64) -> usize {
        // `as` saturates: negative and NaN give 0, +∞ gives usize::MAX.
        (((u - self.a) * self.scale) as usize).min(self.last)
    }

    /// Index of the span containing `u`: the number of span starts after the
    /// first that are `<= u` (0 below the domain or for NaN, the last span
    /// above it), the same as a binary search over the starts.
    #[inline(always)]
    pub(crate) fn find(&self, u: f64) -> usize {
        let j = self.bucket(u);
        let lo = self.first[j] as usize;
        if self.occ <= TARGET_OCC {
            let c = &self.cand[lo..lo + TARGET_OCC];
            lo + (c[0] <= u) as usize + (c[1] <= u) as usize
        } else if self.occ <= MAX_OCC {
            let c = &self.cand[lo..lo + MAX_OCC];
            lo + c.iter().map(|&x| (x <= u) as usize).sum::<usize>()
        } else {
            let hi = self.first[j + 1] as usize;
            lo + self.cand[lo..hi].partition_point(|&x| x <= u)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference(starts: &[f64], u: f64) -> usize {
        starts.partition_point(|&x| x <= u).saturating_sub(1)
    }

    #[test]
    fn same_as_binary_search() {
        let mut x: u64 = 0x2545_f491_4f6c_dd1d;
        let mut unit = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        for trial in 0..400 {
            let n = 1 + (unit() * 60.0) as usize;
            let a = (unit() - 0.5) * 10.0;
            let b = a + 1e-3 + unit() * 100.0;
            // Uniform, random, and clustered (exercises the fallbacks).
            let mut starts: Vec<f64> = (1..n)
                .map(|i| match trial % 3 {
                    0 => a + (b - a) * i as f64 / n as f64,
                    1 => a + (b - a) * unit(),
                    _ => a + (b - a) * (0.5 + 1e-9 * unit()),
                })
                .filter(|&s| s > a && s < b)
                .collect();
            starts.sort_by(f64::total_cmp);
            starts.dedup();
            starts.insert(0, a);
            let s = SpanSearch::new(&starts, b);
            let probe = |u: f64| assert_eq!(s.find(u), reference(&starts, u), "u = {u}");
            for &st in &starts {
                probe(st);
                probe(f64::from_bits(st.to_bits() + 1));
                probe(f64::from_bits(st.to_bits() - 1));
                probe(-f64::from_bits((-st).to_bits() + 1));
            }
            for _ in 0..200 {
                probe(a + (b - a) * (1.2 * unit() - 0.1));
            }
            for u in [a, b, a - 1.0, b + 1.0, f64::INFINITY, f64::NEG_INFINITY] {
                probe(u);
            }
            assert_eq!(s.find(f64::NAN), 0);
        }
    }
}
