//! `ambkit system bode FILE --input NAME --output NAME`: the frequency response of one
//! channel of the assembled closed loop (spec 8.8).

use std::f64::consts::PI;

use ambkit_lti::StateSpace;
use ambkit_lti::bode::{Bode, bode, default_frequency_range, logspace};
use ambkit_lti::freqresp::{
    FrequencyMethod, FrequencyOptions, continuous_poles, frequency_response, refine_grid,
};
use ambkit_model::units::Dimension;
use serde::Serialize;

use super::SystemBodeArgs;
use crate::error::CliError;
use crate::output::{print, print_json, write_file};

/// The JSON contract of `system bode --json` (the keys of `lti bode --json`).
#[derive(Serialize)]
struct BodeOutput<'a> {
    model: String,
    speed_rpm: f64,
    method: FrequencyMethod,
    #[serde(flatten)]
    bode: &'a Bode,
}

/// Log-spaced angular frequencies from `--from`/`--to` (Hz) or around the channel's
/// poles and zeros, plus points around each lightly damped pole (see [`refine_grid`]).
pub fn frequencies(
    from: &Option<String>,
    to: &Option<String>,
    points: usize,
    sys: &StateSpace,
) -> Result<Vec<f64>, CliError> {
    let hz = |flag: &str, v: &Option<String>| -> Result<Option<f64>, CliError> {
        v.as_deref()
            .map(|t| crate::lti::quantity_arg(flag, t, Dimension::FREQUENCY))
            .transpose()
    };
    let (from, to) = (hz("--from", from)?, hz("--to", to)?);
    let (lo, hi) = match (from, to) {
        (Some(a), Some(b)) => (a, b),
        _ => {
            let (lo, hi) = default_frequency_range(sys)?;
            (
                from.unwrap_or(lo / (2.0 * PI)),
                to.unwrap_or(hi / (2.0 * PI)),
            )
        }
    };
    if !(lo.is_finite() && hi.is_finite()) || lo >= hi {
        return Err(CliError::argument(
            format!("frequency range {lo} Hz .. {hi} Hz is empty"),
            "give --from below --to",
        ));
    }
    if points < 2 {
        return Err(CliError::argument(
            format!("--points {points} is too few"),
            "give at least 2 frequencies",
        ));
    }
    let base: Vec<f64> = logspace(lo, hi, points)?
        .into_iter()
        .map(|f| 2.0 * PI * f)
        .collect();
    Ok(refine_grid(&base, &continuous_poles(sys)?))
}

/// Runs the subcommand.
pub fn run(args: &SystemBodeArgs) -> Result<(), CliError> {
    let model = crate::rotor::load(&args.file)?;
    let speed = super::speed(&model, &args.speed)?;
    let cl = super::closed_loop(&model, speed)?;
    let sys = cl.channel(&args.input, &args.output)?;
    let printed = args.common.json || !args.common.quiet;
    let channels = 1;
    crate::limits::frequency_sweep(args.points, channels, sys.states(), printed)
        .bode_plot(args.plot.is_some(), args.points as f64, channels)
        .check()?;
    let omega = frequencies(&args.from, &args.to, args.points, &sys)?;
    // The grid has points added around lightly damped poles: its real size counts.
    crate::limits::frequency_grid(args.points, omega.len(), channels, sys.states(), printed)
        .bode_plot(args.plot.is_some(), omega.len() as f64, channels)
        .check()?;
    let response = frequency_response(&sys, &omega, &FrequencyOptions::default())?;
    let data = bode(&response, sys.names());
    let name = model.display_name();
    if let Some(path) = &args.plot {
        let svg = ambkit_report::lti::bode_svg(
            &format!("Closed loop {} -> {}: {name}", args.input, args.output),
            &data,
        )?;
        write_file(path, svg.as_bytes())?;
    }
    if args.common.json {
        return print_json(&BodeOutput {
            model: name,
            speed_rpm: crate::rotor::rpm(speed),
            method: response.method,
            bode: &data,
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!(
        "{}\nclosed loop at {} rpm, {} -> {}: {} frequencies, method {:?}\n\n",
        crate::rotor::summary(&model),
        crate::rotor::fmt(crate::rotor::rpm(speed)),
        args.input,
        args.output,
        omega.len(),
        response.method
    );
    text.push_str(&ambkit_report::lti::bode_table(&data)?.to_text());
    if let Some(path) = &args.plot {
        text.push_str(&format!("\nBode diagram written to {}\n", path.display()));
    }
    print(&text)
}
