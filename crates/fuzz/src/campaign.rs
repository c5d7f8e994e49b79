//! A campaign: `count` cases of one seed run by `jobs` parallel children, with a
//! progress line, failures shrunk and saved, and a summary per command, per outcome
//! and per failure signature.

use std::collections::{BTreeMap, HashMap};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, mpsc};
use std::time::{Duration, Instant};

use crate::case::{self, Case};
use crate::examples::Examples;
use crate::known;
use crate::oracle::Failure;
use crate::regress;
use crate::run::{Caps, Limiter, Status};
use crate::values::Profile;

/// What a campaign runs.
#[derive(Debug, Clone)]
pub struct Config {
    /// The `ambkit` binary.
    pub bin: PathBuf,
    /// The examples.
    pub examples: Examples,
    /// The seed.
    pub seed: u64,
    /// First case index.
    pub start: u64,
    /// Number of cases.
    pub count: u64,
    /// Parallel children.
    pub jobs: usize,
    /// Caps per child.
    pub caps: Caps,
    /// Memory-cap mechanism.
    pub limiter: Limiter,
    /// Generator profile.
    pub profile: Profile,
    /// Skip the cases the known-defect list applies to.
    pub exclude_known: bool,
    /// Save failing cases here (shrunk), if set.
    pub save_dir: Option<PathBuf>,
    /// At most this many saved cases per signature (counting those already in
    /// `save_dir`).
    pub saves_per_signature: usize,
    /// Shrink failing cases before saving (or reporting) them.
    pub shrink: bool,
    /// Scratch directory for the run directories.
    pub work: PathBuf,
    /// Print a progress line on stderr.
    pub progress: bool,
}

/// Counts of one command.
#[derive(Debug, Clone, Default)]
pub struct CommandStats {
    /// Cases run.
    pub runs: u64,
    /// Exit 0.
    pub exit0: u64,
    /// Exit 1.
    pub exit1: u64,
    /// Exit 2.
    pub exit2: u64,
    /// Cases with a failure.
    pub failed: u64,
    /// Total wall time.
    pub time: Duration,
}

/// A reproducer of a failure signature.
#[derive(Debug, Clone)]
pub struct Repro {
    /// Case index (with `--seed`, reproduces the case).
    pub index: u64,
    /// The command line (after shrinking).
    pub command_line: String,
    /// The mutations (after shrinking).
    pub mutations: String,
    /// The oracle's detail.
    pub detail: String,
    /// Where it was saved.
    pub saved: Option<PathBuf>,
}

/// Failures of one signature.
#[derive(Debug, Clone)]
pub struct SignatureStats {
    /// The oracle.
    pub oracle: &'static str,
    /// Cases with this signature.
    pub count: u64,
    /// Commands it was seen with.
    pub commands: BTreeMap<String, u64>,
    /// The first (shrunk) reproducer.
    pub first: Repro,
}

/// The result of a campaign.
#[derive(Debug, Clone, Default)]
pub struct Summary {
    /// The seed.
    pub seed: u64,
    /// The quick profile was used (reproduce with `--quick`).
    pub quick: bool,
    /// Cases run.
    pub total: u64,
    /// Cases with at least one failure.
    pub failed: u64,
    /// Per command.
    pub commands: BTreeMap<String, CommandStats>,
    /// Per outcome (`exit 0`, `exit 2`, `failure`, ...).
    pub outcomes: BTreeMap<String, u64>,
    /// Per failure signature.
    pub signatures: BTreeMap<String, SignatureStats>,
    /// Cases redrawn because a known defect applied, per defect id.
    pub excluded: BTreeMap<&'static str, u64>,
    /// Wall time.
    pub elapsed: Duration,
}

impl Summary {
    /// Inputs per second.
    pub fn rate(&self) -> f64 {
        self.total as f64 / self.elapsed.as_secs_f64().max(1e-9)
    }

    /// The summary as text.
    pub fn render(&self) -> String {
        let mut s = String::new();
        s.push_str(&format!(
            "ambkit-fuzz: seed {}, {} inputs in {:.1} s ({:.1}/s), {} failing\n\n",
            self.seed,
            self.total,
            self.elapsed.as_secs_f64(),
            self.rate(),
            self.failed
        ));
        s.push_str("outcomes:\n");
        for (k, v) in &self.outcomes {
            s.push_str(&format!("  {k:<12} {v}\n"));
        }
        s.push_str(&format!(
            "\n{:<24} {:>7} {:>7} {:>7} {:>7} {:>7} {:>9}\n",
            "command", "runs", "exit 0", "exit 1", "exit 2", "failed", "mean ms"
        ));
        for (k, c) in &self.commands {
            s.push_str(&format!(
                "{k:<24} {:>7} {:>7} {:>7} {:>7} {:>7} {:>9.1}\n",
                c.runs,
                c.exit0,
                c.exit1,
                c.exit2,
                c.failed,
                c.time.as_secs_f64() * 1e3 / c.runs.max(1) as f64
            ));
        }
        if !self.excluded.is_empty() {
            s.push_str("\nredrawn (known defects, --exclude-known):\n");
            for (k, v) in &self.excluded {
                s.push_str(&format!("  {k:<28} {v}\n"));
            }
        }
        if self.signatures.is_empty() {
            s.push_str("\nno failures\n");
        } else {
            s.push_str(&format!(
                "\nfailures by signature ({}):\n",
                self.signatures.len()
            ));
            let mut sigs: Vec<_> = self.signatures.iter().collect();
            sigs.sort_by(|a, b| b.1.count.cmp(&a.1.count).then(a.0.cmp(b.0)));
            for (sig, st) in sigs {
                s.push_str(&format!("\n* {sig}  [{}]  x{}\n", st.oracle, st.count));
                let cmds: Vec<String> = st
                    .commands
                    .iter()
                    .map(|(c, n)| format!("{c} ({n})"))
                    .collect();
                s.push_str(&format!("  commands: {}\n", cmds.join(", ")));
                s.push_str(&format!(
                    "  first: ambkit-fuzz{} --seed {} --index {}\n  run:   {}\n  model: {}\n  detail: {}\n",
                    if self.quick { " --quick" } else { "" },
                    self.seed,
                    st.first.index,
                    st.first.command_line,
                    st.first.mutations,
                    st.first.detail
                ));
                if let Some(p) = &st.first.saved {
                    s.push_str(&format!("  saved: {}\n", p.display()));
                }
            }
        }
        s
    }
}

/// Cases whose files are larger than this are reported but not saved (a regression
/// directory is committed).
pub const MAX_SAVED_BYTES: usize = 256 << 10;

/// A new empty directory below `work`.
pub fn fresh_dir(work: &Path) -> PathBuf {
    static NEXT: AtomicU64 = AtomicU64::new(0);
    loop {
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let d = work.join(format!("case-{}-{n}", std::process::id()));
        match std::fs::create_dir_all(work).and_then(|()| std::fs::create_dir(&d)) {
            Ok(()) => return d,
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(_) => return d,
        }
    }
}

/// The case for `index`, redrawn (up to 64 times, with the redraw number in the
/// high bits of the stream index) while a known defect applies and
/// `exclude_known` is set.
pub fn draw(
    examples: &Examples,
    seed: u64,
    index: u64,
    profile: Profile,
    exclude_known: bool,
) -> (Case, Vec<&'static str>) {
    let mut skipped = Vec::new();
    for attempt in 0..64u64 {
        let stream = index | (attempt << 48);
        let c = case::generate(examples, seed, stream, profile);
        match known::excluded(&c) {
            Some(k) if exclude_known => skipped.push(k.id),
            _ => return (c, skipped),
        }
    }
    (case::generate(examples, seed, index, profile), skipped)
}

/// Runs one case; returns its exit status, wall time and failures.
pub fn run_case(cfg: &Config, c: &Case) -> (Status, Duration, Vec<Failure>) {
    let m = c.materialize(&cfg.examples);
    let (out, mut f) = regress::run_materialized(
        &cfg.bin,
        &m,
        &c.command,
        &cfg.caps,
        &cfg.limiter,
        &cfg.work,
        None,
    );
    // An option drawn valid but expensive (10 million points, a duration 1e4 times the
    // typical) may rightly run past the time cap within the size policy: its time cap
    // is counted as an outcome, not a failure. Every other input must finish in time.
    if c.expensive() {
        f.retain(|failure| failure.oracle != "time-cap");
    }
    (out.status, out.elapsed, f)
}

/// Drops mutations and options one at a time while the failure `signature` still
/// reproduces (at most `budget` runs).
pub fn shrink(cfg: &Config, c: &Case, signature: &str, budget: usize) -> Case {
    let mut best = c.clone();
    let mut runs = 0;
    let reproduces = |cand: &Case, runs: &mut usize| -> bool {
        *runs += 1;
        run_case(cfg, cand)
            .2
            .iter()
            .any(|f| f.signature == signature)
    };
    let mut i = best.mutations.len();
    while i > 0 && runs < budget {
        i -= 1;
        let mut cand = best.clone();
        cand.mutations.remove(i);
        if reproduces(&cand, &mut runs) {
            best = cand;
        }
    }
    let mut i = best.args.len();
    while i > 0 && runs < budget {
        i -= 1;
        let mut cand = best.clone();
        cand.args.remove(i);
        if reproduces(&cand, &mut runs) {
            best = cand;
        }
    }
    best
}

enum Msg {
    Done {
        command: String,
        status: Status,
        elapsed: Duration,
        failures: Vec<Failure>,
        repros: Vec<(String, Repro)>,
        skipped: Vec<&'static str>,
    },
}

fn existing_signatures(dir: Option<&Path>) -> HashMap<String, usize> {
    let mut m = HashMap::new();
    if let Some(d) = dir {
        if let Ok(regs) = regress::load_all(d) {
            for r in regs {
                *m.entry(r.signature).or_insert(0) += 1;
            }
        }
    }
    m
}

/// Runs the campaign.
pub fn run_campaign(cfg: &Config) -> Summary {
    let start = Instant::now();
    let next = AtomicU64::new(0);
    let seen: Mutex<HashMap<String, usize>> = Mutex::new(HashMap::new());
    let saved: Mutex<HashMap<String, usize>> =
        Mutex::new(existing_signatures(cfg.save_dir.as_deref()));
    let (tx, rx) = mpsc::channel::<Msg>();
    let mut summary = Summary {
        seed: cfg.seed,
        quick: cfg.profile == Profile::Quick,
        ..Summary::default()
    };
    std::thread::scope(|scope| {
        for _ in 0..cfg.jobs.max(1) {
            let tx = tx.clone();
            let next = &next;
            let seen = &seen;
            let saved = &saved;
            scope.spawn(move || {
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    if k >= cfg.count {
                        break;
                    }
                    let index = cfg.start + k;
                    let (c, skipped) = draw(
                        &cfg.examples,
                        cfg.seed,
                        index,
                        cfg.profile,
                        cfg.exclude_known,
                    );
                    let (status, elapsed, failures) = run_case(cfg, &c);
                    let mut repros = Vec::new();
                    for f in &failures {
                        let first = {
                            let mut s = seen.lock().unwrap_or_else(|e| e.into_inner());
                            let n = s.entry(f.signature.clone()).or_insert(0);
                            *n += 1;
                            *n == 1
                        };
                        if !first {
                            continue;
                        }
                        let budget = if f.oracle == "time-cap" { 6 } else { 40 };
                        let small = if cfg.shrink {
                            shrink(cfg, &c, &f.signature, budget)
                        } else {
                            c.clone()
                        };
                        let m = small.materialize(&cfg.examples);
                        let mut saved_at = None;
                        if let Some(dir) = &cfg.save_dir {
                            let may = {
                                let mut s = saved.lock().unwrap_or_else(|e| e.into_inner());
                                let n = s.entry(f.signature.clone()).or_insert(0);
                                let ok = *n < cfg.saves_per_signature;
                                if ok {
                                    *n += 1;
                                }
                                ok
                            };
                            let size: usize = m.files.iter().map(|(_, b)| b.len()).sum();
                            if may && size <= MAX_SAVED_BYTES {
                                let found = format!(
                                    "ambkit-fuzz --seed {} --index {} ({})",
                                    cfg.seed,
                                    small.index,
                                    small.mutation_summary()
                                );
                                saved_at =
                                    regress::save(dir, &c.command, &m, f, &found).ok().flatten();
                            }
                        }
                        repros.push((
                            f.signature.clone(),
                            Repro {
                                index: small.index,
                                command_line: case::shell_line(&m.argv),
                                mutations: small.mutation_summary(),
                                detail: f.detail.clone(),
                                saved: saved_at,
                            },
                        ));
                    }
                    let _ = tx.send(Msg::Done {
                        command: c.command.clone(),
                        status,
                        elapsed,
                        failures,
                        repros,
                        skipped,
                    });
                }
            });
        }
        drop(tx);
        let tty = std::io::stderr().is_terminal();
        let mut last = Instant::now();
        for msg in rx {
            let Msg::Done {
                command,
                status,
                elapsed,
                failures,
                repros,
                skipped,
            } = msg;
            summary.total += 1;
            for s in skipped {
                *summary.excluded.entry(s).or_insert(0) += 1;
            }
            let st = summary.commands.entry(command.clone()).or_default();
            st.runs += 1;
            st.time += elapsed;
            let outcome = match status {
                Status::Exited(0) => {
                    st.exit0 += 1;
                    "exit 0".to_string()
                }
                Status::Exited(1) => {
                    st.exit1 += 1;
                    "exit 1".to_string()
                }
                Status::Exited(2) => {
                    st.exit2 += 1;
                    "exit 2".to_string()
                }
                Status::Exited(c) => format!("exit {c}"),
                Status::Signaled(s) => format!("signal {s}"),
                Status::TimedOut => "time-cap".to_string(),
                Status::SpawnFailed => "spawn failed".to_string(),
            };
            *summary.outcomes.entry(outcome).or_insert(0) += 1;
            if !failures.is_empty() {
                st.failed += 1;
                summary.failed += 1;
                *summary.outcomes.entry("failing".into()).or_insert(0) += 1;
            }
            for f in &failures {
                let e = summary
                    .signatures
                    .entry(f.signature.clone())
                    .or_insert_with(|| SignatureStats {
                        oracle: f.oracle,
                        count: 0,
                        commands: BTreeMap::new(),
                        first: Repro {
                            index: 0,
                            command_line: String::new(),
                            mutations: String::new(),
                            detail: f.detail.clone(),
                            saved: None,
                        },
                    });
                e.count += 1;
                *e.commands.entry(command.clone()).or_insert(0) += 1;
            }
            for (sig, r) in repros {
                if let Some(e) = summary.signatures.get_mut(&sig) {
                    e.first = r;
                }
            }
            if cfg.progress && last.elapsed() > Duration::from_secs(if tty { 1 } else { 30 }) {
                last = Instant::now();
                let line = format!(
                    "[{}/{}] {:.1}/s, {} failing, {} signatures",
                    summary.total,
                    cfg.count,
                    summary.total as f64 / start.elapsed().as_secs_f64().max(1e-9),
                    summary.failed,
                    summary.signatures.len()
                );
                let mut err = std::io::stderr().lock();
                let _ = if tty {
                    write!(err, "\r{line}   ")
                } else {
                    writeln!(err, "{line}")
                };
            }
        }
        if cfg.progress && tty {
            let _ = writeln!(std::io::stderr());
        }
    });
    summary.elapsed = start.elapsed();
    summary
}
