//! The convex relaxation of a branch-and-bound node, solved by a primal-dual interior
//! point method.
//!
//! A node restricts each block value to an interval `[l_j, h_j]`. Replacing `ζ_j²` by a
//! lifted variable `s_j` in the convex hull of the parabola over the interval,
//! `ζ_j² <= s_j <= (l_j + h_j) ζ_j − l_j h_j`, makes the objective and the perpendicular
//! force linear, so the relaxation is a convex programme whose optimum bounds the node's
//! capacity from above. Its Lagrangian dual is the separable dual of
//! [`super::blocks`], so the equality multipliers `(λ, μ)` of any iterate give a bound
//! evaluated exactly in closed form: the bound is valid whatever the accuracy of the
//! iterate that produced the multipliers.
//!
//! The method follows the central path of the KKT system (stationarity, the equalities,
//! and `κ_i g_i = τ` for the two inequalities `g_i` of each block and their multipliers
//! `κ_i`) by Newton steps from an infeasible start, with Mehrotra's adaptive centring.
//! Each step eliminates the 2 × 2 block of each `(ζ_j, s_j)` and solves the
//! `(1 + k) × (1 + k)` Schur complement of the equalities by Cholesky: `O(q k² + k³)` per
//! step, typically 15 to 30 steps per node.

use super::blocks::{Blocks, Direction};

/// Width below which a block is held at its interval's midpoint.
pub(super) const MIN_WIDTH: f64 = 1e-12;

/// Equality residual (scaled units) of an iterate counted as feasible.
const FEASIBLE: f64 = 1e-10;

/// Equality residual (scaled units) above which a relaxation that did not close is
/// suspected infeasible, and its multipliers' rays are followed.
const SUSPECT_INFEASIBLE: f64 = 1e-7;

/// Doublings along a multiplier ray (to about 1e15 times the start).
const RAY_DOUBLINGS: usize = 50;

/// Most interior-point iterations per node.
const MAX_ITERATIONS: usize = 80;

/// The outcome of a node relaxation.
#[derive(Debug, Clone)]
pub(super) struct Relaxed {
    /// The lowest dual bound found (scaled units): the node holds no pattern better.
    pub(super) bound: f64,
    /// Its multipliers: `λ`, then `μ`.
    pub(super) lam: f64,
    pub(super) mu: Vec<f64>,
    /// The relaxation's block values and lifted squares at the last iterate.
    pub(super) zeta: Vec<f64>,
    pub(super) s: Vec<f64>,
    /// Smallest largest-residual of the equalities over the iterates (scaled units): a
    /// relaxation that cannot bring it down is infeasible.
    pub(super) violation: f64,
}

/// One active block's state.
#[derive(Debug, Clone, Copy, Default)]
struct Block {
    j: usize,
    z: f64,
    s: f64,
    /// Multipliers of `g1 = s − z² >= 0` and `g2 = (l + h) z − l h − s >= 0`.
    k1: f64,
    k2: f64,
    /// Step.
    dz: f64,
    ds: f64,
    dk1: f64,
    dk2: f64,
    /// Inverse of the condensed 2 × 2 Hessian (zz, zs, ss) and the condensed right-hand
    /// side of the current step.
    hinv: [f64; 3],
    rx: [f64; 2],
}

/// Reusable buffers of the interior-point method.
#[derive(Debug, Default)]
pub(super) struct Workspace {
    blocks: Vec<Block>,
    schur: Vec<f64>,
    rhs: Vec<f64>,
    dy: Vec<f64>,
    y: Vec<f64>,
    rp: Vec<f64>,
}

/// Largest `α` keeping `s − z² > 0` along `(dz, ds)` from a point where `g1 > 0`.
fn parabola_step(g1: f64, z: f64, dz: f64, ds: f64) -> f64 {
    let b = ds - 2.0 * z * dz;
    let disc = b * b + 4.0 * dz * dz * g1;
    let den = disc.sqrt() - b;
    if den <= 0.0 {
        f64::INFINITY
    } else {
        2.0 * g1 / den
    }
}

/// In-place Cholesky solve of the SPD `a` (m × m, row-major) against `b`; false if not
/// positive definite.
fn cholesky_solve(a: &mut [f64], b: &mut [f64], m: usize) -> bool {
    for i in 0..m {
        for j in 0..=i {
            let mut s = a[i * m + j];
            for k in 0..j {
                s -= a[i * m + k] * a[j * m + k];
            }
            if i == j {
                if s.is_nan() || s <= 0.0 {
                    return false;
                }
                a[i * m + i] = s.sqrt();
            } else {
                a[i * m + j] = s / a[j * m + j];
            }
        }
    }
    for i in 0..m {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * m + k] * b[k];
        }
        b[i] = s / a[i * m + i];
    }
    for i in (0..m).rev() {
        let mut s = b[i];
        for k in i + 1..m {
            s -= a[k * m + i] * b[k];
        }
        b[i] = s / a[i * m + i];
    }
    true
}

/// Coefficient of block `j`'s `ζ` in equality row `row` (row 0: the perpendicular force).
fn row_z(blocks: &Blocks, d: &Direction, row: usize, j: usize) -> f64 {
    if row == 0 {
        d.cp[j][1]
    } else {
        blocks.e[(row - 1) * blocks.q() + j]
    }
}

/// Solves the relaxation of the node `[lo, hi]` in direction `d`. Stops as soon as the
/// bound falls below `cutoff` (the node cannot improve on the incumbent), the relaxation
/// is solved to `tol` (scaled units), or the node is certain to stay open.
pub(super) fn relax(
    blocks: &Blocks,
    d: &Direction,
    lo: &[f64],
    hi: &[f64],
    cutoff: f64,
    tol: f64,
    ws: &mut Workspace,
) -> Relaxed {
    let q = blocks.q();
    let k = blocks.k;
    let m = 1 + k;
    // Fixed blocks at their midpoints; their force and equality terms are constants.
    let mut zeta = vec![0.0; q];
    let mut constant = d.const_u;
    let mut b = vec![0.0; m];
    b[0] = -d.const_p;
    ws.blocks.clear();
    for j in 0..q {
        let (cu, cp) = (&d.cu[j], &d.cp[j]);
        constant += cu[2];
        b[0] -= cp[2];
        let (l, h) = (lo[j], hi[j]);
        if h - l > MIN_WIDTH {
            // Start at the centre of the hull with unit complementarity.
            let z = 0.5 * (l + h);
            let s = z * z + 0.125 * (h - l) * (h - l);
            let g = 0.125 * (h - l) * (h - l);
            ws.blocks.push(Block {
                j,
                z,
                s,
                k1: 1.0 / g,
                k2: 1.0 / g,
                ..Block::default()
            });
            continue;
        }
        let z = 0.5 * (l + h);
        zeta[j] = z;
        constant += (cu[0] * z + cu[1]) * z;
        b[0] -= (cp[0] * z + cp[1]) * z;
        for (row, br) in b[1..].iter_mut().enumerate() {
            *br -= blocks.e[row * q + j] * z;
        }
    }
    let na = ws.blocks.len();
    ws.schur.resize(m * m, 0.0);
    ws.rhs.resize(m, 0.0);
    ws.dy.resize(m, 0.0);
    ws.rp.resize(m, 0.0);
    ws.y.clear();
    ws.y.resize(m, 0.0);

    let mut best = Relaxed {
        bound: f64::INFINITY,
        lam: 0.0,
        mu: vec![0.0; k],
        zeta,
        s: vec![0.0; q],
        violation: f64::INFINITY,
    };
    let n_ineq = (2 * na).max(1) as f64;
    let mut mu_y = vec![0.0; k];
    for _ in 0..MAX_ITERATIONS {
        // The exact bound at the current multipliers.
        mu_y.copy_from_slice(&ws.y[1..]);
        let bound = blocks.dual_value(d, lo, hi, ws.y[0], &mu_y);
        if bound < best.bound {
            best.bound = bound;
            best.lam = ws.y[0];
            best.mu.copy_from_slice(&mu_y);
        }
        // Residuals: equalities and complementarity.
        ws.rp.copy_from_slice(&b);
        let mut obj = constant;
        let mut comp = 0.0;
        for blk in &ws.blocks {
            let (cu, cp) = (&d.cu[blk.j], &d.cp[blk.j]);
            ws.rp[0] -= cp[1] * blk.z + cp[0] * blk.s;
            for row in 1..m {
                ws.rp[row] -= row_z(blocks, d, row, blk.j) * blk.z;
            }
            obj += cu[1] * blk.z + cu[0] * blk.s;
            let (l, h) = (lo[blk.j], hi[blk.j]);
            let g1 = blk.s - blk.z * blk.z;
            let g2 = (l + h) * blk.z - l * h - blk.s;
            comp += blk.k1 * g1 + blk.k2 * g2;
        }
        let viol = ws.rp.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
        best.violation = best.violation.min(viol);
        let mu_c = comp / n_ineq;
        if best.bound < cutoff {
            break;
        }
        let gap = best.bound - obj;
        let feasible = viol <= FEASIBLE;
        if feasible
            && (gap <= tol
                || mu_c * n_ineq <= 1e-3 * tol
                || (cutoff.is_finite() && gap <= 0.05 * (best.bound - cutoff)))
        {
            break;
        }
        // Newton directions: predictor (τ = 0), then corrector with Mehrotra's centring.
        let mut alpha = 0.0;
        let mut tau = 0.0;
        for pass in 0..2 {
            ws.schur.iter_mut().for_each(|x| *x = 0.0);
            ws.rhs.iter_mut().for_each(|x| *x = 0.0);
            for blk in ws.blocks.iter_mut() {
                let j = blk.j;
                let (cu, cp) = (&d.cu[j], &d.cp[j]);
                let (l, h) = (lo[j], hi[j]);
                let mj = l + h;
                let (z, s) = (blk.z, blk.s);
                let g1 = s - z * z;
                let g2 = mj * z - l * h - s;
                // ∇g1 = (−2z, 1), ∇g2 = (m, −1).
                let (w1, w2) = (blk.k1 / g1, blk.k2 / g2);
                let hzz = 2.0 * blk.k1 + w1 * 4.0 * z * z + w2 * mj * mj;
                let hzs = -w1 * 2.0 * z - w2 * mj;
                let hss = w1 + w2;
                let det = hzz * hss - hzs * hzs;
                let hinv = [hss / det, -hzs / det, hzz / det];
                // Stationarity residual r_d = c + κ1 ∇g1 + κ2 ∇g2 − Aᵀ y.
                let mut aty_z = 0.0;
                for row in 0..m {
                    aty_z += row_z(blocks, d, row, j) * ws.y[row];
                }
                let aty_s = cp[0] * ws.y[0];
                let rdz = cu[1] - 2.0 * z * blk.k1 + mj * blk.k2 - aty_z;
                let rds = cu[0] + blk.k1 - blk.k2 - aty_s;
                // r_x = r_d + Σ ∇g_i (τ / g_i − κ_i).
                let (c1, c2) = (tau / g1 - blk.k1, tau / g2 - blk.k2);
                let rx = [rdz - 2.0 * z * c1 + mj * c2, rds + c1 - c2];
                blk.hinv = hinv;
                blk.rx = rx;
                let vz = hinv[0] * rx[0] + hinv[1] * rx[1];
                let vs = hinv[1] * rx[0] + hinv[2] * rx[1];
                for r1 in 0..m {
                    let az1 = row_z(blocks, d, r1, j);
                    let as1 = if r1 == 0 { cp[0] } else { 0.0 };
                    ws.rhs[r1] += az1 * vz + as1 * vs;
                    for r2 in 0..=r1 {
                        let az2 = row_z(blocks, d, r2, j);
                        let as2 = if r2 == 0 { cp[0] } else { 0.0 };
                        ws.schur[r1 * m + r2] += az1 * (hinv[0] * az2 + hinv[1] * as2)
                            + as1 * (hinv[1] * az2 + hinv[2] * as2);
                    }
                }
            }
            for r1 in 0..m {
                // A tiny regularization keeps a row that no active block reaches solvable.
                ws.schur[r1 * m + r1] += 1e-14 * (1.0 + ws.schur[r1 * m + r1]);
                for r2 in 0..r1 {
                    ws.schur[r2 * m + r1] = ws.schur[r1 * m + r2];
                }
            }
            // (A H⁻¹ Aᵀ) dy = A H⁻¹ r_x − r_p.
            for row in 0..m {
                ws.dy[row] = ws.rhs[row] - ws.rp[row];
            }
            if !cholesky_solve(&mut ws.schur, &mut ws.dy, m) {
                alpha = 0.0;
                break;
            }
            // dx = H⁻¹ (r_x − Aᵀ dy), dκ_i = (τ − κ_i g_i − κ_i ∇g_i·dx) / g_i.
            let mut amax: f64 = 1.0 / 0.99;
            for blk in ws.blocks.iter_mut() {
                let j = blk.j;
                let cp0 = d.cp[j][0];
                let mut atz = 0.0;
                for row in 0..m {
                    atz += row_z(blocks, d, row, j) * ws.dy[row];
                }
                let ats = cp0 * ws.dy[0];
                let (rz, rs) = (blk.rx[0] - atz, blk.rx[1] - ats);
                let hinv = blk.hinv;
                blk.dz = hinv[0] * rz + hinv[1] * rs;
                blk.ds = hinv[1] * rz + hinv[2] * rs;
                let (l, h) = (lo[j], hi[j]);
                let mj = l + h;
                let (z, s) = (blk.z, blk.s);
                let g1 = s - z * z;
                let g2 = mj * z - l * h - s;
                let dg1 = -2.0 * z * blk.dz + blk.ds;
                let dg2 = mj * blk.dz - blk.ds;
                blk.dk1 = (tau - blk.k1 * g1 - blk.k1 * dg1) / g1;
                blk.dk2 = (tau - blk.k2 * g2 - blk.k2 * dg2) / g2;
                amax = amax.min(parabola_step(g1, z, blk.dz, blk.ds));
                if dg2 < 0.0 {
                    amax = amax.min(g2 / -dg2);
                }
                if blk.dk1 < 0.0 {
                    amax = amax.min(blk.k1 / -blk.dk1);
                }
                if blk.dk2 < 0.0 {
                    amax = amax.min(blk.k2 / -blk.dk2);
                }
            }
            alpha = (0.99 * amax).min(1.0);
            if pass == 0 {
                // Complementarity after the affine step sets the centring.
                let mut comp_aff = 0.0;
                for blk in &ws.blocks {
                    let (l, h) = (lo[blk.j], hi[blk.j]);
                    let z = blk.z + alpha * blk.dz;
                    let s = blk.s + alpha * blk.ds;
                    let g1 = s - z * z;
                    let g2 = (l + h) * z - l * h - s;
                    comp_aff += (blk.k1 + alpha * blk.dk1) * g1 + (blk.k2 + alpha * blk.dk2) * g2;
                }
                let sigma = (comp_aff / (mu_c * n_ineq)).clamp(0.0, 1.0).powi(3);
                tau = sigma * mu_c;
            }
        }
        // A stalled step (the iterate at the limit of the arithmetic) ends the solve.
        if alpha.is_nan() || alpha <= 1e-10 {
            break;
        }
        for blk in ws.blocks.iter_mut() {
            blk.z += alpha * blk.dz;
            blk.s += alpha * blk.ds;
            blk.k1 += alpha * blk.dk1;
            blk.k2 += alpha * blk.dk2;
        }
        for row in 0..m {
            ws.y[row] += alpha * ws.dy[row];
        }
    }
    if best.bound >= cutoff && best.violation > SUSPECT_INFEASIBLE {
        follow_rays(blocks, d, lo, hi, cutoff, ws, &mut best);
    }
    for blk in &ws.blocks {
        best.zeta[blk.j] = blk.z;
        best.s[blk.j] = blk.s;
    }
    for j in 0..q {
        if hi[j] - lo[j] <= MIN_WIDTH {
            best.s[j] = best.zeta[j] * best.zeta[j];
        }
    }
    best
}

/// Lowers `best.bound` along rays of the multipliers, for a node the interior-point
/// method could not make feasible. Over an infeasible node the dual is unbounded below
/// along a Farkas ray: the final multipliers scaled up and the final step continued (an
/// infeasible-start method drifts along the ray), and `λ` alone in either sign, with the
/// flux multipliers kept or dropped (a node whose perpendicular force cannot vanish:
/// the typical infeasible node of a current law, a small box of controls). Every value
/// is the exact dual at some multipliers, so the bound stays valid whatever the rays
/// are; a feasible node merely keeps its bound.
fn follow_rays(
    blocks: &Blocks,
    d: &Direction,
    lo: &[f64],
    hi: &[f64],
    cutoff: f64,
    ws: &Workspace,
    best: &mut Relaxed,
) {
    let m = ws.y.len();
    let kept = best.mu.clone();
    let (lam0, y, dy) = (best.lam, &ws.y, &ws.dy);
    let mut mu = vec![0.0; m - 1];
    for ray in 0..6 {
        let mut c = 1.0;
        for _ in 0..RAY_DOUBLINGS {
            c *= 2.0;
            let lam = match ray {
                0 => {
                    mu.iter_mut().zip(&y[1..]).for_each(|(u, v)| *u = c * v);
                    c * y[0]
                }
                1 => {
                    for (u, (v, dv)) in mu.iter_mut().zip(y[1..].iter().zip(&dy[1..])) {
                        *u = v + c * dv;
                    }
                    y[0] + c * dy[0]
                }
                2 | 3 => {
                    mu.copy_from_slice(&kept);
                    lam0 + if ray == 2 { c } else { -c }
                }
                _ => {
                    mu.iter_mut().for_each(|u| *u = 0.0);
                    if ray == 4 { c } else { -c }
                }
            };
            if !(lam.is_finite() && mu.iter().all(|v| v.is_finite())) {
                break;
            }
            let bound = blocks.dual_value(d, lo, hi, lam, &mu);
            if bound < best.bound {
                best.bound = bound;
                best.lam = lam;
                best.mu.copy_from_slice(&mu);
                if bound < cutoff {
                    return;
                }
            }
        }
    }
}
