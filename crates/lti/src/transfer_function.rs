//! SISO transfer functions `G(s) = num(s) / den(s)`.
//!
//! Construction from coefficients or from zeros, poles and gain; evaluation, poles,
//! zeros and DC gain; block algebra by polynomial arithmetic ([`TransferFunction::series`],
//! [`TransferFunction::parallel`], [`TransferFunction::feedback`]); and conversion to
//! and from [`StateSpace`] (controllable canonical form of spec 8.2.1).

use faer::Mat;
use num_complex::Complex64;

use crate::error::{LtiError, Result};
use crate::interconnect::{FeedbackSign, common_timebase};
use crate::names::SignalNames;
use crate::polynomial::{Polynomial, characteristic_polynomial};
use crate::state_space::{StateSpace, Timebase, check_finite_slice};

/// A single-input single-output transfer function.
///
/// Numerator and denominator are [`Polynomial`]s, highest power first. The
/// constructor rejects empty or all-zero polynomials and non-finite coefficients.
/// No operation cancels common factors of numerator and denominator.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferFunction {
    num: Polynomial,
    den: Polynomial,
    timebase: Timebase,
}

impl TransferFunction {
    /// A continuous-time transfer function from coefficients, highest power first.
    pub fn new(numerator: Vec<f64>, denominator: Vec<f64>) -> Result<Self> {
        Self::with_timebase(numerator, denominator, Timebase::Continuous)
    }

    /// A transfer function on the given timebase.
    pub fn with_timebase(
        numerator: Vec<f64>,
        denominator: Vec<f64>,
        timebase: Timebase,
    ) -> Result<Self> {
        check_finite_slice("numerator", &numerator)?;
        check_finite_slice("denominator", &denominator)?;
        let num = Polynomial::new(numerator);
        let den = Polynomial::new(denominator);
        if num.coeffs().is_empty() {
            return Err(LtiError::EmptyPolynomial { name: "numerator" });
        }
        if den.is_zero() {
            return Err(LtiError::EmptyPolynomial {
                name: "denominator",
            });
        }
        Ok(Self {
            num: num.trimmed(),
            den: den.trimmed(),
            timebase,
        })
    }

    /// A transfer function from numerator and denominator polynomials.
    pub fn from_polynomials(
        numerator: Polynomial,
        denominator: Polynomial,
        timebase: Timebase,
    ) -> Result<Self> {
        Self::with_timebase(
            numerator.coeffs().to_vec(),
            denominator.coeffs().to_vec(),
            timebase,
        )
    }

    /// The continuous-time `G(s) = gain * prod (s - z_i) / prod (s - p_i)`.
    ///
    /// Zeros and poles must each be closed under complex conjugation (see
    /// [`Polynomial::from_roots`]) so the coefficients are real.
    pub fn from_zeros_poles_gain(
        zeros: &[Complex64],
        poles: &[Complex64],
        gain: f64,
    ) -> Result<Self> {
        if !gain.is_finite() {
            return Err(LtiError::NonFinite {
                name: "gain",
                row: 0,
                col: 0,
                value: gain,
            });
        }
        let num = Polynomial::from_roots(zeros)?.scale(gain);
        let den = Polynomial::from_roots(poles)?;
        Self::from_polynomials(num, den, Timebase::Continuous)
    }

    /// Numerator polynomial (leading zeros removed).
    pub fn numerator(&self) -> &Polynomial {
        &self.num
    }

    /// Denominator polynomial (leading zeros removed).
    pub fn denominator(&self) -> &Polynomial {
        &self.den
    }

    /// Continuous or discrete.
    pub fn timebase(&self) -> Timebase {
        self.timebase
    }

    /// The same transfer function with a monic denominator (leading coefficient 1).
    pub fn normalized(&self) -> Self {
        let lead = self.den.leading_coefficient();
        Self {
            num: self.num.scale(1.0 / lead),
            den: self.den.scale(1.0 / lead),
            timebase: self.timebase,
        }
    }

    /// `G(s) = num(s) / den(s)` at a complex point (use `s = e^{j w Ts}` for a discrete system).
    ///
    /// Errors when `s` is a pole (the denominator evaluates to exactly zero) or the
    /// quotient overflows.
    pub fn eval(&self, s: Complex64) -> Result<Complex64> {
        let d = self.den.eval(s);
        if d.norm() == 0.0 {
            return Err(LtiError::Singular {
                what: format!("denominator at s = {s} (a pole)"),
                rcond: 0.0,
            });
        }
        let g = self.num.eval(s) / d;
        if !(g.re.is_finite() && g.im.is_finite()) {
            return Err(LtiError::Singular {
                what: format!("denominator at s = {s} (next to a pole)"),
                rcond: 0.0,
            });
        }
        Ok(g)
    }

    /// Poles: roots of the denominator (see [`Polynomial::roots`]). Cost: O(n^3).
    pub fn poles(&self) -> Result<Vec<Complex64>> {
        self.den.roots()
    }

    /// Finite zeros: roots of the numerator. `G = 0` is reported as having no zeros.
    pub fn zeros(&self) -> Result<Vec<Complex64>> {
        if self.num.is_zero() {
            return Ok(Vec::new());
        }
        self.num.roots()
    }

    /// True when the numerator degree does not exceed the denominator degree.
    pub fn is_proper(&self) -> bool {
        self.num.degree() <= self.den.degree()
    }

    /// True when the numerator degree is below the denominator degree (or `G = 0`),
    /// the case `m <= n - 1` of spec 8.2.
    pub fn is_strictly_proper(&self) -> bool {
        self.num.is_zero() || self.num.degree() < self.den.degree()
    }

    /// The steady-state gain: `G(0)` in continuous time, `G(1)` in discrete time.
    ///
    /// Errors when there is a pole at that point (an integrator has no finite DC gain).
    pub fn dc_gain(&self) -> Result<f64> {
        let point = match self.timebase {
            Timebase::Continuous => 0.0,
            Timebase::Discrete { .. } => 1.0,
        };
        let d = self.den.eval_real(point);
        if d == 0.0 {
            return Err(LtiError::Singular {
                what: format!("denominator at {point} (a pole at DC, so the DC gain is infinite)"),
                rcond: 0.0,
            });
        }
        Ok(self.num.eval_real(point) / d)
    }

    /// `other * self`: the signal passes through `self` first, then `other`.
    ///
    /// Errors on different timebases.
    pub fn series(&self, other: &TransferFunction) -> Result<Self> {
        let timebase = common_timebase(self.timebase, other.timebase)?;
        Self::from_polynomials(&self.num * &other.num, &self.den * &other.den, timebase)
    }

    /// `self + other` (both driven by the same input, outputs summed).
    ///
    /// Errors on different timebases.
    pub fn parallel(&self, other: &TransferFunction) -> Result<Self> {
        let timebase = common_timebase(self.timebase, other.timebase)?;
        let num = &(&self.num * &other.den) + &(&other.num * &self.den);
        Self::from_polynomials(num, &self.den * &other.den, timebase)
    }

    /// The closed loop `G / (1 + G H)` (negative) or `G / (1 - G H)` (positive), with
    /// `self = G` in the forward path and `feedback = H` in the return path.
    ///
    /// Errors on different timebases or when `1 -+ G H` is identically zero.
    pub fn feedback(&self, feedback: &TransferFunction, sign: FeedbackSign) -> Result<Self> {
        let timebase = common_timebase(self.timebase, feedback.timebase)?;
        let num = &self.num * &feedback.den;
        let open = &self.num * &feedback.num;
        let dd = &self.den * &feedback.den;
        let den = match sign {
            FeedbackSign::Negative => &dd + &open,
            FeedbackSign::Positive => &dd - &open,
        };
        if den.is_zero() {
            return Err(LtiError::Singular {
                what: "1 -+ G H (the closed loop has no denominator)".into(),
                rcond: 0.0,
            });
        }
        Self::from_polynomials(num, den, timebase)
    }

    /// Realization in controllable canonical form (spec 8.2.1).
    ///
    /// With the denominator normalized to `beta_n = 1` (numerator and denominator both
    /// divided by `beta_n`), the states are `x_1 = x, x_2 = x', ..., x_n = x^(n-1)`:
    /// `A` has ones on the superdiagonal and `-beta_i / beta_n` in its last row,
    /// `B = [0 ... 0 1]^T` and `C = [alpha_0 ... alpha_(n-1)] / beta_n`. (Spec 8.2.1
    /// prints `B = [0 ... 1]^T` with unnormalized `alpha_i`, which is right only for
    /// `beta_n = 1`; dividing first keeps its `A` and `B` and makes the realization exact.)
    /// A proper but not strictly proper `G` (`m = n`) is first split as
    /// `G = D + R(s) / den(s)` with `D = alpha_n / beta_n`. The timebase is carried over;
    /// signal names are the defaults `u0`, `y0`, `x0...`.
    ///
    /// Errors with [`LtiError::Improper`] when `m > n`, and with
    /// [`LtiError::TooLarge`] (before allocating) when the dense `A` of `8 n^2`
    /// bytes exceeds [`crate::memory::MEMORY_LIMIT`]: the order limit is about
    /// 32 700. Cost: O(n^2).
    pub fn to_state_space(&self) -> Result<StateSpace> {
        let (m, n) = (self.num.degree(), self.den.degree());
        if !self.num.is_zero() && m > n {
            return Err(LtiError::Improper { num: m, den: n });
        }
        // A, B, C of order n: n^2 + 2n entries, refused before allocating when
        // beyond the memory limit (200 001 coefficients would need 320 GB).
        crate::memory::check_memory(
            format!("the {n} x {n} state matrix of a transfer function of order {n}"),
            crate::memory::dense_bytes(n, n + 2),
        )?;
        let lead = self.den.leading_coefficient();
        let beta: Vec<f64> = self.den.ascending().iter().map(|b| b / lead).collect();
        let mut alpha: Vec<f64> = self.num.ascending().iter().map(|a| a / lead).collect();
        alpha.resize(n + 1, 0.0);
        let d = alpha[n];
        let remainder: Vec<f64> = (0..n)
            .map(|i| {
                if d == 0.0 {
                    alpha[i]
                } else {
                    alpha[i] - d * beta[i]
                }
            })
            .collect();
        let a = Mat::from_fn(n, n, |i, j| {
            if i + 1 == n {
                -beta[j]
            } else if j == i + 1 {
                1.0
            } else {
                0.0
            }
        });
        let b = Mat::from_fn(n, 1, |i, _| if i + 1 == n { 1.0 } else { 0.0 });
        let c = Mat::from_fn(1, n, |_, j| remainder[j]);
        let dm = Mat::from_fn(1, 1, |_, _| d);
        StateSpace::with_names(a, b, c, dm, SignalNames::numbered(1, 1, n), self.timebase)
    }

    /// The transfer function of a SISO state-space system.
    ///
    /// Denominator: `det(sI - A)`. Numerator: `C adj(sI - A) B + D det(sI - A)`, where the
    /// first term comes from the rank-one identity
    /// `k C adj(sI - A) B = det(sI - A + k B C) - det(sI - A)`; the power of two `k`
    /// balances `k |B| |C|` against `|A|` so the subtraction loses as little as possible.
    /// Both determinants are characteristic polynomials from
    /// [`characteristic_polynomial`] (Householder Hessenberg reduction and the Hyman /
    /// La Budde recurrence, exact on companion forms), not from expanded eigenvalues.
    /// No pole-zero cancellation is performed, so the degree is the number of states.
    ///
    /// Errors with [`LtiError::NotSiso`] for a MIMO system. Cost: O(n^3).
    pub fn from_state_space(sys: &StateSpace) -> Result<Self> {
        if !sys.is_siso() {
            return Err(LtiError::NotSiso {
                operation: "conversion to a transfer function",
                inputs: sys.inputs(),
                outputs: sys.outputs(),
            });
        }
        let d = sys.d()[(0, 0)];
        let den = characteristic_polynomial(sys.a())?;
        let (b, c) = (sys.b(), sys.c());
        let bc_size = crate::linalg::max_abs(b) * crate::linalg::max_abs(c);
        let cadjb = if bc_size == 0.0 {
            Polynomial::zero()
        } else {
            let a_size = crate::linalg::max_abs(sys.a());
            let k = if a_size == 0.0 {
                1.0
            } else {
                (a_size / bc_size)
                    .log2()
                    .round()
                    .clamp(-500.0, 500.0)
                    .exp2()
            };
            let n = sys.states();
            let shifted = Mat::from_fn(n, n, |i, j| sys.a()[(i, j)] - k * b[(i, 0)] * c[(0, j)]);
            let p = characteristic_polynomial(&shifted)?;
            (&p - &den).scale(1.0 / k)
        };
        let num = &cadjb + &den.scale(d);
        Self::from_polynomials(num, den, sys.timebase())
    }
}
