//! The features of a program: lines, arcs, stops, mode and feed changes (NURBS in
//! [`super::nurbs`]), drawn until the program reaches its line target.

use super::Feature;
use super::nurbs;
use super::text::{BOX_MM, SEGMENT_MM, Writer, dist};
use crate::cam::CamDialect;
use crate::rng::{Rng, Span};
use crate::words::{Plane, num};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Most code lines one feature writes (a Fanuc NURBS of order 6 with its knot blocks).
pub const LONGEST_FEATURE_LINES: usize = 14;
/// Most lines of a run of cornered lines, and of a run of short lines.
const LONGEST_CORNER_RUN: usize = 8;
const LONGEST_DENSE_RUN: usize = 12;
/// Longest line of a dense run, mm.
const DENSE_LINE_MM: f64 = 0.5;
/// Feeds drawn, mm/s (F120 to F60000 in mm/min; above the axis limits at times).
const FEED_MM_S: Span = Span {
    lo: 2.0,
    hi: 1000.0,
};
/// Dwells drawn, s.
const DWELL_S: Span = Span {
    lo: 0.001,
    hi: 0.05,
};
/// Blend tolerances drawn (G64 P, ADIS, CTOL, CYCLE832), mm.
const TOLERANCE_MM: Span = Span { lo: 0.001, hi: 0.5 };
/// Arc radii drawn, mm.
const RADIUS_MM: Span = Span { lo: 0.05, hi: 30.0 };

/// `v` scaled to unit length (zero stays zero).
pub(super) fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if n > 0.0 {
        [v[0] / n, v[1] / n, v[2] / n]
    } else {
        v
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The angle between two unit directions (0 when either is zero), rad.
pub(super) fn turn_rad(a: [f64; 3], b: [f64; 3]) -> f64 {
    if dot(a, a) == 0.0 || dot(b, b) == 0.0 {
        return 0.0;
    }
    dot(a, b).clamp(-1.0, 1.0).acos()
}

/// A random unit direction; in the XY plane when `planar`.
pub(crate) fn random_dir(rng: &mut Rng, planar: bool) -> [f64; 3] {
    let phi = rng.angle();
    let z = if planar { 0.0 } else { rng.range(-1.0, 1.0) };
    let r = (1.0 - z * z).sqrt();
    [r * phi.cos(), r * phi.sin(), z]
}

/// `dir` turned by `angle_rad` toward a random perpendicular (in the XY plane when `planar`
/// and `dir` lies in it).
pub(crate) fn turned(rng: &mut Rng, dir: [f64; 3], angle_rad: f64, planar: bool) -> [f64; 3] {
    if dot(dir, dir) == 0.0 {
        return random_dir(rng, planar);
    }
    let planar = planar && dir[2] == 0.0;
    let perp = loop {
        let r = random_dir(rng, planar);
        let p = unit([
            r[0] - dot(r, dir) * dir[0],
            r[1] - dot(r, dir) * dir[1],
            r[2] - dot(r, dir) * dir[2],
        ]);
        if dot(p, p) > 0.5 {
            break p;
        }
    };
    let (c, s) = (angle_rad.cos(), angle_rad.sin());
    unit([
        c * dir[0] + s * perp[0],
        c * dir[1] + s * perp[1],
        c * dir[2] + s * perp[2],
    ])
}

/// A corner angle: straight on, a small turn, a corner, a sharp corner or a near reversal.
fn corner_rad(rng: &mut Rng) -> f64 {
    let roll = rng.unit();
    let deg = if roll < 0.1 {
        0.0
    } else if roll < 0.3 {
        rng.range(0.0, 5.0)
    } else if roll < 0.6 {
        rng.range(5.0, 60.0)
    } else if roll < 0.9 {
        rng.range(60.0, 150.0)
    } else {
        rng.range(150.0, 179.5)
    };
    deg.to_radians()
}

/// `dir` turned by a random [`corner_rad`].
fn corner_turn(rng: &mut Rng, dir: [f64; 3], planar: bool) -> [f64; 3] {
    let angle = corner_rad(rng);
    turned(rng, dir, angle, planar)
}

/// `dir` with the components that would leave the box from `pos_mm` over `len_mm` reversed.
fn kept_in_box(pos_mm: [f64; 3], dir: [f64; 3], len_mm: f64) -> [f64; 3] {
    let mut d = dir;
    for i in 0..3 {
        let limit = if i == 2 { BOX_MM / 3.0 } else { BOX_MM };
        if (pos_mm[i] + d[i] * len_mm).abs() > limit {
            d[i] = -d[i];
        }
    }
    d
}

/// The F word to append to the next feed move (empty when the feed is written already).
fn feed_suffix(w: &mut Writer) -> String {
    if std::mem::take(&mut w.feed_pending) {
        format!(" F{}", w.feed_word(w.feed_mm_s))
    } else {
        String::new()
    }
}

/// A segment length, log-uniform from the shortest to the longest the budget leaves at
/// `speed_mm_s`, mm.
fn segment_mm(w: &Writer, rng: &mut Rng, speed_mm_s: f64) -> f64 {
    let longest = w.longest_mm(speed_mm_s).max(SEGMENT_MM.lo * 1.01);
    rng.log_range(SEGMENT_MM.lo, longest)
}

/// One G1 line of `len_mm` along `dir` (turning `turn` from the move before); false when
/// rounding left nothing to move.
fn line_along(w: &mut Writer, dir: [f64; 3], len_mm: f64, prefix: &str) -> bool {
    let dir = kept_in_box(w.pos_mm, dir, len_mm);
    let target = [
        w.pos_mm[0] + dir[0] * len_mm,
        w.pos_mm[1] + dir[1] * len_mm,
        w.pos_mm[2] + dir[2] * len_mm,
    ];
    let (words, reached) = w.axis_words(target, false);
    if words.is_empty() {
        return false;
    }
    let actual = dist(w.pos_mm, reached);
    let actual_dir = unit([
        reached[0] - w.pos_mm[0],
        reached[1] - w.pos_mm[1],
        reached[2] - w.pos_mm[2],
    ]);
    let turn = turn_rad(w.dir, actual_dir);
    let code = w.motion_code("G1");
    let feed = if w.inverse_time {
        // G93: the move takes 1/F minutes, at about the feed.
        let minutes = actual / w.feed_mm_s.max(1e-3) / 60.0;
        format!(" F{}", num(1.0 / minutes, 4))
    } else {
        feed_suffix(w)
    };
    w.line(&format!("{prefix}{code}{words}{feed}"));
    let speed = w.speed_mm_s(false);
    w.estimate(actual, speed, turn);
    w.moved(reached, actual_dir);
    true
}

/// A run of 1-8 lines of 0.01-50 mm with random corners, in XY or in space.
fn corners(w: &mut Writer, rng: &mut Rng) {
    w.has(Feature::Corners);
    let n = 1 + rng.below(LONGEST_CORNER_RUN.min(w.lines_left().max(1)));
    let planar = rng.chance(0.6);
    for _ in 0..n {
        let dir = corner_turn(rng, w.dir, planar);
        let speed = w.speed_mm_s(false);
        let len = segment_mm(w, rng, speed);
        line_along(w, dir, len, "");
    }
}

/// A run of 3-12 short lines (0.01-0.5 mm) turning by at most 8° each.
fn dense(w: &mut Writer, rng: &mut Rng) {
    w.has(Feature::DenseLines);
    let n = 3 + rng.below(LONGEST_DENSE_RUN - 2);
    let planar = rng.chance(0.5);
    let bend = rng.range(0.0, 8.0_f64.to_radians());
    for _ in 0..n {
        let angle = rng.range(0.0, bend);
        let dir = turned(rng, w.dir, angle, planar);
        let speed = w.speed_mm_s(false);
        let longest = w.longest_mm(speed).min(DENSE_LINE_MM);
        let len = rng.log_range(SEGMENT_MM.lo, longest.max(SEGMENT_MM.lo * 1.01));
        line_along(w, dir, len, "");
    }
}

/// An arc or helix in a random plane: centre or radius form, tangent to the move before or
/// not, up to a full turn (LinuxCNC: up to three turns with P), lifted along the normal.
fn arc(w: &mut Writer, rng: &mut Rng) {
    let plane = Plane::ALL[rng.below(3)];
    let (a, b, n) = plane.axes();
    let mut prefix = String::new();
    if plane != w.plane {
        prefix = format!("{} ", plane.code());
        w.plane = plane;
    }
    w.has(Feature::Arc(plane as u8));
    let ccw = rng.chance(0.5);
    let full = rng.chance(0.1);
    let turns = if full && w.dialect == CamDialect::LinuxCnc {
        1 + rng.below(3)
    } else {
        1
    };
    let sweep = if full {
        TAU * turns as f64
    } else {
        rng.range(5.0_f64.to_radians(), 350.0_f64.to_radians())
    };
    let speed = w.speed_mm_s(false);
    let longest = w.longest_mm(speed);
    let radius_mm = rng
        .log_range(RADIUS_MM.lo, RADIUS_MM.hi)
        .min((longest / sweep).max(RADIUS_MM.lo));
    let lift_mm = if rng.chance(0.5) {
        0.0
    } else {
        rng.sign() * rng.log_range(0.01, 10.0_f64.min(longest))
    };
    // Tangent to the move before when it runs in the plane.
    let (ta, tb) = (w.dir[a], w.dir[b]);
    let in_plane = (ta * ta + tb * tb).sqrt();
    let tangent = in_plane > 0.999 && rng.chance(0.6);
    let phi0 = if tangent {
        // The radius vector is the tangent turned by -90° (CCW) or +90° (CW).
        let (ta, tb) = (ta / in_plane, tb / in_plane);
        if ccw {
            tb.atan2(ta) - FRAC_PI_2
        } else {
            tb.atan2(ta) + FRAC_PI_2
        }
    } else {
        rng.angle()
    };
    let start = w.pos_mm;
    let scale = 10f64.powi(w.decimals() as i32) / w.unit_mm();
    let round = |mm: f64| (mm * scale).round() / scale;
    let offset = [-radius_mm * phi0.cos(), -radius_mm * phi0.sin()].map(round);
    if offset[0].abs() + offset[1].abs() < 1e-9 {
        return;
    }
    let centre = [start[a] + offset[0], start[b] + offset[1]];
    let r = offset[0].hypot(offset[1]);
    let phi1 = (-offset[1]).atan2(-offset[0]) + if ccw { sweep } else { -sweep };
    let mut end = start;
    end[a] = centre[0] + r * phi1.cos();
    end[b] = centre[1] + r * phi1.sin();
    end[n] += lift_mm;
    if full {
        end[a] = start[a];
        end[b] = start[b];
    }
    let (words, reached) = w.axis_words(end, true);
    let chord = ((reached[a] - start[a]).powi(2) + (reached[b] - start[b]).powi(2)).sqrt();
    // (Siemens writes the radius as CR=, which the interpreter does not take.)
    let radius_form = w.dialect != CamDialect::Siemens && !full && rng.chance(0.2) && chord > 1e-3;
    let form = if radius_form {
        let signed = if sweep > PI { -r } else { r };
        format!(" R{}", w.len_word(signed))
    } else {
        let letters = ["I", "J", "K"];
        format!(
            " {}{} {}{}",
            letters[a],
            w.len_word(offset[0]),
            letters[b],
            w.len_word(offset[1])
        )
    };
    let extra = if turns > 1 {
        format!(" P{turns}")
    } else {
        String::new()
    };
    let code = w.motion_code(if ccw { "G3" } else { "G2" });
    let feed = feed_suffix(w);
    w.line(&format!("{prefix}{code}{words}{form}{extra}{feed}"));
    if lift_mm != 0.0 {
        w.has(Feature::Helix);
    }
    if tangent {
        w.has(Feature::TangentArc);
    }
    if full {
        w.has(Feature::FullCircle);
    }
    // Direction at the end: along the circle, with the lift's share.
    let along = r * sweep;
    let len = along.hypot(lift_mm);
    let sense = if ccw { 1.0 } else { -1.0 };
    let mut dir = [0.0; 3];
    dir[a] = -sense * phi1.sin() * along / len;
    dir[b] = sense * phi1.cos() * along / len;
    dir[n] = lift_mm / len;
    let start_dir = {
        let mut d = [0.0; 3];
        let phi = (-offset[1]).atan2(-offset[0]);
        d[a] = -sense * phi.sin() * along / len;
        d[b] = sense * phi.cos() * along / len;
        d[n] = lift_mm / len;
        d
    };
    let turn = turn_rad(w.dir, start_dir);
    w.estimate_curve(len, r, turn);
    w.moved(reached, dir);
}

/// A dwell of 1-50 ms in the dialect's form.
fn dwell(w: &mut Writer, rng: &mut Rng) {
    w.has(Feature::Dwell);
    let s = rng.log_in(DWELL_S);
    let text = match w.dialect {
        CamDialect::LinuxCnc => format!("G4 P{}", num(s, 4)),
        CamDialect::Fanuc if rng.chance(0.5) => format!("G04 X{}", num(s, 4)),
        CamDialect::Fanuc => format!("G04 P{}", (s * 1000.0).round().max(1.0)),
        CamDialect::Siemens => format!("G4 F{}", num(s, 4)),
    };
    w.line(&text);
    w.estimate_stop();
    w.estimate_s += s;
}

/// A random blend tolerance, mm, as written in program units.
fn tolerance_word(w: &Writer, rng: &mut Rng) -> String {
    w.len_word(rng.log_in(TOLERANCE_MM).max(w.unit_mm() * 1e-4))
}

/// A new path-control mode (blending with a tolerance, or exact path) in the dialect's form.
fn path_mode(w: &mut Writer, rng: &mut Rng) {
    let roll = rng.unit();
    let text = match w.dialect {
        CamDialect::LinuxCnc if roll < 0.5 => format!("G64 P{}", tolerance_word(w, rng)),
        CamDialect::LinuxCnc if roll < 0.65 => format!("G64 P{} Q0", tolerance_word(w, rng)),
        CamDialect::LinuxCnc if roll < 0.8 => String::from("G64"),
        CamDialect::Fanuc if roll < 0.8 => String::from("G64"),
        CamDialect::Siemens if roll < 0.25 => String::from("G64"),
        CamDialect::Siemens if roll < 0.5 => format!("G641 ADIS={}", tolerance_word(w, rng)),
        CamDialect::Siemens if roll < 0.65 => format!("G642 CTOL={}", tolerance_word(w, rng)),
        CamDialect::Siemens if roll < 0.8 => String::from("G645"),
        _ => String::from("G61"),
    };
    w.has(if text == "G61" {
        Feature::ExactPath
    } else {
        Feature::Blending
    });
    w.line(&text);
    w.path_line = text;
}

/// Exact stops: G9 on one line (Fanuc, Siemens), or a modal exact stop (G61.1, G60) over a
/// few lines, then the blending mode again.
fn exact_stop(w: &mut Writer, rng: &mut Rng) {
    w.has(Feature::ExactStop);
    let one_shot = w.dialect != CamDialect::LinuxCnc && rng.chance(0.5);
    let planar = rng.chance(0.5);
    let dir = corner_turn(rng, w.dir, planar);
    let speed = w.speed_mm_s(false);
    let len = segment_mm(w, rng, speed);
    if one_shot {
        let g9 = if w.dialect == CamDialect::Fanuc {
            "G09 "
        } else {
            "G9 "
        };
        if line_along(w, dir, len, g9) {
            w.estimate_stop();
        }
        return;
    }
    w.line(if w.dialect == CamDialect::Siemens {
        "G60"
    } else {
        "G61.1"
    });
    for _ in 0..1 + rng.below(3) {
        let planar = rng.chance(0.5);
        let dir = corner_turn(rng, w.dir, planar);
        let len = segment_mm(w, rng, speed);
        if line_along(w, dir, len, "") {
            w.estimate_stop();
        }
    }
    let restore = w.path_line.clone();
    w.line(&restore);
}

/// A new feed; on LinuxCNC at times a stretch of inverse-time (G93) lines first.
fn feed_change(w: &mut Writer, rng: &mut Rng) {
    w.has(Feature::FeedChange);
    if w.dialect == CamDialect::LinuxCnc && rng.chance(0.25) {
        w.has(Feature::InverseTime);
        w.line("G93");
        w.inverse_time = true;
        let (speed, feed) = (w.feed_mm_s, rng.log_in(FEED_MM_S));
        w.feed_mm_s = feed;
        for _ in 0..1 + rng.below(3) {
            let dir = corner_turn(rng, w.dir, true);
            let len = segment_mm(w, rng, feed);
            line_along(w, dir, len, "");
        }
        w.inverse_time = false;
        w.feed_mm_s = speed;
        w.line("G94");
        w.feed_pending = true;
        return;
    }
    w.feed_mm_s = rng.log_in(FEED_MM_S);
    w.feed_pending = true;
}

/// A few lines in inch (G20 ... G21), with the feed restated in each unit.
fn inch(w: &mut Writer, rng: &mut Rng) {
    w.has(Feature::Inch);
    w.inch = true;
    w.line("G20");
    w.feed_pending = true;
    corners(w, rng);
    w.inch = false;
    w.line("G21");
    w.feed_pending = true;
}

/// A few lines or an arc in incremental distance mode (G91 ... G90).
fn incremental(w: &mut Writer, rng: &mut Rng) {
    w.has(Feature::Incremental);
    w.incremental = true;
    w.line("G91");
    if rng.chance(0.3) {
        arc(w, rng);
    } else {
        corners(w, rng);
    }
    w.incremental = false;
    w.line("G90");
}

/// A rapid move (G0) within what the budget allows.
fn rapid(w: &mut Writer, rng: &mut Rng) {
    w.has(Feature::Rapid);
    let speed = w.speed_mm_s(true);
    let len = segment_mm(w, rng, speed);
    let dir = kept_in_box(w.pos_mm, corner_turn(rng, w.dir, false), len);
    let target = [0, 1, 2].map(|i| w.pos_mm[i] + dir[i] * len);
    let (words, reached) = w.axis_words(target, false);
    if words.is_empty() {
        return;
    }
    let code = w.motion_code("G0");
    w.line(&format!("{code}{words}"));
    let actual = dist(w.pos_mm, reached);
    let d = unit([0, 1, 2].map(|i| reached[i] - w.pos_mm[i]));
    let turn = turn_rad(w.dir, d);
    w.estimate(actual, speed, turn);
    w.moved(reached, d);
}

/// Siemens BRISK, then SOFT again later; DYN modes; CYCLE832; the compressor.
fn siemens_modes(w: &mut Writer, rng: &mut Rng) {
    let roll = rng.unit();
    if roll < 0.35 {
        if w.brisk {
            w.has(Feature::Soft);
            w.line("SOFT");
        } else {
            w.has(Feature::Brisk);
            w.line("BRISK");
        }
        w.brisk = !w.brisk;
    } else if roll < 0.7 {
        w.has(Feature::Dynamics);
        let modes = ["DYNNORM", "DYNPOS", "DYNROUGH", "DYNSEMIFIN", "DYNFINISH"];
        w.line(modes[rng.below(modes.len())]);
    } else if roll < 0.85 {
        w.has(Feature::Cycle832);
        if rng.chance(0.3) {
            w.line("CYCLE832()");
            w.path_line = String::from("G64");
        } else {
            let modes = ["_FINISH", "_SEMIFIN", "_ROUGH"];
            let tol = tolerance_word(w, rng);
            w.line(&format!("CYCLE832({tol},{},1)", modes[rng.below(3)]));
            w.has(Feature::Smoothing);
            w.path_line = String::from("G642");
        }
    } else {
        w.has(Feature::Smoothing);
        w.line(if rng.chance(0.6) { "COMPCAD" } else { "COMPOF" });
    }
}

/// Fanuc AI contour control (G05.1 Q1 / Q0) or high-precision mode (G05 P10000 / P0).
fn fanuc_modes(w: &mut Writer, rng: &mut Rng) {
    w.has(Feature::Smoothing);
    let modes = ["G05.1 Q1", "G05.1 Q0", "G05 P10000", "G05 P0"];
    w.line(modes[rng.below(modes.len())]);
}

/// An event between moves: coolant on or off, or an optional stop (M1).
fn event(w: &mut Writer, rng: &mut Rng) {
    w.has(Feature::Event);
    if rng.chance(0.3) {
        w.line("M1");
        w.estimate_stop();
    } else {
        w.line(if rng.chance(0.5) { "M8" } else { "M9" });
    }
}

/// The program body: a rapid from the origin to a random start, a first feed and path mode, then features
/// until the line target is reached.
pub(super) fn program(w: &mut Writer, rng: &mut Rng) {
    let rapid_mm_s = w.speed_mm_s(true);
    let reach = rng.log_range(0.1, w.longest_mm(rapid_mm_s).max(0.11));
    let start = random_dir(rng, false).map(|x| x * reach);
    let (words, reached) = w.axis_words(start, true);
    w.line(&format!("G0 {words}"));
    w.motion = Some("G0");
    w.estimate(dist([0.0; 3], reached), rapid_mm_s, 0.0);
    w.pos_mm = reached;
    w.feed_mm_s = rng.log_in(FEED_MM_S);
    w.feed_pending = true;
    path_mode(w, rng);
    while !w.full() {
        let roll = rng.range(0.0, 100.0);
        match (w.dialect, roll) {
            (_, r) if r < 22.0 => corners(w, rng),
            (_, r) if r < 30.0 => dense(w, rng),
            (_, r) if r < 47.0 => arc(w, rng),
            (_, r) if r < 64.0 => nurbs::curve(w, rng),
            (_, r) if r < 67.0 => dwell(w, rng),
            (_, r) if r < 72.0 => exact_stop(w, rng),
            (_, r) if r < 77.0 => path_mode(w, rng),
            (_, r) if r < 82.0 => feed_change(w, rng),
            (_, r) if r < 84.0 => incremental(w, rng),
            (_, r) if r < 87.0 => rapid(w, rng),
            (_, r) if r < 90.0 => event(w, rng),
            (CamDialect::Siemens, _) => siemens_modes(w, rng),
            (CamDialect::Fanuc, r) if r < 94.0 => fanuc_modes(w, rng),
            (_, r) if r < 95.0 => inch(w, rng),
            _ => corners(w, rng),
        }
    }
}
