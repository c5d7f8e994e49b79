//! `ambkit actuator analyze FILE`: gap flux densities, force, current gain K_i,
//! open-loop stiffness K_x = -df/dx, inductance matrix and slew-rate limit at an
//! operating point (spec 2.10, 2.11).

use std::collections::BTreeMap;

use ambkit_magnetics::force::ForceComponent;
use ambkit_magnetics::{LinearizedActuator, MagneticNetwork, Pose};
use ambkit_magnetics::{PreparedNetwork, book_matrices};
use ambkit_model::ActuatorModel;
use serde::Serialize;

use super::rows;
use crate::args::ActuatorAnalyzeArgs;
use crate::error::CliError;
use crate::output::{print, print_json};

/// The JSON contract of `actuator analyze --json` (keys scripts depend on). Rows of
/// the gain and stiffness matrices follow `components`; stiffness columns follow
/// `coordinates`; `stiffness_N_per_m` is K_x = -df/dx.
#[derive(Serialize)]
#[expect(
    non_snake_case,
    reason = "JSON keys carry their SI units with the units' capitalization"
)]
struct AnalyzeOutput {
    model: String,
    components: Vec<&'static str>,
    coordinates: Vec<&'static str>,
    controls: Vec<String>,
    coils: Vec<String>,
    gaps: Vec<String>,
    pose: PoseOutput,
    control_A: Vec<f64>,
    coil_currents_A: Vec<f64>,
    force_N: Vec<f64>,
    current_gain_N_per_A: Vec<Vec<f64>>,
    stiffness_N_per_m: Vec<Vec<f64>>,
    inductance_H: Vec<Vec<f64>>,
    gap_length_m: Vec<f64>,
    gap_flux_density_T: Vec<f64>,
    bias_gap_flux_density_T: Option<Vec<f64>>,
    slew_rate_limit_N_per_s_per_V: Option<f64>,
    slew_rate_exact_N_per_s_per_V: Option<Vec<f64>>,
    slew_rate_least_squares_N_per_s_per_V: Option<Vec<f64>>,
    supply_voltage_V: Option<f64>,
    slew_rate_limit_N_per_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    matrices: Option<MatricesOutput>,
}

#[derive(Serialize)]
struct PoseOutput {
    translation_m: [f64; 3],
    rotation_rad: [f64; 3],
}

/// The book's matrix form (spec 2.10.1) at the analysed pose.
#[derive(Serialize)]
struct MatricesOutput {
    /// Branch names, the unknowns (flux densities) in column order.
    branches: Vec<String>,
    r: Vec<Vec<f64>>,
    n: Vec<Vec<f64>>,
    /// Force summation matrices by component name.
    a: BTreeMap<String, Vec<Vec<f64>>>,
    /// dR/dq by coordinate name.
    d_r: BTreeMap<String, Vec<Vec<f64>>>,
    /// The current selection law I = C Ihat (coils x controls).
    c: Vec<Vec<f64>>,
}

/// The slew-rate results, if the selection law allows them.
struct Slew {
    exact: Vec<f64>,
    least_squares: Vec<f64>,
}

/// Everything `analyze` computes at one operating point.
pub struct Analysis {
    components: Vec<ForceComponent>,
    coils: Vec<String>,
    gap_names: Vec<String>,
    gap_length: Vec<f64>,
    gap_b: Vec<f64>,
    bias_b: Option<Vec<f64>>,
    slew: Option<Slew>,
    lin: LinearizedActuator,
}

/// Linearizes `model` at `pose` and `control`; `at` is the `--at` text, if any, for
/// error messages.
pub fn analysis(
    model: &ActuatorModel,
    pose: &Pose,
    control: &[f64],
    at: Option<&str>,
) -> Result<Analysis, CliError> {
    let components = super::components(model);
    let prepared = PreparedNetwork::new(&model.network)?;
    let lin = prepared
        .linearize(pose, &model.selection, control, &components, &components)
        .map_err(|e| super::pose_error("--at", at, e))?;
    let net = &model.network;
    let gap_names: Vec<String> = net.air_gaps().map(|(_, b, _)| b.name.clone()).collect();
    let gap_length: Vec<f64> = lin
        .sensitivities
        .solution
        .gap_lengths
        .iter()
        .map(|&(_, g)| g)
        .collect();
    let gap_b: Vec<f64> = lin.gap_flux_density.iter().map(|&(_, b)| b).collect();
    let bias_b = match model.bias {
        Some(k) => {
            let mut only_bias = vec![0.0; control.len()];
            only_bias[k] = control[k];
            let currents = model.coil_currents(&only_bias)?;
            let s = prepared.solve(&Pose::CENTRED, &currents)?;
            Some(
                s.gap_flux_density()
                    .iter()
                    .map(|&(_, b)| b)
                    .collect::<Vec<_>>(),
            )
        }
        None => None,
    };
    let slew_controls: Vec<usize> = (0..control.len())
        .filter(|&j| Some(j) != model.bias)
        .collect();
    let slew = lin.slew_rate_limit(&slew_controls).ok().map(|s| Slew {
        exact: s.exact,
        least_squares: s.least_squares,
    });
    Ok(Analysis {
        components,
        coils: net.coils().iter().map(|c| c.name.clone()).collect(),
        gap_names,
        gap_length,
        gap_b,
        bias_b,
        slew,
        lin,
    })
}

impl Analysis {
    /// A typical force magnitude for display: the largest `|K_i|` times the largest
    /// control current.
    fn force_scale(&self) -> f64 {
        let g = &self.lin.current_gain;
        let k = (0..g.nrows())
            .flat_map(|i| (0..g.ncols()).map(move |j| g[(i, j)].abs()))
            .fold(0.0, f64::max);
        let i = self.lin.control.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        k * i
    }

    /// The smallest exact slew-rate bound over the components, N/s per V.
    fn slew_min(&self) -> Option<f64> {
        self.slew
            .as_ref()
            .map(|s| s.exact.iter().copied().fold(f64::INFINITY, f64::min))
            .filter(|v| v.is_finite())
    }

    /// The human tables: gaps, force, K_i, K_x, L, slew rate (if available).
    pub fn tables(
        &self,
        controls: &[String],
        supply_voltage: Option<f64>,
    ) -> Result<Vec<ambkit_report::Table>, CliError> {
        use ambkit_report::magnetics as r;
        let lin = &self.lin;
        let mut out = vec![
            r::gap_table(
                &self.gap_names,
                &self.gap_length,
                &self.gap_b,
                self.bias_b.as_deref(),
            )?,
            r::force_table(&self.components, &lin.force, self.force_scale())?,
            r::current_gain_table(&self.components, controls, &lin.current_gain)?,
            r::stiffness_table(&self.components, &lin.coordinates, &lin.stiffness)?,
            r::inductance_table(&self.coils, &lin.sensitivities.inductance)?,
        ];
        if let Some(s) = &self.slew {
            let exact: Vec<Option<f64>> = s.exact.iter().map(|&v| Some(v)).collect();
            out.push(r::slew_rate_table(
                &self.components,
                &exact,
                &s.least_squares,
                supply_voltage,
            )?);
        }
        Ok(out)
    }
}

/// Runs the subcommand.
pub fn run(args: &ActuatorAnalyzeArgs) -> Result<(), CliError> {
    let model = super::load(&args.file)?;
    let pose = super::pose_arg(&model, args.at.as_deref())?;
    let control = super::control_arg(&model, args.currents.as_deref())?;
    let a = analysis(&model, &pose, &control, args.at.as_deref())?;
    let net = &model.network;
    let matrices = if args.matrices {
        Some(matrices(net, &pose, &a.components, &model.selection)?)
    } else {
        None
    };
    let name = model.display_name();
    let slew_min = a.slew_min();
    if args.common.json {
        let lin = &a.lin;
        return print_json(&AnalyzeOutput {
            model: name,
            components: a.components.iter().map(|c| c.name()).collect(),
            coordinates: lin
                .coordinates
                .iter()
                .map(|c| c.coordinate_name())
                .collect(),
            controls: model.controls.clone(),
            coils: a.coils.clone(),
            gaps: a.gap_names.clone(),
            pose: PoseOutput {
                translation_m: pose.translation,
                rotation_rad: pose.rotation,
            },
            control_A: control,
            coil_currents_A: lin.currents.clone(),
            force_N: lin.force.clone(),
            current_gain_N_per_A: rows(&lin.current_gain),
            stiffness_N_per_m: rows(&lin.stiffness),
            inductance_H: rows(&lin.sensitivities.inductance),
            gap_length_m: a.gap_length.clone(),
            gap_flux_density_T: a.gap_b.clone(),
            bias_gap_flux_density_T: a.bias_b.clone(),
            slew_rate_limit_N_per_s_per_V: slew_min,
            slew_rate_exact_N_per_s_per_V: a.slew.as_ref().map(|s| s.exact.clone()),
            slew_rate_least_squares_N_per_s_per_V: a.slew.as_ref().map(|s| s.least_squares.clone()),
            supply_voltage_V: model.supply_voltage,
            slew_rate_limit_N_per_s: slew_min.zip(model.supply_voltage).map(|(s, v)| s * v),
            matrices,
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!("{}\n\n", summary(&model, &pose, &control, &a));
    for t in a.tables(&model.controls, model.supply_voltage)? {
        text.push_str(&t.to_text());
        text.push('\n');
    }
    if a.slew.is_none() {
        text.push_str(SLEW_UNAVAILABLE);
        text.push_str("\n\n");
    }
    if let Some(m) = &matrices {
        text.push_str(&matrices_text(m)?);
    }
    print(&text)
}

/// Why a slew-rate table may be missing.
pub const SLEW_UNAVAILABLE: &str = "slew-rate limit: not available (it needs as many control terms besides the bias as force components)";

/// One line naming the actuator and its operating point.
pub fn summary(model: &ActuatorModel, pose: &Pose, control: &[f64], a: &Analysis) -> String {
    format!(
        "{}: {} coils, {} air gaps; pose x = {} um, y = {} um; controls {}",
        model.display_name(),
        a.coils.len(),
        a.gap_names.len(),
        fmt(pose.translation[0] * 1e6),
        fmt(pose.translation[1] * 1e6),
        model
            .controls
            .iter()
            .zip(control)
            .map(|(n, v)| format!("{n} = {} A", fmt(*v)))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

fn fmt(v: f64) -> String {
    ambkit_report::NumberFormat::significant(5).format(v)
}

fn matrices(
    net: &MagneticNetwork,
    pose: &Pose,
    components: &[ForceComponent],
    selection: &faer::Mat<f64>,
) -> Result<MatricesOutput, CliError> {
    let book = book_matrices(net, pose)?;
    Ok(MatricesOutput {
        c: rows(selection),
        branches: net.branches().iter().map(|b| b.name.clone()).collect(),
        r: rows(&book.r),
        n: rows(&book.n),
        a: components
            .iter()
            .map(|c| {
                (
                    format!("A_{}", c.coordinate_name()),
                    rows(&book.force_summation[c.index()]),
                )
            })
            .collect(),
        d_r: components
            .iter()
            .map(|c| {
                (
                    format!("dR/d{}", c.coordinate_name()),
                    rows(&book.d_r[c.index()]),
                )
            })
            .collect(),
    })
}

fn matrices_text(m: &MatricesOutput) -> Result<String, CliError> {
    let mut out = format!(
        "Book matrices (spec 2.10.1): R B = N I, f = B^T A B; unknowns are the flux densities of {}\n\n",
        m.branches.join(", ")
    );
    let mut add = |title: &str, rows: &[Vec<f64>]| -> Result<(), CliError> {
        let mat = faer::Mat::from_fn(rows.len(), rows.first().map_or(0, Vec::len), |i, j| {
            rows[i][j]
        });
        out.push_str(&ambkit_report::lti::matrix_table(title, &mat, 6)?.to_text());
        out.push('\n');
        Ok(())
    };
    add("R (loop rows, then node rows)", &m.r)?;
    add("N (linkage)", &m.n)?;
    for (name, a) in &m.a {
        add(name, a)?;
    }
    for (name, d) in &m.d_r {
        add(name, d)?;
    }
    add(
        "C (current selection, I = C Ihat; rows: coils, columns: controls)",
        &m.c,
    )?;
    Ok(out)
}
