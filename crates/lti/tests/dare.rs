//! The discrete algebraic Riccati equation and the discrete LQR: scalar closed
//! form, a rotated decoupled case, the cross term, the continuous limit of a
//! zero-order-hold discretization and the errors.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use ambkit_lti::discretize::{DiscretizationMethod, discretize};
use ambkit_lti::lqr::{dare, dare_with_stats, dlqr, dlqr_system, lqr};
use ambkit_lti::{LtiError, StateSpace, mat_from_rows};
use faer::Mat;
use faer::linalg::solvers::DenseSolveCore;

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

/// `A^T X A - X - (A^T X B + N) (R + B^T X B)^-1 (B^T X A + N^T) + Q`, written
/// out directly (independent of the solver's own residual).
fn residual(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
    n: Option<&Mat<f64>>,
    x: &Mat<f64>,
) -> Mat<f64> {
    let mut axb = a.transpose() * x * b;
    if let Some(n) = n {
        axb += n;
    }
    let s_inv = (r + b.transpose() * x * b).partial_piv_lu().inverse();
    a.transpose() * x * a - x - &axb * &s_inv * axb.transpose() + q
}

/// Scalar closed form: `x+ = a x + b u`, `J = sum q x^2 + r u^2`; `X` is the
/// positive root of `b^2 X^2 + (r - a^2 r - q b^2) X - q r = 0` and
/// `K = a b X / (r + b^2 X)`. Tolerance 1e-12 relative.
#[test]
fn scalar_closed_form() {
    for (a, b, q, r) in [
        (1.2f64, 0.5f64, 2.0f64, 0.3f64),
        (0.5, 1.0, 1.0, 1.0),
        (-3.0, 0.1, 1e-2, 10.0),
    ] {
        let c1 = r - a * a * r - q * b * b;
        let want = (-c1 + (c1 * c1 + 4.0 * b * b * q * r).sqrt()) / (2.0 * b * b);
        let k_want = a * b * want / (r + b * b * want);
        let res = dlqr(&m(&[&[a]]), &m(&[&[b]]), &m(&[&[q]]), &m(&[&[r]]), None).unwrap();
        let x = res.riccati[(0, 0)];
        assert!((x - want).abs() <= 1e-12 * want, "{a} {b}: {x} vs {want}");
        assert!(
            (res.gain[(0, 0)] - k_want).abs() <= 1e-12 * k_want.abs(),
            "{} vs {k_want}",
            res.gain[(0, 0)]
        );
        let pole = a - b * k_want;
        assert!((res.closed_loop_eigenvalues[0].re - pole).abs() < 1e-12);
        assert!(pole.abs() < 1.0);
        assert!(res.residual <= 1e-14, "{}", res.residual);
    }
}

/// Two decoupled scalar problems (one unstable, one stable) turned by an
/// orthogonal `T`: `X' = T X T^T` with the scalar closed forms on the
/// diagonal of `X`. Tolerance 1e-11 relative to `||X||`.
#[test]
fn rotated_decoupled_case_is_hand_checkable() {
    let scalar = |a: f64, b: f64, q: f64, r: f64| {
        let c1 = r - a * a * r - q * b * b;
        (-c1 + (c1 * c1 + 4.0 * b * b * q * r).sqrt()) / (2.0 * b * b)
    };
    let (x1, x2) = (scalar(1.1, 1.0, 1.0, 2.0), scalar(0.5, 1.0, 3.0, 2.0));
    let (c, s) = (0.6, 0.8);
    let t = m(&[&[c, -s], &[s, c]]);
    let a = &t * m(&[&[1.1, 0.0], &[0.0, 0.5]]) * t.transpose();
    let b = &t * m(&[&[1.0, 0.0], &[0.0, 1.0]]);
    let q = &t * m(&[&[1.0, 0.0], &[0.0, 3.0]]) * t.transpose();
    let q = Mat::from_fn(2, 2, |i, j| 0.5 * (q[(i, j)] + q[(j, i)]));
    let r = m(&[&[2.0, 0.0], &[0.0, 2.0]]);
    let x = dare(&a, &b, &q, &r, None).unwrap();
    let want = &t * m(&[&[x1, 0.0], &[0.0, x2]]) * t.transpose();
    assert!(
        fro(&(&x - &want)) <= 1e-11 * fro(&want),
        "{x:?} vs {want:?}"
    );
}

/// With a cross weight `N` the solution satisfies the full equation with `N`
/// (residual below 1e-10 of `||X||`), and the gain is
/// `(R + B^T X B)^-1 (B^T X A + N^T)`.
#[test]
fn cross_term_satisfies_the_full_equation() {
    let a = m(&[&[1.02, 0.01, 0.0], &[0.3, 0.98, 0.05], &[0.0, -0.2, 1.1]]);
    let b = m(&[&[0.0, 0.1], &[0.01, 0.0], &[0.02, 0.05]]);
    let q = m(&[&[2.0, 0.1, 0.0], &[0.1, 1.0, 0.0], &[0.0, 0.0, 0.5]]);
    let r = m(&[&[1.0, 0.2], &[0.2, 0.5]]);
    let n = m(&[&[0.1, 0.0], &[0.0, 0.05], &[0.02, 0.0]]);
    let res = dlqr(&a, &b, &q, &r, Some(&n)).unwrap();
    let x = &res.riccati;
    let err = fro(&residual(&a, &b, &q, &r, Some(&n), x));
    assert!(err <= 1e-10 * fro(x), "{err:e}");
    let s = r.clone() + b.transpose() * x * &b;
    let k = s.partial_piv_lu().inverse() * (b.transpose() * x * &a + n.transpose());
    assert!(fro(&(&k - &res.gain)) <= 1e-10 * fro(&k));
    assert!(res.closed_loop_eigenvalues.iter().all(|l| l.norm() < 1.0));
    // Without the cross term the answer differs.
    let plain = dlqr(&a, &b, &q, &r, None).unwrap();
    assert!(fro(&(&plain.gain - &res.gain)) > 1e-3 * fro(&k));
}

/// The continuous limit: for the zero-order-hold discretization at `h` and the
/// sampled cost `Q h`, `R h`, the discrete Riccati solution and gain tend to
/// the continuous ones (CARE) as `h -> 0`, with an error of order `h`: below
/// 1 % at `h = 1e-3` s for poles of a few rad/s, and about ten times smaller
/// at `h = 1e-4` s (ratio checked within 5-20).
#[test]
fn zoh_dlqr_tends_to_the_continuous_lqr() {
    // An unstable pendulum-like plant with two inputs.
    let a = m(&[&[0.0, 1.0, 0.0], &[4.0, -0.5, 1.0], &[0.0, 0.0, -2.0]]);
    let b = m(&[&[0.0, 0.0], &[1.0, 0.0], &[0.0, 2.0]]);
    let q = m(&[&[10.0, 0.0, 0.0], &[0.0, 1.0, 0.0], &[0.0, 0.0, 1.0]]);
    let r = m(&[&[0.5, 0.0], &[0.0, 1.0]]);
    let c = lqr(&a, &b, &q, &r, None).unwrap();
    let sys = StateSpace::new(a.clone(), b.clone(), Mat::zeros(1, 3), Mat::zeros(1, 2)).unwrap();
    let mut errors = Vec::new();
    for h in [1e-3, 1e-4] {
        let d = discretize(&sys, h, DiscretizationMethod::ZeroOrderHold)
            .unwrap()
            .to_state_space()
            .unwrap();
        let res = dlqr_system(&d, &(&q * h), &(&r * h), None).unwrap();
        let ek = fro(&(&res.gain - &c.gain)) / fro(&c.gain);
        // X_d of the sampled cost tends to X_c itself.
        let ex = fro(&(&res.riccati - &c.riccati)) / fro(&c.riccati);
        println!(
            "h {h:e}: gain {ek:e}, Riccati {ex:e}, {} doubling steps",
            res.iterations
        );
        assert!(ek < 1e-2 && ex < 1e-2, "h {h}: {ek:e} {ex:e}");
        // Discrete poles map to the continuous ones: z = e^(s h).
        for z in &res.closed_loop_eigenvalues {
            let s = z.ln() / h;
            let nearest = c
                .closed_loop_eigenvalues
                .iter()
                .map(|l| (l - s).norm() / l.norm())
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < 2e-2, "{s}");
        }
        errors.push(ek);
    }
    let ratio = errors[0] / errors[1];
    assert!(ratio > 5.0 && ratio < 20.0, "{ratio}");
}

/// A singular `A` (a deadbeat-able chain) needs no inverse: `X` satisfies the
/// equation to 1e-12 relative and the closed loop is inside the unit circle.
#[test]
fn singular_a_is_fine() {
    let a = m(&[&[0.0, 1.0], &[0.0, 0.0]]);
    let b = m(&[&[0.0], &[1.0]]);
    let q = m(&[&[1.0, 0.0], &[0.0, 0.0]]);
    let r = m(&[&[1e-3]]);
    let (x, rel, steps) = dare_with_stats(&a, &b, &q, &r, None).unwrap();
    assert!(rel <= 1e-12, "{rel:e}");
    assert!(fro(&residual(&a, &b, &q, &r, None, &x)) <= 1e-12 * fro(&x));
    assert!(steps >= 1);
}

/// Errors name the problem: an unstabilizable pair, a non-symmetric `Q`, an
/// indefinite `R`, wrong shapes and a continuous system for `dlqr_system`.
#[test]
fn bad_problems_are_errors() {
    // The unstable mode 2 is not reachable from the input.
    let a = m(&[&[2.0, 0.0], &[0.0, 0.5]]);
    let b = m(&[&[0.0], &[1.0]]);
    let q = m(&[&[1.0, 0.0], &[0.0, 1.0]]);
    let r = m(&[&[1.0]]);
    let e = dlqr(&a, &b, &q, &r, None).unwrap_err().to_string();
    assert!(e.contains("stabiliz"), "{e}");
    let bad_q = m(&[&[1.0, 0.5], &[0.0, 1.0]]);
    let e = dare(&a, &b, &bad_q, &r, None).unwrap_err().to_string();
    assert!(e.contains("symmetric"), "{e}");
    let e = dare(&a, &b, &q, &m(&[&[-1.0]]), None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("positive definite"), "{e}");
    assert!(matches!(
        dare(&a, &m(&[&[1.0, 0.0]]), &q, &r, None),
        Err(LtiError::Dimension { name: "B", .. })
    ));
    let cont = StateSpace::new(a.clone(), b.clone(), Mat::zeros(1, 2), Mat::zeros(1, 1)).unwrap();
    let e = dlqr_system(&cont, &q, &r, None).unwrap_err().to_string();
    assert!(e.contains("discrete"), "{e}");
}
