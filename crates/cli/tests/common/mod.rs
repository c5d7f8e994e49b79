//! Helpers shared by the CLI test binaries: run the real `ambkit` binary from the
//! repository root and read its JSON.
#![allow(dead_code, reason = "each test binary uses a subset")]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

/// The repository root (examples live there).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The absolute path of `examples/<relative>`.
pub fn example_file(relative: &str) -> String {
    root().join("examples").join(relative).display().to_string()
}

/// Runs `ambkit` with arguments in `dir` (colours off) and returns its output.
pub fn ambkit_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ambkit"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("the ambkit binary runs")
}

/// Runs `ambkit` from the repository root.
pub fn ambkit(args: &[&str]) -> Output {
    ambkit_in(&root(), args)
}

/// Runs a command that must succeed with JSON on stdout and returns the JSON.
pub fn json(args: &[&str]) -> Value {
    let out = ambkit(args);
    assert!(
        out.status.success(),
        "ambkit {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON and nothing else")
}

/// Runs `ambkit args --plot <tmp>/<file>`, requires success and returns its
/// stdout and the plot file's text (empty if it was not written).
#[allow(dead_code, reason = "not every test file plots")]
pub fn with_plot(args: &[&str], file: &str) -> (String, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(file);
    let mut all = args.to_vec();
    let p = path.to_str().unwrap().to_string();
    all.extend_from_slice(&["--plot", &p]);
    let out = ambkit(&all);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        std::fs::read_to_string(&path).unwrap_or_default(),
    )
}

/// A miette report with its line wrapping undone (the `│` gutter and runs of
/// whitespace made single spaces), for checking phrases that may wrap.
pub fn flat(text: &str) -> String {
    text.replace('│', " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

/// `|a - b| <= rel |b|` (with a floor so that b = 0 means a = 0).
pub fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}
