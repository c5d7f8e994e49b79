//! The modal method: spec 8.11.1's nearly modal form, evaluated as a residue sum.
//!
//! `A` is balanced (`Ab = D^-1 A D`, exact) and decomposed as `Ab X = X L`, with
//! `X` real: a pair `sigma +- j omega` contributes the columns `Re phi, Im phi`
//! (the spec's `Phi T^*` up to the factor sqrt 2) and `L` is block diagonal with
//! 2 x 2 blocks. With `B^ = X^-1 Bb` and `C^ = Cb X` (spec: `(Phi T^*)^-1 B`,
//! `C Phi T^*`) the spec's sum of 2 x 2 block inverses equals the complex
//! partial-fraction sum
//!
//! `H(s) = D + sum_k R_k / (s - lambda_k)`, `R_k = (C phi_k)(psi_k^T B)`,
//!
//! where for a pair `R = (c_re + j c_im)(b_re - j b_im) / 2` from the two real
//! columns of `C^` and rows of `B^`, and the conjugate pole carries `conj(R)`.
//! For many points this is one complex matrix product
//! `H^T (pm x N) = R^T (pm x n) * G (n x N)`, `G_kf = 1/(s_f - lambda_k)`, done
//! in cache-sized chunks of points by faer's matmul kernels.

use faer::linalg::matmul::matmul;
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{Accum, Mat, MatMut, Par};
use num_complex::Complex64;

use crate::eigen::real_eigen_balanced;
use crate::error::{LtiError, Result};
use crate::state_space::StateSpace;

/// Points per chunk of the residue product: `G` is `n x CHUNK` complex, 400 KB at
/// n = 400, so it stays in L2 next to `R`.
const CHUNK: usize = 64;

/// A system in residue form, ready to evaluate at many points.
pub(super) struct ModalForm {
    n: usize,
    p: usize,
    m: usize,
    /// All n eigenvalues (both members of each pair).
    lambda: Vec<Complex64>,
    /// `R^T`, `pm x n`: column k is `vec(R_k)` in `[output][input]` order.
    residues_t: Mat<Complex64>,
    /// `D` row-major, `p x m`.
    d: Vec<Complex64>,
    /// 1-norm condition estimate of the column-normalized eigenvector matrix `X`.
    pub(super) condition: f64,
    /// The scale of `A` (largest |lambda| and 1), for the near-pole tests.
    scale: f64,
}

impl ModalForm {
    /// Eigen decomposition with eigenvectors, LU of `X`, residues and a condition
    /// estimate of `X`.
    ///
    /// Errors when `X` is singular to working precision (a defective `A`).
    /// Cost: about 25 n^3 flops for the eigenvectors plus 2/3 n^3 for the LU.
    pub(super) fn new(sys: &StateSpace) -> Result<Self> {
        let (n, p, m) = (sys.states(), sys.outputs(), sys.inputs());
        let (eig, scale) = real_eigen_balanced(sys.a())?;
        let mut x = eig.vectors;
        // Unit columns (a pair normalized jointly, as one complex vector): the
        // condition number of X is then about the worst eigenvalue condition.
        let mut j = 0;
        while j < n {
            let width = if eig.im[j] != 0.0 && j + 1 < n { 2 } else { 1 };
            let norm = (j..j + width)
                .map(|c| (0..n).map(|i| x[(i, c)] * x[(i, c)]).sum::<f64>())
                .sum::<f64>()
                .sqrt();
            if norm > 0.0 {
                for c in j..j + width {
                    for i in 0..n {
                        x[(i, c)] /= norm;
                    }
                }
            }
            j += width;
        }
        let lu = PartialPivLu::new(x.as_ref());
        let pivots = (0..n).map(|i| lu.U()[(i, i)].abs());
        let (lo, hi) = pivots.fold((f64::INFINITY, 0.0_f64), |(lo, hi), u| {
            (lo.min(u), hi.max(u))
        });
        // Also catches NaN pivots (the comparison is then false).
        if n > 0
            && lo.partial_cmp(&((n as f64) * f64::EPSILON * hi))
                != Some(std::cmp::Ordering::Greater)
        {
            return Err(LtiError::Singular {
                what: "the eigenvector matrix (A is defective or nearly so; use the Hessenberg method)"
                    .into(),
                rcond: if hi > 0.0 { lo / hi } else { 0.0 },
            });
        }
        check_eigenvectors(sys.a(), &scale, &eig.re, &eig.im, &x)?;
        let condition = one_norm(&x) * inverse_one_norm_estimate(&lu, n);
        // Bb = D^-1 B, Cb = C D for the balanced basis.
        let bb = Mat::from_fn(n, m, |i, k| sys.b()[(i, k)] / scale[i]);
        let cb = Mat::from_fn(p, n, |i, k| sys.c()[(i, k)] * scale[k]);
        let b_hat = lu.solve(&bb);
        let c_hat = &cb * &x;
        let mut lambda = Vec::with_capacity(n);
        let mut residues_t = Mat::<Complex64>::zeros(p * m, n);
        let mut j = 0;
        while j < n {
            if eig.im[j] != 0.0 && j + 1 < n {
                let l = Complex64::new(eig.re[j], eig.im[j]);
                lambda.push(l);
                lambda.push(l.conj());
                for o in 0..p {
                    let c = Complex64::new(c_hat[(o, j)], c_hat[(o, j + 1)]);
                    for i in 0..m {
                        let b = Complex64::new(b_hat[(j, i)], -b_hat[(j + 1, i)]);
                        let r = 0.5 * c * b;
                        residues_t[(o * m + i, j)] = r;
                        residues_t[(o * m + i, j + 1)] = r.conj();
                    }
                }
                j += 2;
            } else {
                lambda.push(Complex64::new(eig.re[j], 0.0));
                for o in 0..p {
                    for i in 0..m {
                        residues_t[(o * m + i, j)] =
                            Complex64::new(c_hat[(o, j)] * b_hat[(j, i)], 0.0);
                    }
                }
                j += 1;
            }
        }
        let d = (0..p)
            .flat_map(|o| (0..m).map(move |i| (o, i)))
            .map(|(o, i)| Complex64::new(sys.d()[(o, i)], 0.0))
            .collect();
        let scale = lambda.iter().map(|l| l.norm()).fold(1.0_f64, f64::max);
        Ok(Self {
            n,
            p,
            m,
            lambda,
            residues_t,
            d,
            condition,
            scale,
        })
    }

    /// Flat `[point][output][input]` values at every point.
    ///
    /// Errors ([`LtiError::Singular`]) when a pole lies within `near * (max |lambda| + |s|)`
    /// of a point; `near` is at least `n eps` (a pole on the point to working precision).
    /// Cost per point: n complex divisions and n p m complex multiply-adds.
    pub(super) fn response(&self, points: &[Complex64], near: f64) -> Result<Vec<Complex64>> {
        let (n, pm) = (self.n, self.p * self.m);
        let zero = Complex64::new(0.0, 0.0);
        let mut values = vec![zero; points.len() * pm];
        let tol = near.max((n.max(1) as f64) * f64::EPSILON);
        let mut g = Mat::<Complex64>::zeros(n, CHUNK);
        for (chunk, out) in points.chunks(CHUNK).zip(values.chunks_mut(CHUNK * pm)) {
            let cols = chunk.len();
            for (f, &s) in chunk.iter().enumerate() {
                let denom = self.scale + s.norm();
                let col = g.col_mut(f).try_as_col_major_mut();
                let Some(col) = col.map(|c| c.as_slice_mut()) else {
                    return Err(LtiError::Invalid("internal: non-contiguous column".into()));
                };
                // One pass: G_kf = conj(z) / |z|^2 with z = s - lambda_k, and the
                // nearest pole for the singularity test.
                let mut nearest = f64::INFINITY;
                for (gk, &l) in col.iter_mut().zip(&self.lambda) {
                    let z = s - l;
                    let d2 = z.norm_sqr();
                    nearest = nearest.min(d2);
                    *gk = Complex64::new(z.re / d2, -z.im / d2);
                }
                if nearest.sqrt().partial_cmp(&(tol * denom)) != Some(std::cmp::Ordering::Greater) {
                    return Err(LtiError::Singular {
                        what: format!(
                            "sI - A at s = {s} (a pole lies on or next to the requested frequency)"
                        ),
                        rcond: nearest.sqrt() / denom,
                    });
                }
            }
            let dst = MatMut::from_column_major_slice_mut(out, pm, cols);
            matmul(
                dst,
                Accum::Replace,
                self.residues_t.as_ref(),
                g.as_ref().subcols(0, cols),
                Complex64::new(1.0, 0.0),
                Par::Seq,
            );
            for col in out.chunks_mut(pm) {
                for (h, d) in col.iter_mut().zip(&self.d) {
                    *h += d;
                }
            }
        }
        Ok(values)
    }
}

/// Largest column 1-norm.
fn one_norm(x: &Mat<f64>) -> f64 {
    (0..x.ncols())
        .map(|j| (0..x.nrows()).map(|i| x[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Hager's (Higham's) estimate of `|X^-1|_1` from the LU factors of `X`: a few
/// solves with `X` and `X^T`, O(n^2) each. A lower bound, usually within a factor 3.
fn inverse_one_norm_estimate(lu: &PartialPivLu<f64>, n: usize) -> f64 {
    if n == 0 {
        return 0.0;
    }
    let mut x = Mat::from_fn(n, 1, |_, _| 1.0 / n as f64);
    let mut estimate = 0.0;
    let mut last = usize::MAX;
    for _ in 0..5 {
        let y = lu.solve(&x);
        estimate = (0..n).map(|i| y[(i, 0)].abs()).sum::<f64>();
        let xi = Mat::from_fn(n, 1, |i, _| if y[(i, 0)] >= 0.0 { 1.0 } else { -1.0 });
        let z = lu.solve_transpose(&xi);
        let (jmax, zmax) = (0..n)
            .map(|i| (i, z[(i, 0)].abs()))
            .fold((0, 0.0), |b, c| if c.1 > b.1 { c } else { b });
        let ztx: f64 = (0..n).map(|i| z[(i, 0)] * x[(i, 0)]).sum();
        if zmax <= ztx || jmax == last {
            break;
        }
        last = jmax;
        x = Mat::from_fn(n, 1, |i, _| if i == jmax { 1.0 } else { 0.0 });
    }
    estimate
}

/// Verifies `A_b X = X Lambda` (balanced `A_b = D^-1 A D`, real layout) with one
/// deterministic probe vector: O(n^2). Exactly repeated eigenvalues can make the
/// back-substituted eigenvectors of the QR algorithm inaccurate without any other
/// sign; the modal sum would then be silently wrong, so this is an error and
/// [`super::FrequencyMethod::Auto`] falls back to the Hessenberg method.
fn check_eigenvectors(
    a: &Mat<f64>,
    scale: &[f64],
    re: &[f64],
    im: &[f64],
    x: &Mat<f64>,
) -> Result<()> {
    let n = x.nrows();
    // A fixed, irregular probe (no structure that could hide a bad column).
    let z: Vec<f64> = (0..n)
        .map(|k| 1.0 + ((k as f64 + 1.0) * 0.618_033_988_749_895).fract())
        .collect();
    // X Lambda z, column pairs as 2 x 2 blocks [[s, w], [-w, s]]: for v = xr + i xi,
    // A xr = s xr - w xi and A xi = w xr + s xi.
    let mut lz = vec![0.0; n];
    let mut j = 0;
    while j < n {
        if im[j] != 0.0 && j + 1 < n {
            lz[j] = re[j] * z[j] + im[j] * z[j + 1];
            lz[j + 1] = -im[j] * z[j] + re[j] * z[j + 1];
            j += 2;
        } else {
            lz[j] = re[j] * z[j];
            j += 1;
        }
    }
    let (mut residual, mut size) = (0.0_f64, 0.0_f64);
    let xz: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|k| x[(i, k)] * z[k]).sum())
        .collect();
    let a_norm = (0..n)
        .map(|i| {
            (0..n)
                .map(|k| (a[(i, k)] * scale[k] / scale[i]).abs())
                .sum::<f64>()
        })
        .fold(0.0_f64, f64::max);
    for i in 0..n {
        let axz: f64 = (0..n)
            .map(|k| a[(i, k)] * scale[k] / scale[i] * xz[k])
            .sum();
        let xlz: f64 = (0..n).map(|k| x[(i, k)] * lz[k]).sum();
        residual = residual.max((axz - xlz).abs());
        size = size.max(xz[i].abs());
    }
    let tolerance = 1e-10 * a_norm.max(f64::MIN_POSITIVE) * size.max(1.0) * (n as f64).sqrt();
    if residual.is_nan() || residual > tolerance {
        return Err(LtiError::Invalid(format!(
            "the eigenvectors do not satisfy A X = X Lambda (residual {residual:.3e}, \
             tolerance {tolerance:.3e}; repeated eigenvalues): use the Hessenberg method"
        )));
    }
    Ok(())
}
