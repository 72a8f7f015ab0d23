//! From a squared-speed profile on the grid to time: the node times, and a motion `s(t)`
//! through them that can be sampled at the interpolation period.
//!
//! Node times take `b` linear in `s` on every cell (constant acceleration), which covers a
//! cell of `Δs` in `2Δs / (v_i + v_{i+1})`, except next to rest ([`RestCells`]): the time the
//! cone programs minimise. The motion
//! is the cubic spline `s(t)` through the nodes with `ṡ = s̈ = 0` at both ends (the second and
//! the last but one node give up their values for the two extra end conditions): twice
//! continuously differentiable, so the path acceleration is continuous and the path jerk
//! piecewise constant, as in a jerk-limited plan. Its knots are the nodes thinned to at least
//! a minimum step in time ([`TimeSpline::through`]): near rest the grid's cells are far
//! shorter than a period, and a spline with such short cells turns small errors of its
//! acceleration into large jerks (a jerk-limited start `s = J t³/6` is one cubic, so a
//! longer first cell loses nothing).

/// How long the two cells next to rest take: `factor · Δs / v`, `v` the speed at the cell's
/// moving end. A start at constant acceleration (`b ∝ s`, BRISK) takes [`RestCells::BRISK`],
/// as any cell with `b` linear; a jerk-limited start from zero acceleration
/// (`s = J t³/6`, `b ∝ s^(4/3)`, SOFT) takes [`RestCells::SOFT`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestCells {
    /// Factor of the first cell.
    pub first: f64,
    /// Factor of the last cell.
    pub last: f64,
}

impl RestCells {
    /// Constant acceleration from rest.
    pub const BRISK: f64 = 2.0;
    /// Constant jerk from rest and zero acceleration.
    pub const SOFT: f64 = 3.0;

    /// The factor of cell `i` of `cells`, if it is next to rest (else 2, the mean speed).
    pub fn factor(&self, i: usize, cells: usize) -> f64 {
        if i == 0 {
            self.first
        } else if i + 1 == cells {
            self.last
        } else {
            2.0
        }
    }
}

/// Node times (s) of the profile `b` (mm²/s²) on nodes at `s_mm` with the cells next to rest
/// crossed as `rest` says: `t_0 = 0`. `None` when a cell cannot be crossed (both its ends at
/// rest).
pub fn node_times(s_mm: &[f64], b: &[f64], rest: &RestCells) -> Option<Vec<f64>> {
    let cells = s_mm.len().saturating_sub(1);
    let mut t = Vec::with_capacity(s_mm.len());
    let mut now = 0.0;
    t.push(now);
    for i in 1..s_mm.len() {
        let v = b[i - 1].max(0.0).sqrt() + b[i].max(0.0).sqrt();
        let ds = s_mm[i] - s_mm[i - 1];
        if ds > 0.0 {
            if v <= 0.0 {
                return None;
            }
            now += rest.factor(i - 1, cells) * ds / v;
        }
        t.push(now);
    }
    Some(t)
}

/// Cells at either end whose time [`motion_times`] takes with a power law.
pub const POWER_LAW_CELLS: usize = 16;

/// Time (s) to go from distance `da` to `db` (mm, `0 < da < db`) from a rest, with
/// `b = ba (d/da)^p` through `(da, ba)` and `(db, bb)` (mm²/s²): exact for the jerk-limited
/// start (`p = 4/3`) and the constant-acceleration one (`p = 1`). `None` unless both speeds
/// are positive and `p` lies in [`POWER_LAW_EXPONENTS`] (an accelerating start).
fn power_law_time(da: f64, db: f64, ba: f64, bb: f64) -> Option<f64> {
    if !(da > 0.0 && db > da && ba > 0.0 && bb > 0.0) {
        return None;
    }
    let r = db / da;
    let p = (bb / ba).ln() / r.ln();
    if !POWER_LAW_EXPONENTS.contains(&p) {
        return None;
    }
    let q = 1.0 - 0.5 * p;
    let x = q * r.ln();
    let integral = if x.abs() < 1e-12 { r.ln() } else { x.exp_m1() / q };
    Some(da / ba.sqrt() * integral)
}

/// Exponents of `b` in the distance from rest that [`power_law_time`] accepts.
pub const POWER_LAW_EXPONENTS: core::ops::RangeInclusive<f64> = 0.5..=2.5;

/// Node times (s) for the motion through the profile: as [`node_times`], but the
/// [`POWER_LAW_CELLS`] cells at either end, where `b` follows a power of the distance from
/// rest rather than a line, are timed by [`power_law_time`]. Node times that pass the
/// trapezoid's error near rest on to the motion would make it start faster than the profile
/// allows.
pub fn motion_times(s_mm: &[f64], b: &[f64], rest: &RestCells) -> Option<Vec<f64>> {
    let n = s_mm.len();
    let t = node_times(s_mm, b, rest)?;
    let mut dt: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let (s0, s1) = (s_mm[0], s_mm[n - 1]);
    for i in 1..POWER_LAW_CELLS.min(n / 2) {
        if let Some(t) = power_law_time(s_mm[i] - s0, s_mm[i + 1] - s0, b[i], b[i + 1]) {
            dt[i] = t;
        }
        let j = n - 2 - i;
        if let Some(t) = power_law_time(s1 - s_mm[j + 1], s1 - s_mm[j], b[j + 1], b[j]) {
            dt[j] = t;
        }
    }
    let mut out = Vec::with_capacity(n);
    let mut now = 0.0;
    out.push(now);
    for d in dt {
        now += d;
        out.push(now);
    }
    Some(out)
}

/// The motion `s(t)` through the nodes, at rest at both ends.
#[derive(Debug, Clone)]
pub struct TimeSpline {
    /// Knot times, s.
    t: Vec<f64>,
    /// Values at the knots, mm.
    y: Vec<f64>,
    /// Second derivatives at the knots, mm/s².
    m: Vec<f64>,
}

impl TimeSpline {
    /// The spline through the nodes `(t[i], s[i])` whose times are at least `min_step_s`
    /// apart (the first and the last always kept; the step is reduced so that at least eight
    /// cells remain); `None` as [`TimeSpline::new`].
    pub fn through(t: &[f64], s: &[f64], min_step_s: f64) -> Option<TimeSpline> {
        let n = t.len();
        if n < 2 {
            return None;
        }
        let end = t[n - 1];
        let step = min_step_s.min(end / 8.0);
        let mut keep = vec![0];
        for i in 1..n - 1 {
            if t[i] - t[keep[keep.len() - 1]] >= step && end - t[i] >= step {
                keep.push(i);
            }
        }
        keep.push(n - 1);
        let tk: Vec<f64> = keep.iter().map(|&i| t[i]).collect();
        let sk: Vec<f64> = keep.iter().map(|&i| s[i]).collect();
        TimeSpline::new(&tk, &sk)
    }

    /// The spline through `(t[i], s[i])` (at least five strictly increasing times), with zero
    /// speed and acceleration at both ends; `None` for fewer nodes or repeated times.
    pub fn new(t: &[f64], s: &[f64]) -> Option<TimeSpline> {
        let n = t.len();
        if n < 5 || s.len() != n || t.windows(2).any(|w| !(w[1] > w[0])) {
            return None;
        }
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let mut y = s.to_vec();
        // y[1] = y[0] + α M[1] and y[n-2] = y[n-1] + β M[n-2] give s' = 0 with s'' = 0.
        let alpha = h[0] * h[0] / 6.0;
        let beta = h[n - 2] * h[n - 2] / 6.0;
        y[1] = y[0];
        y[n - 2] = y[n - 1];
        // Unknowns M[1..n-1]; equation i (1..n-1) in row i-1.
        let k = n - 2;
        let (mut sub, mut diag, mut sup, mut rhs) =
            (vec![0.0; k], vec![0.0; k], vec![0.0; k], vec![0.0; k]);
        for i in 1..n - 1 {
            let r = i - 1;
            sub[r] = h[i - 1] / 6.0;
            diag[r] = (h[i - 1] + h[i]) / 3.0;
            sup[r] = h[i] / 6.0;
            rhs[r] = (y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1];
        }
        diag[0] += alpha * (1.0 / h[1] + 1.0 / h[0]);
        sub[1] -= alpha / h[1];
        diag[k - 1] += beta * (1.0 / h[n - 2] + 1.0 / h[n - 3]);
        sup[k - 2] -= beta / h[n - 3];
        let inner = thomas(&sub, &diag, &sup, &rhs)?;
        let mut m = vec![0.0; n];
        m[1..n - 1].copy_from_slice(&inner);
        y[1] = y[0] + alpha * m[1];
        y[n - 2] = y[n - 1] + beta * m[n - 2];
        Some(TimeSpline {
            t: t.to_vec(),
            y,
            m,
        })
    }

    /// The duration, s.
    pub fn duration_s(&self) -> f64 {
        self.t[self.t.len() - 1]
    }

    /// `s(t)` in mm, held at the ends outside `[0, duration]`; `cell` is a cursor (start at
    /// 0) for increasing `t`.
    pub fn eval(&self, t: f64, cell: &mut usize) -> f64 {
        let n = self.t.len();
        if t <= self.t[0] {
            return self.y[0];
        }
        if t >= self.t[n - 1] {
            return self.y[n - 1];
        }
        if *cell >= n - 1 || self.t[*cell] > t {
            *cell = 0;
        }
        while self.t[*cell + 1] < t {
            *cell += 1;
        }
        let i = *cell;
        let h = self.t[i + 1] - self.t[i];
        let (a, b) = (self.t[i + 1] - t, t - self.t[i]);
        self.m[i] * a * a * a / (6.0 * h)
            + self.m[i + 1] * b * b * b / (6.0 * h)
            + (self.y[i] / h - self.m[i] * h / 6.0) * a
            + (self.y[i + 1] / h - self.m[i + 1] * h / 6.0) * b
    }
}

/// Solves a tridiagonal system (`sub[0]` and `sup[k-1]` unused); `None` on a zero pivot.
fn thomas(sub: &[f64], diag: &[f64], sup: &[f64], rhs: &[f64]) -> Option<Vec<f64>> {
    let k = diag.len();
    let mut c = vec![0.0; k];
    let mut d = vec![0.0; k];
    let mut piv = diag[0];
    if piv == 0.0 {
        return None;
    }
    c[0] = sup[0] / piv;
    d[0] = rhs[0] / piv;
    for i in 1..k {
        piv = diag[i] - sub[i] * c[i - 1];
        if piv == 0.0 || !piv.is_finite() {
            return None;
        }
        c[i] = if i + 1 < k { sup[i] / piv } else { 0.0 };
        d[i] = (rhs[i] - sub[i] * d[i - 1]) / piv;
    }
    let mut x = vec![0.0; k];
    x[k - 1] = d[k - 1];
    for i in (0..k - 1).rev() {
        x[i] = d[i] - c[i] * x[i + 1];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_acceleration_cells_take_the_mean_speed() {
        // b = 2 a s with a = 1000: s = a t²/2.
        let s: Vec<f64> = (0..=10).map(|i| i as f64).collect();
        let b: Vec<f64> = s.iter().map(|x| 2000.0 * x).collect();
        let brisk = RestCells {
            first: RestCells::BRISK,
            last: RestCells::BRISK,
        };
        let t = node_times(&s, &b, &brisk).unwrap();
        assert!((t[10] - (2.0 * 10.0 / 1000.0f64).sqrt()).abs() < 1e-12);
        assert!(node_times(&[0.0, 1.0, 2.0], &[0.0, 0.0, 1.0], &brisk).is_none());
        // From rest at constant jerk: s = J t³/6, v = J t²/2, so t = 3 s / v.
        let soft = RestCells {
            first: RestCells::SOFT,
            last: RestCells::SOFT,
        };
        let (j, t1) = (5e4, 1e-3);
        let (s1, v1) = (j * t1 * t1 * t1 / 6.0, j * t1 * t1 / 2.0);
        let t = node_times(&[0.0, s1, 2.0 * s1], &[0.0, v1 * v1, 0.0], &soft).unwrap();
        assert!((t[1] - t1).abs() < 1e-15, "{}", t[1]);
    }

    #[test]
    fn power_law_times_are_exact_from_rest() {
        // s = J t³/6, v = J t²/2: b = (J²/4)(6s/J)^(4/3).
        let j = 5e4;
        let state = |t: f64| (j * t * t * t / 6.0, (j * t * t / 2.0).powi(2));
        let ((sa, ba), (sb, bb)) = (state(1e-3), state(1.7e-3));
        assert!((power_law_time(sa, sb, ba, bb).unwrap() - 0.7e-3).abs() < 1e-15);
        // Constant acceleration: b = 2 a s.
        assert!((power_law_time(1.0, 4.0, 2.0, 8.0).unwrap() - 1.0).abs() < 1e-12);
        // Slowing down away from rest is no start.
        assert!(power_law_time(1.0, 4.0, 8.0, 2.0).is_none());
    }

    #[test]
    fn spline_starts_and_ends_at_rest_and_interpolates() {
        // A smooth rest-to-rest motion: s = 3τ² − 2τ³ scaled... sampled unevenly.
        let t: Vec<f64> = (0..=40).map(|i| (i as f64 / 40.0).powf(1.2)).collect();
        let s: Vec<f64> = t
            .iter()
            .map(|&x| x * x * x * (10.0 - 15.0 * x + 6.0 * x * x))
            .collect();
        let sp = TimeSpline::new(&t, &s).unwrap();
        let mut cur = 0;
        for i in (2..38).step_by(5) {
            assert!((sp.eval(t[i], &mut cur) - s[i]).abs() < 1e-12);
        }
        // Speed and acceleration vanish at the ends (finite differences of the spline).
        let e = 1e-4;
        let (mut c0, mut c1) = (0, 0);
        let p = |x: f64, c: &mut usize| sp.eval(x, c);
        let v0 = (p(e, &mut c0) - p(0.0, &mut c1)) / e;
        assert!(v0.abs() < 1e-6, "{v0}");
        let a0 = (p(2.0 * e, &mut c0) - 2.0 * p(e, &mut c1) + p(0.0, &mut 0)) / (e * e);
        assert!(a0.abs() < 1e-2, "{a0}");
        let end = sp.duration_s();
        assert_eq!(sp.eval(end + 1.0, &mut 0), s[40]);
    }
}
