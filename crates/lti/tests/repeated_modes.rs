//! Systems with exactly repeated eigenvalues (identical x and y planes of a rotor):
//! the modal frequency response and the EIGS table must stay right.
#![allow(clippy::unwrap_used, reason = "test")]

use ambkit_lti::eigen::EigenTable;
use ambkit_lti::freqresp::{FrequencyMethod, FrequencyOptions, frequency_response};
use ambkit_lti::{StateSpace, mat_from_rows};
use faer::Mat;

/// Two identical copies of a damped oscillator chain with a real pole: block diagonal.
fn twin_planes() -> StateSpace {
    let one = mat_from_rows(&[
        vec![0.0, 1.0, 0.0, 0.0, 0.0],
        vec![-4.0e4, -20.0, 1.0e4, 0.0, 0.0],
        vec![0.0, 0.0, 0.0, 1.0, 0.0],
        vec![1.0e4, 0.0, -9.0e4, -30.0, 5.0e3],
        vec![0.0, 0.0, 0.0, 0.0, -523.45],
    ])
    .unwrap();
    let n = 5;
    let a = Mat::from_fn(2 * n, 2 * n, |i, j| {
        if i / n == j / n {
            one[(i % n, j % n)]
        } else {
            0.0
        }
    });
    let b = Mat::from_fn(2 * n, 2, |i, j| {
        if i == j * n + 4 {
            1.0
        } else if i == j * n + 1 {
            0.5
        } else {
            0.0
        }
    });
    let c = Mat::from_fn(2, 2 * n, |i, j| {
        if j == i * n {
            1.0
        } else if j == i * n + 2 {
            -0.3
        } else {
            0.0
        }
    });
    StateSpace::new(a, b, c, Mat::zeros(2, 2)).unwrap()
}

#[test]
fn modal_and_hessenberg_agree_with_direct_on_repeated_eigenvalues() {
    let sys = twin_planes();
    let omega: Vec<f64> = (0..400)
        .map(|k| 10f64.powf(-1.0 + 6.0 * k as f64 / 399.0))
        .collect();
    let direct = frequency_response(
        &sys,
        &omega,
        &FrequencyOptions {
            method: FrequencyMethod::Direct,
        },
    )
    .unwrap();
    let scale = direct.values.iter().map(|v| v.norm()).fold(0.0, f64::max);
    for method in [
        FrequencyMethod::Auto,
        FrequencyMethod::Hessenberg,
        FrequencyMethod::Modal,
    ] {
        let r = frequency_response(&sys, &omega, &FrequencyOptions { method }).unwrap();
        let err = r
            .values
            .iter()
            .zip(&direct.values)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max);
        // Same tolerance as the random-system property test: 1e-9 relative.
        assert!(
            err <= 1e-9 * scale,
            "{method:?}: error {err:e} vs scale {scale:e}"
        );
    }
}

#[test]
fn repeated_real_eigenvalue_is_listed_as_real() {
    let sys = twin_planes();
    let table = EigenTable::from_matrix(sys.a()).unwrap();
    let real: Vec<f64> = table.real.iter().map(|r| r.exponent).collect();
    assert_eq!(
        real.len(),
        2,
        "two copies of -523.45, got {:?} and complex {:?}",
        real,
        table.complex
    );
    for r in real {
        assert!((r + 523.45).abs() < 1e-9 * 523.45);
    }
    assert_eq!(table.complex.len(), 4);
    assert!(
        table
            .complex
            .iter()
            .all(|c| c.imaginary > 1.0 && c.log_dec.abs() < 10.0)
    );
}

#[test]
fn rounding_noise_pair_of_a_repeated_real_eigenvalue_is_listed_as_real() {
    use num_complex::Complex64;
    // What the QR algorithm returns for two identical planes: -523.45 twice, with
    // imaginary parts at rounding level (relative 3.7e-15).
    let values = [
        Complex64::new(-523.45, 1.9e-12),
        Complex64::new(-523.45, -1.9e-12),
        Complex64::new(-10.0, 2000.0),
        Complex64::new(-10.0, -2000.0),
    ];
    let table = EigenTable::from_eigenvalues(&values).unwrap();
    assert_eq!(table.real.len(), 2);
    assert_eq!(table.complex.len(), 1);
    assert!((table.complex[0].log_dec - 2.0 * std::f64::consts::PI * 10.0 / 2000.0).abs() < 1e-12);
}
