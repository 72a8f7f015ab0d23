//! The smoothing of dense CAM lines ([`contour_plan::compress`]) on the generated programs of
//! `contour_samples::cam`: a program whose coordinates are rounded as posts round them (3
//! decimals in mm, 4 in inch) plans as fast as its exact twin, within the machine's limits and
//! the tolerance, along a path without the rounding noise in its curvature.
//!
//! Every program is read and planned as `contour plan` / `contour simulate --verify` do it on
//! the built-in machine: the dialect's interpreter with the machine's settings (the defaults of
//! [`InterpConfig`]), [`Builder::for_machine`] with the machine's arc radius tolerance,
//! [`plan_all`] with its 1000-block window, samples at `t = k·T`, [`verify_executed`] with the
//! same bounds. (`contour plan` gives the same duration to the last bit, checked on a sample.)
//!
//! `cargo test -p contour-plan --test smoothing -- --nocapture` prints the figures; the
//! rounding ripple in the curvature is measured in `ripple.rs`.

mod cam;
mod common;

use cam::*;
use contour_gcode::command::Feed;
use contour_geom::Point;
use contour_plan::verify::verify_executed;
use contour_plan::{Path, Peak, blend};
use contour_samples::cam::{CamDialect, CamSpec, Family, cam_points_mm, cam_program};

/// Rule: on every family, in mm and inch, on the built-in and on a low-jerk machine, in the
/// LinuxCNC, Siemens and Fanuc dialects (each with its own smoothing selection), seeds 1 and
/// 2, the rounded program is smoothed and its planned duration is at most 1.03 times its
/// exact twin's. Control: with the smoothing off (`G64 P… Q0`), the rounded programs take
/// over 1.1 times as long, so the rule tests the smoothing.
#[test]
fn rounded_programs_plan_as_fast_as_their_exact_twins() {
    let mut cases = Vec::new();
    for family in Family::ALL {
        for inch in [false, true] {
            for machine in [builtin(), low_jerk()] {
                for dialect in [CamDialect::LinuxCnc, CamDialect::Siemens, CamDialect::Fanuc] {
                    for seed in 1..=2 {
                        let spec = CamSpec {
                            dialect,
                            ..in_units(spec(family, seed), inch)
                        };
                        cases.push(Case { spec, machine });
                    }
                }
            }
        }
    }
    let ratios = parallel(&cases, |c| {
        let rounded = plan(&c.spec, &c.machine);
        assert!(
            rounded.smoothing.curves_out > 0,
            "{}: not smoothed",
            c.name()
        );
        rounded.plan.duration_s / plan(&c.spec.twin(), &c.machine).plan.duration_s
    });
    eprintln!("program                                        rounded / exact duration");
    let mut slow = Vec::new();
    for (c, r) in cases.iter().zip(&ratios) {
        let row = format!("{}  {r:.4}", c.name());
        eprintln!("{row}");
        if *r > 1.03 {
            slow.push(row);
        }
    }
    eprintln!("worst {:.4}", ratios.iter().copied().fold(0.0, f64::max));
    assert!(slow.is_empty(), "over 1.03:\n{}", slow.join("\n"));

    let controls: Vec<Case> = Family::ALL
        .into_iter()
        .map(|family| Case {
            spec: spec(family, 1),
            machine: builtin(),
        })
        .collect();
    let unsmoothed = parallel(&controls, |c| {
        let text = cam_program(&c.spec).replace("G64 P0.01", "G64 P0.01 Q0");
        let off = plan_text(&text, c.spec.dialect, &c.machine);
        assert_eq!(off.smoothing.curves_out, 0);
        off.plan.duration_s / plan(&c.spec.twin(), &c.machine).plan.duration_s
    });
    for (c, r) in controls.iter().zip(&unsmoothed) {
        eprintln!("{}  {r:.4} without smoothing (G64 P0.01 Q0)", c.name());
        assert!(*r > 1.1, "{}: rounding no longer slows the plan", c.name());
    }
}

/// Rule: the rounded programs, sampled at the period and verified as `contour simulate
/// --verify` verifies them, keep v and a within 1 + 1e-6 of the axis limits and j within 1.01
/// under SOFT, every sample within the blend tolerance (+ 1e-6 mm) of the programmed path,
/// and end exactly (1e-9 mm) on the programmed end point: every family, on both machines, in
/// the three dialects, with tolerances of 0.003, 0.01 and 0.05 mm.
#[test]
fn smoothed_programs_keep_the_limits_and_the_tolerance() {
    let mut cases = Vec::new();
    for family in Family::ALL {
        for (inch, dialect, blend_tolerance_mm) in [
            (false, CamDialect::LinuxCnc, 0.01),
            (true, CamDialect::Siemens, 0.01),
            (false, CamDialect::Fanuc, 0.01),
            (true, CamDialect::LinuxCnc, 0.003),
            (false, CamDialect::Siemens, 0.05),
        ] {
            for machine in [builtin(), low_jerk()] {
                let spec = CamSpec {
                    dialect,
                    blend_tolerance_mm,
                    ..in_units(spec(family, 1), inch)
                };
                cases.push(Case { spec, machine });
            }
        }
    }
    let failures = parallel(&cases, |c| {
        let (m, period_s) = (&c.machine, c.machine.limits.period_s);
        let p = plan(&c.spec, m);
        let t = trace(&p, period_s);
        let r = verify_executed(
            &t.positions,
            &t.soft,
            period_s,
            &p.programmed,
            &m.limits.limits,
        );
        let tolerance = blend::max_tolerance(&p.programmed);
        let worst = |peaks: &[Peak; 6]| peaks.iter().map(|x| x.ratio).fold(0.0, f64::max);
        eprintln!(
            "{} tol {tolerance:.4}: v {:.4} a {:.4} j {:.4} deviation {:.5} end {:.0e} ({} lines into {} curves)",
            c.name(),
            worst(&r.velocity),
            worst(&r.acceleration),
            worst(&r.jerk),
            r.deviation_mm,
            r.end_error_mm,
            p.smoothing.lines_in,
            p.smoothing.curves_out,
        );
        assert!(p.smoothing.curves_out > 0, "{}: not smoothed", c.name());
        let verdict = r.within(1e-6, 1e-6, 0.01, tolerance + 1e-6, 1e-9);
        verdict.err().map(|v| format!("{}: {v:?}", c.name()))
    });
    let failures: Vec<String> = failures.into_iter().flatten().collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Share of the path run at the cutting feed (the largest programmed feed, not the plunge's)
/// that the trace covers at ≥ 95 % of that feed, by distance between samples.
fn share_at_feed(t: &Trace) -> f64 {
    let feed = |f: &Feed| match f {
        Feed::Velocity(v) => *v,
        _ => 0.0,
    };
    let cutting = t.feeds.iter().map(feed).fold(0.0, f64::max);
    let (mut at_feed, mut total) = (0.0, 0.0);
    for k in 1..t.positions.len() {
        if (feed(&t.feeds[k]) - cutting).abs() > 1e-9 * cutting {
            continue;
        }
        let (a, b) = (&t.positions[k - 1], &t.positions[k]);
        let step = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>();
        total += step.sqrt();
        if t.speeds_mm_s[k] >= 0.95 * cutting {
            at_feed += step.sqrt();
        }
    }
    at_feed / total
}

/// Rule: where the curvature lets the machine run at F, the rounded program does too: on
/// the constant-step program (1200 blocks, 60 mm) and the 3D curve at F3000 on the built-in
/// machine, whose exact twins run at ≥ 95 % of F over at least 90 % of the path at F
/// (checked; seeds 2 and 4 of the 3D curve do not, exact or rounded, and are left out), the
/// rounded programs run at ≥ 95 % of F over at least 90 % of it (by distance, from the
/// samples), and over no less than the exact twin's share minus 2 points.
#[test]
fn where_curvature_allows_the_feed_the_rounded_program_holds_it() {
    let mut cases = Vec::new();
    for (family, seeds, blocks_hint) in [
        (Family::ConstantStep, [1, 2], 1200),
        (Family::Curve3d, [1, 3], BLOCKS),
    ] {
        for seed in seeds {
            for inch in [false, true] {
                let s = in_units(spec(family, seed), inch);
                cases.push(CamSpec { blocks_hint, ..s });
            }
        }
    }
    let m = builtin();
    let share = |s: &CamSpec| share_at_feed(&trace(&plan(s, &m), m.limits.period_s));
    let shares = parallel(&cases, |s| [share(&s.twin()), share(s)]);
    let mut slow = Vec::new();
    for (s, [exact, rounded]) in cases.iter().zip(&shares) {
        let row = format!(
            "{:<13} {:<4} seed {}: at ≥ 95 % of F on {:.1} % of the path at F (exact twin {:.1} %)",
            s.family.name(),
            units(s),
            s.seed,
            100.0 * rounded,
            100.0 * exact
        );
        eprintln!("{row}");
        assert!(*exact >= 0.9, "the exact twin does not run at F: {row}");
        if *rounded < 0.9 || *rounded < exact - 0.02 {
            slow.push(row);
        }
    }
    assert!(slow.is_empty(), "{}", slow.join("\n"));
}

/// One pass of the raster's exact geometry: its Y and its polyline in XZ, by increasing X.
struct Pass {
    y_mm: f64,
    xz: Vec<[f64; 2]>,
}

/// The passes of a raster's exact points: the runs of three points or more at one Y (the
/// generator's passes run along X; the step-overs along Y join them).
fn raster_passes(points: &[[f64; 3]]) -> Vec<Pass> {
    let mut passes = Vec::new();
    let mut start = 0;
    for end in 1..=points.len() {
        if end < points.len() && (points[end][1] - points[start][1]).abs() <= 1e-9 {
            continue;
        }
        if end - start >= 3 {
            let mut xz: Vec<[f64; 2]> = points[start..end].iter().map(|p| [p[0], p[2]]).collect();
            xz.sort_by(|a, b| a[0].total_cmp(&b[0]));
            let y_mm = points[start][1];
            passes.push(Pass { y_mm, xz });
        }
        start = end;
    }
    passes
}

/// The value at `x` of the polyline `f` (points `[x, f(x)]` by increasing x).
fn interpolate(f: &[[f64; 2]], x: f64) -> f64 {
    let i = f.partition_point(|p| p[0] <= x).clamp(1, f.len() - 1);
    let (a, b) = (f[i - 1], f[i]);
    a[1] + (x - a[0]) / (b[0] - a[0]) * (b[1] - a[1])
}

/// The signed distance of `[x, z]` from the line of the polyline's segment at `x`.
fn normal_offset(polyline: &[[f64; 2]], x: f64, z: f64) -> f64 {
    let i = polyline
        .partition_point(|p| p[0] <= x)
        .clamp(1, polyline.len() - 1);
    let (a, b) = (polyline[i - 1], polyline[i]);
    let slope = (b[1] - a[1]) / (b[0] - a[0]);
    (z - interpolate(polyline, x)) / slope.hypot(1.0)
}

/// The executed path's deviation from one exact pass along it.
struct Profile {
    /// At each station, the signed distance from the pass's polyline, normal to it in XZ, mm.
    normal_mm: Vec<f64>,
    /// The largest distance from it (normal in XZ and across in Y), mm.
    max_mm: f64,
}

/// The executed path's deviation profile along each exact pass, at the X `stations`.
fn raster_profiles(executed: &Path, passes: &[Pass], stations: &[f64]) -> Vec<Profile> {
    let along = Along::new(executed);
    let step_mm = 0.01;
    let n = (along.length() / step_mm) as usize;
    let points: Vec<Point> = (0..=n).map(|k| along.point(k as f64 * step_mm)).collect();
    let half_stepover = 0.5 * (passes[1].y_mm - passes[0].y_mm).abs();
    let (first, last) = (stations[0] - 0.1, stations[stations.len() - 1] + 0.1);
    let profile = |pass: &Pass| {
        let mut on: Vec<&Point> = points
            .iter()
            .filter(|p| (p[1] - pass.y_mm).abs() < half_stepover && (first..=last).contains(&p[0]))
            .collect();
        on.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let xz: Vec<[f64; 2]> = on.iter().map(|p| [p[0], p[2]]).collect();
        let xy: Vec<[f64; 2]> = on.iter().map(|p| [p[0], p[1]]).collect();
        let mut profile = Profile {
            normal_mm: Vec::with_capacity(stations.len()),
            max_mm: 0.0,
        };
        for &x in stations {
            let normal = normal_offset(&pass.xz, x, interpolate(&xz, x));
            let across = interpolate(&xy, x) - pass.y_mm;
            profile.normal_mm.push(normal);
            profile.max_mm = profile.max_mm.max(normal.hypot(across));
        }
        profile
    };
    passes.iter().map(profile).collect()
}

/// The largest difference between neighbouring passes' profiles.
struct PassGap {
    mm: f64,
    /// The first of the two passes (0 = the first pass).
    pass: usize,
    x_mm: f64,
}

fn largest_pass_gap(profiles: &[Profile], stations: &[f64]) -> PassGap {
    let mut worst = PassGap {
        mm: 0.0,
        pass: 0,
        x_mm: 0.0,
    };
    for (pass, w) in profiles.windows(2).enumerate() {
        let pairs = w[0].normal_mm.iter().zip(&w[1].normal_mm);
        for ((a, b), &x_mm) in pairs.zip(stations) {
            if (a - b).abs() > worst.mm {
                worst = PassGap {
                    mm: (a - b).abs(),
                    pass,
                    x_mm,
                };
            }
        }
    }
    worst
}

/// Stations are this far inside the ends of a pass, mm.
const PASS_END_MARGIN_MM: f64 = 5.0;

/// Asserts the rule of [`neighbouring_raster_passes_get_consistent_fits`] on the rounded
/// rasters of `seeds`, mm and inch, on the built-in machine.
fn assert_consistent_passes(seeds: &[u64]) {
    let m = builtin();
    let mut failures = Vec::new();
    for &seed in seeds {
        for inch in [false, true] {
            let s = in_units(spec(Family::Raster, seed), inch);
            let passes = raster_passes(&cam_points_mm(&s));
            let width = passes[0].xz[passes[0].xz.len() - 1][0];
            let stations: Vec<f64> = (0..)
                .map(|j| PASS_END_MARGIN_MM + 0.1 * j as f64)
                .take_while(|&x| x <= width - PASS_END_MARGIN_MM)
                .collect();
            let p = plan(&s, &m);
            let band = band_mm(&p);
            let rounding = 3f64.sqrt() * 0.5 * 0.1f64.powi(s.decimals() as i32) * s.mm_per_unit();
            let profiles = raster_profiles(&p.executed, &passes, &stations);
            let gap = largest_pass_gap(&profiles, &stations);
            let deviation = profiles.iter().map(|p| p.max_mm).fold(0.0, f64::max);
            let row = format!(
                "raster {:<4} seed {seed}: {} passes {:.2} mm apart; largest |d_k − d_k+1| {:.5} mm (passes {} and {} at x {:.1}), bound {:.5}; largest deviation {deviation:.5} mm, bound {:.5}",
                units(&s),
                passes.len(),
                passes[1].y_mm - passes[0].y_mm,
                gap.mm,
                gap.pass,
                gap.pass + 1,
                gap.x_mm,
                0.5 * band,
                band + rounding,
            );
            eprintln!("{row}");
            if gap.mm > 0.5 * band || deviation > band + rounding {
                failures.push(row);
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Rule: neighbouring raster passes, alike in shape (0.25-1 mm apart on a surface that changes
/// over 30-80 mm in Y), get alike fits. Along each pass of a rounded raster, the executed
/// path's deviation `d_k(x)` from the exact geometry (the exact points of the pass as a
/// polyline, the distance normal to it in XZ) at X stations every 0.1 mm differs from the
/// next pass's by at most half the band, and stays within the band plus the rounding (√3 ·
/// half a unit of the last decimal).
///
/// The bound: two good fits of alike passes differ by the chord sags of their own vertices
/// (each within the 0.002 mm chord tolerance) and what is left of the rounding noise: the
/// measured differences are 0.0024-0.0037 mm (seeds 2, 3, 5, 6, 7); half the band (0.005 mm)
/// leaves room for them, and a fit that uses the band differently on one pass (+0.005 mm
/// where the next has −0.008 mm) breaks it. Stations start 5 mm inside the pass ends: a run's
/// first and last 2-3 mm leave along their straight ends.
///
/// Seeds 1 to 4: 1 and 4 have steep bumps, where the fit needs shorter spans than its first
/// 2 mm (alike on every pass, since the spans are shortened all along a pass).
#[test]
fn neighbouring_raster_passes_get_consistent_fits() {
    assert_consistent_passes(&[1, 2, 3, 4]);
}

/// Rule: where a run's spline cannot keep the band whole, its two halves meet with continuous
/// tangent and curvature, not at a corner. The cornered lobes in inch of seed 6 have such a
/// run from 25.2 to 31.7 mm (no programmed junction there turns more than 3.5°); its halves
/// used to meet at a blend between straight ends whose curvature reached 0.52/mm, where the
/// lobe's own is 0.23/mm and the whole program's peak 0.32/mm. The executed curvature there
/// now stays below 0.35/mm.
#[test]
fn the_halves_of_a_run_that_does_not_fit_whole_meet_without_a_corner() {
    let s = in_units(spec(Family::Cornered, 6), true);
    let p = plan(&s, &builtin());
    let executed = Along::new(&p.executed);
    let peak = (0..=300)
        .map(|k| executed.curvature(26.5 + 0.01 * k as f64))
        .fold(0.0, f64::max);
    assert!(
        peak < 0.35,
        "curvature {peak:.3}/mm between 26.5 and 29.5 mm"
    );
}
