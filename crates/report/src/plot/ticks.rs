//! Tick positions and labels, and the `plotters` coordinate that uses them.
//!
//! Everything here works in *axis space*: the value itself on a linear axis,
//! its base-10 logarithm on a log axis. The renderer transforms data once,
//! so mapping to pixels is linear and clipping is plain geometry.

use std::ops::Range;

use plotters::coord::ranged1d::{
    KeyPointHint, KeyPointWeight, NoDefaultFormatting, Ranged, ValueFormatter,
};

use super::Scale;
use crate::number::{NumberFormat, format_round_trip};

/// Labelled (major) and unlabelled (minor) ticks, in axis space.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Ticks {
    pub major: Vec<f64>,
    pub labels: Vec<String>,
    pub minor: Vec<f64>,
}

/// The position of `value` in axis space, or `None` when it cannot be shown.
pub(crate) fn to_axis(scale: Scale, value: f64) -> Option<f64> {
    match scale {
        Scale::Linear if value.is_finite() => Some(value),
        Scale::Log10 if value.is_finite() && value > 0.0 => Some(value.log10()),
        _ => None,
    }
}

/// Ticks for the axis-space range `lo..hi` (`lo < hi`, both finite), with at
/// most about `max_major` labels.
pub(crate) fn ticks(scale: Scale, lo: f64, hi: f64, max_major: usize, step: Option<f64>) -> Ticks {
    let max_major = max_major.max(2);
    match scale {
        Scale::Linear => linear_ticks(lo, hi, max_major, step),
        Scale::Log10 => log_ticks(lo, hi, max_major),
    }
}

/// Multiples of a 1-2-2.5-5 step (or the given step), with minor ticks
/// between them.
fn linear_ticks(lo: f64, hi: f64, max_major: usize, step: Option<f64>) -> Ticks {
    let span = hi - lo;
    let chosen = step.and_then(|step| fitted_step(lo, hi, max_major, step));
    let (step, minor_div, decimals) = match chosen {
        Some(step) => (step, 1, decimals_of(step)),
        None => {
            let raw = span / (max_major - 1) as f64;
            let exponent = raw.log10().floor();
            let base = 10f64.powf(exponent);
            let (mantissa, minor_div, extra) = [
                (1.0, 5, 0),
                (2.0, 4, 0),
                (2.5, 5, 1),
                (5.0, 5, 0),
                (10.0, 5, -1),
            ]
            .into_iter()
            .find(|(m, _, _)| m * base >= raw * (1.0 - 1e-12))
            .unwrap_or((10.0, 5, -1));
            let decimals = (extra - exponent as i64).max(0) as usize;
            (mantissa * base, minor_div, decimals)
        }
    };
    if !(span.is_finite() && step.is_finite() && step > 0.0) || span / step > 1000.0 {
        let format = NumberFormat::significant(3);
        return Ticks {
            major: vec![lo, hi],
            labels: vec![format.format(lo), format.format(hi)],
            minor: Vec::new(),
        };
    }
    let multiples = |step: f64| -> Vec<f64> {
        let first = (lo / step - 1e-9).ceil() as i64;
        let last = (hi / step + 1e-9).floor() as i64;
        (first..=last).take(1001).map(|k| k as f64 * step).collect()
    };
    let major = multiples(step);
    let minor = if minor_div > 1 {
        let fine = step / f64::from(minor_div);
        multiples(fine)
            .into_iter()
            .filter(|u| !major.iter().any(|m| (m - u).abs() < fine * 1e-6))
            .collect()
    } else {
        Vec::new()
    };
    let labels = linear_labels(&major, step, decimals);
    Ticks {
        major,
        labels,
        minor,
    }
}

/// `step` doubled until at most `max_major` multiples fit in `lo..=hi`;
/// `None` when fewer than two multiples fit (or the step is unusable).
fn fitted_step(lo: f64, hi: f64, max_major: usize, step: f64) -> Option<f64> {
    if !(step.is_finite() && step > 0.0) {
        return None;
    }
    let count = |s: f64| ((hi / s + 1e-9).floor() - (lo / s - 1e-9).ceil() + 1.0).max(0.0);
    let mut s = step;
    for _ in 0..64 {
        if count(s) <= max_major as f64 {
            return (count(s) >= 2.0).then_some(s);
        }
        s *= 2.0;
    }
    None
}

/// Digits after the point needed to write `step` exactly (at most 10).
fn decimals_of(step: f64) -> usize {
    let text = format_round_trip(step);
    if text.contains('e') {
        return 10;
    }
    text.split_once('.')
        .map_or(0, |(_, fraction)| fraction.len().min(10))
}

fn linear_labels(values: &[f64], step: f64, decimals: usize) -> Vec<String> {
    let largest = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if largest < 1e6 && step >= 1e-4 {
        return values
            .iter()
            .map(|v| NumberFormat::fixed(decimals).format(*v))
            .collect();
    }
    // Exponent notation with just enough digits to tell neighbours apart.
    let digits = (largest.log10().floor() - step.log10().floor() + 2.0).clamp(1.0, 15.0) as usize;
    let format = NumberFormat::significant(digits).fixed_exponents(0, -1);
    values
        .iter()
        .map(|&v| {
            if v == 0.0 {
                "0".to_string()
            } else {
                format.format(v)
            }
        })
        .collect()
}

/// Decades when the range spans at least two of them, else 1-2-5 or 1…9
/// multiples, else linear ticks in value space.
fn log_ticks(lo: f64, hi: f64, max_major: usize) -> Ticks {
    let first = (lo - 1e-9).ceil() as i64;
    let last = (hi + 1e-9).floor() as i64;
    let decades = (last - first + 1).max(0) as usize;
    if decades >= 2 {
        let stride = decades.div_ceil(max_major).max(1) as i64;
        let major_k: Vec<i64> = (first..=last)
            .filter(|k| k.rem_euclid(stride) == 0)
            .collect();
        let minor = if stride == 1 && decades <= 12 {
            multiples_in(lo, hi, &[2, 3, 4, 5, 6, 7, 8, 9])
        } else {
            (first..=last)
                .filter(|k| k.rem_euclid(stride) != 0)
                .map(|k| k as f64)
                .collect()
        };
        let superscript = major_k.iter().any(|k| !(-3..=4).contains(k));
        let labels = major_k
            .iter()
            .map(|&k| decade_label(k, superscript))
            .collect();
        return Ticks {
            major: major_k.into_iter().map(|k| k as f64).collect(),
            labels,
            minor,
        };
    }
    for mantissas in [&[1_u8, 2, 5][..], &[1, 2, 3, 4, 5, 6, 7, 8, 9][..]] {
        let major = multiples_in(lo, hi, mantissas);
        if major.len() >= 2 && major.len() <= max_major.max(3) {
            let minor = multiples_in(lo, hi, &[1, 2, 3, 4, 5, 6, 7, 8, 9])
                .into_iter()
                .filter(|u| !major.iter().any(|m| (m - u).abs() < 1e-9))
                .collect();
            let labels = major.iter().map(|&u| plain_label(10f64.powf(u))).collect();
            return Ticks {
                major,
                labels,
                minor,
            };
        }
    }
    // Less than a factor of two or so: linear ticks between the values.
    let linear = linear_ticks(10f64.powf(lo), 10f64.powf(hi), max_major, None);
    let mut major = Vec::new();
    let mut labels = Vec::new();
    for (value, label) in linear.major.iter().zip(linear.labels) {
        if let Some(u) = to_axis(Scale::Log10, *value) {
            major.push(u);
            labels.push(label);
        }
    }
    let minor = linear
        .minor
        .iter()
        .filter_map(|v| to_axis(Scale::Log10, *v))
        .collect();
    Ticks {
        major,
        labels,
        minor,
    }
}

/// `log10(m · 10^k)` for every mantissa `m` and decade `k` inside `lo..=hi`.
fn multiples_in(lo: f64, hi: f64, mantissas: &[u8]) -> Vec<f64> {
    let mut out = Vec::new();
    let first = lo.floor() as i64;
    let last = hi.ceil() as i64;
    for k in first..=last {
        for &m in mantissas {
            let u = k as f64 + f64::from(m).log10();
            if u >= lo - 1e-9 && u <= hi + 1e-9 {
                out.push(u);
            }
        }
    }
    out
}

/// `0.01`, `1`, `1000` for decades in 1e-3..=1e4, `10⁻⁶`, `10⁹` otherwise.
fn decade_label(k: i64, superscript: bool) -> String {
    if superscript {
        let digits: String = k
            .to_string()
            .chars()
            .map(|c| match c {
                '-' => '⁻',
                '0' => '⁰',
                '1' => '¹',
                '2' => '²',
                '3' => '³',
                '4' => '⁴',
                '5' => '⁵',
                '6' => '⁶',
                '7' => '⁷',
                '8' => '⁸',
                '9' => '⁹',
                other => other,
            })
            .collect();
        format!("10{digits}")
    } else if k >= 0 {
        format!("1{}", "0".repeat(k as usize))
    } else {
        format!("0.{}1", "0".repeat((-k - 1) as usize))
    }
}

/// A single-digit multiple of a power of ten, written plainly where readable.
fn plain_label(value: f64) -> String {
    NumberFormat::significant(1)
        .fixed_exponents(-4, 5)
        .format(value)
}

/// A `plotters` axis in axis space with precomputed ticks.
pub(crate) struct AxisCoord {
    lo: f64,
    hi: f64,
    ticks: Ticks,
    show_labels: bool,
}

impl AxisCoord {
    pub(crate) fn new(lo: f64, hi: f64, ticks: Ticks, show_labels: bool) -> Self {
        AxisCoord {
            lo,
            hi,
            ticks,
            show_labels,
        }
    }
}

impl Ranged for AxisCoord {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let fraction = (value - self.lo) / (self.hi - self.lo);
        let pixel = f64::from(limit.0) + fraction * f64::from(limit.1 - limit.0);
        // Values are clipped before drawing; the clamp only guards the cast.
        pixel.round().clamp(-1e7, 1e7) as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        let inside = |u: &&f64| **u >= self.lo - 1e-9 && **u <= self.hi + 1e-9;
        match hint.weight() {
            KeyPointWeight::Bold => self.ticks.major.iter().filter(inside).copied().collect(),
            KeyPointWeight::Any => {
                let mut all: Vec<f64> = self
                    .ticks
                    .major
                    .iter()
                    .chain(&self.ticks.minor)
                    .filter(inside)
                    .copied()
                    .collect();
                all.sort_by(f64::total_cmp);
                all
            }
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for AxisCoord {
    fn format(value: &f64) -> String {
        format_round_trip(*value)
    }

    fn format_ext(&self, value: &f64) -> String {
        if !self.show_labels {
            return String::new();
        }
        let tolerance = (self.hi - self.lo) * 1e-9;
        self.ticks
            .major
            .iter()
            .zip(&self.ticks.labels)
            .find(|(u, _)| (*u - value).abs() <= tolerance)
            .map_or_else(|| format_round_trip(*value), |(_, label)| label.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_ticks_use_nice_steps() {
        let t = ticks(Scale::Linear, 0.0, 1.0, 6, None);
        assert_eq!(t.labels, ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        let t = ticks(Scale::Linear, -180.0, 0.0, 6, Some(45.0));
        assert_eq!(t.labels, ["-180", "-135", "-90", "-45", "0"]);
        let t = ticks(Scale::Linear, -720.0, 0.0, 6, Some(45.0));
        assert_eq!(t.labels, ["-720", "-540", "-360", "-180", "0"]);
        let t = ticks(Scale::Linear, -10.0, 10.0, 6, Some(45.0));
        assert_eq!(t.labels, ["-10", "-5", "0", "5", "10"]);
        let t = ticks(Scale::Linear, 0.0, 1.0, 6, Some(0.25));
        assert_eq!(t.labels, ["0.00", "0.25", "0.50", "0.75", "1.00"]);
        let t = ticks(Scale::Linear, 0.0, 10.0, 5, None);
        assert_eq!(t.labels, ["0.0", "2.5", "5.0", "7.5", "10.0"]);
        let t = ticks(Scale::Linear, 1e6, 5e6, 5, None);
        assert_eq!(t.labels, ["1e+06", "2e+06", "3e+06", "4e+06", "5e+06"]);
        let t = ticks(Scale::Linear, 0.0, 3e-6, 4, None);
        assert_eq!(t.labels, ["0", "1e-06", "2e-06", "3e-06"]);
    }

    #[test]
    fn log_ticks_are_decades_with_readable_labels() {
        let t = ticks(Scale::Log10, -2.0, 4.0, 10, None);
        assert_eq!(t.labels, ["0.01", "0.1", "1", "10", "100", "1000", "10000"]);
        assert_eq!(t.minor.len(), 6 * 8);
        let t = ticks(Scale::Log10, -6.0, 1.0, 10, None);
        assert_eq!(t.labels[0], "10⁻⁶");
        assert_eq!(t.labels[7], "10¹");
        let t = ticks(Scale::Log10, -30.0, 30.0, 8, None);
        assert!(t.major.len() <= 8, "{:?}", t.labels);
        assert!(t.labels.contains(&"10⁰".to_string()));
    }

    #[test]
    fn short_log_ranges_fall_back_to_multiples() {
        let t = ticks(Scale::Log10, 2f64.log10(), 60f64.log10(), 8, None);
        assert_eq!(t.labels, ["2", "5", "10", "20", "50"]);
        let t = ticks(Scale::Log10, 3f64.log10(), 8f64.log10(), 8, None);
        assert_eq!(t.labels, ["3", "4", "5", "6", "7", "8"]);
        let t = ticks(Scale::Log10, 3.1f64.log10(), 3.9f64.log10(), 8, None);
        assert!(t.major.len() >= 2, "{:?}", t.labels);
    }
}
