//! Renderings of `ambkit-levitation` results: the K matrices of eq. 54, the
//! equilibrium currents `I_o`, the matrices A and B (state order of eq. 30), the
//! open-loop modes, the LQR gain, the yaw sweep as a table and as an SVG of
//! currents versus yaw angle. Display only: every number is given.

use ambkit_levitation::{
    KMatrices, LinearModel, LqrDesign, OpenLoopAnalysis, STATE_NAMES, YawSweep,
};

use crate::error::Result;
use crate::number::NumberFormat;
use crate::plot::{Axis, Plot, ReferenceLine, Series};
use crate::table::{Cell, Column, Table};

/// Entries smaller than this fraction of a row's largest magnitude print as 0
/// (round-off of exact zeros). JSON output keeps them.
pub const DISPLAY_ZERO: f64 = crate::number::ROUND_OFF;

fn clean(v: f64, scale: f64) -> f64 {
    crate::number::round_off(v, scale, DISPLAY_ZERO)
}

fn scale_of<'a>(values: impl IntoIterator<Item = &'a f64>) -> f64 {
    crate::number::scale_of(values.into_iter().copied())
}

/// A matrix given by rows, with named rows and columns; each row is cleaned of
/// round-off relative to its own largest entry.
fn named_rows(
    title: &str,
    row_header: &str,
    row_names: &[String],
    column_names: &[String],
    rows: &[Vec<f64>],
    digits: usize,
) -> Result<Table> {
    let mut cols = vec![Column::new(row_header)];
    cols.extend(column_names.iter().map(Column::new));
    let mut table = Table::new(cols)
        .title(title)
        .number_format(NumberFormat::significant(digits));
    let all = scale_of(rows.iter().flatten());
    for (name, row) in row_names.iter().zip(rows) {
        let scale = scale_of(row).max(DISPLAY_ZERO * all);
        let mut cells = vec![Cell::from(name.as_str())];
        cells.extend(row.iter().map(|&v| Cell::from(clean(v, scale))));
        table.push_row(cells)?;
    }
    Ok(table)
}

fn state_names() -> Vec<String> {
    STATE_NAMES.iter().map(|s| s.to_string()).collect()
}

/// The K matrices of eq. 54 per coil: fields (T/A), gradients (T/(m A)) and the
/// second-order gradient `B_(xy)z` (T/(m^2 A)) at the core centroid.
///
/// # Errors
/// None in practice (row lengths are consistent by construction).
pub fn k_table(k: &KMatrices, coil_names: &[String]) -> Result<Table> {
    let mut table = Table::new([
        Column::new("coil"),
        Column::new("B_x").unit("T/A"),
        Column::new("B_y").unit("T/A"),
        Column::new("B_xz").unit("T/(m A)"),
        Column::new("B_yz").unit("T/(m A)"),
        Column::new("B_zz").unit("T/(m A)"),
        Column::new("B_(xy)z").unit("T/(m^2 A)"),
    ])
    .title("K matrices per coil (eq. 54), at the core centroid")
    .number_format(NumberFormat::significant(6));
    let cols = [&k.bx, &k.by, &k.bxz, &k.byz, &k.bzz, &k.bxyz];
    let scales = cols.map(|c| scale_of(c.iter()));
    for (n, name) in coil_names.iter().enumerate() {
        let mut row = vec![Cell::from(name.as_str())];
        for (c, s) in cols.iter().zip(scales) {
            row.push(Cell::from(c.get(n).map(|&v| clean(v, s))));
        }
        table.push_row(row)?;
    }
    Ok(table)
}

/// Equilibrium currents `I_o` with their limits and utilization.
///
/// # Errors
/// None in practice.
pub fn currents_table(
    title: &str,
    coil_names: &[String],
    currents: &[f64],
    limits: &[f64],
) -> Result<Table> {
    let mut table = Table::new([
        Column::new("coil"),
        Column::new("I_o").unit("A"),
        Column::new("limit").unit("A"),
        Column::new("|I_o| / limit"),
    ])
    .title(title)
    .number_format(NumberFormat::significant(6));
    let scale = scale_of(currents);
    for ((name, &i), &l) in coil_names.iter().zip(currents).zip(limits) {
        table.push_row([
            Cell::from(name.as_str()),
            Cell::from(clean(i, scale)),
            Cell::from(l),
            Cell::from(i.abs() / l),
        ])?;
    }
    Ok(table)
}

/// The 12 x 12 matrix A (eq. 39 with W2, eq. 40), rows and columns named by
/// the states of eq. 30.
///
/// # Errors
/// None in practice.
pub fn a_table(model: &LinearModel) -> Result<Table> {
    let names = state_names();
    named_rows(
        "A (state order of eq. 30)",
        "d/dt",
        &names,
        &names,
        &model.a,
        5,
    )
}

/// The 12 x m input matrix B (eq. 48), columns named by the coils.
///
/// # Errors
/// None in practice.
pub fn b_table(model: &LinearModel) -> Result<Table> {
    named_rows(
        "B (eq. 48), per ampere of each coil",
        "d/dt",
        &state_names(),
        &model.coil_names,
        &model.b,
        5,
    )
}

/// The open-loop modes with the pose coordinate each moves most.
///
/// # Errors
/// None in practice.
pub fn open_loop_table(analysis: &OpenLoopAnalysis) -> Result<Table> {
    let mut table = Table::new([
        Column::new("real").unit("1/s"),
        Column::new("imaginary").unit("rad/s"),
        Column::new("dominant axis"),
        Column::new("stability"),
    ])
    .title("Open-loop eigenvalues")
    .number_format(NumberFormat::significant(6));
    // Parts below EIGEN_ROUND_OFF of the largest eigenvalue are the solver's
    // round-off (e.g. +-4.6e-7 next to 1e2): shown as 0.
    let scale = crate::number::scale_of(analysis.modes.iter().map(|m| m.re.hypot(m.im)));
    let tidy = |v: f64| crate::number::round_off(v, scale, crate::number::EIGEN_ROUND_OFF);
    for m in &analysis.modes {
        table.push_row([
            Cell::from(tidy(m.re)),
            Cell::from(tidy(m.im)),
            Cell::from(m.axis.as_str()),
            Cell::from(m.stability.label()),
        ])?;
    }
    Ok(table)
}

/// The LQR gain `K` (m x 12) of `dI = -K dX`, rows per coil.
///
/// # Errors
/// None in practice.
pub fn gain_table(design: &LqrDesign, coil_names: &[String]) -> Result<Table> {
    named_rows(
        "LQR gain K (dI = -K dX; A per state unit)",
        "coil",
        coil_names,
        &state_names(),
        &design.gain,
        4,
    )
}

/// Closed-loop eigenvalues.
///
/// # Errors
/// None in practice.
pub fn closed_loop_table(design: &LqrDesign) -> Result<Table> {
    let mut table = Table::new([
        Column::new("real").unit("1/s"),
        Column::new("imaginary").unit("rad/s"),
    ])
    .title("Closed-loop eigenvalues (LQR)")
    .number_format(NumberFormat::significant(6));
    let scale = crate::number::scale_of(design.closed_loop.iter().map(|&(re, im)| re.hypot(im)));
    let tidy = |v: f64| crate::number::round_off(v, scale, crate::number::EIGEN_ROUND_OFF);
    for &(re, im) in &design.closed_loop {
        table.push_row([Cell::from(tidy(re)), Cell::from(tidy(im))])?;
    }
    Ok(table)
}

/// The yaw sweep every `every` points (and at the worst angle): angle, the
/// largest utilization, the exact yaw torque at the eq.-60 currents and the
/// torque of the array with the currents frozen at their 0-degree values.
///
/// # Errors
/// None in practice.
pub fn yaw_table(sweep: &YawSweep, every: usize) -> Result<Table> {
    let mut cols = vec![Column::new("yaw").unit("deg")];
    cols.extend(
        sweep
            .coil_names
            .iter()
            .map(|n| Column::new(n.as_str()).unit("A")),
    );
    cols.push(Column::new("max |I|/limit"));
    cols.push(Column::new("T_z exact").unit("N m"));
    cols.push(Column::new("T_z frozen I").unit("N m"));
    let mut table = Table::new(cols)
        .title("Equilibrium currents versus yaw (eq. 60)")
        .number_format(NumberFormat::significant(5));
    let step = every.max(1);
    for (i, p) in sweep.points.iter().enumerate() {
        if i % step != 0 && i != sweep.worst {
            continue;
        }
        let mut row = vec![Cell::from(p.angle.to_degrees())];
        row.extend(p.currents.iter().map(|&c| Cell::from(c)));
        row.push(Cell::from(p.utilization));
        row.push(Cell::from(p.exact_torque_z));
        row.push(Cell::from(p.frozen_torque_z));
        table.push_row(row)?;
    }
    Ok(table)
}

/// SVG of every coil's equilibrium current versus yaw angle (0..360 deg), with
/// the `+-` current limits as dashed lines (always in view).
///
/// Coils whose currents coincide at every angle (within 1e-9 of the largest
/// current) share one line and one legend entry naming them all, so identical
/// curves do not hide one another; a sweep in which no current changes says so
/// in the title.
///
/// # Errors
/// When the plot cannot be rendered (no points).
pub fn yaw_currents_svg(title: &str, sweep: &YawSweep) -> Result<String> {
    let angles: Vec<f64> = sweep.points.iter().map(|p| p.angle.to_degrees()).collect();
    let curves: Vec<Vec<f64>> = (0..sweep.coil_names.len())
        .map(|n| {
            sweep
                .points
                .iter()
                .map(|p| p.currents.get(n).copied().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    let largest = curves
        .iter()
        .flatten()
        .filter(|v| v.is_finite())
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let tolerance = 1e-9 * largest.max(f64::MIN_POSITIVE);
    let same = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= tolerance || (x.is_nan() && y.is_nan()))
    };
    // Groups of coils with the same current curve, in coil order.
    let mut groups: Vec<(Vec<&str>, &[f64])> = Vec::new();
    for (name, curve) in sweep.coil_names.iter().zip(&curves) {
        match groups.iter_mut().find(|(_, c)| same(c, curve)) {
            Some((names, _)) => names.push(name.as_str()),
            None => groups.push((vec![name.as_str()], curve)),
        }
    }
    let constant = curves.iter().all(|c| {
        let finite: Vec<f64> = c.iter().copied().filter(|v| v.is_finite()).collect();
        finite.windows(2).all(|w| (w[0] - w[1]).abs() <= tolerance)
    });
    let title = if constant && !angles.is_empty() {
        format!("{title} (currents constant over yaw)")
    } else {
        title.to_string()
    };
    let mut plot = Plot::new(
        title,
        Axis::linear("yaw angle").unit("deg").tick_step(45.0),
        Axis::linear("equilibrium current").unit("A"),
    );
    for (names, curve) in &groups {
        let label = if names.len() > 1 {
            format!("{} (equal)", names.join(", "))
        } else {
            names.join("")
        };
        plot.push_series(Series::new(label, angles.clone(), curve.to_vec()));
    }
    let mut limits: Vec<f64> = sweep.current_limits.clone();
    limits.sort_by(f64::total_cmp);
    limits.dedup();
    for l in limits {
        let text = NumberFormat::significant(4).format(l);
        plot = plot
            .reference(
                ReferenceLine::horizontal(l)
                    .label(format!("+{text} A limit"))
                    .keep_visible(),
            )
            .reference(
                ReferenceLine::horizontal(-l)
                    .label(format!("-{text} A limit"))
                    .keep_visible(),
            );
    }
    plot.render_svg()
}
