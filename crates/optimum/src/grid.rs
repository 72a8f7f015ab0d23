//! Where the nodes of a section's grid go.
//!
//! The nodes equidistribute a measure that adds three shares of equal weight: arc length,
//! the time an estimated profile spends (so that the grid is uniform in time where the motion
//! leaves or approaches rest, where the speed grows like `s^(2/3)` and a grid uniform in arc
//! length would misjudge the time), and the turning of the tangent (so that tight curves get
//! their nodes). The estimated speed at a point is the smallest of the caps in
//! [`crate::estimate::speed_estimate`] and the jerk-limited speeds reachable from either end
//! of the section ([`crate::estimate::ramp_speed`]).
//!
//! These shares make at least [`crate::Settings::cells_per_section`] cells, and enough that
//! the turning share leaves each cell at most [`MAX_TURN_PER_CELL_RAD`]. Near either rest,
//! cells are added that last at most [`REST_CELL_PERIODS`] and grow by [`REST_GROWTH`] of
//! their time from rest, a few dozen per end. Every segment junction
//! and every knot is a node (its two sides are evaluated separately, see [`crate::node`]); a
//! regular node closer to one than [`FORCED_GAP`] of the local spacing is dropped. Around a
//! curvature jump under SOFT whose acceleration step takes a noticeable share of the sampled
//! jerk, nodes are added at `δ·2^k` on both sides (`δ` = the travel of one interpolation
//! period at the speed the step allows), so that the zone the step's sampled jerk reaches
//! ([`crate::reserve`]) is resolved.

use contour_geom::AXES;

use crate::OptimumError;
use crate::estimate::{TangentialLimits, ramp_speed, speed_estimate, tangential_limits};
use crate::limits::SegmentLimits;
use crate::node::{Evaluator, Node, Place, TINY};
use crate::reserve::{STEP_WEIGHT, significant_step};
use crate::section::Section;
use crate::settings::MIN_CELLS;

/// Largest turn of the tangent per cell that the turning share of the measure allows, rad.
pub const MAX_TURN_PER_CELL_RAD: f64 = 0.05;
/// Most cells per section.
pub const MAX_CELLS: usize = 400_000;
/// Longest time of a cell at rest, in interpolation periods. Away from rest the added cells
/// grow by [`REST_GROWTH`] of their time from rest. The profile leaves rest as
/// `b ∝ s^(4/3)`, which the cells' interpolants follow only roughly where the cells are long
/// (their distance from rest changes by large factors); the sampled jerk averages that over
/// three periods, so the cells near rest are kept shorter than a period.
pub const REST_CELL_PERIODS: f64 = 0.25;
/// Growth of the added cells near rest per cell, as a share of the time from rest.
pub const REST_GROWTH: f64 = 0.2;
/// Fine samples of the measure per cell.
const FINE_PER_CELL: usize = 8;
/// Fewest fine samples per segment.
const MIN_FINE_PER_SEGMENT: usize = 8;
/// Halvings of the first and last fine step towards the section's ends.
const END_HALVINGS: u32 = 40;
/// The halvings stop this close to an end, as a share of the section's length.
const MIN_END_DISTANCE: f64 = 1e-12;
/// A regular node closer than this share of the local spacing to a junction or knot is
/// dropped.
pub const FORCED_GAP: f64 = 0.3;

/// One fine step of the measure.
struct Fine {
    seg: usize,
    /// Start and end, mm from the segment start.
    a_mm: f64,
    b_mm: f64,
    /// Measure of the step (arc-length, time and turning shares, normalised later).
    ds: f64,
    dt: f64,
    dtheta: f64,
}

/// A place with its arc length from the section start, mm.
#[derive(Debug, Clone, Copy)]
struct Located {
    s_mm: f64,
    place: Place,
}

/// The sorted places of the nodes of `section` (segments under `limits`) with at least
/// `cells` cells.
pub fn places(
    ev: &mut Evaluator,
    section: &Section,
    limits: &[SegmentLimits],
    cells: usize,
    period_s: f64,
) -> Result<Vec<Place>, OptimumError> {
    let n_seg = section.segments.len();
    let total = section.length_mm();
    let last = n_seg - 1;
    let last_len = section.segments[last].curve.length();
    let start_lim = tangential_limits(&ev.node(Place::On { seg: 0, s_mm: 0.0 })?.left, &limits[0]);
    let end_node = ev.node(Place::On {
        seg: last,
        s_mm: last_len,
    })?;
    let end_lim = tangential_limits(&end_node.left, &limits[last]);

    let fine = fine_steps(ev, section, limits, cells, (&start_lim, &end_lim))?;
    let (l, t, theta) = fine.iter().fold((0.0, 0.0, 0.0), |(a, b, c), f| {
        (a + f.ds, b + f.dt, c + f.dtheta)
    });
    let shares = if theta > 1e-6 { 3.0 } else { 2.0 };
    let base = (cells as f64)
        .max((3.0 * theta / MAX_TURN_PER_CELL_RAD).ceil())
        .min(MAX_CELLS as f64);
    // Estimated time from the start of every fine step, for the zones at rest.
    let mut t_from_start = Vec::with_capacity(fine.len());
    let mut now = 0.0;
    for f in &fine {
        t_from_start.push(now);
        now += f.dt;
    }
    let shortest = REST_CELL_PERIODS * period_s;
    // Weights in cells: the shares of `base` cells, plus cells near rest that last at most
    // REST_CELL_PERIODS and grow by REST_GROWTH of their time from rest.
    let weights: Vec<f64> = fine
        .iter()
        .zip(&t_from_start)
        .map(|(f, &t0)| {
            let turn = if theta > 1e-6 { f.dtheta / theta } else { 0.0 };
            let w = base * (f.ds / l + f.dt / t + turn) / shares;
            let near = t0.min(t - t0 - f.dt).max(0.0);
            w + f.dt / shortest.max(REST_GROWTH * near)
        })
        .collect();
    let w_total: f64 = weights.iter().sum();
    let n = (w_total.round() as usize).clamp(MIN_CELLS, MAX_CELLS);

    let mut located: Vec<Located> = Vec::with_capacity(n + 2 * n_seg);
    let mut acc = 0.0;
    let mut k = 1;
    for (f, &w) in fine.iter().zip(&weights) {
        while k < n && (k as f64) * w_total / (n as f64) <= acc + w {
            let frac = if w > 0.0 {
                ((k as f64) * w_total / (n as f64) - acc) / w
            } else {
                0.5
            };
            let s_mm = f.a_mm + frac.clamp(0.0, 1.0) * (f.b_mm - f.a_mm);
            located.push(Located {
                s_mm: ev.start_of(f.seg) + s_mm,
                place: Place::On { seg: f.seg, s_mm },
            });
            k += 1;
        }
        acc += w;
    }
    drop_near_forced(&mut located, &forced_places(ev, section, total));
    refine_steps(ev, &mut located, limits, period_s)?;
    Ok(located.into_iter().map(|p| p.place).collect())
}

/// The fine steps of the measure over every segment, with the estimated time and turning.
fn fine_steps(
    ev: &mut Evaluator,
    section: &Section,
    limits: &[SegmentLimits],
    cells: usize,
    (start_lim, end_lim): (&TangentialLimits, &TangentialLimits),
) -> Result<Vec<Fine>, OptimumError> {
    let total = section.length_mm();
    let last = section.segments.len() - 1;
    let mut out = Vec::new();
    for (k, seg) in section.segments.iter().enumerate() {
        let len = seg.curve.length();
        let m = ((FINE_PER_CELL * cells) as f64 * len / total).ceil() as usize;
        let m = m.max(MIN_FINE_PER_SEGMENT);
        let mut pts: Vec<f64> = (0..=m).map(|i| len * i as f64 / m as f64).collect();
        pts[m] = len;
        let h = len / m as f64;
        // Halvings towards the section's ends, while the points stay distinct from the end in
        // floating point.
        let halvings = (1..=END_HALVINGS)
            .map(|i| h * 0.5f64.powi(i as i32))
            .take_while(|d| *d > MIN_END_DISTANCE * total);
        if k == 0 {
            pts.extend(halvings.clone());
        }
        if k == last {
            pts.extend(halvings.map(|d| len - d));
        }
        for piece in 1..seg.curve.piece_count() {
            pts.push(seg.curve.piece_s_range(piece).0);
        }
        pts.retain(|s| (0.0..=len).contains(s));
        pts.sort_by(f64::total_cmp);
        pts.dedup();
        for w in pts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let mid = 0.5 * (a + b);
            let (side, cap) = ev.probe(k, mid)?;
            let s_sec = ev.start_of(k) + mid;
            let ds = b - a;
            let v = speed_estimate(&side, cap, &limits[k])
                .min(ramp_speed(s_sec.max(0.5 * ds), start_lim))
                .min(ramp_speed((total - s_sec).max(0.5 * ds), end_lim));
            let kappa = side.d2.iter().map(|x| x * x).sum::<f64>().sqrt();
            out.push(Fine {
                seg: k,
                a_mm: a,
                b_mm: b,
                ds,
                dt: ds / v.max(1e-300),
                dtheta: kappa * ds,
            });
        }
    }
    Ok(out)
}

/// The places that must be nodes: the section's ends, the junctions and the knots.
fn forced_places(ev: &Evaluator, section: &Section, total: f64) -> Vec<Located> {
    let last = section.segments.len() - 1;
    let mut out = vec![Located {
        s_mm: 0.0,
        place: Place::On { seg: 0, s_mm: 0.0 },
    }];
    for (k, seg) in section.segments.iter().enumerate() {
        let len = seg.curve.length();
        for piece in 1..seg.curve.piece_count() {
            let (s, _) = seg.curve.piece_s_range(piece);
            if s > 0.0 && s < len {
                out.push(Located {
                    s_mm: ev.start_of(k) + s,
                    place: Place::Knot { seg: k, piece },
                });
            }
        }
        if k < last {
            out.push(Located {
                s_mm: ev.start_of(k + 1),
                place: Place::Junction { seg: k },
            });
        }
    }
    out.push(Located {
        s_mm: total,
        place: Place::On {
            seg: last,
            s_mm: section.segments[last].curve.length(),
        },
    });
    out
}

/// Merges the forced places into the regular ones (both sorted), dropping regular places
/// within [`FORCED_GAP`] of the local regular spacing of a forced one.
fn drop_near_forced(regular: &mut Vec<Located>, forced: &[Located]) {
    let reg: Vec<f64> = regular.iter().map(|p| p.s_mm).collect();
    let mut f = 0;
    let mut kept: Vec<Located> = Vec::with_capacity(regular.len() + forced.len());
    for (i, p) in regular.iter().enumerate() {
        while f + 1 < forced.len() && forced[f + 1].s_mm <= p.s_mm {
            f += 1;
        }
        let prev = if i > 0 { reg[i - 1] } else { 0.0 };
        let next = reg
            .get(i + 1)
            .copied()
            .unwrap_or(forced[forced.len() - 1].s_mm);
        let h = 0.5 * (next - prev);
        let near = forced[f..forced.len().min(f + 2)]
            .iter()
            .map(|q| (q.s_mm - p.s_mm).abs())
            .fold(f64::INFINITY, f64::min);
        if near >= FORCED_GAP * h {
            kept.push(*p);
        }
    }
    kept.extend_from_slice(forced);
    kept.sort_by(|a, b| a.s_mm.total_cmp(&b.s_mm));
    *regular = kept;
}

/// Adds nodes at `δ·2^k` on both sides of every significant curvature step under SOFT.
fn refine_steps(
    ev: &mut Evaluator,
    located: &mut Vec<Located>,
    limits: &[SegmentLimits],
    period_s: f64,
) -> Result<(), OptimumError> {
    let mut extra: Vec<Located> = Vec::new();
    for i in 1..located.len().saturating_sub(1) {
        let p = located[i];
        let (seg_l, seg_r, s_left_local, s_right_local) = match p.place {
            Place::Junction { seg } => (seg, seg + 1, ev.start_of(seg + 1) - ev.start_of(seg), 0.0),
            Place::Knot { seg, .. } => {
                let local = p.s_mm - ev.start_of(seg);
                (seg, seg, local, local)
            }
            Place::On { .. } => continue,
        };
        let node: Node = ev.node(p.place)?;
        let (lim_l, lim_r) = (&limits[seg_l], &limits[seg_r]);
        if !(lim_l.soft && lim_r.soft) {
            continue;
        }
        let v_est = speed_estimate(&node.left, node.b_cap, lim_l).min(speed_estimate(
            &node.right,
            node.b_cap,
            lim_r,
        ));
        let Some(v_step) = step_speed(&node, lim_l, v_est, period_s) else {
            continue;
        };
        let delta = v_step * period_s;
        let gap_l = 0.5 * (p.s_mm - located[i - 1].s_mm);
        let gap_r = 0.5 * (located[i + 1].s_mm - p.s_mm);
        let mut off = delta;
        while off < gap_l {
            extra.push(Located {
                s_mm: p.s_mm - off,
                place: Place::On {
                    seg: seg_l,
                    s_mm: s_left_local - off,
                },
            });
            off *= 2.0;
        }
        let mut off = delta;
        while off < gap_r {
            extra.push(Located {
                s_mm: p.s_mm + off,
                place: Place::On {
                    seg: seg_r,
                    s_mm: s_right_local + off,
                },
            });
            off *= 2.0;
        }
    }
    located.extend(extra);
    located.sort_by(|a, b| a.s_mm.total_cmp(&b.s_mm));
    Ok(())
}

/// The speed (mm/s) at which the curvature step at `node` is crossed at most (the estimate
/// `v_est`, or the speed at which the step's sampled jerk reaches the limit of `lim` if
/// lower), when the step is significant at `v_est`.
fn step_speed(node: &Node, lim: &SegmentLimits, v_est: f64, period_s: f64) -> Option<f64> {
    let mut v = v_est;
    let mut any = false;
    for i in 0..AXES {
        let dk = node.curvature_jump(i);
        if dk <= TINY {
            continue;
        }
        let j = lim.jerk_mm_s3[i];
        if significant_step(dk, v_est * v_est, j, period_s) {
            any = true;
            v = v.min((j * period_s / (STEP_WEIGHT * dk)).sqrt());
        }
    }
    any.then_some(v)
}
