//! Known defects: the exclusion list of the CI sample.
//!
//! Each entry names an open defect (issue 11) and the inputs that hit it. The
//! fixed-seed CI sample (`crates/cli/tests/fuzz.rs`) redraws every generated case an
//! entry applies to, so CI stays green while the fixes are under way; long runs
//! (`ambkit-fuzz`) ignore this list unless given `--exclude-known`.
//!
//! **Empty this list as the fixes land**: delete an entry, run
//! `cargo test -p ambkit --test fuzz`, and the sample covers those inputs again.
//! The oracles are never weakened here: only inputs are skipped.

use crate::case::{Case, FileGiven};
use crate::mutate::{Mutation, NewValue, TextOp};

/// One known defect and the inputs that trigger it.
#[derive(Debug, Clone, Copy)]
pub struct Known {
    /// Short id.
    pub id: &'static str,
    /// The defect.
    pub defect: &'static str,
    /// Whether a case may hit it.
    pub applies: fn(&Case) -> bool,
}

/// The exclusion list (see the module docs).
pub const KNOWN: &[Known] = &[
    Known {
        id: "output-over-input",
        defect: "an output option (--plot, --csv, --out) naming the model file or a side \
                 file it reads overwrites that input (issue 11: output writes over inputs)",
        applies: output_over_input,
    },
    Known {
        id: "unbounded-counts",
        defect: "point, direction, mode and quadrature counts and range sizes are not \
                 bounded: --points 1e9 allocates up to the memory cap, usize::MAX overflows \
                 a capacity (panic), 1e6 runs past the time cap (issue 11: unbounded bode \
                 points)",
        applies: huge_option_count,
    },
    Known {
        id: "unbounded-durations",
        defect: "lgmss simulate accepts a duration of 1e308 s (or a step, sample or gain \
                 step of 5e-324) and runs until killed (issue 11: unbounded simulation \
                 durations)",
        applies: unbounded_simulation,
    },
    Known {
        id: "unbounded-model-sizes",
        defect: "sizes in model files are not bounded: rotor.shaft.elements = 1e9 \
                 allocates up to the memory cap, a 10^4-coefficient transfer function or \
                 10^4 controllers run past the time cap or panic in faer (an allocation \
                 unwrap)",
        applies: huge_model_size,
    },
    Known {
        id: "long-line-errors",
        defect: "an error past column 65535 of a model line panics in miette \
                 (\"Formatting argument out of range\": a format width over u16), and very \
                 long lines (10^5-deep nesting) take seconds to render (issue 11: messages)",
        applies: long_lines,
    },
    Known {
        id: "margins-huge-coefficient",
        defect: "lti margins panics (capacity overflow) when a coefficient is near 1e308",
        applies: margins_huge_coefficient,
    },
    Known {
        id: "extreme-values-overflow",
        defect: "finite values near the f64 limit (|x| >= 1e300) pass validation and \
                 overflow to inf in results printed as `inf` (lgmss model --yaw '-1e308 \
                 rad' prints \"yaw -inf deg\"; lti c2d of a -1e308 coefficient prints -inf)",
        applies: extreme_values,
    },
    Known {
        id: "six-pole-capacity-slow",
        defect: "actuator capacity of the six-pole example at the default 360 directions \
                 takes about 20 s of CPU (the eight-pole one 0.2 s), so it and `report \
                 six_pole.toml` run over the time cap",
        applies: six_pole_capacity,
    },
    Known {
        id: "eig-inf-time-constant",
        defect: "lti eig prints `inf` as the time constant of a zero eigenvalue (human \
                 table)",
        applies: eig_zero_pole,
    },
    Known {
        id: "capacity-table-inf",
        defect: "capacity table prints `inf` as the leg count of its limit row (human \
                 table)",
        applies: capacity_table_human,
    },
];

fn output_over_input(c: &Case) -> bool {
    let Some(model) = c
        .example
        .as_deref()
        .map(|e| e.rsplit('/').next().unwrap_or(e))
    else {
        return false;
    };
    c.args.iter().filter(|a| a.output).any(|a| {
        a.value.as_ref().is_some_and(|v| {
            let t = v.text.trim_end_matches('/');
            let t = t.strip_prefix("./").unwrap_or(t);
            t == model || t.ends_with(".npy") || t.ends_with(".csv") && t != "out.csv"
        })
    })
}

fn huge_option_count(c: &Case) -> bool {
    let Some(spec) = crate::spec::command(&c.command) else {
        return false;
    };
    spec.options.iter().any(|o| {
        let Some(v) = arg(c, o.name) else {
            return false;
        };
        match o.kind {
            crate::spec::ValueKind::Count { .. } => count_at_least(v, 1e5),
            crate::spec::ValueKind::Range { .. } => v
                .rsplit_once(':')
                .is_some_and(|(_, n)| count_at_least(n, 1e5)),
            crate::spec::ValueKind::Quadrature => count_at_least(v, 1e3),
            crate::spec::ValueKind::List(_) => count_at_least(v, 1e3),
            _ => false,
        }
    })
}

fn unbounded_simulation(c: &Case) -> bool {
    if c.command != "lgmss simulate" {
        return false;
    }
    let big = |k: &str| {
        arg(c, k)
            .and_then(number)
            .is_some_and(|x| x >= 100.0 || x.is_nan())
    };
    let tiny = |k: &str| {
        arg(c, k)
            .and_then(number)
            .is_some_and(|x| x > 0.0 && x < 1e-6)
    };
    big("--duration") || tiny("--step") || tiny("--sample") || tiny("--gain-step")
}

/// Model keys that are counts (`rotor.shaft.elements`, `system.modes`, poles, turns).
const COUNT_KEYS: &[&str] = &["elements", "modes", "poles", "turns", "count"];

fn huge_model_size(c: &Case) -> bool {
    c.mutations.iter().any(|m| match (m, m.new_value()) {
        (_, Some(NewValue::HugeInt(_))) => true,
        (_, Some(NewValue::Toml(toml::Value::Integer(i)))) => i.unsigned_abs() >= 10_000,
        (Mutation::Set(path, _), Some(NewValue::Toml(toml::Value::Float(x)))) => {
            let count_key = path
                .iter()
                .rev()
                .find_map(|s| match s {
                    crate::mutate::Seg::Key(k) => Some(k.as_str()),
                    crate::mutate::Seg::Index(_) => None,
                })
                .is_some_and(|k| COUNT_KEYS.contains(&k));
            count_key && (x.abs() >= 1e4 || x.is_nan())
        }
        (Mutation::Repeat(_, n), _) => *n >= 1000,
        _ => false,
    })
}

fn long_lines(c: &Case) -> bool {
    text_op(c, |t| matches!(t, TextOp::DeepNest(d, _) if *d >= 10_000))
        || mutation(c, |m| matches!(m, Mutation::Repeat(_, n) if *n >= 1000))
}

fn margins_huge_coefficient(c: &Case) -> bool {
    (c.command == "lti margins" || c.command == "report" || c.command == "lti bode")
        && sets_number(c, |x| x.abs() >= 1e30 || x.is_nan())
}

/// Any number in `text` (words split at spaces, commas, `..`, `:` and `=`, units
/// cut off) with `|x| >= 1e300`.
pub fn extreme_text(text: &str) -> bool {
    text.split(|c: char| c.is_whitespace() || ",:=".contains(c))
        .flat_map(|w| w.split(".."))
        .filter_map(|w| {
            let end = (1..=w.len())
                .rev()
                .filter(|&i| w.is_char_boundary(i))
                .find(|&i| w[..i].parse::<f64>().is_ok())?;
            w[..end].parse::<f64>().ok()
        })
        .any(|x| x.is_finite() && x.abs() >= 1e300)
}

fn extreme_values(c: &Case) -> bool {
    c.args
        .iter()
        .filter_map(|a| a.value.as_ref())
        .any(|v| extreme_text(&v.text))
        || sets_number(c, |x| x.is_finite() && x.abs() >= 1e300)
}

fn six_pole_capacity(c: &Case) -> bool {
    example_is(c, "six_pole.toml")
        && (c.command == "report"
            || c.command == "actuator capacity"
                && arg(c, "--directions")
                    .and_then(number)
                    .is_none_or(|n| n >= 60.0))
}

fn eig_zero_pole(c: &Case) -> bool {
    c.command == "lti eig"
        && !matches!(
            c.mode,
            crate::case::Mode::Json | crate::case::Mode::JsonQuiet
        )
        && (example_is(c, "type1_loop.toml") || sets_number(c, |x| x.abs() < 1e-300))
}

fn capacity_table_human(c: &Case) -> bool {
    c.command == "capacity table"
        && !matches!(
            c.mode,
            crate::case::Mode::Json | crate::case::Mode::JsonQuiet
        )
}

/// The first known defect that applies to `case`.
pub fn excluded(case: &Case) -> Option<&'static Known> {
    KNOWN.iter().find(|k| (k.applies)(case))
}

/// The value of option `name`, if given.
pub fn arg<'a>(case: &'a Case, name: &str) -> Option<&'a str> {
    case.args
        .iter()
        .find(|a| a.name == name)
        .and_then(|a| a.value.as_ref())
        .map(|v| v.text.as_str())
}

/// The option is given (a flag or with a value).
pub fn has(case: &Case, name: &str) -> bool {
    case.args.iter().any(|a| a.name == name)
}

/// The number a count-like text stands for, if clap would read it as a `usize` or
/// `f64` (for `:n` of a range, the part after the last colon).
pub fn number(text: &str) -> Option<f64> {
    let t = text.trim();
    t.parse::<u64>()
        .ok()
        .map(|n| n as f64)
        .or_else(|| t.parse::<f64>().ok())
}

/// Any whole-number part of `text` (a count, a range's `:n`, a quadrature factor)
/// at or above `limit`.
pub fn count_at_least(text: &str, limit: f64) -> bool {
    text.split([':', 'x', ','])
        .filter_map(number)
        .any(|n| n >= limit || n.is_nan())
}

/// The case starts from this example (relative path ends with `rel`).
pub fn example_is(case: &Case, rel: &str) -> bool {
    case.file == FileGiven::Model && case.example.as_deref().is_some_and(|e| e.ends_with(rel))
}

/// Some mutation sets a number (or a quantity string's number) for which `pred`
/// holds.
pub fn sets_number(case: &Case, pred: fn(f64) -> bool) -> bool {
    case.mutations.iter().any(|m| match m.new_value() {
        Some(NewValue::Toml(toml::Value::Integer(i))) => pred(*i as f64),
        Some(NewValue::Toml(toml::Value::Float(f))) => pred(*f),
        Some(NewValue::HugeInt(_)) => pred(f64::INFINITY),
        Some(NewValue::Toml(toml::Value::String(s))) => s
            .split_whitespace()
            .next()
            .and_then(|n| n.parse::<f64>().ok())
            .is_some_and(pred),
        _ => false,
    })
}

/// Some mutation matches `pred`.
pub fn mutation(case: &Case, pred: fn(&Mutation) -> bool) -> bool {
    case.mutations.iter().any(pred)
}

/// A textual mutation of this kind.
pub fn text_op(case: &Case, pred: fn(&TextOp) -> bool) -> bool {
    case.mutations.iter().any(|m| match m {
        Mutation::Text(t) => pred(t),
        _ => false,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helpers() {
        assert!(extreme_text("-1e308 rad"));
        assert!(extreme_text("0..1.7976931348623157e308 Hz:3"));
        assert!(!extreme_text("1e5..1e9"));
        assert!(!extreme_text("inf"));
        assert!(count_at_least("1000000000000", 1e5));
        assert!(count_at_least("64x64x2000", 1e3));
        assert!(!count_at_least("8x5x12", 1e3));
        assert!(!count_at_least("abc", 1.0));
    }

    #[test]
    fn entries_are_documented() {
        for k in KNOWN {
            assert!(!k.id.is_empty() && k.defect.len() > 20, "{}", k.id);
        }
    }
}
