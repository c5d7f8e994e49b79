//! Renderings of the nonlinear LGMSS simulation (`ambkit-levitation`'s
//! [`SimulationResult`]): the summary table, the time-series CSV and an SVG
//! figure of position error, attitude error and coil currents versus time.
//! Display only: every number is given.

use ambkit_levitation::SimulationResult;

use crate::csv::CsvWriter;
use crate::error::Result;
use crate::number::NumberFormat;
use crate::plot::{Axis, Figure, Plot, ReferenceLine, Series};
use crate::table::{Cell, Column, Table};

/// Most points drawn per series; longer runs are thinned evenly.
pub const MAX_PLOT_POINTS: usize = 2000;

/// The summary metrics as a two-column table (quantity, value with unit).
pub fn summary_table(result: &SimulationResult) -> Result<Table> {
    let m = &result.metrics;
    let mut t = Table::new([
        Column::new("quantity"),
        Column::new("value"),
        Column::new("unit"),
    ])
    .title(format!("Simulation '{}': summary", result.scenario))
    .number_format(NumberFormat::significant(6));
    let duration = result.samples.last().map_or(0.0, |s| s.time);
    let rows: Vec<(&str, Cell, &str)> = vec![
        ("duration", Cell::from(duration), "s"),
        (
            "max position error",
            Cell::from(1e3 * m.max_position_error),
            "mm",
        ),
        (
            "max attitude error",
            Cell::from(m.max_attitude_error.to_degrees()),
            "deg",
        ),
        ("max |I|/limit", Cell::from(m.max_current_ratio), ""),
        (
            "saturated",
            Cell::from(if m.saturated { "yes" } else { "no" }),
            "",
        ),
        (
            "final position error",
            Cell::from(1e3 * m.final_position_error),
            "mm",
        ),
        (
            "final attitude error",
            Cell::from(m.final_attitude_error.to_degrees()),
            "deg",
        ),
        (
            "settled",
            Cell::from(if m.settled { "yes" } else { "no" }),
            "",
        ),
        (
            "settling time",
            match m.settling_time {
                Some(ts) => Cell::from(ts),
                None => Cell::from("-"),
            },
            "s",
        ),
        (
            "settling band, position (fraction of the peak deviation)",
            Cell::from(1e3 * m.settle_band_position),
            "mm",
        ),
        (
            "settling band, attitude",
            Cell::from(m.settle_band_angle.to_degrees()),
            "deg",
        ),
        ("settling band fraction", Cell::from(m.settle_fraction), ""),
        ("steps", Cell::from(result.stats.steps as i64), ""),
        (
            "rejected steps",
            Cell::from(result.stats.rejected as i64),
            "",
        ),
        (
            "evaluations",
            Cell::from(result.stats.evaluations as i64),
            "",
        ),
    ];
    for (name, value, unit) in rows {
        t.push_row([Cell::from(name), value, Cell::from(unit)])?;
    }
    Ok(t)
}

/// The header of [`trajectory_csv`] for the given coil names.
pub fn csv_header(coil_names: &[String]) -> Vec<String> {
    let mut h: Vec<String> = [
        "time (s)",
        "x (m)",
        "y (m)",
        "z (m)",
        "v_x (m/s)",
        "v_y (m/s)",
        "v_z (m/s)",
        "q0",
        "q1",
        "q2",
        "q3",
        "Omega_x (rad/s)",
        "Omega_y (rad/s)",
        "Omega_z (rad/s)",
        "theta_x (deg)",
        "theta_y (deg)",
        "theta_z (deg)",
        "commanded yaw (deg)",
        "roll error (deg)",
        "pitch error (deg)",
        "yaw error (deg)",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    h.extend(coil_names.iter().map(|n| format!("I[{n}] (A)")));
    h.extend(
        [
            "T_x (N m)",
            "T_y (N m)",
            "T_z (N m)",
            "F_x (N)",
            "F_y (N)",
            "F_z (N)",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    h
}

/// Every sample as CSV: time, the 13 states (position, velocity, quaternion,
/// body rate), the 3-2-1 Euler angles, the commanded yaw, the attitude error,
/// the currents and the magnetic wrench (body axes).
pub fn trajectory_csv(result: &SimulationResult) -> Result<String> {
    let header = csv_header(&result.coil_names);
    let s = &result.samples;
    let mut w = CsvWriter::new();
    let mut col = 0;
    let mut push = |w: &mut CsvWriter, values: Vec<f64>| {
        w.numbers(header[col].clone(), values);
        col += 1;
    };
    push(&mut w, s.iter().map(|x| x.time).collect());
    for i in 0..13 {
        push(&mut w, s.iter().map(|x| x.state[i]).collect());
    }
    for i in 0..3 {
        push(&mut w, s.iter().map(|x| x.angles[i].to_degrees()).collect());
    }
    push(
        &mut w,
        s.iter().map(|x| x.commanded_yaw.to_degrees()).collect(),
    );
    for i in 0..3 {
        push(
            &mut w,
            s.iter().map(|x| x.attitude_error[i].to_degrees()).collect(),
        );
    }
    for n in 0..result.coil_names.len() {
        push(
            &mut w,
            s.iter()
                .map(|x| x.currents.get(n).copied().unwrap_or(f64::NAN))
                .collect(),
        );
    }
    for i in 0..6 {
        push(&mut w, s.iter().map(|x| x.wrench.to_array()[i]).collect());
    }
    w.render()
}

/// Position error (mm), attitude error (deg) and currents (A, with the
/// limits) versus time, stacked over a shared time axis.
pub fn trajectory_svg(title: &str, result: &SimulationResult) -> Result<String> {
    let stride = result.samples.len().div_ceil(MAX_PLOT_POINTS).max(1);
    let picked: Vec<_> = result.samples.iter().step_by(stride).collect();
    let t: Vec<f64> = picked.iter().map(|s| s.time).collect();
    let time = || Axis::linear("time").unit("s");
    let mut pos = Plot::new(
        "Position of the centroid",
        time(),
        Axis::linear("position").unit("mm"),
    );
    for (i, name) in ["x", "y", "z"].iter().enumerate() {
        pos.push_series(Series::new(
            *name,
            t.clone(),
            picked.iter().map(|s| 1e3 * s.state[i]).collect::<Vec<_>>(),
        ));
    }
    let mut att = Plot::new(
        "Attitude error (3-2-1 angles from the commanded attitude)",
        time(),
        Axis::linear("angle").unit("deg"),
    );
    for (i, name) in ["roll", "pitch", "yaw"].iter().enumerate() {
        att.push_series(Series::new(
            *name,
            t.clone(),
            picked
                .iter()
                .map(|s| s.attitude_error[i].to_degrees())
                .collect::<Vec<_>>(),
        ));
    }
    let mut cur = Plot::new("Coil currents", time(), Axis::linear("current").unit("A"));
    for (n, name) in result.coil_names.iter().enumerate() {
        cur.push_series(Series::new(
            name.as_str(),
            t.clone(),
            picked
                .iter()
                .map(|s| s.currents.get(n).copied().unwrap_or(f64::NAN))
                .collect::<Vec<_>>(),
        ));
    }
    let mut limits = result.current_limits.clone();
    limits.sort_by(f64::total_cmp);
    limits.dedup();
    for l in limits {
        cur = cur
            .reference(ReferenceLine::horizontal(l).label(format!("+{l} A limit")))
            .reference(ReferenceLine::horizontal(-l).label(format!("-{l} A limit")));
    }
    Figure::new(title)
        .panel(pos)
        .panel(att)
        .panel(cur)
        .share_x()
        .render_svg()
}
