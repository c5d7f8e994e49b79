//! LQR and the continuous algebraic Riccati equation.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use ambkit_lti::lqr::{care, lqr, lqr_system};
use ambkit_lti::{LtiError, StateSpace, Timebase, mat_from_rows};
use faer::Mat;
use faer::linalg::solvers::DenseSolveCore;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

fn m(rows: &[&[f64]]) -> Mat<f64> {
    mat_from_rows(&rows.iter().map(|r| r.to_vec()).collect::<Vec<_>>()).unwrap()
}

fn fro(x: &Mat<f64>) -> f64 {
    let mut s = 0.0;
    for j in 0..x.ncols() {
        for i in 0..x.nrows() {
            s += x[(i, j)] * x[(i, j)];
        }
    }
    s.sqrt()
}

/// `A^T X + X A - (X B + N) R^-1 (B^T X + N^T) + Q` with R^-1 applied through K.
fn residual(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
    n: Option<&Mat<f64>>,
    x: &Mat<f64>,
) -> Mat<f64> {
    let mut xb_n = x * b;
    if let Some(n) = n {
        xb_n += n;
    }
    let r_inv = r.partial_piv_lu().inverse();
    a.transpose() * x + x * a - &xb_n * &r_inv * xb_n.transpose() + q
}

#[test]
fn double_integrator_gain_is_one_sqrt3() {
    // Q = I, R = 1: X = [[sqrt3, 1], [1, sqrt3]], K = [1, sqrt3]. Tolerance 1e-10.
    let a = m(&[&[0.0, 1.0], &[0.0, 0.0]]);
    let b = m(&[&[0.0], &[1.0]]);
    let q = m(&[&[1.0, 0.0], &[0.0, 1.0]]);
    let r = m(&[&[1.0]]);
    let res = lqr(&a, &b, &q, &r, None).unwrap();
    let s3 = 3f64.sqrt();
    assert!((res.gain[(0, 0)] - 1.0).abs() < 1e-10, "{:?}", res.gain);
    assert!((res.gain[(0, 1)] - s3).abs() < 1e-10, "{:?}", res.gain);
    let want = m(&[&[s3, 1.0], &[1.0, s3]]);
    assert!(fro(&(&res.riccati - &want)) < 1e-10, "{:?}", res.riccati);
    // Closed loop s^2 + sqrt3 s + 1: poles -sqrt3/2 +- j/2.
    for l in &res.closed_loop_eigenvalues {
        assert!(
            (l.re + s3 / 2.0).abs() < 1e-10 && (l.im.abs() - 0.5).abs() < 1e-10,
            "{l}"
        );
    }
    assert!(res.residual < 1e-14);
    let sys = StateSpace::new(a, b, m(&[&[1.0, 0.0]]), m(&[&[0.0]])).unwrap();
    assert_eq!(lqr_system(&sys, &q, &r, None).unwrap().gain, res.gain);
    let disc = sys.with_timebase(Timebase::Discrete { sample_time: 0.1 });
    assert!(matches!(
        lqr_system(&disc, &q, &r, None),
        Err(LtiError::Invalid(_))
    ));
}

#[test]
fn cross_term_matches_completed_square() {
    // With N, K = R^-1 (B^T X + N^T) must make the residual of the full equation vanish.
    let a = m(&[&[0.0, 1.0, 0.0], &[2.0, -0.5, 1.0], &[0.0, -1.0, 0.3]]);
    let b = m(&[&[0.0, 1.0], &[1.0, 0.0], &[0.5, 1.0]]);
    let q = m(&[&[4.0, 1.0, 0.0], &[1.0, 3.0, 0.5], &[0.0, 0.5, 2.0]]);
    let r = m(&[&[2.0, 0.3], &[0.3, 1.0]]);
    let n = m(&[&[0.2, 0.1], &[0.0, 0.3], &[0.1, 0.0]]);
    let res = lqr(&a, &b, &q, &r, Some(&n)).unwrap();
    let rr = residual(&a, &b, &q, &r, Some(&n), &res.riccati);
    assert!(fro(&rr) / fro(&res.riccati) < 1e-12);
    let k = r.partial_piv_lu().inverse() * (b.transpose() * &res.riccati + n.transpose());
    assert!(fro(&(&k - &res.gain)) < 1e-12 * fro(&k));
    assert!(res.closed_loop_eigenvalues.iter().all(|l| l.re < 0.0));
}

#[test]
fn invalid_weights_and_unstabilizable_pairs_are_errors() {
    let a = m(&[&[1.0, 0.0], &[0.0, -1.0]]);
    let b = m(&[&[1.0], &[0.0]]);
    let q = m(&[&[1.0, 0.0], &[0.0, 1.0]]);
    // R not PD.
    assert!(matches!(
        lqr(&a, &b, &q, &m(&[&[0.0]]), None),
        Err(LtiError::Invalid(_))
    ));
    assert!(matches!(
        lqr(&a, &b, &q, &m(&[&[-1.0]]), None),
        Err(LtiError::Invalid(_))
    ));
    // Q not symmetric, Q indefinite.
    let q_asym = m(&[&[1.0, 0.5], &[0.0, 1.0]]);
    assert!(matches!(
        lqr(&a, &b, &q_asym, &m(&[&[1.0]]), None),
        Err(LtiError::Invalid(_))
    ));
    let q_indef = m(&[&[1.0, 0.0], &[0.0, -1.0]]);
    assert!(matches!(
        lqr(&a, &b, &q_indef, &m(&[&[1.0]]), None),
        Err(LtiError::Invalid(_))
    ));
    // Shape error.
    assert!(matches!(
        lqr(&a, &b, &m(&[&[1.0]]), &m(&[&[1.0]]), None),
        Err(LtiError::Dimension { .. })
    ));
    // The unstable mode at +2 is not reachable from u: not stabilizable.
    let a_bad = m(&[&[-1.0, 0.0], &[0.0, 2.0]]);
    assert!(lqr(&a_bad, &b, &q, &m(&[&[1.0]]), None).is_err());
    // A marginal mode at 0 that is unreachable: Hamiltonian eigenvalue on the axis.
    let a_marg = m(&[&[-1.0, 0.0], &[0.0, 0.0]]);
    assert!(care(&a_marg, &b, &q, &m(&[&[1.0]]), None).is_err());
}

#[test]
fn badly_scaled_magnetic_bearing_axis_closed_form() {
    // One AMB axis x'' = a x + b u with a = K_x / m = 1e6 1/s^2, b = K_i / m = 100,
    // Q = diag(1e10, 1), R = 1. With X = [[x1, x2], [x2, x3]] the ARE gives
    // x2 = (r / b^2)(a + sqrt(a^2 + q1 b^2 / r)), x3 = sqrt((r / b^2)(2 x2 + q2)),
    // x1 = (b^2 / r) x2 x3 - a x3. Tolerance 1e-10 relative.
    let (a, b, q1, q2, r) = (1e6_f64, 100.0_f64, 1e10_f64, 1.0_f64, 1.0_f64);
    let x2 = r / (b * b) * (a + (a * a + q1 * b * b / r).sqrt());
    let x3 = (r / (b * b) * (2.0 * x2 + q2)).sqrt();
    let x1 = b * b / r * x2 * x3 - a * x3;
    let res = lqr(
        &m(&[&[0.0, 1.0], &[a, 0.0]]),
        &m(&[&[0.0], &[b]]),
        &m(&[&[q1, 0.0], &[0.0, q2]]),
        &m(&[&[r]]),
        None,
    )
    .unwrap();
    let x = &res.riccati;
    for (got, want) in [(x[(0, 0)], x1), (x[(0, 1)], x2), (x[(1, 1)], x3)] {
        assert!((got - want).abs() <= 1e-10 * want.abs(), "{got} vs {want}");
    }
    assert!((res.gain[(0, 0)] - b / r * x2).abs() <= 1e-10 * (b / r * x2));
    assert!((res.gain[(0, 1)] - b / r * x3).abs() <= 1e-10 * (b / r * x3));
}

fn random_problem(seed: u64, n: usize, inputs: usize) -> (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut normal = || -> f64 {
        // Sum of uniforms: a cheap bell-shaped variate is enough here.
        (0..12).map(|_| rng.random::<f64>()).sum::<f64>() - 6.0
    };
    // Random dense A = M / sqrt(n) - 0.5 I (spectral radius about 1, so about 90 % of
    // the draws have unstable eigenvalues) and B: generically controllable, hence
    // stabilizable.
    let scale = 1.0 / (n as f64).sqrt();
    let a = Mat::from_fn(n, n, |i, j| {
        normal() * scale - if i == j { 0.5 } else { 0.0 }
    });
    let b = Mat::from_fn(n, inputs, |_, _| normal());
    let p = 1 + (seed as usize % n);
    let c = Mat::from_fn(p, n, |_, _| normal());
    let q = c.transpose() * &c;
    let l = Mat::from_fn(inputs, inputs, |i, j| {
        if i == j {
            1.0 + normal().abs()
        } else {
            0.3 * normal()
        }
    });
    let r = &l * l.transpose();
    (a, b, q, r)
}

proptest! {
    // A fixed seed keeps the test deterministic.
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed_a3b1),
        ..ProptestConfig::default()
    })]

    /// On random stabilizable systems with n <= 30 states: A - B K stable, X symmetric,
    /// the backward error ||Res||_F / (2 ||A|| ||X|| + ||X||^2 ||G|| + ||Q||) <= 1e-14,
    /// and ||Res||_F / ||X||_F <= 1e-9 whenever ||X|| ||G|| <= 1e5.
    ///
    /// The last bound is gated because evaluating X G X in floating point alone
    /// leaves a residual of order eps ||X||^2 ||G||, so ||Res|| / ||X|| cannot fall
    /// below eps ||X|| ||G|| for any solver (weakly controllable single-input draws
    /// reach ||X|| ~ 1e10).
    #[test]
    fn riccati_residual_on_random_stabilizable_systems(
        seed in any::<u64>(),
        n in 1usize..=30,
        inputs in 1usize..=4,
    ) {
        let (a, b, q, r) = random_problem(seed, n, inputs);
        let res = lqr(&a, &b, &q, &r, None).unwrap();
        let x = &res.riccati;
        let rr = residual(&a, &b, &q, &r, None, x);
        let g = &b * r.partial_piv_lu().inverse() * b.transpose();
        let backward = fro(&rr) / (2.0 * fro(&a) * fro(x) + fro(x) * fro(x) * fro(&g) + fro(&q));
        prop_assert!(backward <= 1e-14, "backward error {backward:e}");
        if fro(x) * fro(&g) <= 1e5 {
            prop_assert!(fro(&rr) / fro(x) <= 1e-9, "residual {:e}", fro(&rr) / fro(x));
        }
        prop_assert!(res.closed_loop_eigenvalues.iter().all(|l| l.re < 0.0));
        prop_assert!(fro(&(x - x.transpose())) <= 1e-14 * fro(x));
    }

    /// Systems with 3 or 4 inputs (n <= 30) meet ||Res||_F / ||X||_F <= 1e-9
    /// outright.
    #[test]
    fn riccati_residual_on_random_multi_input_systems(
        seed in any::<u64>(),
        n in 1usize..=30,
        inputs in 3usize..=4,
    ) {
        let (a, b, q, r) = random_problem(seed, n, inputs);
        let res = lqr(&a, &b, &q, &r, None).unwrap();
        let x = &res.riccati;
        let rr = residual(&a, &b, &q, &r, None, x);
        prop_assert!(fro(&rr) / fro(x) <= 1e-9, "residual {:e}", fro(&rr) / fro(x));
        prop_assert!(res.closed_loop_eigenvalues.iter().all(|l| l.re < 0.0));
    }
}
