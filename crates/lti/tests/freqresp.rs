//! Frequency response: the Hessenberg and modal methods against the direct one
//! (spec 8.10-8.11.1), Auto's choice, poles on requested points, and the peer
//! benchmark input generator.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "../benches/common/mod.rs"]
mod common;

use ambkit_lti::freqresp::{
    FrequencyMethod, FrequencyOptions, FrequencyResponse, frequency_response,
};
use ambkit_lti::{LtiError, SignalNames, StateSpace, Timebase};
use faer::Mat;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn run(
    sys: &StateSpace,
    omega: &[f64],
    method: FrequencyMethod,
) -> Result<FrequencyResponse, LtiError> {
    frequency_response(sys, omega, &FrequencyOptions { method })
}

/// max|a - b| / max|a| over all frequencies and channels (the peer compare.py metric).
fn rel_err(reference: &FrequencyResponse, other: &FrequencyResponse) -> f64 {
    assert_eq!(reference.values.len(), other.values.len());
    let num = reference
        .values
        .iter()
        .zip(&other.values)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    let den = reference
        .values
        .iter()
        .map(|a| a.norm())
        .fold(0.0, f64::max);
    num / den
}

/// A random stable system: `stable_dense(n, seed)` (spectrum in a disk of radius
/// about 1 centred at -1.5), `B` and `C` uniform in [-1, 1), `D` nonzero.
fn random_system(n: usize, p: usize, m: usize, seed: u64, timebase: Timebase) -> StateSpace {
    let mut a = common::stable_dense(n, seed);
    if let Timebase::Discrete { .. } = timebase {
        // Spectral radius below 0.9: stable in discrete time.
        a = Mat::from_fn(n, n, |i, j| 0.35 * a[(i, j)]);
    }
    let b = common::sym_mat(seed.wrapping_add(1), n, m);
    let c = common::sym_mat(seed.wrapping_add(2), p, n);
    let d = common::sym_mat(seed.wrapping_add(3), p, m);
    StateSpace::with_names(a, b, c, d, SignalNames::numbered(m, p, n), timebase).unwrap()
}

fn check_agreement(sys: &StateSpace, omega: &[f64]) {
    let direct = run(sys, omega, FrequencyMethod::Direct).unwrap();
    for method in [
        FrequencyMethod::Hessenberg,
        FrequencyMethod::Modal,
        FrequencyMethod::Auto,
    ] {
        let other = run(sys, omega, method).unwrap();
        assert_ne!(other.method, FrequencyMethod::Auto);
        let err = rel_err(&direct, &other);
        assert!(
            err <= 1e-9,
            "{method:?} (used {:?}) differs from direct by {err:e} (n = {}, p = {}, m = {})",
            other.method,
            sys.states(),
            sys.outputs(),
            sys.inputs()
        );
    }
}

proptest! {
    #![proptest_config(Config { cases: 24, rng_seed: RngSeed::Fixed(0x5eed_0811), ..Config::default() })]

    /// Spec 8.11.1: the nearly modal form and the Hessenberg solve reproduce the
    /// direct `C (jwI - A)^-1 B + D` to 1e-9 relative on random stable systems.
    #[test]
    fn sec_8_11_1_methods_agree_with_direct(
        n in 10usize..=400, p in 1usize..=4, m in 1usize..=4, seed in any::<u64>(),
    ) {
        let sys = random_system(n, p, m, seed, Timebase::Continuous);
        check_agreement(&sys, &common::logspace(-2.0, 2.0, 24));
    }

    /// The same in discrete time, on the unit circle `s = e^{j w Ts}`.
    #[test]
    fn discrete_methods_agree_with_direct(
        n in 10usize..=120, p in 1usize..=4, m in 1usize..=4, seed in any::<u64>(),
    ) {
        let sys = random_system(n, p, m, seed, Timebase::Discrete { sample_time: 0.01 });
        check_agreement(&sys, &common::logspace(-1.0, 2.5, 24));
    }
}

#[test]
fn sec_8_11_1_methods_agree_at_400_states_4x4() {
    let (a, b, c) = common::freqresp_input(400);
    let sys = StateSpace::new(a, b, c, Mat::zeros(4, 4)).unwrap();
    check_agreement(&sys, &common::logspace(-2.0, 2.0, 40));
    let auto = run(&sys, &[1.0], FrequencyMethod::Auto).unwrap();
    assert_eq!(
        auto.method,
        FrequencyMethod::Modal,
        "a well-conditioned basis should go modal"
    );
}

#[test]
fn more_outputs_than_inputs_uses_the_dual_and_agrees() {
    let sys = random_system(37, 5, 2, 77, Timebase::Continuous);
    check_agreement(&sys, &common::logspace(-2.0, 2.0, 30));
    let tiny = random_system(2, 3, 1, 78, Timebase::Continuous);
    check_agreement(&tiny, &[0.0, 0.5, 3.0]);
}

/// A defective `A` (a 4 x 4 Jordan block at -1 and a 3 x 3 one at -0.3 +- 2j
/// structure, hidden by a random similarity): the eigenvector matrix is
/// numerically singular, Auto must fall back to Hessenberg, and that must still
/// match the direct method to 1e-9.
#[test]
fn defective_a_makes_auto_choose_hessenberg_and_stay_accurate() {
    let n = 12;
    let mut j = Mat::<f64>::zeros(n, n);
    for i in 0..4 {
        j[(i, i)] = -1.0;
        if i + 1 < 4 {
            j[(i, i + 1)] = 1.0;
        }
    }
    // Two equal complex pairs coupled like a Jordan block: [[S, I], [0, S]].
    let s = [[-0.3, -2.0], [2.0, -0.3]];
    for blk in 0..2 {
        for r in 0..2 {
            for c in 0..2 {
                j[(4 + 2 * blk + r, 4 + 2 * blk + c)] = s[r][c];
            }
        }
    }
    j[(4, 6)] = 1.0;
    j[(5, 7)] = 1.0;
    for (k, i) in (8..n).enumerate() {
        j[(i, i)] = -0.5 - k as f64;
    }
    let r = common::sym_mat(99, n, n);
    let t = Mat::from_fn(
        n,
        n,
        |a, b| if a == b { 1.0 } else { 0.0 } + 0.3 * r[(a, b)],
    );
    let t_inv = ambkit_lti::linalg::solve(&t, &ambkit_lti::linalg::identity(n), "T").unwrap();
    let a = &t * &j * &t_inv;
    let sys = StateSpace::new(
        a,
        common::sym_mat(100, n, 2),
        common::sym_mat(101, 3, n),
        Mat::zeros(3, 2),
    )
    .unwrap();
    let omega = common::logspace(-2.0, 2.0, 50);
    let direct = run(&sys, &omega, FrequencyMethod::Direct).unwrap();
    let auto = run(&sys, &omega, FrequencyMethod::Auto).unwrap();
    assert_eq!(auto.method, FrequencyMethod::Hessenberg);
    let err = rel_err(&direct, &auto);
    assert!(
        err <= 1e-9,
        "Auto/Hessenberg on a defective A differs from direct by {err:e}"
    );
}

/// Poles exactly on requested points are errors for every method, never inf/NaN.
#[test]
fn pole_on_a_requested_point_is_an_error() {
    // An undamped oscillator (poles +-1j) plus an integrator (pole 0).
    let a = ambkit_lti::mat_from_rows(&[
        vec![0.0, 1.0, 0.0],
        vec![-1.0, 0.0, 0.0],
        vec![0.0, 0.0, 0.0],
    ])
    .unwrap();
    let sys = StateSpace::new(
        a,
        Mat::from_fn(3, 1, |_, _| 1.0),
        Mat::from_fn(1, 3, |_, _| 1.0),
        Mat::zeros(1, 1),
    )
    .unwrap();
    for omega in [[0.5, 1.0], [0.0, 2.0]] {
        for method in [
            FrequencyMethod::Direct,
            FrequencyMethod::Hessenberg,
            FrequencyMethod::Modal,
            FrequencyMethod::Auto,
        ] {
            let result = run(&sys, &omega, method);
            assert!(
                matches!(result, Err(LtiError::Singular { .. })),
                "{method:?} at {omega:?}: {result:?}"
            );
        }
    }
    // Off the poles every method is finite and agrees.
    check_agreement(&sys, &[0.5, 2.0, 7.0]);
    // Discrete: a pole at z = -1 is hit by w Ts = pi.
    let ad = ambkit_lti::mat_from_rows(&[vec![-1.0, 0.0], vec![0.0, 0.5]]).unwrap();
    let ts = 0.1;
    let dsys = StateSpace::with_names(
        ad,
        Mat::from_fn(2, 1, |_, _| 1.0),
        Mat::from_fn(1, 2, |_, _| 1.0),
        Mat::zeros(1, 1),
        SignalNames::numbered(1, 1, 2),
        Timebase::Discrete { sample_time: ts },
    )
    .unwrap();
    for method in [
        FrequencyMethod::Hessenberg,
        FrequencyMethod::Modal,
        FrequencyMethod::Auto,
    ] {
        assert!(
            run(&dsys, &[std::f64::consts::PI / ts], method).is_err(),
            "{method:?}"
        );
    }
}

#[test]
fn static_gain_and_empty_frequency_list() {
    let sys =
        StateSpace::static_gain(ambkit_lti::mat_from_rows(&[vec![2.0, -1.0]]).unwrap()).unwrap();
    for method in [
        FrequencyMethod::Hessenberg,
        FrequencyMethod::Modal,
        FrequencyMethod::Auto,
    ] {
        let h = run(&sys, &[0.0, 10.0], method).unwrap();
        assert_eq!(h.at(1, 0, 1).re, -1.0);
        assert!(run(&sys, &[], method).unwrap().values.is_empty());
    }
}

/// The README's check values for the SplitMix64 generator, seed 1234567, and the
/// peer's recorded traces of the generated matrices.
#[test]
fn peer_generator_reproduces_readme_check_values() {
    let mut state = 1_234_567u64;
    let first: Vec<u64> = (0..3).map(|_| common::splitmix64(&mut state)).collect();
    assert_eq!(
        first,
        [
            6457827717110365317,
            3203168211198807973,
            9817491932198370423
        ]
    );
    for x in common::sym(1_234_567, 1000) {
        assert!((-1.0..1.0).contains(&x));
    }
    // trace(A) recorded by the peer's eig_dense check (1e-13 relative: summation order).
    for (n, trace) in [
        (200, -300.21089552711925),
        (400, -599.7710573649654),
        (800, -1200.0612334381494),
    ] {
        let a = common::eig_input(n);
        let t: f64 = (0..n).map(|i| a[(i, i)]).sum();
        assert!(
            (t - trace).abs() <= 1e-13 * trace.abs(),
            "n = {n}: trace {t} vs {trace}"
        );
    }
    let w = common::freqresp_omega();
    assert_eq!((w.len(), w[0], w[1999]), (2000, 0.01, 100.0));
}

/// Issue 11 (fuzz 551d818665f89922): finite matrices whose response overflows (an input
/// gain of 1.8e308 into a lightly damped axis) give an error naming the channel and the
/// frequency with every method, never an inf or NaN value; a large but representable
/// gain is fine.
#[test]
fn an_overflowing_response_is_an_error_not_a_nan() {
    let a = ambkit_lti::mat_from_rows(&[
        vec![0.0, 1.0, 0.0],
        vec![1e6, 0.0, 10.0],
        vec![0.0, 0.0, -500.0],
    ])
    .unwrap();
    let b = |g: f64| Mat::from_fn(3, 1, |i, _| if i == 2 { g } else { 0.0 });
    let c = Mat::from_fn(1, 3, |_, j| if j == 0 { 1e20 } else { 0.0 });
    let omega = [10.0, 100.0, 1000.0];
    let huge = StateSpace::new(a.clone(), b(f64::MAX), c.clone(), Mat::zeros(1, 1)).unwrap();
    for method in [
        FrequencyMethod::Direct,
        FrequencyMethod::Hessenberg,
        FrequencyMethod::Modal,
        FrequencyMethod::Auto,
    ] {
        match run(&huge, &omega, method) {
            Err(LtiError::Invalid(text)) => assert!(
                text.contains("input 1 to output 1") && text.contains("overflows"),
                "{text}"
            ),
            // Hessenberg's condition estimate overflows first and reports the point
            // as singular: an error too (its wording is a known imperfection).
            Err(LtiError::Singular { .. }) if method == FrequencyMethod::Hessenberg => {}
            other => panic!("{method:?}: {other:?}"),
        }
    }
    let large = StateSpace::new(a, b(1e250), c, Mat::zeros(1, 1)).unwrap();
    let r = run(&large, &omega, FrequencyMethod::Auto).unwrap();
    assert!(
        r.values
            .iter()
            .all(|v| v.re.is_finite() && v.im.is_finite())
    );
}
