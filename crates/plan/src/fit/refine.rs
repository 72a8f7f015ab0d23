//! The knot refinement of a fit: spans where it leaves the band are halved until it keeps it.

use super::{DEGREE, Fitted, MAX_ROUNDS, Problem, Trial, clamped};
use alloc::vec::Vec;
use contour_geom::Nurbs;

/// Spans halved where a fit leaves the band, until it keeps it.
pub(super) struct Refined<'a> {
    pub problem: &'a Problem<'a>,
    /// The parameter's end.
    pub total: f64,
    /// The fixed spans at the start.
    pub fixed: usize,
    /// Fitted points per mm.
    pub density: f64,
}

impl Refined<'_> {
    /// The fit on interior knots `inner`, with the penalty lengths `lengths` (and the fit
    /// `first` already made on them, if any), each span over the band halved until none is
    /// (at most [`MAX_ROUNDS`] times); `None` when one cannot be halved.
    pub(super) fn fit(
        &self,
        mut inner: Vec<f64>,
        mut lengths: Vec<f64>,
        mut first: Option<Trial>,
    ) -> Option<Fitted> {
        let (p, total) = (self.problem, self.total);
        for _ in 0..MAX_ROUNDS {
            let trial = match first.take() {
                Some(t) => t,
                None => Trial::of(p, clamped(&inner, total), &lengths, self.density)?,
            };
            if trial.over.is_empty() {
                let nurbs = Nurbs::non_rational(DEGREE, trial.knots, trial.points).ok()?;
                return Some(Fitted {
                    nurbs,
                    deviation_mm: trial.deviation_mm,
                });
            }
            let halved = spans_to_halve(&inner, total, &trial.over, self.fixed, p.min_span_mm)?;
            let mut refined = Vec::with_capacity(inner.len() + halved.len());
            let mut refined_lengths = Vec::with_capacity(lengths.len() + halved.len());
            for span in 0..=inner.len() {
                let a = if span == 0 { 0.0 } else { inner[span - 1] };
                let b = inner.get(span).copied().unwrap_or(total);
                if halved.binary_search(&span).is_ok() {
                    refined.push(0.5 * (a + b));
                    refined_lengths.extend([0.5 * (b - a); 2]);
                } else {
                    refined_lengths.push(lengths[span]);
                }
                if span < inner.len() {
                    refined.push(b);
                }
            }
            inner = refined;
            lengths = refined_lengths;
        }
        None
    }
}

/// The spans to halve (sorted) where the spans `over` (sorted) leave the band, with
/// `inner` the interior knots, `total` the parameter's end and the first `fixed` spans fixed:
/// each span over the band, or, where it is already shorter than twice `min_span_mm`, its
/// longer neighbours (a span next to one that cannot follow the data, as at a run's end,
/// where the curvature must rise from zero: the rise needs shorter spans beside it). `None`
/// when a fixed span is over or no span can be halved for one that is.
fn spans_to_halve(
    inner: &[f64],
    total: f64,
    over: &[usize],
    fixed: usize,
    min_span_mm: f64,
) -> Option<Vec<usize>> {
    let length = |span: usize| {
        let a = if span == 0 { 0.0 } else { inner[span - 1] };
        inner.get(span).copied().unwrap_or(total) - a
    };
    let can_halve =
        |span: usize| span >= fixed && span <= inner.len() && length(span) >= 2.0 * min_span_mm;
    let mut halved = Vec::with_capacity(over.len());
    for &span in over {
        if span < fixed {
            return None;
        }
        if can_halve(span) {
            halved.push(span);
            continue;
        }
        let before = halved.len();
        halved.extend(
            [span.checked_sub(1), Some(span + 1)]
                .into_iter()
                .flatten()
                .filter(|&k| can_halve(k)),
        );
        if halved.len() == before {
            return None;
        }
    }
    halved.sort_unstable();
    halved.dedup();
    Some(halved)
}
