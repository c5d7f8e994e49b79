//! `ambkit rotor csmap FILE [--stiffness RANGE]`: the critical speed map (spec fig 8.15),
//! undamped natural frequencies versus an isotropic support stiffness at the bearings.

use ambkit_model::RotorModel;
use ambkit_model::units::Dimension;
use ambkit_report::Axis;
use ambkit_rotor::{CriticalSpeedMapOptions, NodeId, critical_speed_map};
use serde::Serialize;

use super::CsmapArgs;
use crate::error::CliError;
use crate::output::{print, print_json, write_file};

/// The JSON contract of `rotor csmap --json` (keys carry units).
#[derive(Serialize)]
#[allow(non_snake_case, reason = "JSON keys carry SI unit symbols")]
struct CsmapOutput {
    model: String,
    bearing_nodes: Vec<usize>,
    bearing_positions_m: Vec<f64>,
    stiffness_N_per_m: Vec<f64>,
    modes: Vec<ModeJson>,
}

#[derive(Serialize)]
struct ModeJson {
    mode: usize,
    hz: Vec<f64>,
}

/// The bearing nodes of the map: the actuators' nodes when every actuator sits at a
/// node (the spring "acting at the actuator location" of spec 8.15.1), otherwise the
/// nodes of the passive spring supports (the library's default, an empty list).
fn bearing_nodes(model: &RotorModel) -> Vec<NodeId> {
    let pos = model.rotor.node_positions();
    let length = pos.last().copied().unwrap_or(0.0).abs().max(1e-9);
    let nodes: Option<Vec<NodeId>> = model
        .actuators
        .iter()
        .map(|a| {
            pos.iter()
                .position(|p| (p - a.position).abs() <= 1e-9 * length)
                .map(NodeId)
        })
        .collect();
    match nodes {
        Some(n) if !n.is_empty() => n,
        _ => Vec::new(),
    }
}

/// Runs the subcommand.
pub fn run(args: &CsmapArgs) -> Result<(), CliError> {
    let model = super::load(&args.file)?;
    let (lo, hi, points) = super::range_arg(
        "--stiffness",
        &args.stiffness,
        Dimension::STIFFNESS,
        crate::quantity::Bare::si("N/m"),
        41,
    )?;
    crate::limits::dense_sweep(
        format!("--stiffness {:?} ({points} points)", args.stiffness),
        "the critical speed map",
        points,
        super::dofs(&model),
        args.count,
        args.common.json || !args.common.quiet,
    )
    .check()?;
    let options = CriticalSpeedMapOptions {
        stiffness_min: lo,
        stiffness_max: hi,
        points,
        modes: args.count,
        bearing_nodes: bearing_nodes(&model),
        ..CriticalSpeedMapOptions::default()
    };
    let map = critical_speed_map(&model.rotor, &options)?;
    let name = model.display_name();
    let curves: Vec<(String, Vec<f64>)> = map
        .frequencies_hz
        .iter()
        .enumerate()
        .map(|(k, f)| (format!("mode {}", k + 1), f.clone()))
        .collect();
    if let Some(path) = &args.plot {
        let svg = ambkit_report::rotor::sweep_svg(
            &format!("Critical speed map: {name}"),
            Axis::log10("support stiffness").unit("N/m"),
            Axis::log10("natural frequency").unit("Hz"),
            &map.stiffness,
            &curves,
        )?;
        write_file(path, svg.as_bytes())?;
    }
    let positions: Vec<f64> = map
        .bearing_nodes
        .iter()
        .map(|n| model.rotor.node_positions()[n.0])
        .collect();
    if args.common.json {
        return print_json(&CsmapOutput {
            model: name,
            bearing_nodes: map.bearing_nodes.iter().map(|n| n.0).collect(),
            bearing_positions_m: positions,
            stiffness_N_per_m: map.stiffness.clone(),
            modes: map
                .frequencies_hz
                .iter()
                .enumerate()
                .map(|(k, f)| ModeJson {
                    mode: k + 1,
                    hz: f.clone(),
                })
                .collect(),
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let list: Vec<String> = positions.iter().map(|p| super::fmt(*p)).collect();
    let mut text = format!(
        "{}\nisotropic springs at {} m (the rotor's own supports replaced)\n\n",
        super::summary(&model),
        list.join(", ")
    );
    text.push_str(
        &ambkit_report::rotor::sweep_table(
            "Critical speed map: natural frequencies versus support stiffness (spec fig 8.15)",
            ambkit_report::Column::new("stiffness").unit("N/m"),
            &map.stiffness,
            &curves,
            "Hz",
        )?
        .to_text(),
    );
    if let Some(path) = &args.plot {
        text.push_str(&format!(
            "\ncritical speed map written to {}\n",
            path.display()
        ));
    }
    print(&text)
}
