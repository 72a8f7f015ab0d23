//! C `printf` number formats that LinuxCNC's error messages use (`%.4f`, `%.4g`).

use alloc::format;
use alloc::string::String;

/// `%.4f`.
pub fn f4(v: f64) -> String {
    format!("{v:.4}")
}

/// `%.4g`: four significant digits, trailing zeros removed, exponent form outside 1e-5..1e4.
pub fn g4(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let exp = libm::floor(libm::log10(v.abs())) as i32;
    // Rounding may carry into the next decade (9.99995 -> 10.00).
    let rounded: f64 = format!("{v:.3e}").parse().unwrap_or(v);
    let exp = if rounded.abs() >= libm::pow(10.0, f64::from(exp + 1)) {
        exp + 1
    } else {
        exp
    };
    if !(-4..4).contains(&exp) {
        let s = format!("{v:.3e}");
        let (mantissa, e) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = trim_zeros(mantissa);
        let e: i32 = e.parse().unwrap_or(0);
        let sign = if e < 0 { '-' } else { '+' };
        return format!("{mantissa}e{sign}{:02}", e.abs());
    }
    let decimals = (3 - exp).max(0) as usize;
    trim_zeros(&format!("{v:.decimals$}"))
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        String::from(s.trim_end_matches('0').trim_end_matches('.'))
    } else {
        String::from(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_printf() {
        assert_eq!(g4(0.028568), "0.02857");
        assert_eq!(g4(2.857), "2.857");
        assert_eq!(g4(3.0), "3");
        assert_eq!(g4(0.3), "0.3");
        assert_eq!(g4(0.2857), "0.2857");
        assert_eq!(g4(0.002857), "0.002857");
        assert_eq!(g4(12345.0), "1.234e+04");
        assert_eq!(g4(0.00001234), "1.234e-05");
        assert_eq!(g4(9.99996), "10");
        assert_eq!(f4(24.98571), "24.9857");
    }
}
