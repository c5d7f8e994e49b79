//! `ambkit lgmss simulate FILE --scenario release|step|yaw360 [--duration S]
//! [--model expansion|volume] [--controller digital|continuous]
//! [--sample-time "1 ms"] [--delay] [--integrator dopri|rk4|rosenbrock] [--csv out.csv]
//! [--plot out.svg]`: the nonlinear
//! 6-DOF simulation of the core under the LQR loop of the file's weights, with
//! equilibrium-current feed-forward and gain scheduling over yaw.
//!
//! The default controller is digital (1 ms, discrete LQR of the
//! zero-order-hold model, currents held between samples): real magnetic
//! suspensions are controlled by sampled controllers (spec notes, chapter 7),
//! and with the currents held the plant between samples is not stiff, so the
//! run is over a thousand times faster than real time with the expansion
//! model (`--model volume`, the exact volume integral as the
//! magnetization's surface charges, is about fifty times slower). The
//! continuous law
//! (`--controller continuous`, or any `--integrator`) evaluates the LQR at
//! every integrator evaluation; its fast closed-loop poles make it slow.

use std::io::IsTerminal;

use ambkit_levitation::simulate::DEFAULT_SAMPLE_TIME;
use ambkit_levitation::simulate::integrator::Integrator;
use ambkit_levitation::{
    ControlMode, ForceModel, ScenarioKind, SimulationOptions, SimulationResult, Simulator,
};
use ambkit_model::LgmssModel;
use ambkit_model::units::Dimension;
use ambkit_report::simulation as render;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use super::fmt;
use crate::args::LgmssSimulateArgs;
use crate::error::CliError;
use crate::output::{print, print_json, write_file};
use crate::quantity::{self, Bare};

/// The JSON contract of `lgmss simulate --json`: the summary, then the time
/// series at the sample interval (`currents_A[i][n]` is coil `n` at
/// `time_s[i]`; `state[i]` is the 13-element state of the CSV columns 2-14).
#[derive(Serialize)]
#[expect(
    non_snake_case,
    reason = "JSON keys carry their SI units with the units' capitalization"
)]
struct SimulateOutput {
    model: String,
    scenario: String,
    force_model: String,
    controller: String,
    sample_time_s: Option<f64>,
    /// One-sample computation delay of the digital controller (`--delay`).
    computation_delay: bool,
    duration_s: f64,
    coil_names: Vec<String>,
    current_limits_A: Vec<f64>,
    max_position_error_m: f64,
    max_attitude_error_deg: f64,
    max_current_ratio: f64,
    saturated: bool,
    settled: bool,
    settling_time_s: Option<f64>,
    /// The settling band as a fraction of the peak deviation from the final value.
    settle_fraction: f64,
    /// The position band (m): `settle_fraction` of the centroid's largest
    /// distance from its final position.
    settle_band_position_m: f64,
    /// The attitude band (deg), likewise.
    settle_band_angle_deg: f64,
    final_position_error_m: f64,
    final_attitude_error_deg: f64,
    steps: usize,
    rejected_steps: usize,
    evaluations: usize,
    fit_error: Option<ambkit_levitation::simulate::field::FitError>,
    state_names: Vec<&'static str>,
    time_s: Vec<f64>,
    state: Vec<[f64; 13]>,
    commanded_yaw_deg: Vec<f64>,
    attitude_error_deg: Vec<[f64; 3]>,
    currents_A: Vec<Vec<f64>>,
}

/// A time option: seconds, or a time with a unit ("1 ms"); finite and positive.
fn time_arg(flag: &str, text: &str) -> Result<f64, CliError> {
    quantity::positive(flag, text, Dimension::TIME, Bare::si("s"))
}

/// One sentence on the run.
pub fn verdict(r: &SimulationResult) -> String {
    let m = &r.metrics;
    format!(
        "Scenario '{}': max position error {} mm, max attitude error {} deg, max |I|/limit {}{}; {}.",
        r.scenario,
        fmt(1e3 * m.max_position_error),
        fmt(m.max_attitude_error.to_degrees()),
        fmt(m.max_current_ratio),
        if m.saturated { " (saturated)" } else { "" },
        {
            let band = format!(
                "{} % of the peak deviation from the final value: {} mm, {} deg",
                fmt(100.0 * m.settle_fraction),
                fmt(1e3 * m.settle_band_position),
                fmt(m.settle_band_angle.to_degrees())
            );
            match (m.settled, m.settling_time) {
                (true, Some(t)) => format!("settled after {} s (within {band})", fmt(t)),
                _ => format!(
                    "NOT settled within the run (not within {band} over its last twentieth)"
                ),
            }
        }
    )
}

/// The report's simulation subsection: release from the 5 mm offset and the
/// 360-degree yaw turn under the digital LQR (1 ms) with the exact force
/// model (the volume integral as surface charges), each with its verdict,
/// summary table and trajectory plot. About half a second for the example.
pub fn report_subsection(model: &LgmssModel) -> Result<ambkit_report::Section, CliError> {
    let mut options = SimulationOptions::volume(model.lqr.clone());
    options.control = ControlMode::DigitalLqr {
        sample_time: DEFAULT_SAMPLE_TIME,
        substeps: 1,
    };
    let system = &model.suspension;
    let sim = Simulator::new(system, &options)?;
    let mut section = ambkit_report::Section::new("Nonlinear simulation (exact force model)")
        .paragraph(
            "The 6-DOF rigid body (quaternion attitude) under the digital LQR (1 ms samples, \
             discrete gains of the zero-order-hold model, currents held between samples and \
             saturated at their limits), with equilibrium-current feed-forward and gain \
             scheduling over the commanded yaw. Force and torque are the exact volume \
             integral over the core, evaluated as the magnetization's surface charges in the \
             fitted coil fields (`ambkit lgmss simulate --model volume`).",
        );
    for kind in [ScenarioKind::Release, ScenarioKind::Yaw360] {
        let scenario = kind.scenario(
            kind.default_duration(),
            system.core().mass(),
            system.gravity(),
        );
        let result = sim.run(&scenario, &mut |_| {})?;
        let svg = render::trajectory_svg(
            &format!(
                "Nonlinear simulation '{}': {}",
                result.scenario,
                model.display_name()
            ),
            &result,
        )?;
        section = section
            .paragraph(verdict(&result))
            .figure(
                svg,
                "Position and attitude errors and coil currents over time (exact force model).",
            )
            .table(render::summary_table(&result)?);
    }
    Ok(section)
}

/// The size policy: the samples kept (duration / --sample) and the steps taken
/// (duration / --step for the fixed-step integrators, duration / --sample-time for the
/// digital controller), refused up front when above the caps.
fn size_check(
    args: &LgmssSimulateArgs,
    options: &SimulationOptions,
    duration: f64,
    coils: usize,
) -> Result<(), CliError> {
    let samples = duration / options.sample_interval + 1.0;
    let (option, steps) = match (options.control, options.integrator) {
        (ControlMode::DigitalLqr { sample_time, .. }, _) => (
            args.sample_time
                .as_ref()
                .map(|t| format!("--sample-time {t:?}")),
            Some(duration / sample_time),
        ),
        (_, Integrator::Rk4 { step } | Integrator::Rosenbrock { step }) => (
            args.step.as_ref().map(|t| format!("--step {t:?}")),
            Some(duration / step),
        ),
        _ => (None, None),
    };
    let duration_text = match &args.duration {
        Some(t) => format!("--duration {t:?}"),
        None => format!("the default --duration of {} s", fmt(duration)),
    };
    let sample_text = match &args.sample {
        Some(t) => format!("{duration_text} with --sample {t:?}"),
        None => format!("{duration_text} with the default --sample of 1 ms"),
    };
    // time, 13 states, the commanded yaw, 3 attitude errors, the currents.
    let numbers = 1 + 13 + 1 + 3 + coils;
    let written = args.csv.is_some() || args.common.json;
    // With --json the whole time series is printed on stdout.
    crate::limits::simulation(sample_text, samples, numbers, written, None)
        .prints(args.common.json, samples * numbers as f64)
        .file_option("--csv FILE")
        .check()?;
    if let Some(steps) = steps {
        let step_text = match option {
            Some(o) => format!("{duration_text} with {o}"),
            None => duration_text,
        };
        crate::limits::simulation(step_text, 0.0, 0, false, Some(steps)).check()?;
    }
    Ok(())
}

fn progress_bar(quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(1000);
    if let Ok(style) =
        ProgressStyle::with_template("{spinner} simulating [{bar:30}] {percent}% ({eta} left)")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// Runs the subcommand.
pub fn run(args: &LgmssSimulateArgs) -> Result<(), CliError> {
    let kind: ScenarioKind = args.scenario.parse().map_err(|_| {
        CliError::argument(
            format!("--scenario {:?} is not a known scenario", args.scenario),
            "use one of --scenario release, --scenario step, --scenario yaw360",
        )
    })?;
    let model = super::load(&args.file)?;
    let mut options = match args.model.as_str() {
        "expansion" => SimulationOptions::new(model.lqr.clone()),
        "volume" => SimulationOptions::volume(model.lqr.clone()),
        other => {
            return Err(CliError::argument(
                format!("--model {other:?} is not a force model"),
                "use --model expansion (second-order field expansion) or --model volume (the exact volume integral, as surface charges)",
            ));
        }
    };
    let digital = match (args.controller.as_deref(), &args.integrator) {
        (None, None) | (Some("digital"), None) => true,
        (None, Some(_)) | (Some("continuous"), _) => false,
        (Some("digital"), Some(_)) => {
            return Err(CliError::argument(
                "--integrator applies to the continuous controller, not to --controller digital",
                "drop --integrator (the digital mode integrates by RK4 between samples) or use --controller continuous",
            ));
        }
        (Some(other), _) => {
            return Err(CliError::argument(
                format!("--controller {other:?} is not a controller"),
                "use --controller digital (sampled, zero-order hold) or --controller continuous",
            ));
        }
    };
    if args.sample_time.is_some() && !digital {
        return Err(CliError::argument(
            "--sample-time applies to the digital controller",
            "drop --sample-time or use --controller digital",
        ));
    }
    if args.delay && !digital {
        return Err(CliError::argument(
            "--delay applies to the digital controller",
            "drop --delay or use --controller digital",
        ));
    }
    options.computation_delay = args.delay;
    if digital {
        let sample_time = match &args.sample_time {
            Some(text) => time_arg("--sample-time", text)?,
            None => DEFAULT_SAMPLE_TIME,
        };
        options.control = ControlMode::DigitalLqr {
            sample_time,
            substeps: 1,
        };
    }
    let step = args
        .step
        .as_deref()
        .map(|t| time_arg("--step", t))
        .transpose()?;
    options.integrator = match args.integrator.as_deref().unwrap_or("dopri") {
        "dopri" => {
            if step.is_some() {
                return Err(CliError::argument(
                    "--step applies to the fixed-step integrators (rk4, rosenbrock)",
                    "drop --step (dopri chooses its own steps) or use --integrator rk4|rosenbrock",
                ));
            }
            options.integrator
        }
        "rk4" => Integrator::Rk4 {
            step: step.unwrap_or(1e-5),
        },
        "rosenbrock" => Integrator::Rosenbrock {
            step: step.unwrap_or(1e-3),
        },
        other => {
            return Err(CliError::argument(
                format!("--integrator {other:?} is not an integrator"),
                "use --integrator dopri (adaptive), rk4 or rosenbrock (fixed step, --step S)",
            ));
        }
    };
    if let Some(text) = &args.sample {
        options.sample_interval = time_arg("--sample", text)?;
    }
    if let Some(text) = &args.gain_step {
        options.gain_step =
            quantity::positive("--gain-step", text, Dimension::ANGLE, Bare::DEGREES)?;
    }
    let duration = match &args.duration {
        Some(text) => time_arg("--duration", text)?,
        None => kind.default_duration(),
    };
    let system = &model.suspension;
    size_check(args, &options, duration, system.array().len())?;
    let scenario = kind.scenario(duration, system.core().mass(), system.gravity());
    let design_error = |e: ambkit_levitation::LevitationError| match (&e, options.control) {
        // A discrete LQR that cannot be designed at the chosen sample time (a failed
        // Riccati solve, or a sample time too slow for the fastest unstable pole) is a
        // bad --sample-time (exit code 2), not a failed analysis.
        (
            ambkit_levitation::LevitationError::Linear { context, .. },
            ControlMode::DigitalLqr { sample_time, .. },
        ) if context.contains("Riccati") => CliError::argument(
            format!(
                "--sample-time {}: the digital LQR cannot be designed at a {} s sample time ({e})",
                args.sample_time
                    .as_deref()
                    .map_or_else(|| "(default)".to_string(), |t| format!("{t:?}")),
                fmt(sample_time)
            ),
            "the suspension's unstable poles are too fast for this sample time: shorten --sample-time (the default is 1 ms)",
        ),
        (
            ambkit_levitation::LevitationError::SampleTimeTooSlow { .. },
            ControlMode::DigitalLqr { sample_time, .. },
        ) => CliError::argument(
            format!(
                "--sample-time {}: the digital LQR cannot be designed at a {} s sample time ({e})",
                args.sample_time
                    .as_deref()
                    .map_or_else(|| "(default)".to_string(), |t| format!("{t:?}")),
                fmt(sample_time)
            ),
            "the suspension's unstable poles are too fast for this sample time: shorten --sample-time (the default is 1 ms)",
        ),
        _ => CliError::Levitation(e),
    };
    let sim = Simulator::new(system, &options).map_err(design_error)?;
    let bar = progress_bar(args.common.quiet || args.common.json);
    let result = sim.run(&scenario, &mut |f| bar.set_position((1000.0 * f) as u64));
    bar.finish_and_clear();
    let result = result.map_err(design_error)?;
    let name = model.display_name();
    if let Some(path) = &args.csv {
        write_file(path, render::trajectory_csv(&result)?.as_bytes())?;
    }
    if let Some(path) = &args.plot {
        let svg = render::trajectory_svg(
            &format!("Nonlinear simulation '{}': {name}", result.scenario),
            &result,
        )?;
        write_file(path, svg.as_bytes())?;
    }
    if args.common.json {
        let m = &result.metrics;
        return print_json(&SimulateOutput {
            model: name,
            scenario: result.scenario.clone(),
            force_model: match options.force_model {
                ForceModel::Expansion => "expansion".into(),
                ForceModel::Volume(_) | ForceModel::Charge(_) => "volume".into(),
            },
            controller: if digital { "digital" } else { "continuous" }.into(),
            computation_delay: options.computation_delay,
            sample_time_s: match options.control {
                ControlMode::DigitalLqr { sample_time, .. } => Some(sample_time),
                _ => None,
            },
            duration_s: duration,
            coil_names: result.coil_names.clone(),
            current_limits_A: result.current_limits.clone(),
            max_position_error_m: m.max_position_error,
            max_attitude_error_deg: m.max_attitude_error.to_degrees(),
            max_current_ratio: m.max_current_ratio,
            saturated: m.saturated,
            settled: m.settled,
            settling_time_s: m.settling_time,
            settle_fraction: m.settle_fraction,
            settle_band_position_m: m.settle_band_position,
            settle_band_angle_deg: m.settle_band_angle.to_degrees(),
            final_position_error_m: m.final_position_error,
            final_attitude_error_deg: m.final_attitude_error.to_degrees(),
            steps: result.stats.steps,
            rejected_steps: result.stats.rejected,
            evaluations: result.stats.evaluations,
            fit_error: result.fit_error,
            state_names: ambkit_levitation::simulate::dynamics::SIMULATION_STATE_NAMES.to_vec(),
            time_s: result.samples.iter().map(|s| s.time).collect(),
            state: result.samples.iter().map(|s| s.state).collect(),
            commanded_yaw_deg: result
                .samples
                .iter()
                .map(|s| s.commanded_yaw.to_degrees())
                .collect(),
            attitude_error_deg: result
                .samples
                .iter()
                .map(|s| s.attitude_error.map(f64::to_degrees))
                .collect(),
            currents_A: result.samples.iter().map(|s| s.currents.clone()).collect(),
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let force_model = match options.force_model {
        ForceModel::Expansion => "second-order field expansion at the actual pose",
        ForceModel::Volume(_) => "exact: volume integral over the core",
        ForceModel::Charge(_) => "exact: volume integral over the core, as surface charges",
    };
    let controller = match options.control {
        ControlMode::DigitalLqr { sample_time, .. } => format!(
            "digital LQR, {} ms samples{}",
            fmt(1e3 * sample_time),
            if options.computation_delay {
                ", one-sample computation delay"
            } else {
                ""
            }
        ),
        _ => "continuous LQR".to_string(),
    };
    let mut text = format!(
        "{}\nForce model: {force_model}; controller: {controller}.\n{}\n\n",
        super::summary(&model),
        verdict(&result)
    );
    text.push_str(&render::summary_table(&result)?.to_text());
    if let Some(path) = &args.csv {
        text.push_str(&format!("\ntime series written to {}\n", path.display()));
    }
    if let Some(path) = &args.plot {
        text.push_str(&format!("trajectory plot written to {}\n", path.display()));
    }
    print(&text)
}
