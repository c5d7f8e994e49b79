//! Poles, invariant zeros and DC gain against hand-derived values.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use ambkit_lti::zeros::{dc_gain, poles, zeros};
use ambkit_lti::{LtiError, StateSpace, Timebase, mat_from_rows};
use faer::Mat;
use num_complex::Complex64;

fn m(rows: &[&[f64]]) -> Mat<f64> {
    mat_from_rows(&rows.iter().map(|r| r.to_vec()).collect::<Vec<_>>()).unwrap()
}

/// `T [[0,1],[-200,-30]] T^-1` etc. for a fixed non-orthogonal `T`: the realization
/// of `(s + 200) / (s^2 + 30 s + 200)` is far from canonical.
fn similar_realization() -> StateSpace {
    let a = m(&[&[0.0, 1.0], &[-200.0, -30.0]]);
    let b = m(&[&[0.0], &[1.0]]);
    let c = m(&[&[200.0, 1.0]]);
    let d = m(&[&[0.0]]);
    let t = m(&[&[2.0, -0.7], &[0.3, 1.5]]);
    let det = 2.0 * 1.5 + 0.7 * 0.3;
    let t_inv = m(&[&[1.5 / det, 0.7 / det], &[-0.3 / det, 2.0 / det]]);
    StateSpace::new(a, b, c, d)
        .unwrap()
        .transformed(&t, &t_inv)
        .unwrap()
}

fn close(a: Complex64, b: Complex64, rel: f64) -> bool {
    (a - b).norm() <= rel * b.norm().max(1.0)
}

#[test]
fn zero_of_first_order_numerator_in_similar_realization() {
    // Tolerance 1e-12 relative: one Householder step plus a 1x1 QZ.
    let sys = similar_realization();
    let z = zeros(&sys).unwrap();
    assert_eq!(z.len(), 1, "{z:?}");
    assert!(close(z[0], Complex64::new(-200.0, 0.0), 1e-12), "{z:?}");
    let mut p = poles(&sys).unwrap();
    p.sort_by(|x, y| x.re.total_cmp(&y.re));
    // s^2 + 30 s + 200 = (s + 10)(s + 20).
    assert!(close(p[0], Complex64::new(-20.0, 0.0), 1e-12), "{p:?}");
    assert!(close(p[1], Complex64::new(-10.0, 0.0), 1e-12), "{p:?}");
    // G(0) = 200 / 200.
    let g0 = dc_gain(&sys).unwrap();
    assert!((g0[(0, 0)] - 1.0).abs() < 1e-13);
}

#[test]
fn zeros_with_feedthrough() {
    // G(s) = 2 + (s + 200)/(s^2 + 30 s + 200) = (2 s^2 + 61 s + 600)/(s^2 + 30 s + 200).
    let base = similar_realization();
    let (a, b, c, _, _, _) = base.into_parts();
    let sys = StateSpace::new(a, b, c, m(&[&[2.0]])).unwrap();
    let z = zeros(&sys).unwrap();
    assert_eq!(z.len(), 2);
    // Roots of 2 s^2 + 61 s + 600: (-61 +- j sqrt(4800 - 3721)) / 4.
    let im = (4800.0_f64 - 3721.0).sqrt() / 4.0;
    let expected = [Complex64::new(-15.25, -im), Complex64::new(-15.25, im)];
    for (got, want) in z.iter().zip(&expected) {
        assert!(close(*got, *want, 1e-12), "{z:?}");
    }
}

#[test]
fn no_finite_zeros_for_pure_lag_chain() {
    // 1 / ((s+1)(s+2)(s+3)) as a chain with an output on the last state and a
    // rotation to hide the structure: relative degree 3, no finite zeros.
    let a = m(&[&[-1.0, 0.0, 0.0], &[1.0, -2.0, 0.0], &[0.0, 1.0, -3.0]]);
    let b = m(&[&[1.0], &[0.0], &[0.0]]);
    let c = m(&[&[0.0, 0.0, 1.0]]);
    let (cs, sn) = (0.6, 0.8);
    let q = m(&[&[cs, -sn, 0.0], &[sn, cs, 0.0], &[0.0, 0.0, 1.0]]);
    let q2 = m(&[&[1.0, 0.0, 0.0], &[0.0, cs, sn], &[0.0, -sn, cs]]);
    let t = &q * &q2;
    let t_inv = t.transpose().to_owned();
    let sys = StateSpace::new(a, b, c, m(&[&[0.0]]))
        .unwrap()
        .transformed(&t, &t_inv)
        .unwrap();
    assert!(zeros(&sys).unwrap().is_empty());
    assert!((dc_gain(&sys).unwrap()[(0, 0)] - 1.0 / 6.0).abs() < 1e-14);
}

#[test]
fn relative_degree_two_with_one_zero() {
    // (s + 5) / (s^3 + 6 s^2 + 11 s + 6) in controllable canonical form: CB = 0.
    let a = m(&[&[0.0, 1.0, 0.0], &[0.0, 0.0, 1.0], &[-6.0, -11.0, -6.0]]);
    let b = m(&[&[0.0], &[0.0], &[1.0]]);
    let c = m(&[&[5.0, 1.0, 0.0]]);
    let sys = StateSpace::new(a, b, c, m(&[&[0.0]])).unwrap();
    let z = zeros(&sys).unwrap();
    assert_eq!(z.len(), 1, "{z:?}");
    assert!(close(z[0], Complex64::new(-5.0, 0.0), 1e-12), "{z:?}");
}

#[test]
fn identically_zero_and_mimo_are_errors() {
    let sys = StateSpace::new(m(&[&[-1.0]]), m(&[&[0.0]]), m(&[&[1.0]]), m(&[&[0.0]])).unwrap();
    assert!(matches!(zeros(&sys), Err(LtiError::Invalid(_))));
    let mimo = StateSpace::new(
        m(&[&[-1.0]]),
        m(&[&[1.0, 1.0]]),
        m(&[&[1.0]]),
        m(&[&[0.0, 0.0]]),
    )
    .unwrap();
    assert!(matches!(zeros(&mimo), Err(LtiError::NotSiso { .. })));
}

#[test]
fn dc_gain_of_integrator_is_an_error_and_discrete_uses_i_minus_a() {
    let integ = StateSpace::new(m(&[&[0.0]]), m(&[&[1.0]]), m(&[&[1.0]]), m(&[&[0.0]])).unwrap();
    assert!(matches!(dc_gain(&integ), Err(LtiError::Singular { .. })));
    // x[k+1] = 0.5 x[k] + u, y = x: G(1) = 1 / (1 - 0.5) = 2.
    let disc = StateSpace::new(m(&[&[0.5]]), m(&[&[1.0]]), m(&[&[1.0]]), m(&[&[0.0]]))
        .unwrap()
        .with_timebase(Timebase::Discrete { sample_time: 1e-3 });
    assert!((dc_gain(&disc).unwrap()[(0, 0)] - 2.0).abs() < 1e-15);
    let disc_integ = StateSpace::new(m(&[&[1.0]]), m(&[&[1.0]]), m(&[&[1.0]]), m(&[&[0.0]]))
        .unwrap()
        .with_timebase(Timebase::Discrete { sample_time: 1e-3 });
    assert!(matches!(
        dc_gain(&disc_integ),
        Err(LtiError::Singular { .. })
    ));
}

#[test]
fn complex_zero_pairs_of_degree_six_system_under_similarity() {
    use faer::linalg::solvers::DenseSolveCore;
    // num = (s^2 + 2 s + 5)(s^2 + s + 10) = s^4 + 3 s^3 + 17 s^2 + 25 s + 50,
    // den = s^6 + 6 s^5 + 20 s^4 + 40 s^3 + 50 s^2 + 30 s + 10 (relative degree 2).
    let den = [10.0, 30.0, 50.0, 40.0, 20.0, 6.0];
    let num = [50.0, 25.0, 17.0, 3.0, 1.0, 0.0];
    let n = 6;
    let a = Mat::from_fn(n, n, |i, j| {
        if i + 1 == j {
            1.0
        } else if i == n - 1 {
            -den[j]
        } else {
            0.0
        }
    });
    let b = Mat::from_fn(n, 1, |i, _| if i == n - 1 { 1.0 } else { 0.0 });
    let c = Mat::from_fn(1, n, |_, j| num[j]);
    // A fixed, well-conditioned but dense similarity.
    let t = Mat::from_fn(n, n, |i, j| {
        if i == j {
            2.0
        } else {
            ((3 * i + 5 * j) % 7) as f64 / 7.0 - 0.4
        }
    });
    let t_inv = t.partial_piv_lu().inverse();
    let sys = StateSpace::new(a, b, c, m(&[&[0.0]]))
        .unwrap()
        .transformed(&t, &t_inv)
        .unwrap();
    let z = zeros(&sys).unwrap();
    assert_eq!(z.len(), 4, "{z:?}");
    let expected = [
        Complex64::new(-1.0, -2.0),
        Complex64::new(-1.0, 2.0),
        Complex64::new(-0.5, -(39.0_f64).sqrt() / 2.0),
        Complex64::new(-0.5, (39.0_f64).sqrt() / 2.0),
    ];
    // Tolerance 1e-10: the realization is a companion matrix (condition ~1e2-1e3).
    for want in expected {
        assert!(
            z.iter().any(|got| close(*got, want, 1e-10)),
            "{want} not in {z:?}"
        );
    }
}
