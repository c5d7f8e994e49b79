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
//!
//! Exactly repeated eigenvalues (identical subsystems, such as the x and y planes
//! of a rotor) have no reliable QR eigenvectors. Eigenvalues within
//! [`cluster::CLUSTER_TOLERANCE`] (relative to their size) of each other, or close
//! enough that the residual of a QR eigenvector over the gap exceeds
//! [`cluster::ACCURACY`], form a cluster. Its real invariant subspace is found by
//! block inverse iteration on the Hessenberg form ([`cluster`]); the cluster stays
//! one small real block `L_c` of the otherwise diagonal form (`Ab X = X L`), and
//! contributes `C^_c (sI - L_c)^-1 B^_c` by an r x r dense solve per point. A
//! cluster whose block is not a multiple of the identity (distinct close
//! eigenvalues, or a Jordan-like coupling; see [`SEMISIMPLE_TOLERANCE`]) is still
//! evaluated exactly, but the reported condition is infinite so that
//! [`super::FrequencyMethod::Auto`] prefers Hessenberg, as it does when the
//! estimated error `residual / gap` of any eigenvector or cluster basis exceeds
//! 1e-9 (a stiff `A`, whose large norm makes `eps |A| / gap` large).

use faer::linalg::matmul::matmul;
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{Accum, Mat, MatMut, Par};
use num_complex::Complex64;

use super::cluster::{self, SEMISIMPLE_TOLERANCE};

use crate::balance::balance;
use crate::eigen::real_eigen_balanced;
use crate::error::{LtiError, Result};
use crate::state_space::StateSpace;

/// Points per chunk of the residue product: `G` is `n x CHUNK` complex, 400 KB at
/// n = 400, so it stays in L2 next to `R`.
const CHUNK: usize = 64;

/// One diagonal block of the modal form, in column order of `X`.
#[derive(Debug, Clone, Copy)]
enum Item {
    /// A simple real eigenvalue: column `col`.
    Real { col: usize, value: f64 },
    /// A simple pair `re +- j im`: columns `col` (real part), `col + 1` (imaginary part).
    Pair { col: usize, re: f64, im: f64 },
    /// Cluster `index` of [`ModalForm::clusters`], columns `col..col + width`.
    Cluster { col: usize, index: usize },
}

/// A cluster of (nearly) equal eigenvalues kept as one real block `L`
/// (`Ab X_c = X_c L`), evaluated by a small dense solve per point.
struct ClusterBlock {
    /// Real dimension r.
    r: usize,
    /// `L`, row-major `r x r`.
    l: Vec<f64>,
    /// `B^` rows of the cluster, row-major `r x m`.
    b: Vec<f64>,
    /// `C^` columns of the cluster, row-major `p x r`.
    c: Vec<f64>,
    /// Its eigenvalues (both halves of the plane), for the near-pole test.
    lambda: Vec<Complex64>,
    /// False when the block is not a multiple of the identity (a defective cluster).
    semisimple: bool,
    /// `|Ab X_c - X_c L|_F` of the orthonormal basis `X_c`.
    residual: f64,
}

/// A system in residue form, ready to evaluate at many points.
pub(super) struct ModalForm {
    p: usize,
    m: usize,
    /// The eigenvalues of the simple (residue) part, both members of each pair.
    lambda: Vec<Complex64>,
    /// `R^T`, `pm x n_r`: column k is `vec(R_k)` in `[output][input]` order.
    residues_t: Mat<Complex64>,
    /// Clusters of repeated eigenvalues, one block each.
    clusters: Vec<ClusterBlock>,
    /// `D` row-major, `p x m`.
    d: Vec<Complex64>,
    /// 1-norm condition estimate of the column-normalized eigenvector matrix `X`;
    /// infinite when a cluster block is not a multiple of the identity (no
    /// eigenvector basis is used) or the estimated error of the basis is too large.
    pub(super) condition: f64,
    /// The scale of `A` (largest |lambda| and 1), for the near-pole tests.
    scale: f64,
}

impl ModalForm {
    /// Eigen decomposition with eigenvectors, invariant subspaces of the clusters of
    /// repeated eigenvalues, LU of `X`, residues and a condition estimate of `X`.
    ///
    /// Errors when `X` is singular to working precision (a defective `A` whose
    /// Jordan chains are not caught as clusters), when `Ab X = X L` fails the
    /// residual test, and when the inverse iteration of a cluster collapses.
    /// Cost: about 25 n^3 flops for the eigenvectors, 2 n^3 for their residuals
    /// and 2/3 n^3 for the LU; with
    /// clusters also 10/3 n^3 for a Hessenberg reduction and O(n^2) per cluster
    /// member and sweep.
    pub(super) fn new(sys: &StateSpace) -> Result<Self> {
        let (n, p, m) = (sys.states(), sys.outputs(), sys.inputs());
        let (eig, scale) = real_eigen_balanced(sys.a())?;
        let mut all = Vec::with_capacity(n);
        let mut partner: Vec<usize> = (0..n).collect();
        let mut j = 0;
        while j < n {
            if eig.im[j] != 0.0 && j + 1 < n {
                all.push(Complex64::new(eig.re[j], eig.im[j]));
                all.push(Complex64::new(eig.re[j], -eig.im[j]));
                partner[j] = j + 1;
                partner[j + 1] = j;
                j += 2;
            } else {
                all.push(Complex64::new(eig.re[j], 0.0));
                j += 1;
            }
        }
        let lambda_scale = all.iter().map(|l| l.norm()).fold(1.0_f64, f64::max);
        let floor = 1e3 * f64::EPSILON * lambda_scale;
        // The QR eigenvector of lambda_j is off by about r_j / gap_j (r_j its residual
        // as a unit vector, gap_j the distance to the next eigenvalue): eigenvalues
        // closer than r_j / ACCURACY are clustered (and then evaluated exactly).
        // (A garbage vector, as for exactly repeated eigenvalues, has a huge residual:
        // the radius is capped, and the relative tolerance catches those.)
        let residuals = eigenvector_residuals(sys.a(), &scale, &eig.vectors, &all, &partner);
        let radius: Vec<f64> = residuals
            .iter()
            .zip(&all)
            .map(|(&r, l)| (r / cluster::ACCURACY).min(cluster::RADIUS_CAP * l.norm()))
            .collect();
        let clusters = cluster::find_clusters(&all, &partner, &radius, floor);
        if let Some(c) = clusters
            .iter()
            .find(|c| c.members.len() * if c.complex { 2 } else { 1 } > cluster::MAX_DIMENSION)
        {
            return Err(LtiError::Invalid(format!(
                "a cluster of {} close eigenvalues is too large for the modal form (at most {} \
                 real dimensions): use the Hessenberg method",
                c.members.len(),
                cluster::MAX_DIMENSION
            )));
        }
        let mut in_cluster = vec![false; n];
        for c in &clusters {
            for &i in &c.members {
                in_cluster[i] = true;
                in_cluster[partner[i]] = true;
            }
        }
        // X: the simple eigenvectors (unit columns; a pair normalized jointly, as one
        // complex vector, so the condition of X is about the worst eigenvalue
        // condition), then an orthonormal basis per cluster.
        let mut x = Mat::<f64>::zeros(n, n);
        let mut items = Vec::new();
        let mut col = 0;
        let mut j = 0;
        while j < n {
            let width = if partner[j] != j { 2 } else { 1 };
            if !in_cluster[j] {
                let norm = (j..j + width)
                    .map(|c| (0..n).map(|i| eig.vectors[(i, c)].powi(2)).sum::<f64>())
                    .sum::<f64>()
                    .sqrt();
                let norm = if norm > 0.0 { norm } else { 1.0 };
                for c in 0..width {
                    for i in 0..n {
                        x[(i, col + c)] = eig.vectors[(i, j + c)] / norm;
                    }
                }
                items.push(if width == 2 {
                    Item::Pair {
                        col,
                        re: eig.re[j],
                        im: eig.im[j],
                    }
                } else {
                    Item::Real {
                        col,
                        value: eig.re[j],
                    }
                });
                col += width;
            }
            j += width;
        }
        let mut blocks = Vec::with_capacity(clusters.len());
        if !clusters.is_empty() {
            let bal = balance(sys.a());
            if bal.scale != scale {
                return Err(LtiError::Invalid(
                    "internal: balancing is not reproducible".into(),
                ));
            }
            let hess = cluster::Hessenberg::new(&bal.balanced);
            for (index, c) in clusters.iter().enumerate() {
                let k = c.members.len();
                // Each member's own eigenvalue as its shift; a self-conjugate
                // cluster uses real shifts, so that its basis stays real.
                let shifts: Vec<Complex64> = c
                    .members
                    .iter()
                    .map(|&i| {
                        if c.complex {
                            all[i]
                        } else {
                            Complex64::new(all[i].re, 0.0)
                        }
                    })
                    .collect();
                let v = hess.invariant_subspace(&shifts)?;
                let proj = hess.projected(&v);
                let mu = (0..k).map(|i| proj[i * k + i]).sum::<Complex64>() / k as f64;
                let departure = (0..k)
                    .flat_map(|r| (0..k).map(move |q| (r, q)))
                    .map(|(r, q)| {
                        let e = if r == q { mu } else { Complex64::new(0.0, 0.0) };
                        (proj[r * k + q] - e).norm_sqr()
                    })
                    .sum::<f64>()
                    .sqrt();
                // Real columns spanning the cluster's real invariant subspace: the
                // real parts (a self-conjugate cluster has a real shift and stays
                // real), and for a complex cluster also the imaginary parts.
                let r = if c.complex { 2 * k } else { k };
                let mut xc =
                    Mat::from_fn(n, r, |i, q| if q < k { v[q][i].re } else { v[q - k][i].im });
                hess.to_balanced(&mut xc);
                orthonormalize_real(&mut xc)?;
                for q in 0..r {
                    for i in 0..n {
                        x[(i, col + q)] = xc[(i, q)];
                    }
                }
                let mut lambda: Vec<Complex64> = c.members.iter().map(|&i| all[i]).collect();
                if c.complex {
                    lambda.extend(c.members.iter().map(|&i| all[i].conj()));
                }
                blocks.push(ClusterBlock {
                    r,
                    l: Vec::new(),
                    b: Vec::new(),
                    c: Vec::new(),
                    lambda,
                    residual: 0.0,
                    semisimple: departure <= SEMISIMPLE_TOLERANCE * mu.norm() + floor,
                });
                items.push(Item::Cluster { col, index });
                col += r;
            }
        }
        if col != n {
            return Err(LtiError::Invalid(format!(
                "internal: the modal basis has {col} columns for {n} states"
            )));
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
        // The cluster blocks L_c = (X^-1 Ab X_c) restricted to the cluster rows.
        let ab = |i: usize, k: usize| sys.a()[(i, k)] * scale[k] / scale[i];
        for item in &items {
            if let Item::Cluster { col, index } = *item {
                let r = blocks[index].r;
                let axc = Mat::from_fn(n, r, |i, q| {
                    (0..n).map(|k| ab(i, k) * x[(k, col + q)]).sum()
                });
                let z = lu.solve(&axc);
                blocks[index].l = (0..r)
                    .flat_map(|a| (0..r).map(move |b| (a, b)))
                    .map(|(a, b)| z[(col + a, b)])
                    .collect();
                // |Ab X_c - X_c L_c|_F for the orthonormal X_c: the subspace's residual.
                let l = &blocks[index].l;
                blocks[index].residual = (0..n)
                    .flat_map(|i| (0..r).map(move |q| (i, q)))
                    .map(|(i, q)| {
                        let xl: f64 = (0..r).map(|a| x[(i, col + a)] * l[a * r + q]).sum();
                        (axc[(i, q)] - xl).powi(2)
                    })
                    .sum::<f64>()
                    .sqrt();
            }
        }
        check_eigenvectors(sys.a(), &scale, &items, &blocks, &x)?;
        let mut condition = one_norm(&x) * inverse_one_norm_estimate(&lu, n);
        // The estimated error r_j / gap_j of the QR eigenvectors kept outside clusters.
        let mut group = vec![usize::MAX; n];
        for (g, c) in clusters.iter().enumerate() {
            for &i in &c.members {
                group[i] = g;
                group[partner[i]] = g;
            }
        }
        let estimate = (0..n)
            .filter(|&j| group[j] == usize::MAX)
            .map(|j| {
                let gap = (0..n)
                    .filter(|&k| k != j && (group[k] == usize::MAX || group[k] != group[j]))
                    .map(|k| (all[k] - all[j]).norm())
                    .fold(f64::INFINITY, f64::min);
                residuals[j] / gap
            })
            .fold(0.0_f64, f64::max);
        // ... and of the cluster subspaces, residual / distance to the other eigenvalues.
        let estimate = blocks
            .iter()
            .enumerate()
            .map(|(g, b)| {
                let gap = (0..n)
                    .filter(|&k| group[k] != g)
                    .flat_map(|k| {
                        let a = all[k];
                        b.lambda.iter().map(move |&l| (a - l).norm())
                    })
                    .fold(f64::INFINITY, f64::min);
                b.residual / gap
            })
            .fold(estimate, f64::max);
        if estimate.partial_cmp(&cluster::AUTO_ESTIMATE_LIMIT) == Some(std::cmp::Ordering::Greater)
            || estimate.is_nan()
        {
            // Forced Modal proceeds; Auto takes Hessenberg.
            condition = f64::INFINITY;
        }
        if blocks.iter().any(|b| !b.semisimple) {
            // No eigenvector basis exists: the modal form is exact per block, but
            // Auto prefers the Hessenberg method, which needs none.
            condition = f64::INFINITY;
        }
        // Bb = D^-1 B, Cb = C D for the balanced basis.
        let bb = Mat::from_fn(n, m, |i, k| sys.b()[(i, k)] / scale[i]);
        let cb = Mat::from_fn(p, n, |i, k| sys.c()[(i, k)] * scale[k]);
        let b_hat = lu.solve(&bb);
        let c_hat = &cb * &x;
        let n_simple = items
            .iter()
            .map(|it| match it {
                Item::Real { .. } => 1,
                Item::Pair { .. } => 2,
                Item::Cluster { .. } => 0,
            })
            .sum::<usize>();
        let mut lambda = Vec::with_capacity(n_simple);
        let mut residues_t = Mat::<Complex64>::zeros(p * m, n_simple);
        for item in &items {
            let k = lambda.len();
            match *item {
                Item::Pair { col, re, im } => {
                    let l = Complex64::new(re, im);
                    lambda.push(l);
                    lambda.push(l.conj());
                    for o in 0..p {
                        let c = Complex64::new(c_hat[(o, col)], c_hat[(o, col + 1)]);
                        for i in 0..m {
                            let b = Complex64::new(b_hat[(col, i)], -b_hat[(col + 1, i)]);
                            let r = 0.5 * c * b;
                            residues_t[(o * m + i, k)] = r;
                            residues_t[(o * m + i, k + 1)] = r.conj();
                        }
                    }
                }
                Item::Real { col, value } => {
                    lambda.push(Complex64::new(value, 0.0));
                    for o in 0..p {
                        for i in 0..m {
                            residues_t[(o * m + i, k)] =
                                Complex64::new(c_hat[(o, col)] * b_hat[(col, i)], 0.0);
                        }
                    }
                }
                Item::Cluster { col, index } => {
                    let block = &mut blocks[index];
                    let r = block.r;
                    block.b = (0..r)
                        .flat_map(|a| (0..m).map(move |i| (a, i)))
                        .map(|(a, i)| b_hat[(col + a, i)])
                        .collect();
                    block.c = (0..p)
                        .flat_map(|o| (0..r).map(move |a| (o, a)))
                        .map(|(o, a)| c_hat[(o, col + a)])
                        .collect();
                }
            }
        }
        let d = (0..p)
            .flat_map(|o| (0..m).map(move |i| (o, i)))
            .map(|(o, i)| Complex64::new(sys.d()[(o, i)], 0.0))
            .collect();
        Ok(Self {
            p,
            m,
            lambda,
            residues_t,
            clusters: blocks,
            d,
            condition,
            scale: lambda_scale,
        })
    }

    /// Flat `[point][output][input]` values at every point.
    ///
    /// Errors ([`LtiError::Singular`]) when a pole lies within `near * (max |lambda| + |s|)`
    /// of a point; `near` is at least `n eps` (a pole on the point to working precision).
    /// Cost per point: `n_r` complex divisions and `n_r p m` complex multiply-adds for
    /// the `n_r` simple eigenvalues, and O(r^3 + r^2 m + p r m) per cluster of real
    /// dimension r.
    pub(super) fn response(&self, points: &[Complex64], near: f64) -> Result<Vec<Complex64>> {
        let (n_r, pm) = (self.lambda.len(), self.p * self.m);
        let n = n_r + self.clusters.iter().map(|c| c.r).sum::<usize>();
        let zero = Complex64::new(0.0, 0.0);
        let mut values = vec![zero; points.len() * pm];
        let tol = near.max((n.max(1) as f64) * f64::EPSILON);
        let mut g = Mat::<Complex64>::zeros(n_r, CHUNK);
        let r_max = self.clusters.iter().map(|c| c.r).max().unwrap_or(0);
        let mut work = vec![zero; r_max * (r_max + self.m)];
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
                for c in &self.clusters {
                    for &l in &c.lambda {
                        nearest = nearest.min((s - l).norm_sqr());
                    }
                }
                if nearest.sqrt().partial_cmp(&(tol * denom)) != Some(std::cmp::Ordering::Greater) {
                    return Err(singular_point(s, nearest.sqrt() / denom));
                }
            }
            let dst = MatMut::from_column_major_slice_mut(out, pm, cols);
            if n_r > 0 {
                matmul(
                    dst,
                    Accum::Replace,
                    self.residues_t.as_ref(),
                    g.as_ref().subcols(0, cols),
                    Complex64::new(1.0, 0.0),
                    Par::Seq,
                );
            }
            for (col, &s) in out.chunks_mut(pm).zip(chunk) {
                for (h, d) in col.iter_mut().zip(&self.d) {
                    *h += d;
                }
                for c in &self.clusters {
                    let pivot = cluster::block_solve_accumulate(
                        s, &c.l, &c.b, &c.c, c.r, self.m, self.p, &mut work, col,
                    );
                    let denom = self.scale + s.norm();
                    if pivot.partial_cmp(&(tol * denom)) != Some(std::cmp::Ordering::Greater) {
                        return Err(singular_point(s, pivot / denom));
                    }
                }
            }
        }
        Ok(values)
    }
}

fn singular_point(s: Complex64, rcond: f64) -> LtiError {
    LtiError::Singular {
        what: format!("sI - A at s = {s} (a pole lies on or next to the requested frequency)"),
        rcond,
    }
}

/// `|Ab v_j - lambda_j v_j| / |v_j|` for every eigenvalue (a pair's columns taken as
/// one complex vector): one dense product, 2 n^3 flops.
fn eigenvector_residuals(
    a: &Mat<f64>,
    scale: &[f64],
    v: &Mat<f64>,
    lambda: &[Complex64],
    partner: &[usize],
) -> Vec<f64> {
    let n = v.nrows();
    let ab = Mat::from_fn(n, n, |i, k| a[(i, k)] * scale[k] / scale[i]);
    let av = &ab * v;
    let mut out = vec![0.0; n];
    let mut j = 0;
    while j < n {
        if partner[j] != j {
            let l = lambda[j];
            let (mut r, mut size) = (0.0, 0.0);
            for i in 0..n {
                let x = Complex64::new(v[(i, j)], v[(i, j + 1)]);
                let ax = Complex64::new(av[(i, j)], av[(i, j + 1)]);
                r += (ax - l * x).norm_sqr();
                size += x.norm_sqr();
            }
            let e = if size > 0.0 {
                (r / size).sqrt()
            } else {
                f64::INFINITY
            };
            out[j] = e;
            out[j + 1] = e;
            j += 2;
        } else {
            let l = lambda[j].re;
            let (mut r, mut size) = (0.0, 0.0);
            for i in 0..n {
                r += (av[(i, j)] - l * v[(i, j)]).powi(2);
                size += v[(i, j)].powi(2);
            }
            out[j] = if size > 0.0 {
                (r / size).sqrt()
            } else {
                f64::INFINITY
            };
            j += 1;
        }
    }
    out
}

/// Modified Gram-Schmidt, twice, on the real columns of `x`.
fn orthonormalize_real(x: &mut Mat<f64>) -> Result<()> {
    let (n, r) = (x.nrows(), x.ncols());
    for c in 0..r {
        let before = (0..n).map(|i| x[(i, c)].powi(2)).sum::<f64>().sqrt();
        for _ in 0..2 {
            for q in 0..c {
                let dot: f64 = (0..n).map(|i| x[(i, q)] * x[(i, c)]).sum();
                for i in 0..n {
                    let t = dot * x[(i, q)];
                    x[(i, c)] -= t;
                }
            }
        }
        let norm = (0..n).map(|i| x[(i, c)].powi(2)).sum::<f64>().sqrt();
        if norm.partial_cmp(&(1e-8 * before)) != Some(std::cmp::Ordering::Greater) {
            return Err(LtiError::Invalid(
                "the real basis of a cluster of repeated eigenvalues is degenerate: use the Hessenberg method"
                    .into(),
            ));
        }
        for i in 0..n {
            x[(i, c)] /= norm;
        }
    }
    Ok(())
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

/// Verifies `A_b X = X L` (balanced `A_b = D^-1 A D`, `L` block diagonal: 1 x 1,
/// 2 x 2 `[[s, w], [-w, s]]` for a pair, the cluster blocks) with one
/// deterministic probe vector: O(n^2). Exactly repeated eigenvalues that escaped
/// the clustering can make the back-substituted eigenvectors of the QR algorithm
/// inaccurate without any other sign; the modal sum would then be silently wrong,
/// so this is an error and [`super::FrequencyMethod::Auto`] falls back to the
/// Hessenberg method.
fn check_eigenvectors(
    a: &Mat<f64>,
    scale: &[f64],
    items: &[Item],
    blocks: &[ClusterBlock],
    x: &Mat<f64>,
) -> Result<()> {
    let n = x.nrows();
    // A fixed, irregular probe (no structure that could hide a bad column).
    let z: Vec<f64> = (0..n)
        .map(|k| 1.0 + ((k as f64 + 1.0) * 0.618_033_988_749_895).fract())
        .collect();
    // L z: for v = xr + i xi, A xr = s xr - w xi and A xi = w xr + s xi.
    let mut lz = vec![0.0; n];
    for item in items {
        match *item {
            Item::Pair { col: j, re, im } => {
                lz[j] = re * z[j] + im * z[j + 1];
                lz[j + 1] = -im * z[j] + re * z[j + 1];
            }
            Item::Real { col: j, value } => lz[j] = value * z[j],
            Item::Cluster { col, index } => {
                let b = &blocks[index];
                for i in 0..b.r {
                    lz[col + i] = (0..b.r).map(|k| b.l[i * b.r + k] * z[col + k]).sum();
                }
            }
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
