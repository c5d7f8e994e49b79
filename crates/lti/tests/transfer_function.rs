//! Transfer functions: spec 8.2.1 controllable canonical form, conversions to and from
//! state space, polynomial block algebra, poles, zeros and DC gain.
#![allow(
    clippy::unwrap_used,
    clippy::panic,
    reason = "helpers outside #[test] functions are test code too"
)]

use ambkit_lti::freqresp::evaluate;
use ambkit_lti::interconnect::FeedbackSign;
use ambkit_lti::polynomial::characteristic_polynomial;
use ambkit_lti::{LtiError, Polynomial, StateSpace, Timebase, TransferFunction, mat_from_rows};
use num_complex::Complex64;
use proptest::prelude::*;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

/// max |a_i - b_i| / max |b_i|: coefficient error relative to the polynomial's size.
fn poly_rel_err(a: &Polynomial, b: &Polynomial) -> f64 {
    let n = a.coeffs().len().max(b.coeffs().len());
    let scale = b
        .coeffs()
        .iter()
        .fold(0.0_f64, |m, x| m.max(x.abs()))
        .max(f64::MIN_POSITIVE);
    (0..n)
        .map(|p| (a.coefficient(p) - b.coefficient(p)).abs())
        .fold(0.0, f64::max)
        / scale
}

/// Both transfer functions normalized to a monic denominator, then compared coefficient-wise.
fn tf_rel_err(a: &TransferFunction, b: &TransferFunction) -> f64 {
    let (a, b) = (a.normalized(), b.normalized());
    poly_rel_err(a.numerator(), b.numerator()).max(poly_rel_err(a.denominator(), b.denominator()))
}

fn rows(m: &faer::Mat<f64>) -> Vec<Vec<f64>> {
    ambkit_lti::mat_to_rows(m)
}

#[test]
fn sec_8_2_1_controllable_canonical_form_round_trip() {
    // Spec 7.22.1: G(s) = (s + 200) / (s^2 + 30 s + 200) realizes as
    // A = [[0, 1], [-200, -30]], B = [0; 1], C = [200, 1]. Exact (tolerance 0).
    let g = TransferFunction::new(vec![1.0, 200.0], vec![1.0, 30.0, 200.0]).unwrap();
    let ss = g.to_state_space().unwrap();
    assert_eq!(rows(ss.a()), vec![vec![0.0, 1.0], vec![-200.0, -30.0]]);
    assert_eq!(rows(ss.b()), vec![vec![0.0], vec![1.0]]);
    assert_eq!(rows(ss.c()), vec![vec![200.0, 1.0]]);
    assert_eq!(rows(ss.d()), vec![vec![0.0]]);
    assert_eq!(ss.timebase(), Timebase::Continuous);

    // TF -> SS -> TF reproduces the coefficients to 1e-12 relative.
    let back = TransferFunction::from_state_space(&ss).unwrap();
    assert!(tf_rel_err(&back, &g) <= 1e-12, "{back:?}");
    assert_eq!(back.numerator().degree(), 1);
    assert_eq!(back.denominator().degree(), 2);
}

#[test]
fn sec_8_2_1_non_monic_denominator_is_normalized_first() {
    // (s + 200) / (2 s^2 + 60 s + 400) is half the spec example: same A and B,
    // C = alpha / beta_n = [100, 0.5]. Exact (tolerance 0).
    let g = TransferFunction::new(vec![1.0, 200.0], vec![2.0, 60.0, 400.0]).unwrap();
    let ss = g.to_state_space().unwrap();
    assert_eq!(rows(ss.a()), vec![vec![0.0, 1.0], vec![-200.0, -30.0]]);
    assert_eq!(rows(ss.b()), vec![vec![0.0], vec![1.0]]);
    assert_eq!(rows(ss.c()), vec![vec![100.0, 0.5]]);
}

#[test]
fn biproper_transfer_function_splits_off_feedthrough() {
    // G = (2 s^2 + 3 s + 1) / (s^2 + 30 s + 200) = 2 + (-57 s - 399) / (s^2 + 30 s + 200).
    let g = TransferFunction::new(vec![2.0, 3.0, 1.0], vec![1.0, 30.0, 200.0]).unwrap();
    let ss = g.to_state_space().unwrap();
    assert_eq!(rows(ss.d()), vec![vec![2.0]]);
    assert_eq!(rows(ss.c()), vec![vec![-399.0, -57.0]]);
    // Frequency response agrees with direct evaluation to 1e-12 relative.
    for w in [0.0, 1.0, 14.0, 300.0, 1e5] {
        let s = c(0.0, w);
        let want = g.eval(s).unwrap();
        let got = evaluate(&ss, s).unwrap()[(0, 0)];
        assert!(
            (got - want).norm() <= 1e-12 * want.norm(),
            "w = {w}: {got} vs {want}"
        );
    }
    let back = TransferFunction::from_state_space(&ss).unwrap();
    assert!(tf_rel_err(&back, &g) <= 1e-12);
}

#[test]
fn static_gain_and_improper_cases() {
    let k = TransferFunction::new(vec![6.0], vec![3.0]).unwrap();
    let ss = k.to_state_space().unwrap();
    assert_eq!(ss.states(), 0);
    assert_eq!(rows(ss.d()), vec![vec![2.0]]);

    let improper = TransferFunction::new(vec![1.0, 0.0, 0.0], vec![1.0, 1.0]).unwrap();
    assert!(!improper.is_proper());
    assert_eq!(
        improper.to_state_space(),
        Err(LtiError::Improper { num: 2, den: 1 })
    );
}

#[test]
fn discrete_timebase_is_carried_both_ways() {
    let tb = Timebase::Discrete { sample_time: 1e-4 };
    let g = TransferFunction::with_timebase(vec![0.5, 0.1], vec![1.0, -1.5, 0.7], tb).unwrap();
    let ss = g.to_state_space().unwrap();
    assert_eq!(ss.timebase(), tb);
    assert_eq!(
        TransferFunction::from_state_space(&ss).unwrap().timebase(),
        tb
    );
    // DC gain of a discrete system is G(z = 1) = 0.6 / 0.2 (tolerance 1e-15 relative).
    assert!((g.dc_gain().unwrap() - 3.0).abs() <= 1e-15 * 3.0);
}

#[test]
fn from_state_space_of_a_dense_system_matches_its_frequency_response() {
    // A dense, non-companion A with feedthrough; the transfer function must agree with
    // C (sI - A)^-1 B + D at several points to 1e-11 relative.
    let a = mat_from_rows(&[
        vec![-1.0, 2.0, 0.5, 0.0],
        vec![-3.0, -0.2, 1.0, 4.0],
        vec![0.7, -1.1, -5.0, 2.0],
        vec![0.3, 0.0, -2.5, -0.8],
    ])
    .unwrap();
    let b = mat_from_rows(&[vec![1.0], vec![-0.5], vec![0.25], vec![2.0]]).unwrap();
    let cm = mat_from_rows(&[vec![0.3, 1.0, -2.0, 0.1]]).unwrap();
    let d = mat_from_rows(&[vec![0.05]]).unwrap();
    let ss = StateSpace::new(a.clone(), b, cm, d).unwrap();
    let g = TransferFunction::from_state_space(&ss).unwrap();
    assert_eq!(g.denominator().degree(), 4);
    for s in [
        c(0.0, 0.0),
        c(0.0, 0.7),
        c(0.0, 3.0),
        c(-0.5, 10.0),
        c(0.0, 100.0),
    ] {
        let want = evaluate(&ss, s).unwrap()[(0, 0)];
        let got = g.eval(s).unwrap();
        assert!(
            (got - want).norm() <= 1e-11 * want.norm(),
            "s = {s}: {got} vs {want}"
        );
    }
    // Poles are the eigenvalues of A (1e-10 relative to the spectral radius).
    let mut eig = a.eigenvalues().unwrap();
    let poles = g.poles().unwrap();
    assert_eq!(poles.len(), 4);
    let radius = eig.iter().fold(0.0_f64, |m, z| m.max(z.norm()));
    for p in poles {
        let (k, dist) = nearest(&eig, p);
        assert!(
            dist <= 1e-10 * radius,
            "pole {p} is {dist} from the nearest eigenvalue"
        );
        eig.remove(k);
    }
}

#[test]
fn from_state_space_rejects_mimo() {
    let d = mat_from_rows(&[vec![1.0, 2.0]]).unwrap();
    let ss = StateSpace::static_gain(d).unwrap();
    assert!(matches!(
        TransferFunction::from_state_space(&ss),
        Err(LtiError::NotSiso {
            inputs: 2,
            outputs: 1,
            ..
        })
    ));
}

#[test]
fn zeros_poles_gain_round_trip() {
    // G = 3 (s + 1) / ((s + 2)(s^2 + 2 s + 5)): poles -2, -1 +- 2j, zero -1, DC gain 0.3.
    let g = TransferFunction::from_zeros_poles_gain(
        &[c(-1.0, 0.0)],
        &[c(-2.0, 0.0), c(-1.0, 2.0), c(-1.0, -2.0)],
        3.0,
    )
    .unwrap();
    assert_eq!(g.numerator().coeffs(), &[3.0, 3.0]);
    assert_eq!(g.denominator().coeffs(), &[1.0, 4.0, 9.0, 10.0]);
    assert!((g.dc_gain().unwrap() - 0.3).abs() <= 1e-15);
    assert!(g.is_proper() && g.is_strictly_proper());
    let zeros = g.zeros().unwrap();
    assert_eq!(zeros.len(), 1);
    assert!((zeros[0] - c(-1.0, 0.0)).norm() <= 1e-14);
    let mut want = vec![c(-2.0, 0.0), c(-1.0, 2.0), c(-1.0, -2.0)];
    for p in g.poles().unwrap() {
        let (k, dist) = nearest(&want, p);
        assert!(dist <= 1e-13, "pole {p}");
        want.remove(k);
    }
    // A root set that is not closed under conjugation is refused.
    assert!(TransferFunction::from_zeros_poles_gain(&[], &[c(-1.0, 1.0)], 1.0).is_err());
    // An integrator has no finite DC gain.
    let integrator = TransferFunction::new(vec![1.0], vec![1.0, 0.0]).unwrap();
    assert!(matches!(
        integrator.dc_gain(),
        Err(LtiError::Singular { .. })
    ));
    assert!(integrator.eval(c(0.0, 0.0)).is_err());
}

#[test]
fn block_algebra_by_polynomials() {
    let g = TransferFunction::new(vec![1.0, 200.0], vec![1.0, 30.0, 200.0]).unwrap();
    let h = TransferFunction::new(vec![5.0], vec![1.0, 5.0]).unwrap();
    let series = g.series(&h).unwrap();
    let parallel = g.parallel(&h).unwrap();
    let neg = g.feedback(&h, FeedbackSign::Negative).unwrap();
    let pos = g.feedback(&h, FeedbackSign::Positive).unwrap();
    // Pointwise identities, 1e-13 relative.
    for s in [c(0.0, 0.5), c(-3.0, 7.0), c(0.0, 400.0)] {
        let (gs, hs) = (g.eval(s).unwrap(), h.eval(s).unwrap());
        let checks = [
            (series.eval(s).unwrap(), gs * hs),
            (parallel.eval(s).unwrap(), gs + hs),
            (neg.eval(s).unwrap(), gs / (1.0 + gs * hs)),
            (pos.eval(s).unwrap(), gs / (1.0 - gs * hs)),
        ];
        for (got, want) in checks {
            assert!(
                (got - want).norm() <= 1e-13 * want.norm(),
                "s = {s}: {got} vs {want}"
            );
        }
    }
    let discrete = TransferFunction::with_timebase(
        vec![1.0],
        vec![1.0, -0.5],
        Timebase::Discrete { sample_time: 0.1 },
    )
    .unwrap();
    assert!(matches!(
        g.series(&discrete),
        Err(LtiError::TimebaseMismatch { .. })
    ));
}

#[test]
fn polynomial_arithmetic_and_roots() {
    let p = Polynomial::new(vec![2.0, -3.0, 0.0, 5.0]);
    let q = Polynomial::new(vec![1.0, 4.0]);
    let (quot, rem) = (&p * &q + Polynomial::new(vec![1.0])).div_rem(&q).unwrap();
    assert!(poly_rel_err(&quot, &p) <= 1e-15 && rem.coeffs() == [1.0]);
    assert_eq!(p.derivative().coeffs(), &[6.0, -6.0, 0.0]);
    assert_eq!(p.scale(0.5).coeffs(), &[1.0, -1.5, 0.0, 2.5]);
    assert_eq!((&p - &p).coeffs(), &[0.0]);
    assert_eq!(p.monic().unwrap().coeffs(), &[1.0, -1.5, 0.0, 2.5]);
    // Roots of s^2 (s - 3)(s^2 + 1): exact zeros at 0 and 1e-14 elsewhere.
    let r = Polynomial::new(vec![1.0, -3.0, 1.0, -3.0, 0.0, 0.0])
        .roots()
        .unwrap();
    assert_eq!(r.len(), 5);
    assert_eq!(r.iter().filter(|z| z.norm() == 0.0).count(), 2);
    let mut want = vec![c(3.0, 0.0), c(0.0, 1.0), c(0.0, -1.0)];
    for z in r.iter().filter(|z| z.norm() != 0.0) {
        let (k, dist) = nearest(&want, *z);
        assert!(dist <= 1e-14 * 3.0, "root {z}");
        want.remove(k);
    }
    assert!(Polynomial::zero().roots().is_err());
    assert!(Polynomial::constant(4.0).roots().unwrap().is_empty());
}

#[test]
fn characteristic_polynomial_is_exact_on_companion_forms() {
    let g = TransferFunction::new(vec![1.0], vec![1.0, 7.0, -2.0, 0.5, 11.0]).unwrap();
    let ss = g.to_state_space().unwrap();
    let p = characteristic_polynomial(ss.a()).unwrap();
    assert_eq!(p.coeffs(), g.denominator().coeffs());
}

fn nearest(set: &[Complex64], z: Complex64) -> (usize, f64) {
    set.iter()
        .enumerate()
        .map(|(k, w)| (k, (w - z).norm()))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap()
}

/// Roots: real ones and complex pairs with magnitudes in disjoint bands
/// `[2^k, 1.5 * 2^k]` (well separated), at most `n` of them.
fn separated_roots(n: usize, seeds: &[(f64, f64, bool)]) -> Vec<Complex64> {
    let mut roots = Vec::new();
    for (band, &(mag, angle, complex)) in (0i32..).zip(seeds) {
        let left = n - roots.len();
        if left == 0 {
            break;
        }
        let r = 2f64.powi(band - 2) * (1.0 + 0.5 * mag);
        if complex && left >= 2 {
            // Angle in the left half plane, away from the real axis.
            let th = std::f64::consts::PI * (0.55 + 0.4 * angle);
            roots.push(c(r * th.cos(), r * th.sin()));
            roots.push(c(r * th.cos(), -r * th.sin()));
        } else {
            roots.push(c(if angle < 0.5 { -r } else { r }, 0.0));
        }
    }
    roots
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// TF -> SS -> TF on random proper transfer functions of degree 1..=8
    /// (numerator degree 0..=n) reproduces the coefficients to 1e-12 relative, and the
    /// realization's frequency response matches G(j w) to 1e-8 relative (looser: an LU
    /// solve on a companion matrix with roots spread over 0.25..50 loses digits, the
    /// conditioning problem spec 7.22.1 answers by rescaling states).
    #[test]
    fn proper_round_trip(
        n in 1usize..=8,
        m_frac in 0.0f64..=1.0,
        pole_seeds in proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0, any::<bool>()), 8),
        zero_seeds in proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0, any::<bool>()), 8),
        gain in 0.1f64..10.0,
        lead in 0.5f64..4.0,
    ) {
        let m = ((n as f64) * m_frac).floor() as usize;
        let poles = separated_roots(n, &pole_seeds);
        let zeros = separated_roots(m, &zero_seeds);
        let num = Polynomial::from_roots(&zeros).unwrap().scale(gain * lead);
        let den = Polynomial::from_roots(&poles).unwrap().scale(lead);
        let g = TransferFunction::from_polynomials(num, den, Timebase::Continuous).unwrap();
        let ss = g.to_state_space().unwrap();
        prop_assert_eq!(ss.states(), g.denominator().degree());
        let back = TransferFunction::from_state_space(&ss).unwrap();
        let err = tf_rel_err(&back, &g);
        prop_assert!(err <= 1e-12, "relative coefficient error {err:e} for {g:?} -> {back:?}");
        for w in [0.1, 1.0, 10.0] {
            let s = c(0.0, w);
            let want = g.eval(s).unwrap();
            let got = evaluate(&ss, s).unwrap()[(0, 0)];
            prop_assert!((got - want).norm() <= 1e-8 * want.norm(), "w = {w}: {got} vs {want}");
        }
    }

    /// from_roots then roots recovers a well-separated root set to 1e-9 relative.
    #[test]
    fn roots_round_trip(
        n in 1usize..=8,
        seeds in proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0, any::<bool>()), 8),
    ) {
        let want = separated_roots(n, &seeds);
        let p = Polynomial::from_roots(&want).unwrap();
        let mut left = want.clone();
        for z in p.roots().unwrap() {
            let (k, dist) = nearest(&left, z);
            prop_assert!(dist <= 1e-9 * left[k].norm(), "root {z} vs {}", left[k]);
            left.remove(k);
        }
        prop_assert!(left.is_empty());
    }
}

/// Issue 11, item 1: `lti eig` on a transfer function with 200 002 denominator
/// coefficients allocated a 320 GB companion matrix; the realization is refused
/// with the estimate and the limit (order limit about 32 700 at 8 GiB).
#[test]
fn issue_11_huge_order_realization_is_refused_with_the_estimate() {
    let mut den = vec![1.0; 200_002];
    den[0] = 1.0;
    let tf = TransferFunction::new(vec![1.0], den).unwrap();
    let err = tf.to_state_space().unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, LtiError::TooLarge { .. }), "{err:?}");
    assert!(text.contains("order 200001"), "{text}");
    assert!(text.contains("320 GB"), "{text}");
    assert!(text.contains("8.59 GB"), "{text}");
    // Just below the limit still realizes (no allocation of the big size is tried here).
    let small = TransferFunction::new(vec![1.0], vec![1.0; 101]).unwrap();
    assert_eq!(small.to_state_space().unwrap().states(), 100);
}
