//! `ambkit lgmss model FILE [--yaw DEG]`: the paper's linear model at a yaw angle:
//! K matrices (eq. 54), equilibrium currents I_o, A (eq. 39), B (eq. 48) and the
//! eigenvalues of A.

use ambkit_lti::eigen::EigenTable;
use ambkit_report::levitation as render;
use serde::Serialize;

use super::{ComplexJson, fmt};
use crate::args::LgmssModelArgs;
use crate::error::CliError;
use crate::output::{print, print_json};

/// The K matrices in JSON: per coil, `bx`, `by` in T/A, `bxz`, `byz`, `bzz` in
/// T/(m A), `bxyz` in T/(m^2 A) (the keys of the contract).
#[derive(Serialize)]
struct KJson {
    bx: Vec<f64>,
    by: Vec<f64>,
    bxz: Vec<f64>,
    byz: Vec<f64>,
    bzz: Vec<f64>,
    bxyz: Vec<f64>,
    bxxz: Vec<f64>,
    byyz: Vec<f64>,
}

/// The JSON contract of `lgmss model --json`.
#[derive(Serialize)]
#[expect(
    non_snake_case,
    reason = "JSON keys carry their SI units with the units' capitalization"
)]
struct ModelOutput {
    model: String,
    yaw_deg: f64,
    coil_names: Vec<String>,
    current_limits_A: Vec<f64>,
    equilibrium_currents_A: Vec<f64>,
    k: KJson,
    k_units: [&'static str; 3],
    state_names: Vec<&'static str>,
    a: Vec<Vec<f64>>,
    b: Vec<Vec<f64>>,
    eigenvalues: Vec<ComplexJson>,
    stable: bool,
    mass_kg: f64,
    moment_A_m2: f64,
    inertia_kg_m2: [f64; 3],
    c_z_m2: f64,
    gravity_m_per_s2: f64,
    height_m: f64,
    required_bzz_T_per_m: f64,
    equilibrium_force_N: [f64; 3],
    equilibrium_torque_N_m: [f64; 3],
    k_singular_values: Vec<f64>,
}

/// Runs the subcommand.
pub fn run(args: &LgmssModelArgs) -> Result<(), CliError> {
    let model = super::load(&args.file)?;
    let yaw = super::yaw_arg(&args.yaw)?;
    let lin = model.linear_model(yaw)?;
    let values = super::eigenvalues(&lin)?;
    let table = EigenTable::from_eigenvalues(&values)?;
    let wrench = lin.equilibrium_wrench();
    if args.common.json {
        let k = &lin.k;
        return print_json(&ModelOutput {
            model: model.display_name(),
            yaw_deg: yaw.to_degrees(),
            coil_names: lin.coil_names.clone(),
            current_limits_A: lin.current_limits.clone(),
            equilibrium_currents_A: lin.equilibrium_currents.clone(),
            k: KJson {
                bx: k.bx.clone(),
                by: k.by.clone(),
                bxz: k.bxz.clone(),
                byz: k.byz.clone(),
                bzz: k.bzz.clone(),
                bxyz: k.bxyz.clone(),
                bxxz: k.bxxz.clone(),
                byyz: k.byyz.clone(),
            },
            k_units: [
                "bx, by: T/A",
                "bxz, byz, bzz: T/(m A)",
                "bxyz, bxxz, byyz: T/(m^2 A)",
            ],
            state_names: ambkit_levitation::STATE_NAMES.to_vec(),
            a: lin.a.clone(),
            b: lin.b.clone(),
            eigenvalues: values
                .iter()
                .map(|v| ComplexJson { re: v.re, im: v.im })
                .collect(),
            stable: table.stable,
            mass_kg: lin.mass,
            moment_A_m2: lin.moment,
            inertia_kg_m2: lin.inertia,
            c_z_m2: lin.c_z,
            gravity_m_per_s2: lin.gravity,
            height_m: model.suspension.height(),
            required_bzz_T_per_m: model.suspension.required_bzz(),
            equilibrium_force_N: wrench.force,
            equilibrium_torque_N_m: wrench.torque,
            k_singular_values: lin.k_singular_values.clone(),
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!(
        "{}\nLinearized at yaw {} deg. Equilibrium: F = [{}, {}, {}] N (m_c g = {} N), T = [{}, {}, {}] N m.\n\n",
        super::summary(&model),
        fmt(yaw.to_degrees()),
        fmt(wrench.force[0]),
        fmt(wrench.force[1]),
        fmt(wrench.force[2]),
        fmt(lin.mass * lin.gravity),
        fmt(wrench.torque[0]),
        fmt(wrench.torque[1]),
        fmt(wrench.torque[2]),
    );
    for t in [
        render::k_table(&lin.k, &lin.coil_names)?,
        render::currents_table(
            "Equilibrium currents I_o (minimum norm)",
            &lin.coil_names,
            &lin.equilibrium_currents,
            &lin.current_limits,
        )?,
        render::a_table(&lin)?,
        render::b_table(&lin)?,
    ] {
        text.push_str(&t.to_text());
        text.push('\n');
    }
    text.push_str(&ambkit_report::lti::eigen_table_text(&table)?);
    text.push_str(if table.stable {
        "\nOpen loop: stable.\n"
    } else {
        "\nOpen loop: unstable (as expected for a levitated magnet; see `ambkit lgmss control`).\n"
    });
    print(&text)
}
