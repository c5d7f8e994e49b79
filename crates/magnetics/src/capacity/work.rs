//! The work budget of a capacity computation: an estimate of the floating-point
//! operations spent so far (setup, then every node relaxation), checked against an
//! optional limit so that a network too large to solve in reasonable time is refused
//! with its estimate instead of running for hours.
//!
//! The estimates are the dominant terms of each step (`O(q k²)` per interior-point
//! iteration, the setup's eliminations), not a count of every operation; they bound
//! the run, they do not time it.

use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{MagneticsError, Result};

/// Operations spent and the limit.
#[derive(Debug)]
pub(super) struct WorkMeter {
    /// Estimated operations so far (saturating).
    spent: AtomicU64,
    /// The limit (`None`: unbounded).
    limit: Option<f64>,
}

impl Clone for WorkMeter {
    fn clone(&self) -> Self {
        WorkMeter {
            spent: AtomicU64::new(self.spent.load(Ordering::Relaxed)),
            limit: self.limit,
        }
    }
}

impl WorkMeter {
    pub(super) fn new(limit: Option<f64>) -> Self {
        WorkMeter {
            spent: AtomicU64::new(0),
            limit,
        }
    }

    /// Estimated operations spent so far.
    pub(super) fn spent(&self) -> f64 {
        self.spent.load(Ordering::Relaxed) as f64
    }

    /// Whether `ops` more operations fit: an error naming `what` when they do not.
    /// Nothing is charged.
    pub(super) fn afford(&self, ops: f64, what: &str) -> Result<()> {
        match self.limit {
            Some(limit) if self.spent() + ops > limit => Err(MagneticsError::WorkLimit {
                what: what.to_string(),
                estimate: self.spent() + ops,
                limit,
            }),
            _ => Ok(()),
        }
    }

    /// Charges `ops` operations; false once the limit is passed.
    pub(super) fn charge(&self, ops: f64) -> bool {
        let add = ops.clamp(0.0, u64::MAX as f64) as u64;
        let before = self.spent.fetch_add(add, Ordering::Relaxed);
        let now = before.saturating_add(add) as f64;
        self.limit.is_none_or(|limit| now <= limit)
    }

    /// Whether the limit has been passed.
    pub(super) fn exhausted(&self) -> bool {
        self.limit.is_some_and(|limit| self.spent() > limit)
    }

    /// The error of a computation stopped by the limit.
    pub(super) fn stopped(&self, what: &str) -> MagneticsError {
        MagneticsError::WorkLimit {
            what: what.to_string(),
            estimate: self.spent(),
            limit: self.limit.unwrap_or(f64::INFINITY),
        }
    }
}

/// Interior-point iterations charged per node relaxation (typically 15 to 30).
const IPM_STEPS: f64 = 30.0;

/// Estimated operations of one node of a problem with `q` blocks and `k` equalities:
/// the interior-point steps and the recovery heuristics (a projection onto the
/// equalities over the flat blocks, `O(q² k)`).
pub(super) fn node_cost(q: usize, k: usize) -> f64 {
    let (q, k) = (q as f64, k as f64);
    IPM_STEPS * (q * (k + 2.0).powi(2) + (k + 2.0).powi(3)) + q * q * (k + 16.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_meter_refuses_past_its_limit_and_an_unbounded_one_never() {
        let meter = WorkMeter::new(Some(100.0));
        assert!(meter.afford(100.0, "x").is_ok());
        assert!(meter.charge(60.0));
        assert!(matches!(
            meter.afford(50.0, "the setup"),
            Err(MagneticsError::WorkLimit { .. })
        ));
        assert!(!meter.charge(50.0));
        assert!(meter.exhausted());
        let free = WorkMeter::new(None);
        assert!(free.charge(1e30) && !free.exhausted() && free.afford(1e30, "x").is_ok());
    }
}
