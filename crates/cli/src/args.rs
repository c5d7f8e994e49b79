//! Command-line arguments (raw values only; validation happens in the subcommands).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::output::NamedFile;

/// The references that section and equation numbers in ambkit's help and output cite.
pub const REFERENCES: &str = "References: \"spec\" sections, tables and figures (spec 7.22, \
spec Table 2.3) are those of E. Maslen, Magnetic Bearings, University of Virginia, 2000; \
equations of the lgmss commands (eq. 54) are those of N. J. Groom, Simplified Analytical Model \
of a Six-Degree-of-Freedom Large-Gap Magnetic Suspension System, NASA TM-112868, 1997.";

/// The size caps, for `--help`.
pub const LIMITS_HELP: &str = "Size limits: every command estimates the memory and work its \
options ask for before it starts and refuses more than 4 GiB of memory (--max-memory SIZE \
raises it), 10 million design-search candidates, 100 million simulation steps, 1e13 \
floating-point operations of a sweep or 3e10 of a load-capacity search (--no-limits lifts \
every cap). Input files are read up \
to 256 MiB.";

/// ambkit: engineering toolkit for active magnetic bearings and large-gap magnetic suspension.
#[derive(Debug, Parser)]
#[command(
    name = "ambkit",
    version,
    about = "ambkit: engineering toolkit for active magnetic bearings and large-gap magnetic suspension",
    after_help = format!("{REFERENCES}\n\n{LIMITS_HELP}"),
    propagate_version = true
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
    /// Memory cap of any command's results, e.g. "8 GiB" or "500 MB" (default 4 GiB):
    /// a command whose options would need more is refused before it starts.
    #[arg(long, global = true, value_name = "SIZE")]
    pub max_memory: Option<String>,
    /// Lift every size cap (memory, design-search candidates, simulation steps, sweep
    /// and load-capacity work): the command runs whatever it costs.
    #[arg(long, global = true)]
    pub no_limits: bool,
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
    /// Specific load capacity of symmetric radial stators (spec 2.12.2, Table 2.3).
    Capacity {
        /// The analysis.
        #[command(subcommand)]
        command: CapacityCommand,
    },
    /// Bearing design: the chapter-5 sizing sequence (`size`), the per-coil sizing of a
    /// selection law (`coils`, spec Table 3.1) and the search over the free parameters
    /// of spec Table 3.3 (`search`).
    Design {
        /// The task.
        #[command(subcommand)]
        command: crate::design::DesignCommand,
    },
    /// Write an HTML report (of the bundled default system when no FILE is given).
    Report(ReportArgs),
    /// Large-gap magnetic suspension (LGMSS): linear model (the paper's and the exact one), yaw sweep, control, nonlinear simulation.
    Lgmss {
        /// The analysis.
        #[command(subcommand)]
        command: LgmssCommand,
    },
    /// Magnetic field (and gradients) of a model's coil array at given points.
    Field(FieldArgs),
    /// Rotors: natural frequencies and mode shapes, critical speed map, Campbell diagram.
    Rotor {
        /// The analysis.
        #[command(subcommand)]
        command: crate::rotor::RotorCommand,
    },
    /// AMB systems (rotor, sensors, actuators, controllers): stability, Bode, poles and
    /// zeros, sensitivity, unbalance response, bandwidth sweep.
    System {
        /// The analysis.
        #[command(subcommand)]
        command: crate::system::SystemCommand,
    },
}

/// `ambkit actuator <verb>`.
#[derive(Debug, Subcommand)]
pub enum ActuatorCommand {
    /// Bias and gap flux densities, force, current gain K_i, open-loop stiffness
    /// K_x = -df/dx, inductance matrix and slew-rate limit at an operating point.
    Analyze(ActuatorAnalyzeArgs),
    /// The nonlinear force over a grid of rotor positions.
    ForceMap(ForceMapArgs),
    /// Polar load capacity (spec 2.12): the largest force in each direction with every
    /// flux density below saturation, certified by a dual bound.
    Capacity(ActuatorCapacityArgs),
}

/// `ambkit actuator capacity`.
#[derive(Debug, Args)]
pub struct ActuatorCapacityArgs {
    /// Actuator model file (TOML) with an `[actuator]` table.
    pub file: PathBuf,
    /// Number of equally spaced load directions.
    #[arg(long, default_value_t = 360)]
    pub directions: usize,
    /// current-law: currents from the file's selection law (bias held at the operating
    /// point); limiting: every coil current free (spec 2.12.1).
    #[arg(long, value_enum, default_value_t = CapacityModeArg::Limiting)]
    pub mode: CapacityModeArg,
    /// Limiting mode: independent coils, or horseshoe pairs (coils 2m and 2m+1 in reverse
    /// series, spec fig 2.14).
    #[arg(long, value_enum, default_value_t = CoilsArg::Independent)]
    pub coils: CoilsArg,
    /// Saturation flux density B_sat: tesla, or with a unit ("1200 mT").
    #[arg(long, default_value = "1.2 T")]
    pub saturation: String,
    /// Write the polar capacity plot (SVG, like spec fig 2.13) to this file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// Capacity modes of `actuator capacity`.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum CapacityModeArg {
    /// The file's current selection law.
    CurrentLaw,
    /// Limiting performance: gap flux densities free except for conservation.
    Limiting,
}

/// Coil arrangements of `actuator capacity --mode limiting`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CoilsArg {
    /// Every coil current free.
    Independent,
    /// Coils 2m and 2m+1 carry equal and opposite currents.
    Horseshoe,
}

/// `ambkit capacity <verb>`.
#[derive(Debug, Subcommand)]
pub enum CapacityCommand {
    /// Table of specific capacities f_c for leg counts, iron ratios and coil arrangements.
    Table(CapacityTableArgs),
}

/// `ambkit capacity table`.
#[derive(Debug, Args)]
pub struct CapacityTableArgs {
    /// Leg counts, comma separated.
    #[arg(long, default_value = "3,4,5,6,7,8,9,10,12,16,20")]
    pub legs: String,
    /// Iron ratios f_i in (0, 1), comma separated.
    #[arg(long, default_value = "0.5,0.75")]
    pub iron_ratio: String,
    /// Coil arrangements (independent, horseshoe), comma separated.
    #[arg(long, default_value = "independent,horseshoe")]
    pub coils: String,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit actuator analyze`.
#[derive(Debug, Args)]
pub struct ActuatorAnalyzeArgs {
    /// Actuator model file (TOML) with an `[actuator]` table.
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
    /// Actuator model file (TOML) with an `[actuator]` table.
    pub file: PathBuf,
    /// Range of rotor x positions, e.g. "-0.3..0.3 mm" (a bare end takes the other
    /// end's unit; bare numbers are metres).
    #[arg(long, allow_hyphen_values = true)]
    pub x: String,
    /// Range of rotor y positions, e.g. "-0.2..0.2 mm".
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
    /// Model file (TOML) with `[state_space]` (only `a` is required) or `[transfer_function]`.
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
    /// Number of log-spaced frequencies of the base grid; points are added near
    /// lightly damped resonances so their peaks are resolved. The printed result (table
    /// or --json) is at most 32 MiB, about 400000 frequencies of one channel, unless
    /// --no-limits.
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
    /// Number of time samples. The printed result (table or --json) is at most 32 MiB,
    /// about 600000 samples of one input and output, unless --no-limits.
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

/// `ambkit lgmss <verb>`.
#[derive(Debug, Subcommand)]
#[allow(
    clippy::large_enum_variant,
    reason = "parsed once per process; the simulation's options are text until checked"
)]
pub enum LgmssCommand {
    /// K matrices (eq. 54), equilibrium currents I_o, A (eq. 39), B (eq. 48) and the
    /// open-loop eigenvalues at a yaw angle; with --exact the model from the
    /// volume-integrated force and torque, and its difference from the paper's.
    Model(LgmssModelArgs),
    /// Equilibrium currents versus yaw angle 0..360 deg (eq. 60), limits, worst angle,
    /// and the yaw torque of the array itself.
    Yaw(LgmssYawArgs),
    /// Open-loop unstable axes, controllability rank, LQR gain and closed-loop eigenvalues.
    Control(LgmssControlArgs),
    /// Nonlinear 6-DOF simulation of the core under the LQR loop (scenarios release,
    /// step, yaw360): summary, time-series CSV and trajectory plot.
    Simulate(LgmssSimulateArgs),
}

/// `ambkit lgmss model`.
#[derive(Debug, Args)]
pub struct LgmssModelArgs {
    /// LGMSS model file (TOML) with an `[lgmss]` table.
    pub file: PathBuf,
    /// Yaw angle of the linearization: degrees, or with a unit ("0.5 rad"); at most
    /// 1e6 rad in magnitude.
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    pub yaw: String,
    /// The exact model instead of the paper's: force and torque integrated over the
    /// core volume, exact equilibrium currents and Jacobians, and the difference from
    /// the paper's model.
    #[arg(long)]
    pub exact: bool,
    /// Volume quadrature of --exact: Gauss nodes AXIALxRADIALxAZIMUTHAL. Nodes times
    /// coils is at most 200000 field evaluations (about 6 s) unless --no-limits.
    #[arg(
        long,
        value_name = "AxRxP",
        default_value = "8x5x12",
        requires = "exact"
    )]
    pub quadrature: String,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit lgmss yaw`.
#[derive(Debug, Args)]
pub struct LgmssYawArgs {
    /// LGMSS model file (TOML) with an `[lgmss]` table.
    pub file: PathBuf,
    /// Write the currents versus yaw angle (SVG) to this file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Skip the exact yaw torque by volume integration (much faster; the currents,
    /// limits and worst angle are unchanged).
    #[arg(long)]
    pub no_torque: bool,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit lgmss control`.
#[derive(Debug, Args)]
pub struct LgmssControlArgs {
    /// LGMSS model file (TOML) with an `[lgmss]` table.
    pub file: PathBuf,
    /// Yaw angle of the design: degrees, or with a unit ("0.5 rad"); at most 1e6 rad
    /// in magnitude.
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    pub yaw: String,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit lgmss simulate`.
#[derive(Debug, Args)]
pub struct LgmssSimulateArgs {
    /// LGMSS model file (TOML) with an `[lgmss]` table.
    pub file: PathBuf,
    /// Scenario: release (from 5 mm in x, y, z), step (step disturbance force and
    /// torque) or yaw360 (a smooth 360-degree turn of the commanded yaw).
    #[arg(long)]
    pub scenario: String,
    /// Simulated time: seconds, or with a unit ("500 ms"); default 1 s, 10 s for yaw360.
    /// With --json the whole time series is printed, at most 32 MiB (about 40 s at the
    /// default 1 ms --sample of eight coils) unless --no-limits; --csv writes it to a
    /// file instead.
    #[arg(long)]
    pub duration: Option<String>,
    /// Force model: expansion (second-order field expansion at the actual pose) or
    /// volume (the exact volume integral over the core, evaluated as the
    /// magnetization's surface charges; about fifty times slower).
    #[arg(long, default_value = "expansion")]
    pub model: String,
    /// Controller: digital (default: the LQR sampled every --sample-time with the
    /// discrete gains of the zero-order-hold model, currents held between samples,
    /// RK4 between samples; how real suspensions are controlled, and over a
    /// thousand times faster than real time) or continuous (the LQR at every integrator
    /// evaluation; implied by --integrator).
    #[arg(long)]
    pub controller: Option<String>,
    /// Sample time of the digital controller: seconds, or with a unit ("1 ms",
    /// "500 us"); default 1 ms.
    #[arg(long, allow_hyphen_values = true)]
    pub sample_time: Option<String>,
    /// One-sample computation delay of the digital controller: the currents
    /// computed at a sample are applied from the next one, and the discrete LQR
    /// is designed for the delayed plant.
    #[arg(long)]
    pub delay: bool,
    /// Integrator of the continuous controller: dopri (adaptive Dormand-Prince 5(4),
    /// rtol 1e-6; the default), rk4 (fixed step) or rosenbrock (fixed-step linearly
    /// implicit ROS2; not limited by fast closed-loop poles, much faster for stiff
    /// LQR designs). Implies --controller continuous.
    #[arg(long)]
    pub integrator: Option<String>,
    /// Step of rk4 (default 1e-5 s) and rosenbrock (default 1e-3 s): seconds, or with a
    /// unit ("10 us").
    #[arg(long)]
    pub step: Option<String>,
    /// Output sample interval: seconds, or with a unit ("1 ms"); default 1 ms.
    #[arg(long)]
    pub sample: Option<String>,
    /// Yaw step of the cached LQR gain table: degrees, or with a unit ("0.05 rad");
    /// default 2 deg.
    #[arg(long)]
    pub gain_step: Option<String>,
    /// Write the time series (CSV with a header row) to this file.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write position error, attitude error and currents versus time (SVG) to this file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit field`.
#[derive(Debug, Args)]
pub struct FieldArgs {
    /// LGMSS model file (TOML) whose coil array makes the field.
    pub file: PathBuf,
    /// CSV file of points: columns x, y, z in metres (an optional header row).
    #[arg(long)]
    pub points: PathBuf,
    /// Coil currents, one per coil, comma separated: A, or with a unit ("1.5 A, -300 mA,
    /// ..."); default: the equilibrium currents I_o at yaw 0.
    #[arg(long, allow_hyphen_values = true)]
    pub currents: Option<String>,
    /// Also compute the gradient `[dB]` and the second-order gradients B_(ij)k.
    #[arg(long)]
    pub gradients: bool,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// The files a command reads (its model file, a points file) and writes (plots, CSV,
/// the report), for [`crate::output::check_files`].
pub fn files(command: &Command) -> (Vec<NamedFile>, Vec<NamedFile>) {
    use crate::design::DesignCommand;
    use crate::rotor::RotorCommand;
    use crate::system::SystemCommand;
    let file = |p: &PathBuf| vec![NamedFile::new("FILE", p)];
    let plot = |p: &Option<PathBuf>| {
        p.iter()
            .map(|p| NamedFile::new("--plot", p))
            .collect::<Vec<_>>()
    };
    match command {
        Command::Lti { command } => match command {
            LtiCommand::Eig(a) => (file(&a.file), plot(&a.plot)),
            LtiCommand::C2d(a) => (file(&a.file), vec![]),
            LtiCommand::Bode(a) => (file(&a.file), plot(&a.plot)),
            LtiCommand::Margins(a) => (file(&a.file), vec![]),
            LtiCommand::Step(a) => (file(&a.file), plot(&a.plot)),
        },
        Command::Actuator { command } => match command {
            ActuatorCommand::Analyze(a) => (file(&a.file), vec![]),
            ActuatorCommand::ForceMap(a) => (file(&a.file), plot(&a.plot)),
            ActuatorCommand::Capacity(a) => (file(&a.file), plot(&a.plot)),
        },
        Command::Capacity { .. } => (vec![], vec![]),
        Command::Design { command } => match command {
            DesignCommand::Size(a) => (file(&a.file), vec![]),
            DesignCommand::Coils(a) => (file(&a.file), vec![]),
            DesignCommand::Search(a) => (file(&a.file), plot(&a.plot)),
        },
        Command::Report(a) => (
            a.file.iter().map(|p| NamedFile::new("FILE", p)).collect(),
            vec![NamedFile::new("--out", a.out.join("index.html"))],
        ),
        Command::Lgmss { command } => match command {
            LgmssCommand::Model(a) => (file(&a.file), vec![]),
            LgmssCommand::Yaw(a) => (file(&a.file), plot(&a.plot)),
            LgmssCommand::Control(a) => (file(&a.file), vec![]),
            LgmssCommand::Simulate(a) => {
                let mut out: Vec<NamedFile> =
                    a.csv.iter().map(|p| NamedFile::new("--csv", p)).collect();
                out.extend(plot(&a.plot));
                (file(&a.file), out)
            }
        },
        Command::Field(a) => (
            vec![
                NamedFile::new("FILE", &a.file),
                NamedFile::new("--points", &a.points),
            ],
            vec![],
        ),
        Command::Rotor { command } => match command {
            RotorCommand::Modes(a) => (file(&a.file), plot(&a.plot)),
            RotorCommand::Csmap(a) => (file(&a.file), plot(&a.plot)),
            RotorCommand::Campbell(a) => (file(&a.file), plot(&a.plot)),
        },
        Command::System { command } => match command {
            SystemCommand::Stability(a) => (file(&a.file), vec![]),
            SystemCommand::Bode(a) => (file(&a.file), plot(&a.plot)),
            SystemCommand::PolesZeros(a) => (file(&a.file), vec![]),
            SystemCommand::Sensitivity(a) => (file(&a.file), plot(&a.plot)),
            SystemCommand::Unbalance(a) => (file(&a.file), plot(&a.plot)),
            SystemCommand::BandwidthSweep(a) => (file(&a.file), plot(&a.plot)),
        },
    }
}
