//! `ambkit lgmss model FILE [--yaw DEG] [--exact [--quadrature AxRxP]]`: the paper's
//! linear model at a yaw angle: K matrices (eq. 54), equilibrium currents I_o, A
//! (eq. 39), B (eq. 48) and the eigenvalues of A; with `--exact` the exact model of
//! issue 6, item 9 (volume-integrated force and torque, exact Jacobians) in the same
//! layout, with its difference from the paper's.

use ambkit_levitation::{CurrentWeighting, ExactModel, VolumeQuadrature};
use ambkit_lti::eigen::EigenTable;
use ambkit_lti::stability::{Stability, classify};
use ambkit_report::levitation as render;
use ambkit_report::{Cell, Column, NumberFormat, Table};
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
    /// `"stable"`, `"marginal"` or `"unstable"` (the open loop of a levitated
    /// magnet is unstable; the paper's undamped x, y and yaw are marginal).
    stability: Stability,
    /// Per entry of `eigenvalues`, its verdict.
    eigenvalue_stability: Vec<Stability>,
    /// `|Re| <= this` (1/s) is marginal.
    marginal_tolerance_per_s: f64,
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
    /// `"exact"` with `--exact` (absent for the paper's model).
    #[serde(skip_serializing_if = "Option::is_none")]
    model_kind: Option<&'static str>,
    /// The exact model's quadrature and equilibrium (with `--exact`).
    #[serde(skip_serializing_if = "Option::is_none")]
    exact: Option<ExactJson>,
    /// The paper's model and the differences from it (with `--exact`).
    #[serde(skip_serializing_if = "Option::is_none")]
    difference_from_paper: Option<DifferenceJson>,
}

/// The exact model's numerics in JSON.
#[derive(Serialize)]
struct ExactJson {
    quadrature_nodes: [usize; 3],
    newton_steps: usize,
    /// Wrench residual at I_o relative to m_c g (forces) and m_c g l (torques).
    equilibrium_residual_relative: f64,
    /// `[T_x, T_y, T_z]` N m, `[F_x, F_y, F_z]` N: volume wrench less (0, 0, m_c g).
    equilibrium_residual: [f64; 6],
    wrench_singular_values: Vec<f64>,
    /// Rows `[T_x, T_y, T_z, F_x, F_y, F_z]`, columns `[theta_x, theta_y, theta_z, x, y, z]`.
    magnetic_jacobian: [[f64; 6]; 6],
}

/// The paper's model beside the exact one, and the relative differences.
#[derive(Serialize)]
#[expect(
    non_snake_case,
    reason = "JSON keys carry their SI units with the units' capitalization"
)]
struct DifferenceJson {
    equilibrium_currents_A: Vec<f64>,
    currents_relative: f64,
    /// The volume wrench at the paper's I_o less (0, 0, m_c g): `[T; F]` (N m, N).
    paper_currents_residual: [f64; 6],
    magnetic_jacobian: [[f64; 6]; 6],
    /// `(exact - paper) / |paper|`; null where the paper's entry is a zero.
    stiffness_relative: [[Option<f64>; 6]; 6],
    /// `|exact - paper|` over the largest `|paper|` of each 3 x 3 block.
    stiffness_block_relative: [[f64; 6]; 6],
    stiffness_max_relative: f64,
    a: Vec<Vec<f64>>,
    b: Vec<Vec<f64>>,
    /// `(exact - paper) / |paper|` per entry of B; null where the paper's entry is a zero.
    b_relative: Vec<Vec<Option<f64>>>,
    b_column_relative: Vec<f64>,
    b_max_relative: f64,
    eigenvalues: Vec<ComplexJson>,
}

/// `--quadrature AxRxP`: Gauss nodes along the axis, in the radius, in the azimuth.
fn quadrature_arg(text: &str) -> Result<VolumeQuadrature, CliError> {
    let parts: Vec<Option<usize>> = text
        .split(['x', 'X'])
        .map(|p| p.trim().parse::<usize>().ok().filter(|&n| n > 0))
        .collect();
    match parts.as_slice() {
        [Some(axial), Some(radial), Some(azimuthal)] => Ok(VolumeQuadrature {
            axial: *axial,
            radial: *radial,
            azimuthal: *azimuthal,
        }),
        _ => Err(CliError::argument(
            format!("--quadrature {text:?} is not three positive node counts"),
            "give AXIALxRADIALxAZIMUTHAL Gauss nodes, e.g. --quadrature 8x5x12 (the default)",
        )),
    }
}

fn difference_json(x: &ExactModel, paper_values: &[num_complex::Complex64]) -> DifferenceJson {
    let d = &x.difference;
    DifferenceJson {
        equilibrium_currents_A: x.paper.equilibrium_currents.clone(),
        currents_relative: d.currents_relative,
        paper_currents_residual: d.paper_currents_residual,
        magnetic_jacobian: x.paper.magnetic_jacobian,
        stiffness_relative: d.stiffness_relative,
        stiffness_block_relative: d.stiffness_block_relative,
        stiffness_max_relative: d.stiffness_max_relative,
        a: x.paper.a.clone(),
        b: x.paper.b.clone(),
        b_relative: d.b_relative.clone(),
        b_column_relative: d.b_column_relative.clone(),
        b_max_relative: d.b_max_relative,
        eigenvalues: paper_values
            .iter()
            .map(|v| ComplexJson { re: v.re, im: v.im })
            .collect(),
    }
}

/// The comparison tables of `--exact`: stiffnesses, B columns, eigenvalues.
pub(crate) fn difference_tables(
    x: &ExactModel,
    values: &[num_complex::Complex64],
    paper_values: &[num_complex::Complex64],
) -> Result<Vec<Table>, CliError> {
    const ROWS: [&str; 6] = ["T_x", "T_y", "T_z", "F_x", "F_y", "F_z"];
    const COLS: [&str; 6] = ["theta_x", "theta_y", "theta_z", "x", "y", "z"];
    const UNITS: [[&str; 2]; 2] = [["N m/rad", "N"], ["N/rad", "N/m"]];
    let d = &x.difference;
    let (je, jp) = (&x.model.magnetic_jacobian, &x.paper.magnetic_jacobian);
    let mut stiff = Table::new([
        Column::new("entry"),
        Column::new("unit"),
        Column::new("exact"),
        Column::new("paper"),
        Column::new("(exact - paper) / |paper|"),
    ])
    .title(format!(
        "Stiffness, exact vs paper (magnetic Jacobian; largest difference {} of a block's scale)",
        fmt(d.stiffness_max_relative)
    ))
    .number_format(NumberFormat::significant(6));
    use ambkit_report::number::{EIGEN_ROUND_OFF, ROUND_OFF, round_off, scale_of};
    // The scale of the 3 x 3 block holding entry (i, k), for round-off.
    let block = |i: usize, k: usize| {
        scale_of(
            (0..3)
                .flat_map(|a| (0..3).map(move |b| (3 * (i / 3) + a, 3 * (k / 3) + b)))
                .flat_map(|(a, b)| [je[a][b], jp[a][b]]),
        )
    };
    for i in 0..6 {
        for k in 0..6 {
            // Entries that are zeros of both models (to 1e-6 of the block) are left out.
            let shown =
                d.stiffness_relative[i][k].is_some() || d.stiffness_block_relative[i][k] > 1e-6;
            if !shown {
                continue;
            }
            stiff.push_row([
                Cell::from(format!("d{}/d{}", ROWS[i], COLS[k])),
                Cell::from(UNITS[i / 3][k / 3]),
                Cell::from(round_off(je[i][k], block(i, k), ROUND_OFF)),
                Cell::from(round_off(jp[i][k], block(i, k), ROUND_OFF)),
                d.stiffness_relative[i][k].map_or(Cell::from("(paper: 0)"), Cell::from),
            ])?;
        }
    }
    let mut bcols = Table::new([
        Column::new("coil"),
        Column::new("largest |exact - paper| / row scale"),
    ])
    .title("B, exact vs paper, per coil")
    .number_format(NumberFormat::significant(4));
    for (name, v) in x.model.coil_names.iter().zip(&d.b_column_relative) {
        bcols.push_row([Cell::from(name.as_str()), Cell::from(*v)])?;
    }
    let mut eig = Table::new([
        Column::new("exact re").unit("1/s"),
        Column::new("exact im").unit("rad/s"),
        Column::new("paper re").unit("1/s"),
        Column::new("paper im").unit("rad/s"),
    ])
    .title("Eigenvalues of A, exact vs paper (each sorted by descending real part)")
    .number_format(NumberFormat::significant(6));
    let scale = scale_of(values.iter().chain(paper_values).map(|v| v.norm()));
    let tidy = |v: f64| round_off(v, scale, EIGEN_ROUND_OFF);
    for (e, p) in values.iter().zip(paper_values) {
        eig.push_row([tidy(e.re), tidy(e.im), tidy(p.re), tidy(p.im)])?;
    }
    Ok(vec![stiff, bcols, eig])
}

/// Runs the subcommand.
pub fn run(args: &LgmssModelArgs) -> Result<(), CliError> {
    let model = super::load(&args.file)?;
    let yaw = super::yaw_arg(&args.yaw)?;
    let exact = if args.exact {
        let nodes = quadrature_arg(&args.quadrature)?;
        let count = nodes
            .axial
            .saturating_mul(nodes.radial)
            .saturating_mul(nodes.azimuthal);
        crate::limits::volume_quadrature(&args.quadrature, count, model.suspension.array().len())
            .check()?;
        Some(ExactModel::new(
            &model.suspension,
            yaw,
            &CurrentWeighting::MinimumNorm,
            &nodes,
        )?)
    } else {
        None
    };
    let lin = match &exact {
        Some(x) => x.model.clone(),
        None => model.linear_model(yaw)?,
    };
    let values = super::eigenvalues(&lin)?;
    let table = EigenTable::from_matrix_eigenvalues(&lin.a_matrix(), &values)?;
    let wrench = exact
        .as_ref()
        .map_or_else(|| lin.equilibrium_wrench(), |x| x.equilibrium_wrench);
    let paper_values = match &exact {
        Some(x) => super::eigenvalues(&x.paper)?,
        None => Vec::new(),
    };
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
            stability: table.stability,
            eigenvalue_stability: classify(&values, &table.tolerance),
            marginal_tolerance_per_s: table.tolerance.boundary,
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
            model_kind: exact.as_ref().map(|_| "exact"),
            exact: exact.as_ref().map(|x| ExactJson {
                quadrature_nodes: [
                    x.quadrature.axial,
                    x.quadrature.radial,
                    x.quadrature.azimuthal,
                ],
                newton_steps: x.newton_steps,
                equilibrium_residual_relative: x.relative_residual,
                equilibrium_residual: x.residual,
                wrench_singular_values: x.wrench_singular_values.clone(),
                magnetic_jacobian: x.model.magnetic_jacobian,
            }),
            difference_from_paper: exact.as_ref().map(|x| difference_json(x, &paper_values)),
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    // Round-off of the balanced wrench (1e-16 N next to the weight) prints as 0:
    // forces relative to m_c g, torques to l m_c g.
    let weight = lin.mass * lin.gravity;
    let force =
        |f: f64| ambkit_report::number::round_off(f, weight, ambkit_report::number::ROUND_OFF);
    let arm = model.suspension.core().length();
    let torque = |t: f64| {
        ambkit_report::number::round_off(t, arm * weight, ambkit_report::number::ROUND_OFF)
    };
    let mut text = format!(
        "{}\nLinearized at yaw {} deg. Equilibrium: F = [{}, {}, {}] N (m_c g = {} N), T = [{}, {}, {}] N m.\n\n",
        super::summary(&model),
        fmt(yaw.to_degrees()),
        fmt(force(wrench.force[0])),
        fmt(force(wrench.force[1])),
        fmt(force(wrench.force[2])),
        fmt(lin.mass * lin.gravity),
        fmt(torque(wrench.torque[0])),
        fmt(torque(wrench.torque[1])),
        fmt(torque(wrench.torque[2])),
    );
    if let Some(x) = &exact {
        text.push_str(&format!(
            "Exact model (issue 6, item 9): force and torque integrated over the core volume ({} x {} x {} Gauss nodes), Jacobians by automatic differentiation; I_o from the paper's by {} least-norm Newton step(s), wrench residual {} of m_c g (l m_c g for torques). A and B below are the exact ones; the paper's I_o leaves F_z - m_c g = {} N.\n\n",
            x.quadrature.axial,
            x.quadrature.radial,
            x.quadrature.azimuthal,
            x.newton_steps,
            fmt(x.relative_residual),
            fmt(x.difference.paper_currents_residual[5]),
        ));
    }
    let currents_title = if exact.is_some() {
        "Equilibrium currents I_o (exact: volume-integrated wrench balanced)"
    } else {
        "Equilibrium currents I_o (minimum norm)"
    };
    let mut tables = vec![
        render::k_table(&lin.k, &lin.coil_names)?,
        render::currents_table(
            currents_title,
            &lin.coil_names,
            &lin.equilibrium_currents,
            &lin.current_limits,
        )?,
        render::a_table(&lin)?,
        render::b_table(&lin)?,
    ];
    if let Some(x) = &exact {
        tables.extend(difference_tables(x, &values, &paper_values)?);
    }
    for t in tables {
        text.push_str(&t.to_text());
        text.push('\n');
    }
    text.push_str(&ambkit_report::lti::eigen_table_text(&table)?);
    text.push_str(match table.stability {
        Stability::Stable => "\nOpen loop: stable.\n",
        Stability::Marginal => {
            "\nOpen loop: marginal (undamped or integrating axes, none growing; see `ambkit lgmss control`).\n"
        }
        Stability::Unstable => {
            "\nOpen loop: unstable (as expected for a levitated magnet; see `ambkit lgmss control`).\n"
        }
    });
    print(&text)
}
