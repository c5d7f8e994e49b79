//! `ambkit system bandwidth-sweep FILE --pole RANGE`: the leading closed-loop roots
//! versus the frequency of a first-order roll-off pole added to every controller, and
//! the stability boundaries (spec 8.15.1, fig 8.19).

use ambkit_model::units::Dimension;
use ambkit_report::Column;
use ambkit_rotor::{
    BandwidthSweep, BandwidthSweepOptions, assemble, bandwidth_sweep, with_rolloff,
};
use serde::Serialize;

use super::BandwidthSweepArgs;
use crate::error::CliError;
use crate::output::{print, print_json, write_file};

/// The JSON contract of `system bandwidth-sweep --json`.
#[derive(Serialize)]
struct SweepOutput<'a> {
    model: String,
    speed_rpm: f64,
    #[serde(flatten)]
    sweep: &'a BandwidthSweep,
}

/// Runs the subcommand.
pub fn run(args: &BandwidthSweepArgs) -> Result<(), CliError> {
    let model = crate::rotor::load(&args.file)?;
    let (lo, hi, points) = crate::rotor::range_arg(
        "--pole",
        &args.pole,
        Dimension::FREQUENCY,
        crate::quantity::Bare::si("Hz"),
        41,
    )?;
    if args.modes == 0 {
        return Err(CliError::argument(
            "--modes 0: there is nothing to report",
            "give at least one mode, e.g. --modes 4",
        ));
    }
    // Checks the loop exists (and assembles) before the sweep.
    let cl = super::closed_loop(&model, model.speed)?;
    let structural = model.structural_model(model.speed)?;
    let build = |hz: f64| {
        assemble(
            &structural,
            &model.sensors,
            &model.actuators,
            &with_rolloff(&model.controllers, hz)?,
        )
    };
    // The loop with the roll-off has one root per state (a conjugate pair counts
    // once): more modes than that cannot be reported.
    let roots = build(lo)?.system.states();
    if args.modes > roots {
        return Err(CliError::argument(
            format!(
                "--modes {}: the closed loop with the roll-off pole has {roots} roots",
                args.modes
            ),
            format!("give --modes from 1 to {roots}"),
        ));
    }
    crate::limits::dense_sweep(
        format!("--pole {:?} ({points} points)", args.pole),
        "the bandwidth sweep",
        points,
        cl.system.states(),
        2 * args.modes,
        args.common.json || !args.common.quiet,
    )
    .check()?;
    let options = BandwidthSweepOptions {
        pole_min_hz: lo,
        pole_max_hz: hi,
        points,
        modes: args.modes,
        ..BandwidthSweepOptions::default()
    };
    let sweep = bandwidth_sweep(build, &options)?;
    let name = model.display_name();
    let poles: Vec<f64> = sweep.points.iter().map(|p| p.pole_hz).collect();
    // A complex pair is one root: a point may have fewer than --modes roots, and a
    // curve only exists up to the most roots any point has.
    let reported = sweep
        .points
        .iter()
        .map(|p| p.leading.len())
        .max()
        .unwrap_or(0);
    let curves: Vec<(String, Vec<f64>)> = (0..args.modes.min(reported))
        .map(|k| {
            (
                format!("root {} (by real part)", k + 1),
                sweep
                    .points
                    .iter()
                    .map(|p| p.leading.get(k).map_or(f64::NAN, |r| r.real))
                    .collect(),
            )
        })
        .collect();
    if let Some(path) = &args.plot {
        let svg = ambkit_report::rotor::bandwidth_sweep_svg(
            &format!("Leading closed-loop roots versus roll-off pole: {name}"),
            &poles,
            &curves,
            &sweep.boundaries,
        )?;
        write_file(path, svg.as_bytes())?;
    }
    if args.common.json {
        return print_json(&SweepOutput {
            model: name,
            speed_rpm: crate::rotor::rpm(model.speed),
            sweep: &sweep,
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!(
        "{}\nroll-off pole 1/(s/(2 pi f) + 1) added to every controller\n\n",
        crate::rotor::summary(&model)
    );
    text.push_str(
        &ambkit_report::rotor::sweep_table(
            "Real parts of the least-stable closed-loop roots (spec fig 8.19)",
            Column::new("pole").unit("Hz"),
            &poles,
            &curves,
            "1/s",
        )?
        .to_text(),
    );
    text.push('\n');
    if sweep.boundaries.is_empty() {
        let all = sweep.points.iter().all(|p| p.stable);
        text.push_str(if all {
            "stable over the whole range\n"
        } else {
            "unstable over the whole range\n"
        });
    }
    for b in &sweep.boundaries {
        text.push_str(&format!(
            "stability boundary at {} Hz: {} above, the critical root {} +- {}j 1/s ({} Hz)\n",
            crate::rotor::fmt(b.pole_hz),
            if b.stable_above { "stable" } else { "unstable" },
            crate::rotor::fmt(b.critical_root.real),
            crate::rotor::fmt(b.critical_root.imaginary),
            crate::rotor::fmt(b.critical_root.frequency_hz)
        ));
    }
    if let Some(path) = &args.plot {
        text.push_str(&format!("\nsweep plot written to {}\n", path.display()));
    }
    print(&text)
}
