//! Smoothing of dense CAM code: runs of short, gently turning G1 lines become cubic B-splines
//! fitted by least squares inside the smoothing band ([`Modes::smoothing_mm`]).
//!
//! Posts round coordinates (3 decimals in mm, 4 in inch). A spline through the vertices, or
//! one that uses them as control points, keeps that noise in its curvature, and the
//! curvature rate then caps the feed far below F. The fit (`fit.rs`) has far fewer control
//! points than the run has vertices, so the noise averages out. Knots follow the arc length,
//! so similar passes of a raster get similar knots and similar deviations.
//!
//! A run's spline (`run_spline.rs`) starts and ends halfway along straight chords over its
//! first and last lines, tangent to them with zero curvature; the outer halves stay
//! straight, so corners beyond them are blended between straight lines as before. The band
//! and the blend tolerance never apply to the same stretch of path: a smoothed stretch keeps
//! within the band, a blend within the tolerance of the straight halves it rounds.
//!
//! A run of more than 1000 lines (`MAX_RUN`) is cut without a seam: its spline is cut at a knot
//! some spans before the end, and the next run's fit starts with the cut spline's first
//! three control points and two spans, so the two meet with continuous tangent and curvature.
//!
//! Where a run meets a programmed line (a feed line under blending, at least 1 mm long, that
//! is not part of a run), their shared vertex moves to where the cubic fitted to the run's
//! first (last) millimetres puts it, by at most a quarter of the band and of the line's own
//! blend tolerance and band (`run_end.rs`): the rounding moves that vertex by up to a few
//! micrometres, and a path pinned to it bends into it over the run's last millimetre or two by
//! a tenth of a gentle run's curvature. The line follows the move, its blend tolerance and
//! band lowered by it, as for a merged tiny line (below); the straight end's blend tolerance
//! is lowered by it too. Such a line is held back until what follows it is emitted (the
//! blending waits for that anyway). A vertex next to anything else (a rapid, an arc, a stop,
//! another run) stays.
//!
//! Before all that, a tiny line `t` between two longer lines `a` and `b` (CAM rounding noise:
//! a zigzag of a micrometre or two) is merged away: `b` is made to start where `t` starts, at
//! the end of `a`. Blending both of `t`'s corners would give two blends at most `|t|` long,
//! whose curvature caps the feed at a crawl; the one corner left is blended with room to
//! spare. The new `b` is within `|t|` of the old one (at its start, falling linearly to 0 at
//! its end), so its blend tolerance and smoothing band are lowered by `|t|`, which
//! [`crate::blend`] applies to both of its corners (a corner takes the smaller tolerance of
//! its two lines): every blend stays within the programmed tolerance of the programmed path.
//! Only tiny lines are held back for this, until the next segment arrives.

use crate::path::Segment;
use crate::point::{dot, norm, sub, unit};
use crate::run_spline::{Fitted, Lead, Movable, fit_run};
use alloc::collections::VecDeque;
use alloc::vec::Vec;
use contour_gcode::command::{Feed, Modes, PathControl};
use contour_geom::{Curve, Geometry, Line, Point};

/// Longest line taken into a run, mm.
const MAX_LINE_MM: f64 = 5.0;
/// Largest turn at a vertex inside a run, rad.
const MAX_TURN_RAD: f64 = 0.35;
/// Largest length ratio of neighbouring lines in a run.
const MAX_LENGTH_RATIO: f64 = 20.0;
/// Fewest lines worth a spline.
const MIN_RUN: usize = 4;
/// Most lines per spline; a longer run is cut and continued by the next spline.
const MAX_RUN: usize = 1000;
/// Longest line merged away, as a share of the blend tolerance.
const TINY_SHARE: f64 = 0.5;
/// Shortest neighbour of a line merged away, in lengths of that line.
const MERGE_RATIO: f64 = 2.0;
/// Shortest line beside a run whose shared vertex with it may move, mm.
const MIN_MOVABLE_MM: f64 = 1.0;

/// What the smoothing did so far.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SmoothingStats {
    /// Programmed lines replaced by splines.
    pub lines_in: usize,
    /// Splines that replaced them.
    pub curves_out: usize,
    /// Largest distance of a spline from the programmed lines it replaced, mm.
    pub max_deviation_mm: f64,
}

/// The fitting stage between the path builder and the blending: segments in, segments out, in
/// order; lines that can be smoothed are held until their run ends.
#[derive(Debug, Default)]
pub struct Compressor {
    /// The last segment taken into the runs, when it is a line, for the merging of a tiny
    /// line after it.
    before: Option<Before>,
    /// A tiny line waiting for the segment after it, to be merged away.
    tiny: Option<Segment>,
    run: Vec<Segment>,
    /// Set while `run` continues a spline that was cut at [`MAX_RUN`] lines.
    lead: Option<Lead>,
    out: VecDeque<Segment>,
    /// How far the end of the last segment of `out`, a programmed line, may move when the
    /// next run's fit moves it ([`movable_mm`]; 0: it may not): while it may, it is held back
    /// until what follows it is emitted.
    movable_back: f64,
    /// The same for the start of the segment that ends the current run, when it cannot join
    /// a run.
    movable_next: f64,
    /// Where the run just emitted moved its last vertex to, for the line after it.
    moved_end: Option<Point>,
    stats: SmoothingStats,
}

/// The line last taken into the runs: its length (mm), feed and modes.
#[derive(Debug, Clone, Copy)]
struct Before {
    length_mm: f64,
    feed: Feed,
    modes: Modes,
}

impl Compressor {
    /// Takes the next segment of the path.
    pub fn push(&mut self, seg: Segment) {
        if let Some(tiny) = self.tiny.take() {
            match self.merged(&tiny, &seg) {
                Some(b) => {
                    self.take(b);
                    return;
                }
                None => self.take(tiny),
            }
        }
        if self.is_tiny(&seg) {
            self.tiny = Some(seg);
        } else {
            self.take(seg);
        }
    }

    /// Ends the current run (a stop, or the end of the program).
    pub fn flush(&mut self) {
        if let Some(tiny) = self.tiny.take() {
            self.take(tiny);
        }
        self.emit(false);
        self.movable_back = 0.0;
        self.before = None;
    }

    /// The next segment ready for blending.
    pub fn pop(&mut self) -> Option<Segment> {
        if self.movable_back > 0.0 && self.out.len() == 1 {
            return None;
        }
        self.out.pop_front()
    }

    /// What the smoothing did so far.
    pub fn stats(&self) -> SmoothingStats {
        self.stats
    }

    /// Whether `t` is a tiny line after a line at least [`MERGE_RATIO`] times longer, with the
    /// same feed and modes, under blending (a candidate for merging away).
    fn is_tiny(&self, t: &Segment) -> bool {
        let (Some(l), Some(before)) = (t.line(), self.before) else {
            return false;
        };
        let (before_mm, feed, modes) = (before.length_mm, before.feed, before.modes);
        let PathControl::Blend { tolerance_mm, .. } = modes.path else {
            return false;
        };
        let tiny = l.length();
        t.feed == feed
            && t.modes == modes
            && !modes.exact_stop_here
            && tiny <= TINY_SHARE * tolerance_mm
            && before_mm >= MERGE_RATIO * tiny
    }

    /// The line after tiny line `t` starting where `t` starts, when it is a line at least
    /// [`MERGE_RATIO`] times longer with the same feed and modes: `t` is merged away, and the
    /// blend tolerance of the new line lowered by `|t|` (see the module docs).
    fn merged(&self, t: &Segment, b: &Segment) -> Option<Segment> {
        let (lt, lb) = (t.line()?, b.line()?);
        if !(b.feed == t.feed && b.modes == t.modes && lb.length() >= MERGE_RATIO * lt.length()) {
            return None;
        }
        moved(b, lt.start(), lb.end(), lt.length())
    }

    /// Takes the next segment into the runs.
    fn take(&mut self, seg: Segment) {
        self.before = seg.line().map(|l| Before {
            length_mm: l.length(),
            feed: seg.feed,
            modes: seg.modes,
        });
        if !fits(&seg) {
            self.movable_next = movable_mm(&seg);
            self.emit(false);
            self.movable_next = 0.0;
            let seg = match self.moved_end.take() {
                Some(to) => seg
                    .line()
                    .and_then(|l| moved(&seg, to, seg.end, norm(&sub(&to, &l.start()))))
                    .unwrap_or(seg),
                None => seg,
            };
            self.push_raw(alloc::vec![seg]);
            return;
        }
        if let Some(last) = self.run.last()
            && !joins(last, &seg)
        {
            self.emit(false);
        }
        self.run.push(seg);
        if self.run.len() == MAX_RUN {
            self.emit(true);
        }
    }

    /// Emits the run: as a spline between its straight ends when it is long enough and the
    /// spline keeps the band (see [`Compressor::emit_fresh`]), else unchanged. With `cut` (the run reached
    /// [`MAX_RUN`] lines), the spline is cut at a knot some spans before its end and the rest is
    /// continued by the next run's spline, so that the two meet with continuous curvature.
    fn emit(&mut self, cut: bool) {
        let run = core::mem::take(&mut self.run);
        let Some(lead) = self.lead.take() else {
            self.emit_fresh(run, cut);
            return;
        };
        let movable = Movable {
            start_mm: 0.0,
            end_mm: self.movable_next,
        };
        match fit_run(&run, Some(&lead), cut, movable) {
            Some(f) => self.emit_fitted(f, run),
            None => {
                // The continued spline does not fit: end the cut one as it was checked, then
                // start afresh with the lines it does not cover.
                self.stats.lines_in += lead.covered;
                self.stats.curves_out += 1;
                self.movable_back = 0.0;
                self.out.push_back(Segment {
                    curve: Curve::from(lead.rest),
                    end: lead.rest_end,
                    ..run[0].clone()
                });
                self.out.extend(lead.tail);
                self.run = run[lead.covered..].to_vec();
                if !cut {
                    self.emit(false);
                }
            }
        }
    }

    /// Pushes programmed segments unchanged; the last of them is held back when a run after it
    /// may move its end.
    fn push_raw(&mut self, segs: Vec<Segment>) {
        if segs.is_empty() {
            return;
        }
        self.movable_back = segs.last().map_or(0.0, movable_mm);
        self.out.extend(segs);
    }

    /// Emits a run that continues no spline: fitted whole, else as described at
    /// [`Compressor::emit_unfitted`].
    fn emit_fresh(&mut self, run: Vec<Segment>, cut: bool) {
        if run.len() < MIN_RUN {
            self.push_raw(run);
            return;
        }
        let movable = Movable {
            start_mm: self.movable_back,
            end_mm: self.movable_next,
        };
        match fit_run(&run, None, cut, movable) {
            Some(f) => self.emit_fitted(f, run),
            None => self.emit_unfitted(run, cut),
        }
    }

    /// Emits a run whose spline does not keep the band: as two halves (each at least
    /// [`MIN_RUN`] lines, see [`Compressor::emit_halves`]), else unchanged.
    fn emit_unfitted(&mut self, mut run: Vec<Segment>, cut: bool) {
        if run.len() >= 2 * MIN_RUN {
            let second = run.split_off(run.len() / 2);
            self.emit_halves(run, second, cut);
        } else {
            self.push_raw(run);
        }
    }

    /// Emits the two halves of a run whose spline does not keep the band, so that they meet
    /// with continuous tangent and curvature: the first half's spline cut at a knot and
    /// continued by the second's, as a long run is cut. Where the first half has no knot to
    /// cut at, the halves are fitted apart and meet at a blended corner between their straight
    /// ends; a smooth path got there a blend of a few degrees, a curvature spike where it has
    /// none.
    fn emit_halves(&mut self, first: Vec<Segment>, second: Vec<Segment>, cut: bool) {
        // The first half ends at the second's first vertex, which stays.
        let end_movable = core::mem::take(&mut self.movable_next);
        match fit_run(&first, None, true, Movable::default()) {
            Some(f) => {
                let continued = f.next.is_some();
                self.emit_fitted(f, first);
                self.movable_next = end_movable;
                if continued {
                    self.run.extend(second);
                    self.emit(cut);
                } else {
                    self.emit_fresh(second, cut);
                }
            }
            None => {
                self.emit_fresh(first, false);
                self.movable_next = end_movable;
                self.emit_fresh(second, cut);
            }
        }
    }

    /// Emits a fitted run; the lines its rest covers, when it was cut, start the next run.
    fn emit_fitted(&mut self, f: Fitted, run: Vec<Segment>) {
        let covered = f.next.as_ref().map_or(0, |n| n.covered);
        self.stats.lines_in += run.len() - covered;
        self.stats.curves_out += 1;
        self.stats.max_deviation_mm = self.stats.max_deviation_mm.max(f.deviation_mm);
        // Only a run after a held line moves its first vertex.
        if let Some(to) = f.moved[0]
            && let Some(before) = self.out.back_mut()
            && let Some(line) = before.line()
            && let Some(ended) = moved(before, line.start(), to, norm(&sub(&to, &line.end())))
        {
            *before = ended;
        }
        self.movable_back = 0.0;
        self.moved_end = f.moved[1];
        self.out.extend(f.head);
        self.out.push_back(f.spline);
        self.out.extend(f.tail);
        if let Some(next) = f.next {
            self.run = run[run.len() - next.covered..].to_vec();
            self.lead = Some(next);
        }
    }
}

/// How far a programmed line beside a run can follow a move of their shared vertex
/// ([`Movable`]), mm: the smaller of its blend tolerance and band for a feed line under
/// blending with smoothing on, at least [`MIN_MOVABLE_MM`] long; 0 for anything else.
fn movable_mm(seg: &Segment) -> f64 {
    let (Some(l), PathControl::Blend { tolerance_mm, .. }) = (seg.line(), seg.modes.path) else {
        return 0.0;
    };
    let movable = matches!(seg.feed, Feed::Velocity(_))
        && seg.modes.smoothing_mm > 0.0
        && !seg.modes.exact_stop_here
        && l.length() >= MIN_MOVABLE_MM;
    if movable {
        tolerance_mm.min(seg.modes.smoothing_mm).max(0.0)
    } else {
        0.0
    }
}

/// `seg` (a line under blending) from `start` to `end`, which lie at most `by_mm` from its
/// programmed path: its blend tolerance and smoothing band are lowered by `by_mm` (see the
/// module docs); `None` when it is not under blending or the line vanishes.
fn moved(seg: &Segment, start: Point, end: Point, by_mm: f64) -> Option<Segment> {
    let PathControl::Blend { kind, tolerance_mm } = seg.modes.path else {
        return None;
    };
    let mut modes = seg.modes;
    modes.path = PathControl::Blend {
        kind,
        tolerance_mm: tolerance_mm - by_mm,
    };
    modes.smoothing_mm = (modes.smoothing_mm - by_mm).max(0.0);
    Some(Segment {
        curve: Curve::from(Line::new(start, end).ok()?),
        end,
        modes,
        ..seg.clone()
    })
}

/// A line that may join a run: a feed move (not rapid, not inverse time) with smoothing on.
fn fits(seg: &Segment) -> bool {
    let Geometry::Line(l) = seg.curve.geometry() else {
        return false;
    };
    matches!(seg.feed, Feed::Velocity(_))
        && seg.modes.smoothing_mm > 0.0
        && !seg.modes.exact_stop_here
        && l.length() <= MAX_LINE_MM
}

/// Whether `b` continues the run that ends with `a`: same feed and modes, a gentle turn and a
/// similar length. Whether the band can absorb the turns is for the fit to find.
fn joins(a: &Segment, b: &Segment) -> bool {
    let (Geometry::Line(la), Geometry::Line(lb)) = (a.curve.geometry(), b.curve.geometry()) else {
        return false;
    };
    if a.feed != b.feed || a.modes != b.modes {
        return false;
    }
    let (da, db) = (la.length(), lb.length());
    if da.max(db) > MAX_LENGTH_RATIO * da.min(db) {
        return false;
    }
    let (p0, p1, p2) = (la.start(), la.end(), lb.end());
    let (ua, ub) = (unit(&sub(&p1, &p0)), unit(&sub(&p2, &p1)));
    let turn = libm::acos(dot(&ua, &ub).clamp(-1.0, 1.0));
    turn <= MAX_TURN_RAD
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::Path;
    use crate::point::distance_to_segment;
    use crate::point::norm;
    use alloc::format;
    use alloc::string::String;
    use contour_gcode::Dialect;
    use contour_gcode::command::{Command, Move};
    use contour_gcode::config::InterpConfig;
    use contour_gcode::program::{Output, Program};
    use contour_geom::Point;

    fn moves(text: &str) -> Vec<Move> {
        Program::new(text.as_bytes(), Dialect::LinuxCnc, InterpConfig::default())
            .filter_map(|o| match o {
                Output::Command(Command::Move(m)) => Some(m),
                _ => None,
            })
            .collect()
    }

    fn compressed(text: &str) -> (Path, Vec<Segment>) {
        let mut programmed = Path::default();
        let mut c = Compressor::default();
        let mut out = Vec::new();
        for m in moves(text) {
            if programmed.push(&m, 0.028).unwrap() {
                c.push(programmed.segments.last().unwrap().clone());
            }
        }
        c.flush();
        while let Some(s) = c.pop() {
            out.push(s);
        }
        (programmed, out)
    }

    /// A circle of radius 20 mm in 0.05 mm chords, with G64 P0.01.
    fn dense_circle() -> String {
        let mut text = String::from("G21 G90 G64 P0.01 G0 X20 Y0\nG1 F3000\n");
        let n = (2.0 * core::f64::consts::PI * 20.0 / 0.05) as usize;
        for k in 1..=n {
            let a = 2.0 * core::f64::consts::PI * k as f64 / n as f64;
            text.push_str(&format!(
                "X{:.4} Y{:.4}\n",
                20.0 * libm::cos(a),
                20.0 * libm::sin(a)
            ));
        }
        text + "M2\n"
    }

    /// A 10 mm line, then an arc of radius 20 mm in 0.05 mm chords from `start` (tangent
    /// +X, turning left), then a 10 mm line along its end tangent: coordinates rounded to 3
    /// decimals, G64 P0.01.
    fn rounded_arc_between_lines(start: [f64; 2]) -> String {
        let round = |v: f64| libm::round(v * 1000.0) / 1000.0;
        let point = |a: f64| {
            [
                start[0] + 20.0 * libm::sin(a),
                start[1] + 20.0 * (1.0 - libm::cos(a)),
            ]
        };
        let mut text = format!(
            "G21 G90 G64 P0.01 G0 X{:.3} Y{:.3}\nG1 F3000 X{:.3} Y{:.3}\n",
            round(start[0] - 10.0),
            round(start[1]),
            round(start[0]),
            round(start[1])
        );
        let n = 300;
        for k in 1..=n {
            let p = point(0.05 * k as f64 / 20.0);
            text.push_str(&format!("X{:.3} Y{:.3}\n", round(p[0]), round(p[1])));
        }
        let end = 0.05 * n as f64 / 20.0;
        let p = point(end);
        text.push_str(&format!(
            "X{:.3} Y{:.3}\nM2\n",
            round(p[0] + 10.0 * libm::cos(end)),
            round(p[1] + 10.0 * libm::sin(end))
        ));
        text
    }

    /// Where a run of dense lines meets a programmed line, their shared vertex moves to where
    /// the run's fitted cubic puts it: nearer the curve the rounded vertices sample than the
    /// rounded vertex itself (on 15 or more of 20 starts off the rounding grid; 17 measured),
    /// by at most a quarter of the band, with the line's blend tolerance lowered by the move
    /// and the path continuous.
    #[test]
    fn a_runs_end_vertex_moves_to_the_fitted_curve() {
        let (mut nearer, mut total) = (0, 0);
        for k in 0..20 {
            let start = [0.0004 - 0.00004 * k as f64, -0.00045 + 0.00003 * k as f64];
            let (programmed, out) = compressed(&rounded_arc_between_lines(start));
            let rounded = programmed.segments[1].end;
            let line = &out[1];
            let corner = line.end;
            let to_end = norm(&sub(&line.curve.point_at_s(line.curve.length()), &corner));
            assert!(to_end < 1e-12, "{to_end}");
            assert!(
                matches!(out[2].curve.geometry(), Geometry::Line(_)),
                "the head"
            );
            for w in out.windows(2) {
                let gap = norm(&sub(&w[0].end, &w[1].curve.point_at_s(0.0)));
                assert!(gap < 1e-12, "gap {gap}");
            }
            let moved = norm(&sub(&corner, &rounded));
            let band_mm = programmed.segments[1].modes.smoothing_mm;
            assert!(moved > 0.0 && moved <= 0.25 * band_mm, "moved {moved} mm");
            let PathControl::Blend { tolerance_mm, .. } = line.modes.path else {
                panic!("blending");
            };
            assert!(
                (tolerance_mm - (0.01 - moved)).abs() < 1e-12,
                "{tolerance_mm}"
            );
            let truth = [start[0], start[1], 0.0, 0.0, 0.0, 0.0];
            total += 1;
            if norm(&sub(&corner, &truth)) < norm(&sub(&rounded, &truth)) {
                nearer += 1;
            }
        }
        assert!(nearer >= 15, "{nearer} of {total} nearer the curve");
    }

    #[test]
    fn dense_lines_become_splines_within_the_band() {
        let (programmed, out) = compressed(&dense_circle());
        let splines = out
            .iter()
            .filter(|s| matches!(s.curve.geometry(), Geometry::Nurbs(_)))
            .count();
        assert!(splines >= 3, "{splines} splines for 2513 chords");
        // Continuous, and every point within half the tolerance of the chords.
        for w in out.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            let gap = norm(&sub(
                &a.curve.point_at_s(a.curve.length()),
                &b.curve.point_at_s(0.0),
            ));
            assert!(gap < 1e-12, "gap {gap}");
        }
        let chords: Vec<(Point, Point)> = programmed
            .segments
            .iter()
            .map(|s| {
                (
                    s.curve.point_at_s(0.0),
                    s.curve.point_at_s(s.curve.length()),
                )
            })
            .collect();
        for s in out
            .iter()
            .filter(|s| matches!(s.curve.geometry(), Geometry::Nurbs(_)))
        {
            for k in 0..=200 {
                let q = s.curve.point_at_s(s.curve.length() * k as f64 / 200.0);
                let d = chords
                    .iter()
                    .map(|(a, b)| distance_to_segment(&q, a, b))
                    .fold(f64::INFINITY, f64::min);
                assert!(d <= 0.01 + 1e-12, "{d} mm off the chords");
            }
        }
        // Tangent to the lines and without curvature where the splines meet them.
        let first = out.iter().position(|s| s.line().is_none()).unwrap();
        let last = out.iter().rposition(|s| s.line().is_none()).unwrap();
        assert!(out[first].curve.curvature_at_s(0.0) < 1e-9);
        let end = &out[last].curve;
        assert!(end.curvature_at_s(end.length()) < 1e-9);
        let end = out.last().unwrap().end;
        assert_eq!(
            end,
            programmed.segments.last().unwrap().end,
            "the end point is exact"
        );
    }

    #[test]
    fn corners_rapids_and_long_lines_are_left_alone() {
        let text = "G21 G90 G64 P0.01 G1 X0.05 F3000\nX0.1\nX0.15\nX0.15 Y0.05\nY0.1\nY0.15\n\
                    G0 X1\nX1.05\nX1.1\nX1.15\nX1.2\nG1 X7\nX13\nX19\nX25\nM2\n";
        let (programmed, out) = compressed(text);
        assert!(
            out.iter()
                .all(|s| matches!(s.curve.geometry(), Geometry::Line(_))),
            "a 90° turn splits the runs below four lines; rapids and long lines never join"
        );
        assert_eq!(out.len(), programmed.segments.len());
    }

    #[test]
    fn a_run_longer_than_max_run_lines_goes_on_without_a_seam() {
        let (_, out) = compressed(&dense_circle());
        let first = out.iter().position(|s| s.line().is_none()).unwrap();
        let last = out.iter().rposition(|s| s.line().is_none()).unwrap();
        assert!(last - first >= 2, "{} splines", last - first + 1);
        // Between the first and the last spline there are only splines, and each meets the
        // next as one spline: same point, tangent and curvature.
        for w in out[first..=last].windows(2) {
            assert!(
                w[0].line().is_none() && w[1].line().is_none(),
                "a line between"
            );
            let a = w[0].curve.derivs_at_s(w[0].curve.length());
            let b = w[1].curve.derivs_at_s(0.0);
            let gap = |x: &Point, y: &Point| norm(&sub(x, y));
            assert!(gap(&a.p, &b.p) < 1e-12, "gap {}", gap(&a.p, &b.p));
            assert!(
                gap(&a.d1, &b.d1) < 1e-9,
                "tangent step {}",
                gap(&a.d1, &b.d1)
            );
            assert!(
                gap(&a.d2, &b.d2) < 1e-6,
                "curvature step {}",
                gap(&a.d2, &b.d2)
            );
        }
    }

    #[test]
    fn a_tiny_line_between_longer_ones_is_merged_away() {
        // A 2 µm zigzag between 0.1 mm lines, tolerance 0.01 mm.
        let text = "G21 G90 G64 P0.01 G1 X0.1 F3000\nX0.2\nX0.201 Y0.001732\n\
                    X0.301 Y0.001732\nX0.401 Y0.001732\nM2\n";
        let (programmed, out) = compressed(text);
        assert_eq!(out.len(), programmed.segments.len() - 1, "one line less");
        // The line after the zigzag starts where the zigzag started, with the blend
        // tolerance lowered by the zigzag's length; the other lines are as programmed.
        let tiny = programmed.segments[2].curve.length();
        let b = out[2].line().unwrap();
        assert_eq!(b.start(), out[1].end);
        assert_eq!(out[2].end, programmed.segments[3].end);
        let tol = |s: &Segment| match s.modes.path {
            PathControl::Blend { tolerance_mm, .. } => tolerance_mm,
            _ => panic!("blending"),
        };
        assert_eq!(tol(&out[2]), 0.01 - tiny);
        for (i, j) in [(0, 0), (1, 1), (3, 4)] {
            assert_eq!(out[i].end, programmed.segments[j].end);
            assert_eq!(tol(&out[i]), 0.01);
        }
        // Blended, every point stays within the tolerance of the programmed lines, and no
        // blend is as short as the zigzag.
        let blended = crate::blend::blend_corners(&Path { segments: out }, None);
        for s in &blended.segments {
            if s.line().is_none() {
                assert!(s.curve.length() > 10.0 * tiny, "blend {}", s.curve.length());
            }
            for k in 0..=100 {
                let q = s.curve.point_at_s(s.curve.length() * k as f64 / 100.0);
                let d = programmed
                    .segments
                    .iter()
                    .map(|p| {
                        let l = p.line().unwrap();
                        distance_to_segment(&q, &l.start(), &l.end())
                    })
                    .fold(f64::INFINITY, f64::min);
                assert!(d <= 0.01 + 1e-12, "{d} mm off");
            }
        }
    }
}
