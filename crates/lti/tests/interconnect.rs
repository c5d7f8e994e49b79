//! Block algebra on state-space systems: `series`, `parallel`, `feedback`, `append`
//! and `interconnect` by signal names, checked against transfer-function algebra and
//! against each other.
#![allow(
    clippy::unwrap_used,
    clippy::panic,
    reason = "helpers outside #[test] functions are test code too"
)]

use ambkit_lti::freqresp::evaluate;
use ambkit_lti::interconnect::{FeedbackSign, append, feedback, interconnect, parallel, series};
use ambkit_lti::{LtiError, SignalNames, StateSpace, Timebase, TransferFunction, mat_from_rows};
use faer::Mat;
use num_complex::Complex64;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

fn points() -> Vec<Complex64> {
    vec![
        c(0.0, 0.0),
        c(0.0, 0.3),
        c(0.0, 4.0),
        c(-1.0, 25.0),
        c(0.0, 900.0),
    ]
}

fn named(sys: StateSpace, inputs: &[&str], outputs: &[&str], states: &[&str]) -> StateSpace {
    let s = |l: &[&str]| l.iter().map(|x| x.to_string()).collect();
    sys.renamed(SignalNames {
        inputs: s(inputs),
        outputs: s(outputs),
        states: s(states),
    })
    .unwrap()
}

fn tf(num: &[f64], den: &[f64]) -> TransferFunction {
    TransferFunction::new(num.to_vec(), den.to_vec()).unwrap()
}

/// Max over points and channels of |H1 - H2| / max(|H2|, 1e-300).
fn response_rel_err(a: &StateSpace, b: &StateSpace) -> f64 {
    let mut worst = 0.0_f64;
    for s in points() {
        let (ha, hb) = (evaluate(a, s).unwrap(), evaluate(b, s).unwrap());
        assert_eq!((ha.nrows(), ha.ncols()), (hb.nrows(), hb.ncols()));
        let scale = (0..hb.nrows())
            .flat_map(|i| (0..hb.ncols()).map(move |j| (i, j)))
            .fold(1e-300_f64, |m, (i, j)| m.max(hb[(i, j)].norm()));
        for i in 0..ha.nrows() {
            for j in 0..ha.ncols() {
                worst = worst.max((ha[(i, j)] - hb[(i, j)]).norm() / scale);
            }
        }
    }
    worst
}

/// Matches the eigenvalues of `a` and `b` greedily and returns the largest distance
/// relative to the spectral radius.
fn eigen_rel_err(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    let ea = a.eigenvalues().unwrap();
    let mut eb = b.eigenvalues().unwrap();
    assert_eq!(ea.len(), eb.len());
    let radius = ea.iter().fold(1e-300_f64, |m, z| m.max(z.norm()));
    let mut worst = 0.0_f64;
    for z in ea {
        let (k, dist) = eb
            .iter()
            .enumerate()
            .map(|(k, w)| (k, (w - z).norm()))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        worst = worst.max(dist / radius);
        eb.remove(k);
    }
    worst
}

/// Plant P = 1 / (s^2 + 0.4 s - 4) (unstable, like a magnetic bearing axis) plus a
/// small feedthrough, and a lead controller with feedthrough K = (40 s + 400) / (s + 50).
fn loop_parts() -> (TransferFunction, TransferFunction) {
    let p = tf(&[0.01, 0.0, 1.0], &[1.0, 0.4, -4.0]);
    let k = tf(&[40.0, 400.0], &[1.0, 50.0]);
    (p, k)
}

#[test]
fn interconnect_and_feedback_give_the_same_closed_loop() {
    let (ptf, ktf) = loop_parts();
    let p = named(ptf.to_state_space().unwrap(), &["u"], &["y"], &["p0", "p1"]);
    let k = named(ktf.to_state_space().unwrap(), &["y_meas"], &["ky"], &["k0"]);
    // u = r - K y through a static summing junction.
    let junction = named(
        StateSpace::static_gain(mat_from_rows(&[vec![1.0, -1.0]]).unwrap()).unwrap(),
        &["r", "ky_in"],
        &["u_cmd"],
        &[],
    );
    let by_names = interconnect(
        &[p.clone(), k.clone(), junction],
        &[("u_cmd", "u"), ("y", "y_meas"), ("ky", "ky_in")],
        &["r"],
        &["y"],
    )
    .unwrap();
    let by_feedback = feedback(&p, &k, FeedbackSign::Negative).unwrap();
    assert_eq!(by_names.names().inputs, vec!["r"]);
    assert_eq!(by_names.names().outputs, vec!["y"]);
    assert_eq!(by_names.names().states, vec!["p0", "p1", "k0"]);

    // Same frequency response (1e-12 relative) and eigenvalues (1e-12 of the spectral radius).
    let err = response_rel_err(&by_names, &by_feedback);
    assert!(err <= 1e-12, "frequency responses differ by {err:e}");
    let err = eigen_rel_err(by_names.a(), by_feedback.a());
    assert!(err <= 1e-12, "eigenvalues differ by {err:e}");

    // Both agree with P / (1 + P K) by polynomial algebra: coefficients to 1e-12
    // relative, after normalizing the denominators.
    let closed = ptf
        .feedback(&ktf, FeedbackSign::Negative)
        .unwrap()
        .normalized();
    let from_ss = TransferFunction::from_state_space(&by_names)
        .unwrap()
        .normalized();
    for (got, want) in [
        (from_ss.numerator(), closed.numerator()),
        (from_ss.denominator(), closed.denominator()),
    ] {
        let scale = want.coeffs().iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        assert_eq!(
            got.coeffs().len(),
            want.coeffs().len(),
            "{got:?} vs {want:?}"
        );
        for (g, w) in got.coeffs().iter().zip(want.coeffs()) {
            assert!((g - w).abs() <= 1e-12 * scale, "{got:?} vs {want:?}");
        }
    }
    // The loop is stabilized: every closed-loop eigenvalue in the left half plane.
    assert!(
        by_feedback
            .a()
            .eigenvalues()
            .unwrap()
            .iter()
            .all(|z| z.re < 0.0)
    );
}

#[test]
fn positive_feedback_matches_transfer_function_algebra() {
    let (ptf, _) = loop_parts();
    let k_small = TransferFunction::new(vec![0.1], vec![1.0, 3.0]).unwrap();
    let closed = feedback(
        &ptf.to_state_space().unwrap(),
        &k_small.to_state_space().unwrap(),
        FeedbackSign::Positive,
    )
    .unwrap();
    let want = ptf.feedback(&k_small, FeedbackSign::Positive).unwrap();
    for s in points() {
        let (got, want) = (evaluate(&closed, s).unwrap()[(0, 0)], want.eval(s).unwrap());
        assert!(
            (got - want).norm() <= 1e-12 * want.norm(),
            "s = {s}: {got} vs {want}"
        );
    }
}

#[test]
fn mimo_loop_by_names_matches_feedback() {
    // A 2x2 plant with coupling and feedthrough, a 2x2 static-plus-dynamic controller.
    let a = mat_from_rows(&[
        vec![0.0, 1.0, 0.0, 0.0],
        vec![3.0, -0.1, 0.5, 0.0],
        vec![0.0, 0.0, 0.0, 1.0],
        vec![0.4, 0.0, 2.0, -0.2],
    ])
    .unwrap();
    let b = mat_from_rows(&[
        vec![0.0, 0.0],
        vec![1.0, 0.2],
        vec![0.0, 0.0],
        vec![-0.1, 1.0],
    ])
    .unwrap();
    let cm = mat_from_rows(&[vec![1.0, 0.0, 0.0, 0.0], vec![0.0, 0.0, 1.0, 0.0]]).unwrap();
    let d = mat_from_rows(&[vec![0.02, 0.0], vec![0.0, -0.01]]).unwrap();
    let plant = named(
        StateSpace::new(a, b, cm, d).unwrap(),
        &["ux", "uy"],
        &["x", "y"],
        &["w1", "v1", "w2", "v2"],
    );
    let ka = mat_from_rows(&[vec![-30.0, 0.0], vec![0.0, -40.0]]).unwrap();
    let kb = mat_from_rows(&[vec![30.0, 0.0], vec![0.0, 40.0]]).unwrap();
    let kc = mat_from_rows(&[vec![-50.0, 2.0], vec![1.0, -60.0]]).unwrap();
    let kd = mat_from_rows(&[vec![60.0, 0.0], vec![0.0, 70.0]]).unwrap();
    let ctrl = named(
        StateSpace::new(ka, kb, kc, kd).unwrap(),
        &["ex", "ey"],
        &["cx", "cy"],
        &["q1", "q2"],
    );
    let neg = named(
        StateSpace::static_gain(mat_from_rows(&[vec![-1.0, 0.0], vec![0.0, -1.0]]).unwrap())
            .unwrap(),
        &["cx_in", "cy_in"],
        &["nx", "ny"],
        &[],
    );
    // The external inputs "ux", "uy" are also fed by connections: a summing junction.
    let by_names = interconnect(
        &[plant.clone(), ctrl.clone(), neg],
        &[
            ("x", "ex"),
            ("y", "ey"),
            ("cx", "cx_in"),
            ("cy", "cy_in"),
            ("nx", "ux"),
            ("ny", "uy"),
        ],
        &["ux", "uy"],
        &["x", "y"],
    )
    .unwrap();
    let by_feedback = feedback(&plant, &ctrl, FeedbackSign::Negative).unwrap();
    let err = response_rel_err(&by_names, &by_feedback);
    assert!(err <= 1e-12, "frequency responses differ by {err:e}");
    let err = eigen_rel_err(by_names.a(), by_feedback.a());
    assert!(err <= 1e-12, "eigenvalues differ by {err:e}");
}

#[test]
fn series_and_parallel_match_polynomial_arithmetic() {
    let g1 = tf(&[1.0, 200.0], &[1.0, 30.0, 200.0]);
    let g2 = tf(&[2.0, 1.0], &[1.0, 5.0]); // biproper: exercises D terms
    let (s1, s2) = (g1.to_state_space().unwrap(), g2.to_state_space().unwrap());
    let ser = series(&s1, &s2).unwrap();
    let par = parallel(&s1, &s2).unwrap();
    let ser_tf = g1.series(&g2).unwrap();
    let par_tf = g1.parallel(&g2).unwrap();
    // Pointwise agreement, 1e-12 relative.
    for s in points() {
        for (sys, want) in [(&ser, &ser_tf), (&par, &par_tf)] {
            let (got, want) = (evaluate(sys, s).unwrap()[(0, 0)], want.eval(s).unwrap());
            assert!(
                (got - want).norm() <= 1e-12 * want.norm(),
                "s = {s}: {got} vs {want}"
            );
        }
    }
    // Coefficients through from_state_space, 1e-12 relative.
    for (sys, want) in [(&ser, &ser_tf), (&par, &par_tf)] {
        let got = TransferFunction::from_state_space(sys)
            .unwrap()
            .normalized();
        let want = want.normalized();
        for (g, w) in [
            (got.numerator(), want.numerator()),
            (got.denominator(), want.denominator()),
        ] {
            let scale = w.coeffs().iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            assert_eq!(g.coeffs().len(), w.coeffs().len());
            for (x, y) in g.coeffs().iter().zip(w.coeffs()) {
                assert!((x - y).abs() <= 1e-12 * scale, "{g:?} vs {w:?}");
            }
        }
    }
    // Default state names x0.. of both collide, so they are tagged per system.
    assert_eq!(ser.names().states, vec!["s0.x0", "s0.x1", "s1.x0"]);
}

#[test]
fn append_is_block_diagonal() {
    let s1 = tf(&[1.0], &[1.0, 2.0]).to_state_space().unwrap();
    let s2 = tf(&[3.0, 1.0], &[1.0, 1.0, 4.0]).to_state_space().unwrap();
    let both = append(&[s1.clone(), s2.clone()]).unwrap();
    assert_eq!((both.states(), both.inputs(), both.outputs()), (3, 2, 2));
    assert_eq!(both.names().inputs, vec!["s0.u0", "s1.u0"]);
    for s in points() {
        let h = evaluate(&both, s).unwrap();
        let (h1, h2) = (
            evaluate(&s1, s).unwrap()[(0, 0)],
            evaluate(&s2, s).unwrap()[(0, 0)],
        );
        // Exact block structure: off-diagonal blocks are zero (tolerance 0), diagonal 1e-14.
        assert_eq!(h[(0, 1)], c(0.0, 0.0));
        assert_eq!(h[(1, 0)], c(0.0, 0.0));
        assert!((h[(0, 0)] - h1).norm() <= 1e-14 * h1.norm());
        assert!((h[(1, 1)] - h2).norm() <= 1e-14 * h2.norm());
    }
    assert!(append(&[]).is_err());
}

fn message(result: Result<StateSpace, LtiError>) -> String {
    match result {
        Err(LtiError::Interconnection { message }) => message,
        other => panic!("expected an interconnection error, got {other:?}"),
    }
}

#[test]
fn interconnect_errors_name_the_problem() {
    let p = named(
        tf(&[1.0], &[1.0, 1.0]).to_state_space().unwrap(),
        &["u"],
        &["y"],
        &["p"],
    );
    let k = named(
        tf(&[2.0], &[1.0, 3.0]).to_state_space().unwrap(),
        &["e"],
        &["v"],
        &["k"],
    );
    let systems = [p.clone(), k.clone()];

    let m = message(interconnect(
        &systems,
        &[("y", "e"), ("nope", "u")],
        &[],
        &["y"],
    ));
    assert!(m.contains("\"nope\""), "{m}");
    let m = message(interconnect(&systems, &[("y", "e")], &["u"], &["missing"]));
    assert!(m.contains("\"missing\""), "{m}");
    let m = message(interconnect(&systems, &[("y", "e")], &["v"], &["y"]));
    assert!(m.contains("\"v\"") && m.contains("output name"), "{m}");

    // Dangling: "u" is neither connected nor external.
    let m = message(interconnect(&systems, &[("y", "e")], &[], &["y"]));
    assert!(m.contains("dangling") && m.contains("\"u\""), "{m}");

    // Duplicate names across systems.
    let p2 = named(
        tf(&[1.0], &[1.0, 2.0]).to_state_space().unwrap(),
        &["u"],
        &["z"],
        &["q"],
    );
    let m = message(interconnect(&[p.clone(), p2], &[], &["u"], &[]));
    assert!(m.contains("\"u\"") && m.contains("unique"), "{m}");

    // Duplicate connections and external signals.
    let m = message(interconnect(
        &systems,
        &[("y", "e"), ("y", "e")],
        &["u"],
        &["y"],
    ));
    assert!(m.contains("twice"), "{m}");
    let m = message(interconnect(&systems, &[("y", "e")], &["u", "u"], &["y"]));
    assert!(m.contains("twice"), "{m}");
}

#[test]
fn ill_posed_algebraic_loop_is_singular() {
    // D_plant D_controller = -1: I + D1 D2 = 0 in negative feedback.
    let p = StateSpace::static_gain(mat_from_rows(&[vec![1.0]]).unwrap()).unwrap();
    let k = StateSpace::static_gain(mat_from_rows(&[vec![-1.0]]).unwrap()).unwrap();
    assert!(matches!(
        feedback(&p, &k, FeedbackSign::Negative),
        Err(LtiError::Singular { .. })
    ));

    // The same kind of loop wired by names (connections add): u = r + v, v = y, y = u.
    let p = named(p, &["u"], &["y"], &[]);
    let one = StateSpace::static_gain(mat_from_rows(&[vec![1.0]]).unwrap()).unwrap();
    let k = named(one, &["e"], &["v"], &[]);
    let r = interconnect(
        &[p.clone(), k.clone()],
        &[("y", "e"), ("v", "u")],
        &["u"],
        &["y"],
    );
    assert!(matches!(r, Err(LtiError::Singular { .. })), "{r:?}");

    // A well-posed algebraic loop: static y = u / (1 + 0.5) exactly (tolerance 1e-15).
    let k_half = StateSpace::static_gain(mat_from_rows(&[vec![0.5]]).unwrap()).unwrap();
    let closed = feedback(&p, &k_half, FeedbackSign::Negative).unwrap();
    assert!((closed.d()[(0, 0)] - 1.0 / 1.5).abs() <= 1e-15);
}

#[test]
fn timebases_must_match() {
    let cont = tf(&[1.0], &[1.0, 1.0]).to_state_space().unwrap();
    let disc = TransferFunction::with_timebase(
        vec![1.0],
        vec![1.0, -0.5],
        Timebase::Discrete { sample_time: 0.01 },
    )
    .unwrap()
    .to_state_space()
    .unwrap();
    assert!(matches!(
        series(&cont, &disc),
        Err(LtiError::TimebaseMismatch { .. })
    ));
    assert!(matches!(
        parallel(&cont, &disc),
        Err(LtiError::TimebaseMismatch { .. })
    ));
    assert!(matches!(
        feedback(&cont, &disc, FeedbackSign::Negative),
        Err(LtiError::TimebaseMismatch { .. })
    ));
    assert!(matches!(
        append(&[cont.clone(), disc.clone()]),
        Err(LtiError::TimebaseMismatch { .. })
    ));
    let disc = named(disc, &["e"], &["v"], &["k"]);
    assert!(matches!(
        interconnect(&[cont, disc], &[("y0", "e"), ("v", "u0")], &[], &["y0"]),
        Err(LtiError::TimebaseMismatch { .. })
    ));
}

#[test]
fn an_input_fed_by_several_outputs_receives_their_sum() {
    let gain = |k: f64, i: &str, o: &str| {
        named(
            StateSpace::static_gain(mat_from_rows(&[vec![k]]).unwrap()).unwrap(),
            &[i],
            &[o],
            &[],
        )
    };
    let systems = [
        gain(2.0, "a", "o1"),
        gain(3.0, "b", "o2"),
        gain(1.0, "s", "z"),
    ];
    let sum = interconnect(&systems, &[("o1", "s"), ("o2", "s")], &["a", "b"], &["z"]).unwrap();
    // z = 2 a + 3 b exactly (tolerance 0).
    assert_eq!(ambkit_lti::mat_to_rows(sum.d()), vec![vec![2.0, 3.0]]);
    assert_eq!(sum.names().inputs, vec!["a", "b"]);
}
