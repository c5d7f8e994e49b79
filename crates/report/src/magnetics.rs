//! Renderings of `ambkit-magnetics` results: tables of the current gain `K_i`, the
//! open-loop stiffness `K_x = -df/dx`, the inductance matrix, gap flux densities and
//! slew-rate limits, and a force-map SVG. Display only: every number is given.

use ambkit_magnetics::Wrench;
use ambkit_magnetics::force::ForceComponent;
use faer::Mat;

use crate::error::Result;
use crate::number::NumberFormat;
use crate::plot::{Axis, Figure, Plot, ReferenceLine, Series};
use crate::table::{Cell, Column, Table};

/// Unit of a force component (`"N"` or `"N m"`).
fn force_unit(c: ForceComponent) -> &'static str {
    if c.index() < 3 { "N" } else { "N m" }
}

/// Unit of a pose coordinate (`"m"` or `"rad"`).
fn coordinate_unit(c: ForceComponent) -> &'static str {
    if c.index() < 3 { "m" } else { "rad" }
}

/// Entries smaller than this fraction of a table's largest magnitude are shown as 0
/// (round-off of exact zeros, e.g. `3.6e-15` next to `192`). JSON output keeps them.
pub const DISPLAY_ZERO: f64 = crate::number::ROUND_OFF;

/// `v`, or 0 when it is round-off relative to `scale`.
fn display(v: f64, scale: f64) -> f64 {
    crate::number::round_off(v, scale, DISPLAY_ZERO)
}

use crate::number::scale_of;

/// A matrix with named rows and columns; `row_header` names the first column. Each
/// row is cleaned of round-off relative to its own largest entry (rows may carry
/// different units).
fn named_matrix(
    title: &str,
    row_header: &str,
    rows: &[String],
    columns: &[String],
    m: &Mat<f64>,
    digits: usize,
) -> Result<Table> {
    let mut cols = vec![Column::new(row_header)];
    cols.extend(columns.iter().map(Column::new));
    let mut table = Table::new(cols)
        .title(title)
        .number_format(NumberFormat::significant(digits));
    let all = scale_of((0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)])));
    for (i, name) in rows.iter().enumerate().take(m.nrows()) {
        let scale = scale_of((0..m.ncols()).map(|j| m[(i, j)])).max(DISPLAY_ZERO * all);
        let mut row = vec![Cell::from(name.as_str())];
        row.extend((0..m.ncols()).map(|j| Cell::from(display(m[(i, j)], scale))));
        table.push_row(row)?;
    }
    Ok(table)
}

/// The operating-point force components: one row per component with its unit.
/// `reference` is a typical force magnitude of the actuator (e.g. the current gain
/// times the currents): entries below [`DISPLAY_ZERO`] times it print as 0.
///
/// # Errors
/// None in practice (row lengths are consistent by construction).
pub fn force_table(components: &[ForceComponent], force: &[f64], reference: f64) -> Result<Table> {
    let mut table = Table::new([
        Column::new("component"),
        Column::new("value"),
        Column::new("unit"),
    ])
    .title("Force on the rotor")
    .number_format(NumberFormat::significant(6));
    let scale = scale_of(force.iter().copied()).max(scale_of([reference]));
    for (c, f) in components.iter().zip(force) {
        table.push_row([
            Cell::from(c.name()),
            Cell::from(display(*f, scale)),
            Cell::from(force_unit(*c)),
        ])?;
    }
    Ok(table)
}

/// The current gain `K_i = df/dÎ`: rows are force components, columns control terms
/// (N/A; N m/A on moment rows).
///
/// # Errors
/// None in practice.
pub fn current_gain_table(
    components: &[ForceComponent],
    controls: &[String],
    gain: &Mat<f64>,
) -> Result<Table> {
    let rows: Vec<String> = components
        .iter()
        .map(|c| format!("{} [{}/A]", c.name(), force_unit(*c)))
        .collect();
    named_matrix(
        "Current gain K_i = df/dI (columns: control terms)",
        "force",
        &rows,
        controls,
        gain,
        6,
    )
}

/// The open-loop stiffness `K_x = -df/dq` (negative for the usual destabilizing
/// actuator): rows are force components, columns pose coordinates.
///
/// # Errors
/// None in practice.
pub fn stiffness_table(
    components: &[ForceComponent],
    coordinates: &[ForceComponent],
    stiffness: &Mat<f64>,
) -> Result<Table> {
    let rows: Vec<String> = components.iter().map(|c| c.name().to_string()).collect();
    let cols: Vec<String> = coordinates
        .iter()
        .map(|c| format!("{} [{}/{}]", c.coordinate_name(), "N", coordinate_unit(*c)))
        .collect();
    named_matrix(
        "Open-loop stiffness K_x = -df/dx (negative: destabilizing)",
        "force",
        &rows,
        &cols,
        stiffness,
        6,
    )
}

/// The incremental inductance matrix `L` (H), one row and column per coil.
///
/// # Errors
/// None in practice.
pub fn inductance_table(coils: &[String], inductance: &Mat<f64>) -> Result<Table> {
    named_matrix(
        "Inductance matrix L [H]",
        "coil",
        coils,
        coils,
        inductance,
        5,
    )
}

/// Air gaps at the operating point: length and flux density, and the bias flux
/// density (centred pose, bias current only) when known.
///
/// # Errors
/// None in practice.
pub fn gap_table(
    gaps: &[String],
    length: &[f64],
    flux_density: &[f64],
    bias_flux_density: Option<&[f64]>,
) -> Result<Table> {
    let mut columns = vec![
        Column::new("gap"),
        Column::new("length").unit("mm"),
        Column::new("B").unit("T"),
    ];
    if bias_flux_density.is_some() {
        columns.push(Column::new("bias B").unit("T"));
    }
    let mut table = Table::new(columns)
        .title("Air gaps")
        .number_format(NumberFormat::significant(5));
    for (k, name) in gaps.iter().enumerate() {
        let mut row = vec![
            Cell::from(name.as_str()),
            Cell::from(length.get(k).map_or(f64::NAN, |g| g * 1e3)),
            Cell::from(flux_density.get(k).copied().unwrap_or(f64::NAN)),
        ];
        if let Some(bias) = bias_flux_density {
            row.push(Cell::from(bias.get(k).copied().unwrap_or(f64::NAN)));
        }
        table.push_row(row)?;
    }
    Ok(table)
}

/// Force slew-rate limits per component (N/s per volt of supply): the exact bound
/// under the selection law and the book's least-squares bound (spec 2.11.2), and the
/// absolute limits for `supply_voltage` when given. `None` entries print as `-`.
///
/// # Errors
/// None in practice.
pub fn slew_rate_table(
    components: &[ForceComponent],
    exact: &[Option<f64>],
    least_squares: &[f64],
    supply_voltage: Option<f64>,
) -> Result<Table> {
    let mut columns = vec![
        Column::new("force"),
        Column::new("exact").unit("N/s/V"),
        Column::new("least squares").unit("N/s/V"),
    ];
    if supply_voltage.is_some() {
        columns.push(Column::new("exact at V_sup").unit("N/s"));
    }
    let title = match supply_voltage {
        Some(v) => format!("Force slew-rate limit, |V_i| <= V_sup = {v} V"),
        None => "Force slew-rate limit per volt of supply".to_string(),
    };
    let mut table = Table::new(columns)
        .title(title)
        .number_format(NumberFormat::significant(5));
    let opt = |v: Option<f64>| v.map_or(Cell::from("-"), Cell::from);
    for (k, c) in components.iter().enumerate() {
        let e = exact.get(k).copied().flatten();
        let mut row = vec![
            Cell::from(c.name()),
            opt(e),
            opt(least_squares.get(k).copied()),
        ];
        if let Some(v) = supply_voltage {
            row.push(opt(e.map(|e| e * v)));
        }
        table.push_row(row)?;
    }
    Ok(table)
}

/// A force map as an SVG figure: `fx` against `x` (one curve per sampled `y`) and
/// `fy` against `y` (one curve per sampled `x`); `map[i][j]` is the wrench at
/// `x = xs[i]`, `y = ys[j]` (m). At most `curves` curves per panel are drawn.
///
/// # Errors
/// As [`Figure::render_svg`].
pub fn force_map_svg(
    title: &str,
    xs: &[f64],
    ys: &[f64],
    map: &[Vec<Wrench>],
    curves: usize,
) -> Result<String> {
    let pick = |n: usize| -> Vec<usize> {
        let k = curves.clamp(1, n.max(1));
        if n == 0 {
            return Vec::new();
        }
        if k == 1 {
            return vec![n / 2];
        }
        let mut v: Vec<usize> = (0..k).map(|i| i * (n - 1) / (k - 1)).collect();
        v.dedup();
        v
    };
    let um = |v: f64| v * 1e6;
    let mut fx = Plot::new(
        "fx against x",
        Axis::linear("x").unit("um"),
        Axis::linear("fx").unit("N"),
    )
    .reference(ReferenceLine::horizontal(0.0));
    for j in pick(ys.len()) {
        let f: Vec<f64> = map.iter().map(|row| row[j].force[0]).collect();
        fx.push_series(Series::new(
            format!("y = {} um", NumberFormat::significant(4).format(um(ys[j]))),
            xs.iter().map(|&x| um(x)).collect::<Vec<_>>(),
            f,
        ));
    }
    let mut fy = Plot::new(
        "fy against y",
        Axis::linear("y").unit("um"),
        Axis::linear("fy").unit("N"),
    )
    .reference(ReferenceLine::horizontal(0.0));
    for i in pick(xs.len()) {
        let f: Vec<f64> = map[i].iter().map(|w| w.force[1]).collect();
        fy.push_series(Series::new(
            format!("x = {} um", NumberFormat::significant(4).format(um(xs[i]))),
            ys.iter().map(|&y| um(y)).collect::<Vec<_>>(),
            f,
        ));
    }
    Figure::new(title).panel(fx).panel(fy).render_svg()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stiffness_header_states_the_sign_convention() {
        let m = Mat::from_fn(1, 1, |_, _| -1.5e6);
        let t = stiffness_table(&[ForceComponent::Fx], &[ForceComponent::Fx], &m).unwrap();
        let text = t.to_text();
        assert!(text.contains("K_x = -df/dx"), "{text}");
        assert!(
            text.contains("-1.5e+06") || text.contains("-1500000"),
            "{text}"
        );
    }

    #[test]
    fn force_map_svg_has_two_panels() {
        let xs = [-1e-4, 0.0, 1e-4];
        let ys = [-1e-4, 1e-4];
        let map: Vec<Vec<Wrench>> = xs
            .iter()
            .map(|&x| {
                ys.iter()
                    .map(|&y| Wrench {
                        force: [x * 1e6, y * 1e6, 0.0],
                        moment: [0.0; 3],
                    })
                    .collect()
            })
            .collect();
        let svg = force_map_svg("map", &xs, &ys, &map, 5).unwrap();
        assert!(svg.contains("<svg") && svg.contains("fx against x"));
    }
}
