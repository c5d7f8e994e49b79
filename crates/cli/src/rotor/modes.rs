//! `ambkit rotor modes FILE`: undamped planar natural frequencies and mode shapes of the
//! rotor on its passive supports (spec 8.12), the AMB loop open.

use std::f64::consts::PI;

use ambkit_model::RotorModel;
use ambkit_rotor::element::{DOFS_PER_NODE, X};
use ambkit_rotor::{PlanarModeOptions, Plane, planar_modes};
use serde::Serialize;

use super::ModesArgs;
use crate::error::CliError;
use crate::output::{print, print_json, write_file};

/// The JSON contract of `rotor modes --json`.
#[derive(Serialize)]
struct ModesOutput {
    model: String,
    plane: &'static str,
    modes: Vec<ModeJson>,
    nodes_m: Vec<f64>,
}

/// One mode: its frequency and its x-z shape at the nodes.
#[derive(Serialize)]
pub struct ModeJson {
    /// Mode number, 1-based.
    pub mode: usize,
    /// Natural frequency, Hz.
    pub hz: f64,
    /// Natural frequency, cpm.
    pub cpm: f64,
    /// Translation `x` at each node, normalized to a largest value of +1 (0 at
    /// constrained nodes).
    pub shape: Vec<f64>,
}

/// The lowest `count` planar (x-z) modes of the rotor with its supports: frequencies
/// (Hz) and normalized translation shapes at the nodes.
pub fn planar(model: &RotorModel, count: usize) -> Result<Vec<ModeJson>, CliError> {
    if count == 0 {
        return Err(CliError::argument(
            "--count 0: there is nothing to compute",
            "give at least one mode, e.g. --count 8",
        ));
    }
    let pm = planar_modes(
        &model.rotor,
        &PlanarModeOptions {
            plane: Plane::Xz,
            count,
            supports: true,
            speed: 0.0,
        },
    )?;
    let nodes = model.rotor.node_count();
    let mut out = Vec::with_capacity(pm.frequencies.len());
    for (k, w) in pm.frequencies.iter().enumerate() {
        let mut shape = vec![0.0; nodes];
        for (r, &dof) in pm.dofs.iter().enumerate() {
            if dof % DOFS_PER_NODE == X {
                shape[dof / DOFS_PER_NODE] = pm.shapes[(r, k)];
            }
        }
        let big = shape
            .iter()
            .copied()
            .fold(0.0_f64, |m, v| if v.abs() > m.abs() { v } else { m });
        if big != 0.0 {
            for v in &mut shape {
                *v /= big;
            }
        }
        let hz = w / (2.0 * PI);
        out.push(ModeJson {
            mode: k + 1,
            hz,
            cpm: 60.0 * hz,
            shape,
        });
    }
    Ok(out)
}

/// Runs the subcommand.
pub fn run(args: &ModesArgs) -> Result<(), CliError> {
    let model = super::load(&args.file)?;
    let modes = planar(&model, args.count)?;
    let name = model.display_name();
    let nodes_m = model.rotor.node_positions().to_vec();
    let hz: Vec<f64> = modes.iter().map(|m| m.hz).collect();
    if let Some(path) = &args.plot {
        let shapes: Vec<Vec<f64>> = modes.iter().map(|m| m.shape.clone()).collect();
        let svg = ambkit_report::rotor::mode_shapes_svg(
            &format!("Mode shapes (x-z plane): {name}"),
            &nodes_m,
            &shapes,
            &hz,
            &super::stations(&model),
        )?;
        write_file(path, svg.as_bytes())?;
    }
    if args.common.json {
        return print_json(&ModesOutput {
            model: name,
            plane: "x-z",
            modes,
            nodes_m,
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!("{}\n\n", super::summary(&model));
    text.push_str(
        &ambkit_report::rotor::modes_table(
            "Undamped planar modes (x-z plane) on the passive supports, AMB loop open",
            &hz,
        )?
        .to_text(),
    );
    if let Some(path) = &args.plot {
        text.push_str(&format!("\nmode shapes written to {}\n", path.display()));
    }
    print(&text)
}
