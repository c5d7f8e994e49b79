//! `ambkit system unbalance FILE --speeds RANGE`: the synchronous response to the
//! file's `[[unbalance]]` masses versus speed: of the AMB closed loop (sensor-location
//! displacements and bearing forces) when the file has one, else of the bare rotor on
//! its supports.

use ambkit_lti::freqresp::{continuous_poles, refine_grid};
use ambkit_model::units::Dimension;
use ambkit_report::{Axis, Column};
use ambkit_rotor::{
    ClosedLoopUnbalanceOptions, Complex64, DampedModeOptions, Gyroscopics, Probe,
    UnbalanceResponse, assemble, closed_loop_unbalance_response, damped_modes, unbalance_response,
};
use serde::Serialize;

use super::UnbalanceArgs;
use crate::error::CliError;
use crate::output::{print, print_json, write_file};

/// The JSON contract of `system unbalance --json`.
#[derive(Serialize)]
struct UnbalanceOutput {
    model: String,
    closed_loop: bool,
    speeds_rpm: Vec<f64>,
    outputs: Vec<OutputJson>,
}

#[derive(Serialize)]
struct OutputJson {
    label: String,
    /// `m` for displacements, `N` for forces.
    unit: &'static str,
    magnitude: Vec<f64>,
    phase_deg: Vec<f64>,
    peak: f64,
    peak_rpm: f64,
}

fn unit(label: &str) -> &'static str {
    if label.ends_with(".force") { "N" } else { "m" }
}

/// Runs the subcommand.
pub fn run(args: &UnbalanceArgs) -> Result<(), CliError> {
    let model = crate::rotor::load(&args.file)?;
    if model.unbalances.is_empty() {
        return Err(CliError::argument(
            format!("{} defines no unbalance", model.file),
            "add [[unbalance]] tables with position and magnitude, e.g. magnitude = \"50 g mm\"",
        ));
    }
    let (lo, hi, n) = crate::rotor::range_arg(
        "--speeds",
        &args.speeds,
        Dimension::ANGULAR_VELOCITY,
        crate::quantity::Bare::RPM,
        81,
    )?;
    let outputs = if model.has_control() {
        2 * (model.sensors.len() + model.actuators.len())
    } else {
        2 * model.unbalances.len()
    };
    let printed = args.common.json || !args.common.quiet;
    let demand = |speeds: usize, option: String| {
        crate::limits::dense_sweep(
            option,
            "the unbalance response",
            speeds,
            crate::rotor::dofs(&model),
            2 * outputs,
            printed,
        )
        .check()
    };
    demand(n, format!("--speeds {:?} ({n} speeds)", args.speeds))?;
    // The speeds added around lightly damped modes (at most 30 per mode) count too.
    let refined = |speeds: &[f64]| {
        demand(
            speeds.len(),
            format!(
                "--speeds {:?} ({n} speeds, {} with the points added at resonances)",
                args.speeds,
                speeds.len()
            ),
        )
    };
    // The n evenly spaced speeds, plus points around every lightly damped mode in the
    // range (the closed loop's at the file's speed, or the bare rotor's at mid-range),
    // so that resonance peaks are resolved.
    let even = crate::rotor::linspace(lo, hi, n);
    let response: UnbalanceResponse = if model.has_control() {
        let structural = model.structural_model(model.speed)?;
        let cl = assemble(
            &structural,
            &model.sensors,
            &model.actuators,
            &model.controllers,
        )?;
        let mut signals: Vec<String> = cl.sensor_axes.iter().map(|s| format!("{s}.w")).collect();
        signals.extend(cl.actuator_axes.iter().map(|a| format!("{a}.force")));
        let refs: Vec<&str> = signals.iter().map(String::as_str).collect();
        let options = ClosedLoopUnbalanceOptions {
            gyroscopics: if model.modes.is_some() {
                Gyroscopics::FollowSpeed
            } else {
                Gyroscopics::AtAssembly
            },
        };
        if !cl.eigen_table()?.stable {
            return Err(super::unstable("unbalance response", &model, model.speed));
        }
        let speeds = refine_grid(&even, &continuous_poles(&cl.system)?);
        refined(&speeds)?;
        closed_loop_unbalance_response(
            &structural,
            &cl,
            &model.unbalances,
            &speeds,
            &[],
            &refs,
            &options,
        )?
    } else {
        let probes: Vec<Probe> = model
            .unbalances
            .iter()
            .flat_map(|u| Probe::translations(u.node.0))
            .collect();
        // The modes only place extra points: without them the even grid stands.
        let poles: Vec<Complex64> = damped_modes(
            &model.rotor,
            0.5 * (lo + hi),
            &DampedModeOptions {
                count: 16,
                ..DampedModeOptions::default()
            },
        )
        .map(|m| m.modes.iter().map(|m| m.eigenvalue).collect())
        .unwrap_or_default();
        let speeds = refine_grid(&even, &poles);
        refined(&speeds)?;
        unbalance_response(&model.rotor, &model.unbalances, &speeds, &probes)?
    };
    let speeds = &response.speeds;
    let name = model.display_name();
    let rpm: Vec<f64> = speeds.iter().map(|s| crate::rotor::rpm(*s)).collect();
    if let Some(path) = &args.plot {
        let curves: Vec<(String, Vec<f64>)> = response
            .outputs
            .iter()
            .filter(|o| unit(&o.label) == "m")
            .map(|o| {
                (
                    o.label.clone(),
                    o.magnitude.iter().map(|m| 1e6 * m).collect(),
                )
            })
            .collect();
        let svg = ambkit_report::rotor::sweep_svg(
            &format!("Unbalance response: {name}"),
            Axis::linear("speed").unit("rpm"),
            Axis::log10("amplitude").unit("um"),
            &rpm,
            &curves,
        )?;
        write_file(path, svg.as_bytes())?;
    }
    let outputs: Vec<OutputJson> = response
        .outputs
        .iter()
        .map(|o| {
            let (k, peak) = o.peak();
            OutputJson {
                label: o.label.clone(),
                unit: unit(&o.label),
                magnitude: o.magnitude.clone(),
                phase_deg: o.phase_deg.clone(),
                peak,
                peak_rpm: rpm.get(k).copied().unwrap_or(0.0),
            }
        })
        .collect();
    if args.common.json {
        return print_json(&UnbalanceOutput {
            model: name,
            closed_loop: model.has_control(),
            speeds_rpm: rpm,
            outputs,
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let what = if model.has_control() {
        "AMB closed loop (displacements at the sensors, bearing forces)"
    } else {
        "bare rotor on its supports (displacements at the unbalances)"
    };
    let mut text = format!(
        "{}\nunbalance response of the {what}, {} unbalances\n\n",
        crate::rotor::summary(&model),
        model.unbalances.len()
    );
    let curves: Vec<(String, Vec<f64>)> = outputs
        .iter()
        .map(|o| (format!("{} ({})", o.label, o.unit), o.magnitude.clone()))
        .collect();
    text.push_str(
        &ambkit_report::rotor::sweep_table(
            "Amplitude versus speed",
            Column::new("speed").unit("rpm"),
            &rpm,
            &curves,
            "",
        )?
        .to_text(),
    );
    text.push('\n');
    for o in &outputs {
        text.push_str(&format!(
            "peak {}: {} {} at {} rpm\n",
            o.label,
            crate::rotor::fmt(o.peak),
            o.unit,
            crate::rotor::fmt(o.peak_rpm)
        ));
    }
    if let Some(path) = &args.plot {
        text.push_str(&format!(
            "\nunbalance response written to {}\n",
            path.display()
        ));
    }
    print(&text)
}
