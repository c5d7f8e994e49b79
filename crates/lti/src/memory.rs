//! Memory estimates for dense algorithms, checked before anything is allocated.
//!
//! A dense `n x n` matrix of `f64` takes `8 n^2` bytes, so an input that is small
//! on disk (a transfer function of order 200 000, a shaft cut into a million
//! elements) can ask for terabytes. Every ambkit routine whose storage grows
//! faster than its input estimates that storage with the size formulas below
//! and refuses, with [`LtiError::TooLarge`] naming the estimate, anything above
//! [`MEMORY_LIMIT`], instead of letting the allocator fail (an abort) or the
//! machine swap.
//!
//! The limit is a ceiling for the library, not a policy: a front end may refuse
//! much less (the CLI has its own caps), never more. A front end whose own memory
//! cap is lower hands it to every dense check of the process with
//! [`lower_memory_limit`] (the CLI does, with its `--max-memory` cap), so an
//! analysis it cannot estimate up front is still refused before it allocates.
//!
//! ```
//! use ambkit_lti::memory::{MEMORY_LIMIT, check_memory, dense_bytes};
//! assert_eq!(dense_bytes(1000, 1000), 8_000_000);
//! assert!(check_memory("a small matrix", dense_bytes(1000, 1000)).is_ok());
//! let err = check_memory("the companion matrix", dense_bytes(200_001, 200_001)).unwrap_err();
//! assert!(err.to_string().contains("320 GB"));
//! assert!(dense_bytes(200_001, 200_001) > MEMORY_LIMIT);
//! ```

use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{LtiError, Result};

/// The most working memory (bytes) one dense ambkit computation may allocate:
/// 8 GiB. Estimates above it are refused with [`LtiError::TooLarge`].
pub const MEMORY_LIMIT: u64 = 8 << 30;

/// The limit in force: [`MEMORY_LIMIT`] or what [`lower_memory_limit`] set.
static LIMIT: AtomicU64 = AtomicU64::new(MEMORY_LIMIT);

/// The front end's count of the bytes its process holds now, if it registered one.
static LIVE: std::sync::OnceLock<fn() -> u64> = std::sync::OnceLock::new();

/// Registers `probe`, the bytes the process holds right now (a counting global
/// allocator's total): every later [`check_memory`] then refuses a request that would
/// take the process past the limit, not only one larger than the limit by itself (a
/// second 800 MB matrix beside a first one under a 1 GiB cap). The first probe stays.
pub fn count_live_bytes(probe: fn() -> u64) {
    let _ = LIVE.set(probe);
}

/// The bytes the process holds, by the registered probe (0 without one).
pub fn live_bytes() -> u64 {
    LIVE.get().map_or(0, |probe| probe())
}

/// Lowers the limit of every later check in this process to `bytes` (a front
/// end's memory cap); a limit above the current one is ignored: the limit can
/// only go down.
pub fn lower_memory_limit(bytes: u64) {
    LIMIT.fetch_min(bytes, Ordering::Relaxed);
}

/// The limit of [`check_memory`]: [`MEMORY_LIMIT`] unless lowered by
/// [`lower_memory_limit`].
pub fn memory_limit() -> u64 {
    LIMIT.load(Ordering::Relaxed)
}

/// Bytes of a dense `rows x cols` matrix of `f64` (saturating, never overflows).
pub fn dense_bytes(rows: usize, cols: usize) -> u64 {
    (rows as u64)
        .saturating_mul(cols as u64)
        .saturating_mul(std::mem::size_of::<f64>() as u64)
}

/// Bytes of a dense complex (`c64`) `rows x cols` matrix (saturating).
pub fn dense_complex_bytes(rows: usize, cols: usize) -> u64 {
    dense_bytes(rows, cols).saturating_mul(2)
}

/// Bytes of a banded `n x n` matrix of `f64` with `kl` sub- and `ku`
/// superdiagonals stored for LU with partial pivoting (`2 kl + ku + 1` rows of
/// `n`), saturating.
pub fn band_bytes(n: usize, kl: usize, ku: usize) -> u64 {
    dense_bytes(n, kl.saturating_mul(2).saturating_add(ku).saturating_add(1))
}

/// Ok when `bytes`, beside what the process holds ([`live_bytes`]), is within
/// [`memory_limit`]; otherwise [`LtiError::TooLarge`]
/// naming `what` (e.g. `"the state matrix of a transfer function of order
/// 200001"`) and the estimate.
pub fn check_memory(what: impl Into<String>, bytes: u64) -> Result<()> {
    let limit = memory_limit();
    if live_bytes().saturating_add(bytes) <= limit {
        Ok(())
    } else {
        Err(LtiError::TooLarge {
            what: what.into(),
            bytes,
            limit,
        })
    }
}

/// A byte count in decimal units with three significant digits (`"320 GB"`,
/// `"8.59 GB"`, `"512 B"`), for messages.
pub fn format_bytes(bytes: u64) -> String {
    const UNITS: [&str; 7] = ["B", "kB", "MB", "GB", "TB", "PB", "EB"];
    let mut value = bytes as f64;
    let mut unit = 0;
    while value >= 1000.0 && unit + 1 < UNITS.len() {
        value /= 1000.0;
        unit += 1;
    }
    if unit == 0 {
        format!("{bytes} B")
    } else if value >= 100.0 {
        format!("{value:.0} {}", UNITS[unit])
    } else if value >= 10.0 {
        format!("{value:.1} {}", UNITS[unit])
    } else {
        format!("{value:.2} {}", UNITS[unit])
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, reason = "tests")]
    use super::*;

    #[test]
    fn sizes_saturate_and_format() {
        assert_eq!(dense_bytes(usize::MAX, usize::MAX), u64::MAX);
        assert_eq!(band_bytes(10, 2, 3), 8 * 10 * 8);
        assert_eq!(format_bytes(512), "512 B");
        assert_eq!(format_bytes(MEMORY_LIMIT), "8.59 GB");
        assert_eq!(format_bytes(320_000_000_000), "320 GB");
        let e = check_memory("x", MEMORY_LIMIT + 1).unwrap_err();
        assert!(matches!(e, LtiError::TooLarge { .. }), "{e}");
        check_memory("x", MEMORY_LIMIT).unwrap();
    }
}
