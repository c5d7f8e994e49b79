//! Campbell diagram against ROSS 2.3.0 (issue 5 item 4) and the modal reduction of
//! spec 8.12 converging to the full model as modes are added (issue 5 "Modal
//! reduction").
//!
//! ROSS numbers: `run_modal(speed, num_modes=16)` of the peer-bench benchmark rotor
//! (README section 4) with N = 20 elements, lateral modes only (ROSS's torsional mode at
//! 707.055 rad/s is dropped: ambkit's elements have no torsion). ROSS's `run_campbell`
//! calls `run_modal` at each speed, so these are its Campbell values at 0 and 1000 rad/s
//! (the `N20_campbell_*` arrays were not in the stored results).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    reason = "tests"
)]

use ambkit_rotor::{
    CampbellOptions, DampedModeOptions, DiskElement, EigenMethod, Material, ModalReductionOptions,
    NodeId, Rotor, ShaftElement, Support, Whirl, campbell, damped_modes, modal_reduction,
    receptance,
};

fn benchmark_rotor(n: usize) -> Rotor {
    let steel = Material::steel();
    let le = 1.5 / n as f64;
    let disk = |node| DiskElement::from_geometry(NodeId(node), &steel, 0.07, 0.05, 0.28);
    Rotor::builder()
        .shaft((0..n).map(|_| ShaftElement::new(le, 0.0, 0.05, steel)))
        .disk(disk(3 * n / 10))
        .disk(disk(7 * n / 10))
        .support(Support::isotropic(NodeId(0), 1e7, 1e3))
        .support(Support::isotropic(NodeId(n), 1e7, 1e3))
        .build()
        .unwrap()
}

/// ROSS N = 20, 0 rad/s, lateral whirl frequencies (rad/s).
const ROSS_N20_WD_0: [f64; 7] = [
    125.9847922331965,
    125.98479223721993,
    419.82979094741984,
    419.82979094749226,
    1357.203492672756,
    1357.2034926881654,
    1896.3480583682585,
];
/// ROSS N = 20, 1000 rad/s, lateral whirl frequencies (rad/s) and whirl directions
/// (ROSS's "Mixed" at 1467.9 is left unchecked).
const ROSS_N20_WD_1000: [f64; 7] = [
    117.91367995290943,
    133.45006786883934,
    409.44800230152515,
    427.9452380486574,
    955.3912181891484,
    1467.9452768426227,
    1824.5543829126457,
];
const ROSS_N20_WHIRL_1000: [Option<Whirl>; 7] = [
    Some(Whirl::Backward),
    Some(Whirl::Forward),
    Some(Whirl::Backward),
    Some(Whirl::Forward),
    Some(Whirl::Backward),
    None,
    Some(Whirl::Forward),
];
/// ROSS N = 20 log decrements at 1000 rad/s.
const ROSS_N20_LOG_DEC_1000: [f64; 7] = [
    0.0019969734766638854,
    0.0032996504100164456,
    0.02031562113589165,
    0.016858445964762866,
    0.07466701820453173,
    0.08992602638996257,
    0.23384553089426902,
];

#[test]
fn campbell_matches_ross_at_0_and_1000_rad_s_and_tracks_whirl_by_mac() {
    let rotor = benchmark_rotor(20);
    let speeds: Vec<f64> = (0..=20).map(|i| 50.0 * i as f64).collect();
    // 8 tracks: the seventh and eighth are the double 1896 rad/s pair at rest, whose
    // backward branch falls to 1467.9 rad/s at 1000 rad/s while the 1357 pair's forward
    // branch rises to 1824.6 (the tracks cross in frequency, MAC keeps them apart)
    let opts = CampbellOptions {
        count: 8,
        ..Default::default()
    };
    let c = campbell(&rotor, &speeds, &opts).unwrap();
    for (col, ross) in [(0, &ROSS_N20_WD_0), (20, &ROSS_N20_WD_1000)] {
        let mut wd: Vec<f64> = c.wd.iter().map(|t| t[col]).collect();
        wd.sort_by(f64::total_cmp);
        for (k, (a, b)) in wd.iter().zip(ross.iter()).enumerate() {
            assert!(
                (a - b).abs() <= 1e-8 * b,
                "speed {}: mode {k}: {a} vs ROSS {b}",
                speeds[col]
            );
        }
    }
    // at 1000 rad/s: whirl and log dec of each track, matched to ROSS by frequency
    let mut matched = 0;
    for t in 0..8 {
        let wd = c.wd[t][20];
        let Some(k) = ROSS_N20_WD_1000
            .iter()
            .position(|&r| (r - wd).abs() <= 1e-6 * r)
        else {
            continue;
        };
        matched += 1;
        if let Some(w) = ROSS_N20_WHIRL_1000[k] {
            assert_eq!(c.whirl[t][20], w, "track {t} at {wd} rad/s");
        }
        let ld = ROSS_N20_LOG_DEC_1000[k];
        assert!((c.log_dec[t][20] - ld).abs() <= 1e-5 * ld, "track {t}");
    }
    assert_eq!(matched, 7);
    // the crossing: the track from the 1357 pair ends above the one from the 1896 pair
    let from =
        |w0: f64| -> Vec<usize> { (0..8).filter(|&t| (c.wd[t][0] - w0).abs() < 1.0).collect() };
    let top_1357 = from(1357.2)
        .into_iter()
        .map(|t| c.wd[t][20])
        .fold(0.0, f64::max);
    let low_1896 = from(1896.35)
        .into_iter()
        .map(|t| c.wd[t][20])
        .fold(f64::INFINITY, f64::min);
    assert!((top_1357 - 1824.554).abs() < 0.01 && (low_1896 - 1467.945).abs() < 0.01);
    // the two tracks born from the double first mode split: one backward (falling), one
    // forward (rising), each keeping its whirl label and a MAC above the threshold
    let first: Vec<usize> = (0..8).filter(|&t| c.wd[t][0] < 200.0).collect();
    assert_eq!(first.len(), 2);
    let (mut up, mut down) = (0, 0);
    for &t in &first {
        let rising = c.wd[t][20] > c.wd[t][0];
        let w = c.whirl[t][20];
        if rising {
            up += 1;
            assert_eq!(w, Whirl::Forward);
        } else {
            down += 1;
            assert_eq!(w, Whirl::Backward);
        }
        for i in 2..=20 {
            assert_eq!(c.whirl[t][i], w, "track {t} changed whirl at {}", speeds[i]);
            assert!(
                c.mac[t][i] >= opts.mac_threshold,
                "track {t} at {}",
                speeds[i]
            );
            // monotonic in speed
            assert_eq!(c.wd[t][i] > c.wd[t][i - 1], rising);
        }
    }
    assert_eq!((up, down), (1, 1));
}

#[test]
fn campbell_rejects_empty_and_non_finite_speeds() {
    let rotor = benchmark_rotor(10);
    assert!(campbell(&rotor, &[], &CampbellOptions::default()).is_err());
    let err = campbell(&rotor, &[0.0, f64::NAN], &CampbellOptions::default()).unwrap_err();
    assert!(err.to_string().contains("speeds"), "{err}");
}

fn relative_errors(modes: usize, supported: bool) -> (f64, f64) {
    let rotor = benchmark_rotor(50);
    let speed = 1000.0;
    let full = damped_modes(
        &rotor,
        speed,
        &DampedModeOptions {
            count: 4,
            method: EigenMethod::Dense,
            ..Default::default()
        },
    )
    .unwrap();
    let red = modal_reduction(
        &rotor,
        speed,
        &ModalReductionOptions {
            modes,
            supported_modes: supported,
        },
    )
    .unwrap();
    let ev: Vec<_> = red
        .eigenvalues()
        .unwrap()
        .into_iter()
        .filter(|l| l.im > 0.1)
        .collect();
    let mut eig_err: f64 = 0.0;
    for m in &full.modes {
        let best = ev
            .iter()
            .map(|l| (l - m.eigenvalue).norm() / m.wn)
            .fold(f64::INFINITY, f64::min);
        eig_err = eig_err.max(best);
    }
    // receptance x(node 15) / f_x(node 15) over 50..1500 rad/s (first four modes)
    let mat = rotor.matrices(speed).unwrap();
    let dof = 4 * 15;
    let mut fr_err: f64 = 0.0;
    for i in 0..30 {
        let w = 50.0 + 50.0 * i as f64;
        let a = receptance(&mat, w, dof, dof).unwrap();
        let b = red.receptance(w, dof, dof).unwrap();
        fr_err = fr_err.max((a - b).norm() / a.norm());
    }
    (eig_err, fr_err)
}

/// Errors of the reduced model against the full one: the worst relative error of the
/// four lowest damped eigenvalues at 1000 rad/s, and of the receptance at node 15 over
/// 50..1500 rad/s (the band of those modes). Tolerance stated in the test.
#[test]
fn modal_reduction_8_12_converges_to_the_full_model_as_modes_are_added() {
    for supported in [false, true] {
        let mut last = (f64::INFINITY, f64::INFINITY);
        for modes in [4, 6, 10, 16, 24] {
            let (e, f) = relative_errors(modes, supported);
            eprintln!("supported {supported} modes {modes}: eig {e:.3e} fr {f:.3e}");
            assert!(e <= last.0 * 1.0001 && f <= last.1 * 1.0001, "not monotone");
            last = (e, f);
        }
        // stated tolerances at 24 modes per plane (measured: free-free 1.1e-4 and 5.4e-3,
        // supported 1.7e-7 and 9.9e-5)
        let (eig_tol, fr_tol) = if supported {
            (1e-6, 5e-4)
        } else {
            (5e-4, 2e-2)
        };
        assert!(
            last.0 <= eig_tol && last.1 <= fr_tol,
            "{supported}: {last:?}"
        );
    }
}

#[test]
fn campbell_newton_continuation_equals_a_full_solve_at_every_speed() {
    let rotor = benchmark_rotor(20);
    let speeds: Vec<f64> = (0..37).map(|i| 2000.0 * i as f64 / 36.0).collect();
    let cont = campbell(&rotor, &speeds, &CampbellOptions::default()).unwrap();
    let full = campbell(
        &rotor,
        &speeds,
        &CampbellOptions {
            resync_every: 1,
            ..Default::default()
        },
    )
    .unwrap();
    for t in 0..8 {
        for i in 0..speeds.len() {
            let (a, b) = (cont.eigenvalues[t][i], full.eigenvalues[t][i]);
            assert!(
                (a - b).norm() <= 1e-9 * b.norm(),
                "track {t} speed {}: {a} vs {b}",
                speeds[i]
            );
            // "Mixed" hinges on the sign of near-zero node ellipticities (rounding), as
            // in ROSS; the clear labels must agree
            let (wa, wb) = (cont.whirl[t][i], full.whirl[t][i]);
            if wa != Whirl::Mixed && wb != Whirl::Mixed {
                assert_eq!(wa, wb, "track {t} speed {}", speeds[i]);
            }
        }
    }
}

/// The parallel Campbell sweep (independent stretches between full solves, modes of
/// one continuation step in parallel) gives exactly the result of a single thread:
/// eigenvalues, MACs and whirl labels bit for bit.
#[test]
fn campbell_in_parallel_equals_one_thread_exactly() {
    let rotor = benchmark_rotor(20);
    let speeds: Vec<f64> = (0..50).map(|i| 2000.0 * i as f64 / 49.0).collect();
    let opts = CampbellOptions::default();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| campbell(&rotor, &speeds, &opts).unwrap());
    let many = rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .unwrap()
        .install(|| campbell(&rotor, &speeds, &opts).unwrap());
    assert_eq!(one.eigenvalues, many.eigenvalues);
    assert_eq!(one.mac, many.mac);
    assert_eq!(one.whirl, many.whirl);
}

/// Issue 11, item 3: an isotropic rotor (no supports, so the x and y planes are
/// identical) whirls purely forward or backward in every mode: at rest each
/// double mode is split into its backward and forward circular combinations
/// (backward first), and along the speeds every track keeps its label.
#[test]
fn issue_11_isotropic_rotor_modes_are_forward_or_backward_on_every_branch() {
    let shaft: Vec<ShaftElement> = (0..24)
        .map(|_| ShaftElement::new(0.05, 0.0, 0.1, Material::steel()))
        .collect();
    let rotor = Rotor::new(
        shaft,
        vec![
            DiskElement::new(NodeId(8), 25.0, 0.6, 0.32),
            DiskElement::new(NodeId(16), 25.0, 0.6, 0.32),
        ],
        vec![],
    )
    .unwrap();
    let at_rest = damped_modes(&rotor, 0.0, &DampedModeOptions::default()).unwrap();
    for pair in at_rest.modes.chunks(2) {
        assert_eq!(
            [pair[0].whirl, pair[1].whirl],
            [Whirl::Backward, Whirl::Forward],
            "{} Hz",
            pair[0].wd / (2.0 * std::f64::consts::PI)
        );
        // the moving nodes orbit in circles
        for m in pair {
            let big = m.node_whirl.iter().map(|k| k.abs()).fold(0.0, f64::max);
            assert!((big - 1.0).abs() < 1e-6, "{:?}", m.node_whirl);
        }
    }
    let speeds: Vec<f64> = (0..=10).map(|i| 100.0 * i as f64).collect();
    let c = campbell(&rotor, &speeds, &CampbellOptions::default()).unwrap();
    for (t, labels) in c.whirl.iter().enumerate() {
        assert!(
            labels.iter().all(|w| *w == labels[0]) && labels[0] != Whirl::Mixed,
            "track {t}: {labels:?}"
        );
        assert!(matches!(labels[0], Whirl::Forward | Whirl::Backward));
    }
}
