//! `ambkit lgmss <verb>`: one module per verb, plus what they share (loading, the
//! yaw argument, JSON helpers and the report section).

pub mod control;
pub mod model;
pub mod simulate;
pub mod yaw;

use std::path::Path;

use ambkit_levitation::{LinearModel, YawOptions, open_loop_analysis, yaw_sweep};
use ambkit_model::units::{Dimension, parse_quantity};
use ambkit_model::{LgmssModel, load_lgmss_model};
use serde::Serialize;

use crate::error::CliError;

/// Loads and validates an LGMSS model file (errors carry the file, line and key).
pub fn load(path: &Path) -> Result<LgmssModel, CliError> {
    let model = load_lgmss_model(path)?;
    crate::output::check_read_files()?;
    Ok(model)
}

/// The largest yaw angle magnitude accepted, rad (about 5.7e7 deg). The model is
/// periodic in yaw, and beyond this an angle (and its value in degrees) loses the
/// precision that tells one orientation from another.
pub const MAX_YAW_RAD: f64 = 1e6;

/// A yaw angle from the command line: a bare number in degrees, or with a unit; at
/// most [`MAX_YAW_RAD`] in magnitude.
pub fn yaw_arg(text: &str) -> Result<f64, CliError> {
    let t = text.trim();
    let parsed = match t.parse::<f64>() {
        Ok(v) => Ok(v.to_radians()),
        Err(_) => parse_quantity(t, Dimension::ANGLE).map_err(|e| e.to_string()),
    };
    match parsed {
        Ok(v) if v.is_finite() && v.abs() <= MAX_YAW_RAD => Ok(v),
        Ok(v) if v.is_finite() => Err(CliError::argument(
            format!(
                "--yaw {text:?} is out of range: |yaw| must be at most {MAX_YAW_RAD:e} rad ({} deg)",
                ambkit_report::NumberFormat::significant(3).format(MAX_YAW_RAD.to_degrees())
            ),
            "the model is periodic in yaw: give the angle modulo 360 deg, e.g. --yaw 30",
        )),
        Ok(_) => Err(CliError::argument(
            format!("--yaw {text:?} is not finite"),
            "give a finite angle, e.g. --yaw 30 or --yaw \"0.5 rad\"",
        )),
        Err(e) => Err(CliError::argument(
            format!("--yaw {text:?}: {e}"),
            "give degrees (--yaw 30) or an angle with a unit (--yaw \"0.5 rad\")",
        )),
    }
}

/// A complex number for JSON.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ComplexJson {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

/// The eigenvalues of A, sorted by descending real part.
pub fn eigenvalues(model: &LinearModel) -> Result<Vec<num_complex::Complex64>, CliError> {
    let mut values = ambkit_lti::eigen::eigenvalues(&model.a_matrix())?;
    values.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    Ok(values)
}

/// One line on the system: coils, core, height, gravity.
pub fn summary(model: &LgmssModel) -> String {
    let s = &model.suspension;
    let core = s.core();
    format!(
        "{}: {} coils, suspension height h = {} m, core a = {} m, l = {} m, m_c = {} kg, v M = {} A m^2, g = {} m/s^2; required B_zz = {} T/m (eq. 51).",
        model.display_name(),
        s.array().len(),
        fmt(s.height()),
        fmt(core.radius()),
        fmt(core.length()),
        fmt(core.mass()),
        fmt(core.moment()),
        fmt(s.gravity()),
        fmt(s.required_bzz()),
    )
}

/// A number with 6 significant digits.
pub fn fmt(v: f64) -> String {
    ambkit_report::NumberFormat::significant(6).format(v)
}

/// The levitation section of `ambkit report`: the model at yaw 0 (K, I_o, A, B,
/// eigenvalues), the LQR design and the yaw sweep with its figure.
pub fn report_section(model: &LgmssModel) -> Result<ambkit_report::Section, CliError> {
    use ambkit_report::levitation as render;
    let lin = model.linear_model(0.0)?;
    let mut section = ambkit_report::Section::new(format!("Levitation: {}", model.display_name()))
        .paragraph(format!("Source: {}.", model.file))
        .paragraph(summary(model));
    if let Some(d) = &model.info.description {
        section = section.paragraph(d.clone());
    }
    section = section
        .table(render::k_table(&lin.k, &lin.coil_names)?)
        .table(render::currents_table(
            "Equilibrium currents I_o (minimum norm, eq. 54)",
            &lin.coil_names,
            &lin.equilibrium_currents,
            &lin.current_limits,
        )?)
        .table(render::a_table(&lin)?)
        .table(render::b_table(&lin)?);
    let ol = open_loop_analysis(&lin, model.suspension.core().length())?;
    let design = ambkit_levitation::design_lqr(&lin, &model.lqr)?;
    section = section.subsection(
        ambkit_report::Section::new("Open loop and LQR")
            .paragraph(control::verdict(&ol, &design))
            .table(render::open_loop_table(&ol)?)
            .table(render::closed_loop_table(&design)?),
    );
    // With the exact yaw torque (the volume integral as surface charges, about
    // 0.3 s for the example), as `ambkit lgmss yaw`.
    let sweep = yaw_sweep(&model.suspension, &YawOptions::default())?;
    let svg = render::yaw_currents_svg(
        &format!("Equilibrium currents vs yaw: {}", model.display_name()),
        &sweep,
    )?;
    section = section.subsection(
        ambkit_report::Section::new("Yaw (eq. 60)")
            .paragraph(yaw::verdict(&sweep))
            .figure(svg, "Minimum-norm equilibrium currents from eq. 60 over 0..360 deg; dashed lines are the current limits.")
            .table(render::yaw_table(&sweep, 15)?),
    );
    let exact = ambkit_levitation::ExactModel::new(
        &model.suspension,
        0.0,
        &ambkit_levitation::CurrentWeighting::MinimumNorm,
        &ambkit_levitation::VolumeQuadrature::default(),
    )?;
    let mut exact_section = ambkit_report::Section::new("Exact model vs the paper's")
        .paragraph(format!(
            "Force and torque integrated over the core volume ({} x {} x {} nodes) with exact Jacobians, \
             against the paper's expansion (eqs. 11-23) at yaw 0: the largest stiffness difference is {} \
             of a block's scale (`ambkit lgmss model --exact`).",
            exact.quadrature.axial,
            exact.quadrature.radial,
            exact.quadrature.azimuthal,
            fmt(exact.difference.stiffness_max_relative)
        ));
    for table in model::difference_tables(
        &exact,
        &eigenvalues(&exact.model)?,
        &eigenvalues(&exact.paper)?,
    )? {
        exact_section = exact_section.table(table);
    }
    section = section
        .subsection(exact_section)
        .subsection(simulate::report_subsection(model)?);
    Ok(section)
}
