//! The tangential acceleration and jerk budgets of an interval, and their split where the
//! curvature leaves little of either.
//!
//! At budget speed `c` the tangential jerk left, `min_i (J_i − |K'_i| c³ − 3 |K_i| c s̈)/|T_i|`,
//! shrinks as the tangential acceleration budget `s̈` grows. Where the largest `s̈` would leave
//! less than [`MIN_SHARE`] of the jerk floor, `s̈` is held down until the jerk keeps that share,
//! as long as `s̈` keeps [`MIN_SHARE`] of its own floor; only where no such split exists is the
//! ceiling lowered. The floors are the interval's budgets at rest: what its tangent leaves
//! of the axis limits with no curvature terms (`min_i A_i/|T_i|`, and the jerk alike).

use super::{Maxima, RESERVE};

/// Smallest share of the acceleration and jerk floors an interval keeps for speed changes;
/// tighter curves get a lower ceiling instead.
pub const MIN_SHARE: f64 = 0.25;

/// Tangential acceleration (mm/s²) and jerk (mm/s³) limits of an interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budgets {
    /// Tangential acceleration limit, mm/s².
    pub accel_mm_s2: f64,
    /// Tangential jerk limit, mm/s³.
    pub jerk_mm_s3: f64,
}

/// What an interval's budgets are computed from: its curvature maxima and the axis limits.
#[derive(Debug, Clone, Copy)]
pub(super) struct Shares<'a> {
    pub(super) mx: &'a Maxima,
    /// Acceleration limits per axis, mm/s².
    pub(super) acc: &'a [f64; 6],
    /// Jerk limits per axis (less what curvature steps nearby take), mm/s³.
    pub(super) jerk: &'a [f64; 6],
    /// True under SOFT (jerk-limited); under BRISK the jerk is the acceleration per period.
    pub(super) soft: bool,
    /// Interpolation period, s.
    pub(super) period_s: f64,
}

impl Shares<'_> {
    /// Largest tangential acceleration (mm/s²) the curvature leaves at path speed `v` (mm/s).
    fn accel(&self, v: f64) -> f64 {
        let mx = self.mx;
        let mut a = f64::INFINITY;
        for i in 0..6 {
            if mx.t[i] > 1e-12 {
                a = a.min((self.acc[i] - mx.k[i] * v * v) / mx.t[i]);
            }
            if self.soft && mx.k[i] > 0.0 && v > 0.0 {
                let left = (1.0 - RESERVE) * self.jerk[i] - mx.k3[i] * v * v * v;
                a = a.min(left / (3.0 * mx.k[i] * v));
            }
        }
        a
    }

    /// Tangential jerk (mm/s³) left at path speed `v` with tangential acceleration `a`.
    fn jerk_left(&self, v: f64, a: f64) -> f64 {
        if !self.soft {
            return a / self.period_s;
        }
        let mx = self.mx;
        let mut j = f64::INFINITY;
        for (i, &ji) in self.jerk.iter().enumerate() {
            if mx.t[i] > 1e-12 {
                let left = ji - mx.k3[i] * v * v * v - 3.0 * mx.k[i] * v * a;
                j = j.min(left / mx.t[i]);
            }
        }
        j
    }

    /// Largest tangential acceleration (mm/s²) that leaves tangential jerk `j_floor` (mm/s³)
    /// at path speed `v` (mm/s), under SOFT; negative infinity if none does.
    fn accel_for_jerk(&self, v: f64, j_floor: f64) -> f64 {
        let mx = self.mx;
        let mut a = f64::INFINITY;
        for (i, &ji) in self.jerk.iter().enumerate() {
            if mx.t[i] <= 1e-12 {
                continue;
            }
            let left = ji - mx.k3[i] * v * v * v - j_floor * mx.t[i];
            let per = 3.0 * mx.k[i] * v;
            if per > 0.0 {
                a = a.min(left / per);
            } else if left < 0.0 {
                return f64::NEG_INFINITY;
            }
        }
        a
    }

    /// The floors the shares are taken of: the budgets at rest (under BRISK the jerk floor is
    /// the acceleration per period).
    fn floors(&self) -> Budgets {
        let a = self.accel(0.0);
        Budgets {
            accel_mm_s2: a,
            jerk_mm_s3: self.jerk_left(0.0, a),
        }
    }

    /// The budgets at path speed `v` (mm/s): the largest acceleration, held down where that
    /// would leave the jerk less than its share; `None` if no acceleration keeps both shares.
    fn split(&self, v: f64, floors: &Budgets) -> Option<Budgets> {
        let a_floor = MIN_SHARE * floors.accel_mm_s2;
        let j_floor = MIN_SHARE * floors.jerk_mm_s3;
        let mut a = self.accel(v);
        let mut j = self.jerk_left(v, a);
        if j < j_floor && self.soft {
            a = a.min(self.accel_for_jerk(v, j_floor));
            j = self.jerk_left(v, a);
        }
        (a >= a_floor && j >= j_floor * (1.0 - 1e-9)).then_some(Budgets {
            accel_mm_s2: a,
            jerk_mm_s3: j,
        })
    }

    /// The budget speed (mm/s, at most `top`) and its budgets: `top` if a split keeps both
    /// shares there, else the fastest speed found (down to a quarter of `top`) where one does.
    pub(super) fn at_most(&self, top: f64) -> (f64, Budgets) {
        let floors = self.floors();
        if let Some(b) = self.split(top, &floors) {
            return (top, b);
        }
        // A slightly lower ceiling frees much more tangential acceleration and jerk.
        let (mut lo, mut hi) = (0.25 * top, top);
        for _ in 0..12 {
            let mid = 0.5 * (lo + hi);
            if self.split(mid, &floors).is_some() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let b = self.split(lo, &floors).unwrap_or_else(|| {
            let a = self.accel(lo);
            Budgets {
                accel_mm_s2: a,
                jerk_mm_s3: self.jerk_left(lo, a),
            }
        });
        (lo, b)
    }
}
