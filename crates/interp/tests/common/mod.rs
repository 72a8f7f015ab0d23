//! Hand-built programs for the interpolator's tests: segments through `Path::push`, pieces of
//! constant jerk whose times are computed here, and the offline sampling rule to compare with.
//! (Not every test file uses every helper.)
#![allow(dead_code)]

use contour_gcode::command::{
    Arc as ArcMove, Axes, Dynamics, Feed, Geometry, Modes, Move, Nurbs, PathControl, Plane,
};
use contour_interp::{Published, Sample};
use contour_plan::{Path, Piece, Segment};
use std::sync::Arc;

/// Path jerk of the test profiles, mm/s³.
pub const JERK: f64 = 100_000.0;
/// Duration of each jerk phase, s (cruise speed `JERK·RAMP²` = 40 mm/s).
pub const RAMP: f64 = 0.02;

fn modes() -> Modes {
    Modes {
        path: PathControl::ExactStop,
        exact_stop_here: false,
        soft: true,
        dynamics: Dynamics::Norm,
        feed_forward: false,
        smoothing_mm: 0.0,
    }
}

fn segment(m: Move) -> Arc<Segment> {
    let mut path = Path::default();
    assert!(path.push(&m, 1e-6).unwrap(), "move goes nowhere");
    Arc::new(path.segments.pop().unwrap())
}

/// A G1 line segment.
pub fn line(line: u32, start: Axes, end: Axes) -> Arc<Segment> {
    segment(Move {
        line,
        start,
        end,
        geometry: Geometry::Line,
        feed: Feed::Velocity(40.0),
        modes: modes(),
        programmed: None,
    })
}

/// A G17 arc segment about `center` (radius from the start).
pub fn arc(line: u32, start: Axes, end: Axes, center: Axes, clockwise: bool) -> Arc<Segment> {
    let r = |p: &Axes| ((p[0] - center[0]).powi(2) + (p[1] - center[1]).powi(2)).sqrt();
    segment(Move {
        line,
        start,
        end,
        geometry: Geometry::Arc(ArcMove {
            plane: Plane::Xy,
            center,
            clockwise,
            extra_turns: 0,
            start_radius_mm: r(&start),
            end_radius_mm: r(&end),
            xy_rotation_deg: 0.0,
        }),
        feed: Feed::Velocity(40.0),
        modes: modes(),
        programmed: None,
    })
}

/// A rational cubic B-spline segment through a wavy 3-D path of `n` control points (uniform
/// clamped knots, weights in [0.8, 1.2]).
pub fn nurbs(line: u32, n: usize) -> Arc<Segment> {
    let degree = 3;
    let points: Vec<Axes> = (0..n)
        .map(|i| {
            let t = i as f64;
            [
                10.0 * t,
                20.0 * (0.7 * t).sin(),
                5.0 * (0.3 * t).cos(),
                0.0,
                0.0,
                0.0,
            ]
        })
        .collect();
    let weights = (0..n).map(|i| 1.0 + 0.2 * (1.3 * i as f64).sin()).collect();
    let inner = n - degree - 1;
    let mut knots = vec![0.0; degree + 1];
    knots.extend((1..=inner).map(|i| i as f64 / (inner + 1) as f64));
    knots.extend(std::iter::repeat_n(1.0, degree + 1));
    segment(Move {
        line,
        start: points[0],
        end: points[n - 1],
        geometry: Geometry::Nurbs(Nurbs {
            degree,
            knots,
            points,
            weights,
        }),
        feed: Feed::Velocity(40.0),
        modes: modes(),
        programmed: None,
    })
}

/// One piece at constant speed over the whole segment, from t = 0 to `duration`.
pub fn cruise(seg: &Arc<Segment>, duration: f64) -> Piece {
    Piece {
        segment: seg.clone(),
        t0_s: 0.0,
        t1_s: duration,
        s0_mm: 0.0,
        v0_mm_s: seg.curve.length() / duration,
        a0_mm_s2: 0.0,
        jerk_mm_s3: 0.0,
        stops_at_end: true,
        io: None,
    }
}

/// The piece following `prev` in time, continuing its state, on the same segment.
fn next(prev: &Piece, duration: f64, jerk: f64) -> Piece {
    let (s, v, a) = prev.state_at(prev.t1_s);
    Piece {
        segment: prev.segment.clone(),
        t0_s: prev.t1_s,
        t1_s: prev.t1_s + duration,
        s0_mm: s,
        v0_mm_s: v,
        a0_mm_s2: a,
        jerk_mm_s3: jerk,
        stops_at_end: false,
        io: None,
    }
}

/// Rest-to-rest over the whole segment from time `t0`: jerk +J, −J, cruise, −J, +J, the last
/// piece stopping at the segment's end.
pub fn rest_to_rest(seg: &Arc<Segment>, t0: f64) -> Vec<Piece> {
    let length = seg.curve.length();
    let speed = JERK * RAMP * RAMP;
    let ramp_length = JERK * RAMP * RAMP * RAMP; // distance to reach `speed`
    assert!(
        length > 2.0 * ramp_length,
        "segment too short for the test profile"
    );
    let cruise = (length - 2.0 * ramp_length) / speed;
    let first = Piece {
        segment: seg.clone(),
        t0_s: t0,
        t1_s: t0 + RAMP,
        s0_mm: 0.0,
        v0_mm_s: 0.0,
        a0_mm_s2: 0.0,
        jerk_mm_s3: JERK,
        stops_at_end: false,
        io: None,
    };
    let mut pieces = vec![first];
    for (duration, jerk) in [(RAMP, -JERK), (cruise, 0.0), (RAMP, -JERK), (RAMP, JERK)] {
        let p = next(pieces.last().unwrap(), duration, jerk);
        pieces.push(p);
    }
    pieces.last_mut().unwrap().stops_at_end = true;
    pieces
}

/// Standing still at the start of `seg` from `t0` for `duration`.
pub fn dwell(seg: &Arc<Segment>, t0: f64, duration: f64) -> Piece {
    Piece {
        segment: seg.clone(),
        t0_s: t0,
        t1_s: t0 + duration,
        s0_mm: 0.0,
        v0_mm_s: 0.0,
        a0_mm_s2: 0.0,
        jerk_mm_s3: 0.0,
        stops_at_end: false,
        io: None,
    }
}

/// Line, half circle, line (with Z), each rest to rest; about 1 s in all.
pub fn program_segments() -> Vec<Arc<Segment>> {
    vec![
        line(10, [0.0; 6], [10.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        arc(
            11,
            [10.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [10.0, 10.0, 0.0, 0.0, 0.0, 0.0],
            [10.0, 5.0, 0.0, 0.0, 0.0, 0.0],
            false,
        ),
        line(
            12,
            [10.0, 10.0, 0.0, 0.0, 0.0, 0.0],
            [0.1, 10.3, 2.7, 0.0, 0.0, 0.0],
        ),
    ]
}

/// The pieces of `segments` back to back from t = 0.
pub fn program(segments: &[Arc<Segment>]) -> Vec<Piece> {
    let mut pieces: Vec<Piece> = Vec::new();
    for seg in segments {
        let t0 = pieces.last().map_or(0.0, |p| p.t1_s);
        pieces.extend(rest_to_rest(seg, t0));
    }
    pieces
}

/// The offline rule: at `t = k·T`, the first piece with `t1 > t`, else the last piece (the end).
pub fn offline(pieces: &[Piece], k: u64, period_s: f64) -> Sample {
    let t = k as f64 * period_s;
    pieces
        .iter()
        .find(|p| p.t1_s > t)
        .unwrap_or_else(|| pieces.last().unwrap())
        .sample(t)
}

/// The first cycle at or after the end of the last piece.
pub fn end_cycle(pieces: &[Piece], period_s: f64) -> u64 {
    let t1 = pieces.last().unwrap().t1_s;
    let mut k = ((t1 / period_s) as u64).saturating_sub(2);
    while (k as f64 * period_s) < t1 {
        k += 1;
    }
    k
}

/// Every field of two samples, compared bit for bit.
pub fn assert_bits_eq(got: &Sample, want: &Sample, what: &str) {
    let bits = |s: &Sample| {
        let mut v: Vec<u64> = Vec::new();
        for a in [&s.position, &s.velocity, &s.acceleration] {
            v.extend(a.iter().map(|x| x.to_bits()));
        }
        v.push(s.speed_mm_s.to_bits());
        v.push(u64::from(s.line));
        v
    };
    assert_eq!(bits(got), bits(want), "{what}: {got:?} != {want:?}");
}

/// The published `k` are exactly 0, 1, …, n − 1.
pub fn assert_contiguous(records: &[Published]) {
    for (i, r) in records.iter().enumerate() {
        assert_eq!(
            r.k, i as u64,
            "record {i} has k = {} (gap or duplicate)",
            r.k
        );
    }
}

/// Bitwise equality of two positions.
pub fn same_point(a: &Axes, b: &Axes) -> bool {
    a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}
