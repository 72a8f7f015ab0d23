//! Strict G-code numbers: `[+|-] (digits [. digits] | . digits)`, no exponent, no inf/nan.
//!
//! Values are exact to the last digit of the source: short numbers (at most 19
//! digits, mantissa below 2^53, at most 22 decimals) take Clinger's fast path, one correctly
//! rounded division of two exactly representable values; longer ones go to the standard
//! library's correctly rounded parser.

use alloc::vec::Vec;

/// Why a number could not be read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NumberError {
    /// No digit where a number was expected.
    NoDigits,
    /// Digits that do not form a finite f64 (e.g. 400 digits before the point).
    OutOfRange,
}

/// A number read from the start of a byte slice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scanned {
    /// The value.
    pub value: f64,
    /// How many bytes it took, including any embedded blanks.
    pub len: usize,
    /// Whether the source had a decimal point.
    pub has_point: bool,
}

const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

#[inline]
fn is_blank(b: u8) -> bool {
    b == b' ' || b == b'\t'
}

/// Digits and point seen so far.
#[derive(Default)]
struct Digits {
    /// The digits as an integer (wraps beyond 19 digits; then the slow path is taken).
    mantissa: u64,
    digits: u32,
    frac_digits: u32,
    has_point: bool,
}

impl Digits {
    /// Consumes a run of digits and at most one point from `i`; returns where it stopped.
    #[inline]
    fn run(&mut self, input: &[u8], mut i: usize) -> usize {
        while let Some(&c) = input.get(i) {
            let d = c.wrapping_sub(b'0');
            if d < 10 {
                self.digits += 1;
                self.frac_digits += u32::from(self.has_point);
                self.mantissa = self.mantissa.wrapping_mul(10).wrapping_add(u64::from(d));
            } else if c == b'.' && !self.has_point {
                self.has_point = true;
            } else {
                break;
            }
            i += 1;
        }
        i
    }
}

/// Reads a strict number at the start of `input`.
///
/// With `blanks` (RS274/LinuxCNC rule) spaces and tabs may appear between the sign, digits and
/// point; trailing blanks are not consumed.
pub fn scan_number(input: &[u8], blanks: bool) -> Result<Scanned, NumberError> {
    // Blanks inside a number are rare even where they are allowed: read it compactly and take
    // the general path only when a blank is followed by more of the number.
    if let Some(n) = scan_compact(input) {
        let after = &input[n.len..];
        let continues = blanks
            && after.first().is_some_and(|&b| is_blank(b))
            && after
                .iter()
                .find(|&&b| !is_blank(b))
                .is_some_and(|&b| b.is_ascii_digit() || b == b'.' && !n.has_point);
        if !continues {
            return Ok(n);
        }
    }
    scan_general(input, blanks)
}

/// Appends the digits at `input[*i..]` to `mantissa` (wrapping; callers bound the count) and
/// returns how many there were.
#[inline]
fn digit_run(input: &[u8], i: &mut usize, mantissa: &mut u64) -> usize {
    let start = *i;
    while let Some(d) = input
        .get(*i)
        .map(|b| b.wrapping_sub(b'0'))
        .filter(|d| *d < 10)
    {
        *mantissa = mantissa.wrapping_mul(10).wrapping_add(u64::from(d));
        *i += 1;
    }
    *i - start
}

/// A number without blanks and with at most 19 digits, or `None`.
#[inline]
fn scan_compact(input: &[u8]) -> Option<Scanned> {
    let mut i = 0;
    let negative = match input.first() {
        Some(b'-') => {
            i = 1;
            true
        }
        Some(b'+') => {
            i = 1;
            false
        }
        _ => false,
    };
    let mut mantissa: u64 = 0;
    let int_digits = digit_run(input, &mut i, &mut mantissa);
    let has_point = input.get(i) == Some(&b'.');
    let frac_digits = if has_point {
        i += 1;
        digit_run(input, &mut i, &mut mantissa)
    } else {
        0
    };
    let digits = int_digits + frac_digits;
    if digits == 0 || digits > 19 || mantissa > (1u64 << 53) || frac_digits > 22 {
        return None;
    }
    let value = mantissa as f64 / POW10[frac_digits];
    Some(Scanned {
        value: if negative { -value } else { value },
        len: i,
        has_point,
    })
}

/// The general scanner: blanks between the parts (RS274), any number of digits.
fn scan_general(input: &[u8], blanks: bool) -> Result<Scanned, NumberError> {
    let skip = |mut i: usize| {
        while blanks && input.get(i).is_some_and(|&b| is_blank(b)) {
            i += 1;
        }
        i
    };
    let mut i = 0;
    let mut negative = false;
    if let Some(&c) = input.first()
        && (c == b'+' || c == b'-')
    {
        negative = c == b'-';
        i = skip(1);
    }
    let mut d = Digits::default();
    let mut end = d.run(input, i);
    loop {
        let next = skip(end);
        let more = input
            .get(next)
            .is_some_and(|&c| c.is_ascii_digit() || c == b'.' && !d.has_point);
        if next == end || !more {
            break;
        }
        end = d.run(input, next);
    }
    if d.digits == 0 {
        return Err(NumberError::NoDigits);
    }
    let value = if d.digits <= 19 && d.mantissa <= (1u64 << 53) && d.frac_digits <= 22 {
        d.mantissa as f64 / POW10[d.frac_digits as usize]
    } else {
        slow_parse(&input[..end])?
    };
    Ok(Scanned {
        value: if negative { -value } else { value },
        len: end,
        has_point: d.has_point,
    })
}

/// Correctly rounded parse of a long number through `core::str::parse`.
fn slow_parse(text: &[u8]) -> Result<f64, NumberError> {
    let cleaned: Vec<u8> = text
        .iter()
        .copied()
        .filter(|&b| b.is_ascii_digit() || b == b'.')
        .collect();
    let s = core::str::from_utf8(&cleaned).map_err(|_| NumberError::NoDigits)?;
    let v: f64 = s.parse().map_err(|_| NumberError::NoDigits)?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(NumberError::OutOfRange)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn num(s: &str) -> f64 {
        scan_number(s.as_bytes(), false).unwrap().value
    }

    #[test]
    fn exact_to_the_last_digit() {
        for s in [
            "0",
            "1",
            "1.",
            ".5",
            "-0.001",
            "+12.3456789",
            "1234.5678",
            "0.1",
            "0.3",
            "123456789.123456789",
            "99999999999999999999.5",
            "0.000000000000000000000000001",
            "3.14159265358979323846264338327950288",
        ] {
            let want: f64 = s.trim_start_matches('+').parse().unwrap();
            assert_eq!(num(s).to_bits(), want.to_bits(), "{s}");
        }
    }

    #[test]
    fn strict_grammar() {
        assert_eq!(scan_number(b"1e5", false).unwrap().len, 1);
        assert_eq!(scan_number(b"inf", false), Err(NumberError::NoDigits));
        assert_eq!(scan_number(b"nan", false), Err(NumberError::NoDigits));
        assert_eq!(scan_number(b".", false), Err(NumberError::NoDigits));
        assert_eq!(scan_number(b"-", false), Err(NumberError::NoDigits));
        assert_eq!(scan_number(b"1.2.3", false).unwrap().len, 3);
        let big = alloc::format!("1{}", "0".repeat(400));
        assert_eq!(
            scan_number(big.as_bytes(), false),
            Err(NumberError::OutOfRange)
        );
    }

    #[test]
    fn blanks_inside_numbers_in_rs274_mode() {
        let s = scan_number(b"+0. 12 34y", true).unwrap();
        assert_eq!(s.value, 0.1234);
        assert_eq!(s.len, 9);
        assert_eq!(scan_number(b"- 1 0 . 5 ", true).unwrap().value, -10.5);
        assert_eq!(scan_number(b"1 0", false).unwrap().value, 1.0);
    }

    #[test]
    fn negative_zero_keeps_its_sign() {
        assert!(num("-0.0").is_sign_negative());
    }

    proptest::proptest! {
        #[test]
        fn round_trips_shortest_repr(v in proptest::num::f64::NORMAL | proptest::num::f64::ZERO) {
            let text = alloc::format!("{}", v);
            if !text.contains('e') {
                proptest::prop_assert_eq!(num(&text).to_bits(), v.to_bits());
            }
        }

        #[test]
        fn fixed_decimals_match_std(int in 0u64..10_000_000, frac in 0u64..10_000_000, places in 1usize..8) {
            let text = alloc::format!("{int}.{frac:0places$}");
            let want: f64 = text.parse().unwrap();
            proptest::prop_assert_eq!(num(&text).to_bits(), want.to_bits());
        }
    }
}
