//! SISO transfer functions `G(s) = num(s) / den(s)`.

use crate::error::{LtiError, Result};
use crate::polynomial::Polynomial;
use crate::state_space::{StateSpace, Timebase, check_finite_slice};

/// A single-input single-output transfer function.
///
/// Numerator and denominator are [`Polynomial`]s, highest power first. The
/// constructor rejects empty or all-zero polynomials and non-finite coefficients.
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
    pub fn with_timebase(numerator: Vec<f64>, denominator: Vec<f64>, timebase: Timebase) -> Result<Self> {
        check_finite_slice("numerator", &numerator)?;
        check_finite_slice("denominator", &denominator)?;
        let num = Polynomial::new(numerator);
        let den = Polynomial::new(denominator);
        if num.coeffs().is_empty() {
            return Err(LtiError::EmptyPolynomial { name: "numerator" });
        }
        if den.is_zero() {
            return Err(LtiError::EmptyPolynomial { name: "denominator" });
        }
        Ok(Self { num: num.trimmed(), den: den.trimmed(), timebase })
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

    /// Realization in controllable canonical form (spec 8.2.1).
    pub fn to_state_space(&self) -> Result<StateSpace> {
        Err(LtiError::Invalid("to_state_space: not written yet".into()))
    }
}
