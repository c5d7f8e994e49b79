//! `ambkit actuator <verb>`: one module per verb, plus what they share.

pub mod analyze;
pub mod force_map;

use std::path::Path;

use ambkit_magnetics::force::ForceComponent;
use ambkit_magnetics::{MagneticsError, Pose};
use ambkit_model::{ActuatorModel, load_actuator_model, parse_pose};
use faer::Mat;

use crate::error::CliError;

/// Loads and validates an actuator model file (errors carry the file, line and key).
pub fn load(path: &Path) -> Result<ActuatorModel, CliError> {
    let model = load_actuator_model(path)?;
    crate::output::check_read_files()?;
    Ok(model)
}

/// The model's force components as the engine's type.
pub fn components(model: &ActuatorModel) -> Vec<ForceComponent> {
    model
        .components
        .iter()
        .filter_map(|&k| ForceComponent::ALL.get(k).copied())
        .collect()
}

/// The pose from `--at`, or the model's operating pose.
pub fn pose_arg(model: &ActuatorModel, at: Option<&str>) -> Result<Pose, CliError> {
    match at {
        None => Ok(model.operating_point.pose),
        Some(text) => parse_pose(text).map_err(|e| {
            CliError::argument(
                format!("--at {text:?}: {e}"),
                "write e.g. --at \"x = 10 um, y = 0\"; coordinates x, y, z (length) and rx, ry, rz (angle)",
            )
        }),
    }
}

/// The control currents from `--currents`, or the model's operating point.
pub fn control_arg(model: &ActuatorModel, currents: Option<&str>) -> Result<Vec<f64>, CliError> {
    match currents {
        None => Ok(model.operating_point.control.clone()),
        Some(text) => model.parse_controls(text).map_err(|e| {
            CliError::argument(
                format!("--currents {text:?}: {e}"),
                format!(
                    "name the controls ({}), e.g. --currents \"{} = 1 A\", or list one value per control",
                    model.controls.join(", "),
                    model.controls.first().map_or("i_x", String::as_str)
                ),
            )
        }),
    }
}

/// A rotor pose given on the command line that closes a gap is bad input (exit 2),
/// reported against the option that set it.
pub fn pose_error(option: &str, value: Option<&str>, e: MagneticsError) -> CliError {
    match (&e, value) {
        (MagneticsError::GapClosed { .. }, Some(v)) => CliError::argument(
            format!("{option} {v:?}: {e}"),
            "keep every displacement smaller than the gap it moves towards",
        ),
        _ => CliError::Magnetics(e),
    }
}

/// A matrix as rows, for JSON.
pub fn rows(m: &Mat<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

/// The actuator section of `ambkit report`: the `analyze` tables at the file's
/// operating point and, for radial actuators, a force map over +-40 % of the
/// smallest nominal gap.
pub fn report_section(model: &ActuatorModel) -> Result<ambkit_report::Section, CliError> {
    let pose = model.operating_point.pose;
    let control = &model.operating_point.control;
    let a = analyze::analysis(model, &pose, control, None)?;
    let mut section = ambkit_report::Section::new(model.display_name())
        .paragraph(format!("Source: {}.", model.file))
        .paragraph(analyze::summary(model, &pose, control, &a));
    if let Some(d) = &model.info.description {
        section = section.paragraph(d.clone());
    }
    for table in a.tables(&model.controls, model.supply_voltage)? {
        section = section.table(table);
    }
    let radial = model.components.contains(&0) && model.components.contains(&1);
    let gap = model
        .network
        .air_gaps()
        .map(|(_, _, g)| g.length)
        .fold(f64::INFINITY, f64::min);
    if radial && gap.is_finite() {
        let reach = 0.4 * gap;
        let n = 21;
        let axis: Vec<f64> = (0..n)
            .map(|k| -reach + 2.0 * reach * k as f64 / (n - 1) as f64)
            .collect();
        let currents = model.coil_currents(control)?;
        let prepared = ambkit_magnetics::PreparedNetwork::new(&model.network)?;
        let map = prepared.force_map(&pose, &axis, &axis, &currents)?;
        let svg = ambkit_report::magnetics::force_map_svg(
            &format!("Force map: {}", model.display_name()),
            &axis,
            &axis,
            &map,
            5,
        )?;
        section = section.figure(
            svg,
            "Nonlinear force at the operating currents over +-40 % of the smallest gap.",
        );
        // Load capacity at 1.2 T, the low end of Table 2.2's silicon iron (the
        // `actuator capacity` default).
        section = section.subsection(crate::capacity::actuator::report_section(model, 1.2)?);
    }
    Ok(section)
}
