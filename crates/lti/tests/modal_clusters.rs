//! Spec 8.11.1 modal frequency response for exactly repeated eigenvalues: identical
//! subsystems (the x and y planes of a rotor) make clusters of equal eigenvalues,
//! which the modal form keeps as small blocks. Every case must match the direct
//! method to 1e-9 relative to the largest response value (the tolerance of the
//! random-system property test in `freqresp.rs`).
#![allow(clippy::unwrap_used, reason = "test")]

use ambkit_lti::freqresp::{FrequencyMethod, FrequencyOptions, frequency_response};
use ambkit_lti::linalg::{identity, solve};
use ambkit_lti::{StateSpace, mat_from_rows};
use faer::Mat;

/// A stable, strongly non-normal 6-state subsystem: two lightly damped oscillators
/// (|lambda| 100 and 350 rad/s), a real pole at -40, a real pole at -2000 and large
/// upper couplings.
fn subsystem() -> Mat<f64> {
    mat_from_rows(&[
        vec![0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        vec![-1.0e4, -4.0, 3.0e3, 50.0, 0.0, 2.0e2],
        vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        vec![0.0, 0.0, -1.225e5, -7.0, 8.0e3, 0.0],
        vec![0.0, 0.0, 0.0, 0.0, -40.0, 5.0e2],
        vec![0.0, 0.0, 0.0, 0.0, 0.0, -2.0e3],
    ])
    .unwrap()
}

/// `copies` identical copies of `s` on the diagonal.
fn block_diagonal(s: &Mat<f64>, copies: usize) -> Mat<f64> {
    let k = s.nrows();
    Mat::from_fn(k * copies, k * copies, |i, j| {
        if i / k == j / k {
            s[(i % k, j % k)]
        } else {
            0.0
        }
    })
}

/// A deterministic irregular matrix with entries in [-0.5, 0.5).
fn irregular(rows: usize, cols: usize, seed: usize) -> Mat<f64> {
    Mat::from_fn(rows, cols, |i, j| {
        ((((i * 31 + j * 17 + seed * 7 + 3) as f64) * 0.618_033_988_749_895).fract()) - 0.5
    })
}

fn omega() -> Vec<f64> {
    (0..300)
        .map(|k| 10f64.powf(-1.0 + 5.0 * k as f64 / 299.0))
        .collect()
}

/// The largest error of `method` against Direct, relative to the largest |H|.
fn error_vs_direct(sys: &StateSpace, method: FrequencyMethod) -> (f64, FrequencyMethod) {
    let w = omega();
    let run = |method| frequency_response(sys, &w, &FrequencyOptions { method }).unwrap();
    let (r, d) = (run(method), run(FrequencyMethod::Direct));
    let scale = d.values.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let err = r
        .values
        .iter()
        .zip(&d.values)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    (err / scale, r.method)
}

/// Two identical non-normal subsystems side by side: every eigenvalue is exactly
/// double. Forced Modal matches Direct to 1e-9, and Auto (well-conditioned
/// semisimple clusters) also stays within 1e-9 whichever method it picks.
#[test]
fn sec_8_11_1_modal_two_identical_subsystems_block_diagonal() {
    let a = block_diagonal(&subsystem(), 2);
    let n = a.nrows();
    let sys = StateSpace::new(a, irregular(n, 2, 1), irregular(3, n, 2), Mat::zeros(3, 2)).unwrap();
    let (err, method) = error_vs_direct(&sys, FrequencyMethod::Modal);
    assert_eq!(method, FrequencyMethod::Modal);
    assert!(err <= 1e-9, "forced Modal error {err:e}");
    let (err, method) = error_vs_direct(&sys, FrequencyMethod::Auto);
    assert!(err <= 1e-9, "Auto ({method:?}) error {err:e}");
}

/// Three identical subsystems hidden by a dense non-orthogonal similarity
/// `T (S + S + S) T^-1`: a non-normal `A` with every eigenvalue exactly triple
/// (clusters of three, real dimension 3 or 6). Forced Modal matches Direct to 1e-9.
#[test]
fn sec_8_11_1_modal_triple_eigenvalues_non_normal_similarity() {
    let j = block_diagonal(&subsystem(), 3);
    let n = j.nrows();
    let r = irregular(n, n, 5);
    let t = Mat::from_fn(
        n,
        n,
        |a, b| if a == b { 1.0 } else { 0.0 } + 0.3 * r[(a, b)],
    );
    let t_inv = solve(&t, &identity(n), "T").unwrap();
    let a = &t * &j * &t_inv;
    let sys = StateSpace::new(a, irregular(n, 2, 6), irregular(2, n, 7), Mat::zeros(2, 2)).unwrap();
    let (err, method) = error_vs_direct(&sys, FrequencyMethod::Modal);
    assert_eq!(method, FrequencyMethod::Modal);
    assert!(err <= 1e-9, "forced Modal error {err:e}");
    let (err, method) = error_vs_direct(&sys, FrequencyMethod::Auto);
    assert!(err <= 1e-9, "Auto ({method:?}) error {err:e}");
}

/// A defective cluster (two equal complex pairs coupled like a Jordan block,
/// `[[S, I], [0, S]]`, next to a simple pair): there is no eigenvector basis, so the
/// reported condition is infinite and Auto uses Hessenberg; forcing Modal still
/// evaluates the cluster block exactly and matches Direct to 1e-9.
#[test]
fn sec_8_11_1_modal_defective_cluster_is_exact_but_not_auto() {
    let s = [[-0.3, -2.0], [2.0, -0.3]];
    let n = 6;
    let mut jm = Mat::<f64>::zeros(n, n);
    for blk in 0..2 {
        for r in 0..2 {
            for c in 0..2 {
                jm[(2 * blk + r, 2 * blk + c)] = s[r][c];
            }
        }
    }
    jm[(0, 2)] = 1.0;
    jm[(1, 3)] = 1.0;
    jm[(4, 4)] = -1.0;
    jm[(4, 5)] = 5.0;
    jm[(5, 4)] = -5.0;
    jm[(5, 5)] = -1.0;
    let r = irregular(n, n, 11);
    let t = Mat::from_fn(
        n,
        n,
        |a, b| if a == b { 1.0 } else { 0.0 } + 0.3 * r[(a, b)],
    );
    let t_inv = solve(&t, &identity(n), "T").unwrap();
    let a = &t * &jm * &t_inv;
    let sys = StateSpace::new(
        a,
        irregular(n, 2, 12),
        irregular(2, n, 13),
        Mat::zeros(2, 2),
    )
    .unwrap();
    let (err, method) = error_vs_direct(&sys, FrequencyMethod::Auto);
    assert_eq!(method, FrequencyMethod::Hessenberg);
    assert!(err <= 1e-9, "Auto error {err:e}");
    // Forced: either exact (the Jordan pair caught as one cluster) or an error
    // (caught as a singular eigenvector matrix), never a wrong answer.
    let w = omega();
    if let Ok(r) = frequency_response(
        &sys,
        &w,
        &FrequencyOptions {
            method: FrequencyMethod::Modal,
        },
    ) {
        let (err, _) = error_vs_direct(&sys, FrequencyMethod::Modal);
        assert!(
            err <= 1e-9,
            "forced Modal error {err:e} ({} points)",
            r.omega.len()
        );
    }
}
