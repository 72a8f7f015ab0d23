//! Thinning long series to what a picture can show, keeping what matters: the extremes of a
//! time series (so every peak against a limit stays visible) and the shape of a toolpath.

/// The minimum and maximum of `y` over each of `bins` equal stretches of `t` (in time order
/// within the stretch), or every point when there are no more than two per bin. `t` must be
/// non-decreasing.
pub fn envelope(t: &[f64], y: impl Fn(usize) -> f64, bins: usize) -> Vec<(f64, f64)> {
    let n = t.len();
    if n <= 2 * bins || bins == 0 {
        return (0..n).map(|k| (t[k], y(k))).collect();
    }
    let (t0, t1) = (t[0], t[n - 1]);
    let width = (t1 - t0) / bins as f64;
    let mut out = Vec::with_capacity(2 * bins + 2);
    let mut k = 0;
    while k < n {
        let bin = (((t[k] - t0) / width) as usize).min(bins - 1);
        let end = t0 + (bin + 1) as f64 * width;
        let (mut lo, mut hi) = (k, k);
        let mut j = k;
        while j < n && (t[j] < end || bin == bins - 1) {
            if y(j) < y(lo) {
                lo = j;
            }
            if y(j) > y(hi) {
                hi = j;
            }
            j += 1;
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push((t[a], y(a)));
        if b != a {
            out.push((t[b], y(b)));
        }
        k = j.max(k + 1);
    }
    out
}

/// Leaves out the inner points of stretches where `y` stays within `tol` of the stretch's
/// first point: a flat line needs only its ends.
pub fn flatten(points: &[(f64, f64)], tol: f64) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    for &p in points {
        let n = out.len();
        if n >= 2 && (out[n - 1].1 - out[n - 2].1).abs() <= tol && (p.1 - out[n - 2].1).abs() <= tol
        {
            out[n - 1] = p;
        } else {
            out.push(p);
        }
    }
    out
}

/// A stretch of a toolpath drawn in one colour.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// Index of the colour (see `colour::Scale::bin`).
    pub colour: usize,
    /// The points, in plot units; a run starts where the previous one ended.
    pub points: Vec<(f64, f64)>,
}

/// Thins a polyline to chords that pass within `tol` of every point left out (the cone
/// intersection method: from the last point kept, the directions that pass within `tol` of
/// each later point form a cone; when a point falls outside the cone narrowed by all points
/// before it, the point before it is kept and a new cone starts there).
struct Simplifier {
    tol: f64,
    kept: Vec<(f64, f64)>,
    /// The latest point seen (kept at the end or when the cone breaks).
    last: (f64, f64),
    /// Direction of the cone's axis, rad, and its bounds relative to it, once a point lies
    /// farther than `tol` from the last point kept.
    cone: Option<(f64, f64, f64)>,
}

impl Simplifier {
    fn new(start: (f64, f64), tol: f64) -> Simplifier {
        Simplifier {
            tol,
            kept: vec![start],
            last: start,
            cone: None,
        }
    }

    fn push(&mut self, p: (f64, f64)) {
        let a = self.kept[self.kept.len() - 1];
        let (dx, dy) = (p.0 - a.0, p.1 - a.1);
        let d = dx.hypot(dy);
        if d > self.tol {
            let half = (self.tol / d).asin();
            let dir = dy.atan2(dx);
            match self.cone {
                None => self.cone = Some((dir, -half, half)),
                Some((axis, lo, hi)) => {
                    let phi = (dir - axis + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                        - std::f64::consts::PI;
                    if (lo..=hi).contains(&phi) {
                        self.cone = Some((axis, lo.max(phi - half), hi.min(phi + half)));
                    } else {
                        self.kept.push(self.last);
                        self.cone = None;
                        self.last = p;
                        return self.push(p);
                    }
                }
            }
        }
        self.last = p;
    }

    fn finish(mut self) -> Vec<(f64, f64)> {
        if self.kept[self.kept.len() - 1] != self.last {
            self.kept.push(self.last);
        }
        self.kept
    }
}

/// Cuts the projected toolpath `points` into runs of one colour (`colour(k)` of point `k`,
/// called in order), each thinned to chords within `tol` of the points left out. A run
/// shorter than `min_len` keeps its colour (a change of speed within a speck of the picture
/// is not worth an element of its own).
pub fn runs(
    points: &[(f64, f64)],
    mut colour: impl FnMut(usize) -> usize,
    tol: f64,
    min_len: f64,
) -> Vec<Run> {
    let mut out: Vec<Run> = Vec::new();
    let mut current: Option<(usize, Simplifier)> = None;
    let mut run_len = 0.0;
    let mut previous: Option<(f64, f64)> = None;
    for (k, &p) in points.iter().enumerate() {
        let c = colour(k);
        let step = previous.map_or(0.0, |q| (p.0 - q.0).hypot(p.1 - q.1));
        previous = Some(p);
        match current.as_mut() {
            Some((rc, simplifier)) if *rc == c || run_len < min_len => {
                simplifier.push(p);
                run_len += step;
            }
            Some(_) => {
                if let Some((rc, simplifier)) = current.take() {
                    let points = simplifier.finish();
                    let mut next = Simplifier::new(points[points.len() - 1], tol);
                    next.push(p);
                    out.push(Run { colour: rc, points });
                    current = Some((c, next));
                    run_len = step;
                }
            }
            None => current = Some((c, Simplifier::new(p, tol))),
        }
    }
    if let Some((rc, simplifier)) = current {
        out.push(Run {
            colour: rc,
            points: simplifier.finish(),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn envelope_keeps_the_extremes() {
        let t: Vec<f64> = (0..10_000).map(|k| k as f64 * 1e-3).collect();
        let y = |k: usize| {
            if k == 4321 {
                7.0
            } else {
                (k as f64 * 0.01).sin()
            }
        };
        let e = envelope(&t, y, 100);
        assert!(e.len() <= 200, "{} points", e.len());
        assert!(e.contains(&(t[4321], 7.0)), "the spike is kept");
        assert!(e.windows(2).all(|w| w[0].0 <= w[1].0), "in time order");
        let min = e.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        assert!(min < -0.9999, "the minimum is kept: {min}");
    }

    #[test]
    fn flat_stretches_keep_their_ends() {
        let pts = [
            (0.0, 1.0),
            (1.0, 1.0),
            (2.0, 1.0),
            (3.0, 1.0),
            (4.0, 5.0),
            (5.0, 5.0),
        ];
        assert_eq!(
            flatten(&pts, 1e-9),
            vec![(0.0, 1.0), (3.0, 1.0), (4.0, 5.0), (5.0, 5.0)]
        );
    }

    #[test]
    fn short_series_are_kept_whole() {
        let t = [0.0, 1.0, 2.0];
        assert_eq!(envelope(&t, |k| k as f64, 10).len(), 3);
    }

    #[test]
    fn runs_split_on_colour_and_thin_out() {
        let pts: Vec<(f64, f64)> = (0..100).map(|k| (k as f64 * 0.1, 0.0)).collect();
        let r = runs(&pts, |k| usize::from(k >= 50), 0.01, 0.0);
        assert_eq!(r.len(), 2);
        assert_eq!(
            r[1].points[0],
            r[0].points[r[0].points.len() - 1],
            "continuous"
        );
        assert_eq!(
            r[0].points,
            vec![pts[0], pts[49]],
            "a straight run keeps its ends"
        );
        assert_eq!(*r[1].points.last().unwrap(), pts[99], "the end is kept");
    }

    #[test]
    fn every_run_is_long_enough_to_see() {
        let pts: Vec<(f64, f64)> = (0..100).map(|k| (k as f64 * 0.1, 0.0)).collect();
        // Colour 1 for points 50..53 (0.3 long), then 2: the run of 1 lasts 1.0 all the same.
        let colour = |k: usize| match k {
            0..50 => 0,
            50..53 => 1,
            _ => 2,
        };
        let r = runs(&pts, colour, 0.01, 1.0);
        let colours: Vec<usize> = r.iter().map(|r| r.colour).collect();
        assert_eq!(colours, vec![0, 1, 2]);
        let (a, b) = (r[1].points[0], *r[1].points.last().unwrap());
        assert!(b.0 - a.0 >= 1.0 - 1e-9, "run 1 from {a:?} to {b:?}");
    }

    /// Distance from `q` to the polyline `line`.
    fn to_polyline(line: &[(f64, f64)], q: (f64, f64)) -> f64 {
        line.windows(2)
            .map(|w| {
                let (a, b) = (w[0], w[1]);
                let (dx, dy) = (b.0 - a.0, b.1 - a.1);
                let l2 = dx * dx + dy * dy;
                let t = if l2 == 0.0 {
                    0.0
                } else {
                    (((q.0 - a.0) * dx + (q.1 - a.1) * dy) / l2).clamp(0.0, 1.0)
                };
                (q.0 - a.0 - t * dx).hypot(q.1 - a.1 - t * dy)
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn curves_become_chords_within_the_tolerance() {
        let pts: Vec<(f64, f64)> = (0..=1000)
            .map(|k| {
                let a = k as f64 * std::f64::consts::PI / 1000.0;
                (100.0 * a.cos(), 100.0 * a.sin())
            })
            .collect();
        let r = runs(&pts, |_| 0, 0.5, 0.0);
        let n = r[0].points.len();
        // Chords of sagitta 0.5 on a radius of 100 span 2·acos(0.995) = 0.2 rad: 16 of them.
        assert!((10..=40).contains(&n), "{n} points");
        assert_eq!(r[0].points[n - 1], pts[1000]);
        for q in &pts {
            assert!(
                to_polyline(&r[0].points, *q) <= 0.5 + 1e-9,
                "{q:?} left behind"
            );
        }
    }
}
