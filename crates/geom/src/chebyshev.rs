//! Chebyshev series of fixed degree on `t ∈ [-1, 1]` (arc-length model).

/// Degree of the per-leaf arc-length series.
pub(crate) const DEG: usize = 12;

/// `cos(π m / DEG)` for `m = 0..=DEG/2`, correctly rounded (the series are fitted at these
/// angles only, so no cosine is evaluated while tables are built).
const COS_TO_HALF: [f64; DEG / 2 + 1] = [
    1.0,
    0.9659258262890683,
    0.8660254037844386,
    core::f64::consts::FRAC_1_SQRT_2,
    0.5,
    0.25881904510252074,
    0.0,
];

/// `cos(π m / DEG)` for any `m ≥ 0`.
fn cos_pi_over_deg(m: usize) -> f64 {
    let m = m % (2 * DEG);
    let m = if m > DEG { 2 * DEG - m } else { m };
    if m <= DEG / 2 {
        COS_TO_HALF[m]
    } else {
        -COS_TO_HALF[DEG - m]
    }
}

/// Chebyshev–Lobatto nodes `t_j = cos(π j / DEG)`, `j = 0..=DEG` (descending).
pub(crate) fn nodes() -> [f64; DEG + 1] {
    core::array::from_fn(cos_pi_over_deg)
}

/// Coefficients of the polynomial interpolating `values[j]` at `nodes()[j]`
/// (the interpolant is exact at both ends `t = ±1`).
pub(crate) fn fit(values: &[f64; DEG + 1]) -> [f64; DEG + 1] {
    let m = DEG as f64;
    core::array::from_fn(|k| {
        let mut s = 0.0;
        for (j, v) in values.iter().enumerate() {
            let half = if j == 0 || j == DEG { 0.5 } else { 1.0 };
            s += half * v * cos_pi_over_deg(j * k);
        }
        let c = 2.0 * s / m;
        if k == 0 || k == DEG { 0.5 * c } else { c }
    })
}

/// Coefficients of the derivative `d/dt` of the series `c`.
pub(crate) fn derivative(c: &[f64; DEG + 1]) -> [f64; DEG + 1] {
    let mut d = [0.0; DEG + 1];
    // d_{k-1} = d_{k+1} + 2 k c_k, from the top down.
    for k in (1..=DEG).rev() {
        let next = if k < DEG { d[k + 1] } else { 0.0 };
        d[k - 1] = next + 2.0 * k as f64 * c[k];
    }
    d[0] *= 0.5;
    d
}

/// Value of the series `c` at `t` (Clenshaw recurrence).
#[inline(always)]
pub(crate) fn eval(c: &[f64; DEG + 1], t: f64) -> f64 {
    let (mut b1, mut b2) = (0.0, 0.0);
    let t2 = 2.0 * t;
    for k in (1..=DEG).rev() {
        let b0 = c[k] + t2 * b1 - b2;
        b2 = b1;
        b1 = b0;
    }
    c[0] + t * b1 - b2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cosine_table_matches_libm() {
        for m in 0..=4 * DEG {
            // The period taken out first: libm's argument π·m/DEG is rounded, more so for large m.
            let reduced = (m % (2 * DEG)) as f64;
            let exact = libm::cos(core::f64::consts::PI * reduced / DEG as f64);
            assert!((cos_pi_over_deg(m) - exact).abs() < 1e-15, "m = {m}");
        }
    }

    #[test]
    fn fit_reproduces_polynomials_and_derivatives() {
        let f = |t: f64| 3.0 - 2.0 * t + 0.5 * t * t * t - t.powi(7) + 0.25 * t.powi(12);
        let df = |t: f64| -2.0 + 1.5 * t * t - 7.0 * t.powi(6) + 3.0 * t.powi(11);
        let vals = nodes().map(f);
        let c = fit(&vals);
        let d = derivative(&c);
        for k in 0..=40 {
            let t = -1.0 + k as f64 / 20.0;
            assert!((eval(&c, t) - f(t)).abs() < 1e-13);
            assert!((eval(&d, t) - df(t)).abs() < 1e-12);
        }
    }
}
