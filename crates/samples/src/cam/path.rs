//! The chord-tolerance sampler of parametric curves.

pub(super) use crate::rng::Rng;

/// A parametric curve in machine mm.
pub(super) type CurveFn = Box<dyn Fn(f64) -> [f64; 3]>;

/// One smooth piece of the path: `at(t)` for `t` in `[t0, t1]`.
pub(super) struct Piece {
    /// The curve.
    pub(super) at: CurveFn,
    /// First parameter.
    pub(super) t0: f64,
    /// Last parameter (infinite for open-ended pieces that the block limit stops).
    pub(super) t1: f64,
    /// A first guess of the parameter step of one segment.
    pub(super) dt0: f64,
}

/// An emitted point: where it is and on which piece, at which parameter, it was sampled.
pub(super) struct PathPoint {
    /// The exact position, mm.
    pub(super) p: [f64; 3],
    /// Index of the piece in [`Path::pieces`].
    pub(super) piece: usize,
    /// Parameter on that piece.
    pub(super) t: f64,
}

/// The sampled feed path: the first point is the plunge target, the others the path blocks.
pub(super) struct Path {
    /// The pieces, in order; each starts where the previous one ends.
    pub(super) pieces: Vec<Piece>,
    /// The emitted points, in program order.
    pub(super) points: Vec<PathPoint>,
}

/// Deviation samples per candidate chord (the tolerance is checked at these points).
const DEVIATION_SAMPLES: usize = 24;
/// Longest spacing of the deviation samples on long chords, mm.
const DEVIATION_SPACING_MM: f64 = 0.25;
/// Share of the chord tolerance used while sampling (margin for the sampled maximum).
const TOLERANCE_SHARE: f64 = 0.97;
/// A piece's last segment shorter than this is merged into, or split with, the one before.
const SHORT_TAIL_MM: f64 = 0.05;

pub(super) fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Distance from `p` to the segment `a`-`b`.
pub(super) fn segment_distance(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let ap = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
    let len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
    let u = if len2 > 0.0 {
        ((ap[0] * ab[0] + ap[1] * ab[1] + ap[2] * ab[2]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    dist(p, [a[0] + u * ab[0], a[1] + u * ab[1], a[2] + u * ab[2]])
}

/// The curvature of `f` at `t` by central differences of step `h` (of the parameter), 1/mm.
pub(super) fn curvature_by_differences(f: &dyn Fn(f64) -> [f64; 3], t: f64, h: f64) -> f64 {
    let (a, p, b) = (f(t - h), f(t), f(t + h));
    let d1: [f64; 3] = std::array::from_fn(|i| (b[i] - a[i]) / (2.0 * h));
    let d2: [f64; 3] = std::array::from_fn(|i| (b[i] - 2.0 * p[i] + a[i]) / (h * h));
    let cross = [
        d1[1] * d2[2] - d1[2] * d2[1],
        d1[2] * d2[0] - d1[0] * d2[2],
        d1[0] * d2[1] - d1[1] * d2[0],
    ];
    dist(cross, [0.0; 3]) / dist(d1, [0.0; 3]).powi(3)
}

/// The smallest radius of curvature of `f` on `n` points of `[t0, t1]`, mm (central
/// differences).
pub(super) fn min_radius_mm(f: &dyn Fn(f64) -> [f64; 3], t0: f64, t1: f64, n: usize) -> f64 {
    let h = 1e-4 * (t1 - t0).abs().clamp(1e-3, 10.0);
    let mut rho = f64::INFINITY;
    for k in 0..=n {
        let t = t0 + (t1 - t0) * k as f64 / n as f64;
        let curvature = curvature_by_differences(f, t, h);
        if curvature > 0.0 {
            rho = rho.min(1.0 / curvature);
        }
    }
    rho
}

/// Builds a [`Path`] by sampling pieces, up to a number of path blocks.
pub(super) struct Sampler {
    tolerance_mm: f64,
    max_segment_mm: f64,
    limit: usize,
    path: Path,
}

impl Sampler {
    /// A sampler that stops after `limit` path blocks (the plunge target not counted).
    pub(super) fn new(chord_tolerance_mm: f64, max_segment_mm: f64, limit: usize) -> Sampler {
        Sampler {
            tolerance_mm: chord_tolerance_mm * TOLERANCE_SHARE,
            max_segment_mm,
            limit,
            path: Path {
                pieces: Vec::new(),
                points: Vec::new(),
            },
        }
    }

    /// Path blocks emitted so far.
    pub(super) fn blocks(&self) -> usize {
        self.path.points.len().saturating_sub(1)
    }

    /// Whether the block limit is reached.
    pub(super) fn full(&self) -> bool {
        self.blocks() >= self.limit
    }

    /// The last emitted point (the start of the next piece).
    pub(super) fn last(&self) -> Option<[f64; 3]> {
        self.path.points.last().map(|p| p.p)
    }

    /// The finished path.
    pub(super) fn finish(self) -> Path {
        self.path
    }

    /// Registers `piece`; emits its start when it is the first one.
    fn push_piece(&mut self, piece: Piece) -> usize {
        let index = self.path.pieces.len();
        let start = (piece.at)(piece.t0);
        if let Some(last) = self.last() {
            debug_assert!(dist(last, start) < 1e-9, "pieces must join");
        } else {
            self.path.points.push(PathPoint {
                p: start,
                piece: index,
                t: piece.t0,
            });
        }
        self.path.pieces.push(piece);
        index
    }

    fn emit(&mut self, piece: usize, t: f64) {
        let p = (self.path.pieces[piece].at)(t);
        self.path.points.push(PathPoint { p, piece, t });
    }

    /// Samples `piece` by chord tolerance: each point is as far along as the chord from the
    /// previous one stays within the tolerance of the curve and within the longest segment.
    pub(super) fn follow(&mut self, piece: Piece) {
        let index = self.push_piece(piece);
        let (t0, t1, mut dt) = {
            let p = &self.path.pieces[index];
            (p.t0, p.t1, p.dt0)
        };
        let mut ta = t0;
        while ta < t1 && !self.full() {
            let tb = self.next_parameter(index, ta, dt);
            if tb < t1 {
                dt = tb - ta;
            }
            self.emit(index, tb);
            ta = tb;
        }
    }

    /// Samples `piece` at constant parameter steps `t0 + k·step` (the last one at `t1`).
    pub(super) fn follow_steps(&mut self, piece: Piece, step: f64) {
        let index = self.push_piece(piece);
        let (t0, t1) = (self.path.pieces[index].t0, self.path.pieces[index].t1);
        let mut k = 1u64;
        while !self.full() {
            let t = (t0 + step * k as f64).min(t1);
            self.emit(index, t);
            if t >= t1 {
                break;
            }
            k += 1;
        }
    }

    /// Whether the chord from `at(ta)` to `at(tb)` is short enough and within the tolerance.
    fn fits(&self, piece: &Piece, ta: f64, pa: [f64; 3], tb: f64) -> bool {
        let pb = (piece.at)(tb);
        let chord = dist(pa, pb);
        if chord > self.max_segment_mm {
            return false;
        }
        // Long chords get a sample at least every DEVIATION_SPACING_MM.
        let n = DEVIATION_SAMPLES.max(((chord / DEVIATION_SPACING_MM).ceil() as usize).min(4096));
        (1..n).all(|k| {
            let t = ta + (tb - ta) * k as f64 / n as f64;
            segment_distance((piece.at)(t), pa, pb) <= self.tolerance_mm
        })
    }

    /// The parameter of the next point after `ta`: grows or shrinks the guess `dt` by
    /// doubling, then bisects between a fitting and a failing parameter.
    fn next_parameter(&self, index: usize, ta: f64, dt: f64) -> f64 {
        let piece = &self.path.pieces[index];
        let t1 = piece.t1;
        let pa = (piece.at)(ta);
        let fits = |tb: f64| self.fits(piece, ta, pa, tb);
        let first = (ta + dt).min(t1);
        let (mut lo, mut hi);
        if fits(first) {
            if first == t1 {
                return t1;
            }
            lo = first;
            loop {
                let next = (ta + 2.0 * (lo - ta)).min(t1);
                if fits(next) {
                    if next == t1 {
                        return t1;
                    }
                    lo = next;
                } else {
                    hi = next;
                    break;
                }
            }
        } else {
            hi = first;
            lo = ta;
            for _ in 0..80 {
                let next = ta + 0.5 * (hi - ta);
                if fits(next) {
                    lo = next;
                    break;
                }
                hi = next;
            }
            if lo == ta {
                // Degenerate curve: take the smallest step tried.
                return hi;
            }
        }
        for _ in 0..40 {
            if hi - lo <= 1e-4 * (lo - ta) {
                break;
            }
            let mid = 0.5 * (lo + hi);
            if fits(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        // A short remainder of the piece: reach the end now, or split the rest in two.
        if t1.is_finite() && dist((piece.at)(lo), (piece.at)(t1)) < SHORT_TAIL_MM {
            if fits(t1) {
                return t1;
            }
            let mid = 0.5 * (ta + t1);
            if fits(mid) {
                return mid;
            }
        }
        lo
    }
}
