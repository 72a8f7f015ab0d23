//! Jerk-limited braking from any state `(v0, a0)` to a lower speed `v1` with zero acceleration:
//! how far it takes at the least, and the profile that lands on a given distance exactly.
//!
//! The shortest braking first takes the acceleration from `a0` to a peak deceleration `−A_p`
//! (jerk `∓J`), holds it, then ramps it back to zero (jerk `+J`). With `A_p = A` the hold
//! lasts `τ₂ = (v0 − v1 + Δv₁ − A²/2J)/A`; when that is negative there is no hold and
//! `A_p = √(J (v0 − v1) + a0²/2)`. Landing on a longer distance uses a gentler `A_p`, found by
//! bisection (the distance falls monotonically as `A_p` grows).

/// A braking profile: up to three phases of constant jerk `(duration s, jerk mm/s³)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Brake {
    /// The phases in order; unused ones have zero duration.
    pub phases: [(f64, f64); 3],
}

/// The highest speed along a braking ([`Brake::peak`]) and where it is reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Distance from the braking's start, mm.
    pub distance_mm: f64,
    /// The speed there, mm/s.
    pub speed_mm_s: f64,
}

impl Brake {
    /// Distance covered from speed `v0`, acceleration `a0`, mm.
    pub fn distance(&self, v0: f64, a0: f64) -> f64 {
        let (mut s, mut v, mut a) = (0.0, v0, a0);
        for &(tau, j) in &self.phases {
            s += tau * (v + tau * (a / 2.0 + tau * j / 6.0));
            v += tau * (a + tau * j / 2.0);
            a += tau * j;
        }
        s
    }

    /// Speed (mm/s) once the braking from speed `v0` and acceleration `a0` has covered
    /// `d_mm` (0 past its end).
    pub fn speed_after(&self, v0: f64, a0: f64, d_mm: f64) -> f64 {
        let (mut left, mut v, mut a) = (d_mm, v0, a0);
        for &(tau, j) in &self.phases {
            let at = |t: f64| t * (v + t * (a / 2.0 + t * j / 6.0));
            if tau > 0.0 && at(tau) >= left {
                let (mut lo, mut hi) = (0.0, tau);
                for _ in 0..64 {
                    let mid = 0.5 * (lo + hi);
                    if at(mid) < left { lo = mid } else { hi = mid }
                }
                return v + hi * (a + hi * j / 2.0);
            }
            left -= at(tau);
            v += tau * (a + tau * j / 2.0);
            a += tau * j;
        }
        0.0
    }

    /// Where the speed peaks along the braking from speed `v0` (mm/s) and acceleration `a0`
    /// (mm/s²): where the acceleration first reaches zero (at the start when `a0 <= 0`: from
    /// there the speed only falls).
    pub fn peak(&self, v0: f64, a0: f64) -> Peak {
        let (mut s, mut v, mut a) = (0.0, v0, a0);
        for &(tau, j) in &self.phases {
            if a <= 0.0 {
                break;
            }
            let t = if j < 0.0 { tau.min(-a / j) } else { tau };
            s += t * (v + t * (a / 2.0 + t * j / 6.0));
            v += t * (a + t * j / 2.0);
            a += t * j;
        }
        Peak {
            distance_mm: s,
            speed_mm_s: v,
        }
    }

    /// Total duration, s.
    pub fn duration(&self) -> f64 {
        self.phases.iter().map(|p| p.0).sum()
    }

    /// Whether the braking from speed `v0` (mm/s) and acceleration `a0` (mm/s²) ends at speed
    /// `v1` (mm/s) with zero acceleration, up to rounding (1e-9 relative). A braking built
    /// where none is possible (the deceleration `−a0` ramped out at its jerk already takes the
    /// speed below `v1`) does not: its phases end elsewhere, below zero speed at worst.
    pub fn ends_at(&self, v0: f64, a0: f64, v1: f64) -> bool {
        let (mut v, mut a) = (v0, a0);
        for &(tau, j) in &self.phases {
            v += tau * (a + tau * j / 2.0);
            a += tau * j;
        }
        let scale = v0.max(1.0);
        (v - v1).abs() <= 1e-9 * scale && a.abs() <= 1e-9 * a0.abs().max(scale)
    }
}

/// Shortest distance (mm) in which speed `v0` with acceleration `a0` can be brought to at most
/// `v1` with zero acceleration under deceleration limit `a_max` and jerk limit `j_max`; 0 when
/// no braking is needed (the speed never exceeds `v1` while the acceleration is ramped to 0).
#[inline]
pub fn brake_distance(v0: f64, a0: f64, v1: f64, a_max: f64, j_max: f64) -> f64 {
    let reached = if a0 >= 0.0 {
        v0 + a0 * a0 / (2.0 * j_max) <= v1
    } else {
        v0 <= v1
    };
    if reached {
        0.0
    } else {
        braking_distance(v0, a0, v1, a_max, j_max)
    }
}

/// [`brake_distance`] when a braking is needed (kept out of line: most calls need none).
#[inline(never)]
fn braking_distance(v0: f64, a0: f64, v1: f64, a_max: f64, j_max: f64) -> f64 {
    if a0 < 0.0 && v0 - a0 * a0 / (2.0 * j_max) <= v1 {
        // The speed reaches v1 while the deceleration is being ramped out.
        let disc = (a0 * a0 - 2.0 * j_max * (v0 - v1)).max(0.0);
        let tau = (-a0 - libm::sqrt(disc)) / j_max;
        return tau * (v0 + tau * (a0 / 2.0 + tau * j_max / 6.0));
    }
    shortest(v0, a0, v1, a_max, j_max).distance(v0, a0)
}

/// Upper bound (mm) on [`brake_distance`] from speed `v0` (mm/s) and acceleration `a0`
/// (mm/s²) to any target speed, under deceleration limit `a_max` and jerk limit `j_max`.
///
/// The distance is not monotone in the target under a jerk limit: a braking to a higher
/// speed can take longer. With `a0 > 0` the braking first ramps the acceleration out
/// (distance `r`, reaching the top speed `V`), then brakes from `(V, 0)`, so the bound is
/// `r + max_c d(V, c)`. From rest acceleration the braking to `c` takes `(V + c) √((V − c)/J)`
/// without a hold of the deceleration (largest at `c = V/3`) and `(V² − c²)/2A + (V + c) A/2J`
/// with one (largest at `c = A²/2J`); the hold is reached for `V > 1.5 A²/J`. A negative `a0`
/// only shortens the braking. The bound is the exact maximum (to rounding, which a relative
/// 1e-12 covers) and about half of the peak speed times the full stop's duration.
pub fn longest_braking(v0: f64, a0: f64, a_max: f64, j_max: f64) -> f64 {
    let a_up = a0.max(0.0);
    let tau = a_up / j_max;
    let ramp_out = tau * (v0 + tau * (a_up / 2.0 - tau * j_max / 6.0));
    let top = v0 + a_up * tau / 2.0;
    let from_top = if top * j_max <= 1.5 * a_max * a_max {
        4.0 / 3.0 * top * libm::sqrt(2.0 * top / (3.0 * j_max))
    } else {
        let c = a_max * a_max / (2.0 * j_max);
        (top * top - c * c) / (2.0 * a_max) + (top + c) * a_max / (2.0 * j_max)
    };
    (ramp_out + from_top) * (1.0 + 1e-12) + 1e-12
}

/// The shortest braking from `(v0, a0)` to `v1` (only meaningful when braking is needed, see
/// [`brake_distance`]).
pub fn shortest(v0: f64, a0: f64, v1: f64, a_max: f64, j_max: f64) -> Brake {
    shortest_within(v0, a0, v1, a_max.max(-a0), j_max)
}

/// The shortest braking from `(v0, a0)` to `v1` whose deceleration is within `a_max` after
/// its first phase: one already beyond it (the budget of a stretch ahead) is brought back to
/// it at `j_max` first. The same as [`shortest`] where `-a0 <= a_max`.
pub fn shortest_within(v0: f64, a0: f64, v1: f64, a_max: f64, j_max: f64) -> Brake {
    let no_hold = libm::sqrt((j_max * (v0 - v1) + a0 * a0 / 2.0).max(0.0));
    with_peak(v0, a0, v1, a_max.min(no_hold).max(1e-300), j_max)
}

/// The shortest jerk-limited speed-up from `(v0, a0)` to `v1 > v0` with zero acceleration at
/// its end: the braking from `−v0` to `−v1` mirrored.
pub fn speed_up(v0: f64, a0: f64, v1: f64, a_max: f64, j_max: f64) -> Brake {
    let mut b = shortest(-v0, -a0, -v1, a_max, j_max);
    for phase in b.phases.iter_mut() {
        phase.1 = -phase.1;
    }
    b
}

/// The braking from `(v0, a0)` to `v1` with peak deceleration `peak` (> 0): ramp to `−peak`,
/// hold, ramp to zero.
fn with_peak(v0: f64, a0: f64, v1: f64, peak: f64, j_max: f64) -> Brake {
    let j1 = if a0 > -peak { -j_max } else { j_max };
    let tau1 = (a0 + peak).abs() / j_max;
    let dv1 = (a0 - peak) / 2.0 * tau1;
    let tau3 = peak / j_max;
    let tau2 = ((v0 + dv1 - peak * peak / (2.0 * j_max) - v1) / peak).max(0.0);
    Brake {
        phases: [(tau1, j1), (tau2, 0.0), (tau3, j_max)],
    }
}

/// How much longer than the distance asked the shortest braking may be and still land, mm:
/// a rounding error of the steps that followed a landing there. The position it leaves off
/// by is far below what the sampled jerk can see (1e-11 mm over a 125 µs period is
/// 15 mm/s³).
pub const LANDING_SLACK_MM: f64 = 1e-11;

/// The braking from `(v0, a0)` to `v1` that covers exactly `distance_mm` (up to
/// [`LANDING_SLACK_MM`]), with the gentlest sufficient deceleration; `None` when even the
/// shortest braking needs more distance (or no braking is needed: then there is nothing to
/// land).
pub fn landing(
    v0: f64,
    a0: f64,
    v1: f64,
    distance_mm: f64,
    a_max: f64,
    j_max: f64,
) -> Option<Brake> {
    let need = v0 + if a0 >= 0.0 { 1.0 } else { -1.0 } * a0 * a0 / (2.0 * j_max);
    if need <= v1 {
        return None;
    }
    let fastest = shortest(v0, a0, v1, a_max, j_max);
    let shortest_mm = fastest.distance(v0, a0);
    if shortest_mm > distance_mm + LANDING_SLACK_MM {
        return None;
    }
    if shortest_mm >= distance_mm {
        // Following a landing leaves the shortest braking a rounding error long.
        return Some(fastest);
    }
    let hi0 = a_max
        .max(-a0)
        .min(libm::sqrt((j_max * (v0 - v1) + a0 * a0 / 2.0).max(0.0)));
    let (mut lo, mut hi) = (0.0, hi0);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if mid <= 0.0 || mid == lo || mid == hi {
            break;
        }
        if with_peak(v0, a0, v1, mid, j_max).distance(v0, a0) > distance_mm {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let b = with_peak(v0, a0, v1, hi, j_max);
    // Only a braking that really ends at v1 with zero acceleration will do.
    let (mut v, mut a) = (v0, a0);
    for &(tau, j) in &b.phases {
        v += tau * (a + tau * j / 2.0);
        a += tau * j;
    }
    let consistent = (v - v1).abs() <= 1e-9 * v0.max(1.0) && a.abs() <= 1e-9 * a_max.max(1.0);
    consistent.then_some(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn end_state(b: &Brake, v0: f64, a0: f64) -> (f64, f64) {
        let (mut v, mut a) = (v0, a0);
        for &(tau, j) in &b.phases {
            v += tau * (a + tau * j / 2.0);
            a += tau * j;
        }
        (v, a)
    }

    #[test]
    fn longest_braking_bounds_every_target_and_is_reached() {
        // A fixed pseudo-random set of states, budgets and targets, with slow speeds and
        // decelerations beyond the budget among them.
        let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut closest: f64 = 0.0;
        for n in 0..200_000 {
            let v0 = next() * if n % 3 == 0 { 3.0 } else { 300.0 };
            let a_max = 100.0 + next() * 6000.0;
            let j_max = 1000.0 + next() * 200_000.0;
            let a0 = (next() * 2.0 - 1.0) * 1.3 * a_max;
            let a0 = a0.min(a_max);
            let bound = longest_braking(v0, a0, a_max, j_max);
            for k in 0..=8 {
                let d = brake_distance(v0, a0, v0 * k as f64 / 8.0, a_max, j_max);
                assert!(
                    d <= bound,
                    "{v0} {a0} {a_max} {j_max} target {k}/8: {d} > {bound}"
                );
                closest = closest.max(d / bound);
            }
        }
        // The bound is the maximum, not a loose cover.
        assert!(closest > 0.999, "{closest}");
    }

    #[test]
    fn rest_stop_from_cruise_matches_closed_form() {
        // 300 mm/s to rest, A 5000, J 1e5: the hold is reached (300 > A²/J = 250).
        let b = shortest(300.0, 0.0, 0.0, 5000.0, 1e5);
        let (v, a) = end_state(&b, 300.0, 0.0);
        assert!(v.abs() < 1e-9 && a.abs() < 1e-9, "{v} {a}");
        // Closed form: T = v/A + A/J, distance = v T / 2.
        let t = 300.0 / 5000.0 + 5000.0 / 1e5;
        assert!((b.duration() - t).abs() < 1e-12);
        assert!((brake_distance(300.0, 0.0, 0.0, 5000.0, 1e5) - 150.0 * t).abs() < 1e-9);
    }

    #[test]
    fn braking_from_positive_acceleration_lands_at_rest() {
        for &(v0, a0) in &[
            (100.0, 3000.0),
            (10.0, 4000.0),
            (400.0, -2000.0),
            (50.0, -5000.0),
        ] {
            let d = brake_distance(v0, a0, 0.0, 5000.0, 1e5);
            let b = shortest(v0, a0, 0.0, 5000.0, 1e5);
            let (v, a) = end_state(&b, v0, a0);
            if v0 - a0 * a0 / 2e5 > 0.0 || a0 >= 0.0 {
                assert!(v.abs() < 1e-9 && a.abs() < 1e-9, "{v0} {a0}: {v} {a}");
                assert!((d - b.distance(v0, a0)).abs() < 1e-12);
            }
            assert!(d >= 0.0);
        }
    }

    #[test]
    fn landing_covers_the_distance_exactly() {
        for &(v0, a0, extra) in &[
            (300.0, 0.0, 1.0),
            (200.0, 2000.0, 10.0),
            (100.0, -1000.0, 0.5),
        ] {
            let d = brake_distance(v0, a0, 0.0, 5000.0, 1e5) + extra;
            let b = landing(v0, a0, 0.0, d, 5000.0, 1e5).expect("feasible");
            assert!(
                (b.distance(v0, a0) - d).abs() < 1e-9,
                "{}",
                b.distance(v0, a0) - d
            );
            let (v, a) = end_state(&b, v0, a0);
            assert!(v.abs() < 1e-9 && a.abs() < 1e-9);
        }
        assert!(landing(300.0, 0.0, 0.0, 1.0, 5000.0, 1e5).is_none());
    }

    #[test]
    fn no_braking_needed_below_the_target() {
        assert_eq!(brake_distance(100.0, 0.0, 150.0, 5000.0, 1e5), 0.0);
        assert_eq!(brake_distance(100.0, -100.0, 150.0, 5000.0, 1e5), 0.0);
        // Ramping 3000 mm/s² out adds 45 mm/s: 100 + 45 > 140 needs braking.
        assert!(brake_distance(100.0, 3000.0, 140.0, 5000.0, 1e5) > 0.0);
    }

    /// A landing asked a rounding error shorter than the shortest braking (as following one
    /// leaves it) is that braking; anything shorter still is none.
    #[test]
    fn a_landing_a_rounding_error_short_is_the_shortest_braking() {
        let (v0, a0, a_max, j_max) = (42.8, -1197.0, 5000.0, 1e5);
        let fastest = shortest(v0, a0, 0.0, a_max, j_max);
        let d = fastest.distance(v0, a0);
        assert_eq!(landing(v0, a0, 0.0, d - 1e-13, a_max, j_max), Some(fastest));
        assert_eq!(landing(v0, a0, 0.0, d - 1e-9, a_max, j_max), None);
        let gentler = landing(v0, a0, 0.0, d + 0.01, a_max, j_max).unwrap();
        assert!((gentler.distance(v0, a0) - (d + 0.01)).abs() < 1e-9);
    }
}
