//! `ambkit lgmss yaw FILE [--plot currents.svg]`: equilibrium currents versus yaw
//! angle 0..360 deg (eq. 60), the current limits, the worst angle, and the yaw torque
//! the array exerts by itself (the exact volume integral, as surface charges; the
//! paper ignores it).

use ambkit_levitation::{YawOptions, YawSweep, yaw_sweep};
use ambkit_report::levitation as render;
use serde::Serialize;

use super::fmt;
use crate::args::LgmssYawArgs;
use crate::error::CliError;
use crate::output::{print, print_json, write_file};

/// The JSON contract of `lgmss yaw --json`: `currents_A[i][n]` is the current of
/// coil `n` at `angles_deg[i]`.
#[derive(Serialize)]
#[expect(
    non_snake_case,
    reason = "JSON keys carry their SI units with the units' capitalization"
)]
struct YawOutput {
    model: String,
    coil_names: Vec<String>,
    current_limits_A: Vec<f64>,
    angles_deg: Vec<f64>,
    currents_A: Vec<Vec<f64>>,
    utilization: Vec<f64>,
    exact_torque_z_N_m: Vec<Option<f64>>,
    frozen_current_torque_z_N_m: Vec<Option<f64>>,
    /// The largest `|T_z|` with the currents frozen at 0 deg; `null` with
    /// `--no-torque` (not computed).
    largest_frozen_current_torque_z_N_m: Option<f64>,
    /// The largest `|T_z|` at the eq.-60 currents; `null` with `--no-torque`.
    largest_exact_torque_z_N_m: Option<f64>,
    worst_angle_deg: f64,
    worst_coil: String,
    worst_utilization: f64,
    within_limits: bool,
    max_step_change_A: f64,
}

/// One sentence on the sweep: limits, worst angle and coil, array torque.
pub fn verdict(sweep: &YawSweep) -> String {
    let Some(w) = sweep.worst_point() else {
        return "empty sweep".to_string();
    };
    let coil = sweep
        .coil_names
        .get(sweep.worst_coil)
        .map_or("?", String::as_str);
    let frozen = match sweep.largest_frozen_torque() {
        Some(t) => format!("{} N m", fmt(t)),
        None => "not computed (--no-torque)".to_string(),
    };
    format!(
        "{} angles from 0 to 360 deg; every current {} its limit; worst angle {} deg (coil '{}', |I|/limit = {}); largest current change between neighbouring angles {} A; largest yaw torque of the array with the currents frozen at their 0-deg values: {}.",
        sweep.points.len(),
        if sweep.within_limits {
            "within"
        } else {
            "NOT within"
        },
        fmt(w.angle.to_degrees()),
        coil,
        fmt(w.utilization),
        fmt(sweep.max_step_change),
        frozen,
    )
}

/// Runs the subcommand.
pub fn run(args: &LgmssYawArgs) -> Result<(), CliError> {
    let model = super::load(&args.file)?;
    let options = YawOptions {
        volume: if args.no_torque {
            None
        } else {
            YawOptions::default().volume
        },
        ..YawOptions::default()
    };
    let sweep = yaw_sweep(&model.suspension, &options)?;
    let name = model.display_name();
    if let Some(path) = &args.plot {
        let svg =
            render::yaw_currents_svg(&format!("Equilibrium currents vs yaw: {name}"), &sweep)?;
        write_file(path, svg.as_bytes())?;
    }
    if args.common.json {
        let worst = sweep.worst_point();
        return print_json(&YawOutput {
            model: name,
            coil_names: sweep.coil_names.clone(),
            current_limits_A: sweep.current_limits.clone(),
            angles_deg: sweep.points.iter().map(|p| p.angle.to_degrees()).collect(),
            currents_A: sweep.points.iter().map(|p| p.currents.clone()).collect(),
            utilization: sweep.points.iter().map(|p| p.utilization).collect(),
            exact_torque_z_N_m: sweep.points.iter().map(|p| p.exact_torque_z).collect(),
            frozen_current_torque_z_N_m: sweep.points.iter().map(|p| p.frozen_torque_z).collect(),
            largest_frozen_current_torque_z_N_m: sweep.largest_frozen_torque(),
            largest_exact_torque_z_N_m: sweep.largest_exact_torque(),
            worst_angle_deg: worst.map_or(f64::NAN, |p| p.angle.to_degrees()),
            worst_coil: sweep
                .coil_names
                .get(sweep.worst_coil)
                .cloned()
                .unwrap_or_default(),
            worst_utilization: worst.map_or(f64::NAN, |p| p.utilization),
            within_limits: sweep.within_limits,
            max_step_change_A: sweep.max_step_change,
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!("{}\n{}\n\n", super::summary(&model), verdict(&sweep));
    text.push_str(&render::yaw_table(&sweep, 15)?.to_text());
    if let Some(path) = &args.plot {
        text.push_str(&format!("\ncurrents plot written to {}\n", path.display()));
    }
    print(&text)
}
