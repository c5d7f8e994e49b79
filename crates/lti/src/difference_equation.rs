//! Difference equations from transfer functions by the Tustin transform (spec 7.18).
//!
//! For `G(s) = sum b_j s^j / sum a_i s^i` of degree n, replace `s` by
//! `k (z - 1)/(z + 1)` with `k = 2 / tau` (or `w / tan(w tau / 2)` when prewarped at
//! `w`) and multiply through by `(z + 1)^n`:
//!
//! ```text
//! y sum_i a_i k^i (z-1)^i (z+1)^(n-i) = x sum_j b_j k^j (z-1)^j (z+1)^(n-j)
//! ```
//!
//! which gives the polynomials `alpha(z)`, `beta(z)` of step 4
//! ([`TustinPolynomials`]). Dividing by `alpha_n z^n` and delaying the input by one
//! sample gives the causal recursion of step 7 ([`DifferenceEquation`]).
//!
//! The basis polynomials `(z-1)^i (z+1)^(n-i)` have integer coefficients and are
//! expanded exactly, so for a `tau` whose `2 / tau` is an integer (spec 7.19) the
//! step-4 coefficients come out exact.

use crate::error::{LtiError, Result};
use crate::polynomial::Polynomial;
use crate::state_space::{Timebase, check_finite_slice};
use crate::transfer_function::TransferFunction;

/// The z-domain polynomials of spec 7.18 step 4: `y alpha(z) = x beta(z)`.
#[derive(Debug, Clone, PartialEq)]
pub struct TustinPolynomials {
    /// `alpha_n, ..., alpha_0`, highest power of z first (n + 1 entries).
    pub alpha: Vec<f64>,
    /// `beta_n, ..., beta_0`, highest power of z first (n + 1 entries; leading
    /// ones are zero only if G has a zero at `s = 2 / tau`).
    pub beta: Vec<f64>,
    /// Sample interval `tau`, s.
    pub ts: f64,
}

/// The causal recursion of spec 7.18 step 7, with the input delayed one sample:
///
/// ```text
/// y(t) = sum_{k=1..n} output_coeffs[k-1] y(t - k tau) + sum_{k=1..n+1} input_coeffs[k-1] x(t - k tau)
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct DifferenceEquation {
    /// Coefficients on `y(t - k tau)`, k = 1..=n: `-alpha_(n-k) / alpha_n`.
    pub output_coeffs: Vec<f64>,
    /// Coefficients on `x(t - k tau)`, k = 1..=n+1: `beta_(n-k+1) / alpha_n`.
    pub input_coeffs: Vec<f64>,
    /// Sample interval `tau`, s.
    pub ts: f64,
}

/// Spec 7.18 steps 1-4: the Tustin polynomials `alpha(z)`, `beta(z)` of a
/// continuous SISO transfer function sampled every `ts` seconds.
///
/// `prewarp`, when given, is the frequency (rad/s) at which the map is made exact.
/// Errors on a discrete or improper `tf`, on `ts` not finite and positive, and on a
/// prewarp frequency outside `(0, pi / ts)`.
///
/// Cost: O(n^2) for the basis and O(n^2) for the sums.
pub fn tustin_polynomials(
    tf: &TransferFunction,
    ts: f64,
    prewarp: Option<f64>,
) -> Result<TustinPolynomials> {
    if tf.timebase() != Timebase::Continuous {
        return Err(LtiError::Invalid(format!(
            "the Tustin transform needs a continuous transfer function, got timebase {}",
            tf.timebase()
        )));
    }
    let k = tustin_gain(ts, prewarp)?;
    let (num, den) = (tf.numerator().coeffs(), tf.denominator().coeffs());
    let n = den.len() - 1;
    if num.len() > den.len() {
        return Err(LtiError::Improper {
            num: num.len() - 1,
            den: n,
        });
    }
    let basis: Vec<Vec<f64>> = (0..=n).map(|i| bilinear_basis(i, n)).collect();
    let alpha = substitute(den, &basis, k);
    let beta = substitute(num, &basis, k);
    // Finite coefficients times powers of k = 2 / tau can overflow (a coefficient
    // near 1e308, or a high order at a short sample time): an error, not inf.
    check_finite_slice("the Tustin denominator alpha(z) (overflowed)", &alpha)?;
    check_finite_slice("the Tustin numerator beta(z) (overflowed)", &beta)?;
    Ok(TustinPolynomials { alpha, beta, ts })
}

/// Spec 7.18 steps 1-7 in one call: the causal, input-delayed difference equation.
pub fn difference_equation(
    tf: &TransferFunction,
    ts: f64,
    prewarp: Option<f64>,
) -> Result<DifferenceEquation> {
    tustin_polynomials(tf, ts, prewarp)?.delayed_causal()
}

/// `k = 2 / tau`, or `w / tan(w tau / 2)` when prewarped at `w`.
fn tustin_gain(ts: f64, prewarp: Option<f64>) -> Result<f64> {
    if !(ts.is_finite() && ts > 0.0) {
        return Err(LtiError::OutOfRange {
            name: "sample time",
            value: ts,
            valid: "a finite positive number of seconds".into(),
        });
    }
    let Some(w) = prewarp else {
        return Ok(2.0 / ts);
    };
    crate::discretize::check_prewarp(w, ts)?;
    Ok(w / (0.5 * w * ts).tan())
}

/// Integer coefficients of `(z - 1)^i (z + 1)^(n - i)`, highest power first.
///
/// Exact in f64 while the coefficients stay below 2^53 (n up to about 50).
fn bilinear_basis(i: usize, n: usize) -> Vec<f64> {
    let mut p = vec![1.0];
    for factor in std::iter::repeat_n(-1.0, i).chain(std::iter::repeat_n(1.0, n - i)) {
        // Multiply by (z + factor).
        let mut next = vec![0.0; p.len() + 1];
        for (idx, &c) in p.iter().enumerate() {
            next[idx] += c;
            next[idx + 1] += factor * c;
        }
        p = next;
    }
    p
}

/// `sum_i c_i k^i basis_i` for `c` given highest power first.
fn substitute(coeffs: &[f64], basis: &[Vec<f64>], k: f64) -> Vec<f64> {
    let n = basis.len() - 1;
    let mut out = vec![0.0; n + 1];
    let deg = coeffs.len() - 1;
    for (pos, &c) in coeffs.iter().enumerate() {
        let i = deg - pos;
        // Power of k by repeated multiplication: exact for integer k while it fits.
        let weight = c * (0..i).fold(1.0, |acc, _| acc * k);
        for (o, &b) in out.iter_mut().zip(&basis[i]) {
            *o += weight * b;
        }
    }
    out
}

impl TustinPolynomials {
    /// Spec 7.18 steps 5-7: divide by `alpha_n z^n`, solve for `y(t)` and delay
    /// the input by one sample.
    ///
    /// Errors if `alpha_n = 0`, which happens when G has a pole at `s = 2 / tau`.
    pub fn delayed_causal(&self) -> Result<DifferenceEquation> {
        let lead = self.alpha.first().copied().unwrap_or(0.0);
        if lead == 0.0 {
            return Err(LtiError::Singular {
                what: "alpha_n of the Tustin polynomial (G has a pole at s = 2 / tau)".into(),
                rcond: 0.0,
            });
        }
        let output_coeffs: Vec<f64> = self.alpha[1..].iter().map(|a| -a / lead).collect();
        let input_coeffs: Vec<f64> = self.beta.iter().map(|b| b / lead).collect();
        // A tiny leading coefficient against large ones overflows the quotients.
        check_finite_slice(
            "the recursion's output coefficients (overflowed)",
            &output_coeffs,
        )?;
        check_finite_slice(
            "the recursion's input coefficients (overflowed)",
            &input_coeffs,
        )?;
        Ok(DifferenceEquation {
            output_coeffs,
            input_coeffs,
            ts: self.ts,
        })
    }
}

impl DifferenceEquation {
    /// Order n (number of past outputs used).
    pub fn order(&self) -> usize {
        self.output_coeffs.len()
    }

    /// The characteristic polynomial `z^n - sum_k output_coeffs[k-1] z^(n-k)`,
    /// whose roots are the poles of the recursion.
    pub fn characteristic_polynomial(&self) -> Polynomial {
        let mut c = Vec::with_capacity(self.order() + 1);
        c.push(1.0);
        c.extend(self.output_coeffs.iter().map(|a| -a));
        Polynomial::new(c)
    }

    /// Runs the recursion on the input samples `x[0], x[1], ...` from rest
    /// (zero past inputs and outputs) and returns `y[0], y[1], ...`.
    ///
    /// Cost: O((2n + 1) N) for N samples.
    pub fn simulate(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; x.len()];
        for t in 0..x.len() {
            let mut acc = 0.0;
            for (k, a) in self.output_coeffs.iter().enumerate().take(t) {
                acc += a * y[t - 1 - k];
            }
            for (k, b) in self.input_coeffs.iter().enumerate().take(t) {
                acc += b * x[t - 1 - k];
            }
            y[t] = acc;
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_polynomials_are_exact_binomial_products() {
        assert_eq!(bilinear_basis(0, 3), vec![1.0, 3.0, 3.0, 1.0]);
        assert_eq!(bilinear_basis(3, 3), vec![1.0, -3.0, 3.0, -1.0]);
        assert_eq!(bilinear_basis(1, 2), vec![1.0, 0.0, -1.0]);
        assert_eq!(bilinear_basis(0, 0), vec![1.0]);
    }

    #[test]
    fn first_order_lag_matches_hand_expansion() {
        // a/(s+b) at tau: alpha = [k + b, b - k], beta = [a, a] with k = 2/tau.
        let tf = TransferFunction::new(vec![3.0], vec![1.0, 5.0]).unwrap();
        let p = tustin_polynomials(&tf, 0.5, None).unwrap();
        assert_eq!(p.alpha, vec![9.0, 1.0]);
        assert_eq!(p.beta, vec![3.0, 3.0]);
        let de = p.delayed_causal().unwrap();
        assert_eq!(de.output_coeffs, vec![-1.0 / 9.0]);
        assert_eq!(de.input_coeffs, vec![3.0 / 9.0, 3.0 / 9.0]);
    }

    #[test]
    fn rejects_improper_discrete_and_bad_sample_time() {
        let improper = TransferFunction::new(vec![1.0, 0.0, 0.0], vec![1.0, 1.0]).unwrap();
        assert!(matches!(
            tustin_polynomials(&improper, 1e-3, None),
            Err(LtiError::Improper { .. })
        ));
        let tf = TransferFunction::new(vec![1.0], vec![1.0, 1.0]).unwrap();
        assert!(tustin_polynomials(&tf, 0.0, None).is_err());
        assert!(tustin_polynomials(&tf, 1e-3, Some(1e4)).is_err());
        let disc = TransferFunction::with_timebase(
            vec![1.0],
            vec![1.0, 1.0],
            Timebase::Discrete { sample_time: 1.0 },
        )
        .unwrap();
        assert!(tustin_polynomials(&disc, 1e-3, None).is_err());
        // Pole at s = 2/tau = 2: alpha_n = 0.
        let pole = TransferFunction::new(vec![1.0], vec![1.0, -2.0]).unwrap();
        assert!(matches!(
            difference_equation(&pole, 1.0, None),
            Err(LtiError::Singular { .. })
        ));
    }

    #[test]
    fn prewarped_map_is_exact_at_the_prewarp_frequency() {
        // G(s) = 1/(s+1) at s = j w equals G_d(e^(j w tau)) when prewarped at w.
        use num_complex::Complex64;
        let (tau, w) = (0.1, 20.0);
        let tf = TransferFunction::new(vec![1.0], vec![1.0, 1.0]).unwrap();
        let p = tustin_polynomials(&tf, tau, Some(w)).unwrap();
        let z = Complex64::from_polar(1.0, w * tau);
        let gd = Polynomial::new(p.beta.clone()).eval(z) / Polynomial::new(p.alpha.clone()).eval(z);
        let gc = Complex64::new(1.0, 0.0) / Complex64::new(1.0, w);
        assert!((gd - gc).norm() < 1e-14);
    }
}
