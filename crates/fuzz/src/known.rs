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

/// The exclusion list (see the module docs). Empty: every defect it listed (outputs
/// over inputs, unbounded counts, durations and model sizes, long-line errors, the
/// margins of huge coefficients, extreme values overflowing to inf, the slow six-pole
/// capacity, `inf` in the eig and capacity tables) is fixed, and its inputs are in the
/// CI sample again.
pub const KNOWN: &[Known] = &[];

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
