//! Primal heuristics of the branch and bound: feasible flux patterns near the solution of
//! a node's relaxation.
//!
//! The relaxation's block values are feasible as they stand when it is tight (every
//! lifted square on its parabola). Otherwise the blocks on which the Lagrangian is flat
//! are solved from the equalities and the perpendicular force ([`Blocks::complete`]), and
//! a Newton solve of the KKT system on the face of the blocks at the box ([`Blocks::polish`])
//! moves the pattern to the nearest KKT point, which also gives the exact multipliers of
//! that point for the dual bound.

use super::blocks::{Blocks, Direction};
use super::linalg::solve_dense;
use super::relaxation::{MIN_WIDTH, Relaxed};

/// Newton iterations of the KKT polish.
/// Most null-space directions a completion searches along.
const NULL_DIRECTIONS: usize = 16;

const NEWTON_ITERATIONS: usize = 30;

/// Largest number of flat blocks whose sign patterns the rounding tries (2^6 patterns).
const MAX_FLAT_SIGNS: usize = 6;

/// Lagrangian curvature (scaled) below which a block counts as flat.
const FLAT: f64 = 1e-6;

/// Relative distance from an interval's end within which the polish pins a block there.
const PIN: f64 = 1e-6;

/// Relative feasibility tolerance of a recovered pattern's box.
const BOX_TOL: f64 = 1e-12;

/// A feasible pattern: scaled capacity, block values and the multipliers (exact for a
/// polished KKT point, the relaxation's otherwise).
#[derive(Debug, Clone)]
pub(super) struct Candidate {
    pub(super) t: f64,
    pub(super) zeta: Vec<f64>,
    pub(super) lam: f64,
    pub(super) mu: Vec<f64>,
}

/// Levenberg-Marquardt step `(JᵀJ + νI)⁻¹ Jᵀ r` for a singular square `J`.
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

/// Orthonormalizes `rows` (each with its right-hand side) by Gram-Schmidt, dropping
/// dependent rows; false when a dependent row's right-hand side contradicts the others.
fn orthonormalize(rows: Vec<(Vec<f64>, f64)>) -> Option<Vec<(Vec<f64>, f64)>> {
    let mut out: Vec<(Vec<f64>, f64)> = Vec::new();
    for (mut v, mut c) in rows {
        for (bv, bc) in &out {
            let dot: f64 = v.iter().zip(bv).map(|(a, b)| a * b).sum();
            for (x, y) in v.iter_mut().zip(bv) {
                *x -= dot * y;
            }
            c -= dot * bc;
        }
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm <= 1e-9 {
            if c.abs() > 1e-10 {
                return None;
            }
            continue;
        }
        v.iter_mut().for_each(|x| *x /= norm);
        out.push((v, c / norm));
    }
    Some(out)
}

impl Blocks {
    fn inside(&self, j: usize, v: f64) -> bool {
        let tol = BOX_TOL * (1.0 + self.hi[j] - self.lo[j]);
        v >= self.lo[j] - tol && v <= self.hi[j] + tol
    }

    /// Completes the blocks `flats` of `zeta` so that `E ζ = 0` and the perpendicular
    /// force vanishes, inside the intervals. False when no completion was found.
    pub(super) fn complete(&self, d: &Direction, zeta: &mut [f64], flats: &[usize]) -> bool {
        let q = self.q();
        let m = flats.len();
        let (mf, kf) = (m as f64, self.k as f64);
        self.work.charge(
            2.0 * mf * kf * kf
                + 2.0 * mf * mf * (kf + NULL_DIRECTIONS as f64)
                + 100.0 * (q as f64 + mf),
        );
        let mut base = zeta.to_vec();
        for &f in flats {
            base[f] = 0.0;
        }
        let rows = (0..self.k)
            .map(|l| {
                let v: Vec<f64> = flats.iter().map(|&f| self.e[l * q + f]).collect();
                let c = -(0..q).map(|j| self.e[l * q + j] * base[j]).sum::<f64>();
                (v, c)
            })
            .collect();
        let Some(rows) = orthonormalize(rows) else {
            return false;
        };
        let mut zp = vec![0.0; m];
        for (bv, c) in &rows {
            for (z, b) in zp.iter_mut().zip(bv) {
                *z += c * b;
            }
        }
        // Null space of the equality rows over the flat blocks: its first
        // NULL_DIRECTIONS vectors (the whole of it on a stator of a few dozen poles;
        // beyond, the explicit basis would cost O(m^3) per node for a heuristic).
        let mut null: Vec<Vec<f64>> = Vec::new();
        for a in 0..m {
            if null.len() == NULL_DIRECTIONS {
                break;
            }
            let mut v = vec![0.0; m];
            v[a] = 1.0;
            for bv in rows.iter().map(|(v, _)| v).chain(null.iter()) {
                let dot: f64 = v.iter().zip(bv).map(|(x, y)| x * y).sum();
                for (x, y) in v.iter_mut().zip(bv) {
                    *x -= dot * y;
                }
            }
            let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm > 1e-6 {
                v.iter_mut().for_each(|x| *x /= norm);
                null.push(v);
            }
        }
        let perp = |vals: &[f64]| {
            let mut trial = base.clone();
            for (&f, &v) in flats.iter().zip(vals) {
                trial[f] = v;
            }
            self.objective_and_perpendicular(d, &trial).1
        };
        let accept = |vals: &[f64], zeta: &mut [f64]| {
            if !flats.iter().zip(vals).all(|(&f, &v)| self.inside(f, v)) {
                return false;
            }
            let mut trial = base.clone();
            for (&f, &v) in flats.iter().zip(vals) {
                trial[f] = v.clamp(self.lo[f], self.hi[f]);
            }
            if self.objective_and_perpendicular(d, &trial).1.abs() > 1e-10 * q as f64 {
                return false;
            }
            zeta.copy_from_slice(&trial);
            true
        };
        if null.is_empty() {
            return accept(&zp, zeta);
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
        for start in [&zp, &proj] {
            for nv in &null {
                let at =
                    |t: f64| -> Vec<f64> { start.iter().zip(nv).map(|(a, b)| a + t * b).collect() };
                let (g0, g1, gm) = (perp(&at(0.0)), perp(&at(1.0)), perp(&at(-1.0)));
                let a = 0.5 * (g1 + gm) - g0;
                let b = 0.5 * (g1 - gm);
                for t in quadratic_roots(a, b, g0) {
                    if accept(&at(t), zeta) {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// Newton solve of the KKT system with the blocks in `free` stationary and the others
    /// held: unknowns `ζ_free, λ, μ`; equations stationarity, the perpendicular force and
    /// `E ζ = 0`. A free block that leaves its interval is pinned at the end it crossed.
    /// On convergence writes the point and its multipliers and returns true.
    pub(super) fn polish(
        &self,
        d: &Direction,
        zeta: &mut [f64],
        free: &mut Vec<usize>,
        lam: &mut f64,
        mu: &mut [f64],
    ) -> bool {
        let q = self.q();
        let k = self.k;
        for _pin in 0..=free.len() {
            let nf = free.len();
            let dim = nf + 1 + k;
            let mut converged = false;
            let (mut l, mut m, mut z) = (*lam, mu.to_vec(), zeta.to_vec());
            let mut res = vec![0.0; dim];
            let mut jac = vec![0.0; dim * dim];
            for _ in 0..NEWTON_ITERATIONS {
                self.work
                    .charge((dim * dim) as f64 * (dim as f64 / 1.5 + q as f64));
                res.iter_mut().for_each(|x| *x = 0.0);
                jac.iter_mut().for_each(|x| *x = 0.0);
                for (row, &j) in free.iter().enumerate() {
                    let (cu, cp) = (&d.cu[j], &d.cp[j]);
                    let a = cu[0] - l * cp[0];
                    let b = cu[1] - l * cp[1];
                    res[row] = 2.0 * a * z[j] + b - self.et_mu(j, &m);
                    jac[row * dim + row] = 2.0 * a;
                    jac[row * dim + nf] = -(2.0 * cp[0] * z[j] + cp[1]);
                    for ll in 0..k {
                        jac[row * dim + nf + 1 + ll] = -self.e[ll * q + j];
                    }
                }
                res[nf] = self.objective_and_perpendicular(d, &z).1;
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
                if res.iter().fold(0.0_f64, |s, v| s.max(v.abs())) <= 1e-14 {
                    converged = true;
                    break;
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
                .filter(|t| t.2 > BOX_TOL)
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
                mu.copy_from_slice(&m);
            }
            return converged;
        }
        false
    }

    /// Sets each block of `convex` to the end of its interval that keeps `|E ζ|` least,
    /// greedily from the widest, the other blocks as they are.
    fn round_balanced(&self, zeta: &mut [f64], convex: &[usize]) {
        let q = self.q();
        let mut order = convex.to_vec();
        order.sort_by(|&a, &b| (self.hi[b] - self.lo[b]).total_cmp(&(self.hi[a] - self.lo[a])));
        for &j in convex {
            zeta[j] = 0.0;
        }
        let mut r: Vec<f64> = (0..self.k)
            .map(|l| (0..q).map(|j| self.e[l * q + j] * zeta[j]).sum())
            .collect();
        for j in order {
            let cost = |v: f64| -> f64 {
                r.iter()
                    .enumerate()
                    .map(|(l, rl)| (rl + self.e[l * q + j] * v).powi(2))
                    .sum()
            };
            let v = if cost(self.hi[j]) <= cost(self.lo[j]) {
                self.hi[j]
            } else {
                self.lo[j]
            };
            zeta[j] = v;
            for (l, rl) in r.iter_mut().enumerate() {
                *rl += self.e[l * q + j] * v;
            }
        }
    }

    /// The candidate `zeta` if it is feasible: inside the intervals, `E ζ = 0` and the
    /// perpendicular force zero to `perp_tol` (scaled units).
    fn feasible_candidate(
        &self,
        d: &Direction,
        zeta: &[f64],
        lam: f64,
        mu: &[f64],
        perp_tol: f64,
    ) -> Option<Candidate> {
        if !(0..self.q()).all(|j| self.inside(j, zeta[j])) {
            return None;
        }
        if self.equality_residual(zeta) > 1e-10 {
            return None;
        }
        let (t, g) = self.objective_and_perpendicular(d, zeta);
        (g.abs() <= perp_tol && t.is_finite()).then(|| Candidate {
            t,
            zeta: zeta
                .iter()
                .enumerate()
                .map(|(j, v)| v.clamp(self.lo[j], self.hi[j]))
                .collect(),
            lam,
            mu: mu.to_vec(),
        })
    }

    /// The best feasible pattern the heuristics find near the relaxation `relaxed`:
    /// the relaxation's values as they stand, with the flat blocks completed, and
    /// polished to a KKT point. `polish` enables the (costlier) Newton polish.
    pub(super) fn recover(
        &self,
        d: &Direction,
        relaxed: &Relaxed,
        perp_tol: f64,
        polish: bool,
    ) -> Option<Candidate> {
        let q = self.q();
        let zeta: Vec<f64> = (0..q)
            .map(|j| relaxed.zeta[j].clamp(self.lo[j], self.hi[j]))
            .collect();
        let (lam, mu) = (relaxed.lam, &relaxed.mu);
        let mut best: Option<Candidate> = None;
        let keep = |c: Option<Candidate>, best: &mut Option<Candidate>| {
            if let Some(c) = c
                && best.as_ref().is_none_or(|b| c.t > b.t)
            {
                *best = Some(c);
            }
        };
        keep(
            self.feasible_candidate(d, &zeta, lam, mu, perp_tol),
            &mut best,
        );
        // The pattern of zero controls (feasible when no constant flux leaves the box).
        keep(
            self.feasible_candidate(d, &vec![0.0; q], lam, mu, perp_tol),
            &mut best,
        );
        // Blocks whose lifted square is off the parabola: flat in the Lagrangian (the
        // relaxation left them anywhere on the chord) or convex between two ends.
        let loose: Vec<usize> = (0..q)
            .filter(|&j| {
                let w = self.hi[j] - self.lo[j];
                w > MIN_WIDTH && relaxed.s[j] - zeta[j] * zeta[j] > 1e-9 * w * w
            })
            .collect();
        if !loose.is_empty() {
            let mut z = zeta.clone();
            if self.complete(d, &mut z, &loose) {
                keep(self.feasible_candidate(d, &z, lam, mu, perp_tol), &mut best);
            }
            // Round the convex loose blocks to their ends with the signs that keep the
            // flux equalities balanced, then complete the flat ones.
            let (convex, flat): (Vec<usize>, Vec<usize>) = loose
                .iter()
                .partition(|&&j| d.cu[j][0] - lam * d.cp[j][0] > FLAT);
            // The flat blocks keep their lifted squares (so the perpendicular force is
            // unchanged); each sign pattern of theirs sets the imbalance the convex
            // blocks must cancel.
            if !convex.is_empty() && !flat.is_empty() {
                let patterns = 1usize << flat.len().min(MAX_FLAT_SIGNS);
                for pattern in 0..patterns {
                    let mut z = zeta.clone();
                    for (bit, &j) in flat.iter().enumerate() {
                        let m = relaxed.s[j].max(0.0).sqrt();
                        let v = if pattern >> bit & 1 == 1 { m } else { -m };
                        z[j] = v.clamp(self.lo[j], self.hi[j]);
                    }
                    self.round_balanced(&mut z, &convex);
                    if self.complete(d, &mut z, &flat) {
                        keep(self.feasible_candidate(d, &z, lam, mu, perp_tol), &mut best);
                        if best.is_some() {
                            break;
                        }
                    }
                }
            } else if !convex.is_empty() && polish {
                // No flat block to absorb the imbalance: the interior blocks do, at the
                // KKT point of the rounded pattern's face.
                let mut z = zeta.clone();
                self.round_balanced(&mut z, &convex);
                keep(self.polished(d, z, lam, mu, perp_tol), &mut best);
            }
        }
        if polish {
            let starts = [zeta.clone(), best.as_ref().map_or(zeta, |b| b.zeta.clone())];
            for start in starts {
                keep(self.polished(d, start, lam, mu, perp_tol), &mut best);
            }
        }
        best
    }

    /// The KKT point nearest `start`: blocks within [`PIN`] of an interval's end are held
    /// there, the others solved for stationarity with the multipliers.
    pub(super) fn polished(
        &self,
        d: &Direction,
        start: Vec<f64>,
        lam: f64,
        mu: &[f64],
        perp_tol: f64,
    ) -> Option<Candidate> {
        let mut z = start;
        let mut free = Vec::new();
        for (j, v) in z.iter_mut().enumerate() {
            let w = self.hi[j] - self.lo[j];
            if w <= MIN_WIDTH {
                continue;
            }
            if *v <= self.lo[j] + PIN * w {
                *v = self.lo[j];
            } else if *v >= self.hi[j] - PIN * w {
                *v = self.hi[j];
            } else {
                free.push(j);
            }
        }
        let (mut l, mut m) = (lam, mu.to_vec());
        if self.polish(d, &mut z, &mut free, &mut l, &mut m) {
            self.feasible_candidate(d, &z, l, &m, perp_tol)
        } else {
            None
        }
    }
}
