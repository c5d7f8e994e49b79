//! `ambkit rotor <verb>`: rotor-only analyses of a rotor model file (natural frequencies
//! and mode shapes, critical speed map, Campbell diagram), plus what the rotor and
//! system commands share: loading, the speed and range arguments, the report section.

pub mod campbell;
pub mod csmap;
pub mod modes;

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use ambkit_model::units::{Dimension, parse_quantity};
use ambkit_model::{RotorModel, load_rotor_model};
use ambkit_rotor::Plane;
use clap::{Args, Subcommand};

use crate::args::CommonArgs;
use crate::error::CliError;
use crate::quantity::Bare;

/// `ambkit rotor <verb>`.
#[derive(Debug, Subcommand)]
pub enum RotorCommand {
    /// Undamped planar natural frequencies and mode shapes of the rotor on its passive
    /// supports and constraints (spec 8.12), without the AMB loop.
    Modes(ModesArgs),
    /// Critical speed map: undamped natural frequencies versus an isotropic support
    /// stiffness at the bearings (spec fig 8.15).
    Csmap(CsmapArgs),
    /// Campbell diagram of the rotor on its passive supports (AMB loop open): damped
    /// whirl frequencies versus speed, tracked by MAC and labelled forward or backward
    /// whirl (spec 8.1.2).
    Campbell(CampbellArgs),
}

/// `ambkit rotor csmap`.
#[derive(Debug, Args)]
pub struct CsmapArgs {
    /// Rotor model file (TOML) with [[rotor.shaft]] tables.
    pub file: PathBuf,
    /// Stiffness range "a..b" or "a..b:n" (log-spaced, default 41 points); bare
    /// numbers are N/m. The springs act at the actuators (or the spring supports).
    #[arg(long, default_value = "1e5..1e9")]
    pub stiffness: String,
    /// Number of modes.
    #[arg(long, default_value_t = 4)]
    pub count: usize,
    /// Write the map (SVG) to this file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit rotor modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    /// Rotor model file (TOML) with [[rotor.shaft]] tables.
    pub file: PathBuf,
    /// Number of modes (lowest first, rigid-body modes included).
    #[arg(long, default_value_t = 8)]
    pub count: usize,
    /// Write the mode shapes (SVG) to this file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit rotor campbell`.
#[derive(Debug, Args)]
pub struct CampbellArgs {
    /// Rotor model file (TOML) with [[rotor.shaft]] tables.
    pub file: PathBuf,
    /// Speed range "a..b" with an optional point count "a..b:n" (default 41 points);
    /// bare numbers are rpm, e.g. "0..20000rpm", "0..2000 rad/s:81".
    #[arg(long)]
    pub speeds: String,
    /// Number of tracked modes.
    #[arg(long, default_value_t = 8)]
    pub count: usize,
    /// Write the Campbell diagram (SVG) to this file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// Runs `ambkit rotor <verb>`.
pub fn run(command: &RotorCommand) -> Result<(), CliError> {
    match command {
        RotorCommand::Modes(a) => modes::run(a),
        RotorCommand::Csmap(a) => csmap::run(a),
        RotorCommand::Campbell(a) => campbell::run(a),
    }
}

/// Loads and validates a rotor model file (errors carry the file, line and key).
pub fn load(path: &Path) -> Result<RotorModel, CliError> {
    let model = load_rotor_model(path)?;
    crate::output::check_read_files()?;
    Ok(model)
}

/// rad/s to rpm.
pub fn rpm(speed: f64) -> f64 {
    speed * 60.0 / (2.0 * PI)
}

/// A speed from the command line: a bare number in rpm, or a quantity with a unit
/// ("1000 rad/s", "150 Hz"); must be finite and >= 0.
pub fn speed_arg(flag: &str, text: &str) -> Result<f64, CliError> {
    let t = text.trim();
    let value = match t.parse::<f64>() {
        Ok(v) => Ok(v * 2.0 * PI / 60.0),
        Err(_) => parse_quantity(t, Dimension::ANGULAR_VELOCITY).map_err(|e| e.to_string()),
    };
    match value {
        Ok(v) if (0.0..=ambkit_rotor::MAX_SPEED).contains(&v) => Ok(v),
        Ok(_) => Err(CliError::argument(
            format!("{flag} {text:?} must be a speed from 0 to 1e7 rad/s (about 95 million rpm)"),
            "for example 12000 (rpm) or \"1000 rad/s\"",
        )),
        Err(e) => Err(CliError::argument(
            format!("{flag} {text:?}: {e}"),
            "give rpm (12000) or a speed with a unit (\"1000 rad/s\", \"150 Hz\")",
        )),
    }
}

/// A range argument `"a..b"` or `"a..b:n"` of dimension `dim`: the ends (SI) and the
/// point count (`points` when not given). A bare end takes the other end's unit, or
/// `bare` when neither has one (so "0..20000rpm" and "0..20000" are both rpm for a
/// speed); see [`crate::quantity::range_ends`].
pub fn range_arg(
    flag: &str,
    text: &str,
    dim: Dimension,
    bare: Bare,
    points: usize,
) -> Result<(f64, f64, usize), CliError> {
    let (body, count) = match text.rsplit_once(':') {
        Some((b, n)) => match n.trim().parse::<usize>() {
            Ok(n) if n >= 2 => (b, n),
            _ => {
                return Err(CliError::argument(
                    format!("{flag} {text:?}: the point count {n:?} must be a whole number >= 2"),
                    format!(
                        "write {flag} \"a..b\" or \"a..b:n\" (n points), e.g. {flag} \"0..20000rpm:41\"; bare numbers are {}",
                        bare.unit
                    ),
                ));
            }
        },
        None => (text, points),
    };
    let (a, b) = crate::quantity::range_ends(flag, body, dim, bare)?;
    if dim == Dimension::ANGULAR_VELOCITY && a.abs().max(b.abs()) > ambkit_rotor::MAX_SPEED {
        return Err(CliError::argument(
            format!("{flag} {text:?}: the speeds must be at most 1e7 rad/s (about 95 million rpm)"),
            format!("write {flag} \"a..b\" within that, e.g. {flag} \"0..20000rpm\""),
        ));
    }
    Ok((a, b, count))
}

/// Degrees of freedom of the finite-element rotor (4 per node), for the size policy.
pub fn dofs(model: &RotorModel) -> usize {
    model.rotor.node_count() * ambkit_rotor::element::DOFS_PER_NODE
}

/// `n` equally spaced values from `a` to `b`.
pub fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| a + (b - a) * k as f64 / (n.max(2) - 1) as f64)
        .collect()
}

/// The stations of `model` for a mode-shape plot: its spring supports and
/// constraints (pins, clamps), sensors and actuators at their axial positions.
pub fn stations(model: &RotorModel) -> Vec<ambkit_report::rotor::Station> {
    use ambkit_report::rotor::{Station, StationKind};
    let r = &model.rotor;
    let at = |node: usize| r.node_positions().get(node).copied();
    let mut out = Vec::new();
    for s in r.supports() {
        if let Some(position) = at(s.node.0) {
            out.push(Station {
                kind: StationKind::Support,
                name: "support".into(),
                position,
            });
        }
    }
    for c in r.constraints() {
        if let Some(position) = at(c.node.0) {
            let name = match c.fixed {
                [true, true, false, false] => "pin",
                [true, true, true, true] => "clamp",
                _ => "constraint",
            };
            out.push(Station {
                kind: StationKind::Support,
                name: name.into(),
                position,
            });
        }
    }
    out.extend(model.sensors.iter().map(|s| Station {
        kind: StationKind::Sensor,
        name: s.name.clone(),
        position: s.position,
    }));
    out.extend(model.actuators.iter().map(|a| Station {
        kind: StationKind::Actuator,
        name: a.name.clone(),
        position: a.position,
    }));
    out
}

/// `text` with its first letter upper-case.
pub fn capitalized(text: &str) -> String {
    let mut c = text.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect::<String>() + ".",
        None => String::new(),
    }
}

/// A number with 6 significant digits.
pub fn fmt(v: f64) -> String {
    ambkit_report::NumberFormat::significant(6).format(v)
}

/// One line on the rotor: nodes, elements, length, mass, disks, supports, devices.
pub fn summary(model: &RotorModel) -> String {
    let r = &model.rotor;
    let length = r.node_positions().last().copied().unwrap_or(0.0);
    let plant = match model.modes {
        Some(m) => {
            let kept = [Plane::Xz, Plane::Yz].map(|p| ambkit_rotor::retained_modes(r, p, m));
            let per_plane = if kept[0] == kept[1] {
                format!("{} per plane", ambkit_report::count(kept[0], "mode"))
            } else {
                format!("{} (x-z) and {} (y-z) modes", kept[0], kept[1])
            };
            let capped = if kept.iter().any(|&k| k < m) {
                format!(
                    " (system.modes = {m} capped at the {} the rotor has)",
                    if kept[0] == kept[1] {
                        format!("{} per plane", kept[0])
                    } else {
                        format!("{} and {}", kept[0], kept[1])
                    }
                )
            } else {
                String::new()
            };
            format!(
                "plant truncated to {per_plane}{capped} with {} % modal damping",
                fmt(100.0 * model.modal_damping)
            )
        }
        None => "full finite-element plant".to_string(),
    };
    use ambkit_report::count;
    format!(
        "{}: {}, {}, length {} m, mass {} kg, {}, {}, {}; {}, {}, {}; {plant}.",
        model.display_name(),
        count(r.shaft().len(), "shaft element"),
        count(r.node_count(), "node"),
        fmt(length),
        fmt(r.total_mass()),
        count(r.disks().len(), "disk"),
        count(r.supports().len(), "support"),
        count(r.constraints().len(), "constraint"),
        count(model.sensors.len(), "sensor"),
        count(model.actuators.len(), "actuator"),
        count(model.controllers.len(), "axis controller"),
    )
}

/// The rotor section of `ambkit report`: the summary, the natural frequencies and mode
/// shapes, and for a model with an AMB loop the closed-loop stability (EIGS table and
/// verdict), the poles and zeros of the first x-axis controller's plant with its
/// interlacing violations, and the sensitivity peaks with their plot.
pub fn report_section(model: &RotorModel) -> Result<ambkit_report::Section, CliError> {
    use ambkit_report::Section;
    use ambkit_report::rotor as render;
    let name = model.display_name();
    let mut section = Section::new(format!("Rotor: {name}"))
        .paragraph(format!("Source: {}.", model.file))
        .paragraph(summary(model));
    if let Some(d) = &model.info.description {
        section = section.paragraph(d.clone());
    }
    let modes = modes::planar(model, 8)?;
    let hz: Vec<f64> = modes.iter().map(|m| m.hz).collect();
    let shapes: Vec<Vec<f64>> = modes.iter().map(|m| m.shape.clone()).collect();
    section = section.subsection(
        Section::new("Natural frequencies and mode shapes (spec 8.12)")
            .table(render::modes_table(
                "Undamped planar modes (x-z plane) on the passive supports, AMB loop open",
                &hz,
            )?)
            .figure(
                render::mode_shapes_svg(
                    &format!("Mode shapes: {name}"),
                    model.rotor.node_positions(),
                    &shapes,
                    &hz,
                    &stations(model),
                )?,
                "Translation x along the rotor, each mode normalized to a largest value of 1; supports, sensors and actuators are marked below the shapes.",
            ),
    );
    if !model.has_control() {
        return Ok(section);
    }
    let speed = model.speed;
    let cl = crate::system::closed_loop(model, speed)?;
    let table = cl.eigen_table()?;
    let mut eig = Section::new(format!(
        "Closed-loop stability at {} rpm (EIGS form, spec Table 8.3)",
        fmt(rpm(speed))
    ))
    .paragraph(format!(
        "{} states: rotor, sensors, amplifiers and controllers (nothing reduced to bearing coefficients).",
        cl.system.states()
    ));
    for t in ambkit_report::lti::eigen_tables(&table)? {
        if !t.rows().is_empty() {
            eig = eig.table(t);
        }
    }
    eig = eig.paragraph(capitalized(&ambkit_report::lti::stability_verdict(&table)));
    section = section.subsection(eig);
    if let Some(c) = model.controllers.iter().find(|c| c.output.ends_with(".x")) {
        let (t, input, output) = crate::system::poles_zeros::table(model, &c.output, &c.input)?;
        section = section.subsection(
            Section::new(format!(
                "Poles and zeros from {input} to {output} (spec Tables 8.1/8.2)"
            ))
            .table(render::pole_zero_table("Open-loop plant, speed 0", &t)?)
            .paragraph(render::interlacing_text(&t)),
        );
    }
    if table.stable {
        let axes = crate::system::sensitivity::sensitivities(model, speed)?;
        let (f, curves) = crate::system::sensitivity::curves(&axes)?;
        section = section.subsection(
            Section::new("Sensitivity (ISO 14839-3)")
                .table(render::sensitivity_table(&axes)?)
                .figure(
                    render::sensitivity_svg(&format!("Sensitivity: {name}"), &f, &curves)?,
                    "|S| of each AMB axis with the other loops closed; dashed lines are the zone limits A/B, B/C and C/D.",
                ),
        );
    }
    Ok(section)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, reason = "tests fail loudly by design")]

    use super::*;

    /// "0..20000rpm": the bare start takes the end's unit; ":n" sets the count.
    #[test]
    fn ranges_share_the_unit_and_take_a_count() {
        let rpm = 2.0 * PI / 60.0;
        let (a, b, n) = range_arg(
            "--speeds",
            "0..20000rpm",
            Dimension::ANGULAR_VELOCITY,
            Bare::RPM,
            41,
        )
        .unwrap();
        assert_eq!((a, n), (0.0, 41));
        assert!((b - 20000.0 * rpm).abs() < 1e-9);
        let (a, b, n) = range_arg(
            "--speeds",
            "1000..2000:5",
            Dimension::ANGULAR_VELOCITY,
            Bare::RPM,
            41,
        )
        .unwrap();
        assert!((a - 1000.0 * rpm).abs() < 1e-9 && (b - 2000.0 * rpm).abs() < 1e-9 && n == 5);
        let (a, b, _) = range_arg(
            "--pole",
            "1 kHz..100 kHz",
            Dimension::FREQUENCY,
            Bare::si("Hz"),
            41,
        )
        .unwrap();
        assert_eq!((a, b), (1e3, 1e5));
        let (a, b, _) = range_arg(
            "--stiffness",
            "1e5..1e9",
            Dimension::STIFFNESS,
            Bare::si("N/m"),
            41,
        )
        .unwrap();
        assert_eq!((a, b), (1e5, 1e9));
        for bad in ["5000..100", "0..10:1", "0..10:x", "10", "0..5 mm"] {
            assert!(
                range_arg("--speeds", bad, Dimension::ANGULAR_VELOCITY, Bare::RPM, 41).is_err(),
                "{bad}"
            );
        }
        assert!((speed_arg("--speed", "12000").unwrap() - 12000.0 * rpm).abs() < 1e-9);
        assert!(speed_arg("--speed", "-1").is_err());
        // Beyond any rotor (and beyond the gyroscopic terms' range at 1e308).
        assert!(speed_arg("--speed", "1e308 rad/s").is_err());
        assert!(speed_arg("--speed", "1e7 rad/s").is_ok());
        assert!(
            range_arg(
                "--speeds",
                "0..1e8 rad/s",
                Dimension::ANGULAR_VELOCITY,
                Bare::RPM,
                41
            )
            .is_err()
        );
        assert_eq!(linspace(0.0, 1.0, 3), vec![0.0, 0.5, 1.0]);
    }
}
