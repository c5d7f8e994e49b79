//! Renderings of `ambkit-rotor` results (spec chapter 8): natural-frequency tables and
//! mode-shape plots, the poles and zeros table of spec Tables 8.1/8.2 with its
//! interlacing violations, Campbell diagrams, and sensitivity tables and plots with
//! the ISO 14839-3 zone. Built from the generic renderers of this crate; no arithmetic
//! beyond unit conversion for display.

use std::f64::consts::PI;

use ambkit_rotor::{
    AxisSensitivity, Campbell, IsoZone, PoleZeroKind, PoleZeroTable, StabilityBoundary, Whirl,
};

use crate::error::Result;
use crate::number::NumberFormat;
use crate::plot::{Axis, Color, Marker, Plot, ReferenceLine, Series};
use crate::table::{Cell, Column, Table};

/// rad/s to rpm.
const RPM: f64 = 60.0 / (2.0 * PI);

/// Natural frequencies as a table: mode number (1-based), Hz and cpm.
///
/// # Errors
/// None in practice (rows match the columns by construction).
pub fn modes_table(title: &str, hz: &[f64]) -> Result<Table> {
    let mut table = Table::new([
        Column::new("mode"),
        Column::new("frequency").unit("Hz"),
        Column::new("frequency").unit("cpm"),
    ])
    .title(title)
    .number_format(NumberFormat::significant(6));
    for (i, f) in hz.iter().enumerate() {
        table.push_row([Cell::from(i + 1), Cell::from(*f), Cell::from(60.0 * f)])?;
    }
    Ok(table)
}

/// What sits at a station along the rotor, for [`mode_shapes_svg`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StationKind {
    /// A pin, clamp or bearing support.
    Support,
    /// A displacement sensor.
    Sensor,
    /// An actuator (magnetic bearing).
    Actuator,
}

impl StationKind {
    /// The legend name of the kind.
    pub fn label(self) -> &'static str {
        match self {
            StationKind::Support => "support (pin, bearing)",
            StationKind::Sensor => "sensor",
            StationKind::Actuator => "actuator",
        }
    }
}

/// A named station along the rotor: a support, sensor or actuator at an axial
/// position (m, from node 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    /// What is there.
    pub kind: StationKind,
    /// Its name, written at the top of its line (empty for none).
    pub name: String,
    /// Axial position, m.
    pub position: f64,
}

/// The normalized displacement at which stations are marked: below every mode
/// shape (each lies in -1..=1).
const STATION_ROW: f64 = -1.18;

/// Mode shapes along the rotor (SVG): one line per mode, `shapes[k][node]` over the
/// node positions `nodes_m` (m, shown in mm), labelled with `hz[k]`, and the
/// `stations` (supports, sensors, actuators) marked by a dotted vertical line with
/// their name and a symbol per kind in a row below the shapes.
///
/// # Errors
/// As [`Plot::render_svg`].
pub fn mode_shapes_svg(
    title: &str,
    nodes_m: &[f64],
    shapes: &[Vec<f64>],
    hz: &[f64],
    stations: &[Station],
) -> Result<String> {
    let x: Vec<f64> = nodes_m.iter().map(|z| 1e3 * z).collect();
    let mut y_axis = Axis::linear("normalized displacement");
    if !stations.is_empty() {
        y_axis = y_axis.range(-1.3, 1.1);
    }
    let mut plot = Plot::new(title, Axis::linear("axial position").unit("mm"), y_axis)
        .reference(ReferenceLine::horizontal(0.0));
    for (k, (shape, f)) in shapes.iter().zip(hz).enumerate() {
        plot.push_series(Series::new(
            format!(
                "mode {} ({} Hz)",
                k + 1,
                NumberFormat::significant(4).format(*f)
            ),
            x.clone(),
            shape.clone(),
        ));
    }
    for station in stations {
        let mut line = ReferenceLine::vertical(1e3 * station.position);
        if !station.name.is_empty() {
            line = line.label(station.name.clone());
        }
        plot = plot.reference(line);
    }
    for (kind, marker, color) in [
        (
            StationKind::Support,
            Marker::Triangle,
            Color::rgb(0x33, 0x33, 0x33),
        ),
        (
            StationKind::Sensor,
            Marker::Square,
            Color::rgb(0x00, 0x9E, 0x73),
        ),
        (
            StationKind::Actuator,
            Marker::Circle,
            Color::rgb(0xD5, 0x5E, 0x00),
        ),
    ] {
        let at: Vec<f64> = stations
            .iter()
            .filter(|s| s.kind == kind)
            .map(|s| 1e3 * s.position)
            .collect();
        if !at.is_empty() {
            let row = vec![STATION_ROW; at.len()];
            plot.push_series(
                Series::new(kind.label(), at, row)
                    .without_line()
                    .marker(marker)
                    .color(color),
            );
        }
    }
    plot.render_svg()
}

/// The poles and zeros table in the layout of spec Tables 8.1/8.2: frequency (Hz),
/// damping (%), and a check mark in the pole or the zero column; one row per real
/// root or complex pair, by frequency.
///
/// # Errors
/// None in practice.
pub fn pole_zero_table(title: &str, table: &PoleZeroTable) -> Result<Table> {
    let mut out = Table::new([
        Column::new("frequency").unit("Hz"),
        Column::new("damping").unit("%"),
        Column::new("pole"),
        Column::new("zero"),
    ])
    .title(title)
    .number_format(NumberFormat::significant(5));
    for row in &table.rows {
        let (pole, zero) = match row.kind {
            PoleZeroKind::Pole => ("\u{2713}", ""),
            PoleZeroKind::Zero => ("", "\u{2713}"),
        };
        out.push_row([
            Cell::from(row.hz),
            row.damping_percent
                .map_or(Cell::from("undefined"), Cell::from),
            Cell::from(pole),
            Cell::from(zero),
        ])?;
    }
    Ok(out)
}

/// One paragraph on the interlacing check (spec 8.14.2-8.14.3): the modes whose
/// actuator and sensor displacements have opposite signs, or that there are none.
pub fn interlacing_text(table: &PoleZeroTable) -> String {
    if table.violations.is_empty() {
        return "Poles and zeros interlace: every modal residue phi(sensor) phi(actuator) is positive (collocated behaviour).".to_string();
    }
    let list: Vec<String> = table
        .violations
        .iter()
        .map(|v| {
            format!(
                "mode {} ({} Hz)",
                v.mode,
                NumberFormat::significant(5).format(v.hz)
            )
        })
        .collect();
    format!(
        "Interlacing violations: {} (a node between actuator and sensor: negative modal residue, a non-collocated pole/zero pair).",
        list.join(", ")
    )
}

/// The whirl label of a mode.
pub fn whirl_label(whirl: Whirl) -> &'static str {
    match whirl {
        Whirl::Forward => "forward",
        Whirl::Backward => "backward",
        Whirl::Mixed => "mixed",
        Whirl::Planar => "planar",
    }
}

/// A Campbell diagram (SVG): whirl frequency (Hz) of every tracked mode against spin
/// speed (rpm), forward whirl with triangles, backward with squares (labelled by the
/// whirl at the highest speed), and the synchronous 1x line.
///
/// # Errors
/// As [`Plot::render_svg`].
pub fn campbell_svg(title: &str, campbell: &Campbell) -> Result<String> {
    let rpm: Vec<f64> = campbell.speeds.iter().map(|s| s * RPM).collect();
    let mut plot = Plot::new(
        title,
        Axis::linear("speed").unit("rpm"),
        Axis::linear("whirl frequency").unit("Hz"),
    );
    for (k, wd) in campbell.wd.iter().enumerate() {
        let whirl = campbell.whirl[k].last().copied().unwrap_or(Whirl::Planar);
        let hz: Vec<f64> = wd.iter().map(|w| w / (2.0 * PI)).collect();
        let marker = match whirl {
            Whirl::Forward => Marker::Triangle,
            Whirl::Backward => Marker::Square,
            _ => Marker::Circle,
        };
        plot.push_series(
            Series::new(
                format!("mode {} ({})", k + 1, whirl_label(whirl)),
                rpm.clone(),
                hz,
            )
            .marker(marker),
        );
    }
    if let (Some(lo), Some(hi)) = (rpm.first(), rpm.last()) {
        plot.push_series(
            Series::new("1x", vec![*lo, *hi], vec![lo / 60.0, hi / 60.0])
                .color(Color::rgb(0x80, 0x80, 0x80)),
        );
    }
    plot.render_svg()
}

/// A Campbell diagram as a table: one row per speed, whirl frequency (Hz) and whirl
/// (F forward, B backward, M mixed, P planar) of every tracked mode.
///
/// # Errors
/// None in practice.
pub fn campbell_table(campbell: &Campbell) -> Result<Table> {
    let mut columns = vec![Column::new("speed").unit("rpm")];
    for k in 0..campbell.wd.len() {
        columns.push(Column::new(format!("mode {}", k + 1)).unit("Hz"));
        columns.push(Column::new("whirl"));
    }
    let mut table = Table::new(columns)
        .title("Campbell diagram (modes tracked by MAC; F forward, B backward, M mixed, P planar)")
        .number_format(NumberFormat::significant(5));
    for (i, s) in campbell.speeds.iter().enumerate() {
        let mut row = vec![Cell::from(s * RPM)];
        for k in 0..campbell.wd.len() {
            row.push(Cell::from(campbell.wd[k][i] / (2.0 * PI)));
            let w = campbell.whirl[k][i];
            row.push(Cell::from(whirl_label(w)[..1].to_uppercase()));
        }
        table.push_row(row)?;
    }
    Ok(table)
}

/// The ISO 14839-3 zone as a letter.
pub fn zone_label(zone: IsoZone) -> &'static str {
    match zone {
        IsoZone::A => "A",
        IsoZone::B => "B",
        IsoZone::C => "C",
        IsoZone::D => "D",
    }
}

/// Sensitivity peaks per AMB axis (other loops closed): peak, in dB, its frequency and
/// the ISO 14839-3 zone.
///
/// # Errors
/// None in practice.
pub fn sensitivity_table(axes: &[AxisSensitivity]) -> Result<Table> {
    let mut table = Table::new([
        Column::new("axis"),
        Column::new("peak |S|"),
        Column::new("peak").unit("dB"),
        Column::new("at").unit("Hz"),
        Column::new("ISO 14839-3 zone"),
    ])
    .title("Sensitivity per AMB axis, the other loops closed (ISO 14839-3: A < 3, B < 4, C < 5, D)")
    .number_format(NumberFormat::significant(4));
    for a in axes {
        table.push_row([
            Cell::from(a.axis.as_str()),
            Cell::from(a.peak),
            Cell::from(20.0 * a.peak.log10()),
            Cell::from(a.peak_hz),
            Cell::from(zone_label(a.zone)),
        ])?;
    }
    Ok(table)
}

/// Sensitivity magnitudes (SVG): `curves` of `(axis, |S| in dB)` over `frequency_hz`,
/// with the zone limits 9.5 dB (A/B), 12 dB (B/C) and 14 dB (C/D) as labelled dashed
/// lines, always in view (the y range is widened to them).
///
/// # Errors
/// As [`Plot::render_svg`].
pub fn sensitivity_svg(
    title: &str,
    frequency_hz: &[f64],
    curves: &[(String, Vec<f64>)],
) -> Result<String> {
    let mut plot = Plot::new(
        title,
        Axis::log10("frequency").unit("Hz"),
        Axis::linear("|S|").unit("dB"),
    );
    for (limit, label) in [
        (3.0_f64, "zone A/B: |S| = 3 (9.5 dB)"),
        (4.0, "B/C: 4 (12 dB)"),
        (5.0, "C/D: 5 (14 dB)"),
    ] {
        plot = plot.reference(
            ReferenceLine::horizontal(20.0 * limit.log10())
                .label(label)
                .keep_visible(),
        );
    }
    for (name, db) in curves {
        plot.push_series(Series::new(name.clone(), frequency_hz.to_vec(), db.clone()));
    }
    plot.render_svg()
}

/// A swept quantity against a parameter (SVG): one line per curve, e.g. the real parts
/// of eigenvalues versus the added pole frequency (spec fig 8.19) or natural
/// frequencies versus support stiffness (spec fig 8.15).
///
/// # Errors
/// As [`Plot::render_svg`].
pub fn sweep_svg(
    title: &str,
    x: Axis,
    y: Axis,
    parameter: &[f64],
    curves: &[(String, Vec<f64>)],
) -> Result<String> {
    let mut plot = Plot::new(title, x, y);
    for (name, values) in curves {
        plot.push_series(Series::new(
            name.clone(),
            parameter.to_vec(),
            values.clone(),
        ));
    }
    plot.render_svg()
}

/// The bandwidth sweep (SVG, spec fig 8.19): the real parts of the leading closed-loop
/// roots (`curves`) against the roll-off pole frequency `poles_hz` (log axis), the
/// stability limit `Re = 0`, and each stability boundary marked by a dashed vertical
/// line with its frequency and a marker on `Re = 0`.
///
/// # Errors
/// As [`Plot::render_svg`].
pub fn bandwidth_sweep_svg(
    title: &str,
    poles_hz: &[f64],
    curves: &[(String, Vec<f64>)],
    boundaries: &[StabilityBoundary],
) -> Result<String> {
    let mut plot = Plot::new(
        title,
        Axis::log10("roll-off pole").unit("Hz"),
        Axis::linear("real part").unit("1/s"),
    )
    .reference(
        ReferenceLine::horizontal(0.0)
            .label("Re = 0")
            .keep_visible(),
    );
    for (name, values) in curves {
        plot.push_series(Series::new(name.clone(), poles_hz.to_vec(), values.clone()));
    }
    for b in boundaries {
        plot = plot.reference(ReferenceLine::vertical(b.pole_hz).label(format!(
            "boundary {} Hz",
            NumberFormat::significant(4)
                .fixed_exponents(-3, 7)
                .format(b.pole_hz)
        )));
    }
    for (stable_above, name) in [
        (true, "stability boundary (stable above)"),
        (false, "stability boundary (unstable above)"),
    ] {
        let at: Vec<f64> = boundaries
            .iter()
            .filter(|b| b.stable_above == stable_above)
            .map(|b| b.pole_hz)
            .collect();
        if !at.is_empty() {
            let zeros = vec![0.0; at.len()];
            plot.push_series(
                Series::new(name, at, zeros)
                    .without_line()
                    .marker(if stable_above {
                        Marker::Circle
                    } else {
                        Marker::Cross
                    })
                    .color(Color::rgb(0, 0, 0)),
            );
        }
    }
    plot.render_svg()
}

/// A sweep as a table: the parameter column, then one column per curve (in `unit`).
/// A value a curve does not have at a point (its vector is shorter, or the value is
/// NaN or infinite: a root that point does not have) is left empty, never printed
/// as `NaN`.
///
/// # Errors
/// None in practice.
pub fn sweep_table(
    title: &str,
    parameter_column: Column,
    parameter: &[f64],
    curves: &[(String, Vec<f64>)],
    unit: &str,
) -> Result<Table> {
    let mut columns = vec![parameter_column];
    columns.extend(
        curves
            .iter()
            .map(|(n, _)| Column::new(n.clone()).unit(unit)),
    );
    let mut table = Table::new(columns)
        .title(title)
        .number_format(NumberFormat::significant(5));
    for (i, p) in parameter.iter().enumerate() {
        let mut row = vec![Cell::from(*p)];
        row.extend(
            curves
                .iter()
                .map(|(_, v)| Cell::from(v.get(i).copied().filter(|x| x.is_finite()))),
        );
        table.push_row(row)?;
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, reason = "tests fail loudly by design")]

    use super::*;
    use ambkit_rotor::{InterlacingViolation, PoleZeroRow};

    fn table() -> PoleZeroTable {
        let row = |hz: f64, kind| PoleZeroRow {
            hz,
            damping_percent: Some(0.5),
            kind,
            re: -0.005 * 2.0 * PI * hz,
            im: 2.0 * PI * hz,
        };
        PoleZeroTable {
            rows: vec![
                row(309.5, PoleZeroKind::Pole),
                row(318.3, PoleZeroKind::Zero),
            ],
            residues: vec![-1.0],
            violations: vec![InterlacingViolation {
                mode: 2,
                hz: 309.5,
                residue: -1.0,
            }],
        }
    }

    /// The Table 8.1 layout: a check mark in the pole or the zero column.
    #[test]
    fn pole_zero_table_marks_poles_and_zeros() {
        let text = pole_zero_table("t", &table()).unwrap().to_text();
        let lines: Vec<&str> = text.lines().collect();
        assert!(
            lines[1].contains("pole") && lines[1].contains("zero"),
            "{text}"
        );
        assert!(lines[3].contains("309.5") && lines[3].contains('\u{2713}'));
        assert!(interlacing_text(&table()).contains("mode 2 (309.5 Hz)"));
    }

    #[test]
    fn sweep_table_leaves_missing_values_empty() {
        let curves = vec![
            ("a".to_string(), vec![1.0, 2.0]),
            ("b".to_string(), vec![3.0]),
            ("c".to_string(), vec![f64::NAN, f64::INFINITY]),
        ];
        let t = sweep_table("s", Column::new("k"), &[10.0, 20.0], &curves, "Hz").unwrap();
        assert_eq!(t.rows().len(), 2);
        assert_eq!(t.rows()[1][2], Cell::Empty);
        assert_eq!(t.rows()[0][3], Cell::Empty);
        assert_eq!(t.rows()[1][3], Cell::Empty);
        assert!(!t.to_text().contains("NaN") && !t.to_text().contains("inf"));
        assert_eq!(zone_label(IsoZone::C), "C");
        assert_eq!(whirl_label(Whirl::Backward), "backward");
    }
}
