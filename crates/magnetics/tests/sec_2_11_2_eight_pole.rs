//! Spec 2.11.2, the eight-pole heteropolar stator without iron reluctance: poles at
//! 0, 45, ..., 315 degrees, N turns each, the text's current selection C (8 x 3).
//! The text's 0.707 is 1/sqrt(2) (cos 45 deg); the test uses the exact value, so the
//! closed forms hold to rounding (with 0.707 they would be off by about 1e-4).
#![allow(clippy::unwrap_used, reason = "test helpers")]

use ambkit_magnetics::{
    AirGap, ForceComponent, MU0, MagneticNetwork, Pose, PreparedNetwork, book_matrices,
};
use faer::Mat;

const N: f64 = 120.0;
const G: f64 = 0.0006;
const AREA: f64 = 3.0e-4;
const IB: f64 = 2.5;

fn eight_pole() -> MagneticNetwork {
    let mut net = MagneticNetwork::new();
    let stator = net.add_node("stator");
    let rotor = net.add_node("rotor");
    for i in 0..8 {
        let t = i as f64 * std::f64::consts::FRAC_PI_4;
        let gap = AirGap {
            area: AREA,
            length: G,
            normal: [t.cos(), t.sin(), 0.0],
            lever: [0.0; 3],
        };
        let b = net
            .add_air_gap(format!("gap {}", i + 1), stator, rotor, gap)
            .unwrap();
        net.add_coil(format!("coil {}", i + 1), N, &[(b, 1.0)])
            .unwrap();
    }
    net
}

/// The text's C with 0.707 read as 1/sqrt(2).
fn selection() -> Mat<f64> {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let c = [
        [1.0, 0.0, 1.0],
        [-s, -s, -1.0],
        [0.0, 1.0, 1.0],
        [s, -s, -1.0],
        [-1.0, 0.0, 1.0],
        [s, s, -1.0],
        [0.0, -1.0, 1.0],
        [-s, s, -1.0],
    ];
    Mat::from_fn(8, 3, |i, j| c[i][j])
}

fn close(a: f64, b: f64, scale: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * scale
}

const XY: [ForceComponent; 2] = [ForceComponent::Fx, ForceComponent::Fy];

/// K_i = (4 mu0 A N^2/g^2) [I_b 0 i_px; 0 I_b i_py] at non-zero controls, K_i = 4 mu0 A
/// N^2 I_b/g^2 on the control columns; B_b = mu0 N I_b/g. Tolerance 1e-12 relative.
#[test]
fn sec_2_11_2_eight_pole_current_gain() {
    let p = PreparedNetwork::new(&eight_pole()).unwrap();
    let (ipx, ipy) = (0.6, -0.35);
    let lin = p
        .linearize(&Pose::CENTRED, &selection(), &[ipx, ipy, IB], &XY, &XY)
        .unwrap();
    let k = 4.0 * MU0 * AREA * N * N / (G * G);
    let expected = [[IB, 0.0, ipx], [0.0, IB, ipy]];
    for (r, row) in expected.iter().enumerate() {
        for (c, e) in row.iter().enumerate() {
            assert!(
                close(lin.current_gain[(r, c)], k * e, k * IB, 1e-12),
                "K_i[{r}][{c}] = {} expected {}",
                lin.current_gain[(r, c)],
                k * e
            );
        }
    }
    let bias = p
        .solve(&Pose::CENTRED, &[IB, -IB, IB, -IB, IB, -IB, IB, -IB])
        .unwrap();
    for (i, b) in bias.flux_density.iter().enumerate() {
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        assert!(close(*b, sign * MU0 * N * IB / G, MU0 * N * IB / G, 1e-12));
    }
}

/// The full K_x with its cross-coupling at non-zero controls. The text prints
/// K_x = -(mu0 A N^2/g^3) [3i_px^2 + i_py^2 + 4I_b^2, i_px i_py; ., i_px^2 + 3i_py^2 + 4I_b^2];
/// exact arithmetic on the text's own network gives an off-diagonal term 2 i_px i_py
/// (see errata); the diagonal matches. Tolerance 1e-12 relative to the largest entry.
#[test]
fn sec_2_11_2_eight_pole_stiffness_matrix() {
    let p = PreparedNetwork::new(&eight_pole()).unwrap();
    let k = MU0 * AREA * N * N / G.powi(3);
    for &(ipx, ipy) in &[(0.0, 0.0), (0.6, -0.35), (1.1, 0.8), (-0.5, 1.7)] {
        let lin = p
            .linearize(&Pose::CENTRED, &selection(), &[ipx, ipy, IB], &XY, &XY)
            .unwrap();
        let kx = &lin.stiffness;
        let scale = k * 4.0 * IB * IB;
        let xx = -k * (3.0 * ipx * ipx + ipy * ipy + 4.0 * IB * IB);
        let yy = -k * (ipx * ipx + 3.0 * ipy * ipy + 4.0 * IB * IB);
        let xy = -k * 2.0 * ipx * ipy;
        assert!(
            close(kx[(0, 0)], xx, scale, 1e-12),
            "xx {} {xx}",
            kx[(0, 0)]
        );
        assert!(
            close(kx[(1, 1)], yy, scale, 1e-12),
            "yy {} {yy}",
            kx[(1, 1)]
        );
        assert!(
            close(kx[(0, 1)], xy, scale, 1e-12),
            "xy {} {xy}",
            kx[(0, 1)]
        );
        assert!(
            close(kx[(1, 0)], xy, scale, 1e-12),
            "yx {} {xy}",
            kx[(1, 0)]
        );
    }
    // Zero controls: K_x = -4 mu0 A N^2 I_b^2/g^3 = -4 A B_b^2/(mu0 g), no coupling.
    let lin = p
        .linearize(&Pose::CENTRED, &selection(), &[0.0, 0.0, IB], &XY, &XY)
        .unwrap();
    let bb = MU0 * N * IB / G;
    assert!(close(
        lin.stiffness[(0, 0)],
        -4.0 * AREA * bb * bb / (MU0 * G),
        4.0 * k * IB * IB,
        1e-12
    ));
    assert!(lin.stiffness[(0, 1)].abs() < 1e-12 * k * IB * IB);
}

/// L = (mu0 N^2 A/8g) [7 -1 ...; -1 7 ...] and the slew bound 4.828 V_sup I_b/g of the
/// least-squares mapping (exactly (2 + 2 sqrt 2) V_sup I_b/g); the mapping itself is
/// (I_b/g) C^T. The exact bound under the selection law is 4 V_sup I_b/g along x and y.
/// Tolerance 1e-12 relative.
#[test]
fn sec_2_11_2_eight_pole_inductance_and_slew() {
    let p = PreparedNetwork::new(&eight_pole()).unwrap();
    let lin = p
        .linearize(&Pose::CENTRED, &selection(), &[0.0, 0.0, IB], &XY, &XY)
        .unwrap();
    let l = &lin.sensitivities.inductance;
    let l0 = MU0 * N * N * AREA / (8.0 * G);
    for i in 0..8 {
        for j in 0..8 {
            let e = if i == j { 7.0 } else { -1.0 };
            assert!(close(l[(i, j)], l0 * e, 7.0 * l0, 1e-12), "L[{i}][{j}]");
        }
    }
    let slew = lin.slew_rate_limit(&[0, 1]).unwrap();
    let c = selection();
    for r in 0..2 {
        for i in 0..8 {
            assert!(close(
                slew.mapping[(r, i)],
                IB / G * c[(i, r)],
                IB / G,
                1e-10
            ));
        }
        let ls = slew.least_squares[r];
        assert!(close(ls, (2.0 + 2.0 * 2f64.sqrt()) * IB / G, IB / G, 1e-10));
        assert!((ls * G / IB - 4.828).abs() < 5e-4, "printed 4.828");
        assert!(
            close(slew.exact[r], 4.0 * IB / G, IB / G, 1e-10),
            "exact {}",
            slew.exact[r]
        );
    }
}

/// The book's R, N, A_x, dR/dx out of the graph: 7 loops and 1 node row; every loop
/// row holds g_i/mu0 entries of two gaps, the node row mu0 A_g/mu0 = A_g; A_x
/// = (A_g/2mu0) diag(cos theta_i). ambkit's loops are a row-equivalent choice.
#[test]
fn sec_2_11_2_book_matrices_give_the_same_inductance() {
    let net = eight_pole();
    let m = book_matrices(&net, &Pose::xy(2e-5, -1e-5)).unwrap();
    assert_eq!(m.equations.loops.len(), 7);
    assert_eq!(m.equations.nodes.len(), 1);
    for c in 0..8 {
        assert!(close(m.r[(7, c)].abs(), AREA, AREA, 1e-15));
        let t = c as f64 * std::f64::consts::FRAC_PI_4;
        assert!(close(
            m.force_summation[0][(c, c)],
            AREA * t.cos() / (2.0 * MU0),
            AREA / MU0,
            1e-12
        ));
    }
    // L = W R^-1 N with W = diag(N A) equals the engine's inductance.
    let b = m.r.partial_piv_lu();
    use faer::linalg::solvers::Solve;
    let r_inv_n = b.solve(&m.n);
    let pose = Pose::xy(2e-5, -1e-5);
    let lin = PreparedNetwork::new(&net)
        .unwrap()
        .linearize(&pose, &selection(), &[0.0, 0.0, IB], &XY, &XY)
        .unwrap();
    let l = &lin.sensitivities.inductance;
    let l0 = MU0 * N * N * AREA / G;
    for i in 0..8 {
        for j in 0..8 {
            let w = N * AREA * r_inv_n[(i, j)];
            assert!(
                close(w, l[(i, j)], l0, 1e-10),
                "L[{i}][{j}] {w} vs {}",
                l[(i, j)]
            );
        }
    }
}
