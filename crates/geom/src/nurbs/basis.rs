//! B-spline basis functions on one knot span (the triangular scheme of
//! Piegl & Tiller, *The NURBS Book*, A2.2), with the lower-degree rows kept
//! for derivatives (which `eval` forms from derivative control points, the
//! book's eq. 3.8, instead of A2.3's coefficient table: same result, fewer
//! operations).
//!
//! The degree is a const generic so that every loop has a compile-time trip
//! count and is unrolled; buffers are fixed `[f64; 8]` arrays (degree ≤ 7).

/// Maximum supported degree.
pub const MAX_DEGREE: usize = 7;

/// Basis buffer: `N_{k-P+j, P}(u)` for `j = 0..=P`.
pub(crate) type Basis = [f64; MAX_DEGREE + 1];

/// Reciprocal knot differences of one span, for any degree up to 7 (a
/// fixed-size array, so indexing with constants needs no bounds checks).
pub(crate) type SpanInv = [f64; MAX_DEGREE * (MAX_DEGREE + 1) / 2];

/// Index of `1 / (U[k+m] - U[k+m-j])` (`1 <= m <= j <= P`) in a span's table.
#[inline(always)]
pub(crate) const fn idx(j: usize, m: usize) -> usize {
    j * (j - 1) / 2 + m - 1
}

/// Reciprocal knot differences `1 / (U[k+m] - U[k+m-j])` of span `k`: every
/// denominator the basis recurrences need. They depend only on the span, so
/// they are computed once when the curve is built and evaluation has no
/// divisions. All are finite for a non-empty span (`U[k] < U[k+1]`).
pub(crate) fn span_reciprocals(p: usize, knots: &[f64], k: usize) -> SpanInv {
    let mut out = [0.0; MAX_DEGREE * (MAX_DEGREE + 1) / 2];
    for j in 1..=p {
        for m in 1..=j {
            out[idx(j, m)] = 1.0 / (knots[k + m] - knots[k + m - j]);
        }
    }
    out
}

/// One step of the triangular scheme: degree `J - 1` functions in `n`
/// become degree `J` ones, each term split between two neighbours in
/// proportion to the distances to the knots (`left[i] = u - U[k+1-i]`,
/// `right[i] = U[k+i] - u`). `J` is a const so the loop is unrolled.
#[inline(always)]
fn raise<const J: usize>(n: &mut Basis, left: &Basis, right: &Basis, inv: &SpanInv) {
    let mut saved = 0.0;
    for r in 0..J {
        // right[r+1] + left[J-r] = U[k+r+1] - U[k+r+1-J].
        let t = n[r] * inv[idx(J, r + 1)];
        n[r] = saved + right[r + 1] * t;
        saved = left[J - r] * t;
    }
    n[J] = saved;
}

/// Runs the triangular scheme up to degree `P` on span `k` at `u`, calling
/// `visit(j, n)` with the degree-`j` functions `n[0..=j]` for every `j`.
#[inline(always)]
fn triangle<const P: usize>(
    knots: &[f64],
    inv: &SpanInv,
    k: usize,
    u: f64,
    mut visit: impl FnMut(usize, &Basis),
) {
    // Knots U[k+1-P ..= k+P]: kn[P - 1 + i] = U[k + i].
    let kn = &knots[k + 1 - P..=k + P];
    let mut left = [0.0; MAX_DEGREE + 1];
    let mut right = [0.0; MAX_DEGREE + 1];
    for j in 1..=P {
        left[j] = u - kn[P - j];
        right[j] = kn[P - 1 + j] - u;
    }
    let mut n = [0.0; MAX_DEGREE + 1];
    n[0] = 1.0;
    visit(0, &n);
    macro_rules! step {
        ($($j:literal)*) => {$(
            if P >= $j {
                raise::<$j>(&mut n, &left, &right, inv);
                visit($j, &n);
            }
        )*};
    }
    step!(1 2 3 4 5 6 7);
}

/// The `P + 1` non-zero basis functions on span `k` (`U[k] <= u < U[k+1]`,
/// with `U[k] < U[k+1]`) at `u`; `inv` is the span's reciprocal table.
/// (Positions use the power form; this is the tests' reference.)
#[cfg(test)]
#[inline(always)]
pub(crate) fn basis_funs<const P: usize>(knots: &[f64], inv: &SpanInv, k: usize, u: f64) -> Basis {
    let mut out = [0.0; MAX_DEGREE + 1];
    triangle::<P>(knots, inv, k, u, |j, n| {
        if j == P {
            out = *n;
        }
    });
    out
}

/// Basis functions of degrees `P`, `P - 1`, `P - 2`, `P - 3` on span `k` at
/// `u`: `levels[r][m] = N_{k-P+r+m, P-r}(u)`, `m = 0..=P-r` (levels with
/// `r > P` stay zero). Same recurrence as [`basis_funs`], keeping the last
/// four rows.
#[inline(always)]
pub(crate) fn basis_levels<const P: usize>(
    knots: &[f64],
    inv: &SpanInv,
    k: usize,
    u: f64,
) -> [Basis; 4] {
    let mut levels = [[0.0; MAX_DEGREE + 1]; 4];
    triangle::<P>(knots, inv, k, u, |j, n| {
        if j + 3 >= P {
            levels[P - j] = *n;
        }
    });
    levels
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check<const P: usize>(knots: &[f64], k: usize, u: f64) {
        let inv = span_reciprocals(P, knots, k);
        let n = basis_funs::<P>(knots, &inv, k, u);
        let levels = basis_levels::<P>(knots, &inv, k, u);
        assert_eq!(levels[0], n);
        for (r, level) in levels.iter().enumerate().take(P.min(3) + 1) {
            let sum: f64 = level[..=P - r].iter().sum();
            assert!(
                (sum - 1.0).abs() < 1e-14,
                "partition of unity, degree {}: {sum}",
                P - r
            );
            assert!(level[..=P - r].iter().all(|&x| x >= -1e-16), "non-negative");
            assert!(level[P - r + 1..].iter().all(|&x| x == 0.0));
        }
        // Direct Cox-de Boor definition as an independent check of degree P.
        for (m, &nm) in n.iter().enumerate().take(P + 1) {
            let i = k - P + m;
            let direct = cox_de_boor(knots, i, P, u, k);
            assert!((direct - nm).abs() < 1e-13, "N_{i},{P}: {direct} vs {nm}");
        }
    }

    /// Textbook recursive definition; the degree-0 function is 1 on span `k`.
    fn cox_de_boor(knots: &[f64], i: usize, p: usize, u: f64, k: usize) -> f64 {
        if p == 0 {
            return if i == k { 1.0 } else { 0.0 };
        }
        let mut v = 0.0;
        let d1 = knots[i + p] - knots[i];
        if d1 > 0.0 {
            v += (u - knots[i]) / d1 * cox_de_boor(knots, i, p - 1, u, k);
        }
        let d2 = knots[i + p + 1] - knots[i + 1];
        if d2 > 0.0 {
            v += (knots[i + p + 1] - u) / d2 * cox_de_boor(knots, i + 1, p - 1, u, k);
        }
        v
    }

    #[test]
    fn basis_partition_of_unity_and_definition() {
        let knots = [
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1, 0.35, 0.35, 0.6, 0.9, 1.0, 1.0, 1.0, 1.0,
            1.0, 1.0, 1.0, 1.0,
        ];
        for &(k, u) in &[
            (7usize, 0.0),
            (7, 0.05),
            (8, 0.2),
            (10, 0.5),
            (11, 0.7),
            (12, 0.95),
        ] {
            check::<1>(&knots, k, u);
            check::<2>(&knots, k, u);
            check::<3>(&knots, k, u);
            check::<5>(&knots, k, u);
            check::<7>(&knots, k, u);
        }
    }
}
