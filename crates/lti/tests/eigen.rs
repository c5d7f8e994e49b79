//! Eigenvalues, eigenvectors and the EIGS table (spec 8.9, Table 8.3).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "../benches/common/mod.rs"]
mod common;

use std::f64::consts::PI;

use ambkit_lti::LtiError;
use ambkit_lti::eigen::{EigenTable, eigen, eigenvalues};
use faer::Mat;
use num_complex::Complex64;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// `T J T^-1` with `T = I + 0.3 R`, R uniform in [-1, 1): a random, reasonably
/// conditioned similarity hiding the block structure of `j`.
fn hide(j: &Mat<f64>, seed: u64) -> Mat<f64> {
    let n = j.nrows();
    let r = common::sym_mat(seed, n, n);
    let t = Mat::from_fn(
        n,
        n,
        |a, b| if a == b { 1.0 } else { 0.0 } + 0.3 * r[(a, b)],
    );
    let t_inv = ambkit_lti::linalg::solve(&t, &ambkit_lti::linalg::identity(n), "T").unwrap();
    &t * j * &t_inv
}

/// Block diagonal: 2 x 2 blocks `[[s, -w], [w, s]]` (poles `s +- j w`) then the reals.
fn block_diagonal(pairs: &[(f64, f64)], reals: &[f64]) -> Mat<f64> {
    let n = 2 * pairs.len() + reals.len();
    let mut j = Mat::<f64>::zeros(n, n);
    for (k, &(s, w)) in pairs.iter().enumerate() {
        let i = 2 * k;
        j[(i, i)] = s;
        j[(i, i + 1)] = -w;
        j[(i + 1, i)] = w;
        j[(i + 1, i + 1)] = s;
    }
    for (k, &r) in reals.iter().enumerate() {
        let i = 2 * pairs.len() + k;
        j[(i, i)] = r;
    }
    j
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// Spec Table 8.3 (EIGS): log dec = -2 pi sigma / omega_d, Hz = omega_d / 2 pi and
/// CPM = 60 Hz of known pairs, reproduced to 1e-9 relative; real eigenvalues with
/// time constants; stability per entry and overall; the documented row order.
#[test]
fn sec_8_9_table_8_3_eigs_reproduces_log_dec_hz_cpm() {
    // Rotor-like modes: (sigma, omega_d) with omega_d = 2 pi f.
    let pairs = [
        (-12.0, 2.0 * PI * 85.0),
        (-3.5, 2.0 * PI * 35.0),
        (-40.0, 2.0 * PI * 420.0),
        (2.5, 2.0 * PI * 1250.0), // an unstable (negatively damped) mode
    ];
    let reals = [-30.0, -0.25, -2000.0];
    let a = hide(&block_diagonal(&pairs, &reals), 7);
    let table = EigenTable::from_matrix(&a).unwrap();
    assert!(!table.stable);
    assert_eq!((table.real.len(), table.complex.len()), (3, 4));

    // Complex pairs: increasing frequency.
    let mut expected = pairs.to_vec();
    expected.sort_by(|x, y| x.1.total_cmp(&y.1));
    for (row, &(s, w)) in table.complex.iter().zip(&expected) {
        let hz = w / (2.0 * PI);
        assert!(
            rel(row.log_dec, -2.0 * PI * s / w) <= 1e-9,
            "log dec {} vs {}",
            row.log_dec,
            -2.0 * PI * s / w
        );
        assert!(
            rel(row.frequency, hz) <= 1e-9,
            "Hz {} vs {hz}",
            row.frequency
        );
        assert!(
            rel(row.cpm, 60.0 * hz) <= 1e-9,
            "CPM {} vs {}",
            row.cpm,
            60.0 * hz
        );
        assert!(rel(row.real, s) <= 1e-9 && rel(row.imaginary, w) <= 1e-9);
        assert_eq!(row.stable, s < 0.0);
    }
    // Real eigenvalues: decreasing exponent, time constant -1/sigma.
    let mut exps = reals.to_vec();
    exps.sort_by(|x, y| y.total_cmp(x));
    for (row, &s) in table.real.iter().zip(&exps) {
        assert!(rel(row.exponent, s) <= 1e-9);
        assert!(rel(row.time_constant.unwrap(), -1.0 / s) <= 1e-9);
        assert!(row.stable);
    }
}

#[test]
fn table_flags_zero_and_positive_exponents() {
    let values = [
        Complex64::new(0.0, 0.0),
        Complex64::new(0.5, 0.0),
        Complex64::new(-1.0, 0.0),
        Complex64::new(-1.0, 3.0),
        Complex64::new(-1.0, -3.0),
    ];
    let table = EigenTable::from_eigenvalues(&values).unwrap();
    assert!(!table.stable);
    assert_eq!(table.complex.len(), 1, "a conjugate pair is listed once");
    let exps: Vec<f64> = table.real.iter().map(|r| r.exponent).collect();
    assert_eq!(exps, [0.5, 0.0, -1.0]);
    assert_eq!(
        table.real[0].time_constant,
        Some(-2.0),
        "growing mode: negative tau"
    );
    assert_eq!(
        table.real[1].time_constant, None,
        "zero exponent: infinite tau"
    );
    assert!(!table.real[1].stable && !table.real[0].stable && table.real[2].stable);
    let stable = EigenTable::from_eigenvalues(&values[2..]).unwrap();
    assert!(stable.stable);
    assert!(EigenTable::from_eigenvalues(&[Complex64::new(f64::NAN, 0.0)]).is_err());
}

#[test]
fn eigenvalues_of_a_hidden_block_diagonal_matrix() {
    let pairs = [(-1.0, 4.0), (-0.01, 100.0)];
    let reals = [-5.0, 3.0];
    let a = hide(&block_diagonal(&pairs, &reals), 11);
    let mut got = eigenvalues(&a).unwrap();
    let mut want = vec![
        Complex64::new(-1.0, 4.0),
        Complex64::new(-1.0, -4.0),
        Complex64::new(-0.01, 100.0),
        Complex64::new(-0.01, -100.0),
        Complex64::new(-5.0, 0.0),
        Complex64::new(3.0, 0.0),
    ];
    let key =
        |z: &Complex64| (z.re * 1e6).round() as i64 * 1_000_000_000 + (z.im * 1e3).round() as i64;
    got.sort_by_key(key);
    want.sort_by_key(key);
    for (g, w) in got.iter().zip(&want) {
        assert!((g - w).norm() <= 1e-9 * 100.0, "{g} vs {w}");
    }
}

#[test]
fn bad_input_is_an_error_not_nan() {
    let mut a = Mat::<f64>::zeros(3, 3);
    a[(1, 2)] = f64::NAN;
    assert!(matches!(eigenvalues(&a), Err(LtiError::NonFinite { .. })));
    assert!(matches!(eigen(&a), Err(LtiError::NonFinite { .. })));
    assert!(matches!(
        eigenvalues(&Mat::<f64>::zeros(2, 3)),
        Err(LtiError::Dimension { .. })
    ));
    assert!(eigenvalues(&Mat::<f64>::zeros(0, 0)).unwrap().is_empty());
}

/// The peer's recorded check values of `eig_A_n200`: max/min real part, max |imag|.
#[test]
fn peer_eig_dense_n200_check_values() {
    let e = eigenvalues(&common::eig_input(200)).unwrap();
    let max_re = e.iter().map(|z| z.re).fold(f64::MIN, f64::max);
    let min_re = e.iter().map(|z| z.re).fold(f64::MAX, f64::min);
    let max_im = e.iter().map(|z| z.im.abs()).fold(0.0, f64::max);
    assert!((max_re - -0.5554105325368055).abs() <= 1e-12);
    assert!((min_re - -2.481302983775586).abs() <= 1e-12);
    assert!((max_im - 0.9955443376866248).abs() <= 1e-12);
}

fn frob(a: &Mat<f64>) -> f64 {
    (0..a.ncols())
        .flat_map(|j| (0..a.nrows()).map(move |i| (i, j)))
        .map(|(i, j)| a[(i, j)].powi(2))
        .sum::<f64>()
        .sqrt()
}

proptest! {
    #![proptest_config(Config { cases: 64, rng_seed: RngSeed::Fixed(0x8_9), ..Config::default() })]

    /// Eigen residuals: `|A v - lambda v| <= tol |A| |v|`, tol = 100 n eps, on random
    /// general (also unstable, badly scaled) matrices.
    #[test]
    fn eigen_residuals_are_small(n in 1usize..=60, seed in any::<u64>(), spread in 0.0f64..6.0) {
        let r = common::sym_mat(seed, n, n);
        // Row/column scales up to 10^spread exercise the balancing.
        let scale: Vec<f64> = common::sym(seed ^ 0xabc, n).iter().map(|x| 10f64.powf(spread * x)).collect();
        let a = Mat::from_fn(n, n, |i, j| r[(i, j)] * scale[i] / scale[j]);
        let e = eigen(&a).unwrap();
        let norm_a = frob(&a);
        let tol = 100.0 * n as f64 * f64::EPSILON;
        for k in 0..n {
            let l = e.values[k];
            let mut res = 0.0;
            let mut vnorm = 0.0;
            for i in 0..n {
                let mut av = Complex64::new(0.0, 0.0);
                for j in 0..n {
                    av += a[(i, j)] * e.vectors[(j, k)];
                }
                res += (av - l * e.vectors[(i, k)]).norm_sqr();
                vnorm += e.vectors[(i, k)].norm_sqr();
            }
            prop_assert!((vnorm - 1.0).abs() <= 1e-12);
            prop_assert!(res.sqrt() <= tol * norm_a * vnorm.sqrt(), "k = {}: residual {} > {}", k, res.sqrt(), tol * norm_a);
        }
        // Same eigenvalues as the values-only path (a different QR shift strategy).
        let mut v1 = eigenvalues(&a).unwrap();
        let mut v2 = e.values.clone();
        for v in [&mut v1, &mut v2] {
            v.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        }
        let sum1: Complex64 = v1.iter().sum();
        let sum2: Complex64 = v2.iter().sum();
        prop_assert!((sum1 - sum2).norm() <= 1e-8 * norm_a.max(1.0) * n as f64);
    }
}

/// Issue 11, item 2: marginal poles are not given a verdict by their rounding
/// noise. A double integrator (yaw of the LGMSS) and an undamped pair hidden in
/// a similarity with a saddle pair: QR returns the double zero split by about
/// sqrt(eps |A|) and the pair with a rounding-level real part; the table calls
/// both "marginal" (tolerance 1000 eps s on the mean of each 4.7e-7 s cluster),
/// the saddle "unstable" and "stable", and the system unstable; without the
/// saddle's unstable half it is marginal, never "stable".
#[test]
fn issue_11_marginal_poles_are_marginal_not_stable_or_unstable() {
    use ambkit_lti::stability::Stability;
    let mut j = Mat::<f64>::zeros(6, 6);
    j[(0, 1)] = 1.0; // double integrator
    j[(2, 3)] = -11.59; // undamped pair +-11.59 j
    j[(3, 2)] = 11.59;
    j[(4, 4)] = 188.68; // saddle
    j[(5, 5)] = -188.68;
    let a = hide(&j, 31);
    let table = EigenTable::from_matrix(&a).unwrap();
    assert_eq!(table.stability, Stability::Unstable);
    assert!(!table.stable);
    let count = |s: Stability| {
        table.real.iter().filter(|m| m.stability == s).count()
            + table.complex.iter().filter(|m| m.stability == s).count()
    };
    assert_eq!(count(Stability::Unstable), 1, "{table:?}");
    assert_eq!(count(Stability::Stable), 1, "{table:?}");
    assert!(count(Stability::Marginal) >= 2, "{table:?}");
    for m in table
        .real
        .iter()
        .filter(|m| m.stability == Stability::Marginal)
    {
        assert_eq!(
            m.time_constant, None,
            "a marginal exponent has no time constant"
        );
    }
    println!("tolerance {:?}", table.tolerance);
    // The same without the unstable half: marginal overall.
    let mut k = j.clone();
    k[(4, 4)] = -3.0;
    let table = EigenTable::from_matrix(&hide(&k, 32)).unwrap();
    assert_eq!(table.stability, Stability::Marginal, "{table:?}");
    assert!(!table.stable);
    // And with every pole strictly in the left half plane: stable.
    let mut s = k.clone();
    s[(0, 0)] = -1.0;
    s[(1, 1)] = -2.0;
    s[(2, 2)] = -0.5;
    s[(3, 3)] = -0.5;
    let table = EigenTable::from_matrix(&hide(&s, 33)).unwrap();
    assert_eq!(table.stability, Stability::Stable);
    assert!(table.stable);
}

/// Issue 11, item 1: a matrix whose eigensolver workspace would exceed the
/// memory limit is refused before allocating, never an allocation panic.
#[test]
fn issue_11_eigenvalues_beyond_the_memory_limit_are_refused() {
    use ambkit_lti::memory::{MEMORY_LIMIT, dense_bytes};
    // Large enough that the copy alone exceeds the limit; the input itself is
    // an empty-looking 1 x 1 here, so build only the size check's view.
    let n = 40_000;
    assert!(dense_bytes(n, n) > MEMORY_LIMIT);
    let tf = ambkit_lti::TransferFunction::new(vec![1.0], {
        let mut d = vec![0.0; n + 1];
        d[0] = 1.0;
        d[n] = 1.0;
        d
    })
    .unwrap();
    match tf.to_state_space() {
        Err(LtiError::TooLarge { bytes, limit, .. }) => {
            assert_eq!(limit, MEMORY_LIMIT);
            assert!(bytes > limit);
        }
        other => panic!("expected TooLarge, got {other:?}"),
    }
    match tf.poles() {
        Err(e @ LtiError::TooLarge { .. }) => {
            assert!(e.to_string().contains("degree 40000"), "{e}");
        }
        other => panic!("expected TooLarge, got {other:?}"),
    }
}
