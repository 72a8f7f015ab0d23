//! Symmetric positive definite banded systems with point-valued right-hand sides, solved by
//! Cholesky factorisation in place: what the least-squares fit of a cubic B-spline gives
//! (every data point touches four neighbouring control points, so the normal matrix has
//! three bands below the diagonal).

use alloc::vec;
use alloc::vec::Vec;
use contour_geom::Point;

/// Bands below the diagonal.
pub(crate) const BANDS: usize = 3;

/// An `n × n` symmetric banded matrix, stored by rows as the diagonal and the [`BANDS`]
/// entries to its left, with one right-hand side point per row.
#[derive(Debug, Clone)]
pub(crate) struct BandedSystem {
    /// `rows[i][BANDS - d]` holds `A[i][i - d]` for `d` in `0..=BANDS`.
    rows: Vec<[f64; BANDS + 1]>,
    rhs: Vec<Point>,
}

impl BandedSystem {
    /// The zero system of `n` unknowns.
    pub(crate) fn new(n: usize) -> BandedSystem {
        BandedSystem {
            rows: vec![[0.0; BANDS + 1]; n],
            rhs: vec![[0.0; contour_geom::AXES]; n],
        }
    }

    /// Adds `value` to `A[i][j]` (and, by symmetry, `A[j][i]`); `|i - j|` at most [`BANDS`].
    pub(crate) fn add(&mut self, i: usize, j: usize, value: f64) {
        let (hi, lo) = if i >= j { (i, j) } else { (j, i) };
        debug_assert!(hi - lo <= BANDS, "outside the band");
        self.rows[hi][BANDS - (hi - lo)] += value;
    }

    /// Adds `weight · p` to the right-hand side of row `i`.
    pub(crate) fn add_rhs(&mut self, i: usize, weight: f64, p: &Point) {
        for (r, x) in self.rhs[i].iter_mut().zip(p) {
            *r += weight * x;
        }
    }

    /// The solution, `None` when the matrix is not numerically positive definite.
    pub(crate) fn solve(mut self) -> Option<Vec<Point>> {
        let n = self.rows.len();
        // Cholesky: A = L Lᵀ, L overwriting the lower bands.
        for i in 0..n {
            for d in (0..=BANDS).rev() {
                let Some(j) = i.checked_sub(d) else { continue };
                // L[i][j] = (A[i][j] - Σ_k L[i][k] L[j][k]) / L[j][j], k from max(i, j) - BANDS.
                let mut sum = self.rows[i][BANDS - d];
                let k0 = i.saturating_sub(BANDS);
                for k in k0..j {
                    sum -= self.rows[i][BANDS - (i - k)] * self.rows[j][BANDS - (j - k)];
                }
                if d == 0 {
                    if !(sum > 0.0 && sum.is_finite()) {
                        return None;
                    }
                    self.rows[i][BANDS] = libm::sqrt(sum);
                } else {
                    self.rows[i][BANDS - d] = sum / self.rows[j][BANDS];
                }
            }
        }
        // Forward: L y = b.
        for i in 0..n {
            for k in i.saturating_sub(BANDS)..i {
                let l = self.rows[i][BANDS - (i - k)];
                let yk = self.rhs[k];
                for (r, y) in self.rhs[i].iter_mut().zip(&yk) {
                    *r -= l * y;
                }
            }
            let diag = self.rows[i][BANDS];
            self.rhs[i].iter_mut().for_each(|r| *r /= diag);
        }
        // Backward: Lᵀ x = y.
        for i in (0..n).rev() {
            for k in i + 1..(i + BANDS + 1).min(n) {
                let l = self.rows[k][BANDS - (k - i)];
                let xk = self.rhs[k];
                for (r, x) in self.rhs[i].iter_mut().zip(&xk) {
                    *r -= l * x;
                }
            }
            let diag = self.rows[i][BANDS];
            self.rhs[i].iter_mut().for_each(|r| *r /= diag);
        }
        Some(self.rhs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pentadiagonal-plus system against its dense product: `A x` recovers `b`.
    #[test]
    fn solves_a_banded_system() {
        let n = 9;
        let entry = |i: usize, j: usize| -> f64 {
            let d = i.abs_diff(j);
            match d {
                0 => 10.0 + i as f64,
                1 => -2.0 + 0.1 * (i + j) as f64,
                2 => 0.5,
                3 => -0.25,
                _ => 0.0,
            }
        };
        let mut sys = BandedSystem::new(n);
        for i in 0..n {
            for j in i.saturating_sub(BANDS)..=i {
                sys.add(i, j, entry(i, j));
            }
        }
        let b: Vec<Point> = (0..n)
            .map(|i| core::array::from_fn(|a| (i * 7 + a * 3) as f64 % 5.0 - 2.0))
            .collect();
        for (i, p) in b.iter().enumerate() {
            sys.add_rhs(i, 1.0, p);
        }
        let x = sys.solve().expect("positive definite");
        for (i, bi) in b.iter().enumerate() {
            for (a, want) in bi.iter().enumerate() {
                let ax: f64 = (0..n).map(|j| entry(i, j) * x[j][a]).sum();
                assert!((ax - want).abs() < 1e-12, "row {i} axis {a}: {ax}");
            }
        }
    }

    #[test]
    fn an_indefinite_system_has_no_solution() {
        let mut sys = BandedSystem::new(2);
        sys.add(0, 0, 1.0);
        sys.add(1, 0, 2.0);
        sys.add(1, 1, 1.0);
        assert!(sys.solve().is_none());
    }
}
