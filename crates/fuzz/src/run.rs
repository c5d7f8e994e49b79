//! Running one materialized case as a capped child process.
//!
//! The child is the real `ambkit` binary, started through `prlimit` (util-linux)
//! with an address-space cap (`--as`), a file-size cap (`--fsize`) and no core
//! dumps; where `prlimit` is missing, through `sh -c 'ulimit -v ...; exec ...'`.
//! The wall-clock cap is enforced here: the child is killed when it runs over.
//! stdout and stderr are drained by threads and kept up to a byte cap.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::case::Materialized;

/// Resource caps of one child.
#[derive(Debug, Clone, Copy)]
pub struct Caps {
    /// Address-space limit in bytes (`prlimit --as`). Default 2 GiB.
    pub memory: u64,
    /// Wall-clock limit. Default 20 s.
    pub time: Duration,
    /// Largest file the child may write (`prlimit --fsize`). Default 256 MiB.
    pub file_size: u64,
    /// Bytes of stdout (and of stderr) kept; more is an output-cap failure.
    /// Default 64 MiB.
    pub output: usize,
}

impl Default for Caps {
    fn default() -> Caps {
        Caps {
            memory: 2 << 30,
            time: Duration::from_secs(20),
            file_size: 256 << 20,
            output: 64 << 20,
        }
    }
}

/// How the memory cap is applied.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Limiter {
    /// `prlimit` at this path.
    Prlimit(PathBuf),
    /// `sh -c 'ulimit ...'`.
    Shell,
    /// No memory cap (neither is available).
    None,
}

impl Limiter {
    /// Finds `prlimit` on PATH (or in /usr/bin, /bin), else `sh`.
    pub fn detect() -> Limiter {
        let mut dirs: Vec<PathBuf> = std::env::var_os("PATH")
            .map(|p| std::env::split_paths(&p).collect())
            .unwrap_or_default();
        dirs.extend([PathBuf::from("/usr/bin"), PathBuf::from("/bin")]);
        for d in &dirs {
            let p = d.join("prlimit");
            if p.is_file() {
                return Limiter::Prlimit(p);
            }
        }
        if dirs.iter().any(|d| d.join("sh").is_file()) {
            Limiter::Shell
        } else {
            Limiter::None
        }
    }
}

/// How the child ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Exited with this code.
    Exited(i32),
    /// Killed by this signal (not by the harness).
    Signaled(i32),
    /// Killed by the harness at the time cap.
    TimedOut,
    /// Could not be started.
    SpawnFailed,
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// How it ended.
    pub status: Status,
    /// stdout (up to the cap).
    pub stdout: Vec<u8>,
    /// stderr (up to the cap).
    pub stderr: Vec<u8>,
    /// stdout or stderr went over the output cap.
    pub output_over_cap: bool,
    /// Wall time.
    pub elapsed: Duration,
    /// CPU time of the child when the harness killed it (from /proc), if known.
    pub cpu_at_kill: Option<Duration>,
}

/// User plus system CPU time of a running process, from `/proc/<pid>/stat` (clock
/// ticks of 1/100 s, the USER_HZ of Linux).
fn cpu_time(pid: u32) -> Option<Duration> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    let rest = &stat[stat.rfind(')')? + 1..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: u64 = f.get(11)?.parse::<u64>().ok()? + f.get(12)?.parse::<u64>().ok()?;
    Some(Duration::from_millis(ticks * 10))
}

fn drain(
    mut r: impl Read + Send + 'static,
    cap: usize,
) -> std::thread::JoinHandle<(Vec<u8>, bool)> {
    std::thread::spawn(move || {
        let mut kept = Vec::new();
        let mut over = false;
        let mut buf = [0u8; 65536];
        loop {
            match r.read(&mut buf) {
                Ok(0) | Err(_) => break,
                Ok(n) => {
                    if kept.len() + n <= cap {
                        kept.extend_from_slice(&buf[..n]);
                    } else {
                        over = true;
                    }
                }
            }
        }
        (kept, over)
    })
}

/// Creates the files of `m` below `run_dir` (which must exist).
///
/// # Errors
/// On a file-system error.
pub fn prepare(run_dir: &Path, m: &Materialized) -> std::io::Result<()> {
    for d in &m.dirs {
        std::fs::create_dir_all(run_dir.join(d))?;
    }
    for (name, bytes) in &m.files {
        let p = run_dir.join(name);
        if let Some(parent) = p.parent() {
            std::fs::create_dir_all(parent)?;
        }
        std::fs::write(p, bytes)?;
    }
    Ok(())
}

/// Runs `bin` with `argv` in `run_dir` under `caps`.
pub fn run(
    bin: &Path,
    argv: &[String],
    run_dir: &Path,
    caps: &Caps,
    limiter: &Limiter,
) -> RunOutput {
    let mut cmd = match limiter {
        Limiter::Prlimit(p) => {
            let mut c = Command::new(p);
            c.arg(format!("--as={}", caps.memory))
                .arg(format!("--fsize={}", caps.file_size))
                .arg("--core=0")
                .arg("--")
                .arg(bin)
                .args(argv);
            c
        }
        Limiter::Shell => {
            let mut c = Command::new("sh");
            c.arg("-c")
                .arg(format!(
                    "ulimit -v {} && ulimit -f {} && ulimit -c 0 && exec \"$0\" \"$@\"",
                    caps.memory / 1024,
                    caps.file_size / 512
                ))
                .arg(bin)
                .args(argv);
            c
        }
        Limiter::None => {
            let mut c = Command::new(bin);
            c.args(argv);
            c
        }
    };
    cmd.current_dir(run_dir)
        .env_clear()
        .env("NO_COLOR", "1")
        .env("LANG", "C")
        // Function names in the backtrace name the ambkit frame of a panic inside
        // the standard library or a dependency.
        .env("RUST_BACKTRACE", "1")
        .env("HOME", run_dir)
        .env("TMPDIR", run_dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let start = Instant::now();
    let mut child = match cmd.spawn() {
        Ok(c) => c,
        Err(e) => {
            return RunOutput {
                status: Status::SpawnFailed,
                stdout: Vec::new(),
                stderr: format!("cannot start {}: {e}", bin.display()).into_bytes(),
                output_over_cap: false,
                elapsed: start.elapsed(),
                cpu_at_kill: None,
            };
        }
    };
    let out = child.stdout.take().map(|s| drain(s, caps.output));
    let err = child.stderr.take().map(|s| drain(s, caps.output));
    let mut sleep = Duration::from_micros(200);
    let mut cpu_at_kill = None;
    let status = loop {
        match child.try_wait() {
            Ok(Some(st)) => {
                use std::os::unix::process::ExitStatusExt;
                break match (st.code(), st.signal()) {
                    (Some(c), _) => Status::Exited(c),
                    (None, Some(s)) => Status::Signaled(s),
                    (None, None) => Status::Exited(-1),
                };
            }
            Ok(None) => {}
            Err(_) => break Status::SpawnFailed,
        }
        if start.elapsed() > caps.time {
            cpu_at_kill = cpu_time(child.id());
            let _ = child.kill();
            let _ = child.wait();
            break Status::TimedOut;
        }
        std::thread::sleep(sleep);
        sleep = (sleep * 2).min(Duration::from_millis(5));
    };
    let elapsed = start.elapsed();
    let (stdout, o1) = out.and_then(|h| h.join().ok()).unwrap_or_default();
    let (stderr, o2) = err.and_then(|h| h.join().ok()).unwrap_or_default();
    RunOutput {
        status,
        stdout,
        stderr,
        output_over_cap: o1 || o2,
        elapsed,
        cpu_at_kill,
    }
}
