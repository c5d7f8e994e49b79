//! The Hessenberg method: `A = Q H Q^T` once, then an O(n^2) solve per point.
//!
//! With `B~ = Q^T B` and `C~ = C Q`, `C (sI - A)^-1 B = C~ (sI - H)^-1 B~`. For
//! upper Hessenberg `H`, Gaussian elimination of `sI - H` needs to pivot only
//! between adjacent rows, giving `P (sI - H) = L U`. Instead of storing `U` and
//! back substituting, the elimination carries `W = C~ U^-1` along (row `k` of `U`
//! is final as soon as it is produced, and `W U = C~` is solved front to back)
//! and `Y = L^-1 P B~`, so `H(s) = W Y` is accumulated as a sum of outer products
//! in the same pass. Nothing is stored per point; every inner loop is an axpy over
//! split real/imaginary slices, which the compiler vectorizes.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::hessenberg::{hessenberg_in_place, hessenberg_in_place_scratch};
use faer::linalg::householder::{
    apply_block_householder_sequence_on_the_right_in_place_scratch,
    apply_block_householder_sequence_on_the_right_in_place_with_conj,
    apply_block_householder_sequence_transpose_on_the_left_in_place_scratch,
    apply_block_householder_sequence_transpose_on_the_left_in_place_with_conj,
};
use faer::linalg::qr::no_pivoting::factor::recommended_block_size;
use faer::{Conj, Mat, Par};
use num_complex::Complex64;

use crate::balance::balance;
use crate::error::{LtiError, Result};
use crate::state_space::StateSpace;

/// A system reduced to `(H, Q^T B, C Q, D)`, possibly of the dual (transposed)
/// system when that has fewer outputs: the per-point cost grows with the outputs.
pub(super) struct HessenbergForm {
    n: usize,
    /// Outputs and inputs of the reduced (possibly dual) system.
    p: usize,
    m: usize,
    /// `-H` row-major, `n x n` (zeros below the subdiagonal).
    neg_h: Vec<f64>,
    /// `Q^T B` row-major, `n x m`.
    bt: Vec<f64>,
    /// `C Q` row-major, `p x n`.
    ct: Vec<f64>,
    /// `D` row-major, `p x m` of the reduced system.
    d: Vec<f64>,
    /// True when the dual system `(A^T, C^T, B^T, D^T)` was reduced.
    dual: bool,
    /// Largest |H_ij|, the scale of the singularity test.
    h_max: f64,
}

impl HessenbergForm {
    /// Balances `A` (an exact diagonal similarity), then reduces it to Hessenberg
    /// form with Householder reflections and applies them to `B` and `C`.
    ///
    /// Cost: 10/3 n^3 flops for the reduction, O(n^2 (m + p)) for `B` and `C`.
    pub(super) fn new(sys: &StateSpace) -> Result<Self> {
        let (n, p0, m0) = (sys.states(), sys.outputs(), sys.inputs());
        let dual = m0 < p0;
        let (a, b, c, d) = if dual {
            (
                sys.a().transpose().to_owned(),
                sys.c().transpose().to_owned(),
                sys.b().transpose().to_owned(),
                sys.d().transpose().to_owned(),
            )
        } else {
            (
                sys.a().clone(),
                sys.b().clone(),
                sys.c().clone(),
                sys.d().clone(),
            )
        };
        let (p, m) = (c.nrows(), b.ncols());
        let bal = balance(&a);
        let mut h = bal.balanced;
        // Ab = D^-1 A D, so Bb = D^-1 B and Cb = C D.
        let mut bt = Mat::from_fn(n, m, |i, j| b[(i, j)] / bal.scale[i]);
        let mut ct = Mat::from_fn(p, n, |i, j| c[(i, j)] * bal.scale[j]);
        if n > 2 {
            let bs = recommended_block_size::<f64>(n - 1, n - 1);
            let mut householder = Mat::<f64>::zeros(bs, n - 1);
            let mut mem = MemBuffer::new(
                hessenberg_in_place_scratch::<f64>(n, bs, Par::Seq, Default::default())
                    .or(
                        apply_block_householder_sequence_transpose_on_the_left_in_place_scratch::<
                            f64,
                        >(n - 1, bs, m),
                    )
                    .or(
                        apply_block_householder_sequence_on_the_right_in_place_scratch::<f64>(
                            n - 1,
                            bs,
                            p,
                        ),
                    ),
            );
            let stack = MemStack::new(&mut mem);
            hessenberg_in_place(
                h.as_mut(),
                householder.as_mut(),
                Par::Seq,
                stack,
                Default::default(),
            );
            let basis = h.as_ref().submatrix(1, 0, n - 1, n - 1);
            apply_block_householder_sequence_transpose_on_the_left_in_place_with_conj(
                basis,
                householder.as_ref(),
                Conj::No,
                bt.as_mut().submatrix_mut(1, 0, n - 1, m),
                Par::Seq,
                stack,
            );
            apply_block_householder_sequence_on_the_right_in_place_with_conj(
                basis,
                householder.as_ref(),
                Conj::No,
                ct.as_mut().submatrix_mut(0, 1, p, n - 1),
                Par::Seq,
                stack,
            );
        }
        let mut neg_h = vec![0.0; n * n];
        let mut h_max = 0.0_f64;
        for i in 0..n {
            // Below the subdiagonal `h` holds the reflectors, not zeros.
            for j in i.saturating_sub(1)..n {
                neg_h[i * n + j] = -h[(i, j)];
                h_max = h_max.max(h[(i, j)].abs());
            }
        }
        let flat = |x: &Mat<f64>| -> Vec<f64> {
            (0..x.nrows())
                .flat_map(|i| (0..x.ncols()).map(move |j| x[(i, j)]))
                .collect()
        };
        Ok(Self {
            n,
            p,
            m,
            neg_h,
            bt: flat(&bt),
            ct: flat(&ct),
            d: flat(&d),
            dual,
            h_max,
        })
    }

    /// Flat `[point][output][input]` values of the original system at every point.
    ///
    /// Cost per point: about `(1 + min(p, m)) n^2 / 2` complex multiply-adds; no
    /// allocation inside the point loop.
    pub(super) fn response(&self, points: &[Complex64]) -> Result<Vec<Complex64>> {
        let (n, p, m) = (self.n, self.p, self.m);
        let mut values = vec![Complex64::new(0.0, 0.0); points.len() * p * m];
        let mut work = Workspace::new(n, p, m);
        for (k, &s) in points.iter().enumerate() {
            self.evaluate(s, &mut work)?;
            let out = &mut values[k * p * m..(k + 1) * p * m];
            for o in 0..p {
                for i in 0..m {
                    let h = work.acc[o * m + i] + self.d[o * m + i];
                    if !(h.re.is_finite() && h.im.is_finite()) {
                        return Err(singular(s, 0.0));
                    }
                    // The dual system's H is the transpose of the original one.
                    let (oo, ii, mm) = if self.dual { (i, o, p) } else { (o, i, m) };
                    out[oo * mm + ii] = h;
                }
            }
        }
        Ok(values)
    }

    /// `C~ (sI - H)^-1 B~` into `work.acc` (p x m, row-major).
    fn evaluate(&self, s: Complex64, work: &mut Workspace) -> Result<()> {
        let (n, p, m) = (self.n, self.p, self.m);
        work.acc.fill(Complex64::new(0.0, 0.0));
        if n == 0 {
            return Ok(());
        }
        let tol = (n as f64) * f64::EPSILON * (self.h_max + s.norm());
        let Workspace {
            r_re,
            r_im,
            q_re,
            q_im,
            c_re,
            c_im,
            rhs_r,
            rhs_q,
            w,
            acc,
        } = work;
        // Carried row r: row 0 of sI - H, and its right-hand side.
        r_re.copy_from_slice(&self.neg_h[..n]);
        r_im.fill(0.0);
        r_re[0] += s.re;
        r_im[0] += s.im;
        for (r, &b) in rhs_r.iter_mut().zip(&self.bt[..m]) {
            *r = Complex64::new(b, 0.0);
        }
        c_re.copy_from_slice(&self.ct);
        c_im.fill(0.0);
        for k in 0..n {
            // `u_is_q`: row k of U is the fresh row k+1 (adjacent-row pivoting).
            let mut u_is_q = false;
            if k + 1 < n {
                let row = &self.neg_h[(k + 1) * n..(k + 2) * n];
                q_re[k..].copy_from_slice(&row[k..]);
                q_im[k..].fill(0.0);
                q_re[k + 1] += s.re;
                q_im[k + 1] += s.im;
                for (r, &b) in rhs_q.iter_mut().zip(&self.bt[(k + 1) * m..(k + 2) * m]) {
                    *r = Complex64::new(b, 0.0);
                }
                let rk = Complex64::new(r_re[k], r_im[k]);
                let qk = Complex64::new(q_re[k], q_im[k]);
                u_is_q = qk.norm_sqr() > rk.norm_sqr();
            }
            let (u_re, u_im, o_re, o_im, rhs_u, rhs_o) = if u_is_q {
                (
                    &**q_re,
                    &**q_im,
                    &mut **r_re,
                    &mut **r_im,
                    &**rhs_q,
                    &mut **rhs_r,
                )
            } else {
                (
                    &**r_re,
                    &**r_im,
                    &mut **q_re,
                    &mut **q_im,
                    &**rhs_r,
                    &mut **rhs_q,
                )
            };
            let ukk = Complex64::new(u_re[k], u_im[k]);
            if ukk.norm() <= tol {
                return Err(singular(s, ukk.norm() / (self.h_max + s.norm())));
            }
            let inv = ukk.inv();
            // W U = C~, front to back: w_k = c_k / u_kk, then c_j -= w_k u_kj (j > k).
            for (o, wo) in w.iter_mut().enumerate().take(p) {
                let row = o * n;
                let wk = Complex64::new(c_re[row + k], c_im[row + k]) * inv;
                *wo = wk;
                axpy_neg(
                    &mut c_re[row + k + 1..row + n],
                    &mut c_im[row + k + 1..row + n],
                    wk,
                    &u_re[k + 1..],
                    &u_im[k + 1..],
                );
            }
            for o in 0..p {
                for i in 0..m {
                    acc[o * m + i] += w[o] * rhs_u[i];
                }
            }
            if k + 1 < n {
                let l = Complex64::new(o_re[k], o_im[k]) * inv;
                axpy_neg(
                    &mut o_re[k + 1..],
                    &mut o_im[k + 1..],
                    l,
                    &u_re[k + 1..],
                    &u_im[k + 1..],
                );
                for i in 0..m {
                    rhs_o[i] -= l * rhs_u[i];
                }
                if !u_is_q {
                    // The updated fresh row is the next carried row.
                    std::mem::swap(r_re, q_re);
                    std::mem::swap(r_im, q_im);
                    std::mem::swap(rhs_r, rhs_q);
                }
            }
        }
        Ok(())
    }
}

/// `y -= a x` on split complex slices of equal length (vectorizes: no reduction).
#[inline]
fn axpy_neg(y_re: &mut [f64], y_im: &mut [f64], a: Complex64, x_re: &[f64], x_im: &[f64]) {
    let len = y_re.len().min(y_im.len()).min(x_re.len()).min(x_im.len());
    let (y_re, y_im, x_re, x_im) = (
        &mut y_re[..len],
        &mut y_im[..len],
        &x_re[..len],
        &x_im[..len],
    );
    for (((yr, yi), &xr), &xi) in y_re.iter_mut().zip(y_im.iter_mut()).zip(x_re).zip(x_im) {
        *yr -= a.re * xr - a.im * xi;
        *yi -= a.re * xi + a.im * xr;
    }
}

/// Buffers reused across points, so the point loop never allocates.
struct Workspace {
    r_re: Vec<f64>,
    r_im: Vec<f64>,
    q_re: Vec<f64>,
    q_im: Vec<f64>,
    c_re: Vec<f64>,
    c_im: Vec<f64>,
    rhs_r: Vec<Complex64>,
    rhs_q: Vec<Complex64>,
    w: Vec<Complex64>,
    acc: Vec<Complex64>,
}

impl Workspace {
    fn new(n: usize, p: usize, m: usize) -> Self {
        let z = Complex64::new(0.0, 0.0);
        Self {
            r_re: vec![0.0; n],
            r_im: vec![0.0; n],
            q_re: vec![0.0; n],
            q_im: vec![0.0; n],
            c_re: vec![0.0; p * n],
            c_im: vec![0.0; p * n],
            rhs_r: vec![z; m],
            rhs_q: vec![z; m],
            w: vec![z; p],
            acc: vec![z; p * m],
        }
    }
}

fn singular(s: Complex64, rcond: f64) -> LtiError {
    LtiError::Singular {
        what: format!("sI - A at s = {s} (a pole lies on the requested frequency)"),
        rcond,
    }
}
