//! Jerk-limited S-curves against independent closed forms: rest-to-rest over all four regimes
//! (a_max reached or not, v_max reached or not), the Ruckig unit case, monotonicity in the
//! limits, speed changes, the reachable speed as the inverse of the speed-change distance,
//! and a property test over random limits.

use contour_plan::scurve::{Kinematics, Profile, State};
use contour_plan::{reachable_speed, rest_to_rest, speed_change, speed_change_distance};
use proptest::prelude::*;

const K1: Kinematics = Kinematics {
    v_max: 100.0,
    a_max: 1000.0,
    j_max: 1e5,
};
/// `v_max < a_max²/j_max`: a_max is never reached.
const K2: Kinematics = Kinematics {
    v_max: 5.0,
    a_max: 1000.0,
    j_max: 1e5,
};
const UNIT: Kinematics = Kinematics {
    v_max: 1.0,
    a_max: 1.0,
    j_max: 1.0,
};

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

/// Rest-to-rest duration, written independently of the crate (algorithms.md §4 form).
fn closed_form_duration(d: f64, k: &Kinematics) -> f64 {
    let (v, a, j) = (k.v_max, k.a_max, k.j_max);
    let d = d.abs();
    let (tj, ta) = if v * j >= a * a {
        (a / j, v / a - a / j)
    } else {
        ((v / j).sqrt(), 0.0)
    };
    let t_acc = 2.0 * tj + ta;
    if d >= v * t_acc {
        // Full 7-phase case when a_max is reached: d/v + v/a + a/j.
        t_acc + d / v
    } else if d >= 2.0 * a * a * a / (j * j) {
        let tj = a / j;
        let ta = (-3.0 * tj + (tj * tj + 4.0 * d / a).sqrt()) / 2.0;
        2.0 * (2.0 * tj + ta)
    } else {
        // Triangle: d = 2 J tj³, T = 4 tj.
        4.0 * (d / (2.0 * j)).cbrt()
    }
}

/// Sample times: a uniform grid of step `dt` (capped at `max_samples` points) plus every
/// phase boundary.
fn sample_times(p: &Profile, dt: f64, max_samples: usize) -> Vec<f64> {
    let t_end = p.duration();
    let n = ((t_end / dt).ceil() as usize).clamp(1, max_samples);
    let mut ts: Vec<f64> = (0..=n).map(|i| t_end * i as f64 / n as f64).collect();
    ts.extend_from_slice(p.phase_starts());
    ts
}

/// Peak |v|, |a| over the samples; panics if a limit is exceeded.
fn check_limits(p: &Profile, k: &Kinematics, dt: f64, max_samples: usize) -> (f64, f64) {
    let (mut vmax, mut amax) = (0.0f64, 0.0f64);
    for t in sample_times(p, dt, max_samples) {
        let st = p.state_at(t);
        assert!(
            st.v.abs() <= k.v_max * (1.0 + 1e-12),
            "v {} > {} at t {t}",
            st.v,
            k.v_max
        );
        assert!(
            st.a.abs() <= k.a_max * (1.0 + 1e-12),
            "a {} > {} at t {t}",
            st.a,
            k.a_max
        );
        assert!(st.j.abs() <= k.j_max, "j {} > {} at t {t}", st.j, k.j_max);
        vmax = vmax.max(st.v.abs());
        amax = amax.max(st.a.abs());
    }
    (vmax, amax)
}

/// s, v, a are continuous across every phase boundary: the states just before and just after
/// differ by no more than the limits allow over the gap.
fn check_continuity(p: &Profile, k: &Kinematics) {
    let t_end = p.duration();
    let eps = 1e-9 * t_end.max(1e-6);
    for &tb in p.phase_starts() {
        let (l, r) = (p.state_at(tb - eps), p.state_at(tb + eps));
        let gap = 2.0 * eps;
        // Besides a relative 1e-9, allow the rounding of evaluating the cubic at absolute time
        // t: a few ulps of (rate x t_end).
        let tol = |scale: f64, rate: f64| 1e-9 * scale.max(1.0) + 8.0 * f64::EPSILON * rate * t_end;
        assert!(
            (r.s - l.s).abs() <= gap * k.v_max + tol(l.s.abs(), k.v_max),
            "s jumps at {tb}: {l:?} {r:?}"
        );
        assert!(
            (r.v - l.v).abs() <= gap * k.a_max + tol(k.v_max, k.a_max),
            "v jumps at {tb}: {l:?} {r:?}"
        );
        assert!(
            (r.a - l.a).abs() <= gap * k.j_max + tol(k.a_max, k.j_max),
            "a jumps at {tb}: {l:?} {r:?}"
        );
    }
    // And the state at a boundary equals the previous phase's cubic at its full length.
    let phases = p.phases();
    let starts = p.phase_starts();
    for i in 1..phases.len() {
        let tau = phases[i - 1].duration;
        let s0 = p.state_at(starts[i - 1]);
        let j = phases[i - 1].jerk;
        let (s, v, a) = (
            s0.s + s0.v * tau + s0.a * tau * tau / 2.0 + j * tau * tau * tau / 6.0,
            s0.v + s0.a * tau + j * tau * tau / 2.0,
            s0.a + j * tau,
        );
        let b = p.state_at(starts[i]);
        assert!((b.s - s).abs() <= 1e-9 * s.abs().max(1.0), "{b:?} vs {s}");
        assert!((b.v - v).abs() <= 1e-9 * k.v_max.max(1.0), "{b:?} vs {v}");
        assert!((b.a - a).abs() <= 1e-9 * k.a_max.max(1.0), "{b:?} vs {a}");
    }
}

fn check_end_at_rest(p: &Profile, d: f64) {
    let e = p.end_state();
    assert!(
        (e.s - d).abs() <= 1e-9 * d.abs().max(1.0),
        "end s {} != {d}",
        e.s
    );
    assert!(e.v.abs() <= 1e-9, "end v {}", e.v);
    assert!(e.a.abs() <= 1e-9, "end a {}", e.a);
    let s0 = p.start_state();
    assert_eq!((s0.s, s0.v, s0.a), (0.0, 0.0, 0.0));
}

#[test]
fn rest_to_rest_covers_all_four_regimes() {
    // Regime boundaries of K1: a_max reached from 2A³/J² = 0.2 mm, v_max from
    // V(V/A + A/J) = 11 mm. K2: v_max reached from 2V sqrt(V/J) (a_max never).
    let k2_knee = 2.0 * K2.v_max * (K2.v_max / K2.j_max).sqrt();
    let table: &[(Kinematics, f64)] = &[
        (K1, 0.05),
        (K1, 0.2),
        (K1, 1.0),
        (K1, 10.9),
        (K1, 11.0),
        (K1, 50.0),
        (K1, -50.0),
        (K2, 0.01),
        (K2, k2_knee),
        (K2, 1.0),
        (UNIT, 1.0),
        (UNIT, 2.0),
        (UNIT, 7.0),
    ];
    let mut regimes = std::collections::BTreeSet::new();
    for &(k, d) in table {
        let p = rest_to_rest(d, &k);
        check_end_at_rest(&p, d);
        let t = closed_form_duration(d, &k);
        assert!(
            rel(p.duration(), t) <= 1e-12,
            "d {d} {k:?}: T {} vs {t}",
            p.duration()
        );
        assert!(p.phases().len() <= 7);
        let (vpk, apk) = check_limits(&p, &k, 1e-4, usize::MAX);
        check_continuity(&p, &k);
        let a_reached = apk >= k.a_max * (1.0 - 1e-9);
        let v_reached = vpk >= k.v_max * (1.0 - 1e-9);
        // Zero-jerk phases: one constant-acceleration phase per ramp when a_max is reached
        // (strictly), plus the cruise when v_max is.
        let zero_jerk = p.phases().iter().filter(|ph| ph.jerk == 0.0).count();
        assert!(zero_jerk <= 3, "{:?}", p.phases());
        if !a_reached && !v_reached {
            assert_eq!(p.phases().len(), 4, "{:?}", p.phases());
        }
        regimes.insert((a_reached, v_reached));
    }
    assert_eq!(regimes.len(), 4, "regimes covered: {regimes:?}");
}

#[test]
fn full_case_duration_is_d_over_v_plus_v_over_a_plus_a_over_j() {
    for d in [11.001, 12.5, 50.0, 1000.0] {
        let p = rest_to_rest(d, &K1);
        let t = d / K1.v_max + K1.v_max / K1.a_max + K1.a_max / K1.j_max;
        assert!(rel(p.duration(), t) <= 1e-12, "{} vs {t}", p.duration());
        assert_eq!(p.phases().len(), 7);
    }
}

#[test]
fn triangle_case_matches_closed_form_and_ruckig_unit_case() {
    // No a_max, no v_max: d = 2 J tj³ so T = 4 (d / (2J))^(1/3) = 2 (4 d / J)^(1/3).
    for d in [1e-6, 1e-3, 0.05, 0.19] {
        let p = rest_to_rest(d, &K1);
        let t = 2.0 * (4.0 * d / K1.j_max).cbrt();
        assert!(rel(p.duration(), t) <= 1e-12, "{} vs {t}", p.duration());
        assert_eq!(p.phases().len(), 4, "{:?}", p.phases());
    }
    // Ruckig 1 DoF 0 -> 1, v = a = j = 1: T = 2·4^(1/3) = 3.1748021039363987; at T/2
    // (s, v, a) = (0.5, 0.62996, 0).
    let p = rest_to_rest(1.0, &UNIT);
    assert!((p.duration() - 3.174_802_103_936_398_7).abs() <= 1e-12);
    let mid = p.state_at(p.duration() / 2.0);
    assert!((mid.s - 0.5).abs() <= 1e-12, "{mid:?}");
    assert!((mid.v - 0.629_960_524_947_436_6).abs() <= 1e-12, "{mid:?}");
    assert!(mid.a.abs() <= 1e-12, "{mid:?}");
}

#[test]
fn rest_to_rest_is_never_faster_than_relaxed_problems() {
    // Time-optimality sanity: dropping the jerk limit (trapezoid) or the v/a limits (pure
    // jerk bang-bang) can only make the motion faster.
    for k in [K1, K2, UNIT] {
        for i in 0..200 {
            let d = 1e-5 * 1.1f64.powi(i);
            let t = rest_to_rest(d, &k).duration();
            let (v, a, j) = (k.v_max, k.a_max, k.j_max);
            let t_va = if d >= v * v / a {
                d / v + v / a
            } else {
                2.0 * (d / a).sqrt()
            };
            let t_j = 4.0 * (d / (2.0 * j)).cbrt();
            assert!(t >= t_va * (1.0 - 1e-12), "d {d}: {t} < trapezoid {t_va}");
            assert!(t >= t_j * (1.0 - 1e-12), "d {d}: {t} < jerk-only {t_j}");
        }
    }
}

#[test]
fn higher_limits_are_never_slower() {
    for k in [K1, K2, UNIT] {
        let scaled = [
            Kinematics {
                v_max: k.v_max * 1.01,
                ..k
            },
            Kinematics {
                a_max: k.a_max * 1.01,
                ..k
            },
            Kinematics {
                j_max: k.j_max * 1.01,
                ..k
            },
        ];
        let mut strictly_faster = [false; 3];
        for i in 0..200 {
            let d = 1e-5 * 1.1f64.powi(i);
            let t = rest_to_rest(d, &k).duration();
            for (n, ks) in scaled.iter().enumerate() {
                let ts = rest_to_rest(d, ks).duration();
                assert!(ts <= t * (1.0 + 1e-12), "{ks:?} d {d}: {ts} > {t}");
                strictly_faster[n] |= ts < t * (1.0 - 1e-6);
            }
        }
        // Each limit binds somewhere on the grid (else the test would be vacuous)...
        // except a_max when V·J <= A² (K2, UNIT): it is never exceeded, so never binds.
        let a_binds = k.v_max * k.j_max > k.a_max * k.a_max;
        assert_eq!(strictly_faster, [true, a_binds, true], "{k:?}");
    }
}

#[test]
fn state_at_is_deterministic_and_extrapolates_outside() {
    let p = rest_to_rest(3.0, &K1);
    let t = 0.0123456;
    let a: State = p.state_at(t);
    for _ in 0..3 {
        p.state_at(0.05);
        assert_eq!(p.state_at(t), a);
    }
    let e = p.end_state();
    let after = p.state_at(p.duration() + 1.0);
    assert_eq!(after.j, 0.0);
    assert!((after.s - e.s).abs() <= 1e-9 && after.v.abs() <= 1e-9);
    let before = p.state_at(-1.0);
    assert_eq!((before.s, before.v, before.a), (0.0, 0.0, 0.0));
    let z = rest_to_rest(0.0, &K1);
    assert_eq!(z.duration(), 0.0);
    assert_eq!(z.end_state(), State::default());
}

#[test]
fn speed_change_reaches_v1_over_its_distance() {
    // K1 knee: a_max reached when |dv| > A²/J = 10 mm/s.
    let cases = [
        (0.0, 5.0, 2),
        (0.0, 10.0, 2),
        (0.0, 80.0, 3),
        (80.0, 0.0, 3),
        (30.0, 35.0, 2),
        (100.0, 20.0, 3),
        (40.0, 30.0, 2),
        (7.0, 7.0, 0),
    ];
    for (v0, v1, n) in cases {
        let p = speed_change(v0, v1, &K1);
        assert_eq!(p.phases().len(), n, "{v0}->{v1}: {:?}", p.phases());
        let e = p.end_state();
        assert!(
            (e.v - v1).abs() <= 1e-12 * v0.max(v1).max(1.0),
            "{v0}->{v1}: {e:?}"
        );
        assert!(e.a.abs() <= 1e-9, "{v0}->{v1}: {e:?}");
        let d = speed_change_distance(v0, v1, &K1);
        assert!(rel(e.s, d) <= 1e-12, "{v0}->{v1}: s {} vs {d}", e.s);
        let dv = (v1 - v0).abs();
        let t = if dv <= K1.a_max * K1.a_max / K1.j_max {
            2.0 * (dv / K1.j_max).sqrt()
        } else {
            dv / K1.a_max + K1.a_max / K1.j_max
        };
        assert!(rel(p.duration(), t) <= 1e-12);
        check_limits(&p, &K1, 1e-4, usize::MAX);
        check_continuity(&p, &K1);
        // Speed moves monotonically between v0 and v1.
        let (lo, hi) = (v0.min(v1), v0.max(v1));
        for ti in sample_times(&p, 1e-4, usize::MAX) {
            let v = p.state_at(ti).v;
            assert!(v >= lo - 1e-12 * hi.max(1.0) && v <= hi + 1e-12 * hi.max(1.0));
        }
    }
}

#[test]
fn reachable_speed_inverts_speed_change_distance() {
    for k in [K1, K2, UNIT] {
        for v0 in [0.0, 0.3, 3.0, 20.0, 60.0, 99.0] {
            if v0 >= k.v_max {
                assert_eq!(reachable_speed(v0, 1.0, &k), v0);
                continue;
            }
            let mut prev = v0;
            let mut saw_knee_sides = [false; 2];
            for i in 0..2000 {
                let l = 1e-7 * 1.01f64.powi(i);
                let v1 = reachable_speed(v0, l, &k);
                assert!(v1 >= prev, "not monotone: v0 {v0} L {l}: {v1} < {prev}");
                assert!(v1 >= v0 && v1 <= k.v_max, "{v1}");
                prev = v1;
                let d = speed_change_distance(v0, v1, &k);
                if v1 < k.v_max {
                    assert!(
                        inverse_ok(v0, v1, l, &k),
                        "{k:?} v0 {v0} L {l}: v1 {v1} covers {d}"
                    );
                    saw_knee_sides[usize::from(v1 - v0 > k.a_max * k.a_max / k.j_max)] = true;
                } else {
                    assert!(d <= l * (1.0 + 1e-12), "cap reached too early: {d} > {l}");
                }
            }
            assert_eq!(reachable_speed(v0, 0.0, &k), v0);
            assert!(
                saw_knee_sides[0],
                "{k:?} v0 {v0}: jerk-only branch untested"
            );
        }
    }
    // Dense monotonicity right across the knee (K1, v0 = 20: knee at dv = 10).
    let knee_l = speed_change_distance(20.0, 30.0, &K1);
    let mut prev = 0.0;
    for i in -1000..=1000 {
        let v1 = reachable_speed(20.0, knee_l * (1.0 + 1e-10 * f64::from(i)), &K1);
        assert!(v1 >= prev, "{i}: {v1} < {prev}");
        prev = v1;
    }
    assert!(rel(reachable_speed(20.0, knee_l, &K1), 30.0) <= 1e-12);
}

/// `v1` is `reachable_speed(v0, l)` below the cap: the distance it covers equals `l` to
/// 1e-9, or — when `v1 - v0` is so small against `v0` that one ulp of `v1` moves the
/// distance by more than that (`d ∝ sqrt(v1 - v0)`) — `l` is bracketed by the distances of
/// the f64 neighbours 4 ulps either side of `v1`.
fn inverse_ok(v0: f64, v1: f64, l: f64, k: &Kinematics) -> bool {
    let d = speed_change_distance(v0, v1, k);
    if rel(d, l) <= 1e-9 {
        return true;
    }
    if v1 - v0 > 1e-6 * v1 {
        return false;
    }
    let (mut lo, mut hi) = (v1, v1);
    for _ in 0..4 {
        lo = lo.next_down();
        hi = hi.next_up();
    }
    speed_change_distance(v0, lo.max(v0), k) <= l && l <= speed_change_distance(v0, hi, k)
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

fn kinematics() -> impl Strategy<Value = Kinematics> {
    (
        log_uniform(0.1, 1000.0),
        log_uniform(1.0, 1e5),
        log_uniform(10.0, 1e7),
    )
        .prop_map(|(v_max, a_max, j_max)| Kinematics {
            v_max,
            a_max,
            j_max,
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn random_rest_to_rest(k in kinematics(), d in log_uniform(1e-6, 1e3), neg in any::<bool>()) {
        let d = if neg { -d } else { d };
        let p = rest_to_rest(d, &k);
        check_end_at_rest(&p, d);
        let t = closed_form_duration(d, &k);
        prop_assert!(rel(p.duration(), t) <= 1e-9, "T {} vs {}", p.duration(), t);
        check_limits(&p, &k, 1e-4, 4000);
        check_continuity(&p, &k);
    }

    #[test]
    fn random_speed_change(k in kinematics(), f0 in 0.0..1.0f64, f1 in 0.0..1.0f64, l in log_uniform(1e-6, 1e3)) {
        let (v0, v1) = (f0 * k.v_max, f1 * k.v_max);
        let p = speed_change(v0, v1, &k);
        let e = p.end_state();
        prop_assert!((e.v - v1).abs() <= 1e-12 * k.v_max);
        prop_assert!(e.a.abs() <= 1e-9 * k.a_max.max(1.0));
        prop_assert!(rel(e.s, speed_change_distance(v0, v1, &k)) <= 1e-12);
        check_limits(&p, &k, 1e-4, 4000);
        check_continuity(&p, &k);
        let r = reachable_speed(v0, l, &k);
        let dr = speed_change_distance(v0, r, &k);
        if r < k.v_max {
            prop_assert!(inverse_ok(v0, r, l, &k), "v0 {} L {}: {} covers {}", v0, l, r, dr);
        } else {
            prop_assert!(dr <= l * (1.0 + 1e-12));
        }
        prop_assert!(reachable_speed(v0, l * 1.001, &k) >= r);
    }
}

/// Cases the property tests once shrank to (kept as fixed regressions; no regression file).
#[test]
fn former_proptest_failures() {
    let k = Kinematics {
        v_max: 0.112_960_177_266_597_3,
        a_max: 1.0,
        j_max: 551_942.666_199_449_4,
    };
    let d = 275.847_684_561_893_1;
    let p = rest_to_rest(d, &k);
    check_end_at_rest(&p, d);
    check_continuity(&p, &k);
    check_limits(&p, &k, 1e-4, 4000);
    let k = Kinematics {
        v_max: 1.0,
        a_max: 168.596_032_053_917_5,
        j_max: 10.000_000_000_000_002,
    };
    let d = 0.000_602_003_057_455_322_8;
    let p = rest_to_rest(d, &k);
    check_end_at_rest(&p, d);
    assert!(rel(p.duration(), closed_form_duration(d, &k)) <= 1e-12);
    check_continuity(&p, &k);
    check_limits(&p, &k, 1e-4, 4000);
    let k = Kinematics {
        v_max: 637.201_405_288_657_7,
        a_max: 1.0,
        j_max: 10.000_000_000_000_002,
    };
    let v0 = 0.282_823_444_861_636_1 * k.v_max;
    let l = 0.000_155_085_312_081_901_75;
    let r = reachable_speed(v0, l, &k);
    assert!(r < k.v_max && inverse_ok(v0, r, l, &k), "{r}");
}
