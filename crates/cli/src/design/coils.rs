//! `ambkit design coils`: per-coil RMS ampere-turns, currents and coil areas of a
//! selection law at one or more bias flux densities (spec 3.1-3.2, Table 3.1).

use ambkit_design::{BiasCoilSizing, coil_sizing_table};
use ambkit_model::CoilSizingSpec;
use ambkit_report::{Cell, Column, NumberFormat, Table};
use serde::Serialize;

use super::DesignCoilsArgs;
use crate::error::CliError;
use crate::output::{print, print_json};

/// One coil of one bias density in the JSON document.
#[derive(Serialize)]
pub struct CoilJson {
    /// 1-based coil number, as in Table 3.1.
    coil: usize,
    rms_ampere_turns: f64,
    #[serde(rename = "rms_current_A")]
    rms_current_a: Option<f64>,
    area_m2: f64,
    bias_ampere_turns: f64,
    ampere_turns_per_newton_x: f64,
    ampere_turns_per_newton_y: f64,
}

/// One bias density (a column group of Table 3.1).
#[derive(Serialize)]
pub struct BiasJson {
    #[serde(rename = "bias_density_T")]
    bias_density_t: f64,
    /// `N I_b = B_b g0 / mu0`.
    bias_ampere_turns: f64,
    /// `N / K_i`.
    #[serde(rename = "turns_per_gain_ampere_turns_per_N")]
    turns_per_gain: f64,
    coils: Vec<CoilJson>,
    /// 1-based number of the coil needing the largest area.
    worst_coil: usize,
    worst_area_m2: f64,
}

/// The `design coils --json` document.
#[derive(Serialize)]
pub struct CoilsJson {
    name: String,
    selection_law: Vec<[f64; 3]>,
    gap_m: f64,
    gap_area_m2: f64,
    gain_coefficient: f64,
    #[serde(rename = "static_force_N")]
    static_force_n: [f64; 2],
    #[serde(rename = "sinusoidal_force_N")]
    sinusoidal_force_n: [f64; 2],
    copper_factor: f64,
    #[serde(rename = "current_density_A_per_m2")]
    current_density: f64,
    turns: Option<f64>,
    bias: Vec<BiasJson>,
}

fn bias_json(b: &BiasCoilSizing) -> BiasJson {
    let s = &b.sizing;
    let coils = (0..s.rms_ampere_turns.len())
        .map(|j| CoilJson {
            coil: j + 1,
            rms_ampere_turns: s.rms_ampere_turns[j],
            rms_current_a: b.rms_currents.as_ref().map(|c| c[j]),
            area_m2: s.areas[j],
            bias_ampere_turns: b.factors.bias[j],
            ampere_turns_per_newton_x: b.factors.x[j],
            ampere_turns_per_newton_y: b.factors.y[j],
        })
        .collect();
    BiasJson {
        bias_density_t: b.bias_density,
        bias_ampere_turns: b.scaling.bias_ampere_turns,
        turns_per_gain: b.scaling.turns_per_gain,
        coils,
        worst_coil: s.worst_coil + 1,
        worst_area_m2: s.worst_area,
    }
}

/// The table of Table 3.1's layout: one row per coil, for each bias density the RMS
/// ampere-turns, the RMS current (with turns) and the area in cm^2.
pub fn table(spec: &CoilSizingSpec, columns: &[BiasCoilSizing]) -> Result<Table, CliError> {
    let with_current = spec.case.turns.is_some();
    let mut cols = vec![Column::new("coil")];
    for b in columns {
        let at = format!("B_b = {} T", b.bias_density);
        cols.push(Column::new(format!("|N I| {at}")).unit("A-turns"));
        if with_current {
            cols.push(Column::new(format!("RMS {at}")).unit("A"));
        }
        cols.push(Column::new(format!("area {at}")).unit("cm^2"));
    }
    let title = match spec.case.turns {
        Some(n) => format!(
            "RMS coil currents and required coil areas (spec Table 3.1), N = {n} turns"
        ),
        None => "RMS coil ampere-turns and required coil areas (spec Table 3.1; give turns for the RMS currents)".to_string(),
    };
    let mut t = Table::new(cols)
        .title(title)
        .number_format(NumberFormat::significant(5));
    for j in 0..spec.case.law.n_coils() {
        let mut row: Vec<Cell> = vec![Cell::from(j + 1)];
        for b in columns {
            row.push(Cell::from(b.sizing.rms_ampere_turns[j]));
            if with_current {
                row.push(Cell::from(b.rms_currents.as_ref().map(|c| c[j])));
            }
            row.push(Cell::from(b.sizing.areas[j] * 1e4));
        }
        t.push_row(row)?;
    }
    Ok(t)
}

/// The JSON document and table of a coil-sizing spec.
pub fn evaluate(spec: &CoilSizingSpec) -> Result<(CoilsJson, Table), CliError> {
    let columns = coil_sizing_table(&spec.case, &spec.bias_densities)?;
    let c = &spec.case;
    let json = CoilsJson {
        name: spec.display_name(),
        selection_law: c.law.rows.clone(),
        gap_m: c.gap,
        gap_area_m2: c.gap_area,
        gain_coefficient: c.gain_coefficient,
        static_force_n: [c.load.static_x, c.load.static_y],
        sinusoidal_force_n: [c.load.sinusoidal_x, c.load.sinusoidal_y],
        copper_factor: c.limits.copper_factor,
        current_density: c.limits.current_density,
        turns: c.turns,
        bias: columns.iter().map(bias_json).collect(),
    };
    Ok((json, table(spec, &columns)?))
}

/// Runs the subcommand.
pub fn run(args: &DesignCoilsArgs) -> Result<(), CliError> {
    let spec = ambkit_model::load_coil_sizing_spec(&args.file)?;
    let (json, table) = evaluate(&spec)?;
    if args.common.json {
        return print_json(&json);
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut out = format!("Coil sizing {}\n\n", spec.display_name());
    out.push_str(&table.to_text());
    for b in &json.bias {
        out.push_str(&format!(
            "B_b = {} T: N I_b = {:.5} A-turns; coil {} needs the largest area, {:.5} cm^2\n",
            b.bias_density_t,
            b.bias_ampere_turns,
            b.worst_coil,
            b.worst_area_m2 * 1e4
        ));
    }
    print(&out)
}

/// The report section of a coil-sizing spec: Table 3.1's layout and the worst coils.
pub fn report_section(spec: &CoilSizingSpec) -> Result<ambkit_report::Section, CliError> {
    let (json, table) = evaluate(spec)?;
    let mut section = ambkit_report::Section::new(format!("Coil sizing: {}", spec.display_name()))
        .paragraph(format!(
            "Source: {}. Per-coil RMS ampere-turns |N_j I_j| = sqrt((I_b,j + I_x,j f_x0 + I_y,j f_y0)^2 + (I_x,j f_xs)^2/2 + (I_y,j f_ys)^2/2) and required areas |N_j I_j| / (k_cu J_max) of spec 3.1-3.2.",
            spec.file
        ));
    if let Some(d) = &spec.info.description {
        section = section.paragraph(d.clone());
    }
    section = section.table(table);
    for b in &json.bias {
        section = section.paragraph(format!(
            "B_b = {} T: N I_b = {:.5} A-turns; coil {} needs the largest area, {:.5} cm^2.",
            b.bias_density_t,
            b.bias_ampere_turns,
            b.worst_coil,
            b.worst_area_m2 * 1e4
        ));
    }
    Ok(section)
}
