//! Spec 2.11.1, two opposed horseshoes (push-pull): poles 3.5 cm x 5.0 cm, gap 0.75 mm,
//! 85 turns, bias flux density 0.45 T; C = [1 1; -1 1], Î = (i_p, I_b).
#![allow(clippy::unwrap_used, reason = "test helpers")]

use ambkit_magnetics::{
    AirGap, ForceComponent, MU0, MagneticNetwork, Pose, PreparedNetwork, book_matrices,
};
use faer::Mat;

const N: f64 = 85.0;
const G0: f64 = 0.00075;
const AREA: f64 = 0.035 * 0.05;
const B_BIAS: f64 = 0.45;

/// Horseshoe 1 on the +x side (gaps g0 - x), horseshoe 2 on the -x side (gaps g0 + x),
/// one rotor; each coil's MMF is placed in its horseshoe's first gap (ideal iron).
fn two_horseshoes() -> MagneticNetwork {
    let mut net = MagneticNetwork::new();
    let rotor = net.add_node("rotor");
    for (k, sx) in [(1, 1.0), (2, -1.0)] {
        let stator = net.add_node(format!("horseshoe {k}"));
        let gap = AirGap {
            area: AREA,
            length: G0,
            normal: [sx, 0.0, 0.0],
            lever: [0.0; 3],
        };
        let a = net
            .add_air_gap(format!("gap {k}a"), stator, rotor, gap.clone())
            .unwrap();
        net.add_air_gap(format!("gap {k}b"), rotor, stator, gap)
            .unwrap();
        net.add_coil(format!("coil {k}"), N, &[(a, 1.0)]).unwrap();
    }
    net
}

fn selection() -> Mat<f64> {
    Mat::from_fn(2, 2, |i, j| [[1.0, 1.0], [-1.0, 1.0]][i][j])
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

/// I_b = 6.32 A, K_i = 178.5 N/A, K_x = -1.52e6 N/m (printed; exact -1.504e6).
/// Tolerance: 1e-12 relative against the closed forms (2.1), (2.3); printed digits to
/// their rounding.
#[test]
fn sec_2_11_1_two_horseshoes_gain_and_stiffness() {
    let net = two_horseshoes();
    let p = PreparedNetwork::new(&net).unwrap();
    // Bias current from the engine: gap flux density per ampere of bias.
    let b_per_amp = p.solve(&Pose::CENTRED, &[1.0, 1.0]).unwrap().flux_density[0];
    let i_b = B_BIAS / b_per_amp;
    assert!(close(i_b, 2.0 * G0 * B_BIAS / (N * MU0), 1e-12));
    assert!((i_b - 6.32).abs() < 0.005, "I_b {i_b}");

    let lin = p
        .linearize(
            &Pose::CENTRED,
            &selection(),
            &[0.0, i_b],
            &[ForceComponent::Fx],
            &[ForceComponent::Fx],
        )
        .unwrap();
    let k_i = lin.current_gain[(0, 0)];
    assert!(close(k_i, MU0 * N * N * i_b * AREA / (G0 * G0), 1e-12));
    assert!((k_i - 178.5).abs() < 0.05, "K_i {k_i}");
    // Sensitivity to the bias column at i_p = 0 is zero (K_i row = mu0 N^2 A/g0^2 [I_b, i_p]).
    assert!(lin.current_gain[(0, 1)].abs() < 1e-9 * k_i);

    let k_x = lin.stiffness[(0, 0)];
    let exact = -MU0 * N * N * AREA * i_b * i_b / G0.powi(3);
    assert!(close(k_x, exact, 1e-12));
    assert!(close(
        k_x,
        -4.0 * B_BIAS * B_BIAS * AREA / (MU0 * G0),
        1e-12
    )); // (2.4)
    // Exact -1.504e6 N/m; the text prints -1.52e6 "N/m^2" (1 % high, wrong unit).
    assert!((k_x / 1e6 + 1.504).abs() < 0.0005, "K_x {k_x}");
    assert!((k_x / 1e6 + 1.52).abs() < 0.02);
}

/// The nonlinear force law printed in 2.11.1 at x != 0, and the gain and stiffness
/// closed forms at x != 0. Tolerance 1e-12 relative.
#[test]
fn sec_2_11_1_nonlinear_force_law_off_centre() {
    let net = two_horseshoes();
    let p = PreparedNetwork::new(&net).unwrap();
    let k = MU0 * N * N * AREA;
    for &(x, ip, ib) in &[
        (1e-4, 1.5, 6.32),
        (-2.5e-4, -3.0, 6.32),
        (5e-4, 0.7, 4.0),
        (-6e-4, 6.0, 6.5),
    ] {
        let pose = Pose::xy(x, 0.0);
        let d = (G0 - x).powi(2) * (G0 + x).powi(2);
        let printed = k * G0 * x / d * (ip * ip + ib * ib) + k * (G0 * G0 + x * x) / d * ib * ip;
        let lin = p
            .linearize(
                &pose,
                &selection(),
                &[ip, ib],
                &[ForceComponent::Fx],
                &[ForceComponent::Fx],
            )
            .unwrap();
        assert!(
            close(lin.force[0], printed, 1e-12),
            "{} vs {printed}",
            lin.force[0]
        );
        // K_i row: mu0 N^2 A/D [2 i_p g0 x + I_b (g0^2 + x^2), i_p (g0^2 + x^2) + 2 I_b g0 x].
        let kip = k / d * (2.0 * ip * G0 * x + ib * (G0 * G0 + x * x));
        let kib = k / d * (ip * (G0 * G0 + x * x) + 2.0 * ib * G0 * x);
        assert!(close(lin.current_gain[(0, 0)], kip, 1e-12));
        assert!(close(lin.current_gain[(0, 1)], kib, 1e-12));
        // K_xx = -(mu0 N^2 A/2) ((I_b + i_p)^2/(g0 - x)^3 + (I_b - i_p)^2/(g0 + x)^3).
        let kxx = -0.5
            * k
            * ((ib + ip).powi(2) / (G0 - x).powi(3) + (ib - ip).powi(2) / (G0 + x).powi(3));
        assert!(close(lin.stiffness[(0, 0)], kxx, 1e-12));
    }
}

/// The book's matrices of 2.11.1 out of the graph: R = (1/mu0) diag(2(g0 - x), 2(g0 + x)),
/// N = diag(N, N), A_x = (1/2mu0) diag(2A, -2A), up to ambkit's row choice: here the two
/// loops each cross both gaps of a horseshoe and there are two node rows (the book
/// eliminates them since both gaps carry the same flux).
#[test]
fn sec_2_11_1_book_matrices() {
    let net = two_horseshoes();
    let x = 1e-4;
    let m = book_matrices(&net, &Pose::xy(x, 0.0)).unwrap();
    assert_eq!(m.equations.loops.len(), 2);
    assert_eq!(m.equations.nodes.len(), 2);
    // Loop rows: sum of |entries| is 2 g/mu0 for the loop through horseshoe 1 or 2.
    for row in 0..2 {
        let total: f64 = (0..4).map(|c| m.r[(row, c)].abs()).sum();
        let uses_1 = m.r[(row, 0)] != 0.0;
        let g = if uses_1 { G0 - x } else { G0 + x };
        assert!(close(total, 2.0 * g / MU0, 1e-12));
        let n_total: f64 = (0..2).map(|c| m.n[(row, c)].abs()).sum();
        assert!(close(n_total, N, 1e-12));
    }
    assert!(close(
        m.force_summation[0][(0, 0)],
        AREA / (2.0 * MU0),
        1e-12
    ));
    assert!(close(
        m.force_summation[0][(2, 2)],
        -AREA / (2.0 * MU0),
        1e-12
    ));
}
