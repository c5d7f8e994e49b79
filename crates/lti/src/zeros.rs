//! Poles, invariant (transmission) zeros and DC gain.
//!
//! The zeros of a SISO system are the finite generalized eigenvalues of the
//! system pencil
//!
//! ```text
//! P(s) = [A - sI  B]
//!        [  C     D]
//! ```
//!
//! whose determinant is `(-1)^n det(sI - A) G(s)`. They are computed by the
//! orthogonal deflation of Emami-Naeini and Van Dooren (1982), specialised to one
//! input and one output, followed by a QZ step on a pencil that has no infinite
//! eigenvalues left:
//!
//! 1. while `D` is zero to working precision, a Householder reflection `H` with
//!    `H B = beta e_n` splits off the last state row: it only fixes `u`, and the
//!    remaining rows and the output row form the pencil of a system with one state
//!    fewer, `(A11, a12, c1, c2)` of `H A H` and `C H`. Each such step removes one
//!    infinite zero, so relative degree `r` costs `r` steps and no infinite
//!    eigenvalue ever reaches the eigen solver;
//! 2. with `D` nonzero, a second reflection `V` compresses the row `[C D]` onto its
//!    last entry; the leading `k x k` block of `[A B] V` and of `[I 0] V` is a
//!    regular pencil whose generalized eigenvalues (faer's real QZ) are the zeros.
//!
//! Only orthogonal transformations are applied, so the zeros are those of a
//! nearby system (backward stable). Decisions "D is zero" use the tolerance
//! `n eps ||[A B; C D]||_F` after `B` and `C` are scaled to unit norm (zeros do not
//! depend on the input and output scaling).
//!
//! Invariant zeros include the modes that the realization cannot see or excite
//! (they cancel against poles); for a minimal realization they are exactly the
//! transmission zeros.

use faer::Mat;
use faer::Par;
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::ComputeEigenvectors;
use faer::linalg::gevd;
use num_complex::Complex64;

use crate::error::{LtiError, Result};
use crate::linalg::solve;
use crate::state_space::{StateSpace, Timebase};

/// The poles of `sys`: the eigenvalues of `A` (with balancing), in the order the
/// eigen solver returns them.
///
/// Cost: O(n^3).
pub fn poles(sys: &StateSpace) -> Result<Vec<Complex64>> {
    crate::eigen::eigenvalues(sys.a())
}

/// The invariant zeros of a SISO system: the finite roots of `det(sI - A) G(s)`.
///
/// Infinite zeros (one per unit of relative degree when `D = 0`) are deflated
/// exactly and not returned; a system with no finite zeros gives an empty vector.
/// The result is sorted by modulus, then by imaginary part. See the module
/// documentation for the algorithm. Cost: O(n^3).
///
/// Errors: [`LtiError::NotSiso`] for a MIMO system; [`LtiError::Invalid`] when
/// the transfer function is identically zero (every `s` would be a zero);
/// [`LtiError::NoConvergence`] if the QZ iteration fails.
pub fn zeros(sys: &StateSpace) -> Result<Vec<Complex64>> {
    if !sys.is_siso() {
        return Err(LtiError::NotSiso {
            operation: "zeros",
            inputs: sys.inputs(),
            outputs: sys.outputs(),
        });
    }
    let n = sys.states();
    let mut a = sys.a().clone();
    let mut b: Vec<f64> = (0..n).map(|i| sys.b()[(i, 0)]).collect();
    let mut c: Vec<f64> = (0..n).map(|j| sys.c()[(0, j)]).collect();
    let mut d = sys.d()[(0, 0)];

    let (nb, nc) = (norm(&b), norm(&c));
    if nb == 0.0 || nc == 0.0 {
        // G(s) = D: every mode is decoupled and is an invariant zero.
        if d == 0.0 {
            return Err(identically_zero());
        }
        return sorted(poles(sys)?);
    }
    b.iter_mut().for_each(|x| *x /= nb);
    c.iter_mut().for_each(|x| *x /= nc);
    d /= nb * nc;
    let tol = (n.max(1) as f64) * f64::EPSILON * (frobenius(&a).powi(2) + 2.0 + d * d).sqrt();

    let mut k = n;
    loop {
        if d.abs() > tol {
            return sorted(compressed_pencil_eigenvalues(&a, &b, &c, d)?);
        }
        if k == 0 || norm(&b) <= tol || norm(&c) <= tol {
            return Err(identically_zero());
        }
        // H B = beta e_k; keep rows/columns 0..k-1 of H A H as the new system.
        let h = Reflector::new(&b);
        h.apply_both_sides(&mut a);
        h.apply_row(&mut c);
        let last = k - 1;
        b = (0..last).map(|i| a[(i, last)]).collect();
        d = c[last];
        c.truncate(last);
        a = Mat::from_fn(last, last, |i, j| a[(i, j)]);
        k = last;
    }
}

/// Static gain: `G(0) = D - C A^-1 B` in continuous time, `G(1) = D + C (I - A)^-1 B`
/// in discrete time (p x m).
///
/// Errors with [`LtiError::Singular`] when the system has a pole at `s = 0`
/// (continuous) or `z = 1` (discrete), where the DC gain is infinite.
/// Cost: O(n^3).
pub fn dc_gain(sys: &StateSpace) -> Result<Mat<f64>> {
    let n = sys.states();
    if n == 0 {
        return Ok(sys.d().clone());
    }
    let x = match sys.timebase() {
        Timebase::Continuous => {
            let minus_a = Mat::from_fn(n, n, |i, j| -sys.a()[(i, j)]);
            solve(
                &minus_a,
                sys.b(),
                "A (the system has a pole at s = 0, an integrator, so its DC gain is infinite)",
            )?
        }
        Timebase::Discrete { .. } => {
            let i_minus_a = Mat::from_fn(
                n,
                n,
                |i, j| if i == j { 1.0 } else { 0.0 } - sys.a()[(i, j)],
            );
            solve(
                &i_minus_a,
                sys.b(),
                "I - A (the system has a pole at z = 1, an integrator, so its DC gain is infinite)",
            )?
        }
    };
    Ok(sys.c() * x + sys.d())
}

fn identically_zero() -> LtiError {
    LtiError::Invalid(
        "the transfer function is identically zero to working precision, so every s is a zero; \
         zeros are defined only for a nonzero transfer function"
            .into(),
    )
}

/// Zeros of `(a, b, c, d)` with `d` nonzero: compress `[c d]` onto its last entry
/// and solve the regular `k x k` pencil that remains.
fn compressed_pencil_eigenvalues(
    a: &Mat<f64>,
    b: &[f64],
    c: &[f64],
    d: f64,
) -> Result<Vec<Complex64>> {
    let k = a.nrows();
    if k == 0 {
        return Ok(Vec::new());
    }
    let mut row = c.to_vec();
    row.push(d);
    let v = Reflector::new(&row).matrix();
    // [A B] V and [I 0] V, first k columns (the last column multiplies the
    // variable that the output row forces to zero).
    let m = Mat::from_fn(k, k, |i, j| {
        (0..k).map(|l| a[(i, l)] * v[(l, j)]).sum::<f64>() + b[i] * v[(k, j)]
    });
    let e = Mat::from_fn(k, k, |i, j| v[(i, j)]);
    generalized_eigenvalues(m, e)
}

/// Finite generalized eigenvalues `alpha / beta` of the real pencil `m - s e` by QZ.
fn generalized_eigenvalues(mut m: Mat<f64>, mut e: Mat<f64>) -> Result<Vec<Complex64>> {
    let k = m.nrows();
    let mut re = Diag::<f64>::zeros(k);
    let mut im = Diag::<f64>::zeros(k);
    let mut beta = Diag::<f64>::zeros(k);
    let par = Par::Seq;
    let mut mem = MemBuffer::new(gevd::gevd_scratch::<f64>(
        k,
        ComputeEigenvectors::No,
        ComputeEigenvectors::No,
        par,
        Default::default(),
    ));
    gevd::gevd_real(
        m.as_mut(),
        e.as_mut(),
        re.as_mut(),
        im.as_mut(),
        beta.as_mut(),
        None,
        None,
        par,
        MemStack::new(&mut mem),
        Default::default(),
    )
    .map_err(|_| LtiError::NoConvergence {
        algorithm: "QZ iteration (zeros)",
        iterations: 30 * k,
    })?;
    let (re, im, beta) = (re.column_vector(), im.column_vector(), beta.column_vector());
    // faer 0.24.4's real QZ stores, for the second member of a standardized 2x2
    // block, an alpha and a beta from different scalings (its `beta[ilast]`), so
    // only the first member of a complex pair is used and conjugated.
    let mut out = Vec::with_capacity(k);
    let mut i = 0;
    while i < k {
        let pair = im[i] != 0.0 && i + 1 < k;
        if beta[i] != 0.0 {
            let z = Complex64::new(re[i] / beta[i], im[i] / beta[i]);
            if z.re.is_finite() && z.im.is_finite() {
                out.push(z);
                if pair {
                    out.push(z.conj());
                }
            }
        }
        i += if pair { 2 } else { 1 };
    }
    Ok(out)
}

fn sorted(mut z: Vec<Complex64>) -> Result<Vec<Complex64>> {
    z.sort_by(|x, y| x.norm().total_cmp(&y.norm()).then(x.im.total_cmp(&y.im)));
    Ok(z)
}

/// Householder reflection `H = I - tau w w^T` with `H v = beta e_last`.
struct Reflector {
    w: Vec<f64>,
    tau: f64,
}

impl Reflector {
    fn new(v: &[f64]) -> Self {
        let last = v.len() - 1;
        let nv = norm(v);
        // beta takes the sign opposite to v_last so that w_last does not cancel.
        let beta = if v[last] >= 0.0 { -nv } else { nv };
        let mut w = v.to_vec();
        w[last] -= beta;
        let ww: f64 = w.iter().map(|x| x * x).sum();
        let tau = if ww == 0.0 { 0.0 } else { 2.0 / ww };
        Self { w, tau }
    }

    /// `H A H` in place, O(k^2).
    fn apply_both_sides(&self, a: &mut Mat<f64>) {
        let k = self.w.len();
        // Left: A <- A - tau w (w^T A).
        for j in 0..k {
            let s: f64 = (0..k).map(|i| self.w[i] * a[(i, j)]).sum::<f64>() * self.tau;
            for i in 0..k {
                a[(i, j)] -= s * self.w[i];
            }
        }
        // Right: A <- A - tau (A w) w^T.
        for i in 0..k {
            let s: f64 = (0..k).map(|j| a[(i, j)] * self.w[j]).sum::<f64>() * self.tau;
            for j in 0..k {
                a[(i, j)] -= s * self.w[j];
            }
        }
    }

    /// `row H` in place.
    fn apply_row(&self, row: &mut [f64]) {
        let s: f64 = row.iter().zip(&self.w).map(|(r, w)| r * w).sum::<f64>() * self.tau;
        row.iter_mut().zip(&self.w).for_each(|(r, w)| *r -= s * w);
    }

    /// The explicit (symmetric) matrix `H`.
    fn matrix(&self) -> Mat<f64> {
        let k = self.w.len();
        Mat::from_fn(k, k, |i, j| {
            let id = if i == j { 1.0 } else { 0.0 };
            id - self.tau * self.w[i] * self.w[j]
        })
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn frobenius(a: &Mat<f64>) -> f64 {
    let mut s = 0.0;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            s += a[(i, j)] * a[(i, j)];
        }
    }
    s.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflector_maps_onto_last_axis() {
        let v = [3.0, -1.0, 2.0];
        let h = Reflector::new(&v).matrix();
        let hv: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| h[(i, j)] * v[j]).sum())
            .collect();
        assert!(hv[0].abs() < 1e-15 && hv[1].abs() < 1e-15);
        assert!((hv[2].abs() - norm(&v)).abs() < 1e-14);
    }
}
