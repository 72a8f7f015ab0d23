//! Bisection on a predicate that holds below a boundary and fails above it. The planner's
//! yes-or-no searches (a full safety check, whether a braking arrives safe, whether a time is
//! before a position is reached) use it; [`crate::root`]'s search needs a function's values
//! and visits other points, and the points visited decide the plan bit for bit.

/// When a bisection stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Until {
    /// After this many halvings.
    Steps(usize),
    /// Once the bracket is at most this wide.
    Width(f64),
}

/// Halves `[lo, hi]` at its midpoint until `until`, keeping `ok(lo)` (where tested) and not
/// `ok(hi)`: the final `(lo, hi)`.
pub(super) fn bisect(
    lo: f64,
    hi: f64,
    until: Until,
    mut ok: impl FnMut(f64) -> bool,
) -> (f64, f64) {
    let (mut lo, mut hi, mut halvings) = (lo, hi, 0);
    while match until {
        Until::Steps(n) => halvings < n,
        Until::Width(w) => hi - lo > w,
    } {
        let mid = 0.5 * (lo + hi);
        if ok(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
        halvings += 1;
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brackets_the_boundary_of_the_predicate() {
        let (lo, hi) = bisect(0.0, 1.0, Until::Steps(30), |x| x * x <= 0.5);
        assert!(lo * lo <= 0.5 && hi * hi > 0.5 && hi - lo <= 1.0 / (1u64 << 30) as f64);
        let (lo, hi) = bisect(-4.0, 4.0, Until::Width(1e-9), |x| x < 1.25);
        assert!(lo < 1.25 && hi >= 1.25 && hi - lo <= 1e-9, "{lo} {hi}");
    }

    #[test]
    fn tests_only_midpoints() {
        let mut seen = alloc::vec::Vec::new();
        bisect(0.0, 8.0, Until::Steps(3), |x| {
            seen.push(x);
            true
        });
        assert_eq!(seen, [4.0, 6.0, 7.0]);
    }
}
