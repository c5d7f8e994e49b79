//! Physical quantities on the command line: every option that takes one reads it
//! here, through the model crate's unit parser, with its dimension checked. A bare
//! number is read in the option's documented unit ([`Bare`]); a number with a unit is
//! converted (`--duration "500 ms"`, `--x "-0.3..0.3 mm"`). Errors quote what was
//! typed and name the dimension expected.

use ambkit_model::units::{Dimension, parse_quantity, parse_unit};

use crate::error::CliError;

/// How a bare number (no unit) is read: its unit's name and the factor to SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bare {
    /// The unit a bare number is in, for messages ("s", "Hz", "deg", "rpm").
    pub unit: &'static str,
    /// SI value of one bare unit.
    pub factor: f64,
}

impl Bare {
    /// Bare numbers are SI (or Hz for a frequency): factor 1.
    pub const fn si(unit: &'static str) -> Self {
        Self { unit, factor: 1.0 }
    }
    /// Bare numbers are degrees.
    pub const DEGREES: Self = Self {
        unit: "deg",
        factor: std::f64::consts::PI / 180.0,
    };
    /// Bare numbers are revolutions per minute (of an angular velocity in rad/s).
    pub const RPM: Self = Self {
        unit: "rpm",
        factor: std::f64::consts::PI / 30.0,
    };
}

/// Reads `text` as a quantity of dimension `dim` (a bare number in `bare`), any
/// finite value.
pub fn value(flag: &str, text: &str, dim: Dimension, bare: Bare) -> Result<f64, CliError> {
    let t = text.trim();
    let parsed = match t.parse::<f64>() {
        Ok(v) => Ok(v * bare.factor),
        Err(_) => parse_quantity(t, dim).map_err(|e| e.to_string()),
    };
    match parsed {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(CliError::argument(
            format!("{flag} {text:?} is not a finite {}", noun(dim)),
            example(flag, dim, bare),
        )),
        Err(e) => Err(CliError::argument(
            format!("{flag} {text:?}: {e}"),
            example(flag, dim, bare),
        )),
    }
}

/// Reads `text` as a finite quantity > 0 of dimension `dim`.
pub fn positive(flag: &str, text: &str, dim: Dimension, bare: Bare) -> Result<f64, CliError> {
    let v = value(flag, text, dim, bare)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(CliError::argument(
            format!("{flag} {text:?} must be a positive {}", noun(dim)),
            example(flag, dim, bare),
        ))
    }
}

/// What a dimension is called in a sentence ("time", "frequency").
fn noun(dim: Dimension) -> String {
    dim.name()
        .filter(|_| dim != Dimension::DIMENSIONLESS)
        .unwrap_or("number")
        .to_string()
}

/// The help of a bad quantity: how bare numbers are read and an example with a unit.
fn example(flag: &str, dim: Dimension, bare: Bare) -> String {
    let with_unit = dim
        .examples()
        .iter()
        .find(|e| e.starts_with('"'))
        .copied()
        .unwrap_or("\"1\"");
    format!(
        "give a number in {} (e.g. {flag} 2) or a {} with a unit (e.g. {flag} {with_unit})",
        bare.unit,
        noun(dim)
    )
}

/// The unit part of a quantity text (`"20000rpm"` -> `"rpm"`), if it has a number first.
fn unit_of(text: &str) -> Option<&str> {
    let t = text.trim();
    (1..=t.len())
        .rev()
        .filter(|&i| t.is_char_boundary(i))
        .find(|&i| t[..i].trim().parse::<f64>().is_ok())
        .map(|i| t[i..].trim())
        .filter(|u| !u.is_empty())
}

/// The two ends of a range `"a..b"` of dimension `dim`, in SI. A bare end takes the
/// other end's unit (`"-0.3..0.3 mm"` is -0.3 mm to 0.3 mm, `"0..20000rpm"` is rpm at
/// both ends); when neither end has a unit both are in `bare`.
pub fn range_ends(
    flag: &str,
    text: &str,
    dim: Dimension,
    bare: Bare,
) -> Result<(f64, f64), CliError> {
    let help = format!(
        "write {flag} \"a..b\" with a unit on either end, e.g. {flag} \"{}\"; bare numbers are {}",
        range_example(dim),
        bare.unit
    );
    let Some((lo, hi)) = text.split_once("..") else {
        return Err(CliError::argument(
            format!("{flag} {text:?} needs two ends separated by `..`"),
            help,
        ));
    };
    let unit = unit_of(hi).or_else(|| unit_of(lo));
    let end = |which: &str, end: &str| -> Result<f64, CliError> {
        let t = end.trim();
        let result = match (t.parse::<f64>(), unit) {
            (Ok(v), None) => Ok(v * bare.factor),
            (Ok(v), Some(u)) => parse_quantity(&format!("{v} {u}"), dim).map_err(|e| e.to_string()),
            (Err(_), _) => parse_quantity(t, dim).map_err(|e| e.to_string()),
        };
        match result {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(CliError::argument(
                format!("{flag} {text:?}: the range {which} is not finite"),
                help.clone(),
            )),
            Err(e) => Err(CliError::argument(
                format!("{flag} {text:?}: range {which}: {e}"),
                help.clone(),
            )),
        }
    };
    let (a, b) = (end("start", lo)?, end("end", hi)?);
    if b <= a {
        return Err(CliError::argument(
            format!("{flag} {text:?}: the range is empty (the end must exceed the start)"),
            help,
        ));
    }
    Ok((a, b))
}

fn range_example(dim: Dimension) -> &'static str {
    if dim == Dimension::LENGTH {
        "-0.3..0.3 mm"
    } else if dim == Dimension::ANGULAR_VELOCITY {
        "0..20000 rpm"
    } else if dim == Dimension::FREQUENCY {
        "1 kHz..100 kHz"
    } else if dim == Dimension::STIFFNESS {
        "1e5..1e9 N/m"
    } else {
        "1..10"
    }
}

/// A frequency limit (Hz) in the unit of what the user typed (`"10 kHz"` -> kHz,
/// `"6000 rad/s"` -> rad/s), for messages about a frequency option: `(value, unit)`.
pub fn frequency_in_unit_of(typed: &str, hz: f64) -> (f64, String) {
    let t = typed.trim();
    if t.parse::<f64>().is_ok() {
        return (hz, "Hz".into());
    }
    match unit_of(t).map(|u| (u, parse_unit(u))) {
        Some((u, Ok(unit))) if unit.dimension() == Dimension::FREQUENCY => {
            (hz / unit.scale(), u.to_string())
        }
        Some((u, Ok(unit))) if unit.dimension() == Dimension::ANGULAR_VELOCITY => (
            2.0 * std::f64::consts::PI * hz / unit.scale(),
            u.to_string(),
        ),
        _ => (hz, "Hz".into()),
    }
}

/// A comma-separated list of quantities of dimension `dim` (bare numbers in
/// `bare`): `"1 A, -2.5, 300 mA"`, exactly `count` of them, each finite. `what` names
/// the items in messages ("coil currents").
pub fn list(
    flag: &str,
    text: &str,
    dim: Dimension,
    bare: Bare,
    count: usize,
    what: &str,
) -> Result<Vec<f64>, CliError> {
    let items: Vec<&str> = text.split(',').map(str::trim).collect();
    if items.len() != count {
        return Err(CliError::argument(
            format!(
                "{flag} {text:?} has {} values, but {count} {what} are needed",
                items.len()
            ),
            format!(
                "give {count} values separated by commas, in {} or with a unit (e.g. \"1.5 A\")",
                bare.unit
            ),
        ));
    }
    items
        .iter()
        .enumerate()
        .map(|(k, item)| {
            value(flag, item, dim, bare).map_err(|e| {
                CliError::argument(
                    format!("{flag} {text:?}: value {} ({item:?}): {}", k + 1, inner(&e)),
                    format!(
                        "give {count} finite values separated by commas, in {} or with a unit",
                        bare.unit
                    ),
                )
            })
        })
        .collect()
}

/// The message of an argument error without its flag prefix.
fn inner(e: &CliError) -> String {
    let text = e.to_string();
    match text.split_once(": ") {
        Some((_, rest)) => rest.to_string(),
        None => match text.split_once(" is ") {
            Some((_, rest)) => format!("is {rest}"),
            None => text,
        },
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, reason = "tests fail loudly by design")]

    use super::*;

    #[test]
    fn bare_range_ends_take_the_other_ends_unit() {
        let (a, b) = range_ends("--x", "-0.3..0.3 mm", Dimension::LENGTH, Bare::si("m")).unwrap();
        assert!((a + 3e-4).abs() < 1e-15 && (b - 3e-4).abs() < 1e-15);
        let (a, b) = range_ends("--x", "-0.3 mm..0.3", Dimension::LENGTH, Bare::si("m")).unwrap();
        assert!((a + 3e-4).abs() < 1e-15 && (b - 3e-4).abs() < 1e-15);
        let (a, b) = range_ends("--x", "-3e-4..3e-4", Dimension::LENGTH, Bare::si("m")).unwrap();
        assert_eq!((a, b), (-3e-4, 3e-4));
        assert!(range_ends("--x", "1..0 mm", Dimension::LENGTH, Bare::si("m")).is_err());
        assert!(range_ends("--x", "0..1 s", Dimension::LENGTH, Bare::si("m")).is_err());
    }

    #[test]
    fn quantities_take_units_and_bare_numbers() {
        let t = |s| positive("--duration", s, Dimension::TIME, Bare::si("s"));
        assert!((t("500 ms").unwrap() - 0.5).abs() < 1e-15);
        assert_eq!(t("2").unwrap(), 2.0);
        let e = t("5 mm").unwrap_err().to_string();
        assert!(e.contains("\"5 mm\"") && e.contains("time"), "{e}");
        assert!(t("0").is_err() && t("1e999").is_err() && t("-1").is_err());
        let deg = positive("--gain-step", "2", Dimension::ANGLE, Bare::DEGREES).unwrap();
        assert!((deg - 2f64.to_radians()).abs() < 1e-15);
    }

    #[test]
    fn frequency_limits_follow_the_typed_unit() {
        let (v, u) = frequency_in_unit_of("10 kHz", 5000.0);
        assert!((v - 5.0).abs() < 1e-12 && u == "kHz");
        let (v, u) = frequency_in_unit_of("6000 rad/s", 1000.0);
        assert!((v - 2000.0 * std::f64::consts::PI).abs() < 1e-9 && u == "rad/s");
        assert_eq!(frequency_in_unit_of("700", 5000.0), (5000.0, "Hz".into()));
    }

    #[test]
    fn lists_count_and_name_the_bad_value() {
        let v = list(
            "--currents",
            "1 A, -2, 300 mA",
            Dimension::CURRENT,
            Bare::si("A"),
            3,
            "coil currents",
        )
        .unwrap();
        assert!((v[2] - 0.3).abs() < 1e-15 && v[1] == -2.0);
        let e = list(
            "--currents",
            "1, NaN",
            Dimension::CURRENT,
            Bare::si("A"),
            2,
            "coil currents",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("value 2") && e.contains("NaN") && !e.contains("has 2 values"),
            "{e}"
        );
        let e = list(
            "--currents",
            "1, 2",
            Dimension::CURRENT,
            Bare::si("A"),
            3,
            "coil currents",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("has 2 values, but 3 coil currents"), "{e}");
    }
}
