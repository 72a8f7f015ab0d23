//! Adaptive Gauss–Legendre quadrature (used when building arc-length tables).

const N: usize = 8;

/// Nodes and weights of the `N`-point Gauss–Legendre rule on `[-1, 1]`.
pub(crate) struct GaussLegendre {
    x: [f64; N],
    w: [f64; N],
}

impl GaussLegendre {
    /// Nodes are the roots of the Legendre polynomial `P_N`, found by Newton
    /// iteration from the usual cosine estimates.
    pub(crate) fn new() -> GaussLegendre {
        let mut x = [0.0; N];
        let mut w = [0.0; N];
        for i in 0..N {
            let mut z = libm::cos(core::f64::consts::PI * (i as f64 + 0.75) / (N as f64 + 0.5));
            let mut dp = 1.0;
            for _ in 0..100 {
                // Three-term recurrence for P_N(z) and its derivative.
                let (mut p0, mut p1) = (1.0, z);
                for k in 2..=N {
                    let kf = k as f64;
                    let p2 = ((2.0 * kf - 1.0) * z * p1 - (kf - 1.0) * p0) / kf;
                    p0 = p1;
                    p1 = p2;
                }
                dp = N as f64 * (z * p1 - p0) / (z * z - 1.0);
                let dz = p1 / dp;
                z -= dz;
                if libm::fabs(dz) < 1e-16 {
                    break;
                }
            }
            x[i] = z;
            w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        }
        GaussLegendre { x, w }
    }

    /// Fixed rule on `[a, b]`.
    pub(crate) fn rule(&self, f: &impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
        let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
        let mut s = 0.0;
        for i in 0..N {
            s += self.w[i] * f(m + h * self.x[i]);
        }
        s * h
    }

    /// Adaptive integral of `f` over `[a, b]`: bisects until the rule on an
    /// interval and the sum over its halves agree to `rel_tol` (relative to
    /// `scale`, a magnitude of the whole integral) or the depth limit is hit.
    pub(crate) fn adaptive(
        &self,
        f: &impl Fn(f64) -> f64,
        a: f64,
        b: f64,
        rel_tol: f64,
        scale: f64,
    ) -> f64 {
        let whole = self.rule(f, a, b);
        // Without a scale, the whole interval's own estimate is one: a tolerance relative to
        // each ever smaller half would never be met near a cusp of the integrand (a vanishing
        // parametric speed) and the bisection would fan out to 2^depth intervals.
        let scale = if scale > 0.0 {
            scale
        } else {
            libm::fabs(whole)
        };
        self.refine(f, a, b, whole, rel_tol, scale, 0)
    }

    #[allow(clippy::too_many_arguments)]
    fn refine(
        &self,
        f: &impl Fn(f64) -> f64,
        a: f64,
        b: f64,
        whole: f64,
        tol: f64,
        scale: f64,
        depth: u32,
    ) -> f64 {
        let m = 0.5 * (a + b);
        let l = self.rule(f, a, m);
        let r = self.rule(f, m, b);
        let halves = l + r;
        if depth >= 40 || libm::fabs(halves - whole) <= tol * scale.max(libm::fabs(halves)) {
            return halves;
        }
        self.refine(f, a, m, l, tol, scale, depth + 1)
            + self.refine(f, m, b, r, tol, scale, depth + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cusp_without_a_scale_converges_in_few_evaluations() {
        // A parametric speed that vanishes like sqrt (a cusp of the curve), no scale given.
        let gl = GaussLegendre::new();
        let calls = core::cell::Cell::new(0u64);
        let f = |x: f64| {
            calls.set(calls.get() + 1);
            libm::sqrt(libm::fabs(x - 0.3))
        };
        let got = gl.adaptive(&f, 0.0, 1.0, 1e-14, 0.0);
        let exact = 2.0 / 3.0 * (libm::pow(0.3, 1.5) + libm::pow(0.7, 1.5));
        assert!((got - exact).abs() < 1e-9, "{got} vs {exact}");
        assert!(calls.get() < 200_000, "{} evaluations", calls.get());
    }

    #[test]
    fn exact_for_degree_15_and_adaptive_for_smooth() {
        let gl = GaussLegendre::new();
        let f = |x: f64| x.powi(15) - 3.0 * x.powi(8) + 1.0;
        let exact = |x: f64| x.powi(16) / 16.0 - x.powi(9) / 3.0 + x;
        assert!((gl.rule(&f, -0.5, 2.0) - (exact(2.0) - exact(-0.5))).abs() < 1e-10);
        let g = |x: f64| 1.0 / (1.0 + 100.0 * x * x);
        let exact = 2.0 * libm::atan(10.0) / 10.0;
        let v = gl.adaptive(&g, -1.0, 1.0, 1e-14, 0.0);
        assert!((v - exact).abs() < 1e-13, "{v} vs {exact}");
    }
}
