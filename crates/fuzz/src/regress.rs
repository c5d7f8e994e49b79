//! Regression cases: failing inputs saved as `<dir>/<hash>/case.toml` plus the input
//! files under `<dir>/<hash>/files/`, and their replay against the binary with the
//! same oracles.
//!
//! `case.toml` keys: `signature`, `oracle`, `command`, `args` (argv after `ambkit`,
//! relative paths), `expect_exit` (the acceptable exit codes; `[1, 2]` for crashes
//! and caps), `outputs` (paths the command may write; `output_dirs` those that are
//! directories), `inputs` (files that must not change), `dirs` (empty directories to
//! create), `echo` (input strings the command may print back), `json`, `quiet`,
//! `found` (how the fuzzer found it) and, while the defect is not fixed, `open`
//! (the defect; such cases are replayed by the ignored test only). `release_only =
//! true` marks a fixed time-cap case that only an optimized binary meets (the
//! unoptimized test binary is 10-100 times slower): `ambkit-fuzz --replay` (release)
//! replays it, the debug test skips it.

use std::path::{Path, PathBuf};

use toml::{Table, Value};

use crate::case::Materialized;
use crate::oracle::{self, Failure};
use crate::run::{self, Caps, Limiter, Status};

/// A saved regression case.
#[derive(Debug, Clone)]
pub struct Regression {
    /// Its directory name (the hash).
    pub id: String,
    /// Its directory.
    pub dir: PathBuf,
    /// The signature it was saved for.
    pub signature: String,
    /// The oracle that failed.
    pub oracle: String,
    /// The command ("lti bode").
    pub command: String,
    /// Acceptable exit codes.
    pub expect_exit: Vec<i32>,
    /// The open defect, while it still fails.
    pub open: Option<String>,
    /// A fixed time-cap case that only an optimized binary meets.
    pub release_only: bool,
    /// How it was found.
    pub found: String,
    /// The materialized case (argv, files, outputs, ...).
    pub case: Materialized,
}

/// FNV-1a, 64 bit.
pub fn fnv1a(parts: &[&[u8]]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for b in *p {
            h ^= u64::from(*b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        h ^= 0xff;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

fn strings(v: &[String]) -> Value {
    Value::Array(v.iter().cloned().map(Value::String).collect())
}

/// Saves `m` (failing with `failure`) below `dir`; returns the case directory, or
/// `None` if an identical case is already saved.
///
/// # Errors
/// On a file-system error.
pub fn save(
    dir: &Path,
    command: &str,
    m: &Materialized,
    failure: &Failure,
    found: &str,
) -> std::io::Result<Option<PathBuf>> {
    let mut parts: Vec<&[u8]> = vec![failure.signature.as_bytes()];
    for a in &m.argv {
        parts.push(a.as_bytes());
    }
    for (n, b) in &m.files {
        parts.push(n.as_bytes());
        parts.push(b);
    }
    let id = format!("{:016x}", fnv1a(&parts));
    let case_dir = dir.join(&id);
    if case_dir.join("case.toml").exists() {
        return Ok(None);
    }
    std::fs::create_dir_all(case_dir.join("files"))?;
    for (n, b) in &m.files {
        let p = case_dir.join("files").join(n);
        if let Some(parent) = p.parent() {
            std::fs::create_dir_all(parent)?;
        }
        std::fs::write(p, b)?;
    }
    let mut t = Table::new();
    t.insert("signature".into(), Value::String(failure.signature.clone()));
    t.insert("oracle".into(), Value::String(failure.oracle.into()));
    t.insert("command".into(), Value::String(command.into()));
    t.insert("args".into(), strings(&m.argv));
    let expect: Vec<i64> = if failure.is_crash() {
        vec![1, 2]
    } else {
        vec![0, 1, 2]
    };
    t.insert(
        "expect_exit".into(),
        Value::Array(expect.into_iter().map(Value::Integer).collect()),
    );
    t.insert("outputs".into(), strings(&m.outputs));
    t.insert("output_dirs".into(), strings(&m.output_dirs));
    t.insert("inputs".into(), strings(&m.inputs));
    t.insert("dirs".into(), strings(&m.dirs));
    t.insert("echo".into(), strings(&m.echo));
    t.insert("json".into(), Value::Boolean(m.json));
    t.insert("quiet".into(), Value::Boolean(m.quiet));
    t.insert("lenient_outputs".into(), Value::Boolean(m.lenient_outputs));
    if let Some(model) = &m.model {
        t.insert("model".into(), Value::String(model.clone()));
    }
    t.insert("found".into(), Value::String(found.into()));
    t.insert(
        "detail".into(),
        Value::String(failure.detail.chars().take(400).collect()),
    );
    t.insert(
        "open".into(),
        Value::String(format!(
            "{} (found by ambkit-fuzz; delete this line once fixed)",
            failure.signature
        )),
    );
    let text = toml::to_string(&t).map_err(std::io::Error::other)?;
    let header = "# ambkit-fuzz regression case, replayed by crates/cli/tests/fuzz.rs.\n\
                  # Run it by hand: copy files/ to an empty directory and run `ambkit <args>` there.\n";
    std::fs::write(case_dir.join("case.toml"), format!("{header}{text}"))?;
    Ok(Some(case_dir))
}

fn str_list(t: &Table, key: &str) -> Vec<String> {
    t.get(key)
        .and_then(Value::as_array)
        .map(|a| {
            a.iter()
                .filter_map(|v| v.as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default()
}

fn read_files(root: &Path, dir: &Path, out: &mut Vec<(String, Vec<u8>)>) -> std::io::Result<()> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)?
        .flatten()
        .map(|e| e.path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            read_files(root, &p, out)?;
        } else {
            let rel = p
                .strip_prefix(root)
                .unwrap_or(&p)
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect::<Vec<_>>()
                .join("/");
            out.push((rel, std::fs::read(&p)?));
        }
    }
    Ok(())
}

/// Loads every case below `dir` (sorted by id); a missing directory holds none.
///
/// # Errors
/// A malformed `case.toml` or an unreadable file.
pub fn load_all(dir: &Path) -> Result<Vec<Regression>, String> {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return Ok(Vec::new());
    };
    let mut dirs: Vec<PathBuf> = rd
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.join("case.toml").is_file())
        .collect();
    dirs.sort();
    let mut out = Vec::new();
    for d in dirs {
        let text = std::fs::read_to_string(d.join("case.toml"))
            .map_err(|e| format!("{}: {e}", d.display()))?;
        let t: Table = text
            .parse()
            .map_err(|e| format!("{}/case.toml: {e}", d.display()))?;
        let get = |k: &str| t.get(k).and_then(Value::as_str).unwrap_or("").to_string();
        let mut files = Vec::new();
        let fdir = d.join("files");
        if fdir.is_dir() {
            read_files(&fdir, &fdir, &mut files).map_err(|e| format!("{}: {e}", d.display()))?;
        }
        let expect_exit: Vec<i32> = t
            .get("expect_exit")
            .and_then(Value::as_array)
            .map(|a| {
                a.iter()
                    .filter_map(Value::as_integer)
                    .filter_map(|i| i32::try_from(i).ok())
                    .collect()
            })
            .unwrap_or_else(|| vec![0, 1, 2]);
        let case = Materialized {
            argv: str_list(&t, "args"),
            files,
            dirs: str_list(&t, "dirs"),
            outputs: str_list(&t, "outputs"),
            output_dirs: str_list(&t, "output_dirs"),
            inputs: str_list(&t, "inputs"),
            json: t.get("json").and_then(Value::as_bool).unwrap_or(false),
            quiet: t.get("quiet").and_then(Value::as_bool).unwrap_or(false),
            model: t.get("model").and_then(Value::as_str).map(str::to_string),
            echo: str_list(&t, "echo"),
            lenient_outputs: t
                .get("lenient_outputs")
                .and_then(Value::as_bool)
                .unwrap_or(false),
        };
        out.push(Regression {
            id: d
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
            signature: get("signature"),
            oracle: get("oracle"),
            command: get("command"),
            expect_exit,
            open: t.get("open").and_then(Value::as_str).map(str::to_string),
            release_only: t
                .get("release_only")
                .and_then(Value::as_bool)
                .unwrap_or(false),
            found: get("found"),
            case,
            dir: d,
        });
    }
    Ok(out)
}

/// Runs a materialized case in a fresh directory below `work` and checks the
/// oracles; `expect_exit` adds an exit-code expectation.
pub fn run_materialized(
    bin: &Path,
    m: &Materialized,
    command: &str,
    caps: &Caps,
    limiter: &Limiter,
    work: &Path,
    expect_exit: Option<&[i32]>,
) -> (run::RunOutput, Vec<Failure>) {
    let case_dir = crate::campaign::fresh_dir(work);
    let run_dir = case_dir.join("run");
    let prepared = std::fs::create_dir_all(&run_dir).and_then(|()| run::prepare(&run_dir, m));
    if let Err(e) = prepared {
        let out = run::RunOutput {
            status: Status::SpawnFailed,
            stdout: Vec::new(),
            stderr: Vec::new(),
            output_over_cap: false,
            elapsed: std::time::Duration::ZERO,
            cpu_at_kill: None,
        };
        let f = Failure {
            oracle: "spawn",
            signature: "harness: cannot prepare the run directory".into(),
            detail: e.to_string(),
        };
        let _ = std::fs::remove_dir_all(&case_dir);
        return (out, vec![f]);
    }
    let before = oracle::snapshot(&run_dir);
    let out = run::run(bin, &m.argv, &run_dir, caps, limiter);
    let mut failures = oracle::check(m, command, &out, &before, &run_dir, &case_dir);
    if let (Some(expect), Status::Exited(c)) = (expect_exit, out.status) {
        if failures.is_empty() && !expect.contains(&c) {
            failures.push(Failure {
                oracle: "expected-exit",
                signature: format!("expected exit {expect:?}: {command}"),
                detail: format!("exit {c}"),
            });
        }
    }
    let _ = std::fs::remove_dir_all(&case_dir);
    (out, failures)
}

/// Replays a saved case.
pub fn replay(
    reg: &Regression,
    bin: &Path,
    caps: &Caps,
    limiter: &Limiter,
    work: &Path,
) -> Vec<Failure> {
    run_materialized(
        bin,
        &reg.case,
        &reg.command,
        caps,
        limiter,
        work,
        Some(&reg.expect_exit),
    )
    .1
}
