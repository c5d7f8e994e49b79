//! Discretization and difference equations against spec 7.17-7.22.1.
//!
//! Printed values are checked "to the printed digits": the exact value must lie
//! within half a unit of the last printed digit. Where it does not, the test
//! asserts the exact value, shows the printed one beside it, and the case is
//! listed in docs/errata.md.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use ambkit_lti::difference_equation::{
    DifferenceEquation, difference_equation, tustin_polynomials,
};
use ambkit_lti::discretize::{Discretization, DiscretizationMethod, discretize, rescale_states};
use ambkit_lti::eigen::eigenvalues;
use ambkit_lti::linalg::{solve_complex, to_complex};
use ambkit_lti::time_response::{SimulationOptions, simulate};
use ambkit_lti::{StateSpace, TransferFunction, mat_from_rows};
use faer::Mat;
use num_complex::Complex64;
use proptest::prelude::*;

/// G(s) = (s + 200) / (s^2 + 30 s + 200) of spec 7.19.
fn spec_tf() -> TransferFunction {
    TransferFunction::new(vec![1.0, 200.0], vec![1.0, 30.0, 200.0]).unwrap()
}

/// The realization of G(s) given in spec 7.22.1.
fn spec_ss() -> StateSpace {
    StateSpace::new(
        mat_from_rows(&[vec![0.0, 1.0], vec![-200.0, -30.0]]).unwrap(),
        mat_from_rows(&[vec![0.0], vec![1.0]]).unwrap(),
        mat_from_rows(&[vec![200.0, 1.0]]).unwrap(),
        Mat::zeros(1, 1),
    )
    .unwrap()
}

/// True when `exact` rounds to `printed` at the printed digit `unit` (e.g. 1e-7
/// for 1.9970025): |exact - printed| <= unit / 2, with a hair of slack for binary.
fn rounds_to(exact: f64, printed: f64, unit: f64) -> bool {
    (exact - printed).abs() <= 0.5 * unit * (1.0 + 1e-9)
}

fn assert_printed(what: &str, exact: f64, printed: f64, unit: f64) {
    assert!(
        rounds_to(exact, printed, unit),
        "{what}: exact {exact:.10e} does not round to printed {printed:e}"
    );
}

/// Coefficients from spec 7.18 step 7 must equal the exact rationals to a few ulps.
fn assert_close(what: &str, got: f64, want: f64) {
    assert!(
        (got - want).abs() <= 4.0 * f64::EPSILON * want.abs(),
        "{what}: {got:e} vs {want:e}"
    );
}

/// Roots of z^2 + p z + q (real coefficients).
fn quadratic_roots(p: f64, q: f64) -> [Complex64; 2] {
    let disc = Complex64::new(p * p - 4.0 * q, 0.0).sqrt();
    [(-p + disc) / 2.0, (-p - disc) / 2.0]
}

/// Step response from rest of a 7.18 recursion to a constant input of 1.
fn step_of(de: &DifferenceEquation, samples: usize) -> Vec<f64> {
    de.simulate(&vec![1.0; samples])
}

#[test]
fn sec_7_19_tustin_difference_equation() {
    let tau = 1e-4;
    // 2/tau rounds to exactly 20000 in binary, so the integer arithmetic below is exact.
    assert_eq!(2.0 / tau, 20000.0);
    let raw = tustin_polynomials(&spec_tf(), tau, None).unwrap();
    // Step 3 expands to 4e8 (z^2-2z+1) + 6e5 (z^2-1) + 200 (z+1)^2 = 400600200 z^2 - ...;
    // the printed step 4 has both sides divided by 100 (a valid scaling, not an error).
    assert_eq!(raw.alpha, vec![400600200.0, -799999600.0, 399400200.0]);
    assert_eq!(raw.beta, vec![20200.0, 400.0, -19800.0]);
    let alpha_printed = [4006002.0, -7999996.0, 3994002.0];
    let beta_printed = [202.0, 4.0, -198.0];
    for (got, printed) in raw.alpha.iter().zip(alpha_printed) {
        assert_eq!(got / 100.0, printed, "alpha (step 4, exact)");
    }
    for (got, printed) in raw.beta.iter().zip(beta_printed) {
        assert_eq!(got / 100.0, printed, "beta (step 4, exact)");
    }

    let de = raw.delayed_causal().unwrap();
    assert_eq!(de.order(), 2);
    let a_n = 4006002.0;
    // Exact rationals of step 7 (tolerance 4 ulp).
    assert_close("y(t-tau)", de.output_coeffs[0], 7999996.0 / a_n);
    assert_close("y(t-2tau)", de.output_coeffs[1], -3994002.0 / a_n);
    assert_close("x(t-tau)", de.input_coeffs[0], 202.0 / a_n);
    assert_close("x(t-2tau)", de.input_coeffs[1], 4.0 / a_n);
    assert_close("x(t-3tau)", de.input_coeffs[2], -198.0 / a_n);
    // To the printed digits.
    assert_printed("y(t-tau)", de.output_coeffs[0], 1.9970025, 1e-7);
    assert_printed("y(t-2tau)", de.output_coeffs[1], -0.9970045, 1e-7);
    assert_printed("x(t-tau)", de.input_coeffs[0], 5.042e-5, 1e-8);
    assert_printed("x(t-2tau)", de.input_coeffs[1], 0.100e-5, 1e-8);
    // Erratum: printed -4.942e-5 is truncated; -198/4006002 = -4.942584e-5 rounds to -4.943e-5.
    assert!(
        !rounds_to(de.input_coeffs[2], -4.942e-5, 1e-8),
        "printed -4.942e-5 would round correctly"
    );
    assert_printed(
        "x(t-3tau) (printed -4.942e-5)",
        de.input_coeffs[2],
        -4.943e-5,
        1e-8,
    );
    assert!(rounds_to(de.input_coeffs[2], -4.9426e-5, 1e-9));
}

#[test]
fn sec_7_20_tau_1e3_difference_equation() {
    let tau = 1e-3;
    assert_eq!(2.0 / tau, 2000.0);
    let raw = tustin_polynomials(&spec_tf(), tau, None).unwrap();
    assert_eq!(raw.alpha, vec![4060200.0, -7999600.0, 3940200.0]);
    assert_eq!(raw.beta, vec![2200.0, 400.0, -1800.0]);
    let de = raw.delayed_causal().unwrap();
    let a_n = 4060200.0;
    assert_close("y(t-tau)", de.output_coeffs[0], 7999600.0 / a_n);
    assert_close("y(t-2tau)", de.output_coeffs[1], -3940200.0 / a_n);
    assert_close("x(t-tau)", de.input_coeffs[0], 2200.0 / a_n);
    assert_close("x(t-2tau)", de.input_coeffs[1], 400.0 / a_n);
    assert_close("x(t-3tau)", de.input_coeffs[2], -1800.0 / a_n);
    assert_printed("y(t-tau)", de.output_coeffs[0], 1.9702, 1e-4);
    assert_printed("y(t-2tau)", de.output_coeffs[1], -0.9704, 1e-4);
    assert_printed("x(t-tau)", de.input_coeffs[0], 5.42e-4, 1e-6);
    // 400/4060200 = 0.98517e-4: "0.99e-4" is right to its two printed digits.
    assert_printed("x(t-2tau)", de.input_coeffs[1], 0.99e-4, 1e-6);
    // Erratum: printed -4.43e-5; exact -1800/4060200 = -4.4333e-4 (exponent off by one).
    assert!(
        !rounds_to(de.input_coeffs[2], -4.43e-5, 1e-7),
        "printed -4.43e-5 is not the coefficient"
    );
    assert_printed(
        "x(t-3tau) (printed -4.43e-5)",
        de.input_coeffs[2],
        -4.43e-4,
        1e-6,
    );
    // Both poles are inside the unit circle ("which is stable").
    let [z1, z2] = quadratic_roots(-de.output_coeffs[0], -de.output_coeffs[1]);
    assert!(z1.norm() < 1.0 && z2.norm() < 1.0);
}

#[test]
fn sec_7_20_truncated_coefficients_put_a_pole_at_z_1() {
    // The truncated recursion printed in 7.20.
    let truncated = DifferenceEquation {
        output_coeffs: vec![1.9970, -0.9970],
        input_coeffs: vec![5.04e-5, 0.10e-5, -4.94e-5],
        ts: 1e-4,
    };
    // "y + 0.997 y - 1.997 y = 0 y = 0.2e-5 x": the characteristic polynomial vanishes at z = 1.
    let at_one = truncated.characteristic_polynomial().eval_real(1.0);
    assert!(
        at_one.abs() < 1e-15,
        "char. polynomial at z = 1: {at_one:e}"
    );
    let input_sum: f64 = truncated.input_coeffs.iter().sum();
    assert!((input_sum - 0.2e-5).abs() < 1e-18);
    // So a constant input makes y ramp: per-sample increment -> 0.2e-5 / (1 - 0.997).
    let y = step_of(&truncated, 40_000);
    let slope = y[39_999] - y[39_998];
    assert!(
        (slope - 0.2e-5 / 0.003).abs() < 1e-9,
        "ramp slope {slope:e}"
    );
    assert!(y[39_999] > 20.0, "y keeps growing: {}", y[39_999]);

    // The exact coefficients are stable: poles are the Tustin images of s = -10, -20.
    let exact = difference_equation(&spec_tf(), 1e-4, None).unwrap();
    let [z1, z2] = quadratic_roots(-exact.output_coeffs[0], -exact.output_coeffs[1]);
    let map = |s: f64| (1.0 + s * 0.5e-4) / (1.0 - s * 0.5e-4);
    let (hi, lo) = (z1.re.max(z2.re), z1.re.min(z2.re));
    assert!(z1.im == 0.0 && z2.im == 0.0);
    assert!(
        (hi - map(-10.0)).abs() < 1e-12 && (lo - map(-20.0)).abs() < 1e-12,
        "{hi} {lo}"
    );
    assert!(hi < 1.0);
    // ...and settle at the DC gain G(0) = 1 (Tustin maps s = 0 to z = 1, keeping DC).
    let y = step_of(&exact, 40_000);
    assert!((y[39_999] - 1.0).abs() < 1e-9, "final value {}", y[39_999]);
}

#[test]
fn sec_7_21_delta_form_printed_recursion_is_wrong() {
    // Direct recursion with the exact tau = 1e-4 coefficients.
    let de = difference_equation(&spec_tf(), 1e-4, None).unwrap();
    let (a1, a2) = (de.output_coeffs[0], de.output_coeffs[1]);
    let b = &de.input_coeffs;
    // delta(t) = y(t) - y(t - tau) = (a1 + a2 - 1) y(t - tau) - a2 delta(t - tau) + inputs.
    // The printed "-2e-6" is a1 + a2 - 1 = -8/4006002, but it belongs on y(t - tau);
    // delta(t - tau) carries -a2 = 0.9970045.
    assert!(((a1 + a2 - 1.0) - (-8.0 / 4006002.0)).abs() < 1e-15);
    assert!(rounds_to(a1 + a2 - 1.0, -2e-6, 1e-7));
    let n = 40_000;
    let x = vec![1.0; n];
    let direct = de.simulate(&x);
    let run = |coef_y: f64, coef_delta: f64| -> Vec<f64> {
        let (mut y, mut d) = (vec![0.0; n], vec![0.0; n]);
        for t in 0..n {
            let past = |v: &Vec<f64>, k: usize| if t >= k { v[t - k] } else { 0.0 };
            let xin = |k: usize| if t >= k { x[t - k] } else { 0.0 };
            d[t] = coef_y * past(&y, 1)
                + coef_delta * past(&d, 1)
                + b[0] * xin(1)
                + b[1] * xin(2)
                + b[2] * xin(3);
            y[t] = past(&y, 1) + d[t];
        }
        y
    };
    let corrected = run(a1 + a2 - 1.0, -a2);
    let worst = direct
        .iter()
        .zip(&corrected)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-10, "corrected delta form differs by {worst:e}");
    // The printed form (-2e-6 on delta(t - tau), nothing on y(t - tau)) never settles.
    let printed = run(0.0, -2e-6);
    assert!((direct[n - 1] - 1.0).abs() < 1e-9);
    assert!(
        printed[n - 1] > 0.05,
        "printed form ends at {}",
        printed[n - 1]
    );
    let slope = printed[n - 1] - printed[n - 2];
    assert!(
        slope > 1e-6,
        "printed form keeps ramping ({slope:e} per sample)"
    );
}

#[test]
fn sec_7_17_backward_difference_first_order_filter() {
    // y(t) = y(t-tau)/(1 + b tau) + a tau/(1 + b tau) x(t - tau) reaches a/b for a step.
    let (a, b, tau) = (50.0, 10.0, 1e-3);
    let de = DifferenceEquation {
        output_coeffs: vec![1.0 / (1.0 + b * tau)],
        input_coeffs: vec![a * tau / (1.0 + b * tau)],
        ts: tau,
    };
    let y = step_of(&de, 20_000);
    assert!((y[19_999] - a / b).abs() < 1e-9);
}

#[test]
fn sec_7_22_1_tustin_state_space_phi_v() {
    let tau = 1e-4;
    let disc = discretize(&spec_ss(), tau, DiscretizationMethod::TUSTIN).unwrap();
    let det = 1.0015005; // det(I - 0.5 tau A) = 1.0015 + 5e-7
    let (phi, v) = (&disc.phi, &disc.gamma);
    // Exact entries (tolerance 1e-15 absolute, all entries are O(1) or smaller).
    let want_phi = [
        [1.0014995 / det, 1e-4 / det],
        [-0.02 / det, 0.9984995 / det],
    ];
    for i in 0..2 {
        for j in 0..2 {
            assert!(
                (phi[(i, j)] - want_phi[i][j]).abs() < 1e-15,
                "Phi[{i}][{j}]"
            );
        }
    }
    assert!((v[(0, 0)] - 5e-9 / det).abs() < 1e-22);
    assert!((v[(1, 0)] - 1e-4 / det).abs() < 1e-18);
    // Printed Phi = [[1, 0.00009985], [-0.01997, 0.997]]: every digit right.
    // "1" read at the 4 significant digits of its neighbours (0.997): exact 0.999999.
    assert_printed("Phi11", phi[(0, 0)], 1.0, 1e-3);
    assert_printed("Phi12", phi[(0, 1)], 0.00009985, 1e-8);
    assert_printed("Phi21", phi[(1, 0)], -0.01997, 1e-5);
    assert_printed("Phi22", phi[(1, 1)], 0.997, 1e-3);
    // Printed V = 1e-4 [0.00004995; 0.9985]. The second is right; the first is not:
    // 5e-5 / 1.0015005 = 4.99251e-5 (so "4.995e-9 u(t)" should read 4.9925e-9).
    assert_printed("V2 / 1e-4", v[(1, 0)] / 1e-4, 0.9985, 1e-4);
    assert!(
        !rounds_to(v[(0, 0)] / 1e-4, 0.00004995, 1e-8),
        "printed V1 would be right"
    );
    assert_printed(
        "V1 / 1e-4 (printed 0.00004995)",
        v[(0, 0)] / 1e-4,
        0.000049925,
        1e-9,
    );
    assert_printed("V1 (printed 4.995e-9)", v[(0, 0)], 4.9925e-9, 1e-13);
    assert_printed("V2", v[(1, 0)], 9.985e-5, 1e-8);
    // y = 200 x0 + x1: C is unchanged in the common form.
    assert_eq!(disc.c[(0, 0)], 200.0);
    assert_eq!(disc.c[(0, 1)], 1.0);

    // Rescaled realization x0_hat = 14.142 x0.
    let hat = rescale_states(&disc, &[14.142, 1.0]).unwrap();
    assert_printed("Phi_hat11", hat.phi[(0, 0)], 1.0, 1e-3);
    assert_printed("Phi_hat12", hat.phi[(0, 1)], 0.001412, 1e-6);
    assert_printed("Phi_hat21", hat.phi[(1, 0)], -0.001412, 1e-6);
    assert_printed("Phi_hat22", hat.phi[(1, 1)], 0.997, 1e-3);
    assert_printed("V_hat2", hat.gamma[(1, 0)], 9.985e-5, 1e-8);
    assert_printed("C_hat1", hat.c[(0, 0)], 14.142, 1e-3);
    assert_eq!(hat.c[(0, 1)], 1.0);
    // Erratum: printed 7.064e-8 is 14.142 x the misprinted 4.995e-9; exact 14.142 x 4.99251e-9 = 7.0604e-8.
    assert!(
        !rounds_to(hat.gamma[(0, 0)], 7.064e-8, 1e-11),
        "printed V_hat1 would be right"
    );
    assert!(rounds_to(14.142 * 4.995e-9, 7.064e-8, 1e-11));
    assert_printed(
        "V_hat1 (printed 7.064e-8)",
        hat.gamma[(0, 0)],
        7.060e-8,
        1e-11,
    );
    // The rescaling is a similarity: same step response.
    let u = vec![vec![1.0; 500]];
    let opts = SimulationOptions::default();
    let y = simulate(&disc.to_state_space().unwrap(), &u, &opts).unwrap();
    let y_hat = simulate(&hat.to_state_space().unwrap(), &u, &opts).unwrap();
    for (p, q) in y.outputs[0].iter().zip(&y_hat.outputs[0]) {
        assert!((p - q).abs() <= 1e-13 * p.abs().max(1e-6));
    }
}

/// `C (z I - A)^-1 B + D` at complex z (or s).
fn freq(a: &Mat<f64>, b: &Mat<f64>, c: &Mat<f64>, d: &Mat<f64>, z: Complex64) -> Mat<Complex64> {
    let n = a.nrows();
    let zi_a = Mat::from_fn(
        n,
        n,
        |i, j| if i == j { z } else { Complex64::new(0.0, 0.0) } - a[(i, j)],
    );
    let x = solve_complex(&zi_a, &to_complex(b), "zI - A").unwrap();
    &to_complex(c) * &x + to_complex(d)
}

fn mimo() -> StateSpace {
    StateSpace::new(
        mat_from_rows(&[
            vec![-1.0, 2.0, 0.0],
            vec![-3.0, -0.5, 1.0],
            vec![0.5, 0.0, -4.0],
        ])
        .unwrap(),
        mat_from_rows(&[vec![1.0, 0.0], vec![0.0, 2.0], vec![1.0, -1.0]]).unwrap(),
        mat_from_rows(&[vec![1.0, 0.0, 1.0], vec![0.0, 3.0, -1.0]]).unwrap(),
        mat_from_rows(&[vec![0.5, 0.0], vec![0.0, -0.2]]).unwrap(),
    )
    .unwrap()
}

#[test]
fn bilinear_preserves_the_transfer_function_and_tustin_forms_relate_to_it() {
    let sys = mimo();
    let tau = 0.05;
    for prewarp in [None, Some(7.0)] {
        let k = prewarp.map_or(2.0 / tau, |w: f64| w / (0.5 * w * tau).tan());
        let bil = discretize(&sys, tau, DiscretizationMethod::Bilinear { prewarp }).unwrap();
        let common = discretize(&sys, tau, DiscretizationMethod::Tustin { prewarp }).unwrap();
        let delayed = discretize(
            &sys,
            tau,
            DiscretizationMethod::TustinDelayedInput { prewarp },
        )
        .unwrap()
        .to_state_space()
        .unwrap();
        for z in [
            Complex64::new(0.3, 0.8),
            Complex64::new(-0.7, 0.1),
            Complex64::from_polar(1.0, 0.4),
        ] {
            let s = k * (z - 1.0) / (z + 1.0);
            let hc = freq(sys.a(), sys.b(), sys.c(), sys.d(), s);
            let hb = freq(&bil.phi, &bil.gamma, &bil.c, &bil.d, z);
            let hcom = freq(&common.phi, &common.gamma, &common.c, &Mat::zeros(2, 2), z);
            let hdel = freq(delayed.a(), delayed.b(), delayed.c(), &Mat::zeros(2, 2), z);
            let hc_strict = &hc - to_complex(sys.d());
            for i in 0..2 {
                for j in 0..2 {
                    let scale = hc[(i, j)].norm().max(1.0);
                    // Exact: H_d(z) = H_c(k (z-1)/(z+1)), tolerance 1e-12 relative.
                    assert!((hb[(i, j)] - hc[(i, j)]).norm() < 1e-12 * scale);
                    // Delayed-input form: z^-1 times the strictly proper part.
                    assert!((hdel[(i, j)] - hc_strict[(i, j)] / z).norm() < 1e-12 * scale);
                    // Common form: 2/(z+1) times the strictly proper part.
                    assert!(
                        (hcom[(i, j)] - hc_strict[(i, j)] * 2.0 / (z + 1.0)).norm() < 1e-12 * scale
                    );
                }
            }
        }
    }
}

#[test]
fn prewarped_bilinear_is_exact_on_the_unit_circle_at_the_prewarp_frequency() {
    let sys = mimo();
    let (tau, w) = (0.1, 12.0);
    let bil = discretize(
        &sys,
        tau,
        DiscretizationMethod::Bilinear { prewarp: Some(w) },
    )
    .unwrap();
    let hc = freq(sys.a(), sys.b(), sys.c(), sys.d(), Complex64::new(0.0, w));
    let hd = freq(
        &bil.phi,
        &bil.gamma,
        &bil.c,
        &bil.d,
        Complex64::from_polar(1.0, w * tau),
    );
    assert!((&hc - &hd).norm_max() < 1e-12);
    // Without prewarping the same point is off (frequency warping).
    let plain = discretize(&sys, tau, DiscretizationMethod::BILINEAR).unwrap();
    let hp = freq(
        &plain.phi,
        &plain.gamma,
        &plain.c,
        &plain.d,
        Complex64::from_polar(1.0, w * tau),
    );
    assert!((&hc - &hp).norm_max() > 1e-3);
}

#[test]
fn tustin_delayed_input_realization_matches_the_7_18_difference_equation() {
    // Both are z^-1 G(2/tau (z-1)/(z+1)); from rest they give identical outputs.
    let tau = 1e-3;
    let de = difference_equation(&spec_tf(), tau, None).unwrap();
    let disc = discretize(&spec_ss(), tau, DiscretizationMethod::TUSTIN_DELAYED_INPUT).unwrap();
    let ss = disc.to_state_space().unwrap();
    let x: Vec<f64> = (0..3000)
        .map(|k| (0.013 * k as f64).sin() + if k > 100 { 1.0 } else { 0.0 })
        .collect();
    let y_de = de.simulate(&x);
    let y_ss = simulate(&ss, std::slice::from_ref(&x), &SimulationOptions::default()).unwrap();
    let worst = y_de
        .iter()
        .zip(&y_ss.outputs[0])
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-12, "max difference {worst:e}");
    // And the augmented realization is the spec recursion x+ = Phi x + V (u + u_prev).
    let (mut state, mut prev) = ([0.0, 0.0], 0.0);
    for (k, &u) in x.iter().enumerate() {
        let y = disc.c[(0, 0)] * state[0] + disc.c[(0, 1)] * state[1];
        assert!((y - y_ss.outputs[0][k]).abs() < 1e-13);
        let drive = u + prev;
        state = [
            disc.phi[(0, 0)] * state[0] + disc.phi[(0, 1)] * state[1] + disc.gamma[(0, 0)] * drive,
            disc.phi[(1, 0)] * state[0] + disc.phi[(1, 1)] * state[1] + disc.gamma[(1, 0)] * drive,
        ];
        prev = u;
    }
}

#[test]
fn zoh_matches_the_closed_form_of_a_first_order_system() {
    // x' = -b x + u, y = a x: Phi = e^(-b tau), Gamma = (1 - e^(-b tau)) / b.
    for (a, b, tau) in [(3.0, 2.0, 0.1), (1.0, 1e-3, 1.0), (5.0, 400.0, 1e-2)] {
        let sys = StateSpace::new(
            Mat::from_fn(1, 1, |_, _| -b),
            Mat::from_fn(1, 1, |_, _| 1.0),
            Mat::from_fn(1, 1, |_, _| a),
            Mat::zeros(1, 1),
        )
        .unwrap();
        let disc = discretize(&sys, tau, DiscretizationMethod::ZeroOrderHold).unwrap();
        let phi = (-b * tau).exp();
        let gamma = -(-b * tau).exp_m1() / b;
        assert!(
            (disc.phi[(0, 0)] - phi).abs() <= 1e-15 * phi.max(1e-300) + 1e-300,
            "Phi b = {b}"
        );
        assert!(
            (disc.gamma[(0, 0)] - gamma).abs() <= 1e-14 * gamma,
            "Gamma b = {b}"
        );
        assert_eq!(disc.c[(0, 0)], a);
    }
}

fn sorted(mut v: Vec<Complex64>) -> Vec<Complex64> {
    v.sort_by(|p, q| p.re.total_cmp(&q.re).then(p.im.total_cmp(&q.im)));
    v
}

/// Every `want` has a distinct `got` within `tol`, greedy nearest matching.
fn same_set(got: &[Complex64], want: &[Complex64], tol: f64) -> bool {
    let mut used = vec![false; got.len()];
    want.iter().all(|w| {
        let best = (0..got.len())
            .filter(|&i| !used[i])
            .min_by(|&i, &j| (got[i] - w).norm().total_cmp(&(got[j] - w).norm()));
        match best {
            Some(i) if (got[i] - w).norm() <= tol * (1.0 + w.norm()) => {
                used[i] = true;
                true
            }
            _ => false,
        }
    })
}

#[test]
fn tustin_and_zoh_eigenvalue_maps() {
    let sys = mimo();
    let tau = 0.02;
    let s = sorted(eigenvalues(sys.a()).unwrap());
    let tustin: Vec<Complex64> = s
        .iter()
        .map(|s| (1.0 + s * tau / 2.0) / (1.0 - s * tau / 2.0))
        .collect();
    let zoh: Vec<Complex64> = s.iter().map(|s| (s * tau).exp()).collect();
    for method in [
        DiscretizationMethod::TUSTIN,
        DiscretizationMethod::TUSTIN_DELAYED_INPUT,
        DiscretizationMethod::BILINEAR,
    ] {
        let disc = discretize(&sys, tau, method).unwrap();
        assert!(
            same_set(&eigenvalues(&disc.phi).unwrap(), &tustin, 1e-12),
            "{method:?}"
        );
    }
    let disc = discretize(&sys, tau, DiscretizationMethod::ZeroOrderHold).unwrap();
    assert!(same_set(&eigenvalues(&disc.phi).unwrap(), &zoh, 1e-12));
    // The spec system: poles -10, -20 map to (1 - 10 tau/2)/(1 + 10 tau/2), ...
    let spec: Discretization = discretize(&spec_ss(), 1e-4, DiscretizationMethod::TUSTIN).unwrap();
    let want =
        [-10.0, -20.0].map(|s: f64| Complex64::new((1.0 + s * 0.5e-4) / (1.0 - s * 0.5e-4), 0.0));
    assert!(same_set(&eigenvalues(&spec.phi).unwrap(), &want, 1e-13));
}

#[test]
fn zoh_step_is_exact_at_the_samples_of_the_spec_system() {
    // G(s) = (s+200)/((s+10)(s+20)): step response 1 - 1.9 e^(-10t) + 0.9 e^(-20t).
    let ts = 1e-3;
    let d = discretize(&spec_ss(), ts, DiscretizationMethod::ZeroOrderHold)
        .unwrap()
        .to_state_space()
        .unwrap();
    let r = simulate(&d, &[vec![1.0; 800]], &SimulationOptions::default()).unwrap();
    for (k, y) in r.outputs[0].iter().enumerate() {
        let t = k as f64 * ts;
        let want = 1.0 - 1.9 * (-10.0 * t).exp() + 0.9 * (-20.0 * t).exp();
        assert!((y - want).abs() < 1e-12, "k = {k}");
    }
}

proptest! {
    /// Tustin, then the inverse bilinear map s = (2/tau)(z-1)/(z+1) of the
    /// eigenvalues of Phi, recovers the eigenvalues of A (relative 1e-7: the
    /// eigenvalues of random matrices can be ill conditioned).
    #[test]
    fn tustin_eigenvalue_round_trip(
        n in 1usize..6,
        entries in proptest::collection::vec(-5.0f64..5.0, 25),
        tau in 1e-3f64..0.05,
        prewarp_frac in proptest::option::of(0.01f64..0.9),
    ) {
        let a = Mat::from_fn(n, n, |i, j| entries[i * 5 + j]);
        let sys = StateSpace::new(a.clone(), Mat::ones(n, 1), Mat::ones(1, n), Mat::zeros(1, 1)).unwrap();
        let prewarp = prewarp_frac.map(|f| f * std::f64::consts::PI / tau);
        let k = prewarp.map_or(2.0 / tau, |w| w / (0.5 * w * tau).tan());
        let disc = discretize(&sys, tau, DiscretizationMethod::Tustin { prewarp }).unwrap();
        let back: Vec<Complex64> = eigenvalues(&disc.phi).unwrap().iter().map(|z| k * (z - 1.0) / (z + 1.0)).collect();
        let want = eigenvalues(&a).unwrap();
        let scale = a.norm_max() * n as f64;
        let mut used = vec![false; n];
        for w in &want {
            let best = (0..n).filter(|&i| !used[i]).min_by(|&i, &j| (back[i] - w).norm().total_cmp(&(back[j] - w).norm())).unwrap();
            prop_assert!((back[best] - w).norm() <= 1e-7 * scale.max(1.0), "{w} vs {}", back[best]);
            used[best] = true;
        }
    }
}
