//! `contour plot --zoom X0,Y0,X1,Y1`: the XY view shows exactly that window, mm, at 1:1, so
//! that micrometre deviations between the programmed points and the executed path can be
//! seen and measured against a scale bar.
//!
//! At the machine period the samples of the executed path are tens of micrometres apart, and
//! chords between them would stray from the path by more than the deviations to be seen. So
//! within the window the plan is sampled again, at a fraction of the period (the same
//! sampling rule, `t = k·T/n`): consecutive samples are at most a 2000th of the window's
//! smaller side apart (at most 1000 samples per period, 2 million in all).

use super::data::Trace;
use crate::planned::Planned;
use contour_gcode::command::Feed;
use contour_plan::offline::sample;
use std::collections::HashSet;

/// Samples per window side at least (the resampling step is the smaller side over this).
const SAMPLES_PER_SIDE: f64 = 2000.0;
/// Most resampled points per machine period.
const MAX_PER_PERIOD: u64 = 1000;
/// Most resampled points in all.
const MAX_SAMPLES: u64 = 2_000_000;

/// A window of the XY plane, mm, with `x0 < x1` and `y0 < y1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Window {
    /// Parses `X0,Y0,X1,Y1` (mm; the corners in either order, not all on one line).
    pub fn parse(text: &str) -> Result<Window, String> {
        let v: Vec<f64> = text
            .split(',')
            .map(|c| {
                c.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| format!("'{}' is not a number", c.trim()))
            })
            .collect::<Result<_, _>>()?;
        let [a, b, c, d] = v[..] else {
            return Err(format!(
                "give four numbers X0,Y0,X1,Y1 (mm), not {}",
                v.len()
            ));
        };
        let w = Window {
            x0: a.min(c),
            y0: b.min(d),
            x1: a.max(c),
            y1: b.max(d),
        };
        if w.width() <= 0.0 || w.height() <= 0.0 {
            return Err("the window has no area (X0 = X1 or Y0 = Y1)".to_owned());
        }
        Ok(w)
    }

    /// The window around `points`, or the unit square round the origin when there are none.
    pub fn around(points: impl IntoIterator<Item = (f64, f64)>) -> Window {
        let mut w = Window {
            x0: f64::MAX,
            y0: f64::MAX,
            x1: f64::MIN,
            y1: f64::MIN,
        };
        for (x, y) in points {
            w.x0 = w.x0.min(x);
            w.y0 = w.y0.min(y);
            w.x1 = w.x1.max(x);
            w.y1 = w.y1.max(y);
        }
        if w.x0 > w.x1 {
            w = Window {
                x0: -1.0,
                y0: -1.0,
                x1: 1.0,
                y1: 1.0,
            };
        }
        w
    }

    pub fn width(&self) -> f64 {
        self.x1 - self.x0
    }

    pub fn height(&self) -> f64 {
        self.y1 - self.y0
    }

    /// Whether `(x, y)` lies in the window (edges included).
    pub fn contains(&self, (x, y): (f64, f64)) -> bool {
        (self.x0..=self.x1).contains(&x) && (self.y0..=self.y1).contains(&y)
    }

    /// The window grown by `d` on every side.
    pub fn grown(&self, d: f64) -> Window {
        Window {
            x0: self.x0 - d,
            y0: self.y0 - d,
            x1: self.x1 + d,
            y1: self.y1 + d,
        }
    }

    /// The corners, counter-clockwise from (X0, Y0).
    pub fn corners(&self) -> [(f64, f64); 4] {
        [
            (self.x0, self.y0),
            (self.x1, self.y0),
            (self.x1, self.y1),
            (self.x0, self.y1),
        ]
    }
}

/// `--zoom`: the window and the executed path resampled in it.
pub struct Zoom {
    pub window: Window,
    /// The stretches of the executed path near the window, each sampled densely.
    pub detail: Vec<Stretch>,
}

/// A stretch of the executed path, sampled at a fraction of the period.
#[derive(Default)]
pub struct Stretch {
    /// X, Y, mm.
    pub xy: Vec<(f64, f64)>,
    /// Path speed, mm/s.
    pub speed_mm_s: Vec<f64>,
    /// Whether the sample is on a rapid (G0) move.
    pub rapid: Vec<bool>,
}

impl Zoom {
    /// Resamples the plan `p`, whose samples at the period are `trace`, near `window`: every
    /// period `[k, k + 1]` with an end within reach of the window (reach: the longest step
    /// of a period, by the fastest speed and by the longest chord, plus a quarter), so that
    /// every part of the path inside the window is resampled.
    pub fn of(p: &Planned, trace: &Trace, window: Window) -> Zoom {
        let xy = |k: usize| (trace.position[k][0], trace.position[k][1]);
        let n = trace.position.len();
        let chord = (1..n)
            .map(|k| {
                let (a, b) = (xy(k - 1), xy(k));
                (b.0 - a.0).hypot(b.1 - a.1)
            })
            .fold(0.0, f64::max);
        let v_max = trace
            .speed_mm_s
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        let step = (v_max * p.period_s).max(chord);
        let near_window = window.grown(1.25 * step + 1e-9);
        let near: Vec<bool> = (0..n).map(|k| near_window.contains(xy(k))).collect();
        let periods = (1..n).filter(|&k| near[k - 1] || near[k]).count() as u64;
        let wanted = window.width().min(window.height()) / SAMPLES_PER_SIDE;
        let per = ((step / wanted).ceil() as u64)
            .clamp(1, MAX_PER_PERIOD)
            .min((MAX_SAMPLES / periods.max(1)).max(1));
        let fine_s = p.period_s / per as f64;
        let rapid_lines: HashSet<u32> = p
            .programmed
            .segments
            .iter()
            .filter(|s| matches!(s.feed, Feed::Rapid))
            .map(|s| s.line)
            .collect();
        let mut detail = Vec::new();
        let mut current: Option<Stretch> = None;
        let mut cursor = 0;
        for k in 1..n {
            if !(near[k - 1] || near[k]) {
                detail.extend(current.take());
                continue;
            }
            let stretch = current.get_or_insert_with(Stretch::default);
            let first = u64::from(!stretch.xy.is_empty());
            for j in first..=per {
                let Some(s) = sample(
                    &p.plan.pieces,
                    (k as u64 - 1) * per + j,
                    fine_s,
                    &mut cursor,
                ) else {
                    break;
                };
                stretch.xy.push((s.position[0], s.position[1]));
                stretch.speed_mm_s.push(s.speed_mm_s);
                stretch.rapid.push(rapid_lines.contains(&s.line));
            }
        }
        detail.extend(current);
        Zoom { window, detail }
    }
}

/// The parts of the polyline `points` inside `w` (each segment clipped by Liang–Barsky; a
/// polyline leaving and re-entering the window becomes several).
pub fn clip(points: &[(f64, f64)], w: &Window) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut open = false;
    if let [only] = points {
        if w.contains(*only) {
            out.push(vec![*only]);
        }
        return out;
    }
    for pair in points.windows(2) {
        let Some((a, b)) = clip_segment(pair[0], pair[1], w) else {
            open = false;
            continue;
        };
        match out.last_mut() {
            Some(line) if open && line.last() == Some(&a) => line.push(b),
            _ => out.push(vec![a, b]),
        }
        // The polyline goes on only if the segment ends where it ended, inside.
        open = b == pair[1];
    }
    out
}

/// The part of the segment `a`–`b` inside `w`, if any.
fn clip_segment(a: (f64, f64), b: (f64, f64), w: &Window) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - w.x0),
        (dx, w.x1 - a.0),
        (-dy, a.1 - w.y0),
        (dy, w.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
    Some((
        if t0 > 0.0 { at(t0) } else { a },
        if t1 < 1.0 { at(t1) } else { b },
    ))
}

/// The longest of 1, 2 or 5 times a power of ten that is at most `max` (> 0).
pub fn nice_length(max: f64) -> f64 {
    let p = 10f64.powf(max.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&l| l <= max * (1.0 + 1e-9))
        .unwrap_or(p)
}

/// A length for a label: micrometres below 1 mm, else mm (`50 µm`, `0.5 µm`, `2 mm`).
pub fn length_label(mm: f64) -> String {
    let trim = |v: f64| {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    };
    if mm < 1.0 {
        format!("{} µm", trim(mm * 1e3))
    } else {
        format!("{} mm", trim(mm))
    }
}

/// Decimals that tell apart tick labels about `span / 10` apart.
pub fn decimals(span: f64) -> usize {
    (-(span / 10.0).log10()).ceil().clamp(0.0, 6.0) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_window_reads_four_numbers_in_either_order() {
        let w = Window::parse("2,-1, 1,3").unwrap();
        assert_eq!((w.x0, w.y0, w.x1, w.y1), (1.0, -1.0, 2.0, 3.0));
        assert!(Window::parse("1,2,3").unwrap_err().contains("four numbers"));
        assert!(Window::parse("1,2,x,4").unwrap_err().contains("'x'"));
        assert!(Window::parse("1,2,1,4").unwrap_err().contains("no area"));
    }

    #[test]
    fn clipping_keeps_the_inside_and_splits_where_the_line_leaves() {
        let w = Window {
            x0: 0.0,
            y0: 0.0,
            x1: 1.0,
            y1: 1.0,
        };
        let parts = clip(&[(-1.0, 0.5), (0.5, 0.5), (2.0, 0.5), (0.0, 0.25)], &w);
        assert_eq!(
            parts,
            vec![
                vec![(0.0, 0.5), (0.5, 0.5), (1.0, 0.5)],
                vec![(1.0, 0.375), (0.0, 0.25)]
            ]
        );
        assert!(clip(&[(2.0, 2.0), (3.0, 2.0)], &w).is_empty());
    }

    #[test]
    fn scale_bars_have_round_lengths() {
        assert_eq!(nice_length(0.037), 0.02);
        assert_eq!(nice_length(0.05), 0.05);
        assert_eq!(nice_length(7.0), 5.0);
        assert_eq!(length_label(0.02), "20 µm");
        assert_eq!(length_label(0.0005), "0.5 µm");
        assert_eq!(length_label(2.0), "2 mm");
        assert_eq!(decimals(0.6), 2);
        assert_eq!(decimals(100.0), 0);
    }
}
