//! Time responses against closed forms.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    reason = "tests index several sequences by one step counter and fail loudly"
)]

use ambkit_lti::discretize::{DiscretizationMethod, discretize};
use ambkit_lti::time_response::{
    ResponseOptions, SimulationOptions, default_duration, impulse, lsim, simulate, step,
};
use ambkit_lti::{StateSpace, Timebase, mat_from_rows};
use faer::Mat;

/// a / (s + b) as x' = -b x + u, y = a x.
fn first_order(a: f64, b: f64) -> StateSpace {
    StateSpace::new(
        Mat::from_fn(1, 1, |_, _| -b),
        Mat::from_fn(1, 1, |_, _| 1.0),
        Mat::from_fn(1, 1, |_, _| a),
        Mat::zeros(1, 1),
    )
    .unwrap()
}

/// wn^2 / (s^2 + 2 zeta wn s + wn^2).
fn second_order(wn: f64, zeta: f64) -> StateSpace {
    StateSpace::new(
        mat_from_rows(&[vec![0.0, 1.0], vec![-wn * wn, -2.0 * zeta * wn]]).unwrap(),
        mat_from_rows(&[vec![0.0], vec![1.0]]).unwrap(),
        mat_from_rows(&[vec![wn * wn, 0.0]]).unwrap(),
        Mat::zeros(1, 1),
    )
    .unwrap()
}

#[test]
fn first_order_step_matches_closed_form() {
    let (a, b) = (3.0, 4.0);
    let r = step(&first_order(a, b), 0, &ResponseOptions::default()).unwrap();
    // Default horizon: 7 time constants of the only pole.
    let end = *r.time.last().unwrap();
    assert!((end - 7.0 / b).abs() < 1e-12, "horizon {end}");
    assert_eq!(r.outputs.len(), 1);
    assert_eq!(r.outputs[0].len(), r.time.len());
    for (t, y) in r.time.iter().zip(&r.outputs[0]) {
        let want = a / b * -(-b * t).exp_m1();
        assert!((y - want).abs() < 1e-9, "t = {t}: {y} vs {want}"); // tolerance 1e-9 absolute
    }
}

#[test]
fn second_order_step_matches_closed_form() {
    let (wn, zeta) = (10.0, 0.2);
    let opts = ResponseOptions {
        duration: Some(3.0),
        samples: Some(3001),
        keep_states: true,
    };
    let r = step(&second_order(wn, zeta), 0, &opts).unwrap();
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let states = r.states.as_ref().unwrap();
    assert_eq!(states.len(), 2);
    for (k, t) in r.time.iter().enumerate() {
        let decay = (-zeta * wn * t).exp();
        let want =
            1.0 - decay * ((wd * t).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * t).sin());
        assert!((r.outputs[0][k] - want).abs() < 1e-9, "t = {t}"); // tolerance 1e-9 absolute
        // x0 = y / wn^2 and x1 = x0'.
        let x1 = decay * wn / (1.0 - zeta * zeta).sqrt() * (wd * t).sin() / (wn * wn);
        assert!((states[1][k] - x1).abs() < 1e-9, "x1 at t = {t}");
    }
    assert!((r.time[3000] - 3.0).abs() < 1e-12);
}

#[test]
fn sec_7_19_system_step_response_uses_slowest_pole_horizon() {
    // G(s) = (s + 200)/((s + 10)(s + 20)) realized as in spec 7.22.1.
    let sys = StateSpace::new(
        mat_from_rows(&[vec![0.0, 1.0], vec![-200.0, -30.0]]).unwrap(),
        mat_from_rows(&[vec![0.0], vec![1.0]]).unwrap(),
        mat_from_rows(&[vec![200.0, 1.0]]).unwrap(),
        Mat::zeros(1, 1),
    )
    .unwrap();
    assert!((default_duration(&sys).unwrap() - 0.7).abs() < 1e-12);
    let r = step(&sys, 0, &ResponseOptions::default()).unwrap();
    for (t, y) in r.time.iter().zip(&r.outputs[0]) {
        let want = 1.0 - 1.9 * (-10.0 * t).exp() + 0.9 * (-20.0 * t).exp();
        assert!((y - want).abs() < 1e-9, "t = {t}");
    }
}

#[test]
fn impulse_of_first_and_second_order_systems() {
    let (a, b) = (2.0, 5.0);
    let r = impulse(
        &first_order(a, b),
        0,
        &ResponseOptions {
            duration: Some(2.0),
            ..Default::default()
        },
    )
    .unwrap();
    for (t, y) in r.time.iter().zip(&r.outputs[0]) {
        assert!((y - a * (-b * t).exp()).abs() < 1e-9, "t = {t}");
    }
    let (wn, zeta) = (4.0, 0.1);
    let r = impulse(&second_order(wn, zeta), 0, &ResponseOptions::default()).unwrap();
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    for (t, y) in r.time.iter().zip(&r.outputs[0]) {
        let want = wn * wn / wd * (-zeta * wn * t).exp() * (wd * t).sin();
        assert!((y - want).abs() < 1e-9, "t = {t}");
    }
}

#[test]
fn lsim_free_response_and_held_input() {
    let (a, b, ts) = (2.0, 3.0, 0.01);
    let sys = first_order(a, b);
    // Free response from x0 = 1.5: y = a x0 e^(-b t).
    let opts = SimulationOptions {
        initial_state: Some(vec![1.5]),
        keep_states: true,
    };
    let r = lsim(&sys, ts, &[vec![0.0; 200]], &opts).unwrap();
    for (t, y) in r.time.iter().zip(&r.outputs[0]) {
        assert!((y - a * 1.5 * (-b * t).exp()).abs() < 1e-12);
    }
    assert_eq!(r.states.as_ref().unwrap()[0][0], 1.5);
    // A held input sequence gives exactly the ZOH recursion.
    let u: Vec<f64> = (0..300).map(|k| (0.05 * k as f64).cos()).collect();
    let r = lsim(
        &sys,
        ts,
        std::slice::from_ref(&u),
        &SimulationOptions::default(),
    )
    .unwrap();
    let (phi, gamma) = ((-b * ts).exp(), -(-b * ts).exp_m1() / b);
    let mut x = 0.0;
    for (k, uk) in u.iter().enumerate() {
        assert!((r.outputs[0][k] - a * x).abs() < 1e-13, "k = {k}");
        x = phi * x + gamma * uk;
    }
}

#[test]
fn discrete_simulation_and_discrete_step_impulse() {
    let a = mat_from_rows(&[vec![0.9, 0.2], vec![-0.1, 0.7]]).unwrap();
    let b = mat_from_rows(&[vec![1.0, 0.0], vec![0.5, 1.0]]).unwrap();
    let c = mat_from_rows(&[vec![1.0, -1.0]]).unwrap();
    let d = mat_from_rows(&[vec![0.25, 0.0]]).unwrap();
    let names = ambkit_lti::SignalNames::numbered(2, 1, 2);
    let sys =
        StateSpace::with_names(a, b, c, d, names, Timebase::Discrete { sample_time: 0.5 }).unwrap();
    let u = vec![
        (0..50).map(|k| k as f64 * 0.1).collect::<Vec<_>>(),
        vec![1.0; 50],
    ];
    let r = simulate(&sys, &u, &SimulationOptions::default()).unwrap();
    assert!((r.time[4] - 2.0).abs() < 1e-15);
    let mut x = [0.0, 0.0];
    for k in 0..50 {
        let y = x[0] - x[1] + 0.25 * u[0][k];
        assert!((r.outputs[0][k] - y).abs() < 1e-12, "k = {k}");
        x = [
            0.9 * x[0] + 0.2 * x[1] + u[0][k],
            -0.1 * x[0] + 0.7 * x[1] + 0.5 * u[0][k] + u[1][k],
        ];
    }
    // Unit pulse: y[0] = D, y[k] = C A^(k-1) B.
    let imp = impulse(
        &sys,
        1,
        &ResponseOptions {
            samples: Some(3),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(imp.outputs[0][0], 0.0);
    assert!((imp.outputs[0][1] - (0.0 - 1.0)).abs() < 1e-15);
    // C A B_1 = [1, -1] [0.2, 0.7]^T = -0.5
    assert!((imp.outputs[0][2] + 0.5).abs() < 1e-15);
    let st = step(&sys, 0, &ResponseOptions::default()).unwrap();
    assert!(st.time.len() > 10);
    assert!(lsim(&sys, 0.5, &u, &SimulationOptions::default()).is_err());
}

#[test]
fn discretized_system_steps_like_the_continuous_one() {
    let sys = second_order(3.0, 0.5);
    let ts = 0.01;
    let dss = discretize(&sys, ts, DiscretizationMethod::ZeroOrderHold)
        .unwrap()
        .to_state_space()
        .unwrap();
    let opts = ResponseOptions {
        duration: Some(5.0),
        samples: Some(501),
        keep_states: false,
    };
    let rc = step(&sys, 0, &opts).unwrap();
    let rd = step(
        &dss,
        0,
        &ResponseOptions {
            duration: Some(5.0),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(rd.time.len(), 501);
    for (p, q) in rc.outputs[0].iter().zip(&rd.outputs[0]) {
        assert!((p - q).abs() < 1e-13);
    }
}

/// A 20-state, 2-input, 3-output system of 10 damped oscillators.
fn big_system() -> StateSpace {
    let n = 20;
    let mut a = Mat::<f64>::zeros(n, n);
    for k in 0..10 {
        let wn = 5.0 + 7.0 * k as f64;
        a[(2 * k, 2 * k + 1)] = 1.0;
        a[(2 * k + 1, 2 * k)] = -wn * wn;
        a[(2 * k + 1, 2 * k + 1)] = -0.1 * wn;
        if k > 0 {
            a[(2 * k + 1, 2 * k - 2)] = 0.3 * wn; // weak coupling to the previous mode
        }
    }
    let b = Mat::from_fn(n, 2, |i, j| {
        if i % 2 == 1 {
            1.0 + (i + j) as f64 * 0.1
        } else {
            0.0
        }
    });
    let c = Mat::from_fn(3, n, |i, j| ((i + 1) * (j + 2) % 7) as f64 - 3.0);
    StateSpace::new(a, b, c, Mat::zeros(3, 2)).unwrap()
}

#[test]
fn long_mimo_simulation_matches_a_plain_recursion() {
    // 100 000 steps of a 20-state 2-input system (the benchmark case; no timing asserted).
    let sys = big_system();
    let ts = 1e-4;
    let steps = 100_000;
    let u = vec![
        (0..steps)
            .map(|k| (1e-3 * k as f64).sin())
            .collect::<Vec<_>>(),
        (0..steps)
            .map(|k| if k % 5000 < 2500 { 1.0 } else { -1.0 })
            .collect::<Vec<_>>(),
    ];
    let r = lsim(&sys, ts, &u, &SimulationOptions::default()).unwrap();
    assert_eq!(r.outputs.len(), 3);
    assert_eq!(r.outputs[2].len(), steps);
    assert!(r.states.is_none());
    // Same thing with faer products over the first 2 000 steps.
    let disc = discretize(&sys, ts, DiscretizationMethod::ZeroOrderHold).unwrap();
    let mut x = Mat::<f64>::zeros(20, 1);
    for k in 0..2000 {
        let uk = Mat::from_fn(2, 1, |j, _| u[j][k]);
        let y = &disc.c * &x;
        for i in 0..3 {
            assert!(
                (r.outputs[i][k] - y[(i, 0)]).abs() <= 1e-12 * (1.0 + y[(i, 0)].abs()),
                "k = {k}"
            );
        }
        x = &disc.phi * &x + &disc.gamma * &uk;
    }
    assert!(
        r.outputs
            .iter()
            .all(|row| row.iter().all(|v| v.is_finite()))
    );
}

/// Issue 11, item 1: a discrete response over 1e308 s (1e311 samples) is refused
/// with the memory estimate before anything is allocated.
#[test]
fn issue_11_unbounded_sample_counts_are_refused() {
    let g = ambkit_lti::TransferFunction::with_timebase(
        vec![1.0],
        vec![1.0, -0.5],
        ambkit_lti::Timebase::Discrete { sample_time: 1e-3 },
    )
    .unwrap();
    let sys = g.to_state_space().unwrap();
    let options = ambkit_lti::time_response::ResponseOptions {
        duration: Some(1e308),
        samples: None,
        keep_states: false,
    };
    let err = ambkit_lti::time_response::step(&sys, 0, &options).unwrap_err();
    assert!(
        matches!(err, ambkit_lti::LtiError::TooLarge { .. }),
        "{err}"
    );
}

/// Issue 11 (fuzz 1f5b5b24cb948e30: `lti step examples/lti/state_space.toml --duration
/// 4.86` printed NaN): an unstable model simulated until it overflows is an error that
/// names the instant, never an inf or NaN sample; a shorter horizon is fine.
#[test]
fn an_overflowing_step_response_is_an_error_naming_the_instant() {
    let sys = StateSpace::new(
        Mat::from_fn(1, 1, |_, _| 1.0),
        Mat::from_fn(1, 1, |_, _| 1.0),
        Mat::from_fn(1, 1, |_, _| 1.0),
        Mat::zeros(1, 1),
    )
    .unwrap();
    let long = ResponseOptions {
        duration: Some(1000.0),
        samples: Some(1001),
        ..ResponseOptions::default()
    };
    let e = step(&sys, 0, &long).unwrap_err().to_string();
    // e^t overflows just past t = 709.8 s: the first sample beyond is t = 710 s.
    assert!(e.contains("overflows") && e.contains("t = 7.1"), "{e}");
    let short = ResponseOptions {
        duration: Some(10.0),
        samples: Some(11),
        ..ResponseOptions::default()
    };
    let r = step(&sys, 0, &short).unwrap();
    assert!(r.outputs[0].iter().all(|v| v.is_finite()));
}
