//! The generator's true curve, sampled densely with its curvature: what a smoothed program
//! should follow.

use super::path::{Path, curvature_by_differences};

/// A point of the true curve between the programmed points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// The position, mm.
    pub p: [f64; 3],
    /// The curve's curvature there, 1/mm.
    pub curvature_per_mm: f64,
    /// Index of the path block (into [`super::cam_points_mm`], 1 = the first path block) whose
    /// stretch of the curve the point lies on.
    pub block: usize,
    /// Whether the point starts a new smooth piece: a real corner may lie before it.
    pub piece_start: bool,
}

/// The true curve of `path` from its first point on, `per_block` points per path block (the
/// block's end point last).
pub(super) fn sample(path: &Path, per_block: usize) -> Vec<CurvePoint> {
    let per_block = per_block.max(1);
    let mut out = Vec::with_capacity(path.points.len() * per_block);
    let Some(first) = path.points.first() else {
        return out;
    };
    let piece = &path.pieces[first.piece];
    out.push(CurvePoint {
        p: first.p,
        curvature_per_mm: curvature_per_mm(&*piece.at, first.t, piece.t1 - piece.t0),
        block: 0,
        piece_start: true,
    });
    for (block, pair) in path.points.windows(2).enumerate() {
        let (a, b) = (&pair[0], &pair[1]);
        let piece = &path.pieces[b.piece];
        let same = a.piece == b.piece;
        let ta = if same { a.t } else { piece.t0 };
        for k in 1..=per_block {
            let t = ta + (b.t - ta) * k as f64 / per_block as f64;
            out.push(CurvePoint {
                p: (piece.at)(t),
                curvature_per_mm: curvature_per_mm(&*piece.at, t, b.t - ta),
                block: block + 1,
                piece_start: !same && k == 1,
            });
        }
    }
    out
}

/// The curvature of `f` at `t` by central differences, with a step of 1e-3 of `scale`
/// (the parameter range of a block), 1/mm.
fn curvature_per_mm(f: &dyn Fn(f64) -> [f64; 3], t: f64, scale: f64) -> f64 {
    curvature_by_differences(f, t, 1e-3 * scale.abs().max(1e-9))
}
