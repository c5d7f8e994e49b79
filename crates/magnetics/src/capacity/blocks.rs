//! The flux blocks of a capacity problem and its separable Lagrangian dual.
//!
//! Branches whose rows of `U` are parallel move together: block `j` has one scalar
//! `ζ_j = v_j·z` and members `b_i = b0_i + g_i ζ_j`; branches that no control moves are
//! constants. The reachable block values are the column space of `V` (rows `v_j`), i.e.
//! `E ζ = 0` for the `k = q − r` rows of `E` spanning its orthogonal complement (flux
//! conservation: `k = 1` for free coils on one stator node, `k = 0` for horseshoe pairs,
//! one row per node of an iron network, `n − r` for a current law). The force is
//! diagonal in the branch densities, so each block's force is a quadratic in its `ζ`,
//! and the Lagrangian that relaxes the perpendicular force (`λ`) and the equalities
//! (`μ`) separates per block:
//!
//! `D(λ, μ) = w_u − λ w_⊥ + Σ_j max_{ζ ∈ [l_j, h_j]} (f_u,j − λ f_⊥,j)(ζ) − (Eᵀμ)_j ζ`,
//!
//! each term the closed-form maximum of a one-dimensional quadratic over an interval.
//! For any `(λ, μ)`, `D` bounds the capacity of every flux pattern whose block values lie
//! in the intervals `[l_j, h_j]` (weak duality); its minimum over `(λ, μ)` equals the
//! optimum of the convex relaxation that replaces each `ζ_j²` by a point of the convex
//! hull of the parabola over `[l_j, h_j]` ([`super::relaxation`]).

use std::sync::Arc;

use super::linalg::solve_dense_columns;
use super::work::WorkMeter;
use super::{CapacityProblem, FEAS_TOL};
use crate::current_selection::null_space;
use crate::error::Result;

/// The flux blocks of a problem.
#[derive(Debug, Clone)]
pub(super) struct Blocks {
    /// Lower end of each block's interval.
    pub(super) lo: Vec<f64>,
    /// Upper end of each block's interval.
    pub(super) hi: Vec<f64>,
    /// Per component and block: force `α ζ² + β ζ + γ`, N.
    pub(super) coef: [Vec<[f64; 3]>; 2],
    /// Force of the branches no control moves, per component, N.
    pub(super) fixed: [f64; 2],
    /// Equalities `E` (k × q, row-major, orthonormal rows).
    pub(super) e: Vec<f64>,
    /// Number of equalities.
    pub(super) k: usize,
    /// `(VᵀV)⁻¹ Vᵀ` (r × q, row-major): block values to `z`.
    to_z: Vec<f64>,
    /// The block directions `V` (q × r, row-major): `ζ = V z`.
    reps: Vec<f64>,
    /// Number of free flux directions `r`.
    r: usize,
    /// False when a constant branch or an empty block interval leaves no feasible point.
    pub(super) feasible: bool,
    /// True when the problem is invariant under `ζ → −ζ` (no offset flux: every linear
    /// force term vanishes and every interval is symmetric about 0).
    pub(super) symmetric: bool,
    /// The problem's work budget, charged by the costly heuristics.
    pub(super) work: Arc<WorkMeter>,
}

/// Largest value of `a ζ² + b ζ` on `[lo, hi]` and a maximizer.
pub(super) fn block_max(a: f64, b: f64, lo: f64, hi: f64) -> (f64, f64) {
    let vlo = (a * lo + b) * lo;
    let vhi = (a * hi + b) * hi;
    let mut best = if vhi >= vlo { (vhi, hi) } else { (vlo, lo) };
    if a < 0.0 {
        let z = -b / (2.0 * a);
        if z > lo && z < hi {
            let v = (a * z + b) * z;
            if v > best.0 {
                best = (v, z);
            }
        }
    }
    best
}

/// The problem in one direction `u` (with `p` perpendicular), every force in units of
/// the force scale (N per unit `b²`, the largest branch weight).
#[derive(Debug, Clone)]
pub(super) struct Direction {
    /// Constant force along `u` and `p` (external load plus constant branches), scaled.
    pub(super) const_u: f64,
    pub(super) const_p: f64,
    /// Block coefficients along `u` and `p`, scaled.
    pub(super) cu: Vec<[f64; 3]>,
    pub(super) cp: Vec<[f64; 3]>,
}

/// Finds, among unit vectors already seen, the first one parallel (or antiparallel) to
/// a new unit vector, `|v·w| ≥ 1 − 1e-12`, without comparing against all of them: such
/// vectors differ by at most `sqrt(2e-12)` in every coordinate, so their projections on
/// a fixed direction `w` lie within [`ParallelIndex::WINDOW`] of each other (or of each
/// other's negatives), and only the candidates in those windows of a sorted list are
/// compared. A 1000-pole network has some 2000 blocks of 1000 coordinates: the scan of
/// every block for every row was 6e9 operations.
struct ParallelIndex {
    /// The fixed projection direction (unit, no coordinate zero).
    w: Vec<f64>,
    /// `(v·w, block)` of every block so far, sorted by projection.
    sorted: Vec<(f64, usize)>,
}

impl ParallelIndex {
    /// Twice the largest projection difference of parallel unit vectors (`sqrt(2e-12)`).
    const WINDOW: f64 = 3e-6;

    fn new(r: usize) -> Self {
        // Irregular positive weights, so that no structured pair of distinct directions
        // projects alike by design (a collision only costs one extra comparison).
        let raw: Vec<f64> = (0..r)
            .map(|a| 1.0 + ((a as f64 + 1.0) * 0.618_034).fract())
            .collect();
        let norm = raw.iter().map(|x| x * x).sum::<f64>().sqrt();
        ParallelIndex {
            w: raw.iter().map(|x| x / norm).collect(),
            sorted: Vec::new(),
        }
    }

    fn projection(&self, v: &[f64]) -> f64 {
        self.w.iter().zip(v).map(|(a, b)| a * b).sum()
    }

    /// The first block (smallest index) parallel to `v`, with the dot product.
    fn find(&self, reps: &[Vec<f64>], v: &[f64]) -> Option<(usize, f64)> {
        let p = self.projection(v);
        let mut best: Option<(usize, f64)> = None;
        for centre in [p, -p] {
            let start = self
                .sorted
                .partition_point(|&(x, _)| x < centre - Self::WINDOW);
            for &(x, j) in &self.sorted[start..] {
                if x > centre + Self::WINDOW {
                    break;
                }
                if best.is_some_and(|(b, _)| b <= j) {
                    continue;
                }
                let d: f64 = reps[j].iter().zip(v).map(|(a, b)| a * b).sum();
                if d.abs() >= 1.0 - 1e-12 {
                    best = Some((j, d));
                }
            }
        }
        best
    }

    fn insert(&mut self, v: &[f64], block: usize) {
        let p = self.projection(v);
        let at = self.sorted.partition_point(|&(x, _)| x < p);
        self.sorted.insert(at, (p, block));
    }
}

impl Blocks {
    /// Groups the rows of `problem`'s basis into blocks.
    pub(super) fn new(problem: &CapacityProblem) -> Result<Blocks> {
        let (n, r) = (problem.n(), problem.r);
        let mut reps: Vec<Vec<f64>> = Vec::new();
        let mut members: Vec<Vec<(usize, f64)>> = Vec::new();
        let mut fixed = [0.0; 2];
        let mut feasible = true;
        let mut index = ParallelIndex::new(r);
        for i in 0..n {
            let row = &problem.u[i * r..(i + 1) * r];
            let norm = row.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm <= 1e-12 {
                for (c, f) in fixed.iter_mut().enumerate() {
                    *f += problem.weight[c][i] * problem.b0[i] * problem.b0[i];
                }
                if problem.b0[i].abs() > 1.0 + FEAS_TOL {
                    feasible = false;
                }
                continue;
            }
            let v: Vec<f64> = row.iter().map(|x| x / norm).collect();
            match index.find(&reps, &v) {
                Some((j, d)) => members[j].push((i, norm * d.signum())),
                None => {
                    index.insert(&v, reps.len());
                    reps.push(v);
                    members.push(vec![(i, norm)]);
                }
            }
        }
        let q = reps.len();
        // Equalities: an orthonormal basis of the complement of range(V) in R^q.
        let vt = faer::Mat::from_fn(r, q, |a, j| reps[j][a]);
        let null = null_space(&vt)?;
        let k = null.ncols();
        let e: Vec<f64> = (0..k * q).map(|x| null[(x % q, x / q)]).collect();
        // (VᵀV)⁻¹ Vᵀ, by one elimination for all q right-hand sides (VᵀV)⁻¹ V_j, which
        // are the columns of (VᵀV)⁻¹ Vᵀ (r × q, row-major): exactly `to_z`.
        let gram = &vt * vt.transpose();
        let vtv: Vec<f64> = (0..r * r).map(|x| gram[(x / r, x % r)]).collect();
        let vt_rows: Vec<f64> = (0..r * q).map(|x| reps[x % q][x / q]).collect();
        let to_z = solve_dense_columns(&vtv, &vt_rows, r, q).ok_or_else(|| {
            crate::error::MagneticsError::Singular(
                "the flux blocks of the capacity problem do not span the free directions".into(),
            )
        })?;
        let mut lo = vec![f64::NEG_INFINITY; q];
        let mut hi = vec![f64::INFINITY; q];
        let mut coef: [Vec<[f64; 3]>; 2] = [vec![[0.0; 3]; q], vec![[0.0; 3]; q]];
        let mut symmetric = problem.b0.iter().all(|b| *b == 0.0);
        for (j, m) in members.iter().enumerate() {
            for &(i, g) in m {
                let b0 = problem.b0[i];
                let (t1, t2) = ((-1.0 - b0) / g, (1.0 - b0) / g);
                lo[j] = lo[j].max(t1.min(t2));
                hi[j] = hi[j].min(t1.max(t2));
                for (cf, weight) in coef.iter_mut().zip(&problem.weight) {
                    let w = weight[i];
                    cf[j][0] += w * g * g;
                    cf[j][1] += 2.0 * w * b0 * g;
                    cf[j][2] += w * b0 * b0;
                }
            }
            if lo[j] > hi[j] {
                if lo[j] - hi[j] <= FEAS_TOL {
                    let mid = 0.5 * (lo[j] + hi[j]);
                    lo[j] = mid;
                    hi[j] = mid;
                } else {
                    feasible = false;
                }
            }
            symmetric &= lo[j] == -hi[j];
        }
        Ok(Blocks {
            lo,
            hi,
            coef,
            fixed,
            e,
            k,
            to_z,
            reps: reps.iter().flatten().copied().collect(),
            r,
            feasible,
            symmetric,
            work: Arc::clone(&problem.work),
        })
    }

    /// Number of free flux directions `r` (the controls' dimension).
    pub(super) fn free(&self) -> usize {
        self.r
    }

    /// The controls `z = (VᵀV)⁻¹ Vᵀ ζ` of block values `zeta`.
    pub(super) fn controls(&self, zeta: &[f64]) -> Vec<f64> {
        let q = self.q();
        (0..self.r)
            .map(|a| (0..q).map(|j| self.to_z[a * q + j] * zeta[j]).sum())
            .collect()
    }

    /// A box of controls holding every reachable pattern: interval arithmetic of
    /// `z = (VᵀV)⁻¹ Vᵀ ζ` over the block intervals.
    pub(super) fn control_box(&self) -> (Vec<f64>, Vec<f64>) {
        let q = self.q();
        (0..self.r)
            .map(|a| {
                (0..q).fold((0.0, 0.0), |(l, h), j| {
                    let c = self.to_z[a * q + j];
                    let (x, y) = (c * self.lo[j], c * self.hi[j]);
                    (l + x.min(y), h + x.max(y))
                })
            })
            .unzip()
    }

    /// The block intervals of the control box `[zlo, zhi]` (interval arithmetic of
    /// `ζ = V z`), intersected with `[lo, hi]`; `None` when one is empty.
    pub(super) fn intervals_of(
        &self,
        zlo: &[f64],
        zhi: &[f64],
        lo: &[f64],
        hi: &[f64],
    ) -> Option<(Vec<f64>, Vec<f64>)> {
        let q = self.q();
        let r = self.r;
        let mut out_lo = Vec::with_capacity(q);
        let mut out_hi = Vec::with_capacity(q);
        for j in 0..q {
            let (mut l, mut h) = (0.0, 0.0);
            for a in 0..r {
                let v = self.reps[j * r + a];
                let (x, y) = (v * zlo[a], v * zhi[a]);
                l += x.min(y);
                h += x.max(y);
            }
            let (l, h) = (l.max(lo[j]), h.min(hi[j]));
            if l > h {
                return None;
            }
            out_lo.push(l);
            out_hi.push(h);
        }
        Some((out_lo, out_hi))
    }

    /// `|v_ja|`: how much control `a` moves block `j`.
    pub(super) fn sensitivity(&self, j: usize, a: usize) -> f64 {
        self.reps[j * self.r + a].abs()
    }

    /// Number of blocks `q`.
    pub(super) fn q(&self) -> usize {
        self.lo.len()
    }

    /// The problem in direction `theta` with external load `external`, scaled by `scale`.
    pub(super) fn direction(&self, theta: f64, external: [f64; 2], scale: f64) -> Direction {
        let u = [theta.cos(), theta.sin()];
        let p = [-theta.sin(), theta.cos()];
        let combine = |v: [f64; 2]| -> Vec<[f64; 3]> {
            (0..self.q())
                .map(|j| {
                    std::array::from_fn(|x| {
                        (v[0] * self.coef[0][j][x] + v[1] * self.coef[1][j][x]) / scale
                    })
                })
                .collect()
        };
        let along = |v: [f64; 2]| {
            (v[0] * (external[0] + self.fixed[0]) + v[1] * (external[1] + self.fixed[1])) / scale
        };
        Direction {
            const_u: along(u),
            const_p: along(p),
            cu: combine(u),
            cp: combine(p),
        }
    }

    /// `(Eᵀ μ)_j`.
    pub(super) fn et_mu(&self, j: usize, mu: &[f64]) -> f64 {
        let q = self.q();
        (0..self.k).map(|l| self.e[l * q + j] * mu[l]).sum()
    }

    /// The dual function `D(λ, μ)` over the intervals `[lo_j, hi_j]` (scaled units):
    /// an upper bound of the capacity of every pattern in them.
    pub(super) fn dual_value(
        &self,
        d: &Direction,
        lo: &[f64],
        hi: &[f64],
        lam: f64,
        mu: &[f64],
    ) -> f64 {
        let mut total = d.const_u - lam * d.const_p;
        for j in 0..self.q() {
            let (cu, cp) = (&d.cu[j], &d.cp[j]);
            let a = cu[0] - lam * cp[0];
            let b = cu[1] - lam * cp[1] - self.et_mu(j, mu);
            total += cu[2] - lam * cp[2] + block_max(a, b, lo[j], hi[j]).0;
        }
        total
    }

    /// Force along `u` (the objective) and `p` (to vanish) of block values `zeta`, scaled.
    pub(super) fn objective_and_perpendicular(&self, d: &Direction, zeta: &[f64]) -> (f64, f64) {
        let mut t = d.const_u;
        let mut g = d.const_p;
        for ((z, cu), cp) in zeta.iter().zip(&d.cu).zip(&d.cp) {
            t += (cu[0] * z + cu[1]) * z + cu[2];
            g += (cp[0] * z + cp[1]) * z + cp[2];
        }
        (t, g)
    }

    /// Largest `|E ζ|` component.
    pub(super) fn equality_residual(&self, zeta: &[f64]) -> f64 {
        let q = self.q();
        (0..self.k)
            .map(|l| {
                (0..q)
                    .map(|j| self.e[l * q + j] * zeta[j])
                    .sum::<f64>()
                    .abs()
            })
            .fold(0.0, f64::max)
    }

    /// Normalized densities of block values `zeta` (through `z`, so that the pattern is
    /// exactly reachable), and whether they are inside the box.
    pub(super) fn densities(&self, problem: &CapacityProblem, zeta: &[f64]) -> (Vec<f64>, bool) {
        let (r, q) = (problem.r, self.q());
        let z: Vec<f64> = (0..r)
            .map(|a| (0..q).map(|j| self.to_z[a * q + j] * zeta[j]).sum())
            .collect();
        problem.densities(&z)
    }
}
