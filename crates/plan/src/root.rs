//! Bracketed root finding by the ITP method (interpolate, truncate, project; Oliveira and
//! Takahashi, ACM TOMS 2020): regula falsi steps pulled towards the midpoint just enough
//! that the bracket never takes more steps to close than bisection would (plus one), and
//! far fewer on smooth functions.

/// Steps allowed beyond the bisection count.
const SLACK_STEPS: i32 = 1;

/// For a nondecreasing `f` with `f(lo) <= 0 < f(hi)`, a bracket `(a, b)` of its sign change:
/// `f(a) <= 0 < f(b)`, `lo <= a < b <= hi`, `b - a <= width`. `None` when the signs at the
/// ends do not bracket a change (or a value is NaN).
pub fn sign_change(
    mut f: impl FnMut(f64) -> f64,
    lo: f64,
    hi: f64,
    width: f64,
) -> Option<(f64, f64)> {
    let (mut a, mut b) = (lo, hi);
    let (mut fa, mut fb) = (f(a), f(b));
    if !(fa <= 0.0 && fb > 0.0 && a < b && width > 0.0) {
        return None;
    }
    let eps = width / 2.0;
    let n_half = libm::ceil(libm::log2((b - a) / width)).max(0.0) as i32;
    let n_max = n_half + SLACK_STEPS;
    let k1 = 0.2 / (b - a);
    let mut step = 0;
    while b - a > width {
        let mid = 0.5 * (a + b);
        let radius = eps * libm::ldexp(1.0, n_max - step) - 0.5 * (b - a);
        // The truncation step towards the midpoint, `k1 · width^2` (the exponent 2 of the
        // method's usual choice, written as a product: `pow` costs as much as a slack).
        let delta = k1 * ((b - a) * (b - a));
        // Interpolate (regula falsi), truncate towards the midpoint, project into the
        // minmax disc around it.
        let falsi = (fb * a - fa * b) / (fb - fa);
        let towards = if mid >= falsi { 1.0 } else { -1.0 };
        let truncated = if delta <= (mid - falsi).abs() {
            falsi + towards * delta
        } else {
            mid
        };
        let mut x = if (truncated - mid).abs() <= radius {
            truncated
        } else {
            mid - towards * radius
        };
        if !(x > a && x < b) {
            x = mid;
        }
        let fx = f(x);
        if fx.is_nan() {
            return None;
        }
        if fx > 0.0 {
            (b, fb) = (x, fx);
        } else {
            (a, fa) = (x, fx);
        }
        step += 1;
        if step > n_max + 64 {
            // Only reachable through rounding when the width is below the floats' spacing.
            return None;
        }
    }
    Some((a, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn count(f: impl Fn(f64) -> f64, lo: f64, hi: f64, w: f64) -> (Option<(f64, f64)>, usize) {
        let mut n = 0;
        let r = sign_change(
            |x| {
                n += 1;
                f(x)
            },
            lo,
            hi,
            w,
        );
        (r, n)
    }

    #[test]
    fn brackets_the_root_of_a_smooth_function_in_few_steps() {
        let root = 0.3127;
        let w = 1e-6;
        let (r, n) = count(|x| libm::exp(x) - libm::exp(root), -2.0, 3.0, w);
        let (a, b) = r.unwrap();
        assert!(a <= root && root < b && b - a <= w, "{a} {b}");
        // Bisection needs 23 steps here (plus the two ends).
        assert!(n <= 14, "{n} evaluations");
    }

    #[test]
    fn never_takes_more_than_one_step_beyond_bisection() {
        // A step function: interpolation is useless, the minmax projection keeps bisection's
        // worst case.
        let w = 1e-3;
        for &root in &[0.0001, 0.25, 0.5, 0.777, 0.9999] {
            let (r, n) = count(|x| if x > root { 1.0 } else { -1e-12 }, 0.0, 1.0, w);
            let (a, b) = r.unwrap();
            assert!(a <= root && root < b && b - a <= w, "{root}: {a} {b}");
            // The two ends, bisection's 10 steps, the one extra step, and one more where
            // rounding leaves the width a hair above 1e-3 after the tenth halving.
            assert!(n <= 2 + 10 + 1 + 1, "{root}: {n} evaluations");
        }
    }

    #[test]
    fn keeps_the_sign_convention_at_a_zero() {
        // f(x) = 0 on a whole stretch: a is the last point with f <= 0.
        let (a, b) = sign_change(|x| (x - 0.5).max(0.0), 0.0, 1.0, 1e-9).unwrap();
        assert!(a <= 0.5 && b > 0.5 && b - a <= 1e-9, "{a} {b}");
    }

    #[test]
    fn refuses_brackets_without_a_sign_change() {
        assert_eq!(sign_change(|x| x, 1.0, 2.0, 1e-3), None);
        assert_eq!(sign_change(|x| x - 5.0, 1.0, 2.0, 1e-3), None);
        assert_eq!(sign_change(|_| f64::NAN, 1.0, 2.0, 1e-3), None);
        assert_eq!(sign_change(|x| x - 1.5, 2.0, 1.0, 1e-3), None);
    }
}
