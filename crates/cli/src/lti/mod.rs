//! `ambkit lti <verb>`: one module per verb, plus what they share.

pub mod bode;
pub mod c2d;
pub mod eig;
pub mod margins;
pub mod step;

use std::path::Path;

use ambkit_model::units::{Dimension, parse_quantity};
use ambkit_model::{LtiModel, LtiSystem, load_lti_model};

use crate::error::CliError;

/// Loads and validates a model file (errors carry the file, line and key).
pub fn load(path: &Path) -> Result<LtiModel, CliError> {
    let model = load_lti_model(path)?;
    // The matrix files the model names are inputs too.
    crate::output::check_read_files()?;
    Ok(model)
}

/// The size of `model`'s state-space form without building it: (states, inputs,
/// outputs). A transfer function of order n becomes n dense states.
pub fn size(model: &LtiModel) -> (usize, usize, usize) {
    match &model.system {
        LtiSystem::StateSpace(ss) => (ss.states(), ss.inputs(), ss.outputs()),
        LtiSystem::TransferFunction(tf) => (tf.denominator().degree(), 1, 1),
    }
}

/// Refuses (before the state-space form is built) a model whose dense matrices,
/// `matrices` of them at once with about `cubes` n^3 operations, or whose `numbers`
/// printed numbers (when `printed`) are above the size policy's caps.
pub fn check_size(
    file: &Path,
    model: &LtiModel,
    matrices: f64,
    cubes: f64,
    printed: bool,
    numbers: impl Fn(f64, f64, f64) -> f64,
) -> Result<(), CliError> {
    let (n, m, p) = size(model);
    let numbers = numbers(n as f64, m as f64, p as f64);
    crate::limits::dense_model(file, n, matrices, cubes, printed, numbers).check()
}

/// Reads a command-line quantity: a bare number in SI units (or Hz for
/// frequencies), or a number with a unit checked against `dimension`.
pub fn quantity_arg(flag: &str, text: &str, dimension: Dimension) -> Result<f64, CliError> {
    let value = match text.trim().parse::<f64>() {
        Ok(v) => v,
        Err(_) => parse_quantity(text, dimension).map_err(|e| {
            CliError::argument(
                format!("{flag} {text:?}: {e}"),
                format!(
                    "give a number in {} or a quantity such as {}",
                    dimension.si_unit(),
                    dimension.examples().join(", ")
                ),
            )
        })?,
    };
    if !value.is_finite() || value <= 0.0 {
        return Err(CliError::argument(
            format!("{flag} {text:?} must be a finite positive value"),
            format!(
                "for example {}",
                dimension.examples().first().copied().unwrap_or("1")
            ),
        ));
    }
    Ok(value)
}
