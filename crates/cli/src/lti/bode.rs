//! `ambkit lti bode FILE`: frequency response of every channel (Bode magnitude and phase).

use std::f64::consts::PI;

use ambkit_lti::bode::{Bode, bode, default_frequency_range, logspace};
use ambkit_lti::freqresp::{
    FrequencyMethod, FrequencyOptions, continuous_poles, frequency_response, refine_grid,
};
use ambkit_lti::{StateSpace, Timebase};
use ambkit_model::units::Dimension;
use serde::Serialize;

use crate::args::{BodeArgs, BodeMethod};
use crate::error::CliError;
use crate::output::{print, print_json, write_file};

/// The JSON contract of `lti bode --json`: one row per channel.
#[derive(Serialize)]
struct BodeOutput<'a> {
    model: String,
    method: FrequencyMethod,
    #[serde(flatten)]
    bode: &'a Bode,
}

/// Runs the subcommand.
pub fn run(args: &BodeArgs) -> Result<(), CliError> {
    let model = super::load(&args.file)?;
    // The poles for the grid and the Hessenberg form (about 15 n^3); the sweep
    // itself is checked with its points below.
    super::check_size(&args.file, &model, 4.0, 15.0, false, |_, _, _| 0.0)?;
    let sys = model.to_state_space()?;
    if sys.inputs() == 0 || sys.outputs() == 0 {
        return Err(CliError::argument(
            format!(
                "{} has no inputs or no outputs: there is no frequency response",
                args.file.display()
            ),
            "give b and c in [state_space], or use a [transfer_function]",
        ));
    }
    let printed = args.common.json || !args.common.quiet;
    let channels = sys.inputs() * sys.outputs();
    crate::limits::frequency_sweep(args.points, channels, sys.states(), printed)
        .bode_plot(args.plot.is_some(), args.points as f64, channels)
        .check()?;
    let omega = frequencies(args, &sys)?;
    // The grid has points added around lightly damped poles: its real size counts.
    crate::limits::frequency_grid(args.points, omega.len(), channels, sys.states(), printed)
        .bode_plot(args.plot.is_some(), omega.len() as f64, channels)
        .check()?;
    let method = match args.method {
        BodeMethod::Auto => FrequencyMethod::Auto,
        BodeMethod::Direct => FrequencyMethod::Direct,
        BodeMethod::Hessenberg => FrequencyMethod::Hessenberg,
        BodeMethod::Modal => FrequencyMethod::Modal,
    };
    let response = frequency_response(&sys, &omega, &FrequencyOptions { method })?;
    let data = bode(&response, sys.names());
    let name = model.display_name();
    if let Some(path) = &args.plot {
        let svg = ambkit_report::lti::bode_svg(&format!("Bode diagram: {name}"), &data)?;
        write_file(path, svg.as_bytes())?;
    }
    if args.common.json {
        return print_json(&BodeOutput {
            model: name,
            method: response.method,
            bode: &data,
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let table = ambkit_report::lti::bode_table(&data)?;
    let mut text = format!(
        "{name}: {} frequencies, method {:?}\n\n",
        omega.len(),
        response.method
    );
    text.push_str(&table.to_text());
    if let Some(path) = &args.plot {
        text.push_str(&format!("\nBode diagram written to {}\n", path.display()));
    }
    print(&text)
}

/// Log-spaced angular frequencies from the options, or around the poles and zeros,
/// plus points around each lightly damped pole (see [`refine_grid`]).
fn frequencies(args: &BodeArgs, sys: &StateSpace) -> Result<Vec<f64>, CliError> {
    let hz = |flag: &str, v: &Option<String>| -> Result<Option<f64>, CliError> {
        v.as_deref()
            .map(|t| super::quantity_arg(flag, t, Dimension::FREQUENCY))
            .transpose()
    };
    let (from, to) = (hz("--from", &args.from)?, hz("--to", &args.to)?);
    let (auto_lo, auto_hi) = match (from, to) {
        (Some(_), Some(_)) => (0.0, 0.0),
        _ => {
            let (lo, hi) = default_frequency_range(sys)?;
            (lo / (2.0 * PI), hi / (2.0 * PI))
        }
    };
    let mut lo = from.unwrap_or(auto_lo);
    let mut hi = to.unwrap_or(auto_hi);
    if let Timebase::Discrete { sample_time } = sys.timebase() {
        let nyquist = 0.5 / sample_time;
        if to.is_none() || hi > nyquist {
            hi = nyquist;
        }
        if lo >= hi {
            lo = hi / 1000.0;
        }
    }
    if !(lo.is_finite() && hi.is_finite()) || lo >= hi {
        return Err(CliError::argument(
            format!("frequency range {lo} Hz .. {hi} Hz is empty"),
            "give --from below --to",
        ));
    }
    if args.points < 2 {
        return Err(CliError::argument(
            format!("--points {} is too few", args.points),
            "give at least 2 frequencies",
        ));
    }
    let base: Vec<f64> = logspace(lo, hi, args.points)?
        .into_iter()
        .map(|f| 2.0 * PI * f)
        .collect();
    Ok(refine_grid(&base, &continuous_poles(sys)?))
}
