//! `ambkit system stability FILE [--speed RPM]`: the closed-loop eigenvalues (controller,
//! amplifier and sensor states included) in the EIGS table form of spec Table 8.3,
//! with the verdict.

use ambkit_lti::eigen::EigenTable;
use serde::Serialize;

use super::StabilityArgs;
use crate::error::CliError;
use crate::output::{print, print_json};

/// The JSON contract of `system stability --json`.
#[derive(Serialize)]
pub struct StabilityOutput {
    /// The model name.
    pub model: String,
    /// Spin speed, rpm.
    pub speed_rpm: f64,
    /// Closed-loop states.
    pub states: usize,
    /// True when every eigenvalue has a negative real part beyond the tolerance.
    pub stable: bool,
    /// `"stable"`, `"marginal"` or `"unstable"` ([`ambkit_lti::stability`]).
    pub stability: ambkit_lti::stability::Stability,
    /// The tolerance of the verdicts: `|Re| <= this` (1/s) is marginal.
    pub marginal_tolerance_per_s: f64,
    /// Real eigenvalues, least stable first.
    pub real: Vec<RealJson>,
    /// Complex pairs (one each), by frequency.
    pub complex: Vec<ComplexJson>,
}

/// A real eigenvalue.
#[derive(Serialize)]
pub struct RealJson {
    /// The eigenvalue, 1/s.
    pub exponent: f64,
    /// `-1 / exponent`, s (`null` for a marginal exponent).
    pub time_constant_s: Option<f64>,
    /// The entry's verdict.
    pub stability: ambkit_lti::stability::Stability,
}

/// A complex pair.
#[derive(Serialize)]
pub struct ComplexJson {
    /// Real part, 1/s.
    pub real: f64,
    /// Imaginary part, rad/s.
    pub imag: f64,
    /// Logarithmic decrement.
    pub log_dec: f64,
    /// Damped frequency, Hz.
    pub hz: f64,
    /// Damped frequency, cycles per minute.
    pub cpm: f64,
    /// The pair's verdict.
    pub stability: ambkit_lti::stability::Stability,
}

/// The JSON form of an EIGS table.
pub fn output(model: String, speed: f64, states: usize, table: &EigenTable) -> StabilityOutput {
    StabilityOutput {
        model,
        speed_rpm: crate::rotor::rpm(speed),
        states,
        stable: table.stable,
        stability: table.stability,
        marginal_tolerance_per_s: table.tolerance.boundary,
        real: table
            .real
            .iter()
            .map(|r| RealJson {
                exponent: r.exponent,
                time_constant_s: r.time_constant,
                stability: r.stability,
            })
            .collect(),
        complex: table
            .complex
            .iter()
            .map(|c| ComplexJson {
                real: c.real,
                imag: c.imaginary,
                log_dec: c.log_dec,
                hz: c.frequency,
                cpm: c.cpm,
                stability: c.stability,
            })
            .collect(),
    }
}

/// Runs the subcommand.
pub fn run(args: &StabilityArgs) -> Result<(), CliError> {
    let model = crate::rotor::load(&args.file)?;
    let speed = super::speed(&model, &args.speed)?;
    let cl = super::closed_loop(&model, speed)?;
    let table = cl.eigen_table()?;
    if args.common.json {
        return print_json(&output(
            model.display_name(),
            speed,
            cl.system.states(),
            &table,
        ));
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!(
        "{}\nclosed loop at {} rpm: {} states (rotor, sensors, amplifiers, controllers)\n\n",
        crate::rotor::summary(&model),
        crate::rotor::fmt(crate::rotor::rpm(speed)),
        cl.system.states()
    );
    text.push_str(&ambkit_report::lti::eigen_table_text(&table)?);
    print(&text)
}
