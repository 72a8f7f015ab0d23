//! The rounding ripple: the executed curvature of a CAM program rounded as posts round it (3
//! decimals in mm, 4 in inch) against its exact twin's, on the generated programs of
//! `contour_samples::cam` planned on the built-in machine (see `cam/mod.rs`).
//!
//! `cargo test -p contour-plan --test ripple -- --nocapture` prints every case;
//! `CONTOUR_RIPPLE_SEEDS=N` runs the no-ripple rule on seeds 1 to N instead of 1 to 5.

mod cam;
mod common;

use cam::*;
use contour_plan::{Junction, Path};
use contour_samples::cam::{CamSpec, Family, cam_program};

/// Margin around a real corner and the ends of the path where curvature is not compared, mm.
const CORNER_MARGIN_MM: f64 = 1.0;

/// A programmed junction turning more than this is a real corner, degrees.
const REAL_CORNER_DEG: f64 = 20.0;

/// How far the rounded program's executed curvature strays from its exact twin's.
struct CurvatureGap {
    /// The exact twin's largest curvature where compared, 1/mm.
    peak_exact: f64,
    /// The largest `|κ_rounded − κ_exact|` there, 1/mm.
    gap: f64,
    /// Where it is, mm along the exact twin's executed path.
    at_mm: f64,
    /// Share of the path compared.
    compared: f64,
}

/// The arc lengths of the junctions of `programmed` that turn more than `min_turn_deg`.
fn corners_mm(programmed: &Path, min_turn_deg: f64) -> Vec<f64> {
    let along = Along::new(programmed);
    let turns = |i: usize| match programmed.junction(i) {
        Some(Junction::Corner(a)) => a.to_degrees() > min_turn_deg,
        _ => false,
    };
    let corners = (0..programmed.segments.len()).filter(|&i| turns(i));
    corners.map(|i| along.starts[i + 1]).collect()
}

/// Compares the executed curvature of `rounded` and `exact` every `step_mm` of the exact
/// one's executed path, looking the rounded one up at the same share of its own length.
/// Left out: within [`CORNER_MARGIN_MM`] of the ends and of the exact program's real corners
/// (mapped from programmed to executed length by the ratio of the lengths).
fn curvature_gap(rounded: &Planned, exact: &Planned, step_mm: f64) -> CurvatureGap {
    let (r, e) = (Along::new(&rounded.executed), Along::new(&exact.executed));
    let to_executed = e.length() / exact.programmed.length();
    let mut corners = corners_mm(&exact.programmed, REAL_CORNER_DEG);
    corners.iter_mut().for_each(|c| *c *= to_executed);
    corners.extend([0.0, e.length()]);
    let scale = r.length() / e.length();
    let n = (e.length() / step_mm) as usize;
    let mut gap = CurvatureGap {
        peak_exact: 0.0,
        gap: 0.0,
        at_mm: 0.0,
        compared: 0.0,
    };
    let mut compared = 0;
    for k in 0..=n {
        let s = k as f64 * step_mm;
        if corners.iter().any(|c| (s - c).abs() <= CORNER_MARGIN_MM) {
            continue;
        }
        compared += 1;
        let (ke, kr) = (e.curvature(s), r.curvature(s * scale));
        gap.peak_exact = gap.peak_exact.max(ke);
        if (kr - ke).abs() > gap.gap {
            gap.gap = (kr - ke).abs();
            gap.at_mm = s;
        }
    }
    gap.compared = compared as f64 / (n + 1) as f64;
    gap
}

/// Asserts on the rounded programs of `specs`, on the built-in machine, that the executed
/// curvature strays from the exact twin's by at most `share` of its peak (see
/// [`the_smoothed_path_has_no_rounding_ripple`]); returns each case's largest gap as a share
/// of the peak.
fn assert_ripple_within(specs: &[CamSpec], share: f64) -> Vec<f64> {
    let m = builtin();
    let gaps = parallel(specs, |s| {
        curvature_gap(&plan(s, &m), &plan(&s.twin(), &m), 0.01)
    });
    let mut rippled = Vec::new();
    for (s, g) in specs.iter().zip(&gaps) {
        let row = format!(
            "{:<13} {:<4} seed {}: peak κ exact {:.4}/mm, largest |κ_r − κ_e| {:.5}/mm = {:.3} × the peak at {:.2} mm; {:.0} % compared",
            s.family.name(),
            units(s),
            s.seed,
            g.peak_exact,
            g.gap,
            g.gap / g.peak_exact,
            g.at_mm,
            100.0 * g.compared,
        );
        eprintln!("{row}");
        if g.gap > share * g.peak_exact || g.compared < 0.5 {
            rippled.push(row);
        }
    }
    assert!(
        rippled.is_empty(),
        "rounding ripple:\n{}",
        rippled.join("\n")
    );
    gaps.iter().map(|g| g.gap / g.peak_exact).collect()
}

/// Seeds of the no-ripple rule: 1 to `CONTOUR_RIPPLE_SEEDS` (5 unless set).
fn ripple_seeds() -> u64 {
    let seeds = std::env::var("CONTOUR_RIPPLE_SEEDS").ok();
    seeds.and_then(|s| s.parse().ok()).unwrap_or(5)
}

/// `families` × seeds 1 to `seeds` × mm and inch.
fn specs(families: &[Family], seeds: u64) -> Vec<CamSpec> {
    let mut specs = Vec::new();
    for &family in families {
        for seed in 1..=seeds {
            specs.extend([false, true].map(|inch| in_units(spec(family, seed), inch)));
        }
    }
    specs
}

/// Rule: the executed path of a rounded program has no rounding ripple in its curvature:
/// everywhere, `|κ_rounded(s) − κ_exact(s)| ≤ 0.1 · max κ_exact`, the exact twin's peak
/// curvature, with the curves (`Curve::curvature_at_s` of the executed segments) matched by
/// arc length, as a share of each executed path's length (they differ by micrometres), every
/// 0.01 mm. Not compared: within 1 mm of the ends of the path and of the real corners (the
/// exact program's junctions turning more than 20°: the plunge and the retract, the raster's
/// step-overs, the corners of the cornered family), where blends are no ripple.
///
/// Held on every family, seeds 1 to 5, mm and inch. Seeds 1 to 100
/// (`CONTOUR_RIPPLE_SEEDS=100`): 999 of 1000 cases hold (the one that does not, a
/// constant-step program in inch, seed 93, at 0.142 × its low peak of 0.0063/mm, in the last
/// spans before the run's end).
#[test]
fn the_smoothed_path_has_no_rounding_ripple() {
    assert_ripple_within(&specs(&Family::ALL, ripple_seeds()), 0.1);
}

/// Rule: on seeds 1 to 30 of every family, mm and inch, the rounded program's executed
/// curvature strays from its exact twin's by at most 0.15 × the peak, and by at most
/// 0.055 × the peak in nine cases of ten (measured: worst 0.097, 90th percentile 0.044). A
/// run fitted as two halves in one twin and whole in the other fails the first (cornered
/// lobes, seed 6: 0.21 × where halving the last spans could not keep the band in one twin;
/// 1.07 × with a run-wide smoothing that had no fallback), as do uniform spans chosen by
/// the growth's overshoot instead of the fewest that do (0.148 on a constant-step program);
/// the end spans smoothed by their own length, and the straight ends' tangent fitted over at
/// most 4 mm, fail the second (0.066 and 0.072).
#[test]
fn the_rounding_ripple_stays_small_on_thirty_seeds() {
    let mut shares = assert_ripple_within(&specs(&Family::ALL, 30), 0.15);
    shares.sort_by(f64::total_cmp);
    let p90 = shares[shares.len() * 9 / 10];
    assert!(p90 <= 0.055, "90th percentile {p90:.3} × the peak");
}

/// `text` (a G-code program with exact coordinates in program units) with every X, Y, Z word
/// rounded to `decimals`, except those of the vertices at either end of a line at least
/// `long` (program units) long.
fn rounded_except_long_lines_ends(text: &str, decimals: usize, long: f64) -> String {
    let mut at = [0.0f64; 3];
    // Each line with the vertex it moves to, if it is a move.
    let mut moves: Vec<(&str, Option<[f64; 3]>)> = Vec::new();
    for line in text.lines() {
        let mut to = at;
        let mut moved = false;
        for word in line.split_whitespace() {
            let axis = ["X", "Y", "Z"].iter().position(|a| word.starts_with(a));
            if let (Some(i), Ok(v)) = (axis, word[1..].parse::<f64>()) {
                to[i] = v;
                moved = true;
            }
        }
        let is_move = moved && (line.starts_with("G1") || line.starts_with("G0"));
        moves.push((line, is_move.then_some(to)));
        if is_move {
            at = to;
        }
    }
    let vertices: Vec<(usize, [f64; 3])> = (moves.iter().enumerate())
        .filter_map(|(i, m)| m.1.map(|p| (i, p)))
        .collect();
    let mut exact = vec![false; moves.len()];
    for w in vertices.windows(2) {
        let length = (0..3).map(|i| (w[1].1[i] - w[0].1[i]).powi(2)).sum::<f64>();
        if length.sqrt() >= long {
            exact[w[0].0] = true;
            exact[w[1].0] = true;
        }
    }
    let scale = 10f64.powi(decimals as i32);
    let round = |word: &str| match word[1..].parse::<f64>() {
        Ok(v) if ["X", "Y", "Z"].iter().any(|a| word.starts_with(a)) => {
            format!("{}{:.*}", &word[..1], decimals, (v * scale).round() / scale)
        }
        _ => word.to_string(),
    };
    let mut out = String::new();
    for (i, (line, to)) in moves.iter().enumerate() {
        if to.is_some() && !exact[i] {
            out.push_str(
                &line
                    .split_whitespace()
                    .map(round)
                    .collect::<Vec<_>>()
                    .join(" "),
            );
        } else {
            out.push_str(line);
        }
        out.push('\n');
    }
    out
}

/// Rule: what is left of the ripple is the rounding of the vertices a run of dense lines
/// ends at. On the constant-step programs in inch whose rounded twin strayed furthest
/// (0.12-0.17 × the peak, in the last spans of a run that ends at a long line or a rapid),
/// the same program rounded everywhere but at the two ends of each long line keeps within
/// 0.1 × the peak (measured 0.003-0.058). The path passes through such a vertex, which the
/// rounding moves by up to 0.0013 mm; bending into it over the run's last millimetre or two
/// takes `2 e / d²` of curvature, about a tenth of these programs' low peaks (0.006-0.03
/// /mm). Where a feed line follows, the smoothing now moves the vertex to the fitted curve
/// (seeds 204, 252, 288: 0.053-0.070); before a rapid it stays (seeds 93 and 226: 0.145 and
/// 0.174).
#[test]
fn the_ripple_left_is_the_rounding_of_the_runs_end_vertices() {
    let m = builtin();
    let specs: Vec<CamSpec> = [93, 204, 226, 252, 288]
        .map(|seed| in_units(spec(Family::ConstantStep, seed), true))
        .to_vec();
    let gaps = parallel(&specs, |s| {
        let exact = plan(&s.twin(), &m);
        let text = rounded_except_long_lines_ends(&cam_program(&s.twin()), 4, 1.0 / 25.4);
        let pinned = curvature_gap(&plan_text(&text, s.dialect, &m), &exact, 0.01);
        let rounded = curvature_gap(&plan(s, &m), &exact, 0.01);
        (
            rounded.gap / rounded.peak_exact,
            pinned.gap / pinned.peak_exact,
        )
    });
    for (s, (rounded, pinned)) in specs.iter().zip(&gaps) {
        println!(
            "constant-step inch seed {}: rounded {rounded:.3} × the peak, long lines' ends exact {pinned:.3}",
            s.seed
        );
        assert!(*pinned <= 0.1, "seed {}: {pinned:.3} × the peak", s.seed);
    }
}
