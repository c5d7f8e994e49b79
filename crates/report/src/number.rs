//! Number formatting for humans ([`NumberFormat`]) and for machines
//! ([`format_round_trip`]).
//!
//! The significant-digit style follows C's `%g`: a value is rounded to the
//! chosen number of significant digits, written in fixed notation when its
//! decimal exponent lies in a readable window and in exponent notation
//! (`5.042e-05`, `1.235e+08`) otherwise; trailing zeros are removed.

/// Largest number of significant digits that carries information for an `f64`.
const MAX_SIGNIFICANT: usize = 17;

/// How a number is written for people: significant digits or fixed decimals.
///
/// Non-finite values are written `NaN`, `inf` and `-inf`; negative zero (and a
/// negative value that rounds to zero) is written without its sign.
///
/// ```
/// use ambkit_report::NumberFormat;
///
/// let four = NumberFormat::significant(4);
/// assert_eq!(four.format(5.0421e-5), "5.042e-05");
/// assert_eq!(four.format(9.9996), "10");
/// assert_eq!(four.format(123456789.0), "1.235e+08");
/// assert_eq!(NumberFormat::significant(8).format(1.99700251), "1.9970025");
/// assert_eq!(NumberFormat::fixed(2).format(0.5), "0.50");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NumberFormat {
    style: Style,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Style {
    Significant {
        digits: usize,
        trim_zeros: bool,
        min_fixed_exponent: i32,
        max_fixed_exponent: Option<i32>,
    },
    Fixed {
        decimals: usize,
    },
}

impl Default for NumberFormat {
    /// Six significant digits, like `%g`.
    fn default() -> Self {
        NumberFormat::significant(6)
    }
}

impl NumberFormat {
    /// Rounds to `digits` significant digits (clamped to 1..=17).
    ///
    /// Fixed notation is used while the decimal exponent `X` of the rounded
    /// value satisfies `-4 <= X < digits` (the `%g` rule); outside that window
    /// the value is written as `d.ddde±XX`. Trailing zeros are removed.
    pub fn significant(digits: usize) -> Self {
        NumberFormat {
            style: Style::Significant {
                digits: digits.clamp(1, MAX_SIGNIFICANT),
                trim_zeros: true,
                min_fixed_exponent: -4,
                max_fixed_exponent: None,
            },
        }
    }

    /// Writes exactly `decimals` digits after the point (clamped to 0..=17).
    ///
    /// Values of magnitude 1e15 and above, whose integer digits would be noise,
    /// fall back to 15 significant digits in exponent notation.
    pub fn fixed(decimals: usize) -> Self {
        NumberFormat {
            style: Style::Fixed {
                decimals: decimals.min(MAX_SIGNIFICANT),
            },
        }
    }

    /// Keeps trailing zeros (`1.500` rather than `1.5` at four digits), which
    /// lines up the digits of a column. No effect on [`NumberFormat::fixed`].
    pub fn keep_trailing_zeros(mut self) -> Self {
        if let Style::Significant { trim_zeros, .. } = &mut self.style {
            *trim_zeros = false;
        }
        self
    }

    /// Sets the window of decimal exponents `min..=max` written in fixed
    /// notation (default `-4..=digits-1`). For example `fixed_exponents(-4, 5)`
    /// at four digits writes `12000` instead of `1.2e+04`. No effect on
    /// [`NumberFormat::fixed`].
    pub fn fixed_exponents(mut self, min: i32, max: i32) -> Self {
        if let Style::Significant {
            min_fixed_exponent,
            max_fixed_exponent,
            ..
        } = &mut self.style
        {
            *min_fixed_exponent = min;
            *max_fixed_exponent = Some(max);
        }
        self
    }

    /// Formats one value.
    pub fn format(&self, value: f64) -> String {
        if let Some(special) = non_finite(value) {
            return special.to_string();
        }
        let text = match self.style {
            Style::Significant {
                digits,
                trim_zeros,
                min_fixed_exponent,
                max_fixed_exponent,
            } => {
                let max = max_fixed_exponent.unwrap_or(digits as i32 - 1);
                significant(value, digits, trim_zeros, min_fixed_exponent, max)
            }
            Style::Fixed { decimals } => {
                if value.abs() >= 1e15 {
                    significant(value, 15, true, 0, -1)
                } else {
                    format!("{value:.decimals$}")
                }
            }
        };
        drop_negative_zero(text)
    }
}

/// Round-off tolerance of human output: a value smaller in magnitude than this
/// fraction of the scale of its quantity (the largest magnitude among the values it
/// is shown with) is printed as 0, e.g. `1e-14 N` next to `192 N`. JSON and CSV
/// output keep every value as computed.
pub const ROUND_OFF: f64 = 1e-12;

/// Relative tolerance for eigenvalues, which carry the error of the eigen solver:
/// `n` ulps of the matrix norm for simple eigenvalues, but about the square root of
/// the machine epsilon (1.5e-8) for a double one, such as the two zero eigenvalues
/// of a free rigid-body mode (printed as `+-2.8e-7` next to `188`). A real or
/// imaginary part smaller than this fraction of the largest eigenvalue magnitude is
/// printed as 0.
pub const EIGEN_ROUND_OFF: f64 = 1e-8;

/// `value`, or 0 when it is round-off: `|value| <= relative * scale`.
///
/// ```
/// use ambkit_report::number::{ROUND_OFF, round_off};
/// assert_eq!(round_off(3.6e-15, 192.0, ROUND_OFF), 0.0);
/// assert_eq!(round_off(0.5, 192.0, ROUND_OFF), 0.5);
/// ```
pub fn round_off(value: f64, scale: f64, relative: f64) -> f64 {
    if value.is_finite() && value.abs() <= relative * scale.abs() {
        0.0
    } else {
        value
    }
}

/// The largest finite magnitude of `values` (0 when there is none): the scale for
/// [`round_off`].
pub fn scale_of(values: impl IntoIterator<Item = f64>) -> f64 {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(0.0, |m, v| m.max(v.abs()))
}

/// Formats a value with the fewest digits that parse back to the same `f64`
/// (for CSV and other machine-read text).
///
/// Magnitudes in `1e-5..1e16` are written without exponent (`0.00005042`,
/// `1500`), others with one (`1e300`, `5e-324`). Non-finite values are written
/// `NaN`, `inf` and `-inf`, which common CSV readers accept.
pub fn format_round_trip(value: f64) -> String {
    if let Some(special) = non_finite(value) {
        return special.to_string();
    }
    if value == 0.0 {
        return "0".to_string();
    }
    let magnitude = value.abs();
    if (1e-5..1e16).contains(&magnitude) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

fn non_finite(value: f64) -> Option<&'static str> {
    if value.is_nan() {
        Some("NaN")
    } else if value == f64::INFINITY {
        Some("inf")
    } else if value == f64::NEG_INFINITY {
        Some("-inf")
    } else {
        None
    }
}

/// `-0`, `-0.00` and the like become their unsigned form.
fn drop_negative_zero(text: String) -> String {
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => text,
    }
}

/// `%g`-style formatting of a finite value.
fn significant(value: f64, digits: usize, trim: bool, min_exp: i32, max_exp: i32) -> String {
    if value == 0.0 {
        return if trim || digits == 1 {
            "0".to_string()
        } else {
            format!("0.{}", "0".repeat(digits - 1))
        };
    }
    // Rust's exponent formatting rounds the exact binary value correctly; the
    // digits and the exponent of the rounded value come from one place, so
    // fixed and exponent notation never disagree about rounding.
    let precision = digits - 1;
    let scientific = format!("{:.precision$e}", value.abs());
    let Some((mantissa, exponent)) = scientific.split_once('e') else {
        return format!("{value:e}");
    };
    let Ok(exponent) = exponent.parse::<i32>() else {
        return format!("{value:e}");
    };
    let digit_string: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    let body = if (min_exp..=max_exp).contains(&exponent) {
        fixed_from_digits(&digit_string, exponent, trim)
    } else {
        exponent_from_digits(&digit_string, exponent, trim)
    };
    if value < 0.0 {
        format!("-{body}")
    } else {
        body
    }
}

/// Places the decimal point in `digits` (d₁d₂…, value d₁.d₂… × 10^exponent).
fn fixed_from_digits(digits: &str, exponent: i32, trim: bool) -> String {
    let mut text = if exponent >= 0 {
        let integer_len = exponent as usize + 1;
        if digits.len() <= integer_len {
            format!("{digits}{}", "0".repeat(integer_len - digits.len()))
        } else {
            format!("{}.{}", &digits[..integer_len], &digits[integer_len..])
        }
    } else {
        let leading_zeros = (-exponent - 1) as usize;
        format!("0.{}{digits}", "0".repeat(leading_zeros))
    };
    if trim {
        trim_fraction(&mut text);
    }
    text
}

fn exponent_from_digits(digits: &str, exponent: i32, trim: bool) -> String {
    let mut mantissa = match digits.split_at_checked(1) {
        Some((first, rest)) if !rest.is_empty() => format!("{first}.{rest}"),
        _ => digits.to_string(),
    };
    if trim {
        trim_fraction(&mut mantissa);
    }
    format!("{mantissa}e{exponent:+03}")
}

/// Removes trailing zeros after a decimal point, and the point if it is left bare.
fn trim_fraction(text: &mut String) {
    if text.contains('.') {
        let kept = text.trim_end_matches('0').trim_end_matches('.').len();
        text.truncate(kept);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits_edge_cases() {
        let four = NumberFormat::significant(4);
        let cases: &[(f64, &str)] = &[
            (0.0, "0"),
            (-0.0, "0"),
            (1.0, "1"),
            (-2.5, "-2.5"),
            (9.9996, "10"),
            (9.9994, "9.999"),
            (99999.0, "1e+05"),
            (123456789.0, "1.235e+08"),
            (-123456789.0, "-1.235e+08"),
            (1e-300, "1e-300"),
            (1e300, "1e+300"),
            (-1e300, "-1e+300"),
            (5.0421e-5, "5.042e-05"),
            (1e-4, "0.0001"),
            (1.234e-4, "0.0001234"),
            (1e-5, "1e-05"),
            (1234.0, "1234"),
            (12345.0, "1.234e+04"), // the exact binary value of 12345 rounds half to even
            (0.1 + 0.2, "0.3"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
            (-1e-20, "-1e-20"),
            (5e-324, "4.941e-324"),
            (f64::MAX, "1.798e+308"),
        ];
        for &(value, expected) in cases {
            assert_eq!(four.format(value), expected, "formatting {value:e}");
        }
    }

    #[test]
    fn eight_digits_keep_the_digits_given() {
        assert_eq!(NumberFormat::significant(8).format(1.9970025), "1.9970025");
        assert_eq!(NumberFormat::significant(8).format(1.99700251), "1.9970025");
        assert_eq!(
            NumberFormat::significant(8).format(123456789.0),
            "1.2345679e+08"
        );
        assert_eq!(
            NumberFormat::significant(9).format(123456789.0),
            "123456789"
        );
    }

    #[test]
    fn one_digit_and_clamped_digits() {
        assert_eq!(NumberFormat::significant(1).format(0.96), "1");
        assert_eq!(NumberFormat::significant(1).format(15.0), "2e+01");
        assert_eq!(NumberFormat::significant(0).format(3.3), "3");
        assert_eq!(
            NumberFormat::significant(99).format(0.1),
            "0.10000000000000001"
        );
    }

    #[test]
    fn trailing_zeros_kept_on_request() {
        let four = NumberFormat::significant(4).keep_trailing_zeros();
        assert_eq!(four.format(1.5), "1.500");
        assert_eq!(four.format(0.0), "0.000");
        assert_eq!(four.format(9.9996), "10.00");
        assert_eq!(four.format(2e-7), "2.000e-07");
        assert_eq!(four.format(1500.0), "1500");
    }

    #[test]
    fn fixed_exponent_window_widens_fixed_notation() {
        let four = NumberFormat::significant(4).fixed_exponents(-4, 5);
        assert_eq!(four.format(12000.0), "12000");
        assert_eq!(four.format(123456.0), "123500");
        assert_eq!(four.format(1234567.0), "1.235e+06");
        let never_fixed = NumberFormat::significant(3).fixed_exponents(0, -1);
        assert_eq!(never_fixed.format(2.0), "2e+00");
    }

    #[test]
    fn fixed_decimals() {
        assert_eq!(NumberFormat::fixed(2).format(0.5), "0.50");
        assert_eq!(NumberFormat::fixed(0).format(2.5), "2");
        assert_eq!(NumberFormat::fixed(3).format(-0.0001), "0.000");
        assert_eq!(NumberFormat::fixed(2).format(1e300), "1e+300");
        assert_eq!(NumberFormat::fixed(2).format(f64::NAN), "NaN");
    }

    #[test]
    fn round_trip_is_exact_and_short() {
        let values = [
            0.0,
            1.0,
            -1.5,
            0.1,
            1e-5,
            5.042e-5,
            1e-300,
            1e300,
            123456789.0,
            1e16,
            5e-324,
            f64::MAX,
            -2.5e-7,
        ];
        for value in values {
            let text = format_round_trip(value);
            assert_eq!(text.parse::<f64>().ok(), Some(value), "{text}");
        }
        assert_eq!(format_round_trip(1500.0), "1500");
        assert_eq!(format_round_trip(1e300), "1e300");
        assert_eq!(format_round_trip(5.042e-5), "0.00005042");
        assert_eq!(format_round_trip(-0.0), "0");
        assert_eq!(format_round_trip(f64::NEG_INFINITY), "-inf");
    }
}
