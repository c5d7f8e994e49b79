//! `ambkit lgmss control FILE [--yaw DEG]`: open-loop unstable axes, controllability
//! rank, the LQR gain with the file's weights and the closed-loop eigenvalues.

use ambkit_levitation::{LqrDesign, OpenLoopAnalysis, design_lqr, open_loop_analysis};
use ambkit_lti::stability::Stability;
use ambkit_report::levitation as render;
use serde::Serialize;

use super::{ComplexJson, fmt};
use crate::args::LgmssControlArgs;
use crate::error::CliError;
use crate::output::{print, print_json};

/// The JSON contract of `lgmss control --json`.
#[derive(Serialize)]
struct ControlOutput {
    model: String,
    yaw_deg: f64,
    open_loop: Vec<ModeJson>,
    unstable_axes: Vec<String>,
    controllability_rank: usize,
    states: usize,
    state_names: Vec<&'static str>,
    coil_names: Vec<String>,
    lqr_q: Vec<f64>,
    lqr_r: Vec<f64>,
    /// Rows per coil: A per state unit (rad/s, rad, m/s, m).
    lqr_gain: Vec<Vec<f64>>,
    closed_loop: Vec<ComplexJson>,
    closed_loop_stable: bool,
    /// `"stable"`, `"marginal"` or `"unstable"`.
    closed_loop_stability: Stability,
    /// The open loop's verdict.
    open_loop_stability: Stability,
    /// `|Re| <= this` (1/s) is marginal in the open loop.
    marginal_tolerance_per_s: f64,
    riccati_residual: f64,
}

#[derive(Serialize)]
struct ModeJson {
    re: f64,
    im: f64,
    axis: String,
    unstable: bool,
    /// `"stable"`, `"marginal"` or `"unstable"`.
    stability: Stability,
}

/// One sentence on the design.
pub fn verdict(ol: &OpenLoopAnalysis, design: &LqrDesign) -> String {
    let slowest = design
        .closed_loop
        .iter()
        .map(|c| c.0)
        .fold(f64::NEG_INFINITY, f64::max);
    let mut marginal: Vec<&str> = Vec::new();
    for m in ol
        .modes
        .iter()
        .filter(|m| m.stability == Stability::Marginal)
    {
        if !marginal.contains(&m.axis.as_str()) {
            marginal.push(&m.axis);
        }
    }
    let list = |v: Vec<&str>| {
        if v.is_empty() {
            "none".to_string()
        } else {
            v.join(", ")
        }
    };
    format!(
        "Open loop: {} unstable axes ({}); marginal (undamped or integrating, |Re| <= {} 1/s): {}; controllability rank {} of 12. LQR closed loop {} (largest real part {} 1/s).",
        ol.unstable_axes.len(),
        list(ol.unstable_axes.iter().map(String::as_str).collect()),
        ambkit_report::NumberFormat::significant(3).format(ol.tolerance.boundary),
        list(marginal),
        ol.controllability_rank,
        match design.stability {
            Stability::Stable => "stable",
            Stability::Marginal => "MARGINAL",
            Stability::Unstable => "UNSTABLE",
        },
        fmt(slowest),
    )
}

/// Runs the subcommand.
pub fn run(args: &LgmssControlArgs) -> Result<(), CliError> {
    let model = super::load(&args.file)?;
    let yaw = super::yaw_arg(&args.yaw)?;
    let lin = model.linear_model(yaw)?;
    let ol = open_loop_analysis(&lin, model.suspension.core().length())?;
    let design = design_lqr(&lin, &model.lqr)?;
    if args.common.json {
        return print_json(&ControlOutput {
            model: model.display_name(),
            yaw_deg: yaw.to_degrees(),
            open_loop: ol
                .modes
                .iter()
                .map(|m| ModeJson {
                    re: m.re,
                    im: m.im,
                    axis: m.axis.clone(),
                    unstable: m.unstable,
                    stability: m.stability,
                })
                .collect(),
            unstable_axes: ol.unstable_axes.clone(),
            controllability_rank: ol.controllability_rank,
            states: 12,
            state_names: ambkit_levitation::STATE_NAMES.to_vec(),
            coil_names: lin.coil_names.clone(),
            lqr_q: design.weights.q.clone(),
            lqr_r: design.weights.r.clone(),
            lqr_gain: design.gain.clone(),
            closed_loop: design
                .closed_loop
                .iter()
                .map(|&(re, im)| ComplexJson { re, im })
                .collect(),
            closed_loop_stable: design.stable,
            closed_loop_stability: design.stability,
            open_loop_stability: ol.stability,
            marginal_tolerance_per_s: ol.tolerance.boundary,
            riccati_residual: design.residual,
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!(
        "{}\nAt yaw {} deg. {}\n\n",
        super::summary(&model),
        fmt(yaw.to_degrees()),
        verdict(&ol, &design)
    );
    for t in [
        render::open_loop_table(&ol)?,
        render::gain_table(&design, &lin.coil_names)?,
        render::closed_loop_table(&design)?,
    ] {
        text.push_str(&t.to_text());
        text.push('\n');
    }
    print(&text)
}
