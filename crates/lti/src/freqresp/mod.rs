//! Frequency response `H(jw) = C (jw I - A)^-1 B + D` of MIMO systems at many frequencies.
//!
//! Three methods:
//! - [`FrequencyMethod::Direct`]: one complex LU per frequency, O(n^3) each. The reference.
//! - [`FrequencyMethod::Hessenberg`]: one orthogonal Hessenberg reduction, then an
//!   O(n^2) solve per frequency and input.
//! - [`FrequencyMethod::Modal`]: the real block-diagonal ("nearly modal") form of
//!   spec 8.11.1, then O(n) per frequency and channel. Clusters of (nearly) equal
//!   eigenvalues, such as the exactly repeated ones of identical x and y planes, stay
//!   one small block of real dimension r each, solved densely per point (O(r^3)).
//!
//! [`FrequencyMethod::Auto`] picks the modal form when the eigenvector basis is well
//! conditioned (1-norm condition estimate of the column-normalized eigenvector
//! matrix at most [`MODAL_CONDITION_LIMIT`]) and accurate (every eigenvector and
//! cluster basis has an estimated error `residual / gap` of at most 1e-9), every
//! cluster block is a multiple of the identity (exactly repeated, semisimple
//! eigenvalues: otherwise the form is not diagonal, or is defective) and no pole
//! lies within [`NEAR_POLE_LIMIT`] (relative) of a requested point; Hessenberg
//! otherwise. Forcing [`FrequencyMethod::Modal`] evaluates the block form anyway.
//!
//! Costs for n states, m inputs, p outputs and N points (flops, leading terms):
//!
//! | method     | once                         | per point                            |
//! |------------|------------------------------|--------------------------------------|
//! | Direct     | -                            | 8/3 n^3 (complex LU) + n^2 m         |
//! | Hessenberg | 10/3 n^3                     | 4 (1 + min(p, m)) n^2                |
//! | Modal      | ~27 n^3 (eigenvectors, residuals) + LU | 8 n p m (+ O(r^3 + r^2 m + p r m) per cluster) |
//!
//! The grids to evaluate on: [`frequency_grid`] (a log grid plus points around
//! every lightly damped pole, so resonant peaks are resolved) and
//! [`refine_grid`] (the same refinement of any ascending grid).
//!
//! All methods run single-threaded: the per-point work is too small to split
//! profitably on two cores, and faer's parallelism is off in this workspace.

mod cluster;
mod direct;
mod grid;
mod hessenberg;
mod modal;

use num_complex::Complex64;

use crate::error::{LtiError, Result};
use crate::state_space::{StateSpace, Timebase};

pub use direct::evaluate;
pub use grid::{
    ANGLE_STEP, REFINED_HALF_WIDTHS, RESONANCE_DAMPING_LIMIT, continuous_poles, frequency_grid,
    refine_grid, system_frequency_grid,
};

/// The largest condition estimate of the eigenvector matrix for which
/// [`FrequencyMethod::Auto`] uses the modal form.
///
/// The modal sum loses about `condition * eps` relative accuracy, so 1e6 keeps it
/// near 1e-10, well inside the 1e-9 agreement the tests demand of every method;
/// beyond it the backward-stable Hessenberg method is used.
pub const MODAL_CONDITION_LIMIT: f64 = 1e6;

/// [`FrequencyMethod::Auto`] avoids the modal form when some pole is closer than
/// this to a requested point, relative to `max |lambda| + |s|`: such a point is
/// (nearly) singular, and the Hessenberg method then reports it as an error.
pub const NEAR_POLE_LIMIT: f64 = 1e-10;

/// How to compute a frequency response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrequencyMethod {
    /// Modal when the eigenvectors are well conditioned, Hessenberg otherwise.
    #[default]
    Auto,
    /// A complex LU factorization per frequency.
    Direct,
    /// Hessenberg reduction once, O(n^2) per frequency.
    Hessenberg,
    /// Real block-diagonal modal form (spec 8.11.1), O(n) per frequency.
    Modal,
}

/// Options of [`frequency_response`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FrequencyOptions {
    /// The method (default [`FrequencyMethod::Auto`]).
    pub method: FrequencyMethod,
}

/// A sampled MIMO frequency response.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyResponse {
    /// Angular frequencies, rad/s.
    pub omega: Vec<f64>,
    /// Number of outputs p.
    pub outputs: usize,
    /// Number of inputs m.
    pub inputs: usize,
    /// `H[k][i][j]` stored flat at `k * p * m + i * m + j` (frequency, output, input).
    pub values: Vec<Complex64>,
    /// The method actually used (never `Auto`).
    pub method: FrequencyMethod,
}

impl FrequencyResponse {
    /// `H(j omega_k)` from input `input` to output `output`.
    pub fn at(&self, k: usize, output: usize, input: usize) -> Complex64 {
        self.values[k * self.outputs * self.inputs + output * self.inputs + input]
    }

    /// The response of one channel over all frequencies.
    pub fn channel(&self, output: usize, input: usize) -> Vec<Complex64> {
        (0..self.omega.len())
            .map(|k| self.at(k, output, input))
            .collect()
    }
}

/// Computes `H(j w)` at every `omega` (rad/s) of a continuous-time system, or
/// `H(e^{j w Ts})` of a discrete-time one.
///
/// Errors on a non-finite or negative frequency, or when `jwI - A` is singular at
/// one of the requested frequencies (a pole on the imaginary axis, or on the unit
/// circle in discrete time); never returns inf or NaN. The costs of the methods
/// are in the [module documentation](self).
pub fn frequency_response(
    sys: &StateSpace,
    omega: &[f64],
    options: &FrequencyOptions,
) -> Result<FrequencyResponse> {
    for &w in omega {
        if !w.is_finite() || w < 0.0 {
            return Err(LtiError::OutOfRange {
                name: "frequency",
                value: w,
                valid: "finite and >= 0 rad/s".into(),
            });
        }
    }
    let points: Vec<Complex64> = omega.iter().map(|&w| point(sys.timebase(), w)).collect();
    let (method, values) = match options.method {
        FrequencyMethod::Direct => (FrequencyMethod::Direct, direct::response(sys, &points)?),
        FrequencyMethod::Hessenberg => (
            FrequencyMethod::Hessenberg,
            hessenberg::HessenbergForm::new(sys)?.response(&points)?,
        ),
        FrequencyMethod::Modal => (
            FrequencyMethod::Modal,
            modal::ModalForm::new(sys)?.response(&points, 0.0)?,
        ),
        FrequencyMethod::Auto => {
            let modal = modal::ModalForm::new(sys)
                .ok()
                .filter(|form| form.condition <= MODAL_CONDITION_LIMIT)
                .and_then(|form| form.response(&points, NEAR_POLE_LIMIT).ok());
            match modal {
                Some(values) => (FrequencyMethod::Modal, values),
                // A defective or ill-conditioned eigenbasis, a pole (nearly) on a
                // point, or a failed eigensolve: Hessenberg needs no eigenvectors
                // and reports a truly singular point as an error.
                None => (
                    FrequencyMethod::Hessenberg,
                    hessenberg::HessenbergForm::new(sys)?.response(&points)?,
                ),
            }
        }
    };
    // Finite matrices can still overflow (an entry near 1e308 times a gain): an error
    // naming the frequency and the channel, never an inf or NaN value.
    if let Some(at) = values
        .iter()
        .position(|v| !(v.re.is_finite() && v.im.is_finite()))
    {
        let (outputs, inputs) = (sys.outputs(), sys.inputs());
        let (k, channel) = (at / (outputs * inputs), at % (outputs * inputs));
        return Err(LtiError::Invalid(format!(
            "the frequency response from input {} to output {} at {:e} rad/s overflows \
             the floating-point range: the model's coefficients span too many orders of \
             magnitude (rescale the model)",
            channel % inputs + 1,
            channel / inputs + 1,
            omega[k]
        )));
    }
    Ok(FrequencyResponse {
        omega: omega.to_vec(),
        outputs: sys.outputs(),
        inputs: sys.inputs(),
        values,
        method,
    })
}

/// The point of the complex plane where the transfer function is evaluated for
/// angular frequency `w`: `jw`, or `e^{jw Ts}` in discrete time.
pub fn point(timebase: Timebase, w: f64) -> Complex64 {
    match timebase {
        Timebase::Continuous => Complex64::new(0.0, w),
        Timebase::Discrete { sample_time } => Complex64::from_polar(1.0, w * sample_time),
    }
}
