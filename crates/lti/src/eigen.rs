//! Eigenvalues, eigenvectors and the EIGS table of spec 8.9 and Table 8.3.
//!
//! Every routine balances first (spec 8.9 step 1, [`crate::balance`]), then runs
//! faer's real Hessenberg + multishift QR eigensolver. Balancing is an exact
//! diagonal similarity, so eigenvalues are unchanged and eigenvectors are mapped
//! back with the same scaling.

use faer::Mat;
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use num_complex::Complex64;

use crate::balance::balance;
use crate::error::{LtiError, Result};
use crate::stability::{Stability, StabilityTolerance, classify, overall};
use crate::state_space::check_finite;

/// The parallelism used for dense eigen decompositions.
///
/// Sequential: the workspace builds faer without its `rayon` feature, and on the
/// 2-core reference machine two threads gained little for n <= 800 (see the
/// benchmark notes in `benches/eig_dense.rs`).
const PAR: faer::Par = faer::Par::Seq;

/// The eigenvalues of a real square matrix, in the order the QR algorithm
/// delivers them; complex conjugate pairs are adjacent.
///
/// Balances first (spec 8.9 step 1). Errors on a non-square or non-finite matrix
/// and when the QR iteration fails to converge; never returns NaN.
///
/// Cost: about 10 n^3 flops.
pub fn eigenvalues(a: &Mat<f64>) -> Result<Vec<Complex64>> {
    let raw = real_evd(a, false)?;
    Ok(raw
        .re
        .iter()
        .zip(&raw.im)
        .map(|(&r, &i)| Complex64::new(r, i))
        .collect())
}

/// Eigenvalues and right eigenvectors of a real square matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct EigenDecomposition {
    /// Eigenvalues, conjugate pairs adjacent.
    pub values: Vec<Complex64>,
    /// Right eigenvectors as columns (`A v_k = lambda_k v_k`), each of unit 2-norm;
    /// the columns of a conjugate pair are conjugates of each other.
    pub vectors: Mat<Complex64>,
}

/// Eigenvalues and right eigenvectors, balanced first (spec 8.9 step 1).
///
/// Exactly repeated eigenvalues (identical x and y planes of a rotor) can make the
/// back-substituted eigenvectors inaccurate (residuals of 1e-2 seen with faer 0.24);
/// callers that need vectors should check `A v - lambda v`, as the modal frequency
/// response does before it trusts them.
///
/// For a defective or nearly defective matrix the eigenvectors are (nearly)
/// parallel and the matrix of them is ill conditioned; they still satisfy
/// `|A v - lambda v| <= tol |A| |v|` column by column.
///
/// Cost: about 25 n^3 flops (Hessenberg QR with Schur vectors, then back substitution).
pub fn eigen(a: &Mat<f64>) -> Result<EigenDecomposition> {
    let real = real_eigen(a)?;
    let n = real.re.len();
    let u = &real.vectors;
    let mut vectors = Mat::<Complex64>::zeros(n, n);
    let mut values = Vec::with_capacity(n);
    let mut j = 0;
    while j < n {
        if real.im[j] == 0.0 || j + 1 == n {
            values.push(Complex64::new(real.re[j], 0.0));
            for i in 0..n {
                vectors[(i, j)] = Complex64::new(u[(i, j)], 0.0);
            }
            j += 1;
        } else {
            values.push(Complex64::new(real.re[j], real.im[j]));
            values.push(Complex64::new(real.re[j], -real.im[j]));
            for i in 0..n {
                vectors[(i, j)] = Complex64::new(u[(i, j)], u[(i, j + 1)]);
                vectors[(i, j + 1)] = Complex64::new(u[(i, j)], -u[(i, j + 1)]);
            }
            j += 2;
        }
    }
    for j in 0..n {
        let norm = (0..n)
            .map(|i| vectors[(i, j)].norm_sqr())
            .sum::<f64>()
            .sqrt();
        if norm > 0.0 {
            for i in 0..n {
                vectors[(i, j)] /= norm;
            }
        }
    }
    Ok(EigenDecomposition { values, vectors })
}

/// A real eigen decomposition in LAPACK's real layout, for the nearly modal form of
/// spec 8.11.1: for a pair `re[j] +- i im[j]` (`im[j+1] = -im[j] != 0`)
/// columns `j, j+1` of `vectors` hold the real and imaginary part of the
/// eigenvector of `re[j] + i im[j]`; for a real eigenvalue `im[j] = 0`.
#[derive(Debug, Clone)]
pub(crate) struct RealEigen {
    pub(crate) re: Vec<f64>,
    pub(crate) im: Vec<f64>,
    pub(crate) vectors: Mat<f64>,
}

/// Balancing plus the real eigensolver, eigenvectors in the real layout.
pub(crate) fn real_eigen(a: &Mat<f64>) -> Result<RealEigen> {
    let (mut real, scale) = real_eigen_balanced(a)?;
    // A = D Ab D^-1, so an eigenvector of A is D times one of Ab.
    let n = scale.len();
    for j in 0..n {
        for (i, &d) in scale.iter().enumerate() {
            real.vectors[(i, j)] *= d;
        }
    }
    Ok(real)
}

/// Like [`real_eigen`], but the vectors are those of the balanced matrix
/// `D^-1 A D`, returned with `scale = diag(D)`: the basis the modal form is built in.
pub(crate) fn real_eigen_balanced(a: &Mat<f64>) -> Result<(RealEigen, Vec<f64>)> {
    let raw = real_evd(a, true)?;
    let n = raw.re.len();
    let vectors = raw.vectors.unwrap_or_else(|| Mat::zeros(n, n));
    Ok((
        RealEigen {
            re: raw.re,
            im: raw.im,
            vectors,
        },
        raw.scale,
    ))
}

/// One real eigenvalue row of an [`EigenTable`] (spec Table 8.3, "Real eigenvalues").
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RealMode {
    /// The eigenvalue `sigma`, 1/s: the mode evolves as `e^{sigma t}`.
    #[serde(rename = "exponent_per_s")]
    pub exponent: f64,
    /// `tau = -1/sigma`, s, so the mode evolves as `e^{-t/tau}`.
    ///
    /// Positive for a decaying (stable) mode; negative for a growing (unstable)
    /// one, where `|tau|` is the e-folding growth time; `None` (JSON `null`) for
    /// a marginal exponent (zero within the tolerance of
    /// [`crate::stability`]), whose time constant is infinite.
    #[serde(rename = "time_constant_s")]
    pub time_constant: Option<f64>,
    /// True when the mode is [`Stability::Stable`] (a marginal one is not).
    pub stable: bool,
    /// The verdict with the table's tolerance ([`EigenTable::tolerance`]).
    pub stability: Stability,
}

/// One complex-pair row of an [`EigenTable`] (spec Table 8.3, "Complex eigenvalues").
///
/// The pair `sigma +- j omega_d` is listed once, by its member with positive
/// imaginary part.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ComplexMode {
    /// Real part `sigma`, 1/s.
    #[serde(rename = "real_per_s")]
    pub real: f64,
    /// Imaginary part `omega_d > 0`, the damped natural frequency in rad/s.
    #[serde(rename = "imaginary_rad_per_s")]
    pub imaginary: f64,
    /// Logarithmic decrement `-2 pi sigma / omega_d` (positive when stable).
    pub log_dec: f64,
    /// Damped natural frequency `omega_d / (2 pi)`, Hz.
    #[serde(rename = "frequency_Hz")]
    pub frequency: f64,
    /// The same frequency in cycles per minute, `60 Hz`.
    #[serde(rename = "frequency_cpm")]
    pub cpm: f64,
    /// True when the pair is [`Stability::Stable`] (`sigma` below the tolerance
    /// of [`crate::stability`]; a marginal pair is not).
    pub stable: bool,
    /// The verdict with the table's tolerance ([`EigenTable::tolerance`]).
    pub stability: Stability,
}

/// The EIGS table of spec Table 8.3: the eigenvalues of a continuous-time `A`
/// split into real ones and complex pairs, with stability per entry and overall
/// (stable, marginal or unstable with the stated tolerance of [`crate::stability`]).
///
/// Row order: real eigenvalues by decreasing exponent (the least stable, or the
/// slowest decaying, first); complex pairs by increasing frequency (mode order),
/// ties by decreasing real part.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EigenTable {
    /// Real eigenvalues.
    pub real: Vec<RealMode>,
    /// Complex pairs, each listed once.
    pub complex: Vec<ComplexMode>,
    /// True when the verdicts are those of a discrete-time `A` (on `|z| - 1`,
    /// [`Self::discrete`]); false for continuous time (on the real part).
    pub discrete: bool,
    /// True when every eigenvalue is [`Stability::Stable`]: its real part is
    /// negative beyond the tolerance.
    pub stable: bool,
    /// The overall verdict ([`crate::stability::overall`]): unstable if any
    /// entry is, else marginal if any is, else stable.
    pub stability: Stability,
    /// The tolerances the verdicts used ([`crate::stability`]).
    pub tolerance: StabilityTolerance,
}

impl EigenTable {
    /// The table of the eigenvalues of `a` (balanced, as [`eigenvalues`]), the
    /// verdicts with the tolerance of [`StabilityTolerance::for_matrix`].
    ///
    /// Cost: that of [`eigenvalues`], about 10 n^3 flops.
    pub fn from_matrix(a: &Mat<f64>) -> Result<Self> {
        let values = eigenvalues(a)?;
        Self::with_tolerance(&values, &StabilityTolerance::for_matrix(a, &values))
    }

    /// [`Self::from_matrix`] for eigenvalues `values` of `a` already computed.
    pub fn from_matrix_eigenvalues(a: &Mat<f64>, values: &[Complex64]) -> Result<Self> {
        Self::with_tolerance(values, &StabilityTolerance::for_matrix(a, values))
    }

    /// The table of the eigenvalues `values` of a discrete-time `a`: the rows
    /// as for continuous time, the verdicts on `|z| - 1` with the tolerance of
    /// [`StabilityTolerance::discrete`] ([`crate::stability::classify_discrete`]).
    pub fn discrete(a: &Mat<f64>, values: &[Complex64]) -> Result<Self> {
        let tol = StabilityTolerance::discrete(Some(a), values);
        let verdicts = crate::stability::classify_discrete(values, &tol);
        Self::with_verdicts(values, &verdicts, &tol, true)
    }

    /// The table of a given set of eigenvalues of a real matrix, the verdicts
    /// with the tolerance scaled to their spectral radius
    /// ([`StabilityTolerance::for_eigenvalues`]); prefer
    /// [`Self::from_matrix`] or [`Self::with_tolerance`] when the matrix is at
    /// hand (its norm can exceed the spectral radius).
    ///
    /// An eigenvalue with a zero imaginary part is real; one with a positive
    /// imaginary part stands for its pair, and negative imaginary parts (the
    /// conjugates) are skipped. Errors on a non-finite value.
    pub fn from_eigenvalues(values: &[Complex64]) -> Result<Self> {
        Self::with_tolerance(values, &StabilityTolerance::for_eigenvalues(values))
    }

    /// The table of the eigenvalues `values` with the verdicts of
    /// [`crate::stability::classify`] at tolerance `tol`. Errors on a
    /// non-finite value.
    pub fn with_tolerance(values: &[Complex64], tol: &StabilityTolerance) -> Result<Self> {
        Self::with_verdicts(values, &classify(values, tol), tol, false)
    }

    fn with_verdicts(
        values: &[Complex64],
        verdicts: &[Stability],
        tol: &StabilityTolerance,
        discrete: bool,
    ) -> Result<Self> {
        let mut real = Vec::new();
        let mut complex = Vec::new();
        for (k, v) in values.iter().enumerate() {
            if !(v.re.is_finite() && v.im.is_finite()) {
                return Err(LtiError::NonFinite {
                    name: "eigenvalues",
                    row: k,
                    col: 0,
                    value: v.re + v.im,
                });
            }
            // A repeated real eigenvalue can come back as a "pair" whose imaginary
            // parts are rounding noise (|im| ~ eps |lambda|): list it as real.
            let noise = 1e3 * f64::EPSILON * v.norm();
            let stability = verdicts[k];
            if v.im.abs() <= noise {
                let sigma = v.re;
                let time_constant =
                    (sigma != 0.0 && stability != Stability::Marginal).then(|| -1.0 / sigma);
                real.push(RealMode {
                    exponent: sigma,
                    time_constant,
                    stable: stability.is_stable(),
                    stability,
                });
            } else if v.im > 0.0 {
                let (sigma, wd) = (v.re, v.im);
                let frequency = wd / (2.0 * std::f64::consts::PI);
                complex.push(ComplexMode {
                    real: sigma,
                    imaginary: wd,
                    log_dec: -2.0 * std::f64::consts::PI * sigma / wd,
                    frequency,
                    cpm: 60.0 * frequency,
                    stable: stability.is_stable(),
                    stability,
                });
            }
        }
        real.sort_by(|a, b| b.exponent.total_cmp(&a.exponent));
        complex.sort_by(|a, b| {
            a.imaginary
                .total_cmp(&b.imaginary)
                .then(b.real.total_cmp(&a.real))
        });
        let stability = overall(verdicts);
        Ok(Self {
            real,
            complex,
            discrete,
            stable: stability.is_stable(),
            stability,
            tolerance: *tol,
        })
    }
}

/// The outcome of [`real_evd`]: eigenvalues, and when requested the eigenvectors
/// of the *balanced* matrix `D^-1 A D` in the real layout, with `D = diag(scale)`.
struct RawEvd {
    re: Vec<f64>,
    im: Vec<f64>,
    vectors: Option<Mat<f64>>,
    scale: Vec<f64>,
}

/// Balancing plus faer's real eigensolver (Hessenberg reduction, multishift QR,
/// back substitution for the vectors).
fn real_evd(a: &Mat<f64>, vectors: bool) -> Result<RawEvd> {
    let n = crate::linalg::check_square("A", a, "square")?;
    check_finite("A", a)?;
    if n == 0 {
        return Ok(RawEvd {
            re: Vec::new(),
            im: Vec::new(),
            vectors: vectors.then(|| Mat::zeros(0, 0)),
            scale: Vec::new(),
        });
    }
    let want = if vectors {
        ComputeEigenvectors::Yes
    } else {
        ComputeEigenvectors::No
    };
    let scratch =
        evd::evd_scratch::<f64>(n, ComputeEigenvectors::No, want, PAR, evd_params(vectors));
    // The balanced copy, the Schur vectors when wanted, and faer's workspace.
    let matrices = if vectors { 2 } else { 1 };
    crate::memory::check_memory(
        format!("the eigenvalues of a {n} x {n} matrix"),
        crate::memory::dense_bytes(n, n)
            .saturating_mul(matrices)
            .saturating_add(scratch.size_bytes() as u64),
    )?;
    let bal = balance(a);
    let mut s_re = Diag::<f64>::zeros(n);
    let mut s_im = Diag::<f64>::zeros(n);
    let mut u = if vectors {
        Mat::<f64>::zeros(n, n)
    } else {
        Mat::<f64>::zeros(0, 0)
    };
    let mut mem = MemBuffer::try_new(scratch).map_err(|_| LtiError::TooLarge {
        what: format!("the eigensolver workspace for a {n} x {n} matrix"),
        bytes: scratch.size_bytes() as u64,
        limit: crate::memory::memory_limit(),
    })?;
    evd::evd_real(
        bal.balanced.as_ref(),
        s_re.as_mut(),
        s_im.as_mut(),
        None,
        if vectors { Some(u.as_mut()) } else { None },
        PAR,
        MemStack::new(&mut mem),
        evd_params(vectors),
    )
    .map_err(|_| no_convergence_n(n))?;
    let re: Vec<f64> = (0..n).map(|i| s_re[i]).collect();
    let im: Vec<f64> = (0..n).map(|i| s_im[i]).collect();
    // faer does not report QR non-convergence; unconverged values come back non-finite.
    if re.iter().chain(&im).any(|x| !x.is_finite()) {
        return Err(no_convergence_n(n));
    }
    if vectors && (0..n).any(|j| (0..n).any(|i| !u[(i, j)].is_finite())) {
        return Err(no_convergence_n(n));
    }
    Ok(RawEvd {
        re,
        im,
        vectors: vectors.then_some(u),
        scale: bal.scale,
    })
}

/// Shifts per multishift QR sweep for eigenvalues without vectors.
///
/// faer's defaults below 150 and from 3000 on; in between fewer shifts than its
/// defaults (32 / 64). Measured on the 2-core AVX-512 reference machine on the
/// peer-benchmark matrices (best of 15, eigenvalues only): n = 200 went from
/// 13.6 ms (defaults) to 9.9 ms with 8 shifts, n = 400 from 47 ms to 42 ms with
/// 12, n = 800 from 235 ms to 229 ms with 24.
extern "C" fn values_only_shift_count(n: usize, _active: usize) -> usize {
    match n {
        0..30 => 2,
        30..60 => 4,
        60..150 => 12,
        150..300 => 8,
        300..590 => 12,
        590..3000 => 24,
        3000..6000 => 128,
        _ => 256,
    }
}

/// Aggressive-early-deflation window matching [`values_only_shift_count`].
extern "C" fn values_only_deflation_window(n: usize, _active: usize) -> usize {
    match n {
        0..30 => 2,
        30..60 => 4,
        60..150 => 10,
        150..300 => 10,
        300..590 => 18,
        590..3000 => 36,
        3000..6000 => 192,
        _ => 384,
    }
}

/// Shifts per sweep with eigenvectors: 24 instead of faer's 32 for
/// 300 <= n < 590 (n = 400 with vectors, 32 shifts and a 64 window: 73.8 ms; 24 and 36: 68.6 ms).
extern "C" fn vectors_shift_count(n: usize, active: usize) -> usize {
    match n {
        300..590 => 24,
        _ => faer_default_shift_count(n, active),
    }
}

/// Deflation window matching [`vectors_shift_count`].
extern "C" fn vectors_deflation_window(n: usize, active: usize) -> usize {
    match n {
        300..590 => 36,
        _ => faer_default_deflation_window(n, active),
    }
}

/// faer 0.24's own shift-count rule (its function is private).
extern "C" fn faer_default_shift_count(n: usize, _active: usize) -> usize {
    match n {
        0..30 => 2,
        30..60 => 4,
        60..150 => 12,
        150..590 => 32,
        590..3000 => 64,
        3000..6000 => 128,
        _ => 256,
    }
}

/// faer 0.24's own deflation-window rule.
extern "C" fn faer_default_deflation_window(n: usize, _active: usize) -> usize {
    match n {
        0..30 => 2,
        30..60 => 4,
        60..150 => 10,
        150..590 => (n as f64 / (n as f64).log2()) as usize,
        590..3000 => 96,
        3000..6000 => 192,
        _ => 384,
    }
}

fn evd_params(vectors: bool) -> faer::Spec<evd::EvdParams, f64> {
    let mut params: faer::Spec<evd::EvdParams, f64> = Default::default();
    if vectors {
        params.config.schur.recommended_shift_count = vectors_shift_count;
        params.config.schur.recommended_deflation_window = vectors_deflation_window;
    } else {
        params.config.schur.recommended_shift_count = values_only_shift_count;
        params.config.schur.recommended_deflation_window = values_only_deflation_window;
        // Small aggressive-early-deflation windows are faster unblocked below 150
        // (faer's default switch is at 75).
        params.config.schur.blocking_threshold = 150;
    }
    params
}

fn no_convergence_n(n: usize) -> LtiError {
    // faer's QR iteration budget is 30 sweeps per active row, at least 300.
    LtiError::NoConvergence {
        algorithm: "Hessenberg QR eigenvalue iteration",
        iterations: 30 * n.max(10),
    }
}
