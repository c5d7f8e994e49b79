//! `ambkit field FILE --points POINTS.csv [--gradients]`: the magnetic flux density of
//! a model's coil array at given points (and with `--gradients` the gradient `[dB]`
//! and the second-order gradients `B_(ij)k`), for the equilibrium currents `I_o` at
//! yaw 0 or for currents given with `--currents`.

use std::path::Path;

use ambkit_levitation::LevitationError;
use serde::Serialize;

use crate::args::FieldArgs;
use crate::error::CliError;
use crate::output::{print, print_json};

/// The JSON contract of `field --json`.
#[derive(Serialize)]
#[expect(
    non_snake_case,
    reason = "JSON keys carry their SI units with the units' capitalization"
)]
struct FieldOutput {
    model: String,
    coil_names: Vec<String>,
    currents_A: Vec<f64>,
    points_m: Vec<[f64; 3]>,
    b_T: Vec<[f64; 3]>,
    /// `gradient_T_per_m[p][i][j] = dB_i/dx_j`.
    #[serde(skip_serializing_if = "Option::is_none")]
    gradient_T_per_m: Option<Vec<[[f64; 3]; 3]>>,
    /// `second_gradient_T_per_m2[p][i][j][k] = d^2 B_i/(dx_j dx_k)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    second_gradient_T_per_m2: Option<Vec<[[[f64; 3]; 3]; 3]>>,
}

/// Runs the subcommand.
pub fn run(args: &FieldArgs) -> Result<(), CliError> {
    let model = crate::lgmss::load(&args.file)?;
    let points = read_points(&args.points)?;
    crate::limits::field_points(points.len(), args.gradients).check()?;
    let array = model.suspension.array();
    let currents = match &args.currents {
        Some(text) => parse_currents(text, array.len())?,
        None => model.linear_model(0.0)?.equilibrium_currents,
    };
    let point_error = |e: LevitationError| match e {
        LevitationError::OnWire { .. } | LevitationError::InsideWinding { .. } => {
            CliError::argument(
                format!("--points {}: {e}", args.points.display()),
                "keep every point outside the coil windings",
            )
        }
        LevitationError::NonFinitePoint { .. } => CliError::argument(
            format!("--points {}: {e}", args.points.display()),
            "give the points in metres, every coordinate within 1e9 m",
        ),
        other => CliError::Levitation(other),
    };
    let mut b = vec![[0.0; 3]; points.len()];
    let (mut gradient, mut second) = (None, None);
    if args.gradients {
        let mut g = Vec::with_capacity(points.len());
        let mut h = Vec::with_capacity(points.len());
        for (k, &p) in points.iter().enumerate() {
            let e = array.expansion(p, &currents).map_err(point_error)?;
            b[k] = e.b;
            g.push(e.gradient);
            h.push(e.second_gradient);
        }
        gradient = Some(g);
        second = Some(h);
    } else {
        array
            .field_at_points(&points, &currents, &mut b)
            .map_err(point_error)?;
    }
    let coil_names: Vec<String> = array.coils().iter().map(|c| c.name().to_string()).collect();
    if args.common.json {
        return print_json(&FieldOutput {
            model: model.display_name(),
            coil_names,
            currents_A: currents,
            points_m: points,
            b_T: b,
            gradient_T_per_m: gradient,
            second_gradient_T_per_m2: second,
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut cols = vec![
        ambkit_report::Column::new("x").unit("m"),
        ambkit_report::Column::new("y").unit("m"),
        ambkit_report::Column::new("z").unit("m"),
        ambkit_report::Column::new("B_x").unit("T"),
        ambkit_report::Column::new("B_y").unit("T"),
        ambkit_report::Column::new("B_z").unit("T"),
    ];
    if gradient.is_some() {
        for (i, j) in [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2)] {
            let ax = ["x", "y", "z"];
            cols.push(ambkit_report::Column::new(format!("dB_{}/d{}", ax[i], ax[j])).unit("T/m"));
        }
    }
    let mut table = ambkit_report::Table::new(cols)
        .title(format!(
            "Field of {} coils at the currents [{}] A",
            coil_names.len(),
            currents
                .iter()
                .map(|&c| crate::lgmss::fmt(c))
                .collect::<Vec<_>>()
                .join(", ")
        ))
        .number_format(ambkit_report::NumberFormat::significant(6));
    for (k, (p, bk)) in points.iter().zip(&b).enumerate() {
        let mut row: Vec<ambkit_report::Cell> = p.iter().chain(bk).map(|&v| v.into()).collect();
        if let Some(g) = gradient.as_ref().and_then(|g| g.get(k)) {
            for (i, j) in [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2)] {
                row.push(g[i][j].into());
            }
        }
        table.push_row(row)?;
    }
    print(&table.to_text())
}

/// `--currents "1, -2.5 A, 300 mA, ..."`: one current per coil, A or with a unit.
fn parse_currents(text: &str, coils: usize) -> Result<Vec<f64>, CliError> {
    crate::quantity::list(
        "--currents",
        text,
        ambkit_model::units::Dimension::CURRENT,
        crate::quantity::Bare::si("A"),
        coils,
        "coil currents (one per coil)",
    )
}

/// Points from a CSV file: three columns x, y, z (m); blank lines and `#` comments
/// are skipped; a first row that is not numeric is a header.
fn read_points(path: &Path) -> Result<Vec<[f64; 3]>, CliError> {
    let text = ambkit_model::input::read_text(path).map_err(|e| {
        CliError::argument(
            format!("cannot read --points {}: {e}", path.display()),
            e.help()
                .unwrap_or_else(|| "give a CSV file with columns x, y, z in metres".into()),
        )
    })?;
    let mut points = Vec::new();
    let mut first = true;
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let values: Result<Vec<f64>, _> = fields.iter().map(|f| f.parse::<f64>()).collect();
        match values {
            Ok(v) if v.len() == 3 && v.iter().all(|x| x.is_finite()) => {
                points.push([v[0], v[1], v[2]])
            }
            Err(_) if first => {}
            _ => {
                return Err(CliError::argument(
                    format!(
                        "{}:{}: {line:?} is not a point (three finite numbers x, y, z in m)",
                        path.display(),
                        n + 1
                    ),
                    "write one point per line, e.g. 0.0, 0.0, 0.05",
                ));
            }
        }
        first = false;
    }
    if points.is_empty() {
        return Err(CliError::argument(
            format!("{} holds no points", path.display()),
            "write one point per line: x, y, z in metres",
        ));
    }
    Ok(points)
}
