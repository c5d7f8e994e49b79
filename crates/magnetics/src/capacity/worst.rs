//! The worst load direction by continuous minimization of the certified capacity.
//!
//! A polar grid only brackets the minimum of the capacity over the direction. Each grid
//! local minimum within [`MARGIN`] of the smallest (at most [`CANDIDATES`] of them) is
//! refined by golden-section search over its two neighbouring grid intervals, every
//! evaluation a certified direction; the smallest capacity found is the worst direction.
//! The capacity is continuous in the direction and unimodal between neighbouring grid
//! points of a fine enough grid (a kink at an on-pole or bisector direction is fine for
//! golden section); refinement stops at [`ANGLE_TOL`].

use super::{CapacityProblem, DirectionCapacity};
use crate::error::Result;

/// Grid local minima within this relative margin of the smallest are refined.
const MARGIN: f64 = 1e-3;

/// Most grid minima refined (symmetric stators have one per symmetry image).
const CANDIDATES: usize = 4;

/// Width of the final bracket, rad.
const ANGLE_TOL: f64 = 1e-9;

impl CapacityProblem {
    /// The worst direction near the minima of `grid` (equally spaced directions from 0,
    /// as [`CapacityProblem::polar`] computes them), by golden-section search of the
    /// certified capacity between grid neighbours. Returns the grid's own minimum when
    /// the grid has fewer than three directions.
    pub fn refine_worst(&self, grid: &[DirectionCapacity]) -> Result<DirectionCapacity> {
        let n = grid.len();
        let Some(min) = grid.iter().min_by(|a, b| a.capacity.total_cmp(&b.capacity)) else {
            return Err(super::invalid("directions", 0.0, "at least 1 direction"));
        };
        if n < 3 {
            return Ok(min.clone());
        }
        let step = 2.0 * std::f64::consts::PI / n as f64;
        let margin = MARGIN * min.capacity.abs().max(self.force_scale());
        let mut candidates: Vec<usize> = (0..n)
            .filter(|&i| {
                let c = grid[i].capacity;
                c <= grid[(i + n - 1) % n].capacity
                    && c <= grid[(i + 1) % n].capacity
                    && c <= min.capacity + margin
            })
            .collect();
        candidates.sort_by(|&a, &b| grid[a].capacity.total_cmp(&grid[b].capacity));
        candidates.truncate(CANDIDATES);
        let mut best = min.clone();
        let g = (5.0_f64.sqrt() - 1.0) / 2.0;
        for i in candidates {
            let centre = grid[i].direction;
            let (mut a, mut c) = (centre - step, centre + step);
            let mut x1 = c - g * (c - a);
            let mut x2 = a + g * (c - a);
            let mut f1 = self.direction(x1)?;
            let mut f2 = self.direction(x2)?;
            while c - a > ANGLE_TOL {
                if f1.capacity <= f2.capacity {
                    c = x2;
                    x2 = x1;
                    f2 = f1;
                    x1 = c - g * (c - a);
                    f1 = self.direction(x1)?;
                } else {
                    a = x1;
                    x1 = x2;
                    f1 = f2;
                    x2 = a + g * (c - a);
                    f2 = self.direction(x2)?;
                }
            }
            for f in [f1, f2] {
                if f.capacity < best.capacity {
                    best = f;
                }
            }
        }
        best.direction = best.direction.rem_euclid(2.0 * std::f64::consts::PI);
        Ok(best)
    }
}
