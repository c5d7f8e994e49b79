//! `ambkit rotor campbell FILE --speeds RANGE`: damped whirl frequencies versus speed,
//! tracked by MAC, forward and backward whirl labelled (spec 8.1.2).

use ambkit_model::units::Dimension;
use ambkit_rotor::{CampbellOptions, EigenMethod, RotorError, campbell};
use serde::Serialize;

use super::CampbellArgs;
use crate::error::CliError;
use crate::output::{print, print_json, write_file};

/// The JSON contract of `rotor campbell --json`.
#[derive(Serialize)]
struct CampbellOutput {
    model: String,
    speeds_rpm: Vec<f64>,
    modes: Vec<TrackJson>,
}

/// One tracked mode over the speeds.
#[derive(Serialize)]
struct TrackJson {
    mode: usize,
    hz: Vec<f64>,
    log_dec: Vec<f64>,
    whirl: Vec<&'static str>,
    mac: Vec<f64>,
}

/// Runs the subcommand.
pub fn run(args: &CampbellArgs) -> Result<(), CliError> {
    let model = super::load(&args.file)?;
    let (lo, hi, n) = super::range_arg(
        "--speeds",
        &args.speeds,
        Dimension::ANGULAR_VELOCITY,
        crate::quantity::Bare::RPM,
        41,
    )?;
    if args.count == 0 {
        return Err(CliError::argument(
            "--count 0: there is nothing to track",
            "give at least one mode, e.g. --count 8",
        ));
    }
    crate::limits::dense_sweep(
        format!("--speeds {:?} ({n} speeds)", args.speeds),
        "the Campbell diagram",
        n,
        2 * super::dofs(&model),
        4 * args.count,
        args.common.json || !args.common.quiet,
    )
    .check()?;
    let speeds = super::linspace(lo, hi, n);
    let options = CampbellOptions {
        count: args.count,
        ..CampbellOptions::default()
    };
    // The automatic solver (shift-invert Krylov on large models) can fail to converge
    // near rigid-body modes; the dense solver always applies, at O(n^3) per full solve.
    let c = match campbell(&model.rotor, &speeds, &options) {
        Err(RotorError::NoConvergence { .. }) if options.method == EigenMethod::Auto => campbell(
            &model.rotor,
            &speeds,
            &CampbellOptions {
                method: EigenMethod::Dense,
                ..options
            },
        )?,
        other => other?,
    };
    let name = model.display_name();
    if let Some(path) = &args.plot {
        let svg = ambkit_report::rotor::campbell_svg(&format!("Campbell diagram: {name}"), &c)?;
        write_file(path, svg.as_bytes())?;
    }
    if args.common.json {
        let modes = (0..c.wd.len())
            .map(|k| TrackJson {
                mode: k + 1,
                hz: c.wd[k]
                    .iter()
                    .map(|w| w / (2.0 * std::f64::consts::PI))
                    .collect(),
                log_dec: c.log_dec[k].clone(),
                whirl: c.whirl[k]
                    .iter()
                    .map(|w| ambkit_report::rotor::whirl_label(*w))
                    .collect(),
                mac: c.mac[k].clone(),
            })
            .collect();
        return print_json(&CampbellOutput {
            model: name,
            speeds_rpm: speeds.iter().map(|s| super::rpm(*s)).collect(),
            modes,
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!(
        "{}\nrotor alone on its passive supports (the AMB loop is not included)\n\n",
        super::summary(&model)
    );
    text.push_str(&ambkit_report::rotor::campbell_table(&c)?.to_text());
    if let Some(path) = &args.plot {
        text.push_str(&format!(
            "\nCampbell diagram written to {}\n",
            path.display()
        ));
    }
    print(&text)
}
