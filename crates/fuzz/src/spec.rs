//! The command table: every `ambkit` subcommand, the model kind its FILE must hold,
//! and every option with the kind of value it takes.
//!
//! This is the fuzzer's picture of `crates/cli/src/args.rs` (and the `rotor`,
//! `system` and `design` argument structs). The test `every_cli_option_is_fuzzed`
//! (in `crates/cli/tests/fuzz.rs`) compares it with the `--help` output of the real
//! binary, so an option added to the CLI and not here fails the test suite.

/// The kind of model a bundled example holds (from its folder under `examples/`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ModelKind {
    /// `examples/lti/`: `[state_space]` or `[transfer_function]`.
    Lti,
    /// `examples/actuators/`: `[actuator]`.
    Actuator,
    /// `examples/design/`: `[requirements]`.
    Design,
    /// `examples/rotor/`: `[[rotor.shaft]]`, sensors, actuators, controllers.
    Rotor,
    /// `examples/lgmss/`: `[lgmss]`.
    Lgmss,
}

impl ModelKind {
    /// Every kind.
    pub const ALL: [ModelKind; 5] = [
        ModelKind::Lti,
        ModelKind::Actuator,
        ModelKind::Design,
        ModelKind::Rotor,
        ModelKind::Lgmss,
    ];

    /// The lowercase name used in summaries.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Lti => "lti",
            ModelKind::Actuator => "actuator",
            ModelKind::Design => "design",
            ModelKind::Rotor => "rotor",
            ModelKind::Lgmss => "lgmss",
        }
    }
}

/// Physical dimension of a quantity option (which units are valid).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dim {
    /// Seconds.
    Time,
    /// Hertz (bare numbers are Hz).
    Frequency,
    /// Angle (bare numbers are degrees).
    Angle,
    /// Angular velocity (bare numbers are rpm).
    Speed,
    /// Length (bare numbers are metres).
    Length,
    /// Stiffness (bare numbers are N/m).
    Stiffness,
    /// Magnetic flux density (bare numbers are tesla).
    FluxDensity,
}

impl Dim {
    /// Valid units and their SI scale.
    pub fn units(self) -> &'static [(&'static str, f64)] {
        match self {
            Dim::Time => &[("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)],
            Dim::Frequency => &[("Hz", 1.0), ("kHz", 1e3), ("MHz", 1e6)],
            Dim::Angle => &[("deg", 1.0), ("rad", 57.29577951308232)],
            Dim::Speed => &[("rpm", 1.0), ("rad/s", 9.549296585513721), ("Hz", 60.0)],
            Dim::Length => &[("m", 1.0), ("mm", 1e-3), ("um", 1e-6), ("cm", 1e-2)],
            Dim::Stiffness => &[("N/m", 1.0), ("N/mm", 1e3), ("N/um", 1e6)],
            Dim::FluxDensity => &[("T", 1.0), ("mT", 1e-3)],
        }
    }

    /// A unit of another dimension (a valid unit in the wrong place).
    pub fn wrong_units(self) -> &'static [&'static str] {
        match self {
            Dim::Length => &["s", "Hz", "T", "N/m"],
            Dim::Time => &["mm", "Hz", "T", "rpm"],
            _ => &["mm", "s", "kg", "A", "V"],
        }
    }
}

/// What an option's value is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ValueKind {
    /// A flag without a value.
    Flag,
    /// A quantity: a bare number or a number with a unit. `typical` is the range of
    /// sensible values (in the first unit of `dim`), `cheap` the largest value the
    /// quick (CI) profile uses.
    Quantity {
        /// Dimension.
        dim: Dim,
        /// Sensible values, low and high.
        typical: (f64, f64),
        /// Largest value used by the quick profile.
        cheap: f64,
    },
    /// A plain `f64` read by clap (seconds or degrees).
    Float {
        /// Sensible values.
        typical: (f64, f64),
        /// Largest value used by the quick profile (smallest for step-like options
        /// is given by `typical.0`).
        cheap: f64,
    },
    /// A `usize` read by clap.
    Count {
        /// Sensible values.
        typical: (u64, u64),
        /// Largest value used by the quick profile.
        cheap: u64,
    },
    /// A range `a..b` or `a..b:n`.
    Range {
        /// Dimension of the ends.
        dim: Dim,
        /// Sensible ends.
        typical: (f64, f64),
        /// Largest point count used by the quick profile.
        cheap: u64,
    },
    /// One of a fixed set of words.
    Enum(&'static [&'static str]),
    /// Two objectives separated by a comma.
    Pair(&'static [&'static str]),
    /// A comma-separated list.
    List(ListItem),
    /// An actuator pose, e.g. "x = 10 um, y = 0".
    Pose,
    /// Actuator control currents by name or position.
    Controls,
    /// LGMSS coil currents, one per coil.
    CoilCurrents,
    /// Gauss quadrature "AxRxP".
    Quadrature,
    /// A closed-loop input signal of `system bode`.
    SignalIn,
    /// A closed-loop output signal of `system bode`.
    SignalOut,
    /// An actuator axis (`system poles-zeros --input`).
    ActuatorAxis,
    /// A sensor axis (`system poles-zeros --output`).
    SensorAxis,
    /// An output file with this extension (written by the command).
    OutFile(&'static str),
    /// An output directory (`report --out`).
    OutDir,
    /// An input CSV of points (`field --points`).
    PointsFile,
    /// A memory size ("8 GiB", "500 MB"; the global `--max-memory`).
    Size,
}

/// Items of a comma-separated list option.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ListItem {
    /// Leg counts.
    Legs,
    /// Iron ratios in (0, 1).
    IronRatio,
    /// Coil arrangements.
    Coils,
}

/// One option of a subcommand.
#[derive(Debug, Clone, Copy)]
pub struct OptSpec {
    /// The long name, with dashes.
    pub name: &'static str,
    /// Its value.
    pub kind: ValueKind,
    /// Required by the CLI.
    pub required: bool,
    /// The quick (CI) profile always gives it (with a cheap value) to bound the run;
    /// long runs give it nine times in ten (its default is valid but slow).
    pub quick_always: bool,
}

const fn opt(name: &'static str, kind: ValueKind) -> OptSpec {
    OptSpec {
        name,
        kind,
        required: false,
        quick_always: false,
    }
}

const fn req(name: &'static str, kind: ValueKind) -> OptSpec {
    OptSpec {
        name,
        kind,
        required: true,
        quick_always: false,
    }
}

const fn quick(name: &'static str, kind: ValueKind) -> OptSpec {
    OptSpec {
        name,
        kind,
        required: false,
        quick_always: true,
    }
}

/// How a subcommand takes its FILE argument.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileArg {
    /// No FILE.
    None,
    /// A required FILE of one of these kinds.
    Required(&'static [ModelKind]),
    /// An optional FILE of any kind (`report`).
    Optional,
}

/// One subcommand.
#[derive(Debug, Clone, Copy)]
pub struct CommandSpec {
    /// The words after `ambkit`, e.g. `["lti", "bode"]`.
    pub words: &'static [&'static str],
    /// Its FILE.
    pub file: FileArg,
    /// Its options (the shared `--json`/`--quiet` excepted).
    pub options: &'static [OptSpec],
    /// Whether it takes the shared `--json` and `--quiet` (`report` takes only
    /// `--quiet`).
    pub json: bool,
    /// Relative weight in the generator.
    pub weight: u32,
}

impl CommandSpec {
    /// "lti bode".
    pub fn name(&self) -> String {
        self.words.join(" ")
    }
}

const fn time(lo: f64, hi: f64, cheap: f64) -> ValueKind {
    ValueKind::Quantity {
        dim: Dim::Time,
        typical: (lo, hi),
        cheap,
    }
}

const FREQ: ValueKind = ValueKind::Quantity {
    dim: Dim::Frequency,
    typical: (0.1, 1e5),
    cheap: 1e5,
};

const YAW: ValueKind = ValueKind::Quantity {
    dim: Dim::Angle,
    typical: (-360.0, 360.0),
    cheap: 360.0,
};

const SPEED: ValueKind = ValueKind::Quantity {
    dim: Dim::Speed,
    typical: (0.0, 30000.0),
    cheap: 30000.0,
};

const fn count(lo: u64, hi: u64, cheap: u64) -> ValueKind {
    ValueKind::Count {
        typical: (lo, hi),
        cheap,
    }
}

const PLOT: OptSpec = opt("--plot", ValueKind::OutFile("svg"));

const OBJECTIVES: &[&str] = &[
    "weight",
    "outer-diameter",
    "axial-length",
    "kva",
    "cost",
    "copper-loss",
];

const LTI: FileArg = FileArg::Required(&[ModelKind::Lti]);
const ACTUATOR: FileArg = FileArg::Required(&[ModelKind::Actuator]);
const DESIGN: FileArg = FileArg::Required(&[ModelKind::Design]);
const ROTOR: FileArg = FileArg::Required(&[ModelKind::Rotor]);
const LGMSS: FileArg = FileArg::Required(&[ModelKind::Lgmss]);

const fn cmd(
    words: &'static [&'static str],
    file: FileArg,
    options: &'static [OptSpec],
    weight: u32,
) -> CommandSpec {
    CommandSpec {
        words,
        file,
        options,
        json: true,
        weight,
    }
}

/// Every subcommand of `ambkit`.
pub const COMMANDS: &[CommandSpec] = &[
    cmd(&["lti", "eig"], LTI, &[PLOT], 10),
    cmd(
        &["lti", "c2d"],
        LTI,
        &[
            req("--ts", time(1e-6, 1e-2, 1e-2)),
            opt(
                "--method",
                ValueKind::Enum(&["tustin", "tustin-delayed", "bilinear", "zoh"]),
            ),
            opt("--prewarp", FREQ),
        ],
        10,
    ),
    cmd(
        &["lti", "bode"],
        LTI,
        &[
            opt("--from", FREQ),
            opt("--to", FREQ),
            opt("--points", count(2, 2000, 400)),
            opt(
                "--method",
                ValueKind::Enum(&["auto", "direct", "hessenberg", "modal"]),
            ),
            PLOT,
        ],
        10,
    ),
    cmd(&["lti", "margins"], LTI, &[], 8),
    cmd(
        &["lti", "step"],
        LTI,
        &[
            opt("--duration", time(1e-4, 10.0, 10.0)),
            opt("--points", count(2, 5000, 500)),
            PLOT,
        ],
        8,
    ),
    cmd(
        &["actuator", "analyze"],
        ACTUATOR,
        &[
            opt("--at", ValueKind::Pose),
            opt("--currents", ValueKind::Controls),
            opt("--matrices", ValueKind::Flag),
        ],
        12,
    ),
    cmd(
        &["actuator", "force-map"],
        ACTUATOR,
        &[
            req(
                "--x",
                ValueKind::Range {
                    dim: Dim::Length,
                    typical: (-5e-4, 5e-4),
                    cheap: 2,
                },
            ),
            req(
                "--y",
                ValueKind::Range {
                    dim: Dim::Length,
                    typical: (-5e-4, 5e-4),
                    cheap: 2,
                },
            ),
            opt("--points", count(2, 60, 11)),
            opt("--currents", ValueKind::Controls),
            PLOT,
        ],
        8,
    ),
    cmd(
        &["actuator", "capacity"],
        ACTUATOR,
        &[
            quick("--directions", count(1, 720, 12)),
            opt("--mode", ValueKind::Enum(&["current-law", "limiting"])),
            opt("--coils", ValueKind::Enum(&["independent", "horseshoe"])),
            opt(
                "--saturation",
                ValueKind::Quantity {
                    dim: Dim::FluxDensity,
                    typical: (0.1, 2.5),
                    cheap: 2.5,
                },
            ),
            PLOT,
        ],
        8,
    ),
    cmd(
        &["capacity", "table"],
        FileArg::None,
        &[
            quick("--legs", ValueKind::List(ListItem::Legs)),
            opt("--iron-ratio", ValueKind::List(ListItem::IronRatio)),
            opt("--coils", ValueKind::List(ListItem::Coils)),
        ],
        3,
    ),
    cmd(&["design", "size"], DESIGN, &[], 10),
    cmd(&["design", "coils"], DESIGN, &[], 4),
    cmd(
        &["design", "search"],
        DESIGN,
        &[
            opt("--objective", ValueKind::Enum(OBJECTIVES)),
            opt("--pareto", ValueKind::Pair(OBJECTIVES)),
            PLOT,
        ],
        5,
    ),
    CommandSpec {
        words: &["report"],
        file: FileArg::Optional,
        options: &[opt("--out", ValueKind::OutDir)],
        json: false,
        weight: 4,
    },
    cmd(
        &["lgmss", "model"],
        LGMSS,
        &[
            opt("--yaw", YAW),
            opt("--exact", ValueKind::Flag),
            opt("--quadrature", ValueKind::Quadrature),
        ],
        8,
    ),
    cmd(
        &["lgmss", "yaw"],
        LGMSS,
        &[PLOT, quick("--no-torque", ValueKind::Flag)],
        4,
    ),
    cmd(&["lgmss", "control"], LGMSS, &[opt("--yaw", YAW)], 6),
    cmd(
        &["lgmss", "simulate"],
        LGMSS,
        &[
            req(
                "--scenario",
                ValueKind::Enum(&["release", "step", "yaw360"]),
            ),
            quick(
                "--duration",
                ValueKind::Float {
                    typical: (1e-3, 2.0),
                    cheap: 0.05,
                },
            ),
            opt("--model", ValueKind::Enum(&["expansion", "volume"])),
            opt("--controller", ValueKind::Enum(&["digital", "continuous"])),
            opt("--sample-time", time(1e-4, 1e-2, 1e-2)),
            opt("--delay", ValueKind::Flag),
            opt(
                "--integrator",
                ValueKind::Enum(&["dopri", "rk4", "rosenbrock"]),
            ),
            opt(
                "--step",
                ValueKind::Float {
                    typical: (1e-5, 1e-3),
                    cheap: 1e-3,
                },
            ),
            opt(
                "--sample",
                ValueKind::Float {
                    typical: (1e-4, 1e-2),
                    cheap: 1e-2,
                },
            ),
            opt(
                "--gain-step",
                ValueKind::Float {
                    typical: (0.5, 10.0),
                    cheap: 10.0,
                },
            ),
            opt("--csv", ValueKind::OutFile("csv")),
            PLOT,
        ],
        8,
    ),
    cmd(
        &["field"],
        LGMSS,
        &[
            req("--points", ValueKind::PointsFile),
            opt("--currents", ValueKind::CoilCurrents),
            opt("--gradients", ValueKind::Flag),
        ],
        6,
    ),
    cmd(
        &["rotor", "modes"],
        ROTOR,
        &[opt("--count", count(1, 40, 12)), PLOT],
        8,
    ),
    cmd(
        &["rotor", "csmap"],
        ROTOR,
        &[
            quick(
                "--stiffness",
                ValueKind::Range {
                    dim: Dim::Stiffness,
                    typical: (1e4, 1e10),
                    cheap: 4,
                },
            ),
            opt("--count", count(1, 12, 6)),
            PLOT,
        ],
        5,
    ),
    cmd(
        &["rotor", "campbell"],
        ROTOR,
        &[
            req(
                "--speeds",
                ValueKind::Range {
                    dim: Dim::Speed,
                    typical: (0.0, 30000.0),
                    cheap: 4,
                },
            ),
            opt("--count", count(1, 16, 8)),
            PLOT,
        ],
        5,
    ),
    cmd(&["system", "stability"], ROTOR, &[opt("--speed", SPEED)], 8),
    cmd(
        &["system", "bode"],
        ROTOR,
        &[
            req("--input", ValueKind::SignalIn),
            req("--output", ValueKind::SignalOut),
            opt("--speed", SPEED),
            opt("--from", FREQ),
            opt("--to", FREQ),
            quick("--points", count(2, 1000, 50)),
            PLOT,
        ],
        6,
    ),
    cmd(
        &["system", "poles-zeros"],
        ROTOR,
        &[
            req("--input", ValueKind::ActuatorAxis),
            req("--output", ValueKind::SensorAxis),
        ],
        6,
    ),
    cmd(
        &["system", "sensitivity"],
        ROTOR,
        &[opt("--speed", SPEED), PLOT],
        4,
    ),
    cmd(
        &["system", "unbalance"],
        ROTOR,
        &[
            req(
                "--speeds",
                ValueKind::Range {
                    dim: Dim::Speed,
                    typical: (0.0, 30000.0),
                    cheap: 8,
                },
            ),
            PLOT,
        ],
        5,
    ),
    cmd(
        &["system", "bandwidth-sweep"],
        ROTOR,
        &[
            req(
                "--pole",
                ValueKind::Range {
                    dim: Dim::Frequency,
                    typical: (10.0, 1e6),
                    cheap: 4,
                },
            ),
            opt("--modes", count(1, 20, 6)),
            PLOT,
        ],
        4,
    ),
];

/// The global options every subcommand takes (after its own), generated now and
/// then on any command.
pub const GLOBAL_OPTIONS: &[OptSpec] = &[opt("--max-memory", ValueKind::Size)];

/// Global options the generator never gives: `--no-limits` lifts every size cap, so
/// a random size with it may run (by design) as long as it costs; its parsing and
/// its effect are covered by the CLI's tests.
pub const UNGENERATED_OPTIONS: &[&str] = &["--no-limits"];

/// The command spec named `name` ("lti bode").
pub fn command(name: &str) -> Option<&'static CommandSpec> {
    COMMANDS.iter().find(|c| c.name() == name)
}

/// Every long option the table knows for `name`, the shared ones included.
pub fn known_options(spec: &CommandSpec) -> Vec<&'static str> {
    let mut v: Vec<&'static str> = spec.options.iter().map(|o| o.name).collect();
    v.push("--quiet");
    if spec.json {
        v.push("--json");
    }
    v.extend(GLOBAL_OPTIONS.iter().map(|o| o.name));
    v.extend(UNGENERATED_OPTIONS);
    v.push("--help");
    v.push("--version");
    v
}
