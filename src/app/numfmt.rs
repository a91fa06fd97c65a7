//! Number formatting for SVG and other text output.
//!
//! [`Precision::Shortest`] writes the shortest decimal that reads back to the same f64 (Rust's
//! `{}` / `{:e}` formatting of f64 already produces the shortest round-trip digit string; this
//! module only chooses between positional and exponent notation with JavaScript's rule,
//! positional for 1e-6 ≤ |x| < 1e21 and exponent notation outside, so that `1e-300` is not
//! written with 300 zeros). [`Precision::Significant`] rounds to a number of
//! significant digits and drops trailing zeros. Output is valid SVG number syntax
//! (`-?digits(.digits)?(e-?digits)?`): never `212.15999999999997` (that is not the shortest
//! round-trip form of any f64 a user typed as 212.16), never `-0` (written `0`), never a leading
//! `+` or a trailing `.`.
//!
//! Non-finite values have no SVG syntax: [`format_number`] returns an error for them, so no NaN
//! can slip into a file.

use std::fmt::Write as _;

/// How many digits to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Precision {
    /// The shortest decimal that parses back to the same f64.
    #[default]
    Shortest,
    /// At most this many significant digits (1..=17; 0 is treated as 1), trailing zeros removed.
    Significant(u32),
}

/// A value that has no SVG number syntax.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot write {0} as a number")]
pub struct NonFiniteNumber(pub f64);

/// Formats `x` (finite) per `precision`; see the module documentation for the syntax.
pub fn format_number(x: f64, precision: Precision) -> Result<String, NonFiniteNumber> {
    let mut s = String::new();
    write_number(&mut s, x, precision)?;
    Ok(s)
}

/// [`format_number`] with the shortest round-trip precision.
pub fn fmt_shortest(x: f64) -> Result<String, NonFiniteNumber> {
    format_number(x, Precision::Shortest)
}

/// Appends `x` formatted per `precision` to `out`.
pub fn write_number(out: &mut String, x: f64, precision: Precision) -> Result<(), NonFiniteNumber> {
    if !x.is_finite() {
        return Err(NonFiniteNumber(x));
    }
    let sci = match precision {
        Precision::Shortest => format!("{:e}", x),
        Precision::Significant(d) => {
            let d = d.clamp(1, 17) as usize;
            format!("{:.*e}", d - 1, x)
        }
    };
    // `sci` is "-?D(.DDD)?e-?N".
    let (mant, exp) = match sci.split_once('e') {
        Some(p) => p,
        None => (sci.as_str(), "0"),
    };
    let exp: i32 = exp.parse().unwrap_or(0);
    let neg = mant.starts_with('-');
    let mant = mant.trim_start_matches('-');
    let mut digits: String = mant.chars().filter(|c| c.is_ascii_digit()).collect();
    while digits.len() > 1 && digits.ends_with('0') {
        digits.pop();
    }
    if digits.chars().all(|c| c == '0') {
        out.push('0');
        return Ok(());
    }
    // value = 0.d1d2d3… × 10^(exp + 1)
    let point = exp + 1;
    let positional = positional(&digits, point);
    let exponent = exponential(&digits, exp);
    if neg {
        out.push('-');
    }
    // JavaScript's Number-to-string rule: positional for 1e-6 ≤ |x| < 1e21, else exponent.
    if (-6..=20).contains(&exp) {
        out.push_str(&positional);
    } else {
        out.push_str(&exponent);
    }
    Ok(())
}

/// Digits `d1 d2 …` with the decimal point after `point` digits (may be ≤ 0 or > len).
fn positional(digits: &str, point: i32) -> String {
    let n = digits.len() as i32;
    let mut s = String::with_capacity(digits.len() + 4);
    if point <= 0 {
        s.push_str("0.");
        for _ in 0..(-point) {
            s.push('0');
        }
        s.push_str(digits);
    } else if point >= n {
        s.push_str(digits);
        for _ in 0..(point - n) {
            s.push('0');
        }
    } else {
        let (a, b) = digits.split_at(point as usize);
        s.push_str(a);
        s.push('.');
        s.push_str(b);
    }
    s
}

/// `d1.d2d3…e<exp>`.
fn exponential(digits: &str, exp: i32) -> String {
    let mut s = String::with_capacity(digits.len() + 6);
    let (first, rest) = digits.split_at(1);
    s.push_str(first);
    if !rest.is_empty() {
        s.push('.');
        s.push_str(rest);
    }
    let _ = write!(s, "e{exp}");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sh(x: f64) -> String {
        fmt_shortest(x).expect("finite")
    }

    #[test]
    fn plain_values() {
        assert_eq!(sh(0.0), "0");
        assert_eq!(sh(-0.0), "0");
        assert_eq!(sh(1.0), "1");
        assert_eq!(sh(-2.5), "-2.5");
        assert_eq!(sh(212.16), "212.16");
        assert_eq!(sh(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(sh(100.0), "100");
        assert_eq!(sh(0.001), "0.001");
    }

    #[test]
    fn exponents_when_shorter() {
        assert_eq!(sh(1e-300), "1e-300");
        assert_eq!(sh(1e21), "1e21");
        assert_eq!(sh(-1.5e-7), "-1.5e-7");
        assert_eq!(sh(123456789.0), "123456789");
        assert_eq!(sh(1e5), "100000");
        assert_eq!(sh(1e6), "1000000");
        assert_eq!(sh(1e-6), "0.000001");
        assert_eq!(sh(1e-7), "1e-7");
        assert_eq!(sh(1e20), "100000000000000000000");
        assert_eq!(sh(f64::MIN_POSITIVE), "2.2250738585072014e-308");
        assert_eq!(sh(5e-324), "5e-324");
        assert_eq!(sh(f64::MAX), "1.7976931348623157e308");
    }

    #[test]
    fn significant_digits() {
        let f = |x, d| format_number(x, Precision::Significant(d)).expect("finite");
        assert_eq!(f(212.15999999999997, 6), "212.16");
        assert_eq!(f(1.23456789, 3), "1.23");
        assert_eq!(f(0.000123456, 2), "0.00012");
        assert_eq!(f(999.96, 3), "1000");
        assert_eq!(f(-0.0, 4), "0");
        assert_eq!(f(1234.0, 1), "1000");
        assert_eq!(f(1.5e-300, 3), "1.5e-300");
        assert_eq!(f(1.0, 0), "1");
    }

    #[test]
    fn non_finite_is_an_error() {
        assert!(fmt_shortest(f64::NAN).is_err());
        assert!(fmt_shortest(f64::INFINITY).is_err());
        assert!(fmt_shortest(f64::NEG_INFINITY).is_err());
    }

    proptest::proptest! {
        #[test]
        fn shortest_round_trips(bits in proptest::num::u64::ANY) {
            let x = f64::from_bits(bits);
            if x.is_finite() {
                let s = sh(x);
                let back: f64 = s.parse().expect("parses");
                proptest::prop_assert!(back == x, "{} -> {} -> {}", x, s, back);
                // The same digits as Rust's own Display / LowerExp (a second implementation).
                let y = if x == 0.0 { 0.0 } else { x };
                let rust = if y != 0.0 && (y.abs() < 1e-6 || y.abs() >= 1e21) {
                    format!("{:e}", y)
                } else {
                    format!("{}", y)
                };
                proptest::prop_assert_eq!(s, rust);
            }
        }

        #[test]
        fn significant_is_close(x in -1e12f64..1e12, d in 1u32..17) {
            let s = format_number(x, Precision::Significant(d)).expect("finite");
            let back: f64 = s.parse().expect("parses");
            let tol = 10f64.powi(1 - d as i32) * x.abs() * 0.5 + f64::MIN_POSITIVE;
            proptest::prop_assert!((back - x).abs() <= tol * (1.0 + 1e-12), "{} -> {}", x, s);
        }
    }
}
