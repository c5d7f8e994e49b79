//! The fuzz harness (`crates/fuzz`, issue 11) against the real binary:
//!
//! - `fuzz_ci_sample`: the fixed-seed CI sample, 1000 generated inputs of the quick
//!   profile (every command, every option, mutated examples, random bytes) with
//!   the known-defect exclusion list of `crates/fuzz/src/known.rs` applied;
//! - `fuzz_regressions_fixed` / `fuzz_regressions_open`: every saved regression case
//!   of `crates/fuzz/regressions/` replayed with the same oracles (the open ones,
//!   which still fail today, only with `--ignored`);
//! - `every_cli_option_is_fuzzed`: the harness's command table against `--help`.
//!
//! Long runs: `cargo build --release && cargo run --release -p ambkit-fuzz -- --seed 1
//! --count 1000000` (see the README's Developing section).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use ambkit_fuzz::campaign::{self, Config};
use ambkit_fuzz::examples::Examples;
use ambkit_fuzz::regress;
use ambkit_fuzz::run::{Caps, Limiter};
use ambkit_fuzz::spec;
use ambkit_fuzz::values::Profile;

/// The CI sample's seed and size.
const CI_SEED: u64 = 11;
const CI_COUNT: u64 = 1000;

fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_ambkit"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn regressions() -> PathBuf {
    root().join("crates/fuzz/regressions")
}

#[test]
fn fuzz_ci_sample() {
    let work = tempfile::tempdir().unwrap();
    let cfg = Config {
        bin: bin(),
        examples: Examples::load(&root().join("examples")).unwrap(),
        seed: CI_SEED,
        start: 0,
        count: CI_COUNT,
        jobs: 2,
        // A generous cap: a loaded CI machine must not turn a slow run into a
        // failure; a hang still fails (and costs the sample at most this much).
        caps: Caps {
            time: Duration::from_secs(30),
            ..Caps::default()
        },
        limiter: Limiter::detect(),
        profile: Profile::Quick,
        exclude_known: true,
        save_dir: None,
        saves_per_signature: 0,
        shrink: true,
        work: work.path().to_path_buf(),
        progress: false,
    };
    let summary = campaign::run_campaign(&cfg);
    eprintln!("{}", summary.render());
    assert_eq!(summary.total, CI_COUNT);
    assert_eq!(
        summary.failed,
        0,
        "the fuzz sample found failures (reproduce one with `cargo run --release -p ambkit-fuzz -- --quick --seed {CI_SEED} --index N`):\n{}",
        summary.render()
    );
}

#[allow(clippy::unwrap_used, reason = "test helper")]
fn replay_all(open: bool) -> (Vec<String>, Vec<String>) {
    let work = tempfile::tempdir().unwrap();
    let regs = regress::load_all(&regressions()).unwrap();
    let caps = Caps::default();
    let limiter = Limiter::detect();
    let mut failing = Vec::new();
    let mut passing = Vec::new();
    // A release-only time-cap case cannot meet its cap with this unoptimized binary;
    // `ambkit-fuzz --replay` (release) replays it.
    let skipped = |r: &regress::Regression| r.release_only && cfg!(debug_assertions);
    for r in regs
        .iter()
        .filter(|r| r.open.is_some() == open && !skipped(r))
    {
        let f = regress::replay(r, &bin(), &caps, &limiter, work.path());
        let line = format!(
            "{} [{}] {}: {}",
            r.id,
            r.command,
            r.signature,
            ambkit_fuzz::case::shell_line(&r.case.argv)
        );
        if f.is_empty() {
            passing.push(line);
        } else {
            let why: Vec<String> = f
                .iter()
                .map(|x| format!("{} ({})", x.signature, x.detail))
                .collect();
            failing.push(format!("{line}\n    -> {}", why.join("; ")));
        }
    }
    (passing, failing)
}

/// Every saved case whose defect is fixed (no `open` key) must pass the oracles.
#[test]
fn fuzz_regressions_fixed() {
    let (_, failing) = replay_all(false);
    assert!(
        failing.is_empty(),
        "saved fuzz regressions fail again:\n{}",
        failing.join("\n")
    );
}

/// The saved cases of defects still open (issue 11: panics in rotor assembly,
/// Campbell and transfer functions, output writes over inputs, unbounded point
/// counts and simulation durations, error rendering); each `case.toml` names its
/// defect under `open`. Run with `cargo test -p ambkit --test fuzz -- --ignored`;
/// once a case passes, delete its `open` line so the test above guards it.
#[test]
#[ignore = "open issue-11 defects; run with --ignored to see which are fixed"]
fn fuzz_regressions_open() {
    let (passing, failing) = replay_all(true);
    eprintln!(
        "open cases now passing (delete their `open` line):\n{}",
        passing.join("\n")
    );
    assert!(
        failing.is_empty(),
        "{} open fuzz regressions still fail:\n{}",
        failing.len(),
        failing.join("\n")
    );
}

#[allow(clippy::unwrap_used, reason = "test helper")]
fn help(words: &[&str]) -> String {
    let out = Command::new(bin())
        .args(words)
        .arg("--help")
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    assert!(out.status.success(), "ambkit {words:?} --help");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn subcommands(text: &str) -> Vec<String> {
    text.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .filter(|l| l.starts_with("  ") && !l.starts_with("   "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|w| *w != "help")
        .map(str::to_string)
        .collect()
}

fn long_options(text: &str) -> Vec<String> {
    text.lines()
        .skip_while(|l| !l.starts_with("Options:"))
        .filter_map(|l| {
            let t = l.trim_start();
            let t = t
                .strip_prefix("-")
                .filter(|r| r.len() > 2 && r.as_bytes()[1] == b',')
                .map_or(t, |r| r[2..].trim_start());
            t.strip_prefix("--").map(|r| {
                let name: String = r
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '-')
                    .collect();
                format!("--{name}")
            })
        })
        .collect()
}

/// The harness's command table (`crates/fuzz/src/spec.rs`) lists every subcommand
/// and every option of the real CLI, so a new option cannot escape the fuzzer.
#[test]
fn every_cli_option_is_fuzzed() {
    let mut missing = Vec::new();
    let mut seen = 0;
    for domain in subcommands(&help(&[])) {
        let text = help(&[domain.as_str()]);
        let verbs = subcommands(&text);
        let leaves: Vec<Vec<String>> = if verbs.is_empty() {
            vec![vec![domain.clone()]]
        } else {
            verbs
                .iter()
                .map(|v| vec![domain.clone(), v.clone()])
                .collect()
        };
        for words in leaves {
            let name = words.join(" ");
            let Some(s) = spec::command(&name) else {
                missing.push(format!("command `{name}`"));
                continue;
            };
            seen += 1;
            let refs: Vec<&str> = words.iter().map(String::as_str).collect();
            let known = spec::known_options(s);
            for o in long_options(&help(&refs)) {
                if !known.contains(&o.as_str()) {
                    missing.push(format!("option `{name} {o}`"));
                }
            }
        }
    }
    assert!(
        missing.is_empty(),
        "add these to crates/fuzz/src/spec.rs: {missing:?}"
    );
    assert_eq!(
        seen,
        spec::COMMANDS.len(),
        "the table lists commands the CLI lacks"
    );
}
