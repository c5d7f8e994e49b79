//! Damped gyroscopic modes at a spin speed (spec 8.1.2), with ROSS's definitions.
//!
//! `M q'' + (C + Omega G) q' + K q = 0` in first-order form `x' = A x`,
//! `A = [[0, I], [-M^-1 K, -M^-1 (C + Omega G)]]`. For an eigenvalue `lambda`:
//! `wd = Im lambda`, `wn = |lambda|`, `zeta = -Re lambda / |lambda|`,
//! `log_dec = 2 pi zeta / sqrt(1 - zeta^2)`.

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use num_complex::Complex64;
use rayon::prelude::*;

use crate::banded::BandLu;
use crate::element::{X, Y};
use crate::error::{Result, RotorError, check_memory};
use crate::rotor::{Rotor, RotorMatrices, SparseMatrices};

/// How the eigenproblem is solved.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum EigenMethod {
    /// Shift-invert when the state space is large (more than 200 states), dense otherwise.
    Auto,
    /// All eigenvalues of the dense state matrix (balanced QR, `ambkit_lti::eigen`).
    /// Cost about 25 (2n)^3 flops for n free DOFs.
    Dense,
    /// The eigenvalues nearest `shift` (rad/s, real) by block shift-invert Krylov
    /// iteration with banded LU of `K + s D + s^2 M`, stopped once the wanted Ritz
    /// values settle to 1e-3, then each wanted mode polished by Newton's method on
    /// `(K + lambda D + lambda^2 M) v = 0` to rounding level; cost O(n b^2) per
    /// factorization, O(n m^2 + m^3) for a subspace of m vectors (m about 4-5 x the
    /// modes wanted) and about two complex banded LUs per mode.
    ShiftInvert {
        /// The real shift `s`, rad/s; ROSS uses 1. Must not be an eigenvalue.
        shift: f64,
    },
}

/// Options of [`damped_modes`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DampedModeOptions {
    /// Number of modes (one per conjugate pair), lowest whirl frequency first.
    pub count: usize,
    /// The solver.
    pub method: EigenMethod,
    /// Eigenvalues with `|lambda|` at or below this (rad/s) are dropped, as ROSS drops
    /// `|lambda| <= 0.1` (rigid-body modes of a free rotor).
    pub min_magnitude: f64,
}

impl Default for DampedModeOptions {
    fn default() -> Self {
        Self {
            count: 8,
            method: EigenMethod::Auto,
            min_magnitude: 0.1,
        }
    }
}

/// Whirl direction of a mode, from the orbits of its nodes.
///
/// A node's rotation sense is the sign of its orbit's signed area `2 Im(X conj Y)`
/// (`X`, `Y` its complex translations), counted only where that area exceeds
/// [`WHIRL_TOLERANCE`] times the largest node's `|X|^2 + |Y|^2`: nodes that barely
/// move (near a nodal point, or on a constrained end, whose shape entries are
/// rounding noise) and straight-line orbits carry no sense. For an isotropic rotor
/// every orbit is a circle, so every mode is purely forward or backward; a
/// degenerate pair (equal eigenvalues, e.g. at rest) is turned into its most
/// forward and most backward combinations first (see [`damped_modes`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Whirl {
    /// Every node whirls with the spin.
    Forward,
    /// Every node whirls against the spin.
    Backward,
    /// Some nodes forward, some backward (beyond the tolerance).
    Mixed,
    /// No node has an elliptic orbit beyond the tolerance (straight-line orbits only,
    /// or a real eigenvalue).
    Planar,
}

/// A node's orbit counts as forward or backward when its signed area
/// `2 Im(X conj Y)` exceeds this fraction of the largest node's `|X|^2 + |Y|^2`
/// ([`Whirl`]); rounding noise in the shape is some 1e-13 of it.
pub const WHIRL_TOLERANCE: f64 = 1e-6;

/// Two modes whose eigenvalues agree to this (relative) are one degenerate pair,
/// whose shapes are any basis of a two-dimensional eigenspace ([`damped_modes`]).
pub const DEGENERATE_TOLERANCE: f64 = 1e-8;

/// One damped mode.
#[derive(Debug, Clone)]
pub struct DampedMode {
    /// The eigenvalue `lambda`, 1/s (`Im lambda >= 0`).
    pub eigenvalue: Complex64,
    /// Damped (whirl) frequency `Im lambda`, rad/s.
    pub wd: f64,
    /// Natural frequency `|lambda|`, rad/s.
    pub wn: f64,
    /// Damping ratio `-Re lambda / |lambda|`.
    pub damping_ratio: f64,
    /// Logarithmic decrement `2 pi zeta / sqrt(1 - zeta^2)`.
    pub log_dec: f64,
    /// Whirl direction.
    pub whirl: Whirl,
    /// Per node, the signed orbit ellipticity `2 Im(X conj Y) / (|X|^2 + |Y|^2)`:
    /// +1 circular forward, -1 circular backward, 0 a line (or no motion). The
    /// [`Whirl`] label ignores nodes whose orbit is below [`WHIRL_TOLERANCE`].
    pub node_whirl: Vec<f64>,
    /// Complex displacement shape over all global DOFs (constrained ones 0), scaled so
    /// the largest translation is 1 + 0i.
    pub shape: Vec<Complex64>,
}

/// The damped modes of a rotor at one spin speed.
#[derive(Debug, Clone)]
pub struct DampedModes {
    /// Spin speed, rad/s.
    pub speed: f64,
    /// Modes, sorted as ROSS: complex modes by ascending `wd` (then `wn`), then
    /// overdamped (real) modes by `|lambda|`.
    pub modes: Vec<DampedMode>,
}

impl DampedModes {
    /// The whirl frequencies, rad/s.
    pub fn wd(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.wd).collect()
    }
    /// The natural frequencies, rad/s.
    pub fn wn(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.wn).collect()
    }
    /// The log decrements.
    pub fn log_dec(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.log_dec).collect()
    }
}

/// The first-order state matrix `A = [[0, I], [-M^-1 K, -M^-1 (C + Omega G)]]` of
/// spec 8.1.2 on the free DOFs (state `[q; q']`). Cost O(n^3) (Cholesky of M).
pub fn state_matrix(matrices: &RotorMatrices) -> Result<Mat<f64>> {
    let n = matrices.m.nrows();
    let llt = matrices
        .m
        .llt(Side::Lower)
        .map_err(|_| RotorError::MassNotPositiveDefinite { what: "rotor" })?;
    let d = matrices.velocity_matrix();
    let mk = llt.solve(&matrices.k);
    let md = llt.solve(&d);
    Ok(Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - n == i)),
        (false, true) => -mk[(i - n, j)],
        (false, false) => -md[(i - n, j - n)],
    }))
}

/// The damped gyroscopic modes at spin speed `speed` (rad/s).
///
/// Uses `M`, `K(speed)`, `C(speed)` and `G` on the free DOFs, as ROSS's `run_modal`.
/// Returns at most `options.count` modes (fewer if the model has fewer).
///
/// A degenerate pair (eigenvalues equal to [`DEGENERATE_TOLERANCE`], e.g. the x and
/// y planes of an isotropic rotor at rest) has no preferred shapes: any two
/// independent combinations are eigenvectors. Its two shapes are replaced by the
/// combinations of extreme whirl (the eigenvectors of the 2 x 2 generalized problem
/// `P c = mu Q c` of the signed orbit area `P` against the translation norm `Q`), so
/// an isotropic rotor at rest shows one circular backward and one circular forward
/// mode, backward first, which continue the two branches of the Campbell diagram.
///
/// Errors: `count` 0; a mass matrix that is not positive definite; the shift is an
/// eigenvalue; the eigensolver does not converge.
pub fn damped_modes(rotor: &Rotor, speed: f64, options: &DampedModeOptions) -> Result<DampedModes> {
    let n = rotor.free_dofs().len();
    let method = resolve(options, n)?;
    check_memory(
        "the damped modes",
        n,
        rotor.shaft().len(),
        solver_bytes(method, n, want(options, n), rotor_band()),
    )?;
    match method {
        EigenMethod::ShiftInvert { shift } => {
            let sp = rotor.sparse_matrices(speed);
            let pairs = shift_invert(
                &sp,
                shift,
                want(options, n),
                options.count,
                options.min_magnitude,
            )?;
            Ok(finish(pairs, speed, &sp.free, sp.ndof, options))
        }
        _ => {
            let mat = rotor.matrices(speed)?;
            let pairs = dense(&mat)?;
            Ok(finish(pairs, speed, &mat.free, mat.ndof, options))
        }
    }
}

/// [`damped_modes`] for matrices already assembled (e.g. with AMB terms added).
///
/// Same errors and cost as [`damped_modes`], plus O(n^2) to read the dense matrices.
pub fn damped_modes_of(
    matrices: &RotorMatrices,
    options: &DampedModeOptions,
) -> Result<DampedModes> {
    let n = matrices.m.nrows();
    let method = resolve(options, n)?;
    let band = match method {
        EigenMethod::ShiftInvert { .. } => [&matrices.m, &matrices.k, &matrices.c, &matrices.g]
            .into_iter()
            .map(bandwidth_of)
            .max()
            .unwrap_or(0),
        _ => 0,
    };
    check_memory(
        "the damped modes",
        n,
        0,
        solver_bytes(method, n, want(options, n), band),
    )?;
    let pairs = match method {
        EigenMethod::ShiftInvert { shift } => shift_invert(
            &matrices.to_sparse(),
            shift,
            want(options, n),
            options.count,
            options.min_magnitude,
        )?,
        _ => dense(matrices)?,
    };
    Ok(finish(
        pairs,
        matrices.speed,
        &matrices.free,
        matrices.ndof,
        options,
    ))
}

/// Continues `previous` modes (from a nearby speed of the same rotor) to `speed` by
/// Newton's method from `seeds` (one eigenvalue guess per previous mode, e.g. the
/// previous eigenvalues or an extrapolation) and the previous shapes, without a Krylov
/// stage (one to three complex banded LUs per mode). The modes come back in the order
/// of `previous`. `None` when a mode fails to converge, moves more than `jump`
/// (relative) from its seed, changes shape (MAC with its previous shape below
/// `min_mac`), leaves the upper half plane or lands on another mode's eigenvalue: then
/// a full solve is needed.
///
/// Cost: O(modes n b^2), the modes in parallel (rayon).
pub(crate) fn continue_modes(
    rotor: &Rotor,
    speed: f64,
    previous: &[DampedMode],
    seeds: &[Complex64],
    jump: f64,
    min_mac: f64,
) -> Option<Vec<DampedMode>> {
    let sp = rotor.sparse_matrices(speed);
    let (kl, ku) = [sp.m.bandwidth(), sp.k.bandwidth(), sp.d.bandwidth()]
        .into_iter()
        .fold((0, 0), |(a, b), (c, d)| (a.max(c), b.max(d)));
    // The modes are polished independently (in parallel), then checked in order. The
    // start vectors are given, so the pseudo-random generator is never drawn from.
    let polished: Vec<Option<Polished>> = previous
        .par_iter()
        .zip(seeds.par_iter())
        .map(|(p, &seed)| {
            let start: Vec<Complex64> = sp.free.iter().map(|&g| p.shape[g]).collect();
            let mut rng = 0x5EED_u64;
            let (l, v) = newton_polish(&sp, kl, ku, seed, Some(&start), jump, &mut rng)?;
            Some((l, v, start))
        })
        .collect();
    let mut out: Vec<DampedMode> = Vec::with_capacity(previous.len());
    for item in polished {
        let (l, v, start) = item?;
        if crate::campbell::mac(&start, &v) < min_mac || l.im < 0.0 {
            return None;
        }
        if out
            .iter()
            .any(|o| (o.eigenvalue - l).norm() <= DUPLICATE * l.norm())
        {
            return None;
        }
        out.push(make_mode(l, &v, &sp.free, sp.ndof));
    }
    Some(out)
}

/// The half-bandwidth of the assembled rotor matrices: 7 for beam, disk and
/// support elements (two nodes of four DOFs).
fn rotor_band() -> usize {
    7
}

/// The largest `|i - j|` of a nonzero entry of `a`. Cost O(n^2).
fn bandwidth_of(a: &Mat<f64>) -> usize {
    let mut b = 0;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            if a[(i, j)] != 0.0 {
                b = b.max(i.abs_diff(j));
            }
        }
    }
    b
}

/// Estimated working memory (bytes) of a damped-mode solve on `n` free DOFs:
/// dense: the `2n x 2n` state matrix, `M^-1 K`, `M^-1 D`, the eigensolver's
/// balanced copy and Schur vectors and the complex eigenvectors (about
/// `176 n^2` bytes); shift-invert: the two Krylov bases of `2n x m` (m about
/// `10 want`, at least 160), the real and complex banded LUs and the `m x m`
/// Rayleigh-Ritz matrix.
fn solver_bytes(method: EigenMethod, n: usize, want: usize, band: usize) -> u64 {
    use ambkit_lti::memory::{band_bytes, dense_bytes};
    match method {
        EigenMethod::ShiftInvert { .. } => {
            let ns = n.saturating_mul(2);
            let m = ns.min(want.saturating_mul(10).max(160));
            dense_bytes(ns, m)
                .saturating_mul(2)
                .saturating_add(band_bytes(n, band, band).saturating_mul(3))
                .saturating_add(dense_bytes(m, m).saturating_mul(4))
        }
        _ => {
            let ns = n.saturating_mul(2);
            dense_bytes(ns, ns)
                .saturating_mul(5)
                .saturating_add(dense_bytes(n, n).saturating_mul(2))
        }
    }
}

/// Eigenvalues to compute: room for the conjugates and a margin of two pairs (dropped
/// rigid modes, pairs split at the boundary).
fn want(options: &DampedModeOptions, n: usize) -> usize {
    (2 * options.count + 4).min(2 * n)
}

/// Checks the options and picks the solver for `n` free DOFs.
fn resolve(options: &DampedModeOptions, n: usize) -> Result<EigenMethod> {
    if options.count == 0 {
        return Err(RotorError::InvalidOption {
            option: "count",
            value: 0.0,
            valid: ">= 1".into(),
        });
    }
    if !options.min_magnitude.is_finite() || options.min_magnitude < 0.0 {
        return Err(RotorError::InvalidOption {
            option: "min_magnitude",
            value: options.min_magnitude,
            valid: "finite and >= 0".into(),
        });
    }
    let method = match options.method {
        EigenMethod::Auto if 2 * n > 200 => EigenMethod::ShiftInvert { shift: 1.0 },
        EigenMethod::Auto => EigenMethod::Dense,
        m => m,
    };
    if let EigenMethod::ShiftInvert { shift } = method
        && !shift.is_finite()
    {
        return Err(RotorError::InvalidOption {
            option: "shift",
            value: shift,
            valid: "finite".into(),
        });
    }
    Ok(method)
}

/// Filters, post-processes and sorts the eigenpairs.
fn finish(
    pairs: Pairs,
    speed: f64,
    free: &[usize],
    ndof: usize,
    options: &DampedModeOptions,
) -> DampedModes {
    let mut modes: Vec<DampedMode> = pairs
        .into_iter()
        .filter(|(l, _)| l.im >= 0.0 && l.norm() > options.min_magnitude)
        .map(|(l, v)| make_mode(l, &v, free, ndof))
        .collect();
    modes.sort_by(|a, b| {
        let ka = (a.wd <= 0.0, if a.wd > 0.0 { a.wd } else { a.wn }, a.wn);
        let kb = (b.wd <= 0.0, if b.wd > 0.0 { b.wd } else { b.wn }, b.wn);
        ka.partial_cmp(&kb).unwrap_or(std::cmp::Ordering::Equal)
    });
    split_degenerate(&mut modes, free, ndof);
    modes.truncate(options.count);
    DampedModes { speed, modes }
}

/// Replaces the shapes of every degenerate pair of neighbouring `modes` by its
/// combinations of extreme whirl, backward first (see [`damped_modes`]).
fn split_degenerate(modes: &mut [DampedMode], free: &[usize], ndof: usize) {
    let mut k = 0;
    while k + 1 < modes.len() {
        let (a, b) = (modes[k].eigenvalue, modes[k + 1].eigenvalue);
        let degenerate = a.im > 0.0 && (a - b).norm() <= DEGENERATE_TOLERANCE * a.norm();
        if degenerate && let Some([back, forward]) = whirl_basis(&modes[k], &modes[k + 1]) {
            let q = |shape: &[Complex64]| -> Vec<Complex64> {
                free.iter().map(|&g| shape[g]).collect()
            };
            let (lb, lf) = (modes[k].eigenvalue, modes[k + 1].eigenvalue);
            modes[k] = make_mode(lb, &q(&back), free, ndof);
            modes[k + 1] = make_mode(lf, &q(&forward), free, ndof);
            k += 2;
        } else {
            k += 1;
        }
    }
}

/// The combinations `c1 u + c2 v` of two shapes (over all global DOFs) of least and
/// largest signed orbit area per translation norm: the eigenvectors of the 2 x 2
/// Hermitian pencil `(P, Q)`, `P_ij = sum i (conj(u_i,x) u_j,y - conj(u_i,y) u_j,x)`,
/// `Q_ij = sum conj(u_i,x) u_j,x + conj(u_i,y) u_j,y` over the nodes. `None` when
/// the shapes are (nearly) parallel. Cost O(nodes).
fn whirl_basis(u: &DampedMode, v: &DampedMode) -> Option<[Vec<Complex64>; 2]> {
    let i = Complex64::new(0.0, 1.0);
    let zero = Complex64::new(0.0, 0.0);
    let e = [&u.shape, &v.shape];
    let nodes = u.shape.len() / 4;
    let (mut p, mut q) = ([[zero; 2]; 2], [[zero; 2]; 2]);
    for node in 0..nodes {
        let (ix, iy) = (4 * node + X, 4 * node + Y);
        for a in 0..2 {
            for b in 0..2 {
                let (xa, ya) = (e[a][ix].conj(), e[a][iy].conj());
                let (xb, yb) = (e[b][ix], e[b][iy]);
                p[a][b] += i * (xa * yb - ya * xb);
                q[a][b] += xa * xb + ya * yb;
            }
        }
    }
    // det(P - mu Q) = 0: (Q00 Q11 - |Q01|^2) mu^2 - (P00 Q11 + P11 Q00 - 2 Re(P01 conj Q01)) mu
    //                  + (P00 P11 - |P01|^2) = 0, with real coefficients.
    let (q00, q11, p00, p11) = (q[0][0].re, q[1][1].re, p[0][0].re, p[1][1].re);
    let a2 = q00 * q11 - q[0][1].norm_sqr();
    // (NaN falls through as "parallel")
    if a2.is_nan() || a2 <= 1e-6 * q00 * q11 {
        return None;
    }
    let a1 = -(p00 * q11 + p11 * q00 - 2.0 * (p[0][1] * q[0][1].conj()).re);
    let a0 = p00 * p11 - p[0][1].norm_sqr();
    let disc = (a1 * a1 - 4.0 * a2 * a0).max(0.0).sqrt();
    let mus = [(-a1 - disc) / (2.0 * a2), (-a1 + disc) / (2.0 * a2)];
    let combine = |mu: f64| -> Option<Vec<Complex64>> {
        // a row of (P - mu Q) c = 0, the better conditioned one
        let r0 = [p[0][0] - q[0][0] * mu, p[0][1] - q[0][1] * mu];
        let r1 = [p[1][0] - q[1][0] * mu, p[1][1] - q[1][1] * mu];
        let (r, n0, n1) = (
            if r0[0].norm() + r0[1].norm() >= r1[0].norm() + r1[1].norm() {
                r0
            } else {
                r1
            },
            r0[0].norm() + r0[1].norm(),
            r1[0].norm() + r1[1].norm(),
        );
        let c = if n0.max(n1) == 0.0 {
            [Complex64::new(1.0, 0.0), zero]
        } else {
            [-r[1], r[0]]
        };
        let w: Vec<Complex64> = u
            .shape
            .iter()
            .zip(&v.shape)
            .map(|(&a, &b)| c[0] * a + c[1] * b)
            .collect();
        w.iter().any(|z| z.norm() > 0.0).then_some(w)
    };
    Some([combine(mus[0])?, combine(mus[1])?])
}

type Pairs = Vec<(Complex64, Vec<Complex64>)>;

/// A continued mode: eigenvalue, vector and the start vector it came from.
type Polished = (Complex64, Vec<Complex64>, Vec<Complex64>);

fn dense(matrices: &RotorMatrices) -> Result<Pairs> {
    let n = matrices.m.nrows();
    let a = state_matrix(matrices)?;
    let evd = ambkit_lti::eigen::eigen(&a)?;
    Ok(evd
        .values
        .iter()
        .enumerate()
        .map(|(j, &l)| (l, (0..n).map(|i| evd.vectors[(i, j)]).collect()))
        .collect())
}

/// SplitMix64, for a reproducible start block.
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 * (1.0 / (1u64 << 53) as f64) - 0.5
}

/// Block size of the Krylov iteration: exceeds the multiplicity 2 of the isotropic
/// x/y pairs.
const BLOCK: usize = 4;
/// The Krylov stage stops when every wanted Ritz value moved by at most this (relative)
/// since the previous Rayleigh-Ritz. Its pairs only seed the Newton polish, which sets
/// the final accuracy.
const RITZ_TOL: f64 = 1e-3;
/// A full subspace is still accepted (and polished) at this change.
const RITZ_TOL_FULL: f64 = 1e-2;
/// Newton converged when the eigenvalue moves by at most this times `|lambda|`.
const NEWTON_TOL: f64 = 1e-14;
/// A Newton step below this (relative) ends the iteration: Newton converges
/// quadratically, so the new iterate is off by about the square of the step (1e-16).
const NEWTON_QUAD: f64 = 1e-8;
/// A Newton step below this (relative) that is not smaller than half the previous one
/// is rounding noise: converged.
const NEWTON_STALL: f64 = 1e-10;
/// Backward error of a stagnating Newton iterate accepted as converged (a few
/// roundings of the banded products).
const BACKWARD_TOL: f64 = 1e-13;
/// Newton steps per eigenpair at most.
const NEWTON_STEPS: usize = 8;
/// Inverse-iteration steps that give the starting vector of each Newton polish.
const INVERSE_STEPS: usize = 3;
/// A polished eigenvalue farther than this (relative) from its Ritz seed has jumped to
/// another eigenvalue: the Krylov stage goes on.
const NEWTON_JUMP: f64 = 1e-2;
/// Two polished eigenvalues this close (relative) are the same eigenvalue...
const DUPLICATE: f64 = 1e-10;
/// ...which is an error of the seeds if they were farther apart than this (relative).
const DISTINCT_SEEDS: f64 = 1e-4;

/// The `want` eigenvalues nearest `shift` with `Im lambda >= 0` among them polished.
///
/// Stage 1: block shift-invert Krylov (block Arnoldi with full reorthogonalization and
/// explicit Rayleigh-Ritz at growing sizes, 25 % apart) on the state operator
/// `(A - s I)^-1`, applied through the real banded LU of `Q(s) = K + s D + s^2 M`,
/// until the wanted Ritz values change by less than [`RITZ_TOL`]. Stage 2: each wanted pair is refined by Newton's
/// method (nonlinear inverse iteration) on the quadratic eigenproblem
/// `Q(lambda) v = 0`: `Q(lambda_k) x = Q'(lambda_k) v_k`, `lambda_{k+1} = lambda_k -
/// u^H v_k / u^H x`, with one complex banded LU per step, until `|lambda_{k+1} -
/// lambda_k| <= 1e-14 |lambda|` or stagnates below 1e-10 at the rounding level. The Ritz residual of the non-normal state operator
/// does not bound the eigenvalue error; the Newton step size does (quadratic
/// convergence), which is why convergence is decided on it.
///
/// Cost: O(n b^2) per factorization (b the half-bandwidth, 7 for beams), O(n m^2) for
/// the m Krylov vectors plus O(m^3) per Rayleigh-Ritz, and about two factorizations per
/// polished mode.
fn shift_invert(
    sp: &SparseMatrices,
    shift: f64,
    want: usize,
    keep: usize,
    min_magnitude: f64,
) -> Result<Pairs> {
    let n = sp.m.n();
    let ns = 2 * n;
    let (kl, ku) = [sp.m.bandwidth(), sp.k.bandwidth(), sp.d.bandwidth()]
        .into_iter()
        .fold((0, 0), |(a, b), (c, d)| (a.max(c), b.max(d)));
    let lu = BandLu::<f64>::factor_combination(
        n,
        kl,
        ku,
        &[(&sp.k, 1.0), (&sp.d, shift), (&sp.m, shift * shift)],
        true,
        &|| format!("K + s D + s^2 M at the shift s = {shift}"),
    )?;
    // (A - s I)^-1 [b1; b2] = [q; b1 + s q], q = -Q^-1 (M b2 + (D + s M) b1)
    let mut r = vec![0.0; n];
    let mut apply = |x: &[f64], out: &mut [f64]| {
        let (b1, b2) = x.split_at(n);
        r.fill(0.0);
        sp.m.mul_add(b2, 1.0, &mut r);
        sp.d.mul_add(b1, 1.0, &mut r);
        sp.m.mul_add(b1, shift, &mut r);
        lu.solve_in_place(&mut r);
        for i in 0..n {
            out[i] = -r[i];
            out[n + i] = b1[i] - shift * r[i];
        }
    };
    let m_max = ns.min((10 * want).max(160)).max(BLOCK.min(ns));
    let mut v = Mat::<f64>::zeros(ns, m_max);
    let mut w = Mat::<f64>::zeros(ns, m_max);
    let mut seed = 0x5EED_u64;
    let mut block = Mat::from_fn(ns, BLOCK.min(ns), |_, _| splitmix(&mut seed));
    let mut m = 0;
    let mut checks = 0;
    let mut previous: Vec<Complex64> = Vec::new();
    let mut next_check = 2 * want;
    let mut x = vec![0.0; ns];
    let mut y = vec![0.0; ns];
    loop {
        // orthonormalize the new block against V[:, :m0] (two block passes, BLAS-3), then
        // each column against the block's earlier columns, refilling deflated columns
        let cols = block.ncols().min(m_max - m);
        let m0 = m;
        let norms: Vec<f64> = (0..cols).map(|c| block.col(c).norm_l2()).collect();
        if m0 > 0 {
            for _ in 0..2 {
                let vm = v.subcols(0, m0);
                let coef = vm.transpose() * &block;
                block -= vm * &coef;
            }
        }
        for (c, &before) in norms.iter().enumerate().take(cols) {
            let mut col = block.subcols(c, 1).to_owned();
            let mut from = m0;
            let mut before = before;
            let mut tries = 0;
            loop {
                for _ in 0..2 {
                    if m > from {
                        let vm = v.subcols(from, m - from);
                        let coef = vm.transpose() * &col;
                        col -= vm * &coef;
                    }
                }
                let after = col.norm_l2();
                if after > 1e-8 * before && after > 0.0 {
                    for i in 0..ns {
                        v[(i, m)] = col[(i, 0)] / after;
                    }
                    break;
                }
                tries += 1;
                if tries > 3 {
                    return Err(RotorError::NoConvergence {
                        algorithm: "shift-invert block Krylov",
                        iterations: m,
                        detail: "could not extend the Krylov basis".into(),
                    });
                }
                col = Mat::from_fn(ns, 1, |_, _| splitmix(&mut seed));
                before = col.norm_l2();
                from = 0;
            }
            for (i, xi) in x.iter_mut().enumerate() {
                *xi = v[(i, m)];
            }
            apply(&x, &mut y);
            for (i, yi) in y.iter().enumerate() {
                w[(i, m)] = *yi;
            }
            m += 1;
        }
        let full = m >= m_max;
        if m >= next_check.min(ns) || full {
            next_check = m + (m / 4).max(BLOCK).next_multiple_of(BLOCK);
            checks += 1;
            let h = v.subcols(0, m).transpose() * w.subcols(0, m);
            let values = ambkit_lti::eigen::eigenvalues(&h)?;
            let prefix = wanted_prefix(&values, shift, keep, min_magnitude);
            let tol = if full { RITZ_TOL_FULL } else { RITZ_TOL };
            if (!previous.is_empty() && settled(&prefix, &previous, tol)) || full {
                let seeds: Vec<Complex64> = prefix
                    .iter()
                    .map(|t| Complex64::new(shift, 0.0) + t.inv())
                    .filter(|l| l.im >= 0.0)
                    .collect();
                if let Some(pairs) = polish_all(sp, kl, ku, &seeds, &mut seed) {
                    return Ok(pairs);
                }
            }
            if full {
                return Err(RotorError::NoConvergence {
                    algorithm: "shift-invert block Krylov with Newton polish",
                    iterations: checks,
                    detail: format!("subspace of {m} vectors; use EigenMethod::Dense"),
                });
            }
            previous = prefix;
        }
        block = w.subcols(m - cols, cols).to_owned();
    }
}

/// Polishes every seed; `None` if one fails to converge, jumps away from its seed, or
/// two distinct seeds land on the same eigenvalue (a Ritz value not yet resolved).
fn polish_all(
    sp: &SparseMatrices,
    kl: usize,
    ku: usize,
    seeds: &[Complex64],
    rng: &mut u64,
) -> Option<Pairs> {
    let mut out: Pairs = Vec::with_capacity(seeds.len());
    for &s in seeds {
        let (l, v) = newton_polish(sp, kl, ku, s, None, NEWTON_JUMP, rng)?;
        for (k, (other, _)) in out.iter().enumerate() {
            let close = (l - other).norm() <= DUPLICATE * l.norm();
            let distinct_seeds = (s - seeds[k]).norm() > DISTINCT_SEEDS * s.norm();
            if close && distinct_seeds {
                return None;
            }
        }
        out.push((l, v));
    }
    Some(out)
}

/// Normwise backward error of the pair `(lambda, v)` of `Q(lambda) = K + lambda D +
/// lambda^2 M`: `|Q(lambda) v| / ((|K| + |lambda| |D| + |lambda|^2 |M|) |v|)`, infinity
/// norms.
fn backward_error(sp: &SparseMatrices, lambda: Complex64, v: &[Complex64]) -> f64 {
    let one = Complex64::new(1.0, 0.0);
    let mut r = vec![Complex64::new(0.0, 0.0); v.len()];
    sp.k.mul_add(v, one, &mut r);
    sp.d.mul_add(v, lambda, &mut r);
    sp.m.mul_add(v, lambda * lambda, &mut r);
    let inf = |x: &[Complex64]| x.iter().fold(0.0_f64, |a, z| a.max(z.norm()));
    let scale =
        sp.k.norm_inf() + lambda.norm() * sp.d.norm_inf() + lambda.norm_sqr() * sp.m.norm_inf();
    let denom = scale * inf(v);
    if denom > 0.0 {
        inf(&r) / denom
    } else {
        f64::INFINITY
    }
}

/// `u^H v`.
fn dot(u: &[Complex64], v: &[Complex64]) -> Complex64 {
    u.iter()
        .zip(v)
        .fold(Complex64::new(0.0, 0.0), |acc, (a, b)| acc + a.conj() * b)
}

/// Newton's method on `Q(lambda) v = 0` from an eigenvalue seed (see [`shift_invert`]):
/// the factorization of `Q(seed)` first gives the vector by [`INVERSE_STEPS`] steps of
/// inverse iteration `v <- Q(seed)^-1 Q'(seed) v` from `start` (or a pseudo-random
/// vector), then
/// Newton steps refactor at each new `lambda` until the step is at most
/// [`NEWTON_TOL`] `|lambda|` (or, below [`NEWTON_STALL`], stops shrinking: the rounding
/// level of a non-normal problem). `None` if it does not converge in [`NEWTON_STEPS`] or
/// moves farther than [`NEWTON_JUMP`] from the seed.
///
/// Cost: one complex banded LU, O(n b^2), per Newton step (usually 3), O(n b) per solve.
fn newton_polish(
    sp: &SparseMatrices,
    kl: usize,
    ku: usize,
    seed: Complex64,
    start: Option<&[Complex64]>,
    jump: f64,
    rng: &mut u64,
) -> Option<(Complex64, Vec<Complex64>)> {
    let n = sp.m.n();
    let zero = Complex64::new(0.0, 0.0);
    let one = Complex64::new(1.0, 0.0);
    let factor = |l: Complex64| {
        BandLu::<Complex64>::factor_combination(
            n,
            kl,
            ku,
            &[(&sp.k, one), (&sp.d, l), (&sp.m, l * l)],
            false,
            &String::new,
        )
    };
    let dq = |l: Complex64, v: &[Complex64], y: &mut Vec<Complex64>| {
        y.fill(zero);
        sp.d.mul_add(v, one, y);
        sp.m.mul_add(v, l * 2.0, y);
    };
    let mut v: Vec<Complex64> = match start {
        Some(s) if s.len() == n => s.to_vec(),
        _ => (0..n)
            .map(|_| Complex64::new(splitmix(rng), splitmix(rng)))
            .collect(),
    };
    let mut y = vec![zero; n];
    let mut lambda = seed;
    // an exactly zero pivot: the seed is an eigenvalue, inverse iteration uses a
    // slightly perturbed copy
    let lu = factor(seed)
        .or_else(|_| factor(seed * (1.0 + 1e-12)))
        .ok()?;
    let inverse_steps = if start.is_some() { 1 } else { INVERSE_STEPS };
    for _ in 0..inverse_steps {
        dq(lambda, &v, &mut y);
        lu.solve_in_place(&mut y);
        let norm = dot(&y, &y).re.sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        for (vi, &yi) in v.iter_mut().zip(&y) {
            *vi = yi / norm;
        }
    }
    let mut lu = Some(lu);
    let mut converged = false;
    let mut last = f64::INFINITY;
    for _ in 0..NEWTON_STEPS {
        let fac = match lu.take() {
            Some(f) => f,
            None => match factor(lambda) {
                Ok(f) => f,
                Err(_) => {
                    // Q(lambda) singular to working precision: lambda is an eigenvalue
                    converged = true;
                    break;
                }
            },
        };
        // u = v_k, so u^H v_k = |v_k|^2
        let uv = dot(&v, &v);
        dq(lambda, &v, &mut y);
        fac.solve_in_place(&mut y);
        let denom = dot(&v, &y);
        if denom.norm() == 0.0 || !denom.is_finite() {
            converged = true;
            break;
        }
        let step = uv / denom;
        let size = step.norm() / lambda.norm().max(f64::MIN_POSITIVE);
        lambda -= step;
        let norm = dot(&y, &y).re.sqrt();
        for (vi, &yi) in v.iter_mut().zip(&y) {
            *vi = yi / norm;
        }
        // converged: a step below NEWTON_QUAD leaves an error of order its square
        // (quadratic convergence), or the steps stagnate at the rounding level
        if size <= NEWTON_TOL || size <= NEWTON_QUAD || (size <= NEWTON_STALL && size > 0.5 * last)
        {
            converged = true;
            break;
        }
        // Steps that stop shrinking while the pair is an eigenpair to rounding (backward
        // error at the level of the matrices' norms): an ill-conditioned eigenvalue (the
        // slow gyroscopic precession of a pinned rotor, about 0.001 of the speed) whose
        // iterates wander within its attainable accuracy. A backward-stable solver can
        // do no better, so the pair is accepted.
        if size > 0.5 * last && backward_error(sp, lambda, &v) <= BACKWARD_TOL {
            converged = true;
            break;
        }
        last = size;
    }
    let ok = converged
        && lambda.is_finite()
        && (lambda - seed).norm() <= jump * seed.norm().max(f64::MIN_POSITIVE);
    ok.then_some((lambda, v))
}

/// The Ritz values `theta` by descending `|theta|` up to the one that completes `keep`
/// modes with `Im lambda >= 0` and `|lambda| > min_magnitude` (`lambda = s + 1/theta`),
/// plus one more for its conjugate.
fn wanted_prefix(
    values: &[Complex64],
    shift: f64,
    keep: usize,
    min_magnitude: f64,
) -> Vec<Complex64> {
    let mut t = values.to_vec();
    t.sort_by(|a, b| {
        b.norm()
            .partial_cmp(&a.norm())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let mut kept = 0;
    let mut len = t.len();
    for (k, th) in t.iter().enumerate() {
        let l = Complex64::new(shift, 0.0) + th.inv();
        if l.im >= 0.0 && l.norm() > min_magnitude {
            kept += 1;
            if kept == keep {
                len = (k + 2).min(t.len());
                break;
            }
        }
    }
    t.truncate(len);
    t
}

/// True if every value of `now` has a value of `before` within `tol` relative.
fn settled(now: &[Complex64], before: &[Complex64], tol: f64) -> bool {
    now.iter()
        .all(|t| before.iter().any(|b| (t - b).norm() <= tol * t.norm()))
}

fn make_mode(lambda: Complex64, q: &[Complex64], free: &[usize], ndof: usize) -> DampedMode {
    let wn = lambda.norm();
    let wd = lambda.im;
    let zeta = if wn > 0.0 { -lambda.re / wn } else { 0.0 };
    let log_dec = 2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt();
    let mut shape = vec![Complex64::new(0.0, 0.0); ndof];
    for (i, &g) in free.iter().enumerate() {
        shape[g] = q[i];
    }
    let nodes = ndof / 4;
    let mut big = Complex64::new(0.0, 0.0);
    for node in 0..nodes {
        for j in [X, Y] {
            if shape[4 * node + j].norm() > big.norm() {
                big = shape[4 * node + j];
            }
        }
    }
    if big.norm() > 0.0 {
        for s in &mut shape {
            *s /= big;
        }
    }
    let mut node_whirl = Vec::with_capacity(nodes);
    let (mut fwd, mut bwd) = (false, false);
    let largest = (0..nodes)
        .map(|node| shape[4 * node + X].norm_sqr() + shape[4 * node + Y].norm_sqr())
        .fold(0.0, f64::max);
    let floor = WHIRL_TOLERANCE * largest;
    for node in 0..nodes {
        let (x, y) = (shape[4 * node + X], shape[4 * node + Y]);
        let amp = x.norm_sqr() + y.norm_sqr();
        let area = 2.0 * (x * y.conj()).im;
        let kappa = if amp > 0.0 { area / amp } else { 0.0 };
        if area > floor {
            fwd = true;
        } else if area < -floor {
            bwd = true;
        }
        node_whirl.push(kappa);
    }
    let whirl = if wd <= 0.0 {
        Whirl::Planar
    } else {
        match (fwd, bwd) {
            (true, false) => Whirl::Forward,
            (false, true) => Whirl::Backward,
            (true, true) => Whirl::Mixed,
            (false, false) => Whirl::Planar,
        }
    };
    DampedMode {
        eigenvalue: lambda,
        wd,
        wn,
        damping_ratio: zeta,
        log_dec,
        whirl,
        node_whirl,
        shape,
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, reason = "tests")]
    use super::*;
    use crate::pinned_beam::{DIAMETER_MODELLED, PinnedBeam};

    /// The pinned beam's slow gyroscopic precession (about 0.00115 of the speed) is
    /// ill-conditioned: Newton's iterates wander by about 5e-5 (relative) while their
    /// backward error stays near 1e-16. Continuation from speed to speed must accept
    /// such a pair (it fell back to a full solve at every speed between 2700 and 7500
    /// rpm, 10 times slower: fuzz case e31e116c), and the continued value must agree
    /// with the full solve's to that accuracy.
    #[test]
    fn continuation_accepts_an_ill_conditioned_precession_at_rounding_level() {
        let rotor = PinnedBeam::new(DIAMETER_MODELLED, 0.005, 0.5)
            .rotor()
            .unwrap();
        let opts = DampedModeOptions {
            count: 8,
            method: EigenMethod::Dense,
            ..DampedModeOptions::default()
        };
        let (s0, s1) = (650.0, 668.0);
        let before = damped_modes(&rotor, s0, &opts).unwrap().modes;
        let seeds: Vec<Complex64> = before.iter().map(|m| m.eigenvalue).collect();
        let continued = continue_modes(&rotor, s1, &before, &seeds, 0.05, 0.9)
            .expect("every mode continues, the precession included");
        let full = damped_modes(&rotor, s1, &opts).unwrap().modes;
        let slowest = |modes: &[DampedMode]| {
            modes
                .iter()
                .map(|m| m.eigenvalue)
                .min_by(|a, b| a.norm().total_cmp(&b.norm()))
                .unwrap()
        };
        let (c, f) = (slowest(&continued), slowest(&full));
        // The precession, proportional to the speed.
        assert!((c.im / s1 - 0.00115).abs() < 1e-4, "{c}");
        assert!(
            (c - f).norm() <= 1e-3 * f.norm(),
            "continued {c} vs full {f}"
        );
        for (m, g) in continued.iter().zip(&full) {
            assert!(
                (m.eigenvalue - g.eigenvalue).norm() <= 1e-3 * g.eigenvalue.norm(),
                "{} vs {}",
                m.eigenvalue,
                g.eigenvalue
            );
        }
    }
}
