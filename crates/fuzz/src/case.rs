//! A fuzz case: a command line and a mutated model, drawn deterministically from
//! `(seed, index)`, and its materialized form (files and argv) that runs in a fresh
//! directory.

use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::examples::{Example, Examples};
use crate::mutate::{self, Mutation};
use crate::spec::{COMMANDS, CommandSpec, FileArg, GLOBAL_OPTIONS, ModelKind, ValueKind};
use crate::values::{self, Profile, Setup, Value};

/// How the FILE argument is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileGiven {
    /// No FILE (a command without one, or `report` of the bundled system).
    None,
    /// The (mutated) model.
    Model,
    /// A name that does not exist.
    Missing,
    /// The run directory itself (`.`).
    Directory,
    /// An empty string.
    Empty,
    /// A side file (e.g. `A.npy`) given as the model.
    SideFile,
}

/// How results are printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Human tables.
    Human,
    /// `--json`.
    Json,
    /// `--quiet`.
    Quiet,
    /// `--json --quiet`.
    JsonQuiet,
}

impl Mode {
    /// The flags of the mode.
    pub fn flags(self) -> &'static [&'static str] {
        match self {
            Mode::Human => &[],
            Mode::Json => &["--json"],
            Mode::Quiet => &["--quiet"],
            Mode::JsonQuiet => &["--json", "-q"],
        }
    }
}

/// One command-line item after the FILE.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Arg {
    /// The option (`--points`), or a bare word when `value` is `None` and the name
    /// does not start with `-`.
    pub name: String,
    /// Its value, if it takes one.
    pub value: Option<Value>,
    /// The value is a path the command writes.
    pub output: bool,
}

/// A fuzz case.
#[derive(Debug, Clone)]
pub struct Case {
    /// The campaign seed.
    pub seed: u64,
    /// The case index.
    pub index: u64,
    /// The command ("lti bode"), or "cli" for a raw argument-parser case.
    pub command: String,
    /// The words after `ambkit` for a raw case (otherwise the command's words).
    pub words: Vec<String>,
    /// The example it starts from (relative path).
    pub example: Option<String>,
    /// How FILE is given.
    pub file: FileGiven,
    /// Mutations of the model.
    pub mutations: Vec<Mutation>,
    /// Options and their values.
    pub args: Vec<Arg>,
    /// Output mode.
    pub mode: Mode,
}

/// A case ready to run: the files of the run directory and the argument vector.
#[derive(Debug, Clone, Default)]
pub struct Materialized {
    /// Arguments after the program name (relative paths).
    pub argv: Vec<String>,
    /// Files to create (relative path, bytes): the model, side files, option inputs.
    pub files: Vec<(String, Vec<u8>)>,
    /// Directories to create.
    pub dirs: Vec<String>,
    /// Paths the command may write (option values of output options).
    pub outputs: Vec<String>,
    /// The subset of `outputs` that are directories (`report --out`): anything may
    /// be written below them.
    pub output_dirs: Vec<String>,
    /// Files the command reads (the model, the side files it names, option input
    /// files): they must not change.
    pub inputs: Vec<String>,
    /// `--json` given.
    pub json: bool,
    /// `--quiet` given (and not `--json`).
    pub quiet: bool,
    /// The model file name, if one is given.
    pub model: Option<String>,
    /// Strings from the input that the command may legitimately echo.
    pub echo: Vec<String>,
    /// The outputs may be written but need not be (raw argument-parser cases, where
    /// a word after `--plot` may as well be an option).
    pub lenient_outputs: bool,
}

/// A `(seed, index)` pair mixed into one generator seed.
pub fn case_rng(seed: u64, index: u64) -> Xoshiro256PlusPlus {
    fn mix(mut z: u64) -> u64 {
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    Xoshiro256PlusPlus::seed_from_u64(mix(seed) ^ mix(index.wrapping_add(0x5555)))
}

fn weighted<'a>(rng: &mut Xoshiro256PlusPlus, cmds: &[&'a CommandSpec]) -> &'a CommandSpec {
    let total: u32 = cmds.iter().map(|c| c.weight).sum();
    let mut r = rng.random_range(0..total.max(1));
    for c in cmds {
        if r < c.weight {
            return c;
        }
        r -= c.weight;
    }
    cmds[0]
}

/// Whether the quick (CI) profile may run `command` on `example` (the few valid but
/// slow combinations excluded: the bundled-system report, the large design search).
pub fn quick_ok(command: &str, example: Option<&Example>) -> bool {
    let rel = example.map_or("", |e| e.rel.as_str());
    !(rel.ends_with("design/search.toml") && (command == "design search" || command == "report"))
}

/// Draws case `index` of campaign `seed`.
pub fn generate(examples: &Examples, seed: u64, index: u64, profile: Profile) -> Case {
    let mut rng = case_rng(seed, index);
    if rng.random_bool(0.02) {
        return raw_cli_case(&mut rng, examples, seed, index);
    }
    let cmds: Vec<&CommandSpec> = COMMANDS.iter().collect();
    let spec = weighted(&mut rng, &cmds);
    let name = spec.name();
    let kinds: &[ModelKind] = match spec.file {
        FileArg::Required(k) => k,
        FileArg::Optional => &ModelKind::ALL,
        FileArg::None => &[],
    };
    let mut example: Option<&Example> = None;
    let mut file = FileGiven::None;
    let no_file_report =
        spec.file == FileArg::Optional && profile == Profile::Full && rng.random_bool(0.05);
    let clean_file = rng.random_bool(0.15);
    if !kinds.is_empty() && !no_file_report {
        let cross = !clean_file && rng.random_bool(0.04);
        let pool: Vec<&Example> = if cross {
            examples.all.iter().collect()
        } else {
            let k = kinds[rng.random_range(0..kinds.len())];
            examples.of_kind(k)
        };
        let pool: Vec<&Example> = pool
            .into_iter()
            .filter(|e| profile == Profile::Full || quick_ok(&name, Some(e)))
            .collect();
        if !pool.is_empty() {
            example = Some(pool[rng.random_range(0..pool.len())]);
        }
        file = match rng.random_range(0..100) {
            _ if clean_file => FileGiven::Model,
            0..=91 => FileGiven::Model,
            92 | 93 => FileGiven::Missing,
            94 | 95 => FileGiven::Directory,
            96 | 97 => FileGiven::Empty,
            _ => FileGiven::SideFile,
        };
        if example.is_none() {
            file = FileGiven::Missing;
        }
    }
    // A clean case: the example as bundled and only sensible option values, to reach
    // deep into the analyses.
    let clean = clean_file;
    let mut mutations = Vec::new();
    if let Some(ex) = example.filter(|_| !clean) {
        let n = match rng.random_range(0..100) {
            0..=19 => 0,
            20..=59 => 1,
            60..=84 => rng.random_range(2..=3),
            _ => rng.random_range(4..=8),
        };
        let table: Option<toml::Table> = std::str::from_utf8(&ex.bytes)
            .ok()
            .and_then(|t| t.parse().ok());
        if let Some(table) = table {
            for k in 0..n {
                mutations.push(mutate::random_mutation(
                    &mut rng,
                    &table,
                    &ex.side_files,
                    ex.kind == ModelKind::Design,
                    profile,
                    k,
                ));
            }
        }
    }
    let model_name = example.map_or("model.toml", |e| e.file_name.as_str());
    let mut args = Vec::new();
    for o in spec.options {
        let p = if o.required {
            0.96
        } else if o.quick_always && profile == Profile::Quick {
            1.0
        } else if o.quick_always {
            0.9
        } else {
            0.35
        };
        if !rng.random_bool(p) {
            continue;
        }
        args.push(make_arg(
            &mut rng, o.name, &o.kind, example, model_name, profile, clean,
        ));
    }
    for o in GLOBAL_OPTIONS {
        if rng.random_bool(0.05) {
            args.push(make_arg(
                &mut rng, o.name, &o.kind, example, model_name, profile, clean,
            ));
        }
    }
    // --exact with its default 8x5x12 quadrature is valid but slow for the CI sample.
    if profile == Profile::Quick
        && args.iter().any(|a| a.name == "--exact")
        && !args.iter().any(|a| a.name == "--quadrature")
    {
        args.push(Arg {
            name: "--quadrature".into(),
            value: Some(Value {
                text: "2x2x4".into(),
                setup: Vec::new(),
                expensive: false,
            }),
            output: false,
        });
    }
    if args.len() > 1 && rng.random_bool(0.2) {
        for i in (1..args.len()).rev() {
            let j = rng.random_range(0..=i);
            args.swap(i, j);
        }
    }
    // Argument-parser abuse.
    match rng.random_range(0..100) {
        _ if clean => {}
        0..=2 if !spec.options.is_empty() => {
            let o = &spec.options[rng.random_range(0..spec.options.len())];
            args.push(make_arg(
                &mut rng, o.name, &o.kind, example, model_name, profile, false,
            ));
        }
        3 | 4 => args.push(Arg {
            name: [
                "--bogus",
                "-x",
                "--",
                "extra",
                "--json=yes",
                "-qq",
                "--JSON",
            ][rng.random_range(0..7)]
            .into(),
            value: None,
            output: false,
        }),
        _ => {}
    }
    let mode = if spec.json {
        match rng.random_range(0..10) {
            0..=2 => Mode::Human,
            3..=5 => Mode::Json,
            6 | 7 => Mode::Quiet,
            _ => Mode::JsonQuiet,
        }
    } else if rng.random_bool(0.5) {
        Mode::Human
    } else {
        Mode::Quiet
    };
    Case {
        seed,
        index,
        command: name,
        words: spec.words.iter().map(|w| w.to_string()).collect(),
        example: example.map(|e| e.rel.clone()),
        file,
        mutations,
        args,
        mode,
    }
}

fn make_arg(
    rng: &mut Xoshiro256PlusPlus,
    name: &str,
    kind: &ValueKind,
    example: Option<&Example>,
    model_name: &str,
    profile: Profile,
    valid: bool,
) -> Arg {
    let value = match kind {
        ValueKind::Flag => None,
        k => Some(values::value(rng, k, example, model_name, profile, valid)),
    };
    Arg {
        name: name.to_string(),
        value,
        output: matches!(kind, ValueKind::OutFile(_) | ValueKind::OutDir),
    }
}

fn raw_cli_case(rng: &mut Xoshiro256PlusPlus, examples: &Examples, seed: u64, index: u64) -> Case {
    const WORDS: &[&str] = &[
        "lti",
        "eig",
        "bode",
        "actuator",
        "analyze",
        "rotor",
        "system",
        "lgmss",
        "field",
        "report",
        "design",
        "capacity",
        "table",
        "help",
        "--help",
        "-h",
        "--version",
        "-V",
        "--json",
        "-q",
        "--quiet",
        "--",
        "-",
        "",
        "bogus",
        "--plot",
        "--points",
        "1e308",
        "nan",
        "LTI",
        "simulate",
        "--scenario",
        "modes",
    ];
    let n = rng.random_range(0..6);
    let words: Vec<String> = (0..n)
        .map(|_| WORDS[rng.random_range(0..WORDS.len())].to_string())
        .collect();
    let example = &examples.all[rng.random_range(0..examples.all.len())];
    Case {
        seed,
        index,
        command: "cli".into(),
        words,
        example: Some(example.rel.clone()),
        file: if rng.random_bool(0.5) {
            FileGiven::Model
        } else {
            FileGiven::None
        },
        mutations: Vec::new(),
        args: Vec::new(),
        mode: Mode::Human,
    }
}

fn contains(hay: &[u8], needle: &[u8]) -> bool {
    !needle.is_empty() && hay.windows(needle.len()).any(|w| w == needle)
}

fn has_nonfinite_token(s: &str) -> bool {
    crate::oracle::nonfinite_tokens(s) > 0
}

impl Case {
    /// Whether an option value was drawn valid but expensive ([`Value::expensive`]).
    pub fn expensive(&self) -> bool {
        self.args
            .iter()
            .any(|a| a.value.as_ref().is_some_and(|v| v.expensive))
    }

    /// The files and argv of this case.
    pub fn materialize(&self, examples: &Examples) -> Materialized {
        let mut m = Materialized::default();
        let example = self.example.as_deref().and_then(|r| examples.get(r));
        if let Some(ex) = example {
            let (bytes, sides) = mutate::apply(&ex.bytes, &ex.side_files, &self.mutations);
            m.inputs.push(ex.file_name.clone());
            for (name, _) in &sides {
                if contains(&bytes, name.as_bytes()) {
                    m.inputs.push(name.clone());
                }
            }
            m.files.push((ex.file_name.clone(), bytes));
            m.files.extend(sides);
            m.model = Some(ex.file_name.clone());
            m.echo.push(ex.file_name.clone());
            for mu in &self.mutations {
                if let Some(mutate::NewValue::Toml(toml::Value::String(s))) = mu.new_value() {
                    if has_nonfinite_token(s) {
                        m.echo.push(s.clone());
                    }
                }
            }
        }
        m.argv.extend(self.words.iter().cloned());
        let side_name = m.files.get(1).map(|(n, _)| n.clone());
        match self.file {
            FileGiven::None => {}
            FileGiven::Model => {
                if let Some(name) = &m.model {
                    m.argv.push(name.clone());
                }
            }
            FileGiven::Missing => m.argv.push("missing.toml".into()),
            FileGiven::Directory => m.argv.push(".".into()),
            FileGiven::Empty => m.argv.push(String::new()),
            FileGiven::SideFile => m
                .argv
                .push(side_name.unwrap_or_else(|| "missing.npy".into())),
        }
        for a in &self.args {
            m.argv.push(a.name.clone());
            if let Some(v) = &a.value {
                m.argv.push(v.text.clone());
                if has_nonfinite_token(&v.text) {
                    m.echo.push(v.text.clone());
                }
                for s in &v.setup {
                    match s {
                        Setup::Dir(d) => m.dirs.push(d.clone()),
                        Setup::File(n, b) => {
                            m.files.retain(|(x, _)| x != n);
                            m.files.push((n.clone(), b.clone()));
                            if !a.output {
                                m.inputs.push(n.clone());
                            }
                        }
                    }
                }
                if a.output {
                    m.outputs.push(v.text.clone());
                    if a.name == "--out" {
                        m.output_dirs.push(v.text.clone());
                    }
                }
            }
        }
        if self.command == "cli" {
            m.lenient_outputs = true;
            // Raw parser cases: whatever follows an output option, and the report's
            // default directory.
            for w in self.words.windows(2) {
                if ["--plot", "--csv", "--out"].contains(&w[0].as_str()) {
                    m.outputs.push(w[1].clone());
                }
            }
            if self.words.iter().any(|w| w == "report") {
                m.outputs.push("ambkit-report".into());
                m.output_dirs.push("ambkit-report".into());
            }
        }
        if self.command == "report" && !self.args.iter().any(|a| a.name == "--out") {
            m.outputs.push("ambkit-report".into());
            m.output_dirs.push("ambkit-report".into());
        }
        for f in self.mode.flags() {
            m.argv.push((*f).to_string());
        }
        m.json = matches!(self.mode, Mode::Json | Mode::JsonQuiet);
        m.quiet = self.mode == Mode::Quiet;
        m
    }

    /// The command line as a shell-quoted string (for reports).
    pub fn command_line(&self, examples: &Examples) -> String {
        shell_line(&self.materialize(examples).argv)
    }

    /// A one-line description of the mutations.
    pub fn mutation_summary(&self) -> String {
        if self.mutations.is_empty() {
            "unmutated".into()
        } else {
            self.mutations
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join("; ")
        }
    }
}

/// Quotes argv for a shell.
pub fn shell_line(argv: &[String]) -> String {
    let mut parts = vec!["ambkit".to_string()];
    for a in argv {
        let shown: String = if a.chars().count() > 80 {
            format!(
                "{}...({} chars)",
                a.chars().take(40).collect::<String>(),
                a.chars().count()
            )
        } else {
            a.clone()
        };
        let plain = !shown.is_empty()
            && shown
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_./:=,+".contains(c));
        if plain {
            parts.push(shown);
        } else {
            parts.push(format!("'{}'", shown.replace('\'', "'\\''")));
        }
    }
    parts.join(" ")
}
