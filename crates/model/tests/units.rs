//! Quantities with units: round trips through formatted strings, and dimension errors.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use ambkit_model::units::{Dimension, UnitError, parse_quantity, parse_unit};
use proptest::prelude::*;

const PREFIXES: &[(&str, i32)] = &[
    ("", 0),
    ("k", 3),
    ("M", 6),
    ("G", 9),
    ("m", -3),
    ("u", -6),
    ("µ", -6),
    ("n", -9),
    ("p", -12),
    ("c", -2),
    ("da", 1),
];

const UNITS: &[(&str, Dimension)] = &[
    ("m", Dimension::LENGTH),
    ("s", Dimension::TIME),
    ("Hz", Dimension::FREQUENCY),
    ("N", Dimension::FORCE),
    ("A", Dimension::CURRENT),
    ("V", Dimension::VOLTAGE),
    ("H", Dimension::INDUCTANCE),
    ("T", Dimension::MAGNETIC_FLUX_DENSITY),
    ("Wb", Dimension::MAGNETIC_FLUX),
    ("Ohm", Dimension::RESISTANCE),
    ("N/m", Dimension::STIFFNESS),
    ("N s/m", Dimension::DAMPING),
    ("A/m", Dimension::MAGNETIC_FIELD_STRENGTH),
];

fn exact_pow10(p: i32) -> f64 {
    format!("1e{p}").parse().unwrap_or(f64::NAN)
}

proptest! {
    /// Formatting `x` as "{x / 10^p} {prefix}{unit}" and parsing it back recovers x
    /// to a relative error of 1e-15.
    #[test]
    fn prefixed_quantity_round_trips(
        mantissa in -1e6f64..1e6,
        prefix in 0..PREFIXES.len(),
        unit in 0..UNITS.len(),
        scientific in any::<bool>(),
    ) {
        prop_assume!(mantissa.abs() > 1e-9);
        let (prefix, p) = PREFIXES[prefix];
        let (unit, dim) = UNITS[unit];
        let text = if scientific { format!("{mantissa:e} {prefix}{unit}") } else { format!("{mantissa} {prefix}{unit}") };
        let expected = mantissa * exact_pow10(p);
        let got = parse_quantity(&text, dim).unwrap();
        prop_assert!((got - expected).abs() <= 1e-15 * expected.abs(), "{text}: {got} vs {expected}");
    }

    /// Squared prefixed lengths scale by the square of the prefix.
    #[test]
    fn prefixed_area_round_trips(mantissa in 1e-3f64..1e3, prefix in 0..PREFIXES.len()) {
        let (prefix, p) = PREFIXES[prefix];
        let text = format!("{mantissa} {prefix}m^2");
        let expected = mantissa * exact_pow10(2 * p);
        let got = parse_quantity(&text, Dimension::AREA).unwrap();
        prop_assert!((got - expected).abs() <= 1e-15 * expected.abs(), "{text}: {got} vs {expected}");
    }
}

#[test]
fn length_where_time_expected_is_a_dimension_error() {
    let err = parse_quantity("0.5 mm", Dimension::TIME).unwrap_err();
    assert!(matches!(
        err,
        UnitError::WrongDimension {
            found: Dimension::LENGTH,
            expected: Dimension::TIME,
            ..
        }
    ));
}

#[test]
fn rpm_to_hz_divides_by_60_and_rad_per_s_by_two_pi() {
    assert_eq!(
        parse_quantity("6000 rpm", Dimension::FREQUENCY).unwrap(),
        100.0
    );
    let w = parse_quantity("6.283185307179586 rad/s", Dimension::FREQUENCY).unwrap();
    assert!((w - 1.0).abs() < 1e-15);
}

#[test]
fn hz_is_not_accepted_for_an_angle() {
    assert!(parse_quantity("5 Hz", Dimension::ANGLE).is_err());
}

#[test]
fn unit_products_and_quotients_agree() {
    for (a, b) in [
        ("N s/m", "N*s/m"),
        ("N s/m", "kg/s"),
        ("H/m", "T m/A"),
        ("Wb", "V s"),
        ("1/H", "A/Wb"),
        ("N/A", "T m"),
    ] {
        let (ua, ub) = (parse_unit(a).unwrap(), parse_unit(b).unwrap());
        assert_eq!(ua.dimension(), ub.dimension(), "{a} vs {b}");
        assert!((ua.scale() - ub.scale()).abs() < 1e-15, "{a} vs {b}");
    }
}

/// The inch is 25.4 mm exactly, takes no prefix, and does not shadow `min`.
#[test]
fn inch_is_25_4_mm() {
    let d = parse_quantity("1 in", Dimension::LENGTH).unwrap();
    assert_eq!(d, 0.0254);
    assert!(
        (parse_quantity("2 in^2", Dimension::AREA).unwrap() - 2.0 * 0.0254 * 0.0254).abs() < 1e-18
    );
    assert_eq!(parse_quantity("2 min", Dimension::TIME).unwrap(), 120.0);
    assert!(parse_quantity("1 kin", Dimension::LENGTH).is_err());
    assert!(ambkit_model::units::UNIT_SYMBOLS.contains(&"in"));
}
