//! Compliance and MIMO sensitivity for API 617 / ISO 14839-3 assessments (spec 8.8,
//! 8.15-8.16).
//!
//! - [`plant_compliance`]: the rotor's force-to-displacement transfer function at each
//!   bearing axis, from the actuator force to the displacement at the same location,
//!   loops open (the structural model only: no magnet negative stiffness, no
//!   amplifier, no controller);
//! - [`closed_loop_compliance`]: the same with all loops closed (a disturbance force at
//!   the actuator `A.x.f` to the rotor displacement there `A.x.w`);
//! - [`mimo_sensitivity`]: the largest singular value of the sensitivity matrix
//!   `S(jw) = (I + L(jw))^-1` of all AMB loops broken at the actuator command summing
//!   points (the closed-loop map from the injected signals `A.x.u` to the commands
//!   `A.x.u_total`), with its peak and ISO 14839-3 zone.
//!
//! Frequencies are in Hz, magnitudes in m/N for compliances, phases in degrees.

use std::f64::consts::PI;

use faer::Mat;
use num_complex::Complex64;

use ambkit_lti::freqresp::{FrequencyMethod, FrequencyOptions, frequency_response};
use ambkit_lti::{SignalNames, StateSpace, Timebase};

use crate::closed_loop::{ClosedLoop, IsoZone, StructuralModel, assemble, iso_14839_zone};
use crate::components::Actuator;
use crate::error::{Result, RotorError};
use crate::unbalance::{complex_pairs, require_stable};

/// The compliance of one bearing axis over frequency.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AxisCompliance {
    /// The actuator axis, e.g. `A1.x`.
    pub axis: String,
    /// `w / f` per frequency, m/N; serialized as `[re, im]` pairs.
    #[serde(serialize_with = "complex_pairs")]
    pub values: Vec<Complex64>,
    /// `|w / f|`, m/N.
    pub magnitude: Vec<f64>,
    /// `arg(w / f)`, degrees.
    pub phase_deg: Vec<f64>,
    /// Largest magnitude over the grid, m/N.
    pub peak: f64,
    /// Frequency of the peak, Hz.
    pub peak_hz: f64,
}

/// Compliance of every bearing axis.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Compliance {
    /// Frequencies, Hz.
    pub frequencies_hz: Vec<f64>,
    /// True for the closed-loop compliance, false for the open-loop plant.
    pub closed_loop: bool,
    /// One entry per actuator axis.
    pub axes: Vec<AxisCompliance>,
}

/// The MIMO sensitivity of all AMB loops over frequency.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MimoSensitivity {
    /// Frequencies, Hz.
    pub frequencies_hz: Vec<f64>,
    /// The actuator axes, the order of the rows and columns of `S`.
    pub axes: Vec<String>,
    /// `sigma_max(S(j w))` per frequency.
    pub sigma_max: Vec<f64>,
    /// `|S_ii(j w)|` per axis and frequency (`diagonal[axis][k]`): the sensitivity of
    /// each loop with the others closed.
    pub diagonal: Vec<Vec<f64>>,
    /// Largest `sigma_max` over the grid.
    pub peak: f64,
    /// Frequency of the peak, Hz.
    pub peak_hz: f64,
    /// ISO 14839-3 zone of `peak`.
    pub zone: IsoZone,
}

fn check_frequencies(frequencies_hz: &[f64]) -> Result<Vec<f64>> {
    if frequencies_hz.is_empty() {
        return Err(RotorError::InvalidOption {
            option: "frequencies",
            value: 0.0,
            valid: "at least one frequency (Hz)".into(),
        });
    }
    frequencies_hz
        .iter()
        .map(|&f| {
            if f.is_finite() && f >= 0.0 {
                Ok(2.0 * PI * f)
            } else {
                Err(RotorError::InvalidOption {
                    option: "frequency",
                    value: f,
                    valid: "finite and >= 0 Hz".into(),
                })
            }
        })
        .collect()
}

/// The subsystem of `sys` from the named inputs to the named outputs.
fn subsystem(sys: &StateSpace, inputs: &[String], outputs: &[String]) -> Result<StateSpace> {
    let names = sys.names();
    let find = |list: &[String], name: &str, kind: &str| {
        list.iter()
            .position(|n| n == name)
            .ok_or_else(|| RotorError::Component {
                element: format!("{kind} {name:?}"),
                problem: format!("the closed loop has no such {kind}; {kind}s are {list:?}"),
            })
    };
    let ii: Vec<usize> = inputs
        .iter()
        .map(|s| find(&names.inputs, s, "input"))
        .collect::<Result<_>>()?;
    let oo: Vec<usize> = outputs
        .iter()
        .map(|s| find(&names.outputs, s, "output"))
        .collect::<Result<_>>()?;
    let n = sys.states();
    let (b, c, d) = (sys.b(), sys.c(), sys.d());
    Ok(StateSpace::with_names(
        sys.a().clone(),
        Mat::from_fn(n, ii.len(), |r, k| b[(r, ii[k])]),
        Mat::from_fn(oo.len(), n, |k, s| c[(oo[k], s)]),
        Mat::from_fn(oo.len(), ii.len(), |o, i| d[(oo[o], ii[i])]),
        SignalNames {
            inputs: inputs.to_vec(),
            outputs: outputs.to_vec(),
            states: names.states.clone(),
        },
        Timebase::Continuous,
    )?)
}

fn peak_of(mags: &[f64], frequencies_hz: &[f64]) -> (f64, f64) {
    mags.iter()
        .zip(frequencies_hz)
        .fold((f64::NEG_INFINITY, 0.0), |acc, (&m, &f)| {
            if m > acc.0 { (m, f) } else { acc }
        })
}

fn diagonal_compliance(
    sys: &StateSpace,
    axes: &[String],
    frequencies_hz: &[f64],
    omega: &[f64],
    closed_loop: bool,
) -> Result<Compliance> {
    let inputs: Vec<String> = axes.iter().map(|a| format!("{a}.f")).collect();
    let outputs: Vec<String> = axes.iter().map(|a| format!("{a}.w")).collect();
    let sub = subsystem(sys, &inputs, &outputs)?;
    let resp = frequency_response(
        &sub,
        omega,
        &FrequencyOptions {
            method: FrequencyMethod::Hessenberg,
        },
    )?;
    let axes = axes
        .iter()
        .enumerate()
        .map(|(i, axis)| {
            let values = resp.channel(i, i);
            let magnitude: Vec<f64> = values.iter().map(|v| v.norm()).collect();
            let (peak, peak_hz) = peak_of(&magnitude, frequencies_hz);
            AxisCompliance {
                axis: axis.clone(),
                phase_deg: values.iter().map(|v| v.arg().to_degrees()).collect(),
                values,
                magnitude,
                peak,
                peak_hz,
            }
        })
        .collect();
    Ok(Compliance {
        frequencies_hz: frequencies_hz.to_vec(),
        closed_loop,
        axes,
    })
}

/// The open-loop plant compliance (API 617): for every axis of every actuator, the
/// transfer function from a force at the actuator location to the rotor displacement
/// there, `r^T (K - w^2 M + j w (C + Omega G))^-1 r` of the structural model (the
/// actuators' gains, negative stiffness and dynamics are not part of it: the rotor
/// alone, loops open).
///
/// Cost: one Hessenberg reduction of the 2q-state plant, then O(q^2) per frequency.
///
/// Errors: no actuator; an actuator outside the rotor; an empty or negative frequency
/// list; a frequency at an undamped pole (e.g. 0 Hz for a free-free rotor).
pub fn plant_compliance(
    model: &StructuralModel,
    actuators: &[Actuator],
    frequencies_hz: &[f64],
) -> Result<Compliance> {
    let omega = check_frequencies(frequencies_hz)?;
    if actuators.is_empty() {
        return Err(RotorError::InvalidOption {
            option: "actuators",
            value: 0.0,
            valid: "at least one actuator".into(),
        });
    }
    let ideal: Vec<Actuator> = actuators
        .iter()
        .map(|a| Actuator::ideal_force(&a.name, a.position))
        .collect();
    let open = assemble(model, &[], &ideal, &[])?;
    diagonal_compliance(
        &open.system,
        &open.actuator_axes,
        frequencies_hz,
        &omega,
        false,
    )
}

/// The closed-loop compliance: for every actuator axis `A.x`, the closed-loop transfer
/// function from the disturbance force `A.x.f` to the displacement `A.x.w`, all loops
/// closed.
///
/// Errors: an unstable closed loop (listing its unstable modes); an empty or negative
/// frequency list.
pub fn closed_loop_compliance(
    closed_loop: &ClosedLoop,
    frequencies_hz: &[f64],
) -> Result<Compliance> {
    let omega = check_frequencies(frequencies_hz)?;
    require_stable(closed_loop.system.a(), "its compliance")?;
    diagonal_compliance(
        &closed_loop.system,
        &closed_loop.actuator_axes,
        frequencies_hz,
        &omega,
        true,
    )
}

/// The MIMO sensitivity `S(jw) = (I + L(jw))^-1` of all AMB loops, broken at the
/// actuator command summing points: the closed-loop transfer matrix from `A.x.u` to
/// `A.x.u_total` over every actuator axis. Its largest singular value per frequency
/// (complex SVD), the peak over the grid and the ISO 14839-3 zone of the peak.
///
/// Cost: one Hessenberg reduction, then O(n^2 k) per frequency for k axes, plus a
/// k x k SVD. Accuracy: see [`mimo_sensitivity_with`].
///
/// Errors: an unstable closed loop (listing its unstable modes; the sensitivity of an
/// unstable loop is meaningless); no actuator axis; an empty or negative frequency
/// list.
pub fn mimo_sensitivity(
    closed_loop: &ClosedLoop,
    frequencies_hz: &[f64],
) -> Result<MimoSensitivity> {
    mimo_sensitivity_with(
        closed_loop,
        frequencies_hz,
        &FrequencyOptions {
            method: FrequencyMethod::Hessenberg,
        },
    )
}

/// [`mimo_sensitivity`] with a chosen frequency-response method. `S` is formed as
/// `I + C (jwI - A)^-1 B`, so its rounding error is relative to the identity; on large,
/// stiff finite-element closed loops the Hessenberg method can lose a few more digits
/// than [`FrequencyMethod::Direct`] (O(n^3) per frequency), which is the reference.
pub fn mimo_sensitivity_with(
    closed_loop: &ClosedLoop,
    frequencies_hz: &[f64],
    options: &FrequencyOptions,
) -> Result<MimoSensitivity> {
    let omega = check_frequencies(frequencies_hz)?;
    let axes = closed_loop.actuator_axes.clone();
    if axes.is_empty() {
        return Err(RotorError::Component {
            element: "closed loop".into(),
            problem: "it has no actuator axes, so it has no sensitivity".into(),
        });
    }
    require_stable(closed_loop.system.a(), "its sensitivity")?;
    let inputs: Vec<String> = axes.iter().map(|a| format!("{a}.u")).collect();
    let outputs: Vec<String> = axes.iter().map(|a| format!("{a}.u_total")).collect();
    let sub = subsystem(&closed_loop.system, &inputs, &outputs)?;
    let resp = frequency_response(&sub, &omega, options)?;
    let k = axes.len();
    let mut sigma_max = Vec::with_capacity(omega.len());
    for (t, hz) in frequencies_hz.iter().enumerate() {
        let s = Mat::from_fn(k, k, |i, j| resp.at(t, i, j));
        let sv = s.singular_values().map_err(|_| RotorError::NoConvergence {
            algorithm: "complex singular value decomposition",
            iterations: 0,
            detail: format!("sensitivity matrix at {hz} Hz"),
        })?;
        sigma_max.push(sv.first().copied().unwrap_or(0.0));
    }
    let diagonal = (0..k)
        .map(|i| resp.channel(i, i).iter().map(|v| v.norm()).collect())
        .collect();
    let (peak, peak_hz) = peak_of(&sigma_max, frequencies_hz);
    Ok(MimoSensitivity {
        frequencies_hz: frequencies_hz.to_vec(),
        axes,
        sigma_max,
        diagonal,
        peak,
        peak_hz,
        zone: iso_14839_zone(peak),
    })
}
