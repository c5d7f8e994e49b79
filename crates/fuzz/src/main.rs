//! `ambkit-fuzz`: the long-run driver of the fuzz harness.
//!
//! ```text
//! ambkit-fuzz --seed S --count N [--jobs J] [--start I] [--bin PATH]
//!             [--examples DIR] [--save DIR | --no-save] [--mem BYTES] [--time SECS]
//!             [--fsize BYTES] [--quick] [--exclude-known] [--no-shrink]
//! ambkit-fuzz --seed S --index I [--show]     one case: run it (or print it)
//! ambkit-fuzz --replay DIR                    replay saved regression cases
//! ```
//!
//! Exit code 0 when nothing failed, 1 when something did, 2 on bad usage.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use ambkit_fuzz::campaign::{self, Config};
use ambkit_fuzz::examples::Examples;
use ambkit_fuzz::regress;
use ambkit_fuzz::run::{Caps, Limiter};
use ambkit_fuzz::values::Profile;

const USAGE: &str = "\
usage: ambkit-fuzz --seed S --count N [options]     a campaign
       ambkit-fuzz --seed S --index I [--show]      one case
       ambkit-fuzz --replay [DIR]                   replay saved regression cases

options:
  --jobs J          parallel children (default: the number of CPUs)
  --start I         first case index (default 0)
  --bin PATH        the ambkit binary (default: `ambkit` beside this program)
  --examples DIR    the example models (default: the repository's examples/)
  --save DIR        save shrunk failing cases here (default: crates/fuzz/regressions)
  --no-save         do not save failing cases
  --per-signature K save at most K cases per failure signature (default 2)
  --mem BYTES       address-space cap per child (default 2147483648 = 2 GiB; k/M/G suffixes)
  --time SECS       wall-clock cap per child (default 20)
  --fsize BYTES     largest file a child may write (default 256M)
  --quick           the CI profile (no valid-but-expensive inputs)
  --exclude-known   skip inputs of the known-defect list (as the CI sample does)
  --no-shrink       report failing cases as drawn
  --work DIR        scratch directory (default: the system temp dir)
  --show            with --index: print the case instead of running it
";

fn out(text: &str) {
    let _ = std::io::stdout().lock().write_all(text.as_bytes());
}

fn err(text: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}

fn bytes(s: &str) -> Option<u64> {
    let t = s.trim();
    let (num, mul) = match t.chars().last()? {
        'k' | 'K' => (&t[..t.len() - 1], 1u64 << 10),
        'm' | 'M' => (&t[..t.len() - 1], 1 << 20),
        'g' | 'G' => (&t[..t.len() - 1], 1 << 30),
        _ => (t, 1),
    };
    num.parse::<u64>().ok()?.checked_mul(mul)
}

struct Opts {
    seed: u64,
    count: Option<u64>,
    index: Option<u64>,
    start: u64,
    jobs: usize,
    bin: Option<PathBuf>,
    examples: PathBuf,
    save: Option<PathBuf>,
    per_signature: usize,
    caps: Caps,
    quick: bool,
    exclude_known: bool,
    shrink: bool,
    work: PathBuf,
    show: bool,
    replay: Option<PathBuf>,
}

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn parse(args: &[String]) -> Result<Opts, String> {
    let mut o = Opts {
        seed: 1,
        count: None,
        index: None,
        start: 0,
        jobs: std::thread::available_parallelism().map_or(2, |n| n.get()),
        bin: None,
        examples: repo_root().join("examples"),
        save: Some(Path::new(env!("CARGO_MANIFEST_DIR")).join("regressions")),
        per_signature: 2,
        caps: Caps::default(),
        quick: false,
        exclude_known: false,
        shrink: true,
        work: std::env::temp_dir().join(format!("ambkit-fuzz-{}", std::process::id())),
        show: false,
        replay: None,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut val = |name: &str| -> Result<String, String> {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{name} needs a value"))
        };
        let num = |name: &str, v: String| -> Result<u64, String> {
            v.parse::<u64>()
                .map_err(|_| format!("{name} {v:?}: not a whole number"))
        };
        match a.as_str() {
            "--seed" => o.seed = num(a, val(a)?)?,
            "--count" => o.count = Some(num(a, val(a)?)?),
            "--index" => o.index = Some(num(a, val(a)?)?),
            "--start" => o.start = num(a, val(a)?)?,
            "--jobs" => o.jobs = usize::try_from(num(a, val(a)?)?.max(1)).unwrap_or(1),
            "--bin" => o.bin = Some(PathBuf::from(val(a)?)),
            "--examples" => o.examples = PathBuf::from(val(a)?),
            "--save" => o.save = Some(PathBuf::from(val(a)?)),
            "--no-save" => o.save = None,
            "--per-signature" => {
                o.per_signature = usize::try_from(num(a, val(a)?)?).unwrap_or(usize::MAX);
            }
            "--mem" => {
                let v = val(a)?;
                o.caps.memory = bytes(&v).ok_or_else(|| format!("--mem {v:?}: not a size"))?;
            }
            "--fsize" => {
                let v = val(a)?;
                o.caps.file_size = bytes(&v).ok_or_else(|| format!("--fsize {v:?}: not a size"))?;
            }
            "--time" => {
                let v = val(a)?;
                let s: f64 = v
                    .parse()
                    .ok()
                    .filter(|s: &f64| s.is_finite() && *s > 0.0)
                    .ok_or_else(|| format!("--time {v:?}: not a positive number of seconds"))?;
                o.caps.time = Duration::from_secs_f64(s);
            }
            "--quick" => o.quick = true,
            "--exclude-known" => o.exclude_known = true,
            "--no-shrink" => o.shrink = false,
            "--work" => o.work = PathBuf::from(val(a)?),
            "--show" => o.show = true,
            "--replay" => {
                o.replay = Some(match it.as_slice().first() {
                    Some(d) if !d.starts_with("--") => {
                        let d = PathBuf::from(d);
                        it.next();
                        d
                    }
                    _ => Path::new(env!("CARGO_MANIFEST_DIR")).join("regressions"),
                });
            }
            "-h" | "--help" => return Err(String::new()),
            other => return Err(format!("unknown argument {other:?}")),
        }
    }
    Ok(o)
}

fn default_bin() -> Option<PathBuf> {
    let me = std::env::current_exe().ok()?;
    let p = me.parent()?.join("ambkit");
    p.is_file().then_some(p)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let o = match parse(&args) {
        Ok(o) => o,
        Err(e) => {
            if !e.is_empty() {
                err(&format!("ambkit-fuzz: {e}"));
            }
            err(USAGE);
            return ExitCode::from(if e.is_empty() { 0 } else { 2 });
        }
    };
    let Some(bin) = o.bin.clone().or_else(default_bin) else {
        err(
            "ambkit-fuzz: no ambkit binary beside this program: run `cargo build --release` first or pass --bin",
        );
        return ExitCode::from(2);
    };
    let limiter = Limiter::detect();
    if limiter == Limiter::None {
        err("ambkit-fuzz: warning: neither prlimit nor sh found: no memory cap");
    }
    if let Some(dir) = &o.replay {
        return replay(dir, &bin, &o, &limiter);
    }
    let examples = match Examples::load(&o.examples) {
        Ok(e) => e,
        Err(e) => {
            err(&format!("ambkit-fuzz: {e}"));
            return ExitCode::from(2);
        }
    };
    let profile = if o.quick {
        Profile::Quick
    } else {
        Profile::Full
    };
    let cfg = Config {
        bin,
        examples,
        seed: o.seed,
        start: o.index.unwrap_or(o.start),
        count: if o.index.is_some() {
            1
        } else {
            o.count.unwrap_or(1000)
        },
        jobs: o.jobs,
        caps: o.caps,
        limiter,
        profile,
        exclude_known: o.exclude_known,
        save_dir: o.save.clone(),
        saves_per_signature: o.per_signature,
        shrink: o.shrink,
        work: o.work.clone(),
        progress: o.index.is_none(),
    };
    if let Some(index) = o.index {
        let c = ambkit_fuzz::case::generate(&cfg.examples, o.seed, index, profile);
        let m = c.materialize(&cfg.examples);
        out(&format!(
            "case --seed {} --index {index}\ncommand: {}\nmodel:   {} ({})\n",
            o.seed,
            ambkit_fuzz::case::shell_line(&m.argv),
            c.example.as_deref().unwrap_or("-"),
            c.mutation_summary()
        ));
        if o.show {
            if let Some((name, bytes)) = m.files.first() {
                out(&format!(
                    "--- {name}\n{}\n---\n",
                    String::from_utf8_lossy(bytes)
                ));
            }
            return ExitCode::SUCCESS;
        }
        let (status, elapsed, failures) = campaign::run_case(&cfg, &c);
        out(&format!(
            "status: {status:?} in {:.3} s\n",
            elapsed.as_secs_f64()
        ));
        for f in &failures {
            out(&format!(
                "FAIL {} [{}]: {}\n",
                f.signature, f.oracle, f.detail
            ));
        }
        let _ = std::fs::remove_dir_all(&o.work);
        return if failures.is_empty() {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        };
    }
    let summary = campaign::run_campaign(&cfg);
    let _ = std::fs::remove_dir_all(&o.work);
    out(&summary.render());
    if summary.failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

fn replay(dir: &Path, bin: &Path, o: &Opts, limiter: &Limiter) -> ExitCode {
    let regs = match regress::load_all(dir) {
        Ok(r) => r,
        Err(e) => {
            err(&format!("ambkit-fuzz: {e}"));
            return ExitCode::from(2);
        }
    };
    let mut failing = 0;
    for r in &regs {
        let f = regress::replay(r, bin, &o.caps, limiter, &o.work);
        let state = if f.is_empty() { "pass" } else { "FAIL" };
        if !f.is_empty() {
            failing += 1;
        }
        let open = if r.open.is_some() { " (open)" } else { "" };
        out(&format!(
            "{state} {}{open}: {} [{}]\n",
            r.id, r.signature, r.command
        ));
        for x in &f {
            out(&format!(
                "     {} [{}]: {}\n",
                x.signature, x.oracle, x.detail
            ));
        }
    }
    let _ = std::fs::remove_dir_all(&o.work);
    out(&format!("{} cases, {failing} failing\n", regs.len()));
    if failing == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
