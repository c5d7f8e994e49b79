//! `ambkit capacity table`: specific load capacity `f_c = α(n) sin(π f_i/n)` of
//! symmetric single-plane radial stators, like spec Table 2.3.

use ambkit_design::{CoilArrangement, specific_capacity_table};
use serde::Serialize;

use crate::args::CapacityTableArgs;
use crate::error::CliError;
use crate::output::{print, print_json};

#[derive(Serialize)]
struct Row {
    legs: Option<usize>,
    coils: &'static str,
    iron_ratio: f64,
    alpha: Option<f64>,
    specific_capacity: f64,
    /// Proven optimal (dual-tight or branch and bound); false: the best pattern found,
    /// whose bound did not close.
    proven: bool,
}

#[derive(Serialize)]
struct TableOut {
    rows: Vec<Row>,
}

fn list<T>(
    flag: &str,
    text: &str,
    parse: impl Fn(&str) -> Option<T>,
    hint: &str,
) -> Result<Vec<T>, CliError> {
    text.split(',')
        .map(|s| {
            parse(s.trim()).ok_or_else(|| {
                CliError::argument(format!("{flag} {text:?}: cannot read {:?}", s.trim()), hint)
            })
        })
        .collect()
}

fn coil_name(a: CoilArrangement) -> &'static str {
    match a {
        CoilArrangement::Independent => "independent",
        CoilArrangement::HorseshoePaired => "horseshoe",
    }
}

/// Runs the subcommand.
pub fn run(args: &CapacityTableArgs) -> Result<(), CliError> {
    let legs = list(
        "--legs",
        &args.legs,
        |s| {
            s.parse::<usize>()
                .ok()
                .filter(|n| (3..=ambkit_design::MAX_POLES).contains(n))
        },
        "list leg counts from 3 to 200, e.g. --legs 3,4,6,8,12",
    )?;
    let ratios = list(
        "--iron-ratio",
        &args.iron_ratio,
        |s| s.parse::<f64>().ok().filter(|f| *f > 0.0 && *f < 1.0),
        "list iron ratios strictly between 0 and 1, e.g. --iron-ratio 0.5,0.75",
    )?;
    let coils = list(
        "--coils",
        &args.coils,
        |s| match s {
            "independent" => Some(CoilArrangement::Independent),
            "horseshoe" => Some(CoilArrangement::HorseshoePaired),
            _ => None,
        },
        "list coil arrangements: independent, horseshoe",
    )?;
    let table = specific_capacity_table(&legs, &ratios, &coils)
        .map_err(|e| CliError::argument(e.to_string(), "check --legs, --iron-ratio and --coils"))?;
    let mut rows = Vec::new();
    for row in &table.rows {
        for ((&(arr, f), v), &proven) in table.columns.iter().zip(&row.values).zip(&row.proven) {
            let Some(fc) = *v else { continue };
            let alpha = match row.n_poles {
                Some(n) => ambkit_design::pole_area_ratio(n, f)
                    .ok()
                    .map(|ratio| fc / ratio),
                None => None,
            };
            rows.push(Row {
                legs: row.n_poles,
                coils: coil_name(arr),
                iron_ratio: f,
                alpha,
                specific_capacity: fc,
                proven,
            });
        }
    }
    if args.common.json {
        return print_json(&TableOut { rows });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut cols = vec![ambkit_report::Column::new("legs")];
    for &(arr, f) in &table.columns {
        cols.push(ambkit_report::Column::new(format!(
            "{} f_i={f}",
            coil_name(arr)
        )));
    }
    let mut t = ambkit_report::Table::new(cols)
        .title("Specific load capacity f_c = alpha(n) sin(pi f_i/n) (spec Table 2.3; sin, see docs/errata.md)")
        .number_format(ambkit_report::NumberFormat::fixed(3));
    for row in &table.rows {
        let mut cells = vec![ambkit_report::Cell::from(
            // The last row is the limit of many legs (n -> oo): a word, not `inf`
            // (its JSON `legs` is null).
            row.n_poles.map_or("limit".to_string(), |n| n.to_string()),
        )];
        for (v, &proven) in row.values.iter().zip(&row.proven) {
            cells.push(match v {
                None => ambkit_report::Cell::from("-"),
                Some(v) if proven => ambkit_report::Cell::from(*v),
                Some(v) => ambkit_report::Cell::from(format!(">= {v:.3} (unproven)")),
            });
        }
        t.push_row(cells)?;
    }
    let mut text = t.to_text();
    if table.rows.iter().any(|r| r.n_poles.is_none()) {
        text.push_str(
            "\nThe `limit` row is the limit of infinitely many legs, f_c -> f_i / 2 (both arrangements).",
        );
    }
    text.push_str(
        "\nEvery value is the certified worst-direction capacity of the stator's magnetic network \
         (the same solver as `ambkit actuator capacity`); \"(unproven)\" would mark a best \
         pattern whose bound did not close.\n",
    );
    print(&text)
}
