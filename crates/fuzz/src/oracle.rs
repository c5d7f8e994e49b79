//! The oracles: what makes a run a failure, and the signature failures are grouped
//! by.
//!
//! A run fails when any of these holds:
//!
//! | oracle | condition |
//! |---|---|
//! | `panic` | "panicked at" on stderr, or exit code 101 |
//! | `exit-code` | an exit code outside {0, 1, 2} |
//! | `signal` | killed by a signal (abort, segfault, ...) |
//! | `memory-cap` | an allocation failed under the address-space cap |
//! | `stack-overflow` | the main thread overflowed its stack |
//! | `file-size-cap` | a written file reached the file-size cap (SIGXFSZ) |
//! | `time-cap` | still running at the wall-clock cap |
//! | `output-cap` | more stdout or stderr than the output cap |
//! | `json-invalid` | `--json`, exit 0, and stdout is not one strict JSON document |
//! | `json-stdout-on-error` | `--json`, exit 1 or 2, and stdout neither empty nor JSON |
//! | `json-nonfinite` | a JSON string value spelling NaN or infinity |
//! | `human-nonfinite` | a `NaN` or `inf` token in human stdout |
//! | `quiet-stdout` | `--quiet` (without `--json`) and anything on stdout |
//! | `input-changed` | an input file (the model, a side file it names, an option's input file) changed or vanished, or another existing file no output option named |
//! | `stray-file` | a new file in the run directory that no output option named |
//! | `outside-write` | a new entry beside the run directory |
//! | `missing-output` | exit 0 but a requested output file does not exist |

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Component, Path, PathBuf};

use crate::case::Materialized;
use crate::run::{RunOutput, Status};

/// One failed oracle.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Failure {
    /// The oracle's name (see the module table).
    pub oracle: &'static str,
    /// What failures are grouped by: the oracle with a panic location, a signal, or
    /// the command.
    pub signature: String,
    /// Details for the report.
    pub detail: String,
}

impl Failure {
    /// Whether the failure is a crash or a cap (where the fixed behaviour is a clean
    /// error, exit 1 or 2).
    pub fn is_crash(&self) -> bool {
        matches!(
            self.oracle,
            "panic"
                | "exit-code"
                | "signal"
                | "memory-cap"
                | "stack-overflow"
                | "file-size-cap"
                | "time-cap"
                | "output-cap"
        )
    }
}

/// The run directory before the run.
#[derive(Debug, Clone, Default)]
pub struct Snapshot {
    /// Input files and their bytes.
    pub inputs: BTreeMap<PathBuf, Vec<u8>>,
    /// Every path below the run directory (relative).
    pub entries: BTreeSet<PathBuf>,
}

fn walk(root: &Path, dir: &Path, out: &mut BTreeSet<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if let Ok(rel) = p.strip_prefix(root) {
            out.insert(rel.to_path_buf());
        }
        // Do not follow symlinks (the command must not create any, but if it does,
        // they are listed, not walked).
        if e.file_type().is_ok_and(|t| t.is_dir()) {
            walk(root, &p, out);
        }
    }
}

/// Every path below `run_dir` with the bytes of the files.
pub fn snapshot(run_dir: &Path) -> Snapshot {
    let mut entries = BTreeSet::new();
    walk(run_dir, run_dir, &mut entries);
    let mut inputs = BTreeMap::new();
    for e in &entries {
        let p = run_dir.join(e);
        if p.is_file() {
            if let Ok(b) = std::fs::read(&p) {
                inputs.insert(e.clone(), b);
            }
        }
    }
    Snapshot { inputs, entries }
}

/// Lexically normalized relative path (`a/../b` is `b`); `None` if it leaves the
/// directory or is absolute.
pub fn normalize(p: &str) -> Option<PathBuf> {
    let mut out = PathBuf::new();
    for c in Path::new(p).components() {
        match c {
            Component::Normal(n) => out.push(n),
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    return None;
                }
            }
            Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    Some(out)
}

/// The number of `NaN`/`inf`/`infinity` tokens (letter runs, any case) in `s`.
pub fn nonfinite_tokens(s: &str) -> usize {
    s.split(|c: char| !c.is_ascii_alphabetic())
        .filter(|w| {
            w.eq_ignore_ascii_case("nan")
                || w.eq_ignore_ascii_case("inf")
                || w.eq_ignore_ascii_case("infinity")
        })
        .count()
}

/// The location of the first panic on stderr (`crates/rotor/src/x.rs:12`, the
/// column dropped, a registry prefix trimmed), and its message's first line.
pub fn panic_location(stderr: &str) -> Option<(String, String)> {
    let at = stderr.find("panicked at ")?;
    let rest = &stderr[at + "panicked at ".len()..];
    let line = rest.lines().next().unwrap_or("");
    let loc = line.trim_end_matches(':').trim();
    // file:line:col -> file:line
    let loc = match loc.rsplit_once(':') {
        Some((head, col)) if col.chars().all(|c| c.is_ascii_digit()) => head,
        _ => loc,
    };
    let loc = match loc.find("/registry/src/") {
        Some(i) => {
            let tail = &loc[i + "/registry/src/".len()..];
            tail.split_once('/').map_or(tail, |(_, t)| t)
        }
        None => loc,
    };
    let message = rest
        .lines()
        .nth(1)
        .unwrap_or("")
        .chars()
        .take(160)
        .collect::<String>();
    // A panic inside the standard library or a dependency: name the innermost
    // ambkit frame of the backtrace (function names; release builds have no lines).
    if !loc.starts_with("crates/") {
        let frame = rest
            .lines()
            .skip_while(|l| !l.starts_with("stack backtrace:"))
            .filter_map(|l| {
                let t = l.trim_start();
                let (n, name) = t.split_once(": ")?;
                n.chars().all(|c| c.is_ascii_digit()).then_some(name.trim())
            })
            .find(|name| name.starts_with("ambkit"));
        if let Some(f) = frame {
            let f = match f.rsplit_once("::h") {
                Some((head, hash)) if hash.chars().all(|c| c.is_ascii_hexdigit()) => head,
                _ => f,
            };
            let loc = loc.strip_prefix("/rustc/").map_or(loc.to_string(), |r| {
                r.split_once('/')
                    .map_or(r.to_string(), |(_, t)| t.to_string())
            });
            return Some((format!("{loc} in {f}"), message));
        }
    }
    Some((loc.to_string(), message))
}

fn signal_name(s: i32) -> &'static str {
    match s {
        4 => "SIGILL",
        6 => "SIGABRT",
        7 => "SIGBUS",
        8 => "SIGFPE",
        9 => "SIGKILL",
        11 => "SIGSEGV",
        13 => "SIGPIPE",
        15 => "SIGTERM",
        24 => "SIGXCPU",
        25 => "SIGXFSZ",
        _ => "signal",
    }
}

fn json_nonfinite(
    v: &serde_json::Value,
    echo: &[String],
    path: &mut String,
    out: &mut Vec<String>,
) {
    match v {
        serde_json::Value::String(s) => {
            let t = s.trim().trim_start_matches(['-', '+']);
            let spelled = ["nan", "inf", "infinity"]
                .iter()
                .any(|w| t.eq_ignore_ascii_case(w));
            if spelled && !echo.iter().any(|e| e == s) {
                out.push(format!("{path} = {s:?}"));
            }
        }
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                let n = path.len();
                path.push_str(&format!("[{i}]"));
                json_nonfinite(x, echo, path, out);
                path.truncate(n);
            }
        }
        serde_json::Value::Object(o) => {
            for (k, x) in o {
                let n = path.len();
                path.push('.');
                path.push_str(k);
                json_nonfinite(x, echo, path, out);
                path.truncate(n);
            }
        }
        _ => {}
    }
}

fn excerpt(b: &[u8], n: usize) -> String {
    let s = String::from_utf8_lossy(b);
    let t: String = s.chars().take(n).collect();
    if t.len() < s.len() {
        format!("{t}...")
    } else {
        t
    }
}

/// Checks one run. `command` names the command in signatures; `run_dir` is where
/// it ran, `case_dir` the directory holding `run_dir` (watched for writes outside).
pub fn check(
    m: &Materialized,
    command: &str,
    out: &RunOutput,
    before: &Snapshot,
    run_dir: &Path,
    case_dir: &Path,
) -> Vec<Failure> {
    let mut f = Vec::new();
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let mut push = |oracle: &'static str, signature: String, detail: String| {
        f.push(Failure {
            oracle,
            signature,
            detail,
        });
    };
    let panic = panic_location(&stderr);
    if let Some((loc, msg)) = &panic {
        push("panic", format!("panic at {loc}"), msg.clone());
    }
    match out.status {
        Status::SpawnFailed => push(
            "spawn",
            "harness: cannot start the binary".into(),
            excerpt(&out.stderr, 300),
        ),
        Status::TimedOut => push(
            "time-cap",
            format!("time-cap: {command}"),
            match out.cpu_at_kill {
                Some(cpu) => format!(
                    "killed after {:.1} s ({:.1} s of CPU)",
                    out.elapsed.as_secs_f64(),
                    cpu.as_secs_f64()
                ),
                None => format!("killed after {:.1} s", out.elapsed.as_secs_f64()),
            },
        ),
        Status::Signaled(s) => {
            if let Some(line) = stderr.lines().find(|l| l.contains("memory allocation of")) {
                push(
                    "memory-cap",
                    format!("memory-cap: {command}"),
                    line.trim().to_string(),
                );
            } else if stderr.contains("has overflowed its stack") {
                push(
                    "stack-overflow",
                    format!("stack-overflow: {command}"),
                    excerpt(&out.stderr, 200),
                );
            } else if s == 25 {
                push(
                    "file-size-cap",
                    format!("file-size-cap: {command}"),
                    "SIGXFSZ: a written file reached the file-size cap".into(),
                );
            } else if panic.is_none() {
                push(
                    "signal",
                    format!("signal {} ({s}): {command}", signal_name(s)),
                    excerpt(&out.stderr, 300),
                );
            }
        }
        Status::Exited(c) => {
            if !(0..=2).contains(&c) && panic.is_none() {
                push(
                    "exit-code",
                    format!("exit code {c}: {command}"),
                    excerpt(&out.stderr, 300),
                );
            }
        }
    }
    if out.output_over_cap {
        push(
            "output-cap",
            format!("output-cap: {command}"),
            format!(
                "more than the output cap on stdout or stderr ({} bytes kept)",
                out.stdout.len()
            ),
        );
    }
    let code = match out.status {
        Status::Exited(c) => Some(c),
        _ => None,
    };
    if m.json && !out.output_over_cap {
        let parsed = serde_json::from_slice::<serde_json::Value>(&out.stdout);
        match (code, parsed) {
            (Some(0), Err(e)) => push(
                "json-invalid",
                format!("json-invalid: {command}"),
                format!("{e}; stdout starts {:?}", excerpt(&out.stdout, 120)),
            ),
            (Some(1 | 2), Err(e)) if !stdout.trim().is_empty() => push(
                "json-stdout-on-error",
                format!("json-stdout-on-error: {command}"),
                format!("{e}; stdout starts {:?}", excerpt(&out.stdout, 120)),
            ),
            (_, Ok(v)) => {
                let mut bad = Vec::new();
                json_nonfinite(&v, &m.echo, &mut String::new(), &mut bad);
                if !bad.is_empty() {
                    push(
                        "json-nonfinite",
                        format!("json-nonfinite: {command}"),
                        bad.into_iter().take(5).collect::<Vec<_>>().join(", "),
                    );
                }
            }
            _ => {}
        }
    }
    if !m.json {
        let mut text = stdout.to_string();
        for e in &m.echo {
            if !e.is_empty() {
                text = text.replace(e.as_str(), " ");
            }
        }
        if nonfinite_tokens(&text) > 0 {
            let line = text
                .lines()
                .find(|l| nonfinite_tokens(l) > 0)
                .unwrap_or("")
                .trim()
                .chars()
                .take(160)
                .collect::<String>();
            push(
                "human-nonfinite",
                format!("human-nonfinite: {command}"),
                line,
            );
        }
        if m.quiet && !stdout.is_empty() {
            push(
                "quiet-stdout",
                format!("quiet-stdout: {command}"),
                excerpt(&out.stdout, 120),
            );
        }
    }
    // The file system.
    let after = snapshot(run_dir);
    // Every lexical prefix of an output path may be created on the way to it
    // (`a/../out.svg` creates `a`).
    let outputs: Vec<PathBuf> = m
        .outputs
        .iter()
        .flat_map(|o| {
            let parts: Vec<Component<'_>> = Path::new(o.as_str()).components().collect();
            (1..=parts.len())
                .filter_map(|k| {
                    normalize(&parts[..k].iter().collect::<PathBuf>().to_string_lossy())
                })
                .collect::<Vec<_>>()
        })
        .filter(|o| !o.as_os_str().is_empty())
        .collect();
    let dirs: Vec<PathBuf> = m.output_dirs.iter().filter_map(|o| normalize(o)).collect();
    let allowed = |p: &Path| {
        outputs.iter().any(|o| p == o || o.starts_with(p)) || dirs.iter().any(|d| p.starts_with(d))
    };
    let mut changed = Vec::new();
    for (p, b) in &before.inputs {
        let input = m
            .inputs
            .iter()
            .any(|i| normalize(i).as_deref() == Some(p.as_path()));
        if !input && allowed(p) {
            // An existing file the command was asked to overwrite.
            continue;
        }
        match std::fs::read(run_dir.join(p)) {
            Ok(now) if &now == b => {}
            Ok(_) => changed.push(format!("{} changed", p.display())),
            Err(_) => changed.push(format!("{} gone", p.display())),
        }
    }
    if !changed.is_empty() {
        push(
            "input-changed",
            format!("input-changed: {command}"),
            changed.join(", "),
        );
    }
    let stray: Vec<String> = after
        .entries
        .difference(&before.entries)
        .filter(|p| !allowed(p))
        .map(|p| p.display().to_string())
        .collect();
    // A child killed by the harness or by a signal cannot remove its temporary
    // files; the kill is the failure reported.
    let killed = matches!(out.status, Status::TimedOut | Status::Signaled(_));
    if !stray.is_empty() && !killed {
        push(
            "stray-file",
            format!("stray-file: {command}"),
            stray.into_iter().take(5).collect::<Vec<_>>().join(", "),
        );
    }
    let run_name = run_dir.file_name();
    let outside: Vec<String> = std::fs::read_dir(case_dir)
        .map(|rd| {
            rd.flatten()
                .map(|e| e.file_name())
                .filter(|n| Some(n.as_os_str()) != run_name)
                .map(|n| n.to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    if !outside.is_empty() {
        push(
            "outside-write",
            format!("outside-write: {command}"),
            outside.join(", "),
        );
    }
    if code == Some(0) && !m.lenient_outputs {
        let missing: Vec<String> = m
            .outputs
            .iter()
            .filter(|o| {
                normalize(o).is_some_and(|p| {
                    !p.as_os_str().is_empty()
                        && !before.entries.contains(&p)
                        && !run_dir.join(&p).exists()
                })
            })
            .cloned()
            .collect();
        if !missing.is_empty() {
            push(
                "missing-output",
                format!("missing-output: {command}"),
                missing.join(", "),
            );
        }
    }
    // No machine paths in details (they end up in saved cases).
    let run_text = run_dir.display().to_string();
    let case_text = case_dir.display().to_string();
    for x in &mut f {
        x.detail = x
            .detail
            .replace(&run_text, "<run>")
            .replace(&case_text, "<case>");
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens() {
        assert_eq!(
            nonfinite_tokens("gain margin infinite, x = NaN, y = -inf dB"),
            2
        );
        assert_eq!(nonfinite_tokens("information nanometre"), 0);
    }

    #[test]
    fn panic_locations() {
        let s = "thread 'main' panicked at crates/rotor/src/a.rs:12:5:\nindex out of bounds\n";
        let (loc, msg) = panic_location(s).unwrap();
        assert_eq!(loc, "crates/rotor/src/a.rs:12");
        assert_eq!(msg, "index out of bounds");
        let s = "thread '<unnamed>' panicked at /cargo-home/registry/src/index.crates.io-0000/faer-0.24.4/src/x.rs:3:1:\nboom";
        assert_eq!(panic_location(s).unwrap().0, "faer-0.24.4/src/x.rs:3");
        let s = "thread 'main' panicked at /rustc/abc/library/alloc/src/raw_vec.rs:28:5:\ncapacity overflow\nstack backtrace:\n   0: __rustc::rust_begin_unwind\n   1: alloc::raw_vec::capacity_overflow\n   2: ambkit_lti::margins::margins::h0123456789abcdef\n   3: ambkit::main\n";
        assert_eq!(
            panic_location(s).unwrap().0,
            "library/alloc/src/raw_vec.rs:28 in ambkit_lti::margins::margins"
        );
    }

    #[test]
    fn normalization() {
        assert_eq!(normalize("a/../out.svg"), Some(PathBuf::from("out.svg")));
        assert_eq!(normalize("./"), Some(PathBuf::new()));
        assert_eq!(normalize(".."), None);
        assert_eq!(normalize("/x"), None);
    }
}
