//! Clusters of (nearly) equal eigenvalues for the modal method.
//!
//! The QR algorithm's back-substituted eigenvectors are unreliable for exactly
//! repeated eigenvalues (two identical x and y planes of a rotor): they divide
//! rounding noise by rounding noise. Such a cluster is instead represented by a
//! basis of its invariant subspace, found by block inverse iteration on the
//! Hessenberg form `H = Q^T Ab Q` (O(n^2) per cluster member and sweep), and a
//! small real block `L_c` with `Ab X_c = X_c L_c`. The modal form then keeps the
//! cluster as one block and solves `(sI - L_c) z = b` per point.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::hessenberg::{hessenberg_in_place, hessenberg_in_place_scratch};
use faer::linalg::householder::{
    apply_block_householder_sequence_on_the_left_in_place_scratch,
    apply_block_householder_sequence_on_the_left_in_place_with_conj,
};
use faer::linalg::qr::no_pivoting::factor::recommended_block_size;
use faer::{Conj, Mat, Par};
use num_complex::Complex64;

use crate::error::{LtiError, Result};

/// Two eigenvalues `a`, `b` with `|a - b| <= CLUSTER_TOLERANCE max(|a|, |b|) +
/// 1e3 eps max |lambda|` belong to one cluster (and so, transitively, do their
/// neighbours).
///
/// QR eigenvectors are accurate to about `eps |A| / gap`, so outside a cluster
/// they keep about 1e-9 relative accuracy; inside one the inverse iteration below
/// needs no gap at all. The test is relative to the eigenvalues themselves: a
/// fast amplifier pole must not merge distinct mechanical modes.
pub(super) const CLUSTER_TOLERANCE: f64 = 1e-7;

/// The accuracy the modal form aims at: an eigenvector whose estimated error
/// `residual / gap` exceeds this joins its nearest neighbours in a cluster.
pub(super) const ACCURACY: f64 = 1e-10;

/// The clustering distance `residual / ACCURACY` is capped at this fraction of
/// `|lambda|`: eigenvalues more than 1 % apart are never merged for accuracy alone.
pub(super) const RADIUS_CAP: f64 = 1e-2;

/// [`super::FrequencyMethod::Auto`] uses the modal form only when every QR
/// eigenvector kept outside a cluster has an estimated error `residual / gap` of
/// at most this (so that the modal sum keeps about 1e-9 relative accuracy).
pub(super) const AUTO_ESTIMATE_LIMIT: f64 = 1e-9;

/// The largest real dimension of a cluster block (solved densely per point).
pub(super) const MAX_DIMENSION: usize = 64;

/// A cluster's block counts as semisimple (a multiple of the identity, as for
/// exactly repeated eigenvalues of identical subsystems) when
/// `|M - mu I|_F <= SEMISIMPLE_TOLERANCE |mu| + 1e3 eps max |lambda|`, with `M`
/// the cluster block in an orthonormal basis and `mu` its mean eigenvalue.
/// Otherwise it is (nearly) defective: a Jordan-like coupling of size `sqrt(eps)`
/// or more, or distinct but close eigenvalues.
pub(super) const SEMISIMPLE_TOLERANCE: f64 = 1e-8;

/// The most block inverse iteration sweeps per cluster. The iteration stops when
/// the subspace moves less than [`SUBSPACE_CONVERGED`] in one sweep; with the
/// shift on an exactly repeated eigenvalue one or two sweeps suffice.
const MAX_SWEEPS: usize = 40;

/// Convergence of the subspace iteration: `|V_new - V_old V_old^H V_new|_F`.
const SUBSPACE_CONVERGED: f64 = 1e-13;

/// Below this, a sweep that does not halve the movement is rounding noise
/// (about `eps |H| / gap`, large for a stiff matrix): converged.
const SUBSPACE_STAGNATED: f64 = 1e-6;

/// One cluster: indices into the eigenvalue list, and whether it is a complex
/// cluster (all members in the upper half plane, conjugates implied).
#[derive(Debug, Clone)]
pub(super) struct Cluster {
    /// Members: for a complex cluster those with `Im > 0` only.
    pub(super) members: Vec<usize>,
    /// True for a complex cluster (its conjugate cluster is implied).
    pub(super) complex: bool,
}

/// The groups of eigenvalues close to each other (transitively: see
/// [`CLUSTER_TOLERANCE`]; `floor` is the absolute part, and `radius[i]` an extra
/// distance within which eigenvalue `i`'s vector is not accurate), as
/// clusters of size > 1 counted in eigenvalues of one half plane; a simple real
/// eigenvalue or a simple pair is not a cluster.
///
/// `partner[j]` is the index of the conjugate of eigenvalue `j` (itself when real).
/// Cost: O(n^2) distance tests.
pub(super) fn find_clusters(
    lambda: &[Complex64],
    partner: &[usize],
    radius: &[f64],
    floor: f64,
) -> Vec<Cluster> {
    let n = lambda.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for i in 0..n {
        for j in i + 1..n {
            let tol = CLUSTER_TOLERANCE * lambda[i].norm().max(lambda[j].norm())
                + floor
                + radius[i].max(radius[j]);
            if (lambda[i] - lambda[j]).norm() <= tol {
                let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                if a != b {
                    parent[a.max(b)] = a.min(b);
                }
            }
        }
    }
    let mut groups: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..n {
        let r = root(&mut parent, i);
        groups[r].push(i);
    }
    let mut clusters = Vec::new();
    for group in groups.into_iter().filter(|g| !g.is_empty()) {
        // Conjugation maps groups onto groups; a group that meets its conjugate
        // (a real member, or both members of a pair) is self-conjugate.
        let self_conjugate = group.iter().any(|&i| group.contains(&partner[i]));
        if self_conjugate {
            if group.len() > 1 {
                clusters.push(Cluster {
                    members: group,
                    complex: false,
                });
            }
        } else if group.len() > 1 && lambda[group[0]].im > 0.0 {
            // The lower half plane twin is skipped: it is implied.
            clusters.push(Cluster {
                members: group,
                complex: true,
            });
        }
    }
    clusters
}

/// The balanced matrix in Hessenberg form, for inverse iteration.
pub(super) struct Hessenberg {
    n: usize,
    /// `H` row-major (zeros below the subdiagonal).
    h: Vec<f64>,
    /// Largest |H_ij|.
    h_max: f64,
    /// Householder reflectors (below the subdiagonal) and block factors, for `Q`.
    reflectors: Mat<f64>,
    householder: Mat<f64>,
}

impl Hessenberg {
    /// `Ab = Q H Q^T` by Householder reflections. Cost: 10/3 n^3 flops.
    pub(super) fn new(ab: &Mat<f64>) -> Self {
        let n = ab.nrows();
        let mut work = ab.clone();
        let bs = recommended_block_size::<f64>(n.max(2) - 1, n.max(2) - 1);
        let mut householder = Mat::<f64>::zeros(bs, n.max(2) - 1);
        if n > 2 {
            let mut mem = MemBuffer::new(hessenberg_in_place_scratch::<f64>(
                n,
                bs,
                Par::Seq,
                Default::default(),
            ));
            hessenberg_in_place(
                work.as_mut(),
                householder.as_mut(),
                Par::Seq,
                MemStack::new(&mut mem),
                Default::default(),
            );
        }
        let mut h = vec![0.0; n * n];
        let mut h_max = 0.0_f64;
        for i in 0..n {
            for j in i.saturating_sub(1)..n {
                h[i * n + j] = work[(i, j)];
                h_max = h_max.max(work[(i, j)].abs());
            }
        }
        Self {
            n,
            h,
            h_max,
            reflectors: work,
            householder,
        }
    }

    /// An orthonormal basis (complex, Hessenberg coordinates) of the invariant
    /// subspace of a cluster, by block inverse iteration (column `c` with the shift
    /// `shifts[c]`, the cluster's eigenvalues) with Gram-Schmidt (twice) after each
    /// sweep, until the subspace settles.
    ///
    /// Errors when the iteration collapses (fewer than `k` independent directions)
    /// or does not settle within `MAX_SWEEPS` sweeps.
    /// Cost: one O(n^2) Hessenberg LU per distinct shift, then `k` O(n^2) solves
    /// per sweep.
    pub(super) fn invariant_subspace(&self, shifts: &[Complex64]) -> Result<Vec<Vec<Complex64>>> {
        let n = self.n;
        let k = shifts.len();
        // One factorization per distinct shift (exactly repeated members share one).
        let mut lus: Vec<(Complex64, HessenbergLu)> = Vec::new();
        let mut which = Vec::with_capacity(k);
        for &shift in shifts {
            match lus.iter().position(|(s, _)| *s == shift) {
                Some(i) => which.push(i),
                None => {
                    which.push(lus.len());
                    lus.push((shift, HessenbergLu::new(&self.h, n, shift, self.h_max)));
                }
            }
        }
        // A fixed irregular start (no structure the subspace could be orthogonal to).
        let mut v: Vec<Vec<Complex64>> = (0..k)
            .map(|c| {
                (0..n)
                    .map(|i| {
                        let t = ((i * (k + 1) + c * 7 + 1) as f64 * 0.618_033_988_749_895).fract();
                        let u =
                            ((i * 3 + c * (n + 5) + 2) as f64 * 0.754_877_666_246_692_7).fract();
                        Complex64::new(t - 0.5, 0.5 * (u - 0.5))
                    })
                    .collect()
            })
            .collect();
        orthonormalize(&mut v)?;
        let mut last = f64::INFINITY;
        for _ in 0..MAX_SWEEPS {
            let old = v.clone();
            for (col, &w) in v.iter_mut().zip(&which) {
                lus[w].1.solve(col);
                let norm = col.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
                if !norm.is_finite() || norm == 0.0 {
                    return Err(collapse());
                }
                for z in col.iter_mut() {
                    *z /= norm;
                }
            }
            orthonormalize(&mut v)?;
            // Distance of the new subspace from the old one.
            let mut moved = 0.0;
            for new in &v {
                let mut rest = new.clone();
                for q in &old {
                    let dot: Complex64 = q.iter().zip(new).map(|(a, b)| a.conj() * b).sum();
                    for (x, a) in rest.iter_mut().zip(q) {
                        *x -= dot * a;
                    }
                }
                moved += rest.iter().map(|z| z.norm_sqr()).sum::<f64>();
            }
            let moved = moved.sqrt();
            // Settled, or stagnating at the rounding level of a stiff matrix (the
            // residual test of the modal form then has the last word).
            if moved <= SUBSPACE_CONVERGED || (moved <= SUBSPACE_STAGNATED && moved > 0.5 * last) {
                return Ok(v);
            }
            last = moved;
        }
        Err(LtiError::Invalid(
            "the inverse iteration for a cluster of close eigenvalues did not converge: \
             use the Hessenberg method"
                .into(),
        ))
    }

    /// `M = V^H H V` for orthonormal columns `V` (Hessenberg coordinates).
    pub(super) fn projected(&self, v: &[Vec<Complex64>]) -> Vec<Complex64> {
        let n = self.n;
        let k = v.len();
        let hv: Vec<Vec<Complex64>> = v
            .iter()
            .map(|col| {
                (0..n)
                    .map(|i| {
                        let row = &self.h[i * n..(i + 1) * n];
                        (i.saturating_sub(1)..n).map(|j| col[j] * row[j]).sum()
                    })
                    .collect()
            })
            .collect();
        let mut m = vec![Complex64::new(0.0, 0.0); k * k];
        for r in 0..k {
            for c in 0..k {
                m[r * k + c] = v[r].iter().zip(&hv[c]).map(|(a, b)| a.conj() * b).sum();
            }
        }
        m
    }

    /// Maps real columns from Hessenberg to balanced coordinates: `X <- Q X`.
    pub(super) fn to_balanced(&self, x: &mut Mat<f64>) {
        let n = self.n;
        if n <= 2 || x.ncols() == 0 {
            return;
        }
        let bs = self.householder.nrows();
        let cols = x.ncols();
        let mut mem = MemBuffer::new(
            apply_block_householder_sequence_on_the_left_in_place_scratch::<f64>(n - 1, bs, cols),
        );
        apply_block_householder_sequence_on_the_left_in_place_with_conj(
            self.reflectors.as_ref().submatrix(1, 0, n - 1, n - 1),
            self.householder.as_ref(),
            Conj::No,
            x.as_mut().submatrix_mut(1, 0, n - 1, cols),
            Par::Seq,
            MemStack::new(&mut mem),
        );
    }
}

fn collapse() -> LtiError {
    LtiError::Invalid(
        "the inverse iteration for a cluster of repeated eigenvalues collapsed: use the Hessenberg method"
            .into(),
    )
}

/// Modified Gram-Schmidt, twice ("twice is enough"), on complex columns.
fn orthonormalize(v: &mut [Vec<Complex64>]) -> Result<()> {
    for c in 0..v.len() {
        let before = v[c].iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        for _ in 0..2 {
            for p in 0..c {
                let (done, rest) = v.split_at_mut(c);
                let q = &done[p];
                let col = &mut rest[0];
                let dot: Complex64 = q.iter().zip(col.iter()).map(|(a, b)| a.conj() * b).sum();
                for (x, a) in col.iter_mut().zip(q) {
                    *x -= dot * a;
                }
            }
        }
        let norm = v[c].iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        if norm.partial_cmp(&(1e-8 * before)) != Some(std::cmp::Ordering::Greater) {
            return Err(collapse());
        }
        for z in v[c].iter_mut() {
            *z /= norm;
        }
    }
    Ok(())
}

/// `P (H - sigma I) = L U` for upper Hessenberg `H`: adjacent-row pivoting.
/// A pivot below `eps |H|` (the shift is an eigenvalue to working precision) is
/// replaced by `eps |H|`, as in LAPACK's inverse iteration.
struct HessenbergLu {
    n: usize,
    u: Vec<Complex64>,
    l: Vec<Complex64>,
    swap: Vec<bool>,
}

impl HessenbergLu {
    fn new(h: &[f64], n: usize, shift: Complex64, h_max: f64) -> Self {
        let mut u: Vec<Complex64> = h.iter().map(|&x| Complex64::new(x, 0.0)).collect();
        for i in 0..n {
            u[i * n + i] -= shift;
        }
        let floor = f64::EPSILON * h_max.max(shift.norm()).max(f64::MIN_POSITIVE);
        let mut l = vec![Complex64::new(0.0, 0.0); n.saturating_sub(1)];
        let mut swap = vec![false; n.saturating_sub(1)];
        for k in 0..n.saturating_sub(1) {
            if u[(k + 1) * n + k].norm_sqr() > u[k * n + k].norm_sqr() {
                swap[k] = true;
                for j in k..n {
                    u.swap(k * n + j, (k + 1) * n + j);
                }
            }
            if u[k * n + k].norm() < floor {
                u[k * n + k] = Complex64::new(floor, 0.0);
            }
            let f = u[(k + 1) * n + k] / u[k * n + k];
            l[k] = f;
            u[(k + 1) * n + k] = Complex64::new(0.0, 0.0);
            let (top, bottom) = u.split_at_mut((k + 1) * n);
            let pivot_row = &top[k * n + k + 1..k * n + n];
            for (x, &p) in bottom[k + 1..n].iter_mut().zip(pivot_row) {
                *x -= f * p;
            }
        }
        if n > 0 && u[(n - 1) * n + n - 1].norm() < floor {
            u[(n - 1) * n + n - 1] = Complex64::new(floor, 0.0);
        }
        Self { n, u, l, swap }
    }

    /// `y <- (H - sigma I)^-1 y` in place.
    fn solve(&self, y: &mut [Complex64]) {
        let n = self.n;
        for k in 0..n.saturating_sub(1) {
            if self.swap[k] {
                y.swap(k, k + 1);
            }
            let t = self.l[k] * y[k];
            y[k + 1] -= t;
        }
        for i in (0..n).rev() {
            let row = &self.u[i * n..(i + 1) * n];
            let s: Complex64 = (i + 1..n).map(|j| row[j] * y[j]).sum();
            y[i] = (y[i] - s) / row[i];
        }
    }
}

/// `(sI - L) Z = B` for a small real `r x r` block `L` and `r x m` `B` (row-major),
/// by complex LU with partial pivoting, accumulating `C Z` (`p x r`, row-major)
/// into `out` (`p x m`, row-major). Returns the smallest pivot magnitude.
///
/// `work` must hold at least `r * (r + m)` values. Cost O(r^3 + r^2 m + p r m).
#[allow(clippy::too_many_arguments, reason = "a kernel on flat slices")]
pub(super) fn block_solve_accumulate(
    s: Complex64,
    l: &[f64],
    b: &[f64],
    c: &[f64],
    r: usize,
    m: usize,
    p: usize,
    work: &mut [Complex64],
    out: &mut [Complex64],
) -> f64 {
    let w = r + m;
    let zero = Complex64::new(0.0, 0.0);
    // Augmented [sI - L | B], row-major r x (r + m).
    for i in 0..r {
        for j in 0..r {
            let diag = if i == j { s } else { zero };
            work[i * w + j] = diag - l[i * r + j];
        }
        for j in 0..m {
            work[i * w + r + j] = Complex64::new(b[i * m + j], 0.0);
        }
    }
    let mut smallest = f64::INFINITY;
    for k in 0..r {
        let piv = (k..r)
            .max_by(|&a, &b| {
                work[a * w + k]
                    .norm_sqr()
                    .total_cmp(&work[b * w + k].norm_sqr())
            })
            .unwrap_or(k);
        if piv != k {
            for j in 0..w {
                work.swap(k * w + j, piv * w + j);
            }
        }
        let pivot = work[k * w + k];
        smallest = smallest.min(pivot.norm());
        if pivot.norm() == 0.0 {
            return 0.0;
        }
        let inv = pivot.inv();
        for i in k + 1..r {
            let f = work[i * w + k] * inv;
            if f != zero {
                for j in k + 1..w {
                    let t = f * work[k * w + j];
                    work[i * w + j] -= t;
                }
            }
        }
    }
    // Back substitution on the m right-hand sides.
    for i in (0..r).rev() {
        let inv = work[i * w + i].inv();
        for j in 0..m {
            let mut acc = work[i * w + r + j];
            for q in i + 1..r {
                acc -= work[i * w + q] * work[q * w + r + j];
            }
            work[i * w + r + j] = acc * inv;
        }
    }
    for o in 0..p {
        for j in 0..m {
            let mut acc = zero;
            for q in 0..r {
                acc += c[o * r + q] * work[q * w + r + j];
            }
            out[o * m + j] += acc;
        }
    }
    smallest
}
