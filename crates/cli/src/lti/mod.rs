//! `ambkit lti <verb>`: one module per verb, plus what they share.

pub mod bode;
pub mod c2d;
pub mod eig;
pub mod margins;
pub mod step;

use std::path::Path;

use ambkit_model::units::{Dimension, parse_quantity};
use ambkit_model::{LtiModel, load_lti_model};

use crate::error::CliError;

/// Loads and validates a model file (errors carry the file, line and key).
pub fn load(path: &Path) -> Result<LtiModel, CliError> {
    Ok(load_lti_model(path)?)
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
