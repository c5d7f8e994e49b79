//! Quantities with units: physical [`Dimension`]s, unit expressions and their parser.
//!
//! A quantity in a model file is either a bare number, read as SI, or a string
//! `"number unit"` such as `"0.5 mm"`, `"25 kHz"`, `"8000 rpm"`, `"2 cm^2"`,
//! `"1e6 N/m"` or `"100 N s/m"`. [`parse_quantity`] converts such a string to SI and
//! checks its dimension against the one the field expects.
//!
//! # Unit expressions
//!
//! - Symbols: see [`UNIT_SYMBOLS`]; most take an SI prefix (`Y Z E P T G M k h da d c
//!   m u µ n p f a`), so `mm`, `kHz`, `uH`, `mT`, `kN` all work. An exact symbol wins
//!   over a prefix reading, so `min` is minutes and `T` is tesla.
//! - Powers: `m^2`, `s^-1`, `m²`, `m³`.
//! - Products: `N*m`, `N·m` or `N m` (a space); quotients `N/m`, `W/m/K`, `1/s`;
//!   parentheses `N/(m s)`. A product after a `/` is ambiguous (`N/m s`) and rejected:
//!   write `N s/m` or `N/(m s)`.
//!
//! # Angles, frequencies and angular velocities
//!
//! Angle is tracked as its own base dimension (radian), so `"10 deg"` cannot be
//! mistaken for a dimensionless number and `rad/s` is an angular velocity, not a
//! frequency. Two dimensions are related by one cycle = 2π rad:
//!
//! - a [`Dimension::FREQUENCY`] field (stored in Hz, cycles per second) also accepts
//!   angular-velocity units: `"8000 rpm"` is 133.33 Hz (rpm / 60), `"1000 rad/s"` is
//!   1000 / 2π Hz;
//! - an [`Dimension::ANGULAR_VELOCITY`] field (stored in rad/s) also accepts `Hz`:
//!   `"50 Hz"` is 100π rad/s, and `"8000 rpm"` is 8000 · 2π / 60 rad/s.
//!
//! No other dimension mismatch is converted.

use std::f64::consts::PI;
use std::fmt;

/// Number of base dimensions: length, mass, time, current, temperature, angle.
const BASES: usize = 6;
/// SI symbol of each base dimension, in [`Dimension`] exponent order.
const BASE_SYMBOLS: [&str; BASES] = ["m", "kg", "s", "A", "K", "rad"];

/// A physical dimension: integer exponents of length, mass, time, current,
/// temperature and angle.
///
/// Named constants cover the quantities ambkit models use; new ones are a
/// [`Dimension::new`] away and get a readable name by adding a row to the table
/// behind [`Dimension::name`]. Dimensions with equal exponents are equal:
/// [`Dimension::CURRENT`] and [`Dimension::AMPERE_TURNS`] are the same dimension, as are
/// [`Dimension::ENERGY`] and [`Dimension::TORQUE`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Dimension {
    exponents: [i8; BASES],
}

impl Dimension {
    /// A dimension from its exponents of length (m), mass (kg), time (s), current (A),
    /// temperature (K) and angle (rad).
    pub const fn new(
        length: i8,
        mass: i8,
        time: i8,
        current: i8,
        temperature: i8,
        angle: i8,
    ) -> Self {
        Self {
            exponents: [length, mass, time, current, temperature, angle],
        }
    }

    /// A pure number.
    pub const DIMENSIONLESS: Self = Self::new(0, 0, 0, 0, 0, 0);
    /// Length, m.
    pub const LENGTH: Self = Self::new(1, 0, 0, 0, 0, 0);
    /// Area, m².
    pub const AREA: Self = Self::new(2, 0, 0, 0, 0, 0);
    /// Volume, m³.
    pub const VOLUME: Self = Self::new(3, 0, 0, 0, 0, 0);
    /// Time, s.
    pub const TIME: Self = Self::new(0, 0, 1, 0, 0, 0);
    /// Frequency in cycles per second, Hz. See the module docs for `rpm` and `rad/s`.
    pub const FREQUENCY: Self = Self::new(0, 0, -1, 0, 0, 0);
    /// Angular velocity, rad/s. See the module docs for `Hz` and `rpm`.
    pub const ANGULAR_VELOCITY: Self = Self::new(0, 0, -1, 0, 0, 1);
    /// Plane angle, rad.
    pub const ANGLE: Self = Self::new(0, 0, 0, 0, 0, 1);
    /// Mass, kg.
    pub const MASS: Self = Self::new(0, 1, 0, 0, 0, 0);
    /// Velocity, m/s.
    pub const VELOCITY: Self = Self::new(1, 0, -1, 0, 0, 0);
    /// Acceleration, m/s².
    pub const ACCELERATION: Self = Self::new(1, 0, -2, 0, 0, 0);
    /// Force, N = kg m s⁻².
    pub const FORCE: Self = Self::new(1, 1, -2, 0, 0, 0);
    /// Pressure or stress, Pa = N/m².
    pub const PRESSURE: Self = Self::new(-1, 1, -2, 0, 0, 0);
    /// Energy, J = N m.
    pub const ENERGY: Self = Self::new(2, 1, -2, 0, 0, 0);
    /// Torque, N m (the same exponents as energy).
    pub const TORQUE: Self = Self::ENERGY;
    /// Power, W = J/s.
    pub const POWER: Self = Self::new(2, 1, -3, 0, 0, 0);
    /// Electric current, A.
    pub const CURRENT: Self = Self::new(0, 0, 0, 1, 0, 0);
    /// Magnetomotive force in ampere-turns, A (turns are dimensionless).
    pub const AMPERE_TURNS: Self = Self::CURRENT;
    /// Current density, A/m².
    pub const CURRENT_DENSITY: Self = Self::new(-2, 0, 0, 1, 0, 0);
    /// Electric charge, C = A s.
    pub const CHARGE: Self = Self::new(0, 0, 1, 1, 0, 0);
    /// Voltage, V = W/A.
    pub const VOLTAGE: Self = Self::new(2, 1, -3, -1, 0, 0);
    /// Resistance, Ω = V/A.
    pub const RESISTANCE: Self = Self::new(2, 1, -3, -2, 0, 0);
    /// Resistivity, Ω m.
    pub const RESISTIVITY: Self = Self::new(3, 1, -3, -2, 0, 0);
    /// Capacitance, F = C/V.
    pub const CAPACITANCE: Self = Self::new(-2, -1, 4, 2, 0, 0);
    /// Inductance, H = Wb/A.
    pub const INDUCTANCE: Self = Self::new(2, 1, -2, -2, 0, 0);
    /// Magnetic flux density, T = Wb/m².
    pub const MAGNETIC_FLUX_DENSITY: Self = Self::new(0, 1, -2, -1, 0, 0);
    /// Magnetic flux, Wb = V s.
    pub const MAGNETIC_FLUX: Self = Self::new(2, 1, -2, -1, 0, 0);
    /// Magnetic field strength, A/m.
    pub const MAGNETIC_FIELD_STRENGTH: Self = Self::new(-1, 0, 0, 1, 0, 0);
    /// Permeability, H/m.
    pub const PERMEABILITY: Self = Self::new(1, 1, -2, -2, 0, 0);
    /// Reluctance, 1/H = A/Wb.
    pub const RELUCTANCE: Self = Self::new(-2, -1, 2, 2, 0, 0);
    /// Stiffness, N/m.
    pub const STIFFNESS: Self = Self::new(0, 1, -2, 0, 0, 0);
    /// Viscous damping, N s/m.
    pub const DAMPING: Self = Self::new(0, 1, -1, 0, 0, 0);
    /// Force-current factor (actuator gain `K_i`), N/A.
    pub const FORCE_PER_CURRENT: Self = Self::new(1, 1, -2, -1, 0, 0);
    /// Thermodynamic temperature, K.
    pub const TEMPERATURE: Self = Self::new(0, 0, 0, 0, 1, 0);
    /// Mass density, kg/m³.
    pub const DENSITY: Self = Self::new(-3, 1, 0, 0, 0, 0);
    /// Mass moment of inertia, kg m².
    pub const MOMENT_OF_INERTIA: Self = Self::new(2, 1, 0, 0, 0, 0);

    /// Exponents of length, mass, time, current, temperature and angle.
    pub fn exponents(&self) -> [i8; 6] {
        self.exponents
    }

    /// The product dimension, or `None` if an exponent leaves the `i8` range.
    pub fn checked_mul(self, other: Self) -> Option<Self> {
        let mut exponents = [0i8; BASES];
        for (i, e) in exponents.iter_mut().enumerate() {
            *e = self.exponents[i].checked_add(other.exponents[i])?;
        }
        Some(Self { exponents })
    }

    /// The quotient dimension, or `None` if an exponent leaves the `i8` range.
    pub fn checked_div(self, other: Self) -> Option<Self> {
        self.checked_mul(other.checked_pow(-1)?)
    }

    /// The dimension raised to an integer power, or `None` on exponent overflow.
    pub fn checked_pow(self, power: i8) -> Option<Self> {
        let mut exponents = [0i8; BASES];
        for (i, e) in exponents.iter_mut().enumerate() {
            *e = self.exponents[i].checked_mul(power)?;
        }
        Some(Self { exponents })
    }

    /// The readable name (`"length"`, `"magnetic flux density"`), if the dimension is in
    /// the table of named dimensions.
    pub fn name(&self) -> Option<&'static str> {
        named(*self).map(|n| n.name)
    }

    /// The dimension written in SI units: a named unit where one exists (`"N/m"`,
    /// `"T"`), otherwise in base units (`"kg m^2 s^-3"`).
    pub fn si_unit(&self) -> String {
        match named(*self) {
            Some(n) => n.si.to_string(),
            None => self.base_units(),
        }
    }

    /// The dimension in SI base units, e.g. `"kg m s^-2"` for a force.
    pub fn base_units(&self) -> String {
        // Mass first reads more naturally ("kg m s^-2").
        let order = [1usize, 0, 2, 3, 4, 5];
        let parts: Vec<String> = order
            .iter()
            .filter(|&&i| self.exponents[i] != 0)
            .map(|&i| match self.exponents[i] {
                1 => BASE_SYMBOLS[i].to_string(),
                e => format!("{}^{e}", BASE_SYMBOLS[i]),
            })
            .collect();
        if parts.is_empty() {
            "1".to_string()
        } else {
            parts.join(" ")
        }
    }

    /// Example values for this dimension as written in a model file: TOML literals,
    /// so quantities with units are quoted (`"\"0.5 mm\""`) and bare SI numbers are
    /// not (`"1e-3"`). Empty if the dimension has no table row.
    pub fn examples(&self) -> &'static [&'static str] {
        named(*self).map_or(&[], |n| n.examples)
    }

    /// A description for messages: `"a length (m)"`, or the base units when unnamed.
    pub fn describe(&self) -> String {
        match named(*self) {
            Some(n) if *self == Self::DIMENSIONLESS => n.name.to_string(),
            Some(n) => format!("{} {} ({})", article(n.name), n.name, n.si),
            None => format!("a quantity in {}", self.base_units()),
        }
    }
}

/// A value with its SI unit for messages: `"-1 m"`, `"0.5 T"`, and a dimensionless
/// value bare (`"0"`, not `"0 1"`).
///
/// ```
/// use ambkit_model::units::{with_unit, Dimension};
/// assert_eq!(with_unit(0.0, Dimension::DIMENSIONLESS), "0");
/// assert_eq!(with_unit(-1.0, Dimension::LENGTH), "-1 m");
/// ```
pub fn with_unit(value: f64, dim: Dimension) -> String {
    if dim == Dimension::DIMENSIONLESS {
        format!("{value}")
    } else {
        format!("{value} {}", dim.si_unit())
    }
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match named(*self) {
            Some(n) => write!(f, "{} ({})", n.name, n.si),
            None => write!(f, "{}", self.base_units()),
        }
    }
}

fn article(name: &str) -> &'static str {
    if name.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}

/// A row of the named-dimension table.
struct NamedDimension {
    dimension: Dimension,
    name: &'static str,
    si: &'static str,
    examples: &'static [&'static str],
}

/// Named dimensions, for messages. Add a row here when adding a dimension.
const NAMED: &[NamedDimension] = &[
    row(
        Dimension::DIMENSIONLESS,
        "a dimensionless number",
        "1",
        &["0.5", "\"50 %\""],
    ),
    row(
        Dimension::LENGTH,
        "length",
        "m",
        &["\"0.5 mm\"", "\"100 um\"", "1e-3"],
    ),
    row(
        Dimension::AREA,
        "area",
        "m^2",
        &["\"2 cm^2\"", "\"150 mm^2\"", "1e-4"],
    ),
    row(
        Dimension::VOLUME,
        "volume",
        "m^3",
        &["\"1 cm^3\"", "\"2 mm^3\"", "1e-6"],
    ),
    row(
        Dimension::TIME,
        "time",
        "s",
        &["\"100 us\"", "\"2 ms\"", "1e-3"],
    ),
    row(
        Dimension::FREQUENCY,
        "frequency",
        "Hz",
        &["\"25 kHz\"", "\"50 Hz\"", "\"8000 rpm\""],
    ),
    row(
        Dimension::ANGULAR_VELOCITY,
        "angular velocity",
        "rad/s",
        &["\"8000 rpm\"", "\"1000 rad/s\"", "\"150 Hz\""],
    ),
    row(
        Dimension::ANGLE,
        "angle",
        "rad",
        &["\"10 deg\"", "\"0.1 rad\"", "\"0.5 rev\""],
    ),
    row(Dimension::MASS, "mass", "kg", &["\"2.5 kg\"", "\"300 g\""]),
    row(
        Dimension::VELOCITY,
        "velocity",
        "m/s",
        &["\"1 m/s\"", "\"100 mm/s\""],
    ),
    row(
        Dimension::ACCELERATION,
        "acceleration",
        "m/s^2",
        &["\"9.81 m/s^2\""],
    ),
    row(Dimension::FORCE, "force", "N", &["\"100 N\"", "\"1.2 kN\""]),
    row(
        Dimension::PRESSURE,
        "pressure",
        "Pa",
        &["\"1 MPa\"", "\"101.3 kPa\"", "\"10 N/cm^2\""],
    ),
    row(
        Dimension::ENERGY,
        "energy or torque",
        "J = N m",
        &["\"1 J\"", "\"2 N m\"", "\"5 mJ\""],
    ),
    row(Dimension::POWER, "power", "W", &["\"100 W\"", "\"1.5 kW\""]),
    row(
        Dimension::CURRENT,
        "current or magnetomotive force",
        "A",
        &["\"5 A\"", "\"200 mA\"", "\"500 At\""],
    ),
    row(
        Dimension::CURRENT_DENSITY,
        "current density",
        "A/m^2",
        &["\"5 A/mm^2\""],
    ),
    row(Dimension::CHARGE, "electric charge", "C", &["\"1 mC\""]),
    row(
        Dimension::VOLTAGE,
        "voltage",
        "V",
        &["\"24 V\"", "\"150 mV\""],
    ),
    row(
        Dimension::RESISTANCE,
        "resistance",
        "Ohm",
        &["\"2 Ohm\"", "\"500 mOhm\""],
    ),
    row(
        Dimension::RESISTIVITY,
        "resistivity",
        "Ohm m",
        &["\"1.7e-8 Ohm m\""],
    ),
    row(Dimension::CAPACITANCE, "capacitance", "F", &["\"10 uF\""]),
    row(
        Dimension::INDUCTANCE,
        "inductance",
        "H",
        &["\"3e-4 H\"", "\"10 mH\"", "\"300 uH\""],
    ),
    row(
        Dimension::MAGNETIC_FLUX_DENSITY,
        "magnetic flux density",
        "T",
        &["\"1.6 T\"", "\"800 mT\""],
    ),
    row(
        Dimension::MAGNETIC_FLUX,
        "magnetic flux",
        "Wb",
        &["\"1e-4 Wb\"", "\"100 uWb\""],
    ),
    row(
        Dimension::MAGNETIC_FIELD_STRENGTH,
        "magnetic field strength",
        "A/m",
        &["\"1e5 A/m\"", "\"100 kA/m\""],
    ),
    row(
        Dimension::PERMEABILITY,
        "permeability",
        "H/m",
        &["\"1.2566e-6 H/m\""],
    ),
    row(
        Dimension::RELUCTANCE,
        "reluctance",
        "1/H",
        &["\"1e6 1/H\"", "\"1e6 A/Wb\""],
    ),
    row(
        Dimension::STIFFNESS,
        "stiffness",
        "N/m",
        &["\"1e6 N/m\"", "\"1 N/um\"", "\"2 kN/mm\""],
    ),
    row(
        Dimension::DAMPING,
        "damping",
        "N s/m",
        &["\"100 N s/m\"", "\"1 kN s/m\""],
    ),
    row(
        Dimension::FORCE_PER_CURRENT,
        "force-current factor",
        "N/A",
        &["\"50 N/A\""],
    ),
    row(Dimension::TEMPERATURE, "temperature", "K", &["\"300 K\""]),
    row(
        Dimension::DENSITY,
        "density",
        "kg/m^3",
        &["\"7850 kg/m^3\"", "\"7.85 g/cm^3\""],
    ),
    row(
        Dimension::MOMENT_OF_INERTIA,
        "moment of inertia",
        "kg m^2",
        &["\"0.01 kg m^2\""],
    ),
];

const fn row(
    dimension: Dimension,
    name: &'static str,
    si: &'static str,
    examples: &'static [&'static str],
) -> NamedDimension {
    NamedDimension {
        dimension,
        name,
        si,
        examples,
    }
}

fn named(d: Dimension) -> Option<&'static NamedDimension> {
    NAMED.iter().find(|n| n.dimension == d)
}

/// A parsed unit: a scale to SI and a dimension.
///
/// The scale is kept as `factor · 10^pow10` so that decimal prefixes convert with a
/// single rounding (`"1.5 mm"` is `1.5 / 1000`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    factor: f64,
    pow10: i32,
    dimension: Dimension,
}

impl Unit {
    /// The dimensionless unit `1`.
    pub const ONE: Self = Self {
        factor: 1.0,
        pow10: 0,
        dimension: Dimension::DIMENSIONLESS,
    };

    /// The dimension of the unit.
    pub fn dimension(&self) -> Dimension {
        self.dimension
    }

    /// The SI value of one of this unit (`1e-3` for `mm`).
    pub fn scale(&self) -> f64 {
        self.to_si(1.0)
    }

    /// Converts `value` in this unit to SI.
    pub fn to_si(&self, value: f64) -> f64 {
        apply_pow10(value * self.factor, self.pow10)
    }

    fn mul(self, other: Self) -> Option<Self> {
        Some(Self {
            factor: self.factor * other.factor,
            pow10: self.pow10.checked_add(other.pow10)?,
            dimension: self.dimension.checked_mul(other.dimension)?,
        })
    }

    fn pow(self, power: i8) -> Option<Self> {
        Some(Self {
            factor: self.factor.powi(i32::from(power)),
            pow10: self.pow10.checked_mul(i32::from(power))?,
            dimension: self.dimension.checked_pow(power)?,
        })
    }
}

/// Multiplies by `10^p` with one rounding where `10^|p|` is exact.
fn apply_pow10(value: f64, p: i32) -> f64 {
    const EXACT: [f64; 23] = [
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
        1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
    ];
    let magnitude = p.unsigned_abs() as usize;
    match EXACT.get(magnitude) {
        Some(&s) if p >= 0 => value * s,
        Some(&s) => value / s,
        None => value * 10f64.powi(p),
    }
}

/// A unit symbol of the table behind [`UNIT_SYMBOLS`].
struct Symbol {
    symbol: &'static str,
    factor: f64,
    pow10: i32,
    dimension: Dimension,
    prefixable: bool,
}

const fn sym(
    symbol: &'static str,
    factor: f64,
    pow10: i32,
    dimension: Dimension,
    prefixable: bool,
) -> Symbol {
    Symbol {
        symbol,
        factor,
        pow10,
        dimension,
        prefixable,
    }
}

const SYMBOLS: &[Symbol] = &[
    sym("m", 1.0, 0, Dimension::LENGTH, true),
    sym("g", 1.0, -3, Dimension::MASS, true),
    sym("s", 1.0, 0, Dimension::TIME, true),
    sym("min", 60.0, 0, Dimension::TIME, false),
    sym("h", 3600.0, 0, Dimension::TIME, false),
    sym("Hz", 1.0, 0, Dimension::FREQUENCY, true),
    sym(
        "rpm",
        2.0 * PI / 60.0,
        0,
        Dimension::ANGULAR_VELOCITY,
        false,
    ),
    sym("rps", 2.0 * PI, 0, Dimension::ANGULAR_VELOCITY, false),
    sym("rad", 1.0, 0, Dimension::ANGLE, true),
    sym("deg", PI / 180.0, 0, Dimension::ANGLE, false),
    sym("°", PI / 180.0, 0, Dimension::ANGLE, false),
    sym("rev", 2.0 * PI, 0, Dimension::ANGLE, false),
    sym("N", 1.0, 0, Dimension::FORCE, true),
    sym("Pa", 1.0, 0, Dimension::PRESSURE, true),
    sym("bar", 1.0, 5, Dimension::PRESSURE, true),
    sym("J", 1.0, 0, Dimension::ENERGY, true),
    sym("W", 1.0, 0, Dimension::POWER, true),
    sym("A", 1.0, 0, Dimension::CURRENT, true),
    sym("At", 1.0, 0, Dimension::AMPERE_TURNS, true),
    sym("C", 1.0, 0, Dimension::CHARGE, true),
    sym("V", 1.0, 0, Dimension::VOLTAGE, true),
    sym("Ohm", 1.0, 0, Dimension::RESISTANCE, true),
    sym("ohm", 1.0, 0, Dimension::RESISTANCE, true),
    sym("Ω", 1.0, 0, Dimension::RESISTANCE, true),
    sym("S", 1.0, 0, Dimension::new(-2, -1, 3, 2, 0, 0), true),
    sym("F", 1.0, 0, Dimension::CAPACITANCE, true),
    sym("H", 1.0, 0, Dimension::INDUCTANCE, true),
    sym("T", 1.0, 0, Dimension::MAGNETIC_FLUX_DENSITY, true),
    sym("G", 1.0, -4, Dimension::MAGNETIC_FLUX_DENSITY, true),
    sym("Wb", 1.0, 0, Dimension::MAGNETIC_FLUX, true),
    sym(
        "Oe",
        1000.0 / (4.0 * PI),
        0,
        Dimension::MAGNETIC_FIELD_STRENGTH,
        true,
    ),
    sym("K", 1.0, 0, Dimension::TEMPERATURE, true),
    sym("L", 1.0, -3, Dimension::VOLUME, true),
    sym("%", 1.0, -2, Dimension::DIMENSIONLESS, false),
    sym("in", 0.0254, 0, Dimension::LENGTH, false),
];

/// The symbols of [`SYMBOLS`], in table order (derived at compile time).
const SYMBOL_NAMES: [&str; SYMBOLS.len()] = {
    let mut names = [""; SYMBOLS.len()];
    let mut k = 0;
    while k < SYMBOLS.len() {
        names[k] = SYMBOLS[k].symbol;
        k += 1;
    }
    names
};

/// Every unit symbol the parser knows, for help texts and documentation.
///
/// `m g s min h Hz rpm rps rad deg ° rev N Pa bar J W A At C V Ohm ohm Ω S F H T G Wb Oe
/// K L % in`; all but `min h rpm rps deg ° rev % in` take an SI prefix.
pub const UNIT_SYMBOLS: &[&str] = &SYMBOL_NAMES;

/// SI prefixes and their powers of ten; two-letter `da` is tried first.
const PREFIXES: &[(&str, i32)] = &[
    ("da", 1),
    ("Y", 24),
    ("Z", 21),
    ("E", 18),
    ("P", 15),
    ("T", 12),
    ("G", 9),
    ("M", 6),
    ("k", 3),
    ("h", 2),
    ("d", -1),
    ("c", -2),
    ("m", -3),
    ("u", -6),
    ("µ", -6),
    ("μ", -6),
    ("n", -9),
    ("p", -12),
    ("f", -15),
    ("a", -18),
];

/// What can go wrong reading a quantity or a unit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum UnitError {
    /// The text does not start with a number.
    #[error("{text:?} does not start with a number; write a number and a unit, e.g. {examples}")]
    MissingNumber {
        /// The text given.
        text: String,
        /// Valid examples for the expected dimension.
        examples: String,
    },
    /// The number is infinite or NaN.
    #[error("{text:?} is not a finite number")]
    NotFinite {
        /// The text given.
        text: String,
    },
    /// A symbol that is not a unit.
    #[error("unknown unit {symbol:?}{}; known units: {}", suggestion_text(.suggestion), UNIT_SYMBOLS.join(" "))]
    UnknownUnit {
        /// The symbol found.
        symbol: String,
        /// A close known unit, if any.
        suggestion: Option<String>,
    },
    /// The unit expression is malformed.
    #[error("cannot read unit {text:?}: {reason}")]
    Syntax {
        /// The unit text.
        text: String,
        /// What is wrong, in words.
        reason: String,
    },
    /// The unit is valid but has the wrong dimension for the field.
    #[error("unit {unit:?} is {}, expected {}; valid values look like {}", .found.describe(), .expected.describe(), examples_text(*.expected))]
    WrongDimension {
        /// The unit text.
        unit: String,
        /// Its dimension.
        found: Dimension,
        /// The dimension the field needs.
        expected: Dimension,
    },
    /// A quoted number without a unit where the field has a dimension.
    #[error("{text:?} has no unit, but {} is expected; add a unit ({}) or write the SI value as a bare number without quotes", .expected.describe(), examples_text(*.expected))]
    NoUnit {
        /// The text given.
        text: String,
        /// The dimension the field needs.
        expected: Dimension,
    },
}

fn suggestion_text(s: &Option<String>) -> String {
    s.as_ref()
        .map_or(String::new(), |s| format!(" (did you mean {s:?}?)"))
}

fn examples_text(d: Dimension) -> String {
    let ex = d.examples();
    if ex.is_empty() {
        format!("a number in {}", d.base_units())
    } else {
        ex.join(", ")
    }
}

/// A value with its dimension, as read from a string with a unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantity {
    /// The value in SI units of `dimension`.
    pub value: f64,
    /// The dimension of the unit it was written with.
    pub dimension: Dimension,
}

impl Quantity {
    /// Reads `"number unit"` (the unit may be empty for a dimensionless number)
    /// without checking the dimension.
    pub fn parse(text: &str) -> Result<Self, UnitError> {
        let (number, rest) = split_number(text).ok_or_else(|| UnitError::MissingNumber {
            text: text.to_string(),
            examples: "\"0.5 mm\", \"25 kHz\", \"1.6 T\"".to_string(),
        })?;
        let unit = if rest.trim().is_empty() {
            Unit::ONE
        } else {
            parse_unit(rest.trim())?
        };
        let value = unit.to_si(number);
        if !value.is_finite() {
            return Err(UnitError::NotFinite {
                text: text.to_string(),
            });
        }
        Ok(Self {
            value,
            dimension: unit.dimension,
        })
    }

    /// The value converted to SI units of `expected`, applying the cycle = 2π rad
    /// relation between [`Dimension::FREQUENCY`] and [`Dimension::ANGULAR_VELOCITY`].
    /// `None` if the dimensions do not match.
    pub fn value_as(&self, expected: Dimension) -> Option<f64> {
        if self.dimension == expected {
            Some(self.value)
        } else if self.dimension == Dimension::ANGULAR_VELOCITY && expected == Dimension::FREQUENCY
        {
            Some(self.value / (2.0 * PI))
        } else if self.dimension == Dimension::FREQUENCY && expected == Dimension::ANGULAR_VELOCITY
        {
            Some(self.value * 2.0 * PI)
        } else {
            None
        }
    }
}

/// Reads a quantity string such as `"0.5 mm"` and returns its SI value, checking that
/// its dimension is `expected`.
///
/// A string without a unit (`"0.5"`) is accepted only for dimensionless fields; bare SI
/// numbers belong in the model file as TOML numbers, without quotes.
///
/// ```
/// use ambkit_model::units::{parse_quantity, Dimension};
/// let gap = parse_quantity("0.5 mm", Dimension::LENGTH)?;
/// assert!((gap - 0.5e-3).abs() < 1e-18);
/// let f = parse_quantity("8000 rpm", Dimension::FREQUENCY)?;
/// assert!((f - 8000.0 / 60.0).abs() < 1e-12);
/// assert!(parse_quantity("0.5 mm", Dimension::TIME).is_err());
/// # Ok::<(), ambkit_model::units::UnitError>(())
/// ```
pub fn parse_quantity(text: &str, expected: Dimension) -> Result<f64, UnitError> {
    let q = match Quantity::parse(text) {
        Err(UnitError::MissingNumber { text, .. }) => {
            return Err(UnitError::MissingNumber {
                text,
                examples: examples_text(expected),
            });
        }
        other => other?,
    };
    let unit_text = split_number(text).map_or("", |(_, rest)| rest.trim());
    if unit_text.is_empty() && expected != Dimension::DIMENSIONLESS {
        return Err(UnitError::NoUnit {
            text: text.to_string(),
            expected,
        });
    }
    q.value_as(expected)
        .ok_or_else(|| UnitError::WrongDimension {
            unit: unit_text.to_string(),
            found: q.dimension,
            expected,
        })
}

/// Splits a leading decimal number off `text`: `"1.5e-3 mm"` gives `(1.5e-3, " mm")`.
fn split_number(text: &str) -> Option<(f64, &str)> {
    let s = text.trim_start();
    let bytes = s.as_bytes();
    let mut i = 0;
    if matches!(bytes.first(), Some(b'+' | b'-')) {
        i += 1;
    }
    let digits_start = i;
    while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'_') {
        i += 1;
    }
    let mut mantissa_digits = i > digits_start;
    if i < bytes.len() && bytes[i] == b'.' {
        i += 1;
        let frac_start = i;
        while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'_') {
            i += 1;
        }
        mantissa_digits |= i > frac_start;
    }
    if !mantissa_digits {
        return None;
    }
    if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
        let mut j = i + 1;
        if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
            j += 1;
        }
        if j < bytes.len() && bytes[j].is_ascii_digit() {
            while j < bytes.len() && bytes[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    let number: String = s[..i].chars().filter(|&c| c != '_').collect();
    let value: f64 = number.parse().ok()?;
    Some((value, &s[i..]))
}

/// Reads a unit expression such as `"N s/m"`, `"kg m^2"`, `"1/s"` or `"cm^2"`.
///
/// ```
/// use ambkit_model::units::{parse_unit, Dimension};
/// let u = parse_unit("N s/m")?;
/// assert_eq!(u.dimension(), Dimension::DAMPING);
/// assert!((parse_unit("cm^2")?.scale() - 1e-4).abs() < 1e-20);
/// # Ok::<(), ambkit_model::units::UnitError>(())
/// ```
pub fn parse_unit(text: &str) -> Result<Unit, UnitError> {
    let tokens = tokenize(text)?;
    let mut parser = UnitParser {
        text,
        tokens: &tokens,
        pos: 0,
    };
    let unit = parser.expression()?;
    if parser.pos < tokens.len() {
        return Err(parser.syntax("unbalanced ')'"));
    }
    Ok(unit)
}

#[derive(Debug, Clone, PartialEq)]
enum Token {
    Symbol(String),
    One,
    Power(i8),
    Times,
    Divide,
    Open,
    Close,
}

fn superscript_digit(c: char) -> Option<u32> {
    match c {
        '⁰' => Some(0),
        '¹' => Some(1),
        '²' => Some(2),
        '³' => Some(3),
        '⁴' => Some(4),
        '⁵' => Some(5),
        '⁶' => Some(6),
        '⁷' => Some(7),
        '⁸' => Some(8),
        '⁹' => Some(9),
        _ => None,
    }
}

fn is_symbol_char(c: char) -> bool {
    c.is_alphabetic() || matches!(c, '%' | '°' | 'µ' | 'Ω')
}

fn tokenize(text: &str) -> Result<Vec<Token>, UnitError> {
    let syntax = |reason: String| UnitError::Syntax {
        text: text.to_string(),
        reason,
    };
    let chars: Vec<char> = text.chars().collect();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if is_symbol_char(c) {
            let start = i;
            while i < chars.len() && is_symbol_char(chars[i]) {
                i += 1;
            }
            tokens.push(Token::Symbol(chars[start..i].iter().collect()));
            if i < chars.len() && chars[i].is_ascii_digit() {
                let name: String = chars[start..i].iter().collect();
                return Err(syntax(format!(
                    "a digit follows {name:?}; write powers with '^', e.g. \"{name}^2\""
                )));
            }
        } else if c == '1' && !chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()) {
            tokens.push(Token::One);
            i += 1;
        } else if c == '^' {
            i += 1;
            let start = i;
            if i < chars.len() && (chars[i] == '-' || chars[i] == '+') {
                i += 1;
            }
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
            let digits: String = chars[start..i].iter().collect();
            let power: i8 = digits.parse().map_err(|_| {
                syntax(format!(
                    "'^' must be followed by an integer power, found {digits:?}"
                ))
            })?;
            tokens.push(Token::Power(power));
        } else if c == '⁻' || superscript_digit(c).is_some() {
            let negative = c == '⁻';
            if negative {
                i += 1;
            }
            let mut power: i32 = 0;
            let start = i;
            while let Some(d) = chars.get(i).copied().and_then(superscript_digit) {
                power = power * 10 + d as i32;
                i += 1;
                if power > 100 {
                    return Err(syntax("power too large".into()));
                }
            }
            if i == start {
                return Err(syntax("'⁻' must be followed by superscript digits".into()));
            }
            let power = if negative { -power } else { power };
            tokens.push(Token::Power(power as i8));
        } else if c == '*' || c == '·' || c == '⋅' {
            tokens.push(Token::Times);
            i += 1;
        } else if c == '/' {
            tokens.push(Token::Divide);
            i += 1;
        } else if c == '(' {
            tokens.push(Token::Open);
            i += 1;
        } else if c == ')' {
            tokens.push(Token::Close);
            i += 1;
        } else {
            return Err(syntax(format!("unexpected character {c:?}")));
        }
    }
    if tokens.is_empty() {
        return Err(syntax("no unit given".into()));
    }
    Ok(tokens)
}

struct UnitParser<'t> {
    text: &'t str,
    tokens: &'t [Token],
    pos: usize,
}

impl UnitParser<'_> {
    fn syntax(&self, reason: &str) -> UnitError {
        UnitError::Syntax {
            text: self.text.to_string(),
            reason: reason.to_string(),
        }
    }

    fn overflow(&self) -> UnitError {
        self.syntax("exponent out of range")
    }

    /// `factor (op factor)*`, where op is `*`, `/` or juxtaposition.
    fn expression(&mut self) -> Result<Unit, UnitError> {
        let mut unit = self.factor()?;
        let mut divided = false;
        loop {
            match self.tokens.get(self.pos) {
                None | Some(Token::Close) => return Ok(unit),
                Some(Token::Divide) => {
                    self.pos += 1;
                    let rhs = self.factor()?;
                    let inv = rhs.pow(-1).ok_or_else(|| self.overflow())?;
                    unit = unit.mul(inv).ok_or_else(|| self.overflow())?;
                    divided = true;
                }
                Some(tok) => {
                    if *tok == Token::Times {
                        self.pos += 1;
                    }
                    if divided {
                        return Err(self.syntax(
                            "a product after '/' is ambiguous; put the product before the '/' \
                             (\"N s/m\") or in parentheses (\"N/(m s)\")",
                        ));
                    }
                    let rhs = self.factor()?;
                    unit = unit.mul(rhs).ok_or_else(|| self.overflow())?;
                }
            }
        }
    }

    /// `primary ('^' int)?`
    fn factor(&mut self) -> Result<Unit, UnitError> {
        let base = self.primary()?;
        if let Some(Token::Power(p)) = self.tokens.get(self.pos) {
            self.pos += 1;
            return base.pow(*p).ok_or_else(|| self.overflow());
        }
        Ok(base)
    }

    fn primary(&mut self) -> Result<Unit, UnitError> {
        let tok = self.tokens.get(self.pos).cloned();
        self.pos += 1;
        match tok {
            Some(Token::Symbol(s)) => lookup_symbol(&s),
            Some(Token::One) => Ok(Unit::ONE),
            Some(Token::Open) => {
                let inner = self.expression()?;
                if self.tokens.get(self.pos) != Some(&Token::Close) {
                    return Err(self.syntax("missing ')'"));
                }
                self.pos += 1;
                Ok(inner)
            }
            Some(Token::Power(_)) => Err(self.syntax("a power must follow a unit")),
            Some(Token::Times | Token::Divide) => {
                Err(self.syntax("an operator must sit between two units"))
            }
            Some(Token::Close) => Err(self.syntax("unbalanced ')'")),
            None => Err(self.syntax("the expression ends after an operator")),
        }
    }
}

fn lookup_symbol(s: &str) -> Result<Unit, UnitError> {
    let from = |sym: &Symbol, prefix: i32| Unit {
        factor: sym.factor,
        pow10: sym.pow10 + prefix,
        dimension: sym.dimension,
    };
    if let Some(sym) = SYMBOLS.iter().find(|sym| sym.symbol == s) {
        return Ok(from(sym, 0));
    }
    for &(prefix, power) in PREFIXES {
        if let Some(rest) = s.strip_prefix(prefix) {
            if let Some(sym) = SYMBOLS
                .iter()
                .find(|sym| sym.prefixable && sym.symbol == rest)
            {
                return Ok(from(sym, power));
            }
        }
    }
    Err(UnitError::UnknownUnit {
        symbol: s.to_string(),
        suggestion: suggest_unit(s),
    })
}

/// A known unit (possibly prefixed) one edit away from `s`, compared case-insensitively;
/// for one- and two-letter symbols only a case difference counts.
fn suggest_unit(s: &str) -> Option<String> {
    let limit = if s.chars().count() <= 2 { 0 } else { 1 };
    let wanted = s.to_lowercase();
    let mut candidates: Vec<String> = SYMBOLS.iter().map(|sym| sym.symbol.to_string()).collect();
    for sym in SYMBOLS.iter().filter(|sym| sym.prefixable) {
        candidates.extend(PREFIXES.iter().map(|(p, _)| format!("{p}{}", sym.symbol)));
    }
    candidates
        .into_iter()
        .map(|c| {
            let folded = crate::suggest::edit_distance(&wanted, &c.to_lowercase());
            // Ties (mHz / MHz for "mhz") go to the candidate closest in case.
            (folded, crate::suggest::edit_distance(s, &c), c)
        })
        .filter(|(d, _, _)| *d <= limit)
        .min_by_key(|(d, exact, _)| (*d, *exact))
        .map(|(_, _, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-15 * b.abs().max(1e-300)
    }

    #[test]
    fn brief_examples_convert_to_si() {
        let cases: &[(&str, Dimension, f64)] = &[
            ("0.5 mm", Dimension::LENGTH, 0.5e-3),
            ("25 kHz", Dimension::FREQUENCY, 25e3),
            ("8000 rpm", Dimension::FREQUENCY, 8000.0 / 60.0),
            (
                "8000 rpm",
                Dimension::ANGULAR_VELOCITY,
                8000.0 * 2.0 * PI / 60.0,
            ),
            ("1.6 T", Dimension::MAGNETIC_FLUX_DENSITY, 1.6),
            ("2 cm^2", Dimension::AREA, 2e-4),
            ("100 um", Dimension::LENGTH, 1e-4),
            ("3e-4 H", Dimension::INDUCTANCE, 3e-4),
            ("10 deg", Dimension::ANGLE, 10.0 * PI / 180.0),
            ("1e6 N/m", Dimension::STIFFNESS, 1e6),
            ("5 A", Dimension::CURRENT, 5.0),
            ("100 N s/m", Dimension::DAMPING, 100.0),
            ("100 N*s/m", Dimension::DAMPING, 100.0),
            ("2 N/(m/s)", Dimension::DAMPING, 2.0),
            ("1000 rad/s", Dimension::FREQUENCY, 1000.0 / (2.0 * PI)),
            ("50 Hz", Dimension::ANGULAR_VELOCITY, 100.0 * PI),
            ("4e-7 H/m", Dimension::PERMEABILITY, 4e-7),
            ("1 T m/A", Dimension::PERMEABILITY, 1.0),
            ("7.85 g/cm^3", Dimension::DENSITY, 7850.0),
            ("2 m²", Dimension::AREA, 2.0),
            ("3 s⁻¹", Dimension::FREQUENCY, 3.0),
            ("5 1/s", Dimension::FREQUENCY, 5.0),
            ("50 %", Dimension::DIMENSIONLESS, 0.5),
            ("0.5", Dimension::DIMENSIONLESS, 0.5),
            ("-2.5mm", Dimension::LENGTH, -2.5e-3),
            ("500 At", Dimension::AMPERE_TURNS, 500.0),
            ("10 kG", Dimension::MAGNETIC_FLUX_DENSITY, 1.0),
            ("2 min", Dimension::TIME, 120.0),
            ("1 kJ", Dimension::ENERGY, 1e3),
            ("1 µm", Dimension::LENGTH, 1e-6),
            ("5 A/mm^2", Dimension::CURRENT_DENSITY, 5e6),
        ];
        for &(text, dim, want) in cases {
            let got = parse_quantity(text, dim);
            assert!(
                matches!(got, Ok(v) if close(v, want)),
                "{text}: {got:?}, want {want}"
            );
        }
    }

    #[test]
    fn wrong_dimension_names_both_dimensions_and_examples() {
        let err = parse_quantity("0.5 mm", Dimension::TIME).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("\"mm\" is a length (m)"), "{msg}");
        assert!(msg.contains("expected a time (s)"), "{msg}");
        assert!(msg.contains("\"100 us\""), "{msg}");
    }

    #[test]
    fn product_after_division_is_ambiguous() {
        let err = parse_unit("N/m s").unwrap_err();
        assert!(err.to_string().contains("ambiguous"), "{err}");
    }

    #[test]
    fn unknown_unit_suggests_a_close_one() {
        let err = parse_unit("Hzz").unwrap_err();
        assert!(err.to_string().contains("did you mean \"Hz\""), "{err}");
    }

    #[test]
    fn unknown_prefixed_unit_suggests_the_prefixed_form() {
        let err = parse_unit("uss").unwrap_err();
        assert!(err.to_string().contains("did you mean \"us\""), "{err}");
        let err = parse_unit("mhz").unwrap_err();
        assert!(err.to_string().contains("did you mean \"mHz\""), "{err}");
    }

    #[test]
    fn digits_after_symbol_ask_for_a_caret() {
        let err = parse_unit("m2").unwrap_err();
        assert!(err.to_string().contains("\"m^2\""), "{err}");
    }

    #[test]
    fn missing_number_and_missing_unit_are_errors() {
        assert!(matches!(
            parse_quantity("mm", Dimension::LENGTH),
            Err(UnitError::MissingNumber { .. })
        ));
        assert!(matches!(
            parse_quantity("0.5", Dimension::LENGTH),
            Err(UnitError::NoUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("1e400 m", Dimension::LENGTH),
            Err(UnitError::NotFinite { .. })
        ));
    }

    #[test]
    fn unnamed_dimension_is_described_in_base_units() {
        let d = Dimension::FORCE.checked_mul(Dimension::AREA).unwrap();
        assert_eq!(d.describe(), "a quantity in kg m^3 s^-2");
    }
}
