//! `ambkit system sensitivity FILE`: the sensitivity of every AMB axis with the other
//! loops closed, its peak and ISO 14839-3 zone.

use std::f64::consts::PI;

use ambkit_lti::bode::default_frequency_range;
use ambkit_lti::freqresp::{
    FrequencyOptions, continuous_poles, frequency_grid, frequency_response,
};
use ambkit_model::RotorModel;
use ambkit_rotor::AxisSensitivity;
use serde::Serialize;

use super::SensitivityArgs;
use crate::error::CliError;
use crate::output::{print, print_json, write_file};

/// The JSON contract of `system sensitivity --json`.
#[derive(Serialize)]
struct SensitivityOutput {
    model: String,
    speed_rpm: f64,
    axes: Vec<AxisJson>,
}

#[derive(Serialize)]
struct AxisJson {
    axis: String,
    peak: f64,
    peak_db: f64,
    peak_hz: f64,
    zone: &'static str,
}

/// The sensitivity of every actuator axis of `model` at `speed` (rad/s). Errors (exit
/// code 1) when the closed loop is unstable.
pub fn sensitivities(model: &RotorModel, speed: f64) -> Result<Vec<AxisSensitivity>, CliError> {
    let cl = super::closed_loop(model, speed)?;
    if !cl.eigen_table()?.stable {
        return Err(super::unstable("sensitivity", model, speed));
    }
    cl.actuator_axes
        .iter()
        .map(|a| Ok(cl.sensitivity(a)?))
        .collect()
}

/// Named curves `(name, values)` over a common grid.
pub type Curves = Vec<(String, Vec<f64>)>;

/// `(frequencies in Hz, [(axis, |S| in dB)])` on a grid of 400 log-spaced points (plus
/// points around every lightly damped closed-loop pole, and the peak frequencies)
/// from 300 times below the lowest peak to a decade above the highest closed-loop
/// mode or peak: above that `|S|` is flat at 0 dB.
pub fn curves(axes: &[AxisSensitivity]) -> Result<(Vec<f64>, Curves), CliError> {
    let Some(first) = axes.first() else {
        return Ok((Vec::new(), Vec::new()));
    };
    // Every axis's S is a channel of the same closed loop: one set of poles.
    let poles = continuous_poles(&first.system)?;
    let (lo, default_hi) = default_frequency_range(&first.system)?;
    let peak = |f: fn(f64, f64) -> f64, start: f64| {
        axes.iter().map(|a| 2.0 * PI * a.peak_hz).fold(start, f)
    };
    let highest_mode = poles
        .iter()
        .filter(|p| p.re < 0.0 && p.im.abs() > 0.0)
        .map(|p| p.im.abs())
        .fold(peak(f64::max, 0.0), f64::max);
    let hi = if highest_mode > 0.0 {
        10.0 * highest_mode
    } else {
        default_hi
    };
    // From 300 times below the lowest peak (the integrator's slope below is of no
    // interest and would squeeze the plot), at most down to the default range.
    let lo = lo.max(peak(f64::min, f64::INFINITY) / 300.0).min(0.5 * hi);
    // The grid holds every axis's peak frequency, so that the curves show the peaks.
    let mut omega = frequency_grid(lo, hi, 400, &poles)?;
    omega.extend(axes.iter().map(|a| 2.0 * PI * a.peak_hz));
    omega.sort_by(f64::total_cmp);
    omega.dedup();
    let hz: Vec<f64> = omega.iter().map(|w| w / (2.0 * PI)).collect();
    let mut out = Vec::with_capacity(axes.len());
    for a in axes {
        let r = frequency_response(&a.system, &omega, &FrequencyOptions::default())?;
        let db = r
            .channel(0, 0)
            .iter()
            .map(|v| 20.0 * v.norm().max(1e-300).log10())
            .collect();
        out.push((a.axis.clone(), db));
    }
    Ok((hz, out))
}

/// Runs the subcommand.
pub fn run(args: &SensitivityArgs) -> Result<(), CliError> {
    let model = crate::rotor::load(&args.file)?;
    let speed = super::speed(&model, &args.speed)?;
    let axes = sensitivities(&model, speed)?;
    let name = model.display_name();
    if let Some(path) = &args.plot {
        let (hz, c) = curves(&axes)?;
        let svg = ambkit_report::rotor::sensitivity_svg(&format!("Sensitivity: {name}"), &hz, &c)?;
        write_file(path, svg.as_bytes())?;
    }
    if args.common.json {
        return print_json(&SensitivityOutput {
            model: name,
            speed_rpm: crate::rotor::rpm(speed),
            axes: axes
                .iter()
                .map(|a| AxisJson {
                    axis: a.axis.clone(),
                    peak: a.peak,
                    peak_db: 20.0 * a.peak.log10(),
                    peak_hz: a.peak_hz,
                    zone: ambkit_report::rotor::zone_label(a.zone),
                })
                .collect(),
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!(
        "{}\nclosed loop at {} rpm\n\n",
        crate::rotor::summary(&model),
        crate::rotor::fmt(crate::rotor::rpm(speed))
    );
    text.push_str(&ambkit_report::rotor::sensitivity_table(&axes)?.to_text());
    if let Some(path) = &args.plot {
        text.push_str(&format!(
            "\nsensitivity plot written to {}\n",
            path.display()
        ));
    }
    print(&text)
}
