//! The size policy of every command: each command estimates, before it starts, the
//! memory and the work its options and its model ask for, and refuses (bad input,
//! exit code 2) what is above a cap, with an error that names the option, the
//! estimate and the override.
//!
//! The caps (documented in `ambkit --help` and docs/model-format.md):
//!
//! | what                                                   | default cap        | override                 |
//! |--------------------------------------------------------|--------------------|--------------------------|
//! | estimated memory of a command's results                | 4 GiB (or half the address-space limit, `ulimit -v`, if lower) | `--max-memory SIZE`, `--no-limits` |
//! | design-search candidates                               | 10 000 000         | `--no-limits`            |
//! | simulation steps (duration / step or sample time)      | 100 000 000        | `--no-limits`            |
//! | output samples of a simulation                         | by memory          | `--max-memory`           |
//! | dense linear-algebra work (points x n^3 of a sweep)    | 1e13 operations    | `--no-limits`            |
//! | coil field evaluations (quadrature nodes x coils)      | 200 000            | `--no-limits`            |
//! | load-capacity work (estimated operations, setup and every search node) | 3e10 | `--no-limits`    |
//! | text on stdout (a JSON document or a table)            | 32 MiB             | `--no-limits`            |
//!
//! The stdout cap holds for `--json` and for the human tables alike: a result too big
//! to read on a terminal or to parse in one piece (`lti bode --points 10000000`) is
//! refused before it is computed; the options that write files (`--csv`, `--plot`,
//! `--out`) are only bound by the memory cap.
//!
//! The estimates are deliberately rough (the dominant arrays and loops, not every
//! allocation): they exist to refuse `--points 1000000000` in a millisecond instead
//! of failing after an hour or exhausting the machine's memory.

use std::sync::OnceLock;

use ambkit_model::input::describe_size;

use crate::error::CliError;

/// Default memory cap: 4 GiB.
pub const DEFAULT_MAX_MEMORY: u64 = 4 << 30;
/// Largest number of design-search candidates without `--no-limits`.
pub const MAX_CANDIDATES: f64 = 1e7;
/// Largest number of simulation steps without `--no-limits`.
pub const MAX_STEPS: f64 = 1e8;
/// Largest dense linear-algebra work (floating-point operations) without `--no-limits`.
pub const MAX_OPERATIONS: f64 = 1e13;
/// Largest text on stdout (bytes, estimated) without `--no-limits`.
pub const MAX_STDOUT: f64 = 32.0 * 1024.0 * 1024.0;
/// Most coil field evaluations (a coil's field and its derivatives at one quadrature
/// node, some 30 us each) without `--no-limits`: about 6 s, 50 times the default
/// quadrature of the example's eight coils.
pub const MAX_FIELD_EVALUATIONS: f64 = 2e5;

/// Largest estimated work of a load-capacity computation (`actuator capacity`, the
/// report's capacity section) without `--no-limits`: the setup's eliminations and
/// every branch-and-bound node, counted by the magnetics crate as it goes. About 15 s
/// of a large network's nodes; a stator of up to 20 poles needs a few percent of it.
pub const MAX_CAPACITY_WORK: f64 = 3e10;

/// The load-capacity work limit in force: [`MAX_CAPACITY_WORK`], or none with
/// `--no-limits`.
pub fn capacity_work() -> Option<f64> {
    current().work.then_some(MAX_CAPACITY_WORK)
}

/// The caps in force for this run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Memory cap in bytes; `None` with `--no-limits`.
    pub max_memory: Option<u64>,
    /// Whether the memory cap is half the process's address-space limit (lower than
    /// [`DEFAULT_MAX_MEMORY`]), for messages.
    pub from_address_space: bool,
    /// Whether the work caps apply (false with `--no-limits`).
    pub work: bool,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_memory: Some(DEFAULT_MAX_MEMORY),
            from_address_space: false,
            work: true,
        }
    }
}

/// The soft address-space limit of this process (`ulimit -v`, `prlimit --as`) in
/// bytes, from `/proc/self/limits`; `None` when unlimited or unknown (not Linux).
pub fn address_space_limit() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/limits").ok()?;
    let rest = text
        .lines()
        .find_map(|l| l.strip_prefix("Max address space"))?;
    rest.split_whitespace().next()?.parse().ok()
}

/// The default memory cap: [`DEFAULT_MAX_MEMORY`], or half of `address_space` (the
/// process's address-space limit) when that is lower, so that a command refuses what
/// the limit would let fail mid-run (the other half is for code, stacks, thread
/// arenas and what the estimates leave out). Also whether the limit decided.
pub fn default_max_memory(address_space: Option<u64>) -> (u64, bool) {
    match address_space {
        Some(limit) if limit / 2 < DEFAULT_MAX_MEMORY => (limit / 2, true),
        _ => (DEFAULT_MAX_MEMORY, false),
    }
}

static LIMITS: OnceLock<Limits> = OnceLock::new();

/// Sets the caps of this run from the global options (once, in `main`).
pub fn configure(max_memory: Option<&str>, no_limits: bool) -> Result<(), CliError> {
    let limits = if no_limits {
        Limits {
            max_memory: None,
            from_address_space: false,
            work: false,
        }
    } else {
        let (max, from_address_space) = match max_memory {
            Some(text) => (parse_size(text)?, false),
            None => default_max_memory(address_space_limit()),
        };
        Limits {
            max_memory: Some(max),
            from_address_space,
            work: true,
        }
    };
    // The dense checks of the domain crates (which estimate what the CLI cannot up
    // front: rotor matrices, eigensolver workspaces) refuse above the same cap.
    if let Some(max) = limits.max_memory {
        ambkit_lti::memory::lower_memory_limit(max);
    }
    // A second call (none in the binary) keeps the first caps.
    let _ = LIMITS.set(limits);
    Ok(())
}

fn current() -> Limits {
    LIMITS.get().copied().unwrap_or_default()
}

/// Reads a memory size: bytes, or a number with a unit (`"8 GiB"`, `"500 MB"`,
/// `"2G"`; k, M, G, T are powers of 1000, Ki, Mi, Gi, Ti powers of 1024).
pub fn parse_size(text: &str) -> Result<u64, CliError> {
    let bad = || {
        CliError::argument(
            format!("--max-memory {text:?} is not a memory size"),
            "write a size such as --max-memory \"8 GiB\", --max-memory 500MB or a number of bytes",
        )
    };
    let t = text.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '_' || c == 'e' || c == 'E'))
        .unwrap_or(t.len());
    // "1e9" is a number; "1 EiB" is not supported, so an 'e' is always an exponent.
    let (number, unit) = t.split_at(split);
    let value: f64 = number.replace('_', "").parse().map_err(|_| bad())?;
    let factor: f64 = match unit.trim().trim_end_matches(['B', 'b']) {
        "" => 1.0,
        "k" | "K" => 1e3,
        "M" => 1e6,
        "G" => 1e9,
        "T" => 1e12,
        "Ki" | "ki" => 1024.0,
        "Mi" => 1024.0 * 1024.0,
        "Gi" => 1024.0 * 1024.0 * 1024.0,
        "Ti" => 1024.0 * 1024.0 * 1024.0 * 1024.0,
        _ => return Err(bad()),
    };
    let bytes = value * factor;
    if !bytes.is_finite() || bytes < 1.0 {
        return Err(bad());
    }
    Ok(bytes.min(u64::MAX as f64) as u64)
}

/// Work a command asks for, counted in its own unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Work {
    /// Design-search candidates, each a full sizing sequence.
    Candidates(f64),
    /// Simulation steps.
    Steps(f64),
    /// Floating-point operations of dense linear algebra.
    Operations(f64),
    /// Evaluations of a coil's field and its derivatives at one point.
    FieldEvaluations(f64),
}

impl Work {
    fn cap(&self) -> f64 {
        match self {
            Work::Candidates(_) => MAX_CANDIDATES,
            Work::Steps(_) => MAX_STEPS,
            Work::Operations(_) => MAX_OPERATIONS,
            Work::FieldEvaluations(_) => MAX_FIELD_EVALUATIONS,
        }
    }
    fn amount(&self) -> f64 {
        match self {
            Work::Candidates(n)
            | Work::Steps(n)
            | Work::Operations(n)
            | Work::FieldEvaluations(n) => *n,
        }
    }
    fn unit(&self) -> &'static str {
        match self {
            Work::Candidates(_) => "candidates",
            Work::Steps(_) => "steps",
            Work::Operations(_) => "floating-point operations",
            Work::FieldEvaluations(_) => "coil field evaluations",
        }
    }
}

/// What one command asks for: which option sets the size (e.g. `"--points 100000000"`),
/// what it is for, and its estimated peak memory and work.
#[derive(Debug, Clone)]
pub struct Demand {
    /// The option (with its value) or model key that sets the size.
    pub option: String,
    /// What the memory or work is for, e.g. "the frequency response".
    pub what: &'static str,
    /// Estimated peak memory, bytes.
    pub bytes: f64,
    /// Estimated work, if any is worth capping.
    pub work: Option<Work>,
    /// How to ask for less, e.g. "lower --points".
    pub smaller: String,
    /// Estimated bytes printed on stdout (0 when nothing is printed).
    pub stdout: f64,
    /// The option that writes the same data to a file instead, if the command has one.
    pub file_option: Option<&'static str>,
}

impl Demand {
    /// A demand of `bytes` of memory set by `option`.
    pub fn memory(option: impl Into<String>, what: &'static str, bytes: f64) -> Self {
        let option = option.into();
        Self {
            smaller: format!("lower {}", option.split_whitespace().next().unwrap_or("it")),
            option,
            what,
            bytes,
            work: None,
            stdout: 0.0,
            file_option: None,
        }
    }

    /// Names the option that writes the data to a file instead of stdout.
    pub fn file_option(mut self, option: &'static str) -> Self {
        self.file_option = Some(option);
        self
    }

    /// Adds the text it prints on stdout: `numbers` numbers (as JSON or table cells,
    /// about [`PRINTED_NUMBER`] bytes each) when `printed`, nothing otherwise.
    pub fn prints(mut self, printed: bool, numbers: f64) -> Self {
        self.stdout = if printed {
            numbers * PRINTED_NUMBER
        } else {
            0.0
        };
        self
    }

    /// Adds the memory of a Bode plot of `points` frequencies and `channels` channels
    /// when `plotted`: a curve per channel in each of its two panels (magnitude,
    /// phase), each point held in axis coordinates and again, clipped, before the lines
    /// are thinned to the plot's resolution.
    pub fn bode_plot(mut self, plotted: bool, points: f64, channels: usize) -> Self {
        if plotted {
            self.bytes += points * 2.0 * channels.max(1) as f64 * PLOTTED_POINT;
        }
        self
    }

    /// Adds the work it asks for.
    pub fn work(mut self, work: Work) -> Self {
        self.work = Some(work);
        self
    }

    /// Replaces the advice on how to ask for less.
    pub fn smaller(mut self, advice: impl Into<String>) -> Self {
        self.smaller = advice.into();
        self
    }

    /// Refuses the demand when it is above a cap in force.
    pub fn check(&self) -> Result<(), CliError> {
        self.check_against(current())
    }

    fn check_against(&self, limits: Limits) -> Result<(), CliError> {
        if let Some(max) = limits.max_memory
            && (self.bytes > max as f64 || self.bytes.is_nan())
        {
            return Err(CliError::argument(
                format!(
                    "{} needs {} of memory for {}, above the {} limit{}",
                    self.option,
                    describe_bytes(self.bytes),
                    self.what,
                    describe_size(max),
                    if limits.from_address_space {
                        " (half the address-space limit of the process, ulimit -v)"
                    } else {
                        ""
                    }
                ),
                if self.bytes < 1e18 {
                    format!(
                        "{}, or raise the limit with --max-memory (e.g. --max-memory \"{}\") or lift it with --no-limits",
                        self.smaller,
                        describe_size(suggested(self.bytes))
                    )
                } else {
                    format!("{}: no machine has that much memory", self.smaller)
                },
            ));
        }
        if limits.work && (self.stdout > MAX_STDOUT || self.stdout.is_nan()) {
            return Err(CliError::argument(
                format!(
                    "{} would print {} on stdout for {}, above the {} limit of stdout",
                    self.option,
                    describe_bytes(self.stdout),
                    self.what,
                    describe_size(MAX_STDOUT as u64)
                ),
                match self.file_option {
                    Some(file) => format!(
                        "{}, write the data to a file with {file} (without --json), or lift \
                         the limit with --no-limits",
                        self.smaller
                    ),
                    None => format!("{}, or lift the limit with --no-limits", self.smaller),
                },
            ));
        }
        if let Some(work) = self.work
            && limits.work
            && (work.amount() > work.cap() || work.amount().is_nan())
        {
            return Err(CliError::argument(
                format!(
                    "{} asks for {} {} for {}, above the limit of {} {}",
                    self.option,
                    if work.amount().is_finite() {
                        format!("about {}", describe_count(work.amount()))
                    } else {
                        "infinitely many".into()
                    },
                    work.unit(),
                    self.what,
                    describe_count(work.cap()),
                    work.unit()
                ),
                format!(
                    "{}, or lift the limit with --no-limits (it may run for hours)",
                    self.smaller
                ),
            ));
        }
        Ok(())
    }
}

/// A power-of-two size that fits `bytes`.
fn suggested(bytes: f64) -> u64 {
    let mut size: u64 = 1 << 30;
    while (size as f64) < bytes && size < (1 << 62) {
        size <<= 1;
    }
    size
}

/// Bytes for messages (`"9.8 GiB"`); enormous or non-finite estimates as a power of ten.
pub fn describe_bytes(bytes: f64) -> String {
    if bytes.is_finite() && bytes < 1e18 {
        format!("about {}", describe_size(bytes.max(0.0) as u64))
    } else if bytes.is_finite() {
        format!("about {} bytes", describe_count(bytes))
    } else {
        "an unbounded amount".into()
    }
}

/// A count for messages: exact below a million, else `"1.1e9"`.
pub fn describe_count(n: f64) -> String {
    if !n.is_finite() {
        "infinitely many".into()
    } else if n < 1e6 {
        format!("{}", n.round())
    } else {
        let e = n.log10().floor();
        let m = n / 10f64.powf(e);
        if (m - m.round()).abs() < 0.05 {
            format!("{}e{e}", m.round())
        } else {
            format!("{m:.1}e{e}")
        }
    }
}

/// Bytes of one number written as text (JSON, CSV or a table cell).
const TEXT_NUMBER: f64 = 24.0;

/// Bytes of one plotted point: an optional pair in axis coordinates (24) and its
/// clipped copy (16), with the allocator's slack (measured: 110 bytes per frequency
/// of a Bode plot's two panels).
const PLOTTED_POINT: f64 = 56.0;

/// Bytes of one number printed on stdout with its separator and indentation (pretty
/// JSON puts each on its own indented line: 25 to 29 bytes; a table cell is shorter).
pub const PRINTED_NUMBER: f64 = 30.0;

/// A frequency sweep (`lti bode`, `system bode`) of `points` frequencies over
/// `channels` input-output pairs of an `states`-state model: the complex response,
/// magnitude and phase (8 + 16 + 16 bytes per value), the printed values (a
/// frequency, then magnitude and phase per channel, on stdout when `printed`), and
/// the O(n^2) per point of the Hessenberg method.
pub fn frequency_sweep(points: usize, channels: usize, states: usize, printed: bool) -> Demand {
    sweep_demand(
        format!("--points {points}"),
        points,
        channels,
        states,
        printed,
    )
}

/// [`frequency_sweep`] on the actual grid: `--points points` refined to `grid`
/// frequencies around lightly damped poles (at most 30 per pole).
pub fn frequency_grid(
    points: usize,
    grid: usize,
    channels: usize,
    states: usize,
    printed: bool,
) -> Demand {
    sweep_demand(
        format!("--points {points} ({grid} frequencies with the points added at resonances)"),
        grid,
        channels,
        states,
        printed,
    )
}

fn sweep_demand(
    option: String,
    points: usize,
    channels: usize,
    states: usize,
    printed: bool,
) -> Demand {
    let (p, c, n) = (points as f64, channels.max(1) as f64, states as f64);
    Demand::memory(
        option,
        "the frequency response",
        p * (8.0 + c * (16.0 + 16.0 + 2.0 * TEXT_NUMBER + 16.0)),
    )
    .work(Work::Operations(p * (n * n + c * n)))
    .prints(printed, p * (1.0 + 2.0 * c))
}

/// A step response (`lti step`) of `points` samples for every input-output pair
/// (printed on stdout, a time and the outputs per sample and input, when `printed`).
pub fn step_response(
    points: usize,
    inputs: usize,
    outputs: usize,
    states: usize,
    printed: bool,
) -> Demand {
    let (p, i, o, n) = (
        points as f64,
        inputs.max(1) as f64,
        outputs.max(1) as f64,
        states as f64,
    );
    Demand::memory(
        format!("--points {points}"),
        "the step responses",
        p * i * (8.0 + TEXT_NUMBER + o * (8.0 + TEXT_NUMBER)),
    )
    .work(Work::Operations(p * i * n * n))
    .prints(printed, p * i * (1.0 + o))
}

/// A time simulation keeping `samples` output samples of `numbers` values each (plus
/// their text when written as CSV or JSON), taking `steps` integration steps (`None`
/// for an adaptive integrator).
pub fn simulation(
    option: String,
    samples: f64,
    numbers: usize,
    written: bool,
    steps: Option<f64>,
) -> Demand {
    let per = numbers as f64 * (8.0 + if written { TEXT_NUMBER } else { 0.0 }) + 48.0;
    let d = Demand::memory(option, "the simulated time series", samples * per)
        .smaller("shorten --duration or lengthen --sample / --step / --sample-time");
    match steps {
        Some(n) => d.work(Work::Steps(n)),
        None => d,
    }
}

/// A design search over `candidates` candidates (keeping two objectives of each for
/// the Pareto plot when `cloud`).
pub fn design_search(file: &str, candidates: usize, cloud: bool) -> Demand {
    let n = candidates as f64;
    Demand::memory(
        format!("the [search] table of {file}"),
        "the design search",
        if cloud { n * 16.0 } else { 0.0 },
    )
    .work(Work::Candidates(n))
    .smaller("list fewer values (or smaller `count`s) in [search]")
}

/// A sweep of `points` dense problems of size `n` (an eigenvalue problem or a linear
/// solve, about 10 n^3 operations each) keeping `values` numbers per point (printed on
/// stdout, with the point's parameter, when `printed`).
pub fn dense_sweep(
    option: String,
    what: &'static str,
    points: usize,
    n: usize,
    values: usize,
    printed: bool,
) -> Demand {
    let (p, n, v) = (points as f64, n as f64, values as f64);
    Demand::memory(
        option,
        what,
        p * v * (16.0 + TEXT_NUMBER) + 4.0 * 16.0 * n * n,
    )
    .work(Work::Operations(p * 10.0 * n * n * n))
    .prints(printed, p * (v + 1.0))
}

/// The exact LGMSS model (`lgmss model --exact`): the field and its derivatives of
/// each of `coils` coils at each of the `nodes` volume quadrature nodes set by
/// `--quadrature text`.
pub fn volume_quadrature(text: &str, nodes: usize, coils: usize) -> Demand {
    let (n, c) = (nodes as f64, coils.max(1) as f64);
    Demand::memory(
        format!("--quadrature {text} ({nodes} nodes x {coils} coils)"),
        "the exact model's volume integrals",
        // Per coil and node: the wrench and its Jacobian (6 + 36 numbers) of a chunk.
        n * 3.0 * 8.0,
    )
    .work(Work::FieldEvaluations(n * c))
    .smaller("lower --quadrature (the default 8x5x12 converges for the bundled coils)")
}

/// Dense computations on the `n`-state model of `file` (`lti eig`, `lti c2d`, ...):
/// `matrices` dense `n x n` matrices at once, about `cubes` n^3 operations, and
/// `numbers` numbers printed on stdout when `printed` (the matrices of `lti c2d`).
pub fn dense_model(
    file: &std::path::Path,
    n: usize,
    matrices: f64,
    cubes: f64,
    printed: bool,
    numbers: f64,
) -> Demand {
    let nf = n as f64;
    Demand::memory(
        format!("{} ({n} states)", file.display()),
        "the dense state-space matrices",
        matrices * 8.0 * nf * nf,
    )
    .work(Work::Operations(cubes * nf * nf * nf))
    .prints(printed, numbers)
    .smaller("use a model of lower order")
}

/// Field values at `points` points (with the first and second gradients when
/// `gradients`).
pub fn field_points(points: usize, gradients: bool) -> Demand {
    let numbers = if gradients {
        3.0 + 3.0 + 9.0 + 27.0
    } else {
        6.0
    };
    Demand::memory(
        format!("--points ({points} points)"),
        "the field values",
        points as f64 * numbers * (8.0 + TEXT_NUMBER),
    )
    .smaller("give fewer points")
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, reason = "tests fail loudly by design")]

    use super::*;

    #[test]
    fn sizes_take_decimal_and_binary_units() {
        assert_eq!(parse_size("8 GiB").unwrap(), 8 << 30);
        assert_eq!(parse_size("500MB").unwrap(), 500_000_000);
        assert_eq!(parse_size("2G").unwrap(), 2_000_000_000);
        assert_eq!(parse_size("1e9").unwrap(), 1_000_000_000);
        assert_eq!(parse_size("4096").unwrap(), 4096);
        for bad in ["", "x", "-1", "0", "5 furlongs", "NaN GB"] {
            assert!(parse_size(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn demands_above_a_cap_name_the_option_estimate_and_override() {
        let limits = Limits::default();
        let d = Demand::memory("--points 100000000", "the frequency response", 10.5e9);
        let e = d.check_against(limits).unwrap_err().to_string();
        assert!(
            e.contains("--points 100000000") && e.contains("9.8 GiB"),
            "{e}"
        );
        assert!(e.contains("4 GiB limit"), "{e}");
        let off = Limits {
            max_memory: None,
            from_address_space: false,
            work: false,
        };
        d.check_against(off).unwrap();
        let w = Demand::memory("count", "the search", 1e3).work(Work::Candidates(1.1e9));
        let e = w.check_against(limits).unwrap_err().to_string();
        assert!(e.contains("1.1e9 candidates") && e.contains("1e7"), "{e}");
        w.check_against(off).unwrap();
        assert_eq!(describe_count(250_000.0), "250000");
    }

    /// Issue 11 (fuzz 939b113d1f46088a, dbad4b7136c062cf, 601ab07a2fcb5074): what a
    /// command prints on stdout is capped like its memory, for JSON and tables alike,
    /// and the message names the option, the estimate and the way out.
    #[test]
    fn stdout_above_its_cap_is_refused_unless_no_limits() {
        let limits = Limits::default();
        let big = frequency_sweep(10_000_000, 1, 2, true);
        let e = big.check_against(limits).unwrap_err().to_string();
        assert!(
            e.contains("--points 10000000") && e.contains("on stdout") && e.contains("32 MiB"),
            "{e}"
        );
        // Nothing printed (--quiet without --json): no stdout demand.
        frequency_sweep(10_000_000, 1, 2, false)
            .check_against(limits)
            .unwrap();
        frequency_sweep(400, 1, 2, true)
            .check_against(limits)
            .unwrap();
        let off = Limits {
            max_memory: None,
            from_address_space: false,
            work: false,
        };
        big.check_against(off).unwrap();
        let csv = Demand::memory("--duration 1000", "the series", 1e3)
            .prints(true, 1e8)
            .file_option("--csv FILE");
        let e = format!(
            "{:?}",
            miette::Report::new(csv.check_against(limits).unwrap_err())
        );
        assert!(e.contains("--csv FILE"), "{e}");
    }

    /// Issue 11 (fuzz 38d359e210f6396a): the exact model's quadrature is bounded by
    /// its coil field evaluations.
    #[test]
    fn a_huge_volume_quadrature_is_refused() {
        let limits = Limits::default();
        let e = volume_quadrature("1000x10x10", 100_000, 8)
            .check_against(limits)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("--quadrature 1000x10x10") && e.contains("coil field evaluations"),
            "{e}"
        );
        volume_quadrature("8x5x12", 480, 8)
            .check_against(limits)
            .unwrap();
    }

    /// The default memory cap follows a lower address-space limit (`ulimit -v`), so a
    /// command under it is refused instead of failing to allocate.
    #[test]
    fn the_default_memory_cap_is_half_a_lower_address_space_limit() {
        assert_eq!(default_max_memory(None), (DEFAULT_MAX_MEMORY, false));
        assert_eq!(
            default_max_memory(Some(u64::MAX)),
            (DEFAULT_MAX_MEMORY, false)
        );
        assert_eq!(default_max_memory(Some(2 << 30)), (1 << 30, true));
        let limits = Limits {
            max_memory: Some(1 << 30),
            from_address_space: true,
            work: true,
        };
        let e = Demand::memory("--points 9", "x", 1.5e9)
            .check_against(limits)
            .unwrap_err()
            .to_string();
        assert!(e.contains("ulimit -v"), "{e}");
    }
}
