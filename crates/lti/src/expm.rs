//! The matrix exponential `e^A` by scaling and squaring with Pade approximants.
//!
//! This is the algorithm of N. J. Higham, "The scaling and squaring method for the
//! matrix exponential revisited", SIAM J. Matrix Anal. Appl. 26 (2005) 1179-1193:
//! pick the cheapest diagonal Pade approximant `r_m`, `m in {3, 5, 7, 9, 13}`, whose
//! backward error bound `theta_m` covers `||A||_1`; beyond `theta_13` scale `A` by
//! `2^-s` so that the [13/13] approximant applies, then square the result `s` times.
//! The backward error is at most the unit roundoff in exact arithmetic.
//!
//! Used by the zero-order-hold discretization ([`crate::discretize`]) and the time
//! responses ([`crate::time_response`]).

use faer::Mat;

use crate::error::Result;
use crate::linalg::{identity, solve};
use crate::state_space::check_finite;

/// Backward-error bounds `theta_m` of Higham (2005), Table 2.3, for m = 3, 5, 7, 9, 13.
const THETA_3: f64 = 1.495_585_217_958_292e-2;
const THETA_5: f64 = 2.539_398_330_063_23e-1;
const THETA_7: f64 = 9.504_178_996_162_932e-1;
const THETA_9: f64 = 2.097_847_961_257_068e0;
const THETA_13: f64 = 5.371_920_351_148_152e0;

/// Coefficients `b_k` of the numerator `p_m(x) = sum b_k x^k` of the [m/m] Pade
/// approximant of `e^x`: `b_k = (2m-k)! m! / ((2m)! k! (m-k)!)`, scaled to integers.
const PADE_3: [f64; 4] = [120.0, 60.0, 12.0, 1.0];
const PADE_5: [f64; 6] = [30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0];
const PADE_7: [f64; 8] = [
    17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0,
];
const PADE_9: [f64; 10] = [
    17643225600.0,
    8821612800.0,
    2075673600.0,
    302702400.0,
    30270240.0,
    2162160.0,
    110880.0,
    3960.0,
    90.0,
    1.0,
];
const PADE_13: [f64; 14] = [
    64764752532480000.0,
    32382376266240000.0,
    7771770303897600.0,
    1187353796428800.0,
    129060195264000.0,
    10559470521600.0,
    670442572800.0,
    33522128640.0,
    1323241920.0,
    40840800.0,
    960960.0,
    16380.0,
    182.0,
    1.0,
];

/// The matrix exponential `e^A` of a real square matrix.
///
/// Errors if `A` is not square, has a NaN or infinite entry, or if `e^A`
/// overflows (`||A||` of order 700 or more along a growing direction).
///
/// Cost: `(pi_m + 4/3) n^3` flops with `pi_m <= 6` matrix products for the
/// approximant, plus `s` squarings, `s = max(0, ceil(log2(||A||_1 / 5.37)))`.
pub fn expm(a: &Mat<f64>) -> Result<Mat<f64>> {
    let n = crate::linalg::check_square("A", a, "square (the exponential needs n x n)")?;
    check_finite("A", a)?;
    if n == 0 {
        return Ok(Mat::zeros(0, 0));
    }
    let norm = norm1(a);
    let result = if norm <= THETA_3 {
        pade_low(a, &PADE_3)?
    } else if norm <= THETA_5 {
        pade_low(a, &PADE_5)?
    } else if norm <= THETA_7 {
        pade_low(a, &PADE_7)?
    } else if norm <= THETA_9 {
        pade_low(a, &PADE_9)?
    } else {
        // Smallest s with ||A / 2^s||_1 <= theta_13; powers of two keep the scaling exact.
        let s = (norm / THETA_13).log2().ceil().max(0.0);
        let scale = (-s).exp2();
        let scaled = Mat::from_fn(n, n, |i, j| a[(i, j)] * scale);
        let mut r = pade_13(&scaled)?;
        for _ in 0..(s as u32) {
            r = &r * &r;
        }
        r
    };
    check_finite("e^A (overflowed)", &result)?;
    Ok(result)
}

/// The 1-norm (largest column sum of absolute values).
fn norm1(a: &Mat<f64>) -> f64 {
    (0..a.ncols())
        .map(|j| (0..a.nrows()).map(|i| a[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// `sum_k c_k M_k` for matrices of equal shape.
fn combine(terms: &[(f64, &Mat<f64>)]) -> Mat<f64> {
    let (n, m) = terms
        .first()
        .map_or((0, 0), |(_, t)| (t.nrows(), t.ncols()));
    Mat::from_fn(n, m, |i, j| terms.iter().map(|(c, t)| c * t[(i, j)]).sum())
}

/// Solves `(V - U) r = (V + U)` for the approximant `r_m(A) = q_m(A)^-1 p_m(A)`,
/// where `p = V + U` holds the even and `U` the odd powers.
fn pade_quotient(u: &Mat<f64>, v: &Mat<f64>) -> Result<Mat<f64>> {
    let num = v + u;
    let den = v - u;
    solve(
        &den,
        &num,
        "Pade denominator q_m(A) of the matrix exponential",
    )
}

/// [m/m] approximant for m = 3, 5, 7, 9, evaluated from the even powers `A^2, A^4, ...`.
fn pade_low(a: &Mat<f64>, b: &[f64]) -> Result<Mat<f64>> {
    let n = a.nrows();
    let eye = identity(n);
    let a2 = a * a;
    // Even powers A^0, A^2, ..., A^(m-1); m = b.len() - 1 is odd.
    let mut powers = vec![eye, a2.clone()];
    while powers.len() < b.len() / 2 {
        let next = &powers[powers.len() - 1] * &a2;
        powers.push(next);
    }
    let odd: Vec<(f64, &Mat<f64>)> = powers
        .iter()
        .enumerate()
        .map(|(k, p)| (b[2 * k + 1], p))
        .collect();
    let even: Vec<(f64, &Mat<f64>)> = powers
        .iter()
        .enumerate()
        .map(|(k, p)| (b[2 * k], p))
        .collect();
    let u = a * combine(&odd);
    let v = combine(&even);
    pade_quotient(&u, &v)
}

/// [13/13] approximant with Higham's 6-product evaluation scheme.
fn pade_13(a: &Mat<f64>) -> Result<Mat<f64>> {
    let b = &PADE_13;
    let eye = identity(a.nrows());
    let a2 = a * a;
    let a4 = &a2 * &a2;
    let a6 = &a2 * &a4;
    let u_inner = &a6 * combine(&[(b[13], &a6), (b[11], &a4), (b[9], &a2)]);
    let u_rest = combine(&[(b[7], &a6), (b[5], &a4), (b[3], &a2), (b[1], &eye)]);
    let u = a * (u_inner + u_rest);
    let v_inner = &a6 * combine(&[(b[12], &a6), (b[10], &a4), (b[8], &a2)]);
    let v_rest = combine(&[(b[6], &a6), (b[4], &a4), (b[2], &a2), (b[0], &eye)]);
    let v = v_inner + v_rest;
    pade_quotient(&u, &v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::LtiError;
    use proptest::prelude::*;

    fn mat(rows: &[&[f64]]) -> Mat<f64> {
        Mat::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
    }

    fn max_diff(x: &Mat<f64>, y: &Mat<f64>) -> f64 {
        (x - y).norm_max()
    }

    #[test]
    fn diagonal_matches_scalar_exponentials_for_every_pade_degree() {
        // Norms from 1e-3 (m = 3) through 40 (m = 13 with squaring).
        for &d in &[1e-3, 0.1, 0.5, 1.5, 4.0, 40.0, -40.0] {
            let a = mat(&[&[d, 0.0], &[0.0, -0.5 * d]]);
            let e = expm(&a).unwrap();
            // Each of the s squarings can double the relative rounding error.
            let rel = (e[(0, 0)] - d.exp()).abs() / d.exp();
            assert!(
                rel <= 1e-15 * (1.0 + d.abs()),
                "d = {d}: relative error {rel:e}"
            );
            let rel = (e[(1, 1)] - (-0.5 * d).exp()).abs() / (-0.5 * d).exp();
            assert!(
                rel <= 1e-15 * (1.0 + d.abs()),
                "d = {d}: relative error {rel:e}"
            );
            assert_eq!(e[(0, 1)], 0.0);
            assert_eq!(e[(1, 0)], 0.0);
        }
    }

    #[test]
    fn nilpotent_gives_the_finite_taylor_series() {
        // N^3 = 0, so e^(tN) = I + tN + t^2 N^2 / 2 exactly.
        for &t in &[0.01, 1.0, 100.0] {
            let a = mat(&[&[0.0, t, 0.0], &[0.0, 0.0, t], &[0.0, 0.0, 0.0]]);
            let want = mat(&[&[1.0, t, t * t / 2.0], &[0.0, 1.0, t], &[0.0, 0.0, 1.0]]);
            let e = expm(&a).unwrap();
            assert!(max_diff(&e, &want) <= 1e-13 * (1.0 + t * t), "t = {t}");
        }
    }

    #[test]
    fn rotation_generator_gives_a_rotation() {
        for &th in &[1e-3, 0.3, 2.0, 10.0, 100.0] {
            let a = mat(&[&[0.0, -th], &[th, 0.0]]);
            let (s, c) = th.sin_cos();
            let want = mat(&[&[c, -s], &[s, c]]);
            let e = expm(&a).unwrap();
            // Squaring amplifies rounding roughly by the number of squarings.
            assert!(max_diff(&e, &want) <= 1e-13 * th.max(1.0), "theta = {th}");
        }
    }

    #[test]
    fn rejects_non_finite_non_square_and_overflow() {
        assert!(matches!(
            expm(&mat(&[&[f64::NAN]])),
            Err(LtiError::NonFinite { .. })
        ));
        assert!(matches!(
            expm(&Mat::zeros(2, 3)),
            Err(LtiError::Dimension { .. })
        ));
        assert!(matches!(
            expm(&mat(&[&[1000.0]])),
            Err(LtiError::NonFinite { .. })
        ));
        assert_eq!(expm(&Mat::zeros(0, 0)).unwrap().nrows(), 0);
    }

    proptest! {
        #[test]
        fn exp_a_times_exp_minus_a_is_identity(
            n in 1usize..6,
            entries in proptest::collection::vec(-1.5f64..1.5, 25),
        ) {
            let a = Mat::from_fn(n, n, |i, j| entries[i * 5 + j]);
            let ea = expm(&a).unwrap();
            let ema = expm(&(-&a)).unwrap();
            let prod = &ea * &ema;
            let cond = ea.norm_max() * ema.norm_max() * n as f64;
            prop_assert!(max_diff(&prod, &identity(n)) <= 1e-13 * cond.max(1.0));
        }
    }
}
