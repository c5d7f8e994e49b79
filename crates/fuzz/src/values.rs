//! Random option values, valid and invalid, for every [`ValueKind`].
//!
//! About half of the values are sensible (a number in the option's typical range,
//! with a valid unit); the rest come from pools of edge cases: zero, negative, NaN,
//! infinities, 1e308, subnormals, overflowing literals, huge counts, empty and
//! blank strings, wrong and unknown units, malformed ranges and lists, unicode.

use rand::Rng;
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::examples::Example;
use crate::spec::{Dim, ListItem, ValueKind};

/// The generator profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Profile {
    /// Everything, including valid but expensive values (large counts, long
    /// durations): for long runs.
    Full,
    /// No valid-but-expensive values, and the options marked `quick_always` always
    /// given: the fixed-seed CI sample, which must finish in two minutes.
    Quick,
}

/// Something a value needs in the run directory before the command runs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Setup {
    /// A directory (relative to the run directory).
    Dir(String),
    /// A file with these bytes.
    File(String, Vec<u8>),
}

/// A generated option value.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Value {
    /// The text passed on the command line.
    pub text: String,
    /// What it needs in the run directory.
    pub setup: Vec<Setup>,
    /// Drawn from the full profile's valid-but-expensive values (a count of
    /// [`LARGE_COUNTS`], a number up to 1e4 times its option's typical range): the
    /// command may rightly run longer than the time cap, within the size policy.
    pub expensive: bool,
}

impl Value {
    fn plain(text: impl Into<String>) -> Value {
        Value {
            text: text.into(),
            setup: Vec::new(),
            expensive: false,
        }
    }
}

thread_local! {
    /// Set by a draw from an expensive pool since [`value`] started.
    static DREW_EXPENSIVE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Marks the value being drawn as valid but expensive, and returns it.
fn expensive<T>(drawn: T) -> T {
    DREW_EXPENSIVE.with(|e| e.set(true));
    drawn
}

/// Special number spellings: each must be rejected or handled, never printed back as
/// a NaN.
pub const SPECIAL_NUMBERS: &[&str] = &[
    "0",
    "-0",
    "-1",
    "nan",
    "NaN",
    "-nan",
    "inf",
    "-inf",
    "+inf",
    "infinity",
    "Infinity",
    "1e308",
    "-1e308",
    "1e309",
    "1e-308",
    "5e-324",
    "1e400",
    "-1e-300",
    "1.7976931348623157e308",
];

/// Strings that are not numbers at all.
pub const JUNK: &[&str] = &[
    "", " ", "  \t", "1e", "e5", "0x10", "1_000", "1,5", "١٢", "1.0.0", "--1", "+", "-", ".", "..",
    "abc", "∞", "1 2", "1e+", "one", "1/0", "\"1\"", "'1'", "NULL", "true", "[1]", "{}",
];

/// Unknown units.
pub const BAD_UNITS: &[&str] = &[
    "furlong", "mm^", "kHzz", "µ", "m/s/s/s", "1/0", "°", "degC", "%", "mmm", "Hz Hz", "m^-3",
    "N/", "/s", "e3",
];

/// Huge counts (each beyond any sensible run).
pub const HUGE_COUNTS: &[&str] = &[
    "1000000000000",
    "4294967296",
    "18446744073709551615",
    "18446744073709551616",
    "99999999999999999999999",
    "9223372036854775807",
];

/// Large but conceivable counts (valid, expensive: full profile only).
pub const LARGE_COUNTS: &[&str] = &["100000", "1000000", "10000000", "100000000", "1000000000"];

fn pick<'a>(rng: &mut Xoshiro256PlusPlus, items: &[&'a str]) -> &'a str {
    items[rng.random_range(0..items.len())]
}

/// A log-uniform (or uniform when the range crosses zero) number in `[lo, hi]`.
pub fn number_in(rng: &mut Xoshiro256PlusPlus, lo: f64, hi: f64) -> f64 {
    if lo > 0.0 && hi > lo {
        (lo.ln() + rng.random::<f64>() * (hi.ln() - lo.ln())).exp()
    } else if hi > lo {
        lo + rng.random::<f64>() * (hi - lo)
    } else {
        lo
    }
}

/// A number as text in one of several styles.
pub fn fmt_number(rng: &mut Xoshiro256PlusPlus, x: f64) -> String {
    match rng.random_range(0..4) {
        0 => format!("{x}"),
        1 => format!("{x:.3}"),
        2 => format!("{x:e}"),
        _ => format!("{}", (x * 100.0).round() / 100.0),
    }
}

/// A random number in `[lo, hi]` as text.
pub fn rand_num(rng: &mut Xoshiro256PlusPlus, lo: f64, hi: f64) -> String {
    let x = number_in(rng, lo, hi);
    fmt_number(rng, x)
}

fn quantity_valid(rng: &mut Xoshiro256PlusPlus, dim: Dim, lo: f64, hi: f64) -> String {
    let x = number_in(rng, lo, hi);
    let units = dim.units();
    match rng.random_range(0..3) {
        0 => fmt_number(rng, x),
        _ => {
            let (u, scale) = units[rng.random_range(0..units.len())];
            let v = x / scale;
            let space = if rng.random_bool(0.8) { " " } else { "" };
            format!("{}{space}{u}", fmt_number(rng, v))
        }
    }
}

fn quantity_bad(rng: &mut Xoshiro256PlusPlus, dim: Dim, lo: f64, hi: f64) -> String {
    let units = dim.units();
    let unit = units[rng.random_range(0..units.len())].0;
    match rng.random_range(0..8) {
        0 => pick(rng, SPECIAL_NUMBERS).to_string(),
        1 => format!("{} {unit}", pick(rng, SPECIAL_NUMBERS)),
        2 => format!(
            "{} {}",
            rand_num(rng, lo.max(1e-9), hi.max(1.0)),
            pick(rng, dim.wrong_units())
        ),
        3 => format!(
            "{} {}",
            rand_num(rng, lo.max(1e-9), hi.max(1.0)),
            pick(rng, BAD_UNITS)
        ),
        4 => pick(rng, JUNK).to_string(),
        5 => unit.to_string(),
        6 => format!("-{}", quantity_valid(rng, dim, lo, hi)),
        _ => "1".repeat(rng.random_range(300..5000)),
    }
}

fn count_value(
    rng: &mut Xoshiro256PlusPlus,
    lo: u64,
    hi: u64,
    cheap: u64,
    profile: Profile,
) -> String {
    let hi_used = if profile == Profile::Quick {
        hi.min(cheap)
    } else {
        hi
    };
    match rng.random_range(0..10) {
        0..=4 => rng.random_range(lo..=hi_used.max(lo)).to_string(),
        5 => pick(rng, &["0", "1", "2", "3"]).to_string(),
        6 => pick(rng, HUGE_COUNTS).to_string(),
        7 if profile == Profile::Full => expensive(pick(rng, LARGE_COUNTS).to_string()),
        _ => pick(
            rng,
            &[
                "-1", "1e3", "1.5", "", "nan", "+5", " 5", "0x10", "inf", "5 points", "٣",
            ],
        )
        .to_string(),
    }
}

fn float_value(
    rng: &mut Xoshiro256PlusPlus,
    lo: f64,
    hi: f64,
    cheap: f64,
    profile: Profile,
) -> String {
    let hi_used = if profile == Profile::Quick {
        hi.min(cheap)
    } else {
        hi
    };
    match rng.random_range(0..10) {
        0..=4 => rand_num(rng, lo, hi_used),
        5..=7 => pick(rng, SPECIAL_NUMBERS).to_string(),
        8 if profile == Profile::Full => expensive(rand_num(rng, hi, hi * 1e4)),
        _ => pick(rng, &["", "1 s", "abc", "1e", "0.5ms", "1,5"]).to_string(),
    }
}

fn range_value(
    rng: &mut Xoshiro256PlusPlus,
    dim: Dim,
    lo: f64,
    hi: f64,
    cheap: u64,
    profile: Profile,
) -> String {
    let units = dim.units();
    let (unit, scale) = units[rng.random_range(0..units.len())];
    let mut a = number_in(rng, lo, hi);
    let mut b = number_in(rng, lo, hi);
    if a > b {
        std::mem::swap(&mut a, &mut b);
    }
    let end = |rng: &mut Xoshiro256PlusPlus, x: f64| -> String {
        match rng.random_range(0..3) {
            0 => fmt_number(rng, x),
            1 => format!("{} {unit}", fmt_number(rng, x / scale)),
            _ => format!("{}{unit}", fmt_number(rng, x / scale)),
        }
    };
    let count = |rng: &mut Xoshiro256PlusPlus| -> String {
        let n = if profile == Profile::Quick {
            rng.random_range(2..=cheap.max(2))
        } else {
            rng.random_range(2..=200)
        };
        format!(":{n}")
    };
    match rng.random_range(0..12) {
        0..=5 => {
            let suffix = if profile == Profile::Quick || rng.random_bool(0.5) {
                count(rng)
            } else {
                String::new()
            };
            format!("{}..{}{suffix}", end(rng, a), end(rng, b))
        }
        6 => format!("{}..{}", end(rng, b), end(rng, a)),
        7 => {
            let e = end(rng, a);
            format!("{e}..{e}:{}", rng.random_range(2..5))
        }
        8 => format!(
            "{}..{}:{}",
            end(rng, a),
            end(rng, b),
            pick(
                rng,
                &[
                    "0",
                    "1",
                    "-1",
                    "",
                    "1e3",
                    "nan",
                    "2:2",
                    "18446744073709551616",
                    "1000000000000",
                    "4294967296"
                ]
            )
        ),
        9 => {
            let s = pick(rng, SPECIAL_NUMBERS);
            match rng.random_range(0..3) {
                0 => format!("{s}..{}:3", end(rng, b)),
                1 => format!("{}..{s}:3", end(rng, a)),
                _ => format!("{s}..{s}"),
            }
        }
        10 => pick(
            rng,
            &[
                "",
                "..",
                "1..",
                "..1",
                "1...2",
                "1..2..3",
                "1 -- 2",
                "a..b",
                ":5",
                "1..2:",
                "0..1e309",
                "-1e308..1e308:3",
                "1 Hz..5 mm:3",
                "1..2 furlong:3",
            ],
        )
        .to_string(),
        _ => format!(
            "{}..{}:3",
            end(rng, a),
            format_args!("{} {}", fmt_number(rng, b), pick(rng, dim.wrong_units()))
        ),
    }
}

fn list_value(rng: &mut Xoshiro256PlusPlus, item: ListItem, profile: Profile) -> String {
    let n = rng.random_range(1..=if profile == Profile::Quick { 2 } else { 5 });
    let one = |rng: &mut Xoshiro256PlusPlus| -> String {
        if rng.random_bool(0.2) {
            return pick(rng, &["0", "-1", "nan", "inf", "", "1e308", "x", "1.5"]).to_string();
        }
        match item {
            ListItem::Legs => {
                if rng.random_bool(0.1) && profile == Profile::Full {
                    expensive(pick(rng, &["1000", "100000", "1000000"]).to_string())
                } else {
                    rng.random_range(1..=if profile == Profile::Quick { 8 } else { 24 })
                        .to_string()
                }
            }
            ListItem::IronRatio => rand_num(rng, 0.01, 0.99),
            ListItem::Coils => {
                pick(rng, &["independent", "horseshoe", "paired", "Horseshoe"]).to_string()
            }
        }
    };
    let mut parts: Vec<String> = (0..n).map(|_| one(rng)).collect();
    if rng.random_bool(0.1) {
        parts.push(String::new());
    }
    let sep = if rng.random_bool(0.9) { "," } else { ", " };
    parts.join(sep)
}

fn name_or_junk(rng: &mut Xoshiro256PlusPlus, names: &[String], fallback: &str) -> String {
    if !names.is_empty() && rng.random_bool(0.85) {
        names[rng.random_range(0..names.len())].clone()
    } else {
        pick(rng, &[fallback, "", "Z", "A B", "ä", "A.x", "."]).to_string()
    }
}

fn axis(rng: &mut Xoshiro256PlusPlus) -> &'static str {
    if rng.random_bool(0.9) {
        pick(rng, &["x", "y"])
    } else {
        pick(rng, &["z", "", "X", "xy"])
    }
}

fn signal_in(rng: &mut Xoshiro256PlusPlus, ex: Option<&Example>) -> String {
    let (acts, sens) = ex.map_or((&[][..], &[][..]), |e| {
        (e.actuators.as_slice(), e.sensors.as_slice())
    });
    match rng.random_range(0..8) {
        0..=3 => format!(
            "{}.{}.{}",
            name_or_junk(rng, acts, "A"),
            axis(rng),
            pick(rng, &["f", "u", "noise"])
        ),
        4 => format!("{}.{}.noise", name_or_junk(rng, sens, "S"), axis(rng)),
        5 => name_or_junk(rng, acts, "A"),
        _ => pick(rng, &["", "A.x.f.g", "..", "A..f", "A.x.force", ".x.f"]).to_string(),
    }
}

fn signal_out(rng: &mut Xoshiro256PlusPlus, ex: Option<&Example>) -> String {
    let (acts, sens, ctrls) = ex.map_or((&[][..], &[][..], &[][..]), |e| {
        (
            e.actuators.as_slice(),
            e.sensors.as_slice(),
            e.controllers.as_slice(),
        )
    });
    match rng.random_range(0..9) {
        0 | 1 => format!("{}.{}", name_or_junk(rng, sens, "S"), axis(rng)),
        2 => format!("{}.{}.w", name_or_junk(rng, sens, "S"), axis(rng)),
        3 => format!(
            "{}.{}.{}",
            name_or_junk(rng, acts, "A"),
            axis(rng),
            pick(rng, &["w", "force", "u_total"])
        ),
        4 => format!("{}.{}.out", name_or_junk(rng, ctrls, "C"), axis(rng)),
        5 => format!("{}.out", name_or_junk(rng, ctrls, "C")),
        6 => name_or_junk(rng, sens, "S"),
        _ => pick(rng, &["", "S.x.w.w", "S..w", ".", "S.x.f"]).to_string(),
    }
}

fn pose(rng: &mut Xoshiro256PlusPlus) -> String {
    const KEYS: &[&str] = &["x", "y", "z", "rx", "ry", "rz"];
    let n = rng.random_range(0..=3);
    let mut parts = Vec::new();
    for _ in 0..n {
        let key = if rng.random_bool(0.9) {
            pick(rng, KEYS)
        } else {
            pick(rng, &["q", "", "X", "x x"])
        };
        let value = if key.starts_with('r') {
            if rng.random_bool(0.7) {
                quantity_valid(rng, Dim::Angle, -0.5, 0.5)
            } else {
                quantity_bad(rng, Dim::Angle, 0.0, 1.0)
            }
        } else if rng.random_bool(0.7) {
            quantity_valid(rng, Dim::Length, 1e-7, 8e-4)
        } else {
            quantity_bad(rng, Dim::Length, 1e-7, 1e-3)
        };
        let sep = if rng.random_bool(0.9) { " = " } else { "=" };
        parts.push(format!("{key}{sep}{value}"));
    }
    if rng.random_bool(0.1) {
        parts.push(pick(rng, &["", "x", "x =", "= 1", "x = 1 = 2"]).to_string());
    }
    parts.join(if rng.random_bool(0.9) { ", " } else { ";" })
}

fn current(rng: &mut Xoshiro256PlusPlus) -> String {
    match rng.random_range(0..6) {
        0..=2 => rand_num(rng, -10.0, 10.0),
        3 => format!("{} A", rand_num(rng, -10.0, 10.0)),
        4 => pick(rng, SPECIAL_NUMBERS).to_string(),
        _ => pick(rng, &["", "1 V", "1 mA", "x", "1e3 A"]).to_string(),
    }
}

fn controls(rng: &mut Xoshiro256PlusPlus, ex: Option<&Example>) -> String {
    let names: Vec<String> = match ex {
        Some(e) if !e.controls.is_empty() => e.controls.clone(),
        _ => vec!["i_x".into(), "i_y".into(), "I_b".into()],
    };
    if rng.random_bool(0.5) {
        let n = rng.random_range(1..=names.len() + 1);
        (0..n)
            .map(|_| format!("{} = {}", name_or_junk(rng, &names, "i_q"), current(rng)))
            .collect::<Vec<_>>()
            .join(", ")
    } else {
        let n = match rng.random_range(0..4) {
            0 => names.len().saturating_sub(1),
            1 => names.len() + 1,
            _ => names.len(),
        };
        (0..n).map(|_| current(rng)).collect::<Vec<_>>().join(", ")
    }
}

fn coil_currents(rng: &mut Xoshiro256PlusPlus, ex: Option<&Example>) -> String {
    let coils = ex.map_or(8, |e| e.coils.max(1));
    let n = match rng.random_range(0..5) {
        0 => coils.saturating_sub(1),
        1 => coils + 1,
        2 => 0,
        _ => coils,
    };
    (0..n).map(|_| current(rng)).collect::<Vec<_>>().join(",")
}

fn quadrature(rng: &mut Xoshiro256PlusPlus, profile: Profile) -> String {
    let cap = if profile == Profile::Quick { 4 } else { 16 };
    match rng.random_range(0..8) {
        0..=4 => format!(
            "{}x{}x{}",
            rng.random_range(1..=cap),
            rng.random_range(1..=cap),
            rng.random_range(1..=cap * 2)
        ),
        5 => pick(
            rng,
            &[
                "0x5x12", "8x5", "8x5x12x1", "axbxc", "", "-1x5x12", "8X5X12", "8x5x0",
            ],
        )
        .to_string(),
        6 => pick(
            rng,
            &[
                "1000000x1000000x1000000",
                "4294967296x1x1",
                "18446744073709551616x1x1",
            ],
        )
        .to_string(),
        _ if profile == Profile::Full => {
            expensive(pick(rng, &["64x64x64", "200x20x20", "1000x10x10"]).to_string())
        }
        _ => "2x2x4".to_string(),
    }
}

/// A CSV file of points for `field --points`.
pub fn points_csv(rng: &mut Xoshiro256PlusPlus, profile: Profile) -> Vec<u8> {
    let rows = match rng.random_range(0..10) {
        0 => 0,
        1 => 1,
        2..=6 => rng.random_range(2..12),
        7 => rng.random_range(12..200),
        _ if profile == Profile::Full => rng.random_range(1000..20000),
        _ => 3,
    };
    let mut s = String::new();
    if rng.random_bool(0.3) {
        s.push_str(pick(
            rng,
            &["x,y,z\n", "x, y, z\n", "# points\n", "a,b\n", "\n"],
        ));
    }
    let cols = if rng.random_bool(0.9) {
        3
    } else {
        rng.random_range(0..6)
    };
    for _ in 0..rows {
        let vals: Vec<String> = (0..cols)
            .map(|c| {
                if rng.random_bool(0.05) {
                    pick(rng, SPECIAL_NUMBERS).to_string()
                } else if rng.random_bool(0.03) {
                    pick(rng, JUNK).to_string()
                } else if rng.random_bool(0.05) {
                    // On a coil of the eight-coil array (inner ring radius 0.1 m at
                    // z = -0.1 m) or at the origin.
                    ["0.1", "0", "-0.1"][c % 3].to_string()
                } else {
                    rand_num(rng, -0.3, 0.3)
                }
            })
            .collect();
        s.push_str(&vals.join(if rng.random_bool(0.95) { "," } else { " " }));
        s.push('\n');
    }
    let mut bytes = s.into_bytes();
    if rng.random_bool(0.05) {
        let n = rng.random_range(1..64);
        bytes.extend((0..n).map(|_| rng.random::<u8>()));
    }
    bytes
}

/// An output file path (relative to the run directory) for an option writing `ext`;
/// `model` is the model file's name (writing over it must be refused or leave the
/// input unchanged), `side` a side file's name.
pub fn out_path(rng: &mut Xoshiro256PlusPlus, ext: &str, model: &str, side: Option<&str>) -> Value {
    match rng.random_range(0..24) {
        0..=11 => Value::plain(format!("out.{ext}")),
        12 => Value::plain(format!("sub/dir/out.{ext}")),
        13 => Value::plain(""),
        14 => Value::plain(pick(rng, &[".", "..", "./", "sub/.."])),
        15 => Value::plain(model),
        16 => Value::plain(side.unwrap_or(model)),
        17 => Value::plain("out"),
        18 => Value::plain(format!(
            "out.{}",
            pick(rng, &["png", "txt", "SVG", "csv.svg"])
        )),
        19 => Value {
            text: "existing".into(),
            setup: vec![Setup::Dir("existing".into())],
            expensive: false,
        },
        20 => Value::plain(format!("out.{ext}/")),
        21 => Value::plain(format!("{}.{ext}", "n".repeat(300))),
        22 => Value::plain(format!("ä ü\tname.{ext}")),
        _ => Value::plain(format!("a/../out.{ext}")),
    }
}

fn out_dir(rng: &mut Xoshiro256PlusPlus, model: &str) -> Value {
    match rng.random_range(0..12) {
        0..=5 => Value::plain("report"),
        6 => Value::plain("sub/dir/report"),
        7 => Value::plain(""),
        8 => Value::plain(pick(rng, &[".", "./"])),
        9 => Value::plain(model),
        10 => Value {
            text: "existing".into(),
            setup: vec![
                Setup::Dir("existing".into()),
                Setup::File("existing/keep.txt".into(), b"keep\n".to_vec()),
            ],
            expensive: false,
        },
        _ => Value::plain("n".repeat(300)),
    }
}

/// A `--max-memory` size: mostly valid (from a few bytes, which refuses nearly
/// everything, to far more than the machine has), sometimes malformed.
fn size_value(rng: &mut Xoshiro256PlusPlus) -> String {
    match rng.random_range(0..10) {
        0..=5 => {
            let unit = pick(
                rng,
                &["B", "kB", "KiB", "MB", "MiB", "GB", "GiB", "TB", "TiB", ""],
            );
            format!("{} {unit}", rand_num(rng, 1.0, 1000.0))
        }
        6 => pick(rng, &["1", "0", "1 B", "1e300 GiB", "18446744073709551616"]).to_string(),
        _ => pick(
            rng,
            &[
                "",
                "-1 GB",
                "abc",
                "4 parsecs",
                "NaN GiB",
                "inf",
                "1.5.2 MB",
                "8GiB",
                " 8 gib ",
            ],
        )
        .to_string(),
    }
}

/// A sensible value (for the clean cases that reach deep into the analyses), or
/// `None` where the ordinary generator is sensible enough.
fn valid_value(rng: &mut Xoshiro256PlusPlus, kind: &ValueKind, profile: Profile) -> Option<Value> {
    let quick = profile == Profile::Quick;
    let text = match *kind {
        ValueKind::Quantity {
            dim,
            typical,
            cheap,
        } => quantity_valid(
            rng,
            dim,
            typical.0,
            if quick {
                typical.1.min(cheap)
            } else {
                typical.1
            },
        ),
        ValueKind::Float { typical, cheap } => rand_num(
            rng,
            typical.0,
            if quick {
                typical.1.min(cheap)
            } else {
                typical.1
            },
        ),
        ValueKind::Count { typical, cheap } => {
            let hi = if quick {
                typical.1.min(cheap)
            } else {
                typical.1
            };
            rng.random_range(typical.0..=hi.max(typical.0)).to_string()
        }
        ValueKind::Range {
            dim,
            typical,
            cheap,
        } => {
            let (u, scale) = dim.units()[0];
            let a = number_in(rng, typical.0, typical.1);
            let b = number_in(rng, typical.0, typical.1);
            let (a, b) = if a < b { (a, b) } else { (b, a * 1.5 + 1.0) };
            let n = rng.random_range(2..=if quick { cheap.max(2) } else { 60 });
            format!("{}..{} {u}:{n}", a / scale, b / scale)
        }
        ValueKind::Enum(words) => pick(rng, words).to_string(),
        ValueKind::Pair(words) => {
            let a = pick(rng, words);
            let b = pick(rng, words);
            format!("{a},{b}")
        }
        ValueKind::List(item) => {
            let n = rng.random_range(1..=3);
            (0..n)
                .map(|_| match item {
                    ListItem::Legs => rng.random_range(3..=12).to_string(),
                    ListItem::IronRatio => format!("{:.2}", number_in(rng, 0.1, 0.9)),
                    ListItem::Coils => pick(rng, &["independent", "horseshoe"]).to_string(),
                })
                .collect::<Vec<_>>()
                .join(",")
        }
        ValueKind::Quadrature => format!(
            "{}x{}x{}",
            rng.random_range(1..=4),
            rng.random_range(1..=4),
            rng.random_range(1..=8)
        ),
        ValueKind::OutFile(ext) => format!("out.{ext}"),
        ValueKind::OutDir => "report".to_string(),
        ValueKind::Size => pick(rng, &["8 GiB", "4 GiB", "1 GiB", "500 MB", "16 GB"]).to_string(),
        ValueKind::PointsFile => {
            let rows = rng.random_range(1..10);
            let body: String = (0..rows)
                .map(|_| {
                    let x = number_in(rng, -0.2, 0.2);
                    let y = number_in(rng, -0.2, 0.2);
                    let z = number_in(rng, -0.05, 0.1);
                    format!("{x},{y},{z}\n")
                })
                .collect();
            return Some(Value {
                text: "points.csv".into(),
                setup: vec![Setup::File("points.csv".into(), body.into_bytes())],
                expensive: false,
            });
        }
        _ => return None,
    };
    Some(Value::plain(text))
}

/// A value for an option of kind `kind` (`valid`: only sensible values).
pub fn value(
    rng: &mut Xoshiro256PlusPlus,
    kind: &ValueKind,
    ex: Option<&Example>,
    model_name: &str,
    profile: Profile,
    valid: bool,
) -> Value {
    DREW_EXPENSIVE.with(|e| e.set(false));
    let mut v = draw(rng, kind, ex, model_name, profile, valid);
    v.expensive = DREW_EXPENSIVE.with(|e| e.replace(false));
    v
}

fn draw(
    rng: &mut Xoshiro256PlusPlus,
    kind: &ValueKind,
    ex: Option<&Example>,
    model_name: &str,
    profile: Profile,
    valid: bool,
) -> Value {
    if valid {
        if let Some(v) = valid_value(rng, kind, profile) {
            return v;
        }
    }
    let side = ex.and_then(|e| e.side_files.first().map(|(n, _)| n.as_str()));
    match *kind {
        ValueKind::Flag => Value::plain(""),
        ValueKind::Quantity {
            dim,
            typical,
            cheap,
        } => {
            let hi = if profile == Profile::Quick {
                typical.1.min(cheap)
            } else {
                typical.1
            };
            if rng.random_bool(0.55) {
                Value::plain(quantity_valid(rng, dim, typical.0, hi))
            } else {
                Value::plain(quantity_bad(rng, dim, typical.0, hi))
            }
        }
        ValueKind::Float { typical, cheap } => {
            Value::plain(float_value(rng, typical.0, typical.1, cheap, profile))
        }
        ValueKind::Count { typical, cheap } => {
            Value::plain(count_value(rng, typical.0, typical.1, cheap, profile))
        }
        ValueKind::Range {
            dim,
            typical,
            cheap,
        } => Value::plain(range_value(rng, dim, typical.0, typical.1, cheap, profile)),
        ValueKind::Enum(words) => Value::plain(if rng.random_bool(0.85) {
            pick(rng, words).to_string()
        } else {
            let w = pick(rng, words);
            match rng.random_range(0..4) {
                0 => w.to_uppercase(),
                1 => format!("{w}x"),
                2 => String::new(),
                _ => w.chars().skip(1).collect(),
            }
        }),
        ValueKind::Pair(words) => Value::plain(match rng.random_range(0..6) {
            0..=2 => format!("{},{}", pick(rng, words), pick(rng, words)),
            3 => pick(rng, words).to_string(),
            4 => format!(
                "{},{},{}",
                pick(rng, words),
                pick(rng, words),
                pick(rng, words)
            ),
            _ => pick(rng, &["", ",", "weight,", ",kva", "weight;kva", "mass,kva"]).to_string(),
        }),
        ValueKind::List(item) => Value::plain(list_value(rng, item, profile)),
        ValueKind::Pose => Value::plain(pose(rng)),
        ValueKind::Controls => Value::plain(controls(rng, ex)),
        ValueKind::CoilCurrents => Value::plain(coil_currents(rng, ex)),
        ValueKind::Quadrature => Value::plain(quadrature(rng, profile)),
        ValueKind::SignalIn => Value::plain(signal_in(rng, ex)),
        ValueKind::SignalOut => Value::plain(signal_out(rng, ex)),
        ValueKind::ActuatorAxis => {
            let acts = ex.map_or(&[][..], |e| e.actuators.as_slice());
            let n = name_or_junk(rng, acts, "A");
            Value::plain(if rng.random_bool(0.7) {
                format!("{n}.{}", axis(rng))
            } else {
                n
            })
        }
        ValueKind::SensorAxis => {
            let sens = ex.map_or(&[][..], |e| e.sensors.as_slice());
            let n = name_or_junk(rng, sens, "S");
            Value::plain(if rng.random_bool(0.7) {
                format!("{n}.{}", axis(rng))
            } else {
                n
            })
        }
        ValueKind::OutFile(ext) => out_path(rng, ext, model_name, side),
        ValueKind::OutDir => out_dir(rng, model_name),
        ValueKind::Size => Value::plain(size_value(rng)),
        ValueKind::PointsFile => match rng.random_range(0..20) {
            0 => Value::plain("missing.csv"),
            1 => Value::plain(model_name),
            2 => Value::plain("."),
            3 => Value::plain(""),
            _ => Value {
                text: "points.csv".into(),
                setup: vec![Setup::File("points.csv".into(), points_csv(rng, profile))],
                expensive: false,
            },
        },
    }
}
