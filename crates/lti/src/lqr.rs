//! Continuous-time linear-quadratic regulator and its algebraic Riccati equation.
//!
//! For `x' = A x + B u` and the cost `J = int x^T Q x + u^T R u + 2 x^T N u dt`, the
//! optimal state feedback is `u = -K x` with `K = R^-1 (B^T X + N^T)`, where `X` is
//! the stabilizing solution of
//!
//! ```text
//! A^T X + X A - (X B + N) R^-1 (B^T X + N^T) + Q = 0.
//! ```
//!
//! The cross term is removed first (`A~ = A - B R^-1 N^T`, `Q~ = Q - N R^-1 N^T`),
//! then:
//!
//! 1. the matrix sign function of the Hamiltonian `H = [[A~, -G], [-Q~, -A~^T]]`,
//!    `G = B R^-1 B^T`, by the Newton iteration `Z <- (Z / c + c Z^-1) / 2` with
//!    determinant scaling `c = |det Z|^(1/2n)`; the stable invariant subspace
//!    `[I; X]` is the null space of `sign(H) + I`, solved for `X` by least squares;
//! 2. Newton-Kleinman refinement in correction form: `X <- X + D` with
//!    `(A~ - G X)^T D + D (A~ - G X) = -Res(X)`, each Lyapunov equation also solved
//!    by a scaled sign iteration, while the residual keeps decreasing.
//!
//! The result is accepted only if `A - B K` is stable: that is the practical test of
//! stabilizability of `(A, B)` (and of no unobservable mode of `(Q~, A)` on the
//! imaginary axis).
//!
//! Cost: O(n^3) per iteration, typically 10-20 sign iterations on the 2n x 2n
//! Hamiltonian and two or three refinement steps.
//!
//! The discrete-time counterpart, [`dare`] / [`dlqr`], solves
//! `X = A^T X A - (A^T X B + N) (R + B^T X B)^-1 (B^T X A + N^T) + Q` by the
//! structured doubling algorithm (see [`dare_with_stats`]).

use faer::Mat;
use faer::Side;
use faer::linalg::solvers::{DenseSolveCore, Llt, PartialPivLu, Qr, Solve, SolveLstsq};
use num_complex::Complex64;

use crate::error::{LtiError, Result};
use crate::state_space::{StateSpace, Timebase, check_finite};

/// A linear-quadratic regulator.
#[derive(Debug, Clone, PartialEq)]
pub struct Lqr {
    /// State-feedback gain `K` (m x n) of the law `u = -K x`.
    pub gain: Mat<f64>,
    /// Stabilizing solution `X` of the Riccati equation (n x n, symmetric PSD).
    pub riccati: Mat<f64>,
    /// Eigenvalues of `A - B K` (all in the open left half plane), rad/s.
    pub closed_loop_eigenvalues: Vec<Complex64>,
    /// Relative residual `||Res(X)||_F / max(||X||_F, 1)` of the Riccati equation.
    pub residual: f64,
}

/// The LQR of the continuous-time system `sys` (its `A` and `B`) for the weights
/// `Q` (n x n, symmetric PSD), `R` (m x m, symmetric PD) and optional cross weight
/// `N` (n x m). See [`lqr`].
///
/// Errors on a discrete-time system (this module solves the continuous ARE only).
pub fn lqr_system(
    sys: &StateSpace,
    q: &Mat<f64>,
    r: &Mat<f64>,
    n: Option<&Mat<f64>>,
) -> Result<Lqr> {
    if sys.timebase() != Timebase::Continuous {
        return Err(LtiError::Invalid(format!(
            "lqr solves the continuous-time Riccati equation; the system is {}",
            sys.timebase()
        )));
    }
    lqr(sys.a(), sys.b(), q, r, n)
}

/// The LQR gain, Riccati solution and closed-loop eigenvalues for `(A, B, Q, R, N)`.
///
/// Errors:
/// - [`LtiError::Dimension`] / [`LtiError::NonFinite`] for malformed matrices;
/// - [`LtiError::Invalid`] when `Q` or `R` is not symmetric, `R` is not positive
///   definite (Cholesky fails), `Q - N R^-1 N^T` is not positive semidefinite, or the
///   result does not stabilize `A - B K` ((A, B) not stabilizable in practice);
/// - [`LtiError::Singular`] when the Hamiltonian has eigenvalues on the imaginary
///   axis; [`LtiError::NoConvergence`] if an iteration stalls.
///
/// Cost: O(n^3 + n^2 m) per iteration (see the module documentation).
pub fn lqr(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
    n: Option<&Mat<f64>>,
) -> Result<Lqr> {
    let problem = Reduced::new(a, b, q, r, n)?;
    let x = problem.solve()?;
    let mut rhs = b.transpose() * &x;
    if let Some(n) = n {
        rhs += n.transpose();
    }
    let gain = problem.llt.solve(&rhs);
    let closed_loop_eigenvalues = crate::eigen::eigenvalues(&(a - b * &gain))?;
    if let Some(bad) = closed_loop_eigenvalues
        .iter()
        .find(|l| l.re >= 0.0 || l.re.is_nan())
    {
        return Err(not_stabilizing(*bad));
    }
    let residual = frobenius(&problem.residual(&x)) / frobenius(&x).max(1.0);
    Ok(Lqr {
        gain,
        riccati: x,
        closed_loop_eigenvalues,
        residual,
    })
}

/// The stabilizing solution `X` of the continuous algebraic Riccati equation
/// `A^T X + X A - (X B + N) R^-1 (B^T X + N^T) + Q = 0`.
///
/// Same checks and errors as [`lqr`]. Cost: O(n^3) per iteration.
pub fn care(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
    n: Option<&Mat<f64>>,
) -> Result<Mat<f64>> {
    Reduced::new(a, b, q, r, n)?.solve()
}

/// The Riccati equation without cross term, `A~^T X + X A~ - X G X + Q~ = 0`, and
/// the Cholesky factor of `R` for the gain.
struct Reduced {
    at: Mat<f64>,
    g: Mat<f64>,
    qt: Mat<f64>,
    llt: Llt<f64>,
}

impl Reduced {
    /// Validates the inputs and removes the cross term.
    fn new(
        a: &Mat<f64>,
        b: &Mat<f64>,
        q: &Mat<f64>,
        r: &Mat<f64>,
        n: Option<&Mat<f64>>,
    ) -> Result<Self> {
        let nx = a.nrows();
        let m = b.ncols();
        shape("A", a, nx, nx)?;
        shape("B", b, nx, m)?;
        shape("Q", q, nx, nx)?;
        shape("R", r, m, m)?;
        if let Some(n) = n {
            shape("N", n, nx, m)?;
            check_finite("N", n)?;
        }
        for (name, mat) in [("A", a), ("B", b), ("Q", q), ("R", r)] {
            check_finite(name, mat)?;
        }
        check_symmetric("Q", q)?;
        check_symmetric("R", r)?;
        let llt = cholesky_r(r)?;
        let g = symmetrized(&(b * llt.solve(b.transpose())));
        let (at, qt) = match n {
            Some(n) => {
                let r_inv_nt = llt.solve(n.transpose());
                (a - b * &r_inv_nt, symmetrized(&(q - n * &r_inv_nt)))
            }
            None => (a.clone(), symmetrized(q)),
        };
        check_psd(&qt, n.is_some())?;
        Ok(Self { at, g, qt, llt })
    }

    /// Sign-function solution, stabilization check, Newton refinement.
    fn solve(&self) -> Result<Mat<f64>> {
        let (at, g, qt) = (&self.at, &self.g, &self.qt);
        let nx = at.nrows();
        if nx == 0 {
            return Ok(Mat::zeros(0, 0));
        }
        // X = alpha Y balances the Hamiltonian blocks: Y solves the equation with
        // G alpha and Q~ / alpha, both of norm sqrt(||G|| ||Q~||).
        let (ng, nq) = (frobenius(g), frobenius(qt));
        let alpha = if ng > 0.0 && nq > 0.0 {
            (nq / ng).sqrt()
        } else {
            1.0
        };
        let h = Mat::from_fn(2 * nx, 2 * nx, |i, j| match (i < nx, j < nx) {
            (true, true) => at[(i, j)],
            (true, false) => -g[(i, j - nx)] * alpha,
            (false, true) => -qt[(i - nx, j)] / alpha,
            (false, false) => -at[(j - nx, i - nx)],
        });
        let w = sign_function(h, None)?.0;
        // (sign(H) + I) [I; X] = 0  =>  [W12; W22 + I] X = -[W11 + I; W21].
        let lhs = Mat::from_fn(2 * nx, nx, |i, j| {
            let id = if i == j + nx { 1.0 } else { 0.0 };
            w[(i, j + nx)] + id
        });
        let rhs = Mat::from_fn(2 * nx, nx, |i, j| {
            let id = if i == j { 1.0 } else { 0.0 };
            -(w[(i, j)] + id)
        });
        let x = Qr::new(lhs.as_ref()).solve_lstsq(&rhs);
        check_finite("Riccati solution X", &x).map_err(|_| {
            LtiError::Invalid(
                "the stable invariant subspace of the Hamiltonian is not of the form [I; X]: \
                 (A, B) is not stabilizable or (Q, A) has an unobservable mode on the imaginary \
                 axis"
                    .into(),
            )
        })?;
        let x = symmetrized(&x) * alpha;
        // Newton-Kleinman needs a stabilizing start; without one there is nothing to refine.
        let closed = at - g * &x;
        if let Some(bad) = crate::eigen::eigenvalues(&closed)?
            .iter()
            .find(|l| l.re >= 0.0 || l.re.is_nan())
        {
            return Err(not_stabilizing(*bad));
        }
        Ok(self.refine(x))
    }

    /// `A~^T X + X A~ - X G X + Q~`.
    fn residual(&self, x: &Mat<f64>) -> Mat<f64> {
        let xa = x * &self.at;
        symmetrized(&(xa.transpose() + &xa - x * &self.g * x + &self.qt))
    }

    /// Newton steps in correction form while the residual decreases.
    fn refine(&self, mut x: Mat<f64>) -> Mat<f64> {
        let (at, g, qt) = (&self.at, &self.g, &self.qt);
        let mut res = self.residual(&x);
        let mut norm = frobenius(&res);
        for _ in 0..20 {
            // Below this the residual is rounding noise of its own evaluation.
            let floor = 4.0 * f64::EPSILON * (2.0 * frobenius(at) * frobenius(&x) + frobenius(qt));
            if norm <= floor {
                break;
            }
            let Ok(delta) = lyapunov(&(at - g * &x), &res) else {
                break;
            };
            let candidate = symmetrized(&(&x + &delta));
            let cand_res = self.residual(&candidate);
            let cand_norm = frobenius(&cand_res);
            if cand_norm.is_nan() || cand_norm >= norm {
                break;
            }
            (x, res, norm) = (candidate, cand_res, cand_norm);
        }
        x
    }
}

fn shape(name: &'static str, m: &Mat<f64>, rows: usize, cols: usize) -> Result<()> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(LtiError::Dimension {
            name,
            rows: m.nrows(),
            cols: m.ncols(),
            expected: format!("{rows}x{cols}"),
        });
    }
    Ok(())
}

fn check_symmetric(name: &'static str, m: &Mat<f64>) -> Result<()> {
    let scale = max_abs(m);
    let k = m.nrows();
    for j in 0..k {
        for i in 0..j {
            let gap = (m[(i, j)] - m[(j, i)]).abs();
            if gap > 100.0 * f64::EPSILON * scale {
                return Err(LtiError::Invalid(format!(
                    "{name} must be symmetric, but {name}[{i},{j}] = {} and {name}[{j},{i}] = {}",
                    m[(i, j)],
                    m[(j, i)]
                )));
            }
        }
    }
    Ok(())
}

fn cholesky_r(r: &Mat<f64>) -> Result<Llt<f64>> {
    Llt::new(r.as_ref(), Side::Lower).map_err(|_| {
        LtiError::Invalid(
            "R must be symmetric positive definite (its Cholesky factorization failed); \
             every input needs a positive cost"
                .into(),
        )
    })
}

fn check_psd(qt: &Mat<f64>, cross: bool) -> Result<()> {
    if qt.nrows() == 0 {
        return Ok(());
    }
    let eig = qt
        .self_adjoint_eigenvalues(Side::Lower)
        .map_err(|_| LtiError::NoConvergence {
            algorithm: "symmetric eigensolver (Q check)",
            iterations: 0,
        })?;
    let max = eig.iter().fold(0.0_f64, |acc, l| acc.max(l.abs()));
    let min = eig.iter().copied().fold(f64::INFINITY, f64::min);
    if min < -1e3 * f64::EPSILON * (qt.nrows() as f64) * max.max(f64::MIN_POSITIVE) {
        let what = if cross {
            "Q - N R^-1 N^T (so [[Q, N], [N^T, R]])"
        } else {
            "Q"
        };
        return Err(LtiError::Invalid(format!(
            "{what} must be positive semidefinite, but has the eigenvalue {min:e}"
        )));
    }
    Ok(())
}

fn not_stabilizing(bad: Complex64) -> LtiError {
    LtiError::Invalid(format!(
        "the Riccati solution does not stabilize the loop (closed-loop eigenvalue {bad}): \
         (A, B) is not stabilizable, or (Q, A) has an unobservable mode on the imaginary axis"
    ))
}

/// Solves `F^T D + D F + C = 0` for a stable `F` by the scaled sign iteration
/// `F_k <- (F_k / c + c F_k^-1) / 2`, `C_k <- (C_k / c + c F_k^-T C_k F_k^-1) / 2`,
/// which keeps `C_k = -(F_k^T D + D F_k)` and ends at `F = -I`, `C = 2 D`.
fn lyapunov(f: &Mat<f64>, c: &Mat<f64>) -> Result<Mat<f64>> {
    let (_, c_final) = sign_function(f.clone(), Some(c.clone()))?;
    let c_final = c_final
        .ok_or_else(|| LtiError::Invalid("Lyapunov iteration lost its right-hand side".into()))?;
    Ok(symmetrized(&(c_final * 0.5)))
}

/// The matrix sign function of `z` by the determinant-scaled Newton iteration;
/// with `companion = Some(C)` it also carries `C_k` of the Lyapunov iteration.
///
/// Errors when an iterate is singular (an eigenvalue on the imaginary axis).
fn sign_function(
    mut z: Mat<f64>,
    mut companion: Option<Mat<f64>>,
) -> Result<(Mat<f64>, Option<Mat<f64>>)> {
    let dim = z.nrows();
    let mut previous = f64::INFINITY;
    let max_iterations = 100;
    for _ in 0..max_iterations {
        let lu = PartialPivLu::new(z.as_ref());
        let pivots: Vec<f64> = (0..dim).map(|i| lu.U()[(i, i)].abs()).collect();
        let (lo, hi) = pivots
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(lo, hi), &p| {
                (lo.min(p), hi.max(p))
            });
        if hi == 0.0 || lo / hi <= (dim as f64) * f64::EPSILON {
            return Err(LtiError::Singular {
                what: "sign-function iterate (the Hamiltonian or closed-loop matrix has an \
                       eigenvalue on the imaginary axis)"
                    .into(),
                rcond: if hi == 0.0 { 0.0 } else { lo / hi },
            });
        }
        let inv = lu.inverse();
        // Determinant scaling until the iteration is in its quadratic phase.
        let c = if previous > 1e-2 {
            (pivots.iter().map(|p| p.ln()).sum::<f64>() / dim as f64).exp()
        } else {
            1.0
        };
        let next = (&z * (0.5 / c)) + (&inv * (0.5 * c));
        if let Some(ck) = companion.as_mut() {
            let updated = (&*ck * (0.5 / c)) + (inv.transpose() * &*ck * &inv) * (0.5 * c);
            *ck = updated;
        }
        let change = one_norm(&(&next - &z)) / one_norm(&next);
        z = next;
        if change <= 1e3 * f64::EPSILON * (dim as f64).sqrt()
            || (change < 1e-8 && change >= previous)
        {
            return Ok((z, companion));
        }
        previous = change;
    }
    Err(LtiError::NoConvergence {
        algorithm: "matrix sign function iteration",
        iterations: max_iterations,
    })
}

fn symmetrized(m: &Mat<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| 0.5 * (m[(i, j)] + m[(j, i)]))
}

fn one_norm(m: &Mat<f64>) -> f64 {
    (0..m.ncols())
        .map(|j| (0..m.nrows()).map(|i| m[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

fn frobenius(m: &Mat<f64>) -> f64 {
    let mut s = 0.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s += m[(i, j)] * m[(i, j)];
        }
    }
    s.sqrt()
}

fn max_abs(m: &Mat<f64>) -> f64 {
    crate::linalg::max_abs(m)
}

/// A discrete-time linear-quadratic regulator.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteLqr {
    /// State-feedback gain `K` (m x n) of the law `u[k] = -K x[k]`.
    pub gain: Mat<f64>,
    /// Stabilizing solution `X` of the discrete Riccati equation (n x n, symmetric PSD).
    pub riccati: Mat<f64>,
    /// Eigenvalues of `A - B K` (all strictly inside the unit circle).
    pub closed_loop_eigenvalues: Vec<Complex64>,
    /// Relative residual of the discrete Riccati equation, see [`dare`].
    pub residual: f64,
    /// Doubling steps taken by the structured doubling algorithm.
    pub iterations: usize,
}

/// Largest accepted relative residual of [`dare`]: the solution is refused
/// (an error, not a silent result) above it.
pub const DARE_MAX_RESIDUAL: f64 = 1e-8;

/// The stabilizing solution `X` of the discrete algebraic Riccati equation
///
/// ```text
/// X = A^T X A - (A^T X B + N) (R + B^T X B)^-1 (B^T X A + N^T) + Q
/// ```
///
/// for `x[k+1] = A x[k] + B u[k]` and the cost
/// `sum x^T Q x + u^T R u + 2 x^T N u`. See [`dare_with_stats`] for the method
/// and errors; this returns `X` only.
pub fn dare(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
    n: Option<&Mat<f64>>,
) -> Result<Mat<f64>> {
    dare_with_stats(a, b, q, r, n).map(|(x, _, _)| x)
}

/// [`dare`] with the relative residual and the number of doubling steps.
///
/// Method: the cross term is removed (`A~ = A - B R^-1 N^T`,
/// `Q~ = Q - N R^-1 N^T`), then the structured doubling algorithm (Chu, Fan and
/// Lin) with `G = B R^-1 B^T`:
///
/// ```text
/// W_k     = I + G_k H_k
/// A_k+1   = A_k W_k^-1 A_k
/// G_k+1   = G_k + A_k W_k^-1 G_k A_k^T
/// H_k+1   = H_k + A_k^T H_k W_k^-1 A_k        (H_0 = Q~, G_0 = G, A_0 = A~)
/// ```
///
/// `H_k` converges quadratically to `X` (the error falls like
/// `rho(A - B K)^(2^k)`); no inverse of `A` is needed, so singular `A`
/// (delays, deadbeat designs) is fine. The result is accepted when the relative
/// residual `||Res(X)||_F / (||Q~||_F + ||X||_F + ||A~^T X A~||_F)` is at most
/// [`DARE_MAX_RESIDUAL`] and `A - B K` has every eigenvalue strictly inside the
/// unit circle.
///
/// Errors: [`LtiError::Dimension`] / [`LtiError::NonFinite`] for malformed
/// matrices; [`LtiError::Invalid`] when `Q` or `R` is not symmetric, `R` is not
/// positive definite, `Q~` is not positive semidefinite, the residual is too
/// large or the loop is not stabilized ((A, B) not stabilizable, or (Q, A) with
/// an unobservable mode on the unit circle); [`LtiError::Singular`] when `W_k`
/// is singular; [`LtiError::NoConvergence`] after 100 doubling steps.
///
/// Cost: O(n^3) per doubling step, typically 5-30 steps.
pub fn dare_with_stats(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
    n: Option<&Mat<f64>>,
) -> Result<(Mat<f64>, f64, usize)> {
    let problem = Reduced::new(a, b, q, r, n)?;
    let nx = a.nrows();
    if nx == 0 {
        return Ok((Mat::zeros(0, 0), 0.0, 0));
    }
    let (mut ak, mut gk, mut hk) = (problem.at.clone(), problem.g.clone(), problem.qt.clone());
    let eye = identity_mat(nx);
    let max_iterations = 100;
    let mut iterations = 0;
    loop {
        if iterations == max_iterations {
            return Err(LtiError::NoConvergence {
                algorithm: "structured doubling algorithm (discrete Riccati equation)",
                iterations,
            });
        }
        iterations += 1;
        let w = &eye + &gk * &hk;
        let lu = PartialPivLu::new(w.as_ref());
        let pivots: Vec<f64> = (0..nx).map(|i| lu.U()[(i, i)].abs()).collect();
        let (lo, hi) = pivots
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(lo, hi), &p| {
                (lo.min(p), hi.max(p))
            });
        if !(hi > 0.0 && lo / hi > (nx as f64) * f64::EPSILON) {
            return Err(LtiError::Singular {
                what: "doubling matrix I + G H of the discrete Riccati iteration".into(),
                rcond: if hi > 0.0 { lo / hi } else { 0.0 },
            });
        }
        let w_a = lu.solve(&ak);
        let w_g = lu.solve(&gk);
        let h_next = symmetrized(&(&hk + ak.transpose() * &hk * &w_a));
        let g_next = symmetrized(&(&gk + &ak * &w_g * ak.transpose()));
        let a_next = &ak * &w_a;
        let change = frobenius(&(&h_next - &hk));
        let size = frobenius(&h_next);
        check_finite("discrete Riccati iterate H", &h_next)?;
        (ak, gk, hk) = (a_next, g_next, h_next);
        if change <= 1e2 * f64::EPSILON * size.max(f64::MIN_POSITIVE) || size == 0.0 {
            break;
        }
    }
    let x = hk;
    let residual = problem.discrete_residual(&x);
    if residual.is_nan() || residual > DARE_MAX_RESIDUAL {
        return Err(LtiError::Invalid(format!(
            "the discrete Riccati solution has the relative residual {residual:e}, more than the \
             accepted {DARE_MAX_RESIDUAL:e}: (A, B) is not stabilizable or (Q, A) has an \
             unobservable mode on the unit circle, or the problem is too badly scaled"
        )));
    }
    Ok((x, residual, iterations))
}

/// The discrete LQR of `sys` (a discrete-time system; its `A` and `B`) for the
/// weights `Q`, `R` and optional cross weight `N`. See [`dlqr`].
///
/// Errors on a continuous-time system.
pub fn dlqr_system(
    sys: &StateSpace,
    q: &Mat<f64>,
    r: &Mat<f64>,
    n: Option<&Mat<f64>>,
) -> Result<DiscreteLqr> {
    if !matches!(sys.timebase(), Timebase::Discrete { .. }) {
        return Err(LtiError::Invalid(format!(
            "dlqr solves the discrete-time Riccati equation; the system is {}",
            sys.timebase()
        )));
    }
    dlqr(sys.a(), sys.b(), q, r, n)
}

/// The discrete LQR gain `K = (R + B^T X B)^-1 (B^T X A + N^T)` of
/// `x[k+1] = A x[k] + B u[k]` with `u[k] = -K x[k]`, minimizing
/// `sum x^T Q x + u^T R u + 2 x^T N u`, with `X` from [`dare`].
///
/// Errors: those of [`dare_with_stats`], and [`LtiError::Invalid`] when a
/// closed-loop eigenvalue is not strictly inside the unit circle.
///
/// Cost: O(n^3) per doubling step plus one n x n eigenvalue problem.
pub fn dlqr(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
    n: Option<&Mat<f64>>,
) -> Result<DiscreteLqr> {
    let (x, residual, iterations) = dare_with_stats(a, b, q, r, n)?;
    let bx = b.transpose() * &x;
    let s = symmetrized(&(r + &bx * b));
    let mut rhs = &bx * a;
    if let Some(n) = n {
        rhs += n.transpose();
    }
    let gain = Llt::new(s.as_ref(), Side::Lower)
        .map_err(|_| {
            LtiError::Invalid(
                "R + B^T X B is not positive definite; the discrete Riccati solution is not \
                 positive semidefinite"
                    .into(),
            )
        })?
        .solve(&rhs);
    let closed_loop_eigenvalues = crate::eigen::eigenvalues(&(a - b * &gain))?;
    if let Some(bad) = closed_loop_eigenvalues
        .iter()
        .find(|l| l.norm().is_nan() || l.norm() >= 1.0)
    {
        return Err(LtiError::Invalid(format!(
            "the discrete Riccati solution does not stabilize the loop (closed-loop eigenvalue \
             {bad}, modulus {}): (A, B) is not stabilizable, or (Q, A) has an unobservable mode \
             on the unit circle",
            bad.norm()
        )));
    }
    Ok(DiscreteLqr {
        gain,
        riccati: x,
        closed_loop_eigenvalues,
        residual,
        iterations,
    })
}

impl Reduced {
    /// Relative residual of `X = A~^T X A~ - A~^T X B (R + B^T X B)^-1 B^T X A~ + Q~`,
    /// written with `G = B R^-1 B^T` as `A~^T X (I + G X)^-1 A~ + Q~ - X`.
    fn discrete_residual(&self, x: &Mat<f64>) -> f64 {
        let nx = x.nrows();
        let w = identity_mat(nx) + &self.g * x;
        let lu = PartialPivLu::new(w.as_ref());
        let axa = self.at.transpose() * x * &self.at;
        let res = self.at.transpose() * x * lu.solve(&self.at) + &self.qt - x;
        let scale = frobenius(&self.qt) + frobenius(x) + frobenius(&axa);
        if scale > 0.0 {
            frobenius(&res) / scale
        } else {
            frobenius(&res)
        }
    }
}

fn identity_mat(n: usize) -> Mat<f64> {
    Mat::from_fn(n, n, |i, j| if i == j { 1.0 } else { 0.0 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lyapunov_scalar() {
        // 2 f d + c = 0 with f = -3, c = 6 gives d = 1.
        let d = lyapunov(
            &Mat::from_fn(1, 1, |_, _| -3.0),
            &Mat::from_fn(1, 1, |_, _| 6.0),
        )
        .unwrap();
        assert!((d[(0, 0)] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn sign_of_diagonal() {
        let z = Mat::from_fn(2, 2, |i, j| {
            if i != j {
                0.0
            } else if i == 0 {
                -5.0
            } else {
                0.1
            }
        });
        let (s, _) = sign_function(z, None).unwrap();
        assert!((s[(0, 0)] + 1.0).abs() < 1e-14 && (s[(1, 1)] - 1.0).abs() < 1e-14);
    }
}
