//! `ambkit system <verb>`: analyses of the assembled AMB closed loop of a rotor model
//! file (spec 8.8-8.15): stability (EIGS table), Bode diagrams of closed-loop channels,
//! actuator-to-sensor poles and zeros with the interlacing check, and sensitivity per
//! axis with the ISO 14839-3 zone.

pub mod bandwidth_sweep;
pub mod bode;
pub mod poles_zeros;
pub mod sensitivity;
pub mod stability;
pub mod unbalance;

use std::path::PathBuf;

use ambkit_model::RotorModel;
use ambkit_rotor::ClosedLoop;
use clap::{Args, Subcommand};

use crate::args::CommonArgs;
use crate::error::CliError;

/// `ambkit system <verb>`.
#[derive(Debug, Subcommand)]
pub enum SystemCommand {
    /// Closed-loop eigenvalues in the EIGS table form of spec Table 8.3 (controller,
    /// amplifier and sensor states included) and the stability verdict.
    Stability(StabilityArgs),
    /// Bode diagram of one closed-loop channel (e.g. --input A.x.f --output S.x.w).
    Bode(SystemBodeArgs),
    /// Poles and zeros from an actuator axis to a sensor axis (open loop, spec Tables
    /// 8.1/8.2) and the interlacing violations.
    PolesZeros(PolesZerosArgs),
    /// Sensitivity of every AMB axis with the other loops closed: peak, frequency and
    /// ISO 14839-3 zone.
    Sensitivity(SensitivityArgs),
    /// Synchronous response to the file's [[unbalance]] masses versus speed (sensor
    /// displacements and bearing forces of the closed loop).
    Unbalance(UnbalanceArgs),
    /// Leading closed-loop roots versus the frequency of a roll-off pole added to every
    /// controller, and the stability boundaries (spec fig 8.19).
    BandwidthSweep(BandwidthSweepArgs),
}

/// `ambkit system unbalance`.
#[derive(Debug, Args)]
pub struct UnbalanceArgs {
    /// Rotor model file (TOML) with [[unbalance]] tables.
    pub file: PathBuf,
    /// Speed range "a..b" or "a..b:n" (n evenly spaced speeds, default 81; points are
    /// added near lightly damped modes so resonance peaks are resolved); bare numbers
    /// are rpm.
    #[arg(long)]
    pub speeds: String,
    /// Write the displacement amplitudes (SVG) to this file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit system bandwidth-sweep`.
#[derive(Debug, Args)]
pub struct BandwidthSweepArgs {
    /// Rotor model file (TOML) with sensors, actuators and controllers.
    pub file: PathBuf,
    /// Roll-off pole range "a..b" or "a..b:n" (log-spaced, default 41 points); bare
    /// numbers are Hz, e.g. "1 kHz..100 kHz".
    #[arg(long)]
    pub pole: String,
    /// Number of least-stable roots reported per point (a conjugate pair is one
    /// root): from 1 to the number of closed-loop roots with the roll-off pole.
    #[arg(long, default_value_t = 4)]
    pub modes: usize,
    /// Write the real parts of the leading roots (SVG) to this file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit system stability`.
#[derive(Debug, Args)]
pub struct StabilityArgs {
    /// Rotor model file (TOML) with sensors, actuators and controllers.
    pub file: PathBuf,
    /// Spin speed: rpm, or with a unit ("1000 rad/s"). Default: the file's `[system]` speed.
    #[arg(long)]
    pub speed: Option<String>,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit system bode`.
#[derive(Debug, Args)]
pub struct SystemBodeArgs {
    /// Rotor model file (TOML) with sensors, actuators and controllers.
    pub file: PathBuf,
    /// Closed-loop input signal: `<actuator axis>.f` (force), `.u` (command injection),
    /// `.noise`, or `<sensor axis>.noise`, e.g. A.x.f.
    #[arg(long)]
    pub input: String,
    /// Closed-loop output signal: `<sensor axis>` (V), `<sensor axis>.w` or
    /// `<actuator axis>.w` (m), `<actuator axis>.force`, `.u_total`, or
    /// `<controller>.out`, e.g. S.x.w.
    #[arg(long)]
    pub output: String,
    /// Spin speed: rpm, or with a unit. Default: the file's `[system]` speed.
    #[arg(long)]
    pub speed: Option<String>,
    /// Lowest frequency (Hz, or with a unit). Default: from the poles and zeros.
    #[arg(long)]
    pub from: Option<String>,
    /// Highest frequency (Hz, or with a unit). Default: from the poles and zeros.
    #[arg(long)]
    pub to: Option<String>,
    /// Number of log-spaced frequencies of the base grid; points are added near
    /// lightly damped resonances so their peaks are resolved. The printed result (table
    /// or --json) is at most 32 MiB, about 400000 frequencies, unless --no-limits.
    #[arg(long, default_value_t = 400)]
    pub points: usize,
    /// Write the Bode diagram (SVG) to this file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit system poles-zeros`.
#[derive(Debug, Args)]
pub struct PolesZerosArgs {
    /// Rotor model file (TOML) with sensors and actuators.
    pub file: PathBuf,
    /// The actuator axis driving the plant, e.g. A.x (an actuator name means its x axis).
    #[arg(long)]
    pub input: String,
    /// The sensor axis measuring it, e.g. S.x (a sensor name means its x axis).
    #[arg(long)]
    pub output: String,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit system sensitivity`.
#[derive(Debug, Args)]
pub struct SensitivityArgs {
    /// Rotor model file (TOML) with sensors, actuators and controllers.
    pub file: PathBuf,
    /// Spin speed: rpm, or with a unit. Default: the file's `[system]` speed.
    #[arg(long)]
    pub speed: Option<String>,
    /// Write the sensitivity magnitudes (SVG) to this file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// Runs `ambkit system <verb>`.
pub fn run(command: &SystemCommand) -> Result<(), CliError> {
    match command {
        SystemCommand::Stability(a) => stability::run(a),
        SystemCommand::Bode(a) => bode::run(a),
        SystemCommand::PolesZeros(a) => poles_zeros::run(a),
        SystemCommand::Sensitivity(a) => sensitivity::run(a),
        SystemCommand::Unbalance(a) => unbalance::run(a),
        SystemCommand::BandwidthSweep(a) => bandwidth_sweep::run(a),
    }
}

/// The `--speed` option (rpm by default) or the file's speed, rad/s.
pub fn speed(model: &RotorModel, text: &Option<String>) -> Result<f64, CliError> {
    match text {
        Some(t) => crate::rotor::speed_arg("--speed", t),
        None => Ok(model.speed),
    }
}

/// The closed loop of `model` at `speed` (rad/s); a model without an AMB loop is bad
/// input.
pub fn closed_loop(model: &RotorModel, speed: f64) -> Result<ClosedLoop, CliError> {
    if !model.has_control() {
        return Err(CliError::argument(
            format!(
                "{} defines no AMB loop (sensors {}, actuators {}, controllers {})",
                model.file,
                model.sensors.len(),
                model.actuators.len(),
                model.controllers.len()
            ),
            "add [[sensor]], [[actuator]] and [[controller]] tables; see examples/rotor/pinned_beam.toml",
        ));
    }
    Ok(model.closed_loop(speed)?)
}

/// An analysis that needs a stable closed loop was given an unstable one (exit code 1).
pub fn unstable(what: &str, model: &RotorModel, speed: f64) -> CliError {
    CliError::Analysis(ambkit_lti::LtiError::Invalid(format!(
        "the closed loop of {} is unstable at {} rpm, so its {what} is meaningless; see `ambkit system stability`",
        model.display_name(),
        crate::rotor::fmt(crate::rotor::rpm(speed))
    )))
}
