//! Real polynomials with coefficients stored highest power first (as in the model files).

use num_complex::Complex64;

/// A real polynomial `c[0] s^n + c[1] s^(n-1) + ... + c[n]`.
///
/// Coefficients are stored highest power first, matching the model-file
/// convention and the book's printed transfer functions.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Polynomial {
    coeffs: Vec<f64>,
}

impl Polynomial {
    /// A polynomial from coefficients, highest power first. Leading zeros are kept
    /// as given; [`Polynomial::trimmed`] removes them.
    pub fn new(coeffs: Vec<f64>) -> Self {
        Self { coeffs }
    }

    /// Coefficients, highest power first.
    pub fn coeffs(&self) -> &[f64] {
        &self.coeffs
    }

    /// The same polynomial without leading zero coefficients (the zero polynomial keeps one `0`).
    pub fn trimmed(&self) -> Self {
        let first = self.coeffs.iter().position(|&c| c != 0.0);
        match first {
            Some(i) => Self { coeffs: self.coeffs[i..].to_vec() },
            None => Self { coeffs: vec![0.0] },
        }
    }

    /// Degree after trimming leading zeros (0 for constants and for the zero polynomial).
    pub fn degree(&self) -> usize {
        self.trimmed().coeffs.len().saturating_sub(1)
    }

    /// True when every coefficient is zero (or there are none).
    pub fn is_zero(&self) -> bool {
        self.coeffs.iter().all(|&c| c == 0.0)
    }

    /// Horner evaluation at a complex point.
    pub fn eval(&self, s: Complex64) -> Complex64 {
        self.coeffs.iter().fold(Complex64::new(0.0, 0.0), |acc, &c| acc * s + c)
    }

    /// Horner evaluation at a real point.
    pub fn eval_real(&self, s: f64) -> f64 {
        self.coeffs.iter().fold(0.0, |acc, &c| acc * s + c)
    }
}
