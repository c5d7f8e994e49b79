//! Damped gyroscopic modes at a spin speed (spec 8.1.2), with ROSS's definitions.
//!
//! `M q'' + (C + Omega G) q' + K q = 0` in first-order form `x' = A x`,
//! `A = [[0, I], [-M^-1 K, -M^-1 (C + Omega G)]]`. For an eigenvalue `lambda`:
//! `wd = Im lambda`, `wn = |lambda|`, `zeta = -Re lambda / |lambda|`,
//! `log_dec = 2 pi zeta / sqrt(1 - zeta^2)`.

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use num_complex::Complex64;

use crate::banded::{BandLu, Csr, bandwidth};
use crate::element::{X, Y};
use crate::error::{Result, RotorError};
use crate::rotor::{Rotor, RotorMatrices};

/// How the eigenproblem is solved.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum EigenMethod {
    /// Shift-invert when the state space is large (more than 200 states), dense otherwise.
    Auto,
    /// All eigenvalues of the dense state matrix (balanced QR, `ambkit_lti::eigen`).
    /// Cost about 25 (2n)^3 flops for n free DOFs.
    Dense,
    /// The eigenvalues nearest `shift` (rad/s, real) by block shift-invert Krylov
    /// iteration with banded LU of `K + s D + s^2 M`; cost O(n b^2) to factor plus
    /// O(n m^2) for a subspace of m vectors (m about 4-8 x the modes wanted).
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Whirl {
    /// Every node whirls with the spin.
    Forward,
    /// Every node whirls against the spin.
    Backward,
    /// Some nodes forward, some backward.
    Mixed,
    /// No node has an elliptic orbit (straight-line orbits only, or a real eigenvalue).
    Planar,
}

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
    /// +1 circular forward, -1 circular backward, 0 a line (or no motion).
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
/// Errors: `count` 0; a mass matrix that is not positive definite; the shift is an
/// eigenvalue; the eigensolver does not converge.
pub fn damped_modes(rotor: &Rotor, speed: f64, options: &DampedModeOptions) -> Result<DampedModes> {
    damped_modes_of(&rotor.matrices(speed), options)
}

/// [`damped_modes`] for matrices already assembled (e.g. with AMB terms added).
pub fn damped_modes_of(
    matrices: &RotorMatrices,
    options: &DampedModeOptions,
) -> Result<DampedModes> {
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
    let n = matrices.m.nrows();
    let method = match options.method {
        EigenMethod::Auto if 2 * n > 200 => EigenMethod::ShiftInvert { shift: 1.0 },
        EigenMethod::Auto => EigenMethod::Dense,
        m => m,
    };
    let pairs = match method {
        EigenMethod::ShiftInvert { shift } => {
            if !shift.is_finite() {
                return Err(RotorError::InvalidOption {
                    option: "shift",
                    value: shift,
                    valid: "finite".into(),
                });
            }
            // Room for the conjugates and a margin of two pairs (dropped rigid modes,
            // pairs split at the boundary).
            let want = (2 * options.count + 4).min(2 * n);
            shift_invert(matrices, shift, want)?
        }
        _ => dense(matrices)?,
    };
    let mut modes: Vec<DampedMode> = pairs
        .into_iter()
        .filter(|(l, _)| l.im >= 0.0 && l.norm() > options.min_magnitude)
        .map(|(l, v)| make_mode(l, &v, matrices))
        .collect();
    modes.sort_by(|a, b| {
        let ka = (a.wd <= 0.0, if a.wd > 0.0 { a.wd } else { a.wn }, a.wn);
        let kb = (b.wd <= 0.0, if b.wd > 0.0 { b.wd } else { b.wn }, b.wn);
        ka.partial_cmp(&kb).unwrap_or(std::cmp::Ordering::Equal)
    });
    modes.truncate(options.count);
    Ok(DampedModes {
        speed: matrices.speed,
        modes,
    })
}

type Pairs = Vec<(Complex64, Vec<Complex64>)>;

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
/// Relative residual `|Op y - theta y| / |theta|` at which a Ritz pair is accepted.
const TOL: f64 = 1e-11;

/// Block shift-invert Krylov (block Arnoldi with full reorthogonalization and an
/// explicit Rayleigh-Ritz projection) for the `want` eigenvalues nearest `shift`.
fn shift_invert(mat: &RotorMatrices, shift: f64, want: usize) -> Result<Pairs> {
    let n = mat.m.nrows();
    let ns = 2 * n;
    let d = mat.velocity_matrix();
    // Q(s) = K + s D + s^2 M
    let q = Mat::from_fn(n, n, |i, j| {
        mat.k[(i, j)] + shift * d[(i, j)] + shift * shift * mat.m[(i, j)]
    });
    let (kl, ku) = bandwidth(&q);
    let lu = BandLu::factor(
        &q,
        kl,
        ku,
        &format!("K + s D + s^2 M at the shift s = {shift}"),
    )?;
    let m_csr = Csr::from_dense(&mat.m);
    let d_csr = Csr::from_dense(&d);
    // (A - s I)^-1 [b1; b2] = [q; b1 + s q], q = -Q^-1 (M b2 + (D + s M) b1)
    let apply = |x: &[f64], out: &mut [f64]| {
        let (b1, b2) = x.split_at(n);
        let mut r = vec![0.0; n];
        m_csr.mul_add(b2, 1.0, &mut r);
        d_csr.mul_add(b1, 1.0, &mut r);
        m_csr.mul_add(b1, shift, &mut r);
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
    let mut next_check = 2 * want;
    loop {
        // orthonormalize the new block against V[:, :m] and itself, refilling deflated columns
        let cols = block.ncols().min(m_max - m);
        for c in 0..cols {
            let mut col = block.subcols(c, 1).to_owned();
            let mut tries = 0;
            loop {
                let before = col.norm_l2();
                for _ in 0..2 {
                    if m > 0 {
                        let vm = v.subcols(0, m);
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
            }
            let x: Vec<f64> = (0..ns).map(|i| v[(i, m)]).collect();
            let mut y = vec![0.0; ns];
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
            if let Some(pairs) = rayleigh_ritz(&v, &w, m, want, n, full)? {
                return Ok(pairs
                    .into_iter()
                    .map(|(t, y)| (Complex64::new(shift, 0.0) + t.inv(), y))
                    .collect());
            }
            if full {
                return Err(RotorError::NoConvergence {
                    algorithm: "shift-invert block Krylov",
                    iterations: checks,
                    detail: format!("subspace of {m} vectors; use EigenMethod::Dense"),
                });
            }
        }
        block = w.subcols(m - cols, cols).to_owned();
    }
}

/// Ritz pairs `(theta, displacement part of V y)` of the `want` largest `|theta|`, or
/// `None` if one has not converged (unless `accept`).
fn rayleigh_ritz(
    v: &Mat<f64>,
    w: &Mat<f64>,
    m: usize,
    want: usize,
    n: usize,
    accept: bool,
) -> Result<Option<Pairs>> {
    let vm = v.subcols(0, m);
    let wm = w.subcols(0, m);
    let h = vm.transpose() * wm;
    let evd = ambkit_lti::eigen::eigen(&h)?;
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| {
        evd.values[b]
            .norm()
            .partial_cmp(&evd.values[a].norm())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let take = want.min(m);
    let yr = Mat::from_fn(m, take, |i, k| evd.vectors[(i, order[k])].re);
    let yi = Mat::from_fn(m, take, |i, k| evd.vectors[(i, order[k])].im);
    let (vr, vi) = (vm * &yr, vm * &yi);
    let (wr, wi) = (wm * &yr, wm * &yi);
    let mut out = Vec::with_capacity(take);
    for k in 0..take {
        let t = evd.values[order[k]];
        let mut res = 0.0;
        for i in 0..v.nrows() {
            let x = Complex64::new(vr[(i, k)], vi[(i, k)]);
            let r = Complex64::new(wr[(i, k)], wi[(i, k)]) - t * x;
            res += r.norm_sqr();
        }
        if res.sqrt() > TOL * t.norm() && !accept {
            return Ok(None);
        }
        out.push((
            t,
            (0..n)
                .map(|i| Complex64::new(vr[(i, k)], vi[(i, k)]))
                .collect(),
        ));
    }
    Ok(Some(out))
}

fn make_mode(lambda: Complex64, q: &[Complex64], mat: &RotorMatrices) -> DampedMode {
    let wn = lambda.norm();
    let wd = lambda.im;
    let zeta = if wn > 0.0 { -lambda.re / wn } else { 0.0 };
    let log_dec = 2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt();
    let mut shape = vec![Complex64::new(0.0, 0.0); mat.ndof];
    for (i, &g) in mat.free.iter().enumerate() {
        shape[g] = q[i];
    }
    let nodes = mat.ndof / 4;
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
    for node in 0..nodes {
        let (x, y) = (shape[4 * node + X], shape[4 * node + Y]);
        let amp = x.norm_sqr() + y.norm_sqr();
        let kappa = if amp > 0.0 {
            2.0 * (x * y.conj()).im / amp
        } else {
            0.0
        };
        if kappa > 0.0 {
            fwd = true;
        } else if kappa < 0.0 {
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
