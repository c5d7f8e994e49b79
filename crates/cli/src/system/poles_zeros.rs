//! `ambkit system poles-zeros FILE --input A.x --output S.x`: the open-loop poles and
//! zeros from an actuator axis to a sensor axis (spec Tables 8.1/8.2) and the modes
//! that violate interlacing (spec 8.14.2-8.14.3).

use ambkit_model::RotorModel;
use ambkit_rotor::{Plane, PoleZeroKind, PoleZeroTable, pole_zero_table};
use serde::Serialize;

use super::PolesZerosArgs;
use crate::error::CliError;
use crate::output::{print, print_json};

/// The JSON contract of `system poles-zeros --json`.
#[derive(Serialize)]
struct PoleZeroOutput {
    model: String,
    input: String,
    output: String,
    poles: Vec<RootJson>,
    zeros: Vec<RootJson>,
    interlacing_violations: Vec<ViolationJson>,
    residues: Vec<f64>,
}

/// A pole or zero (one per real root or complex pair).
#[derive(Serialize)]
struct RootJson {
    hz: f64,
    /// Damping ratio (not percent); `null` for a root at the origin (rigid-body
    /// modes, within the tolerance of `ambkit_lti::stability`), whose damping is
    /// undefined.
    damping: Option<f64>,
    re: f64,
    im: f64,
}

#[derive(Serialize)]
struct ViolationJson {
    mode: usize,
    hz: f64,
    residue: f64,
}

/// Splits `A.x` into (`A`, plane); a bare device name means its x axis.
fn axis<'a>(
    flag: &str,
    text: &'a str,
    names: &[&str],
    what: &str,
) -> Result<(&'a str, Plane), CliError> {
    let (dev, plane) = match text.rsplit_once('.') {
        Some((d, "x")) => (d, Plane::Xz),
        Some((d, "y")) => (d, Plane::Yz),
        _ => (text, Plane::Xz),
    };
    if names.contains(&dev) {
        return Ok((dev, plane));
    }
    let valid: Vec<String> = names
        .iter()
        .flat_map(|n| [format!("{n}.x"), format!("{n}.y")])
        .collect();
    Err(CliError::argument(
        format!("{flag} {text:?} names no {what} axis"),
        if valid.is_empty() {
            format!("the model has no {what}")
        } else {
            format!("valid {what} axes: {}", valid.join(", "))
        },
    ))
}

/// The poles/zeros table of `model` from actuator axis `input` to sensor axis `output`
/// (speed 0, planar), with the resolved axis names.
pub fn table(
    model: &RotorModel,
    input: &str,
    output: &str,
) -> Result<(PoleZeroTable, String, String), CliError> {
    let a_names: Vec<&str> = model.actuators.iter().map(|a| a.name.as_str()).collect();
    let s_names: Vec<&str> = model.sensors.iter().map(|s| s.name.as_str()).collect();
    let (a, pa) = axis("--input", input, &a_names, "actuator")?;
    let (s, ps) = axis("--output", output, &s_names, "sensor")?;
    if pa != ps {
        return Err(CliError::argument(
            format!("--input {input:?} and --output {output:?} are in different planes"),
            "poles and zeros are planar: give two x axes or two y axes",
        ));
    }
    let (Some(actuator), Some(sensor)) = (model.actuator(a), model.sensor(s)) else {
        return Err(CliError::argument(
            "unknown device",
            "see the [[sensor]] and [[actuator]] tables",
        ));
    };
    let structural = model.structural_model(0.0)?;
    let t = pole_zero_table(&structural, actuator, sensor, pa)?;
    Ok((t, actuator.axis(pa), sensor.axis(ps)))
}

/// Runs the subcommand.
pub fn run(args: &PolesZerosArgs) -> Result<(), CliError> {
    let model = crate::rotor::load(&args.file)?;
    let (t, input, output) = table(&model, &args.input, &args.output)?;
    if args.common.json {
        let roots = |kind: PoleZeroKind| -> Vec<RootJson> {
            t.rows
                .iter()
                .filter(|r| r.kind == kind)
                .map(|r| RootJson {
                    hz: r.hz,
                    damping: r.damping_percent.map(|d| d / 100.0),
                    re: r.re,
                    im: r.im,
                })
                .collect()
        };
        return print_json(&PoleZeroOutput {
            model: model.display_name(),
            input,
            output,
            poles: roots(PoleZeroKind::Pole),
            zeros: roots(PoleZeroKind::Zero),
            interlacing_violations: t
                .violations
                .iter()
                .map(|v| ViolationJson {
                    mode: v.mode,
                    hz: v.hz,
                    residue: v.residue,
                })
                .collect(),
            residues: t.residues.clone(),
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!(
        "{}\nplant from {input} (force) to {output} (displacement), open loop, speed 0\n\n",
        crate::rotor::summary(&model)
    );
    text.push_str(
        &ambkit_report::rotor::pole_zero_table("Poles and zeros (spec Tables 8.1/8.2 layout)", &t)?
            .to_text(),
    );
    text.push('\n');
    text.push_str(&ambkit_report::rotor::interlacing_text(&t));
    text.push('\n');
    print(&text)
}
