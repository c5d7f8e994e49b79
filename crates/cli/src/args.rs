//! Command-line arguments (raw values only; validation happens in the subcommands).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// ambkit: engineering toolkit for active magnetic bearings and large-gap magnetic suspension.
#[derive(Debug, Parser)]
#[command(
    name = "ambkit",
    version,
    about = "ambkit: engineering toolkit for active magnetic bearings and large-gap magnetic suspension",
    propagate_version = true
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Top-level domains.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Linear time-invariant systems: eigenvalues, discretization, Bode, margins, step.
    Lti {
        /// The analysis.
        #[command(subcommand)]
        command: LtiCommand,
    },
    /// Magnetic actuators: flux densities, force, current gain, stiffness, inductance,
    /// slew rate, force maps.
    Actuator {
        /// The analysis.
        #[command(subcommand)]
        command: ActuatorCommand,
    },
    /// Write an HTML report (of the bundled default system when no FILE is given).
    Report(ReportArgs),
}

/// `ambkit actuator <verb>`.
#[derive(Debug, Subcommand)]
pub enum ActuatorCommand {
    /// Bias and gap flux densities, force, current gain K_i, open-loop stiffness
    /// K_x = -df/dx, inductance matrix and slew-rate limit at an operating point.
    Analyze(ActuatorAnalyzeArgs),
    /// The nonlinear force over a grid of rotor positions.
    ForceMap(ForceMapArgs),
}

/// `ambkit actuator analyze`.
#[derive(Debug, Args)]
pub struct ActuatorAnalyzeArgs {
    /// Actuator model file (TOML) with an [actuator] table.
    pub file: PathBuf,
    /// Rotor pose, e.g. "x = 10 um, y = 0" (default: the file's operating point).
    #[arg(long)]
    pub at: Option<String>,
    /// Control currents by name ("i_x = 1 A") or one per control ("0, 6.32")
    /// (default: the file's operating point).
    #[arg(long)]
    pub currents: Option<String>,
    /// Also print the book's matrices R, N, A and dR/dq (spec 2.10.1).
    #[arg(long)]
    pub matrices: bool,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit actuator force-map`.
#[derive(Debug, Args)]
pub struct ForceMapArgs {
    /// Actuator model file (TOML) with an [actuator] table.
    pub file: PathBuf,
    /// Range of rotor x positions, e.g. "-0.3 mm..0.3 mm".
    #[arg(long, allow_hyphen_values = true)]
    pub x: String,
    /// Range of rotor y positions, e.g. "-0.3 mm..0.3 mm".
    #[arg(long, allow_hyphen_values = true)]
    pub y: String,
    /// Grid points per axis.
    #[arg(long, default_value_t = 21)]
    pub points: usize,
    /// Control currents by name or one per control (default: the file's operating point).
    #[arg(long)]
    pub currents: Option<String>,
    /// Write the force map (SVG) to this file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit lti <verb>`.
#[derive(Debug, Subcommand)]
pub enum LtiCommand {
    /// Eigenvalues of A in the EIGS table form (real: exponent, time constant;
    /// complex: real, imaginary, log decrement, Hz, CPM) and a stability verdict.
    Eig(EigArgs),
    /// Discretize a continuous model (Tustin forms of spec 7.22, exact zero-order hold).
    C2d(C2dArgs),
    /// Frequency response (Bode magnitude and unwrapped phase) of every channel.
    Bode(BodeArgs),
    /// Gain and phase margins, crossover frequencies and sensitivity peak of a SISO loop.
    Margins(MarginsArgs),
    /// Step response of every channel.
    Step(StepArgs),
}

/// Options every analysis shares.
#[derive(Debug, Args, Clone)]
pub struct CommonArgs {
    /// Print the machine-readable result as JSON on stdout (nothing else on stdout).
    #[arg(long)]
    pub json: bool,
    /// Print nothing but errors (and the JSON with --json).
    #[arg(long, short)]
    pub quiet: bool,
}

/// `ambkit lti eig`.
#[derive(Debug, Args)]
pub struct EigArgs {
    /// Model file (TOML) with [state_space] (only `a` is required) or [transfer_function].
    pub file: PathBuf,
    /// Write a pole map (SVG: eigenvalues in the complex plane) to this file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// Discretization methods offered on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum C2dMethod {
    /// Tustin, common form of spec 7.22: x(t+T) = Phi x(t) + V u(t).
    Tustin,
    /// Tustin with the delayed input of spec 7.22: x(t+T) = Phi x(t) + V (u(t) + u(t-T)).
    TustinDelayed,
    /// Exact bilinear transform (preserves H(z) = H((2/T)(z-1)/(z+1)); scipy's "bilinear").
    Bilinear,
    /// Exact zero-order hold (matrix exponential).
    Zoh,
}

/// `ambkit lti c2d`.
#[derive(Debug, Args)]
pub struct C2dArgs {
    /// Model file (TOML).
    pub file: PathBuf,
    /// Sample interval: seconds, or with a unit ("100 us").
    #[arg(long)]
    pub ts: String,
    /// Method.
    #[arg(long, value_enum, default_value_t = C2dMethod::Tustin)]
    pub method: C2dMethod,
    /// Prewarp the Tustin transform at this frequency (Hz, or with a unit: "1 kHz").
    #[arg(long)]
    pub prewarp: Option<String>,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// Frequency-response methods offered on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BodeMethod {
    /// Modal when the eigenvectors are well conditioned, Hessenberg otherwise.
    Auto,
    /// One complex LU per frequency (reference).
    Direct,
    /// Hessenberg reduction once, O(n^2) per frequency.
    Hessenberg,
    /// Real block-diagonal modal form (spec 8.11.1), O(n) per frequency.
    Modal,
}

/// `ambkit lti bode`.
#[derive(Debug, Args)]
pub struct BodeArgs {
    /// Model file (TOML).
    pub file: PathBuf,
    /// Lowest frequency (Hz, or with a unit). Default: a decade below the slowest pole or zero.
    #[arg(long)]
    pub from: Option<String>,
    /// Highest frequency (Hz, or with a unit). Default: a decade above the fastest pole or zero.
    #[arg(long)]
    pub to: Option<String>,
    /// Number of log-spaced frequencies.
    #[arg(long, default_value_t = 400)]
    pub points: usize,
    /// Frequency-response method.
    #[arg(long, value_enum, default_value_t = BodeMethod::Auto)]
    pub method: BodeMethod,
    /// Write a Bode diagram (SVG) to this file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit lti margins`.
#[derive(Debug, Args)]
pub struct MarginsArgs {
    /// Model file (TOML) holding the SISO loop transfer function L.
    pub file: PathBuf,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit lti step`.
#[derive(Debug, Args)]
pub struct StepArgs {
    /// Model file (TOML).
    pub file: PathBuf,
    /// Duration (s, or with a unit). Default: from the slowest stable pole.
    #[arg(long)]
    pub duration: Option<String>,
    /// Number of time samples.
    #[arg(long, default_value_t = 500)]
    pub points: usize,
    /// Write the step response (SVG) to this file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Model file; the bundled default system when omitted.
    pub file: Option<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "ambkit-report")]
    pub out: PathBuf,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}
