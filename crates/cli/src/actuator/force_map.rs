//! `ambkit actuator force-map FILE --x RANGE --y RANGE`: the nonlinear force on the
//! rotor over a grid of positions at fixed coil currents (not the linearization).

use ambkit_magnetics::{PreparedNetwork, Wrench};
use ambkit_model::units::Dimension;
use serde::Serialize;

use crate::args::ForceMapArgs;
use crate::error::CliError;
use crate::output::{print, print_json, write_file};

/// The JSON contract of `actuator force-map --json`: `fx_N[i][j]` is the force at
/// `x = x_m[i]`, `y = y_m[j]`.
#[derive(Serialize)]
#[expect(
    non_snake_case,
    reason = "JSON keys carry their SI units with the units' capitalization"
)]
struct ForceMapOutput {
    model: String,
    controls: Vec<String>,
    control_A: Vec<f64>,
    coil_currents_A: Vec<f64>,
    x_m: Vec<f64>,
    y_m: Vec<f64>,
    fx_N: Vec<Vec<f64>>,
    fy_N: Vec<Vec<f64>>,
    fz_N: Vec<Vec<f64>>,
    moment_N_m: Vec<Vec<[f64; 3]>>,
}

/// Runs the subcommand.
pub fn run(args: &ForceMapArgs) -> Result<(), CliError> {
    let model = super::load(&args.file)?;
    if args.points < 2 || args.points > 1001 {
        return Err(CliError::argument(
            format!("--points {} is out of range", args.points),
            "give 2 to 1001 points per axis",
        ));
    }
    let xs = axis("--x", &args.x, args.points)?;
    let ys = axis("--y", &args.y, args.points)?;
    let control = super::control_arg(&model, args.currents.as_deref())?;
    let currents = model.coil_currents(&control)?;
    let prepared = PreparedNetwork::new(&model.network)?;
    let base = model.operating_point.pose;
    let map = prepared
        .force_map(&base, &xs, &ys, &currents)
        .map_err(|e| match &e {
            ambkit_magnetics::MagneticsError::GapClosed { .. } => CliError::argument(
                format!("--x {:?} / --y {:?}: {e}", args.x, args.y),
                "shrink the ranges so that no grid point reaches a pole face",
            ),
            _ => CliError::Magnetics(e),
        })?;
    let name = model.display_name();
    if let Some(path) = &args.plot {
        let svg = ambkit_report::magnetics::force_map_svg(
            &format!("Force map: {name}"),
            &xs,
            &ys,
            &map,
            5,
        )?;
        write_file(path, svg.as_bytes())?;
    }
    let grid = |f: &dyn Fn(&Wrench) -> f64| -> Vec<Vec<f64>> {
        map.iter().map(|row| row.iter().map(f).collect()).collect()
    };
    if args.common.json {
        return print_json(&ForceMapOutput {
            model: name,
            controls: model.controls.clone(),
            control_A: control,
            coil_currents_A: currents,
            fx_N: grid(&|w| w.force[0]),
            fy_N: grid(&|w| w.force[1]),
            fz_N: grid(&|w| w.force[2]),
            moment_N_m: map
                .iter()
                .map(|row| row.iter().map(|w| w.moment).collect())
                .collect(),
            x_m: xs,
            y_m: ys,
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!(
        "{name}: nonlinear force on a {} x {} grid (x from {} to {} um, y from {} to {} um)\n\n",
        xs.len(),
        ys.len(),
        fmt(xs[0] * 1e6),
        fmt(xs[xs.len() - 1] * 1e6),
        fmt(ys[0] * 1e6),
        fmt(ys[ys.len() - 1] * 1e6),
    );
    // Two cuts through the grid centre; the full grid is in --json.
    let (ic, jc) = (xs.len() / 2, ys.len() / 2);
    let mut table = ambkit_report::Table::new([
        ambkit_report::Column::new("x").unit("um"),
        ambkit_report::Column::new(format!("fx at y = {} um", fmt(ys[jc] * 1e6))).unit("N"),
        ambkit_report::Column::new("y").unit("um"),
        ambkit_report::Column::new(format!("fy at x = {} um", fmt(xs[ic] * 1e6))).unit("N"),
    ])
    .title("Force through the grid centre (full grid: --json)")
    .number_format(ambkit_report::NumberFormat::significant(6));
    // Forces below ROUND_OFF of the largest force on the grid print as 0.
    let scale =
        ambkit_report::number::scale_of(map.iter().flatten().flat_map(|w| w.force.iter().copied()));
    let tidy =
        |v: f64| ambkit_report::number::round_off(v, scale, ambkit_report::number::ROUND_OFF);
    for k in 0..xs.len().max(ys.len()) {
        let cell =
            |v: Option<f64>| v.map_or(ambkit_report::Cell::from(""), ambkit_report::Cell::from);
        table.push_row([
            cell(xs.get(k).map(|x| x * 1e6)),
            cell(map.get(k).map(|row| tidy(row[jc].force[0]))),
            cell(ys.get(k).map(|y| y * 1e6)),
            cell(
                map.get(ic)
                    .and_then(|row| row.get(k))
                    .map(|w| tidy(w.force[1])),
            ),
        ])?;
    }
    text.push_str(&table.to_text());
    if let Some(path) = &args.plot {
        text.push_str(&format!("\nforce map written to {}\n", path.display()));
    }
    print(&text)
}

fn fmt(v: f64) -> String {
    ambkit_report::NumberFormat::significant(5).format(v)
}

/// `points` evenly spaced values over a RANGE argument.
fn axis(flag: &str, text: &str, points: usize) -> Result<Vec<f64>, CliError> {
    let (lo, hi) = crate::quantity::range_ends(
        flag,
        text,
        Dimension::LENGTH,
        crate::quantity::Bare::si("m"),
    )?;
    let n = points - 1;
    Ok((0..=n)
        .map(|k| lo + (hi - lo) * k as f64 / n as f64)
        .collect())
}
