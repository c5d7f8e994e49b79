//! The separable Lagrangian dual of problems with more than two free flux directions.
//!
//! Branches whose rows of `U` are parallel move together: block `j` has one scalar
//! `ζ_j = v_j·z` and members `b_i = b0_i + g_i ζ_j`; branches that no control moves are
//! constants. The reachable block values are the column space of `V` (rows `v_j`), i.e.
//! `E ζ = 0` for the `k = q − r` rows of `E` spanning its orthogonal complement (flux
//! conservation, typically `k = 1` for free coils and `k = 0` for horseshoe pairs). The
//! force is diagonal in the branch densities, so the Lagrangian relaxing the
//! perpendicular force (`λ`) and the equalities (`μ`, `s = Eᵀμ`) separates per block:
//!
//! `D(λ, μ) = w_u − λ w_⊥ + Σ_j max_{ζ ∈ [lo_j, hi_j]} (f_u,j − λ f_⊥,j)(ζ) − s_j ζ`,
//!
//! each term a closed-form maximum of a one-dimensional quadratic over an interval.
//! `D` is convex and bounds the capacity from above; it is minimized by nested golden
//! sections (`k + 1 <= 3` dimensions, `O(q)` per evaluation). The primal is recovered from
//! the maximizers at the minimum: blocks with a unique maximizer are fixed, convex blocks
//! whose two ends tie are enumerated (at most [`MAX_TIES`]), blocks on which the Lagrangian
//! is flat solve the equalities and the perpendicular force, and a Newton solve of the
//! KKT system on the resulting face polishes the point and its multipliers.

use super::linalg::{golden_min, solve_dense};
use super::{CapacityProblem, Certificate, DirectionCapacity, FEAS_TOL, invalid};
use crate::current_selection::null_space;
use crate::error::Result;

/// Largest number of linear equalities `k` among the blocks that the dual minimizes.
pub(super) const MAX_EQUALITIES: usize = 2;

/// Largest number of tied convex blocks whose end choices are enumerated (with more ties
/// only the pattern with every tied block at its lower end is tried, and a direction that
/// it does not close is left to the enumeration or reported unproven).
const MAX_TIES: usize = 14;

/// Newton iterations of the KKT polish.
const NEWTON_ITERATIONS: usize = 30;

/// The flux blocks of a problem.
#[derive(Debug, Clone)]
pub(super) struct Blocks {
    /// Lower end of each block's interval.
    lo: Vec<f64>,
    /// Upper end of each block's interval.
    hi: Vec<f64>,
    /// Per component and block: force `α ζ² + β ζ + γ`, N.
    coef: [Vec<[f64; 3]>; 2],
    /// Force of the branches no control moves, per component, N.
    fixed: [f64; 2],
    /// Equalities `E` (k × q, row-major).
    e: Vec<f64>,
    /// Number of equalities.
    k: usize,
    /// `(VᵀV)⁻¹ Vᵀ` (r × q, row-major): block values to `z`.
    to_z: Vec<f64>,
    /// False when a constant branch or an empty block interval leaves no feasible point.
    feasible: bool,
}

/// How a block enters the primal recovered from the dual maximizers.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    /// Unique maximizer at an end of the interval (or a degenerate interval).
    Pinned,
    /// Convex, both ends maximize: enumerated.
    Tie,
    /// The Lagrangian does not depend on the block: solved from the constraints.
    Flat,
    /// Unique interior maximizer (strictly concave): free in the KKT polish.
    Interior,
}

/// Per-direction data of the dual.
struct Direction {
    /// External load along `u` and `p`.
    w_u: f64,
    w_p: f64,
    /// Block coefficients along `u` and `p`.
    cu: Vec<[f64; 3]>,
    cp: Vec<[f64; 3]>,
    /// Constant-branch force along `u` and `p`.
    fu: f64,
    fp: f64,
    /// Force scale, N per unit `b²` (largest branch weight).
    wmax: f64,
}

/// Largest value of `a ζ² + b ζ` on `[lo, hi]` and a maximizer.
fn block_max(a: f64, b: f64, lo: f64, hi: f64) -> (f64, f64) {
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

/// Levenberg-Marquardt step `(JᵀJ + νI)⁻¹ Jᵀ r` for a singular square `J` (a start
/// where the perpendicular force has no gradient, e.g. every free block at zero).
fn damped(jac: &[f64], res: &[f64], dim: usize) -> Option<Vec<f64>> {
    let mut jtj = vec![0.0; dim * dim];
    let mut jtr = vec![0.0; dim];
    for a in 0..dim {
        for b in 0..dim {
            jtj[a * dim + b] = (0..dim).map(|i| jac[i * dim + a] * jac[i * dim + b]).sum();
        }
        jtr[a] = (0..dim).map(|i| jac[i * dim + a] * res[i]).sum();
    }
    let trace: f64 = (0..dim).map(|a| jtj[a * dim + a]).sum::<f64>().max(1e-300);
    for a in 0..dim {
        jtj[a * dim + a] += 1e-10 * trace;
    }
    solve_dense(&jtj, &jtr, dim)
}

/// Real roots of `a t² + b t + c` (a linear or constant polynomial when `a` vanishes
/// relative to the others; a zero polynomial gives `t = 0`).
fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    let size = a.abs() + b.abs() + c.abs();
    if size == 0.0 {
        return vec![0.0];
    }
    if a.abs() <= 1e-14 * size {
        return if b.abs() > 1e-14 * size {
            vec![-c / b]
        } else {
            Vec::new()
        };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        if disc > -1e-12 * b * b {
            return vec![-b / (2.0 * a)];
        }
        return Vec::new();
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    if q == 0.0 {
        return vec![0.0];
    }
    vec![q / a, c / q]
}

impl Blocks {
    /// Groups the rows of `problem`'s basis into blocks. `Ok(None)` when the blocks are
    /// tied by more than [`MAX_EQUALITIES`] equalities.
    pub(super) fn new(problem: &CapacityProblem) -> Result<Option<Blocks>> {
        let (n, r) = (problem.n(), problem.r);
        let mut reps: Vec<Vec<f64>> = Vec::new();
        let mut members: Vec<Vec<(usize, f64)>> = Vec::new();
        let mut fixed = [0.0; 2];
        let mut feasible = true;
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
            let found = reps.iter().position(|rep| {
                let d: f64 = rep.iter().zip(&v).map(|(a, b)| a * b).sum();
                d.abs() >= 1.0 - 1e-12
            });
            match found {
                Some(j) => {
                    let d: f64 = reps[j].iter().zip(&v).map(|(a, b)| a * b).sum();
                    members[j].push((i, norm * d.signum()));
                }
                None => {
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
        if k > MAX_EQUALITIES {
            return Ok(None);
        }
        let e: Vec<f64> = (0..k * q).map(|x| null[(x % q, x / q)]).collect();
        // (VᵀV)⁻¹ Vᵀ.
        let vtv: Vec<f64> = (0..r * r)
            .map(|x| (0..q).map(|j| reps[j][x / r] * reps[j][x % r]).sum())
            .collect();
        let mut to_z = vec![0.0; r * q];
        for j in 0..q {
            let col = solve_dense(&vtv, &reps[j], r).ok_or_else(|| {
                crate::error::MagneticsError::Singular(
                    "the flux blocks of the capacity problem do not span the free directions"
                        .into(),
                )
            })?;
            for a in 0..r {
                to_z[a * q + j] = col[a];
            }
        }
        let mut lo = vec![f64::NEG_INFINITY; q];
        let mut hi = vec![f64::INFINITY; q];
        let mut coef: [Vec<[f64; 3]>; 2] = [vec![[0.0; 3]; q], vec![[0.0; 3]; q]];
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
        }
        Ok(Some(Blocks {
            lo,
            hi,
            coef,
            fixed,
            e,
            k,
            to_z,
            feasible,
        }))
    }

    fn q(&self) -> usize {
        self.lo.len()
    }

    /// `s_j = (Eᵀ μ)_j`.
    fn s(&self, j: usize, mu: &[f64; MAX_EQUALITIES]) -> f64 {
        let q = self.q();
        (0..self.k).map(|l| self.e[l * q + j] * mu[l]).sum()
    }

    /// The dual function `D(λ, μ)`.
    fn value(&self, d: &Direction, lam: f64, mu: &[f64; MAX_EQUALITIES]) -> f64 {
        let mut total = d.w_u - lam * d.w_p + d.fu - lam * d.fp;
        for j in 0..self.q() {
            let (cu, cp) = (&d.cu[j], &d.cp[j]);
            let a = cu[0] - lam * cp[0];
            let b = cu[1] - lam * cp[1] - self.s(j, mu);
            total += cu[2] - lam * cp[2] + block_max(a, b, self.lo[j], self.hi[j]).0;
        }
        total
    }

    /// `min_{μ_level..} D(λ, μ)` by nested golden sections; writes the minimizer into `mu`.
    fn inner(&self, d: &Direction, lam: f64, mu: &mut [f64; MAX_EQUALITIES], level: usize) -> f64 {
        if level >= self.k {
            return self.value(d, lam, mu);
        }
        let base = *mu;
        let f = |x: f64| {
            let mut m = base;
            m[level] = x;
            self.inner(d, lam, &mut m, level + 1)
        };
        let (x, _) = golden_min(&f, 0.0, d.wmax);
        mu[level] = x;
        self.inner(d, lam, mu, level + 1)
    }

    /// Perpendicular residual `p·(f + w)` of block values `zeta`.
    fn perpendicular(&self, d: &Direction, zeta: &[f64]) -> f64 {
        d.w_p
            + d.fp
            + zeta
                .iter()
                .zip(&d.cp)
                .map(|(z, c)| (c[0] * z + c[1]) * z + c[2])
                .sum::<f64>()
    }

    /// Completes the flat blocks of `zeta` so that `E ζ = 0` and the perpendicular force
    /// vanishes, inside the intervals. False when no completion was found.
    fn complete(&self, d: &Direction, zeta: &mut [f64], flats: &[usize]) -> bool {
        let q = self.q();
        let m = flats.len();
        let tol_lin = 1e-10;
        let tol_g = 1e-10 * d.wmax;
        // Right-hand sides with the flat blocks at zero.
        let mut base = zeta.to_vec();
        for &f in flats {
            base[f] = 0.0;
        }
        let rhs: Vec<f64> = (0..self.k)
            .map(|l| -(0..q).map(|j| self.e[l * q + j] * base[j]).sum::<f64>())
            .collect();
        // Orthonormalize the rows of E restricted to the flat blocks.
        let mut rows: Vec<Vec<f64>> = Vec::new();
        let mut rr: Vec<f64> = Vec::new();
        for (l, &rl) in rhs.iter().enumerate() {
            let mut v: Vec<f64> = flats.iter().map(|&f| self.e[l * q + f]).collect();
            let mut c = rl;
            for (bv, &bc) in rows.iter().zip(&rr) {
                let dot: f64 = v.iter().zip(bv).map(|(a, b)| a * b).sum();
                for (x, y) in v.iter_mut().zip(bv) {
                    *x -= dot * y;
                }
                c -= dot * bc;
            }
            let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm <= 1e-9 {
                if c.abs() > tol_lin {
                    return false;
                }
                continue;
            }
            for x in &mut v {
                *x /= norm;
            }
            rows.push(v);
            rr.push(c / norm);
        }
        let mut zp = vec![0.0; m];
        for (bv, &c) in rows.iter().zip(&rr) {
            for (z, b) in zp.iter_mut().zip(bv) {
                *z += c * b;
            }
        }
        let mut null: Vec<Vec<f64>> = Vec::new();
        for a in 0..m {
            let mut v = vec![0.0; m];
            v[a] = 1.0;
            for bv in rows.iter().chain(null.iter()) {
                let dot: f64 = v.iter().zip(bv).map(|(x, y)| x * y).sum();
                for (x, y) in v.iter_mut().zip(bv) {
                    *x -= dot * y;
                }
            }
            let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm > 1e-6 {
                for x in &mut v {
                    *x /= norm;
                }
                null.push(v);
            }
        }
        let inside = |vals: &[f64]| {
            flats.iter().zip(vals).all(|(&f, &v)| {
                v >= self.lo[f] - FEAS_TOL * (1.0 + self.lo[f].abs())
                    && v <= self.hi[f] + FEAS_TOL * (1.0 + self.hi[f].abs())
            })
        };
        let set = |zeta: &mut [f64], vals: &[f64]| {
            for (&f, &v) in flats.iter().zip(vals) {
                zeta[f] = v.clamp(self.lo[f], self.hi[f]);
            }
        };
        if null.is_empty() {
            let mut trial = base.clone();
            set(&mut trial, &zp);
            if inside(&zp) && self.perpendicular(d, &trial).abs() <= tol_g {
                zeta.copy_from_slice(&trial);
                return true;
            }
            return false;
        }
        // Base points: the least-norm solution and the projection of the box centre.
        let centre: Vec<f64> = flats
            .iter()
            .zip(&zp)
            .map(|(&f, &z)| 0.5 * (self.lo[f] + self.hi[f]) - z)
            .collect();
        let mut proj = zp.clone();
        for nv in &null {
            let dot: f64 = nv.iter().zip(&centre).map(|(a, b)| a * b).sum();
            for (x, y) in proj.iter_mut().zip(nv) {
                *x += dot * y;
            }
        }
        let g_of = |vals: &[f64]| {
            let mut trial = base.clone();
            for (&f, &v) in flats.iter().zip(vals) {
                trial[f] = v;
            }
            self.perpendicular(d, &trial)
        };
        for start in [&zp, &proj] {
            for nv in &null {
                let at =
                    |t: f64| -> Vec<f64> { start.iter().zip(nv).map(|(a, b)| a + t * b).collect() };
                let (g0, g1, gm) = (g_of(&at(0.0)), g_of(&at(1.0)), g_of(&at(-1.0)));
                let a = 0.5 * (g1 + gm) - g0;
                let b = 0.5 * (g1 - gm);
                for t in quadratic_roots(a, b, g0) {
                    let vals = at(t);
                    if inside(&vals) {
                        let mut trial = base.clone();
                        set(&mut trial, &vals);
                        if self.perpendicular(d, &trial).abs() <= tol_g {
                            zeta.copy_from_slice(&trial);
                            return true;
                        }
                    }
                }
            }
        }
        false
    }

    /// Newton solve of the KKT system with the blocks in `free` stationary and the others
    /// held: unknowns `ζ_free, λ, μ`; equations stationarity, `E ζ = 0` and the
    /// perpendicular force. A free block that leaves its interval is pinned at the end it
    /// crossed. Returns the multipliers when the residual converged.
    fn polish(
        &self,
        d: &Direction,
        zeta: &mut [f64],
        free: &mut Vec<usize>,
        lam: &mut f64,
        mu: &mut [f64; MAX_EQUALITIES],
    ) -> bool {
        let q = self.q();
        let k = self.k;
        for _pin in 0..=free.len() {
            let nf = free.len();
            let dim = nf + 1 + k;
            let mut converged = false;
            let (mut l, mut m, mut z) = (*lam, *mu, zeta.to_vec());
            for _ in 0..NEWTON_ITERATIONS {
                let mut res = vec![0.0; dim];
                let mut jac = vec![0.0; dim * dim];
                for (row, &j) in free.iter().enumerate() {
                    let (cu, cp) = (&d.cu[j], &d.cp[j]);
                    let a = cu[0] - l * cp[0];
                    let b = cu[1] - l * cp[1];
                    res[row] = 2.0 * a * z[j] + b - self.s(j, &m);
                    jac[row * dim + row] = 2.0 * a;
                    jac[row * dim + nf] = -(2.0 * cp[0] * z[j] + cp[1]);
                    for ll in 0..k {
                        jac[row * dim + nf + 1 + ll] = -self.e[ll * q + j];
                    }
                }
                res[nf] = self.perpendicular(d, &z);
                for (col, &j) in free.iter().enumerate() {
                    jac[nf * dim + col] = 2.0 * d.cp[j][0] * z[j] + d.cp[j][1];
                }
                for ll in 0..k {
                    let row = nf + 1 + ll;
                    res[row] = (0..q).map(|j| self.e[ll * q + j] * z[j]).sum();
                    for (col, &j) in free.iter().enumerate() {
                        jac[row * dim + col] = self.e[ll * q + j];
                    }
                }
                let size: f64 = res[..nf]
                    .iter()
                    .chain(std::iter::once(&res[nf]))
                    .fold(0.0_f64, |s, v| s.max(v.abs()))
                    / d.wmax.max(1e-300);
                let lin = res[nf + 1..].iter().fold(0.0_f64, |s, v| s.max(v.abs()));
                if size.max(lin) <= 1e-14 {
                    converged = true;
                    break;
                }
                // Force rows in units of the force scale.
                for row in 0..=nf {
                    res[row] /= d.wmax;
                    for x in &mut jac[row * dim..(row + 1) * dim] {
                        *x /= d.wmax;
                    }
                }
                // A nearly singular system (a start where the perpendicular force has
                // almost no gradient) takes the damped step instead of a huge one.
                let Some(step) = solve_dense(&jac, &res, dim)
                    .filter(|st| st.iter().all(|x| x.abs() <= 1e3))
                    .or_else(|| damped(&jac, &res, dim))
                else {
                    break;
                };
                for (col, &j) in free.iter().enumerate() {
                    z[j] -= step[col];
                }
                l -= step[nf];
                for ll in 0..k {
                    m[ll] -= step[nf + 1 + ll];
                }
                if !(l.is_finite() && z.iter().all(|v| v.is_finite())) {
                    break;
                }
            }
            // Pin the worst interval violation, if any, and solve again.
            let worst = free
                .iter()
                .enumerate()
                .map(|(pos, &j)| {
                    let w = (self.hi[j] - self.lo[j]).max(1e-300);
                    let over = ((z[j] - self.hi[j]).max(self.lo[j] - z[j])) / w;
                    (pos, j, over)
                })
                .filter(|t| t.2 > FEAS_TOL)
                .max_by(|a, b| a.2.total_cmp(&b.2));
            if let Some((pos, j, _)) = worst {
                zeta[j] = if z[j] > self.hi[j] {
                    self.hi[j]
                } else {
                    self.lo[j]
                };
                free.remove(pos);
                continue;
            }
            if converged {
                zeta.copy_from_slice(&z);
                *lam = l;
                *mu = m;
            }
            return converged;
        }
        false
    }

    /// Normalized densities of block values `zeta` (through `z`, so that the pattern is
    /// exactly reachable).
    fn densities(&self, problem: &CapacityProblem, zeta: &[f64]) -> (Vec<f64>, bool) {
        let (r, q) = (problem.r, self.q());
        let z: Vec<f64> = (0..r)
            .map(|a| (0..q).map(|j| self.to_z[a * q + j] * zeta[j]).sum())
            .collect();
        problem.densities(&z)
    }
}

impl CapacityProblem {
    /// Capacity in direction `theta` by the separable dual: [`Certificate::DualTight`] when
    /// the recovered pattern closes the gap, else [`Certificate::Unproven`] with the best
    /// feasible pattern found.
    pub(super) fn dual_direction(&self, blocks: &Blocks, theta: f64) -> Result<DirectionCapacity> {
        let none = || {
            invalid(
                "direction",
                theta,
                "a direction in which the actuator (with the external load) can produce a \
                 force: the separable dual found no admissible flux pattern aligned with it",
            )
        };
        if !blocks.feasible {
            return Err(none());
        }
        let u = [theta.cos(), theta.sin()];
        let p = [-theta.sin(), theta.cos()];
        let combine = |v: [f64; 2]| -> Vec<[f64; 3]> {
            (0..blocks.q())
                .map(|j| {
                    std::array::from_fn(|x| {
                        v[0] * blocks.coef[0][j][x] + v[1] * blocks.coef[1][j][x]
                    })
                })
                .collect()
        };
        let wmax = self
            .weight
            .iter()
            .flat_map(|w| w.iter())
            .fold(0.0_f64, |s, v| s.max(v.abs()))
            .max(1e-300);
        let d = Direction {
            w_u: u[0] * self.external[0] + u[1] * self.external[1],
            w_p: p[0] * self.external[0] + p[1] * self.external[1],
            cu: combine(u),
            cp: combine(p),
            fu: u[0] * blocks.fixed[0] + u[1] * blocks.fixed[1],
            fp: p[0] * blocks.fixed[0] + p[1] * blocks.fixed[1],
            wmax,
        };
        // Dual minimum.
        let outer = |lam: f64| {
            let mut mu = [0.0; MAX_EQUALITIES];
            blocks.inner(&d, lam, &mut mu, 0)
        };
        let (lam0, _) = golden_min(&outer, 0.0, 1.0);
        let mut mu0 = [0.0; MAX_EQUALITIES];
        let mut bound = blocks.inner(&d, lam0, &mut mu0, 0);
        if !bound.is_finite() {
            return Err(none());
        }
        // Roles of the blocks at the minimum.
        let q = blocks.q();
        let scale = wmax * (1.0 + lam0.abs());
        let mut roles = vec![Role::Pinned; q];
        let mut zeta = vec![0.0; q];
        for j in 0..q {
            let (lo, hi) = (blocks.lo[j], blocks.hi[j]);
            let a = d.cu[j][0] - lam0 * d.cp[j][0];
            let b = d.cu[j][1] - lam0 * d.cp[j][1] - blocks.s(j, &mu0);
            let width = hi - lo;
            if width <= 0.0 {
                zeta[j] = lo;
                continue;
            }
            let (vlo, vhi) = ((a * lo + b) * lo, (a * hi + b) * hi);
            if (a.abs() * width * width + b.abs() * width) <= 1e-8 * scale {
                roles[j] = Role::Flat;
                zeta[j] = 0.5 * (lo + hi);
            } else if a < 0.0 && (-b / (2.0 * a)) > lo && (-b / (2.0 * a)) < hi {
                roles[j] = Role::Interior;
                zeta[j] = -b / (2.0 * a);
            } else if a > 0.0 && (vhi - vlo).abs() <= 1e-8 * scale {
                roles[j] = Role::Tie;
                zeta[j] = lo;
            } else {
                zeta[j] = block_max(a, b, lo, hi).1;
            }
        }
        let ties: Vec<usize> = (0..q).filter(|&j| roles[j] == Role::Tie).collect();
        let flats: Vec<usize> = (0..q).filter(|&j| roles[j] == Role::Flat).collect();
        let tight_tol = |t: f64| 1e-7 * (wmax * self.n() as f64).max(t.abs());
        let mut best: Option<(f64, f64, Vec<f64>)> = None;
        let patterns: u64 = if ties.len() <= MAX_TIES {
            1u64 << ties.len()
        } else {
            1
        };
        let root_tol = 1e-9 * wmax * self.n() as f64;
        for pass in 0..2 {
            for pattern in 0..patterns {
                let mut z = zeta.clone();
                for (bit, &j) in ties.iter().enumerate() {
                    z[j] = if pattern >> bit & 1 == 1 {
                        blocks.hi[j]
                    } else {
                        blocks.lo[j]
                    };
                }
                // First pass: patterns whose flat blocks complete the constraints; second
                // pass (only when the first found nothing): any pattern, Newton from it.
                let completed = blocks.complete(&d, &mut z, &flats);
                if pass == 0 && !completed {
                    continue;
                }
                let mut free: Vec<usize> = (0..q)
                    .filter(|&j| matches!(roles[j], Role::Interior | Role::Flat))
                    .collect();
                let (mut lam, mut mu) = (lam0, mu0);
                let mut zp = z.clone();
                let polished =
                    !free.is_empty() && blocks.polish(&d, &mut zp, &mut free, &mut lam, &mut mu);
                let mut tried = Vec::new();
                if polished {
                    // Any multipliers bound the capacity; the KKT ones are the sharpest.
                    bound = bound.min(blocks.value(&d, lam, &mu));
                    tried.push((zp, lam));
                }
                if completed {
                    tried.push((z, lam0));
                }
                for (zc, lc) in tried {
                    let (b, ok) = blocks.densities(self, &zc);
                    if !ok {
                        continue;
                    }
                    let f = self.force(&b);
                    let perp = p[0] * f[0] + p[1] * f[1] + d.w_p;
                    if perp.abs() > 1e3 * root_tol {
                        continue;
                    }
                    let t = u[0] * f[0] + u[1] * f[1] + d.w_u;
                    if best.as_ref().is_none_or(|(bt, _, _)| t > *bt) {
                        best = Some((t, lc, b));
                    }
                }
                if let Some((t, _, _)) = &best
                    && bound - t <= tight_tol(*t)
                {
                    break;
                }
            }
            if best.is_some() {
                break;
            }
        }
        let Some((capacity, multiplier, b)) = best else {
            return Err(none());
        };
        let gap = (bound - capacity).max(0.0);
        let certificate = if gap <= tight_tol(capacity) {
            Certificate::DualTight
        } else {
            Certificate::Unproven
        };
        let f = self.force(&b);
        Ok(DirectionCapacity {
            direction: theta,
            capacity,
            bound: bound.max(capacity),
            gap,
            multiplier,
            certificate,
            flux_density: b.iter().map(|v| v * self.saturation).collect(),
            force: [f[0] + self.external[0], f[1] + self.external[1]],
        })
    }
}
