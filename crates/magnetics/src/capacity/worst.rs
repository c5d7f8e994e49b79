//! The worst load direction by continuous minimization of the certified capacity.
//!
//! A grid of directions only brackets the minimum of the capacity over the direction.
//! Each grid local minimum within [`MARGIN`] of the smallest (at most [`CANDIDATES`] of
//! them) is refined by Brent's method (parabolic steps, golden-section steps where a
//! parabola does not help) over its two neighbouring grid intervals, every evaluation a
//! certified direction; the smallest capacity found is the worst direction. The capacity
//! is continuous in the direction and unimodal between neighbouring points of a fine
//! enough grid (a kink at an on-pole or bisector direction falls back to golden
//! section); refinement stops at [`ANGLE_TOL`]. Minima that are
//! images of each other under a symmetry of the problem are refined once.

use std::f64::consts::PI;

use super::{CapacityProblem, DirectionCapacity, invalid};
use crate::error::Result;

/// Grid local minima within this relative margin of the smallest are refined.
const MARGIN: f64 = 1e-3;

/// Most grid minima refined (symmetric stators have one per symmetry image).
const CANDIDATES: usize = 4;

/// Width of the final bracket, rad.
const ANGLE_TOL: f64 = 1e-9;

impl CapacityProblem {
    /// The worst direction near the minima of `grid` (equally spaced directions from 0
    /// round the full circle, as [`CapacityProblem::polar`] computes them), by
    /// Brent minimization of the certified capacity between grid neighbours. Returns
    /// the grid's own minimum when the grid has fewer than three directions.
    pub fn refine_worst(&self, grid: &[DirectionCapacity]) -> Result<DirectionCapacity> {
        let n = grid.len();
        if n < 3 {
            return grid
                .iter()
                .min_by(|a, b| a.capacity.total_cmp(&b.capacity))
                .cloned()
                .ok_or_else(|| invalid("directions", 0.0, "at least 1 direction"));
        }
        let step = 2.0 * PI / n as f64;
        let neighbours = |i: usize| ((i + n - 1) % n, (i + 1) % n);
        let mut best = self.refine(grid, step, neighbours)?;
        best.direction = best.direction.rem_euclid(2.0 * PI);
        Ok(best)
    }

    /// The worst direction in `[from, to]` (rad, `from < to`): `samples` (>= 3) equally
    /// spaced directions including both ends, then Brent refinement of the grid
    /// minima as in [`CapacityProblem::refine_worst`]. Use it on the fundamental domain
    /// of a stator's symmetry group.
    pub fn worst_between(&self, from: f64, to: f64, samples: usize) -> Result<DirectionCapacity> {
        if !(from.is_finite() && to.is_finite() && from < to) {
            return Err(invalid(
                "direction range",
                to - from,
                "finite angles with from < to",
            ));
        }
        let samples = samples.max(3);
        let step = (to - from) / (samples - 1) as f64;
        let grid = (0..samples)
            .map(|i| self.direction(from + step * i as f64))
            .collect::<Result<Vec<_>>>()?;
        let neighbours = |i: usize| (i.saturating_sub(1), (i + 1).min(samples - 1));
        self.refine(&grid, step, neighbours)
    }

    /// Brent refinement of the grid minima; `neighbours(i)` are the grid
    /// neighbours of point `i` (the bracket is the grid point ± one `step`, clipped to the
    /// neighbours' directions at the ends of an open grid).
    fn refine(
        &self,
        grid: &[DirectionCapacity],
        step: f64,
        neighbours: impl Fn(usize) -> (usize, usize),
    ) -> Result<DirectionCapacity> {
        let Some(min) = grid.iter().min_by(|a, b| a.capacity.total_cmp(&b.capacity)) else {
            return Err(invalid("directions", 0.0, "at least 1 direction"));
        };
        let margin = MARGIN * min.capacity.abs().max(self.force_scale());
        let mut candidates: Vec<usize> = (0..grid.len())
            .filter(|&i| {
                let (a, b) = neighbours(i);
                let c = grid[i].capacity;
                c <= grid[a].capacity && c <= grid[b].capacity && c <= min.capacity + margin
            })
            .collect();
        candidates.sort_by(|&a, &b| grid[a].capacity.total_cmp(&grid[b].capacity));
        // Each minimum is bracketed by its grid neighbours. A minimum whose bracket a
        // symmetry of the problem maps onto an overlapping one already kept is the same
        // minimum seen from another image (the capacity round it is the mirror or the
        // rotation of the other's): the two brackets are merged and refined once. On a
        // stator whose symmetry does not map the grid onto itself (13 or 17 poles on a
        // 360-direction grid) the images of one minimum fall between grid points.
        let bracket = |i: usize| {
            let (ia, ib) = neighbours(i);
            let centre = grid[i].direction;
            let a = if ia == i { centre } else { centre - step };
            let c = if ib == i { centre } else { centre + step };
            (a, c)
        };
        let mut kept: Vec<(f64, f64)> = Vec::new();
        for i in candidates {
            let (a, c) = bracket(i);
            let merged = kept.iter_mut().any(|(ka, kc)| {
                let centre = 0.5 * (*ka + *kc);
                self.symmetries.iter().any(|s| {
                    // The image of i's centre, taken round the circle next to `centre`.
                    let p = s.preimage(grid[i].direction);
                    let p = centre + (p - centre + PI).rem_euclid(2.0 * PI) - PI;
                    // A reflection reverses the bracket: its wider half on both sides.
                    let w = (grid[i].direction - a).max(c - grid[i].direction);
                    let (pa, pc) = (p - w, p + w);
                    if pa <= *kc && pc >= *ka {
                        *ka = ka.min(pa);
                        *kc = kc.max(pc);
                        true
                    } else {
                        false
                    }
                })
            });
            if !merged {
                kept.push((a, c));
            }
        }
        kept.truncate(CANDIDATES);
        let mut best = min.clone();
        for (a, c) in kept {
            let found = brent_minimum(a, c, |theta| self.direction(theta))?;
            if found.capacity < best.capacity {
                best = found;
            }
        }
        // The smallest of many values, each certified to the tolerance, leans low:
        // settle the chosen one more tightly (a feasible pattern, so never below).
        if let Some(precise) = self.direction_precise(best.direction)
            && precise.capacity >= best.capacity
        {
            best = precise;
        }
        Ok(best)
    }
}

/// The smallest capacity on `[a, c]` by Brent's method: parabolic interpolation through
/// the three best points where it stays inside the bracket and shrinks it fast enough,
/// a golden-section step otherwise (so a kink costs no more than golden section, and a
/// smooth minimum converges superlinearly). Stops when the bracket is [`ANGLE_TOL`]
/// wide; returns the best evaluated direction.
fn brent_minimum(
    mut a: f64,
    mut c: f64,
    mut eval: impl FnMut(f64) -> Result<DirectionCapacity>,
) -> Result<DirectionCapacity> {
    const GOLDEN: f64 = 0.381_966_011_250_105_1; // (3 - sqrt 5) / 2
    let tol = 0.25 * ANGLE_TOL;
    let mut x = a + GOLDEN * (c - a);
    let mut best = eval(x)?;
    let (mut w, mut v) = (x, x);
    let (mut fx, mut fw, mut fv) = (best.capacity, best.capacity, best.capacity);
    // The last step and the one before it (a parabolic step must beat half of that).
    let (mut step, mut previous) = (0.0_f64, 0.0_f64);
    loop {
        let mid = 0.5 * (a + c);
        if (x - mid).abs() <= 2.0 * tol - 0.5 * (c - a) {
            return Ok(best);
        }
        let mut parabolic = false;
        if previous.abs() > tol {
            let r = (x - w) * (fx - fv);
            let q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            let mut q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            if p.abs() < (0.5 * q * previous).abs() && p > q * (a - x) && p < q * (c - x) {
                previous = step;
                step = p / q;
                let u = x + step;
                if u - a < 2.0 * tol || c - u < 2.0 * tol {
                    step = tol.copysign(mid - x);
                }
                parabolic = true;
            }
        }
        if !parabolic {
            previous = if x >= mid { a - x } else { c - x };
            step = GOLDEN * previous;
        }
        let u = if step.abs() >= tol {
            x + step
        } else {
            x + tol.copysign(step)
        };
        let found = eval(u)?;
        let fu = found.capacity;
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                c = x;
            }
            (v, fv) = (w, fw);
            (w, fw) = (x, fx);
            (x, fx) = (u, fu);
            best = found;
        } else {
            if u < x {
                a = u;
            } else {
                c = u;
            }
            if fu <= fw || w == x {
                (v, fv) = (w, fw);
                (w, fw) = (u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
}
