//! The tangential acceleration and jerk budgets of an interval, and their split where the
//! curvature leaves little of either.
//!
//! At budget speed `c` the tangential jerk left, `min_i (J_i − |K'_i| c³ − 3 |K_i| c s̈)/|T_i|`,
//! shrinks as the tangential acceleration budget `s̈` grows. Where the largest `s̈` would leave
//! less than [`MIN_SHARE`] of the jerk floor, `s̈` is held down until the jerk keeps that share,
//! as long as `s̈` keeps [`MIN_SHARE`] of its own floor, or at least `√(v · J_floor)`: the
//! acceleration that a speed change from rest to `v` reaches at the jerk floor (more buys no
//! speed change below `v` any time). Only where no such split exists is the ceiling lowered.
//! The floors are the interval's budgets at rest: what its tangent leaves of the axis limits
//! with no curvature terms (`min_i A_i/|T_i|`, and the jerk alike).
//!
//! [`Shares::fastest`] chooses by time instead: the budget speed and split with which a
//! rest-to-rest [`Run`] over a stretch at a feed takes least (closed-form S-curve), searched
//! over speeds down to a quarter of the top and, at each, over the acceleration.

use super::{Maxima, RESERVE};
use crate::scurve::{Kinematics, rest_to_rest};

/// Smallest share of the acceleration and jerk floors an interval keeps for speed changes;
/// tighter curves get a lower ceiling instead.
pub const MIN_SHARE: f64 = 0.25;

/// Smallest share of the floors [`Shares::fastest`] keeps: budgets far below those leave a
/// braking so long that the motion near them must slow down for it well before.
const FASTEST_MIN_SHARE: f64 = 0.1;
/// Budget speeds [`Shares::fastest`] scans, less one.
const SPEED_STEPS: usize = 12;
/// Golden-section steps of [`Shares::fastest`] after its scan.
const GOLDEN_STEPS: usize = 8;
/// Fractions `2^(−k/2)` of the largest acceleration [`Shares::fastest`] tries at each speed.
const SPLIT_FRACTIONS: usize = 9;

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

/// The run [`Shares::fastest`] times: a stretch from rest to rest at a feed.
#[derive(Debug, Clone, Copy)]
pub(super) struct Run {
    /// Programmed feed, mm/s (infinite for rapids).
    pub(super) feed_mm_s: f64,
    /// Length of the stretch, mm.
    pub(super) stretch_mm: f64,
}

impl Run {
    /// Time (s) of the run with ceiling `c` (mm/s) and budgets `b`.
    pub(super) fn time(&self, c: f64, b: &Budgets) -> f64 {
        let v = c.min(self.feed_mm_s);
        if !(v > 0.0 && b.accel_mm_s2 > 0.0 && b.jerk_mm_s3 > 0.0) {
            return f64::INFINITY;
        }
        let k = Kinematics {
            v_max: v,
            a_max: b.accel_mm_s2,
            j_max: b.jerk_mm_s3,
        };
        rest_to_rest(self.stretch_mm, &k).duration()
    }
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
    /// would leave the jerk less than its share; `None` if no acceleration keeps both shares
    /// (the acceleration's share at most `√(v · J_floor)`).
    fn split(&self, v: f64, floors: &Budgets) -> Option<Budgets> {
        let j_floor = MIN_SHARE * floors.jerk_mm_s3;
        let a_floor = (MIN_SHARE * floors.accel_mm_s2).min(libm::sqrt(v * floors.jerk_mm_s3));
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

    /// The split at speed `c` (mm/s) with which `run` takes least, and its time (s), among
    /// those that keep at least `least`: the largest acceleration, fractions of it, and per
    /// axis the acceleration `a` that makes `v/a + a/j(a)` least with the jerk
    /// `j(a) = J0 − βa` that axis leaves.
    fn fastest_split(&self, run: &Run, c: f64, least: &Budgets) -> (f64, Budgets) {
        let top_a = self.accel(c);
        let mut best = (
            f64::INFINITY,
            Budgets {
                accel_mm_s2: 0.0,
                jerk_mm_s3: 0.0,
            },
        );
        if top_a.is_nan() || top_a <= 0.0 {
            return best;
        }
        let v = c.min(run.feed_mm_s);
        let mx = self.mx;
        let per_axis = (0..6).filter(|&i| mx.t[i] > 1e-12).map(|i| {
            let j0 = (self.jerk[i] - mx.k3[i] * c * c * c) / mx.t[i];
            let beta = 3.0 * mx.k[i] * c / mx.t[i];
            j0 / (beta + libm::sqrt(j0.max(0.0) / v))
        });
        let fractions = (0..SPLIT_FRACTIONS).map(|k| top_a * libm::exp2(-0.5 * k as f64));
        for a in fractions.chain(per_axis) {
            if !(a >= least.accel_mm_s2 && a <= top_a) {
                continue;
            }
            let b = Budgets {
                accel_mm_s2: a,
                jerk_mm_s3: self.jerk_left(c, a),
            };
            if b.jerk_mm_s3 < least.jerk_mm_s3 {
                continue;
            }
            let t = run.time(c, &b);
            if t < best.0 {
                best = (t, b);
            }
        }
        best
    }

    /// The budget speed (mm/s, at most `top`) and budgets with which `run` takes least, down
    /// to a quarter of `top` (under SOFT): a scan, then a golden-section search in the best
    /// bracket.
    pub(super) fn fastest(&self, run: &Run, top: f64) -> (f64, Budgets) {
        let floors = self.floors();
        let least = Budgets {
            accel_mm_s2: FASTEST_MIN_SHARE * floors.accel_mm_s2,
            jerk_mm_s3: FASTEST_MIN_SHARE * floors.jerk_mm_s3,
        };
        let speed = |k: usize| top * (1.0 - 0.75 * k as f64 / SPEED_STEPS as f64);
        let mut best = (f64::INFINITY, top, floors);
        let mut best_k = 0;
        for k in 0..=SPEED_STEPS {
            let (t, b) = self.fastest_split(run, speed(k), &least);
            if t < best.0 {
                best = (t, speed(k), b);
                best_k = k;
            }
        }
        if !best.0.is_finite() {
            return self.at_most(top);
        }
        // Golden-section search between the neighbours of the best speed scanned.
        let (mut lo, mut hi) = (
            speed((best_k + 1).min(SPEED_STEPS)),
            speed(best_k.saturating_sub(1)),
        );
        let r = 0.5 * (libm::sqrt(5.0) - 1.0);
        let at = |c: f64, best: &mut (f64, f64, Budgets)| {
            let (t, b) = self.fastest_split(run, c, &least);
            if t < best.0 {
                *best = (t, c, b);
            }
            t
        };
        let (mut x1, mut x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
        let (mut f1, mut f2) = (at(x1, &mut best), at(x2, &mut best));
        for _ in 0..GOLDEN_STEPS {
            if f1 < f2 {
                hi = x2;
                (x2, f2) = (x1, f1);
                x1 = hi - r * (hi - lo);
                f1 = at(x1, &mut best);
            } else {
                lo = x1;
                (x1, f1) = (x2, f2);
                x2 = lo + r * (hi - lo);
                f2 = at(x2, &mut best);
            }
        }
        (best.1, best.2)
    }

    /// The budget speed `min(top, speed)` (mm/s) with at most the budgets `most` there;
    /// [`Shares::at_most`] if that leaves none.
    pub(super) fn guided(&self, top: f64, speed: f64, most: &Budgets) -> (f64, Budgets) {
        let c = top.min(speed);
        let a = most.accel_mm_s2.min(self.accel(c));
        let j = self.jerk_left(c, a);
        if a > 0.0 && j > 0.0 {
            let b = Budgets {
                accel_mm_s2: a,
                jerk_mm_s3: j,
            };
            (c, b)
        } else {
            self.at_most(top)
        }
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
