//! `ambkit-fuzz`: a fuzz harness for the `ambkit` command line that runs on the
//! stable toolchain.
//!
//! It drives the real `ambkit` binary as a child process (so panics, aborts,
//! signals, hangs and memory blow-ups are all observable) on inputs drawn
//! deterministically from a seed:
//!
//! - a subcommand from the [`spec::COMMANDS`] table (every subcommand, every
//!   option), with valid and invalid option values ([`values`]);
//! - a bundled example model of a kind the command accepts ([`examples`]), mutated
//!   structurally and textually ([`mutate`]): numbers to 0, negative, NaN, inf,
//!   1e308, huge integers; keys deleted, renamed, duplicated; types swapped; tables
//!   and arrays emptied or repeated; matrices moved into corrupted `.npy`/CSV side
//!   files; truncation, byte flips, random bytes.
//!
//! Each case runs in a fresh directory under an address-space cap, a file-size cap
//! and a wall-clock cap ([`run`]); the [`oracle`]s decide failure. Failing cases
//! are shrunk and saved as regression cases ([`regress`]) that the CLI test suite
//! replays. [`known`] holds the exclusion list of the CI sample.
//!
//! Main types: [`campaign::Config`], [`campaign::Summary`], [`case::Case`],
//! [`oracle::Failure`]. It depends on no ambkit crate (the CLI is a black box).
//!
//! ```no_run
//! use ambkit_fuzz::{campaign, examples::Examples, run, values::Profile};
//! let cfg = campaign::Config {
//!     bin: "target/release/ambkit".into(),
//!     examples: Examples::load("examples".as_ref()).unwrap(),
//!     seed: 1,
//!     start: 0,
//!     count: 100,
//!     jobs: 2,
//!     caps: run::Caps::default(),
//!     limiter: run::Limiter::detect(),
//!     profile: Profile::Full,
//!     exclude_known: false,
//!     save_dir: None,
//!     saves_per_signature: 2,
//!     shrink: true,
//!     work: std::env::temp_dir().join("ambkit-fuzz"),
//!     progress: false,
//! };
//! let summary = campaign::run_campaign(&cfg);
//! print!("{}", summary.render());
//! ```

pub mod campaign;
pub mod case;
pub mod document;
pub mod examples;
pub mod known;
pub mod mutate;
pub mod npy;
pub mod oracle;
pub mod regress;
pub mod run;
pub mod spec;
pub mod values;
