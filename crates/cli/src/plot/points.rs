//! `contour plot --points`: the programmed points (the end point of every programmed move, as
//! the interpreter computed it) and how far they lie from the path as executed.
//!
//! The smoothing stage replaces dense G1 lines by splines that may leave the programmed
//! points by up to the smoothing band; this measures by how much. The distance of a point is
//! the XYZ distance to the executed path (the planner's segments, blends and splines, as the
//! pieces run on them), sampled every [`STEP_MM`] of arc length at most and measured to the
//! chords between those samples. A chord stays within half its arc of the curve, so the
//! result is within [`STEP_MM`]` / 2` of the exact distance, and within `h²κ/8` (hundredths
//! of a micrometre) wherever the path's radius is a micrometre or more.
//!
//! The search stays cheap on long programs: the path is first cut into chunks of at most
//! [`CHUNK_MM`] of arc, filed by the XY cell of their midpoint; a point looks at the cells
//! around it ring by ring, samples finely only the chunks that might hold a nearer point
//! than the nearest found, and stops at the first ring that cannot.

use crate::planned::Planned;
use contour_geom::{Cursor, Curve};
use std::collections::HashMap;

/// The largest arc between samples of the executed path for the distance, mm.
pub const STEP_MM: f64 = 0.5e-3;
/// The largest arc of a chunk, mm (longer when the path has more than [`MAX_CHUNKS`]).
const CHUNK_MM: f64 = 0.02;
/// Most chunks of the executed path.
const MAX_CHUNKS: f64 = 1e6;
/// Chunks whose fine samples are kept for the next points.
const CACHED_CHUNKS: usize = 256;

/// The programmed points of a program and the farthest of them from the executed path.
pub struct Points {
    /// X, Y, Z of every programmed end point, mm, in program order.
    pub xyz: Vec<[f64; 3]>,
    /// The source line of each point.
    pub line: Vec<u32>,
    /// Points measured (those in the zoom window, or all).
    pub measured: usize,
    /// The farthest measured point (none when no point was measured).
    pub farthest: Option<Farthest>,
}

/// The measured point farthest from the executed path.
#[derive(Debug, Clone, Copy)]
pub struct Farthest {
    /// Index into [`Points::xyz`].
    pub index: usize,
    /// Its distance from the executed path, mm.
    pub distance_mm: f64,
}

impl Points {
    /// The programmed points of `p`; those for which `measure` holds (by their X, Y) are
    /// measured against the executed path.
    pub fn of(p: &Planned, measure: impl Fn((f64, f64)) -> bool) -> Points {
        let (xyz, line): (Vec<[f64; 3]>, Vec<u32>) = p
            .programmed
            .segments
            .iter()
            .map(|s| ([s.end[0], s.end[1], s.end[2]], s.line))
            .unzip();
        let mut executed = Executed::new(p.path.segments.iter().map(|s| &s.curve).collect());
        let mut measured = 0;
        let mut farthest: Option<Farthest> = None;
        let mut bar = crate::progress::Bar::new(
            xyz.len() as u64,
            "measuring points",
            crate::progress::Unit::Samples,
        );
        for (index, q) in xyz.iter().enumerate() {
            bar.inc(1);
            if !measure((q[0], q[1])) {
                continue;
            }
            measured += 1;
            let Some(d) = executed.distance(q) else {
                continue;
            };
            if farthest.is_none_or(|f| d > f.distance_mm) {
                farthest = Some(Farthest {
                    index,
                    distance_mm: d,
                });
            }
        }
        Points {
            xyz,
            line,
            measured,
            farthest,
        }
    }
}

/// A stretch of at most [`CHUNK_MM`] of arc of one executed curve.
struct Chunk {
    curve: usize,
    s0: f64,
    s1: f64,
    /// X Y Z at `s0` and `s1`.
    a: [f64; 3],
    b: [f64; 3],
}

/// The executed path, cut into chunks filed by XY cell.
struct Executed<'a> {
    curves: Vec<&'a Curve>,
    chunks: Vec<Chunk>,
    /// Side of a cell, mm (the longest chunk's arc).
    cell: f64,
    grid: HashMap<(i64, i64), Vec<usize>>,
    /// The occupied cells' index range, (i0, j0, i1, j1).
    bounds: (i64, i64, i64, i64),
    /// Fine samples of recently used chunks.
    cache: HashMap<usize, Vec<[f64; 3]>>,
}

fn xyz(p: &contour_geom::Point) -> [f64; 3] {
    [p[0], p[1], p[2]]
}

impl<'a> Executed<'a> {
    fn new(curves: Vec<&'a Curve>) -> Executed<'a> {
        let total: f64 = curves.iter().map(|c| c.length()).sum();
        let longest = CHUNK_MM.max(total / MAX_CHUNKS);
        let mut chunks = Vec::new();
        for (i, curve) in curves.iter().enumerate() {
            let len = curve.length();
            let n = (len / longest).ceil().max(1.0) as usize;
            let mut cursor = Cursor::default();
            let mut a = xyz(&curve.point_at_s_cursor(0.0, &mut cursor));
            for k in 1..=n {
                let (s0, s1) = (len * (k - 1) as f64 / n as f64, len * k as f64 / n as f64);
                let b = xyz(&curve.point_at_s_cursor(s1, &mut cursor));
                chunks.push(Chunk {
                    curve: i,
                    s0,
                    s1,
                    a,
                    b,
                });
                a = b;
            }
        }
        let cell = chunks.iter().map(|c| c.s1 - c.s0).fold(CHUNK_MM, f64::max);
        let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        let mut bounds = (i64::MAX, i64::MAX, i64::MIN, i64::MIN);
        for (k, c) in chunks.iter().enumerate() {
            let key = cell_of(midpoint(&c.a, &c.b), cell);
            bounds = (
                bounds.0.min(key.0),
                bounds.1.min(key.1),
                bounds.2.max(key.0),
                bounds.3.max(key.1),
            );
            grid.entry(key).or_default().push(k);
        }
        Executed {
            curves,
            chunks,
            cell,
            grid,
            bounds,
            cache: HashMap::new(),
        }
    }

    /// The distance from `q` to the path (see the module's rule); `None` for an empty path.
    ///
    /// Every point of a chunk is within its arc (at most `cell`) of its chord's midpoint, and
    /// every point of a cell in ring `r` around `q`'s cell at least `(r − 1)·cell` from `q`
    /// in XY: the search ends at the first ring with `(r − 2)·cell` beyond the best distance,
    /// or past the occupied cells.
    fn distance(&mut self, q: &[f64; 3]) -> Option<f64> {
        let (ci, cj) = cell_of([q[0], q[1]], self.cell);
        let (i0, j0, i1, j1) = self.bounds;
        let mut best = f64::INFINITY;
        // Rings nearer than the occupied cells are empty.
        let first = (i0 - ci).max(ci - i1).max(j0 - cj).max(cj - j1).max(0);
        for r in first.. {
            if (r - 2) as f64 * self.cell > best
                || (ci - r < i0 && ci + r > i1 && cj - r < j0 && cj + r > j1)
            {
                break;
            }
            let mut candidates: Vec<(f64, usize)> = Vec::new();
            for i in (ci - r).max(i0)..=(ci + r).min(i1) {
                let edge = i == ci - r || i == ci + r;
                let js: Vec<i64> = if edge {
                    ((cj - r).max(j0)..=(cj + r).min(j1)).collect()
                } else {
                    vec![cj - r, cj + r]
                };
                for j in js {
                    for &k in self.grid.get(&(i, j)).into_iter().flatten() {
                        let c = &self.chunks[k];
                        let below = to_segment(q, &c.a, &c.b) - 0.5 * (c.s1 - c.s0);
                        candidates.push((below, k));
                    }
                }
            }
            candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
            for (below, k) in candidates {
                if below >= best {
                    break;
                }
                best = best.min(self.fine(k, q));
            }
        }
        best.is_finite().then_some(best)
    }

    /// The distance from `q` to the chords between the fine samples of chunk `k`.
    fn fine(&mut self, k: usize, q: &[f64; 3]) -> f64 {
        if self.cache.len() >= CACHED_CHUNKS && !self.cache.contains_key(&k) {
            self.cache.clear();
        }
        let c = &self.chunks[k];
        let curve = self.curves[c.curve];
        let samples = self.cache.entry(k).or_insert_with(|| {
            let n = ((c.s1 - c.s0) / STEP_MM).ceil().max(1.0) as usize;
            let mut cursor = Cursor::default();
            let mut v = vec![c.a];
            for i in 1..n {
                let s = c.s0 + (c.s1 - c.s0) * i as f64 / n as f64;
                v.push(xyz(&curve.point_at_s_cursor(s, &mut cursor)));
            }
            v.push(c.b);
            v
        });
        samples
            .windows(2)
            .map(|w| to_segment(q, &w[0], &w[1]))
            .fold(f64::INFINITY, f64::min)
    }
}

fn midpoint(a: &[f64; 3], b: &[f64; 3]) -> [f64; 2] {
    [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
}

/// The XY cell of `p` for cells of side `cell`.
fn cell_of(p: [f64; 2], cell: f64) -> (i64, i64) {
    ((p[0] / cell).floor() as i64, (p[1] / cell).floor() as i64)
}

/// The distance from `q` to the segment `a`–`b`.
fn to_segment(q: &[f64; 3], a: &[f64; 3], b: &[f64; 3]) -> f64 {
    let d: [f64; 3] = std::array::from_fn(|i| b[i] - a[i]);
    let w: [f64; 3] = std::array::from_fn(|i| q[i] - a[i]);
    let dd: f64 = d.iter().map(|x| x * x).sum();
    let t = if dd > 0.0 {
        (d.iter().zip(&w).map(|(x, y)| x * y).sum::<f64>() / dd).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (0..3)
        .map(|i| (w[i] - t * d[i]).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use contour_geom::Arc;

    /// A quarter circle of radius 1 round the origin.
    fn quarter() -> Curve {
        Curve::from(
            Arc::new(
                [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
                [0.0, 0.0, 0.0],
                [0.0, 0.0, 1.0],
                0,
                1e-9,
            )
            .unwrap(),
        )
    }

    #[test]
    fn the_distance_to_an_arc_is_the_radial_gap() {
        let curve = quarter();
        let mut e = Executed::new(vec![&curve]);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        for (q, want) in [
            ([h * 1.003, h * 1.003, 0.0], 0.003),
            ([0.5 * 0.998, 0.866_025_403_784 * 0.998, 0.0], 0.002),
            ([0.0, 0.0, 0.0], 1.0),
            ([2.0, 0.0, 0.0], 1.0),
            ([1.0, 0.0, 0.004], 0.004),
        ] {
            let d = e.distance(&q).unwrap();
            assert!((d - want).abs() < 0.5 * STEP_MM, "{q:?}: {d} not {want}");
        }
    }

    #[test]
    fn the_segment_distance_clamps_to_the_ends() {
        let (a, b) = ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
        assert_eq!(to_segment(&[0.5, 2.0, 0.0], &a, &b), 2.0);
        assert_eq!(to_segment(&[-3.0, 4.0, 0.0], &a, &b), 5.0);
        assert_eq!(to_segment(&[1.0, 0.0, 0.0], &a, &a), 1.0);
    }
}
