//! Bode data (magnitude in dB, unwrapped phase in degrees) from a frequency response,
//! and the frequency grids that go with it.

use std::f64::consts::PI;

use crate::error::{LtiError, Result};
use crate::freqresp::FrequencyResponse;
use crate::names::SignalNames;
use crate::state_space::StateSpace;
use crate::zeros::{poles, zeros};

/// Magnitude and phase of every channel of a sampled frequency response.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Bode {
    /// Frequencies, Hz.
    #[serde(rename = "frequency_hz")]
    pub frequency: Vec<f64>,
    /// `channels[c]` is `(output name, input name)` of row `c` below, in the order
    /// output-major: (y0,u0), (y0,u1), ..., (y1,u0), ...
    pub channels: Vec<(String, String)>,
    /// `magnitude_db[c][k]`: `20 log10 |H|` of channel `c` at frequency `k`.
    /// `None` (JSON `null`) where `H` is exactly zero.
    pub magnitude_db: Vec<Vec<Option<f64>>>,
    /// `phase_deg[c][k]`: phase of channel `c`, degrees, unwrapped along frequency
    /// so that consecutive samples never jump by more than 180 degrees.
    pub phase_deg: Vec<Vec<f64>>,
}

/// Converts a frequency response into Bode data with signal names for the channels.
///
/// Phase unwrapping starts from the principal value at the lowest frequency.
pub fn bode(response: &FrequencyResponse, names: &SignalNames) -> Bode {
    let (p, m) = (response.outputs, response.inputs);
    let mut channels = Vec::with_capacity(p * m);
    let mut magnitude_db = Vec::with_capacity(p * m);
    let mut phase_deg = Vec::with_capacity(p * m);
    for i in 0..p {
        for j in 0..m {
            let h = response.channel(i, j);
            let output = names
                .outputs
                .get(i)
                .cloned()
                .unwrap_or_else(|| format!("y{i}"));
            let input = names
                .inputs
                .get(j)
                .cloned()
                .unwrap_or_else(|| format!("u{j}"));
            channels.push((output, input));
            magnitude_db.push(
                h.iter()
                    .map(|v| {
                        let mag = v.norm();
                        (mag > 0.0).then(|| 20.0 * mag.log10())
                    })
                    .collect(),
            );
            phase_deg.push(unwrap_degrees(h.iter().map(|v| v.arg())));
        }
    }
    Bode {
        frequency: response.omega.iter().map(|w| w / (2.0 * PI)).collect(),
        channels,
        magnitude_db,
        phase_deg,
    }
}

/// Unwraps a sequence of phase angles (radians) into continuous degrees.
pub fn unwrap_degrees(phases: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut out = Vec::new();
    let mut offset = 0.0;
    let mut previous: Option<f64> = None;
    for phase in phases {
        if let Some(prev) = previous {
            let jump = phase - prev;
            // Shift by whole turns so the step from the last sample is in (-pi, pi].
            offset -= 2.0 * PI * (jump / (2.0 * PI)).round();
        }
        previous = Some(phase);
        out.push((phase + offset).to_degrees());
    }
    out
}

/// `count` frequencies spaced evenly in log10 from `low` to `high` (both included).
///
/// Errors unless `0 < low < high` are finite and `count >= 2`.
pub fn logspace(low: f64, high: f64, count: usize) -> Result<Vec<f64>> {
    if !(low.is_finite() && high.is_finite() && low > 0.0 && high > low) {
        return Err(LtiError::Invalid(format!(
            "frequency range {low} .. {high} is invalid: need 0 < low < high, both finite"
        )));
    }
    if count < 2 {
        return Err(LtiError::OutOfRange {
            name: "number of frequencies",
            value: count as f64,
            valid: "at least 2".into(),
        });
    }
    let (a, b) = (low.log10(), high.log10());
    let step = (b - a) / (count - 1) as f64;
    Ok((0..count)
        .map(|k| {
            if k + 1 == count {
                high
            } else {
                10f64.powf(a + step * k as f64)
            }
        })
        .collect())
}

/// A default plotting range (rad/s) covering a set of characteristic
/// frequencies (|poles|, |zeros|): a decade below the smallest nonzero one to a
/// decade above the largest; 0.1 .. 10 rad/s when there are none.
pub fn default_range(characteristic: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for w in characteristic {
        if w.is_finite() && w > 1e-12 {
            lo = lo.min(w);
            hi = hi.max(w);
        }
    }
    if hi == 0.0 {
        return (0.1, 10.0);
    }
    let low = 10f64.powf((lo / 10.0).log10().floor());
    let high = 10f64.powf((hi * 10.0).log10().ceil());
    (low, high)
}

/// [`default_range`] of a system: its pole magnitudes and, for SISO systems,
/// its zero magnitudes (rad/s).
///
/// Errors only if the poles cannot be computed; zeros that cannot be computed
/// are left out (they only refine the range).
pub fn default_frequency_range(sys: &StateSpace) -> Result<(f64, f64)> {
    let mut characteristic: Vec<f64> = poles(sys)?.iter().map(|p| p.norm()).collect();
    if sys.is_siso() {
        if let Ok(z) = zeros(sys) {
            characteristic.extend(z.iter().map(|z| z.norm()));
        }
    }
    Ok(default_range(characteristic))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unwrap_removes_full_turn_jumps() {
        let wrapped = [170.0_f64, 179.0, -179.0, -170.0, 175.0].map(f64::to_radians);
        let deg = unwrap_degrees(wrapped);
        let expected = [170.0, 179.0, 181.0, 190.0, 175.0];
        for (d, e) in deg.iter().zip(expected) {
            assert!((d - e).abs() < 1e-9, "{deg:?}");
        }
    }

    #[test]
    fn logspace_hits_both_ends() {
        let f = logspace(0.01, 100.0, 5).unwrap();
        assert_eq!(f.len(), 5);
        assert!((f[0] - 0.01).abs() < 1e-18 && f[4] == 100.0 && (f[2] - 1.0).abs() < 1e-12);
        assert!(logspace(1.0, 1.0, 3).is_err() && logspace(1.0, 2.0, 1).is_err());
    }

    #[test]
    fn default_range_spans_a_decade_either_side() {
        assert_eq!(default_range([14.14, 200.0]), (1.0, 10000.0));
        assert_eq!(default_range([0.0]), (0.1, 10.0));
    }
}
