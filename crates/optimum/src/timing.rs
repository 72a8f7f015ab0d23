//! From a squared-speed profile on the grid to time: the node times, and a motion `s(t)`
//! through them that can be sampled at the interpolation period.
//!
//! Node times take `b` linear in `s` on every cell (constant acceleration), which covers a
//! cell of `Δs` in `2Δs / (v_i + v_{i+1})`: the time the cone programs minimise. The motion
//! is the cubic spline `s(t)` through the nodes with `ṡ = s̈ = 0` at both ends (the second and
//! the last but one node give up their values for the two extra end conditions): twice
//! continuously differentiable, so the path acceleration is continuous and the path jerk
//! piecewise constant, as in a jerk-limited plan.

/// Node times (s) of the profile `b` (mm²/s²) on nodes at `s_mm`: `t_0 = 0`. `None` when a
/// cell cannot be crossed (both its ends at rest).
pub fn node_times(s_mm: &[f64], b: &[f64]) -> Option<Vec<f64>> {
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
            now += 2.0 * ds / v;
        }
        t.push(now);
    }
    Some(t)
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
        let t = node_times(&s, &b).unwrap();
        assert!((t[10] - (2.0 * 10.0 / 1000.0f64).sqrt()).abs() < 1e-12);
        assert!(node_times(&[0.0, 1.0, 2.0], &[0.0, 0.0, 1.0]).is_none());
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
