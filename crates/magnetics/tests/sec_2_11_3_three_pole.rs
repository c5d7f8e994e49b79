//! Spec 2.11.3: the three-pole stator with finite iron permeability (mu_r = 3000, legs
//! 300 g, rotor 600 g, back iron 900 g, all areas A).
//!
//! The network is derived from the description (fig 2.8, step 7 gaps, the four loop
//! equations), not from the printed matrices, which are partly garbled (see the errata
//! notes in each test).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    reason = "tests: fail loudly; index matrices by row and column as the text does"
)]

use ambkit_magnetics::builders::{ThreePoleParams, three_pole, three_pole_reduced_selection};
use ambkit_magnetics::{ForceComponent, MU0, Pose, linearize, wrench};

const G: f64 = 1.0e-3;
const A: f64 = 4.0e-4;
const N: f64 = 100.0;

fn unit() -> f64 {
    MU0 * N * N * A / (G * G)
}

fn force(i: [f64; 3], pose: Pose) -> [f64; 2] {
    let act = three_pole(&ThreePoleParams::spec_2_11_3(G, A, N).unwrap()).unwrap();
    let w = wrench(&act.network, &pose, &i).unwrap();
    [w.force[0], w.force[1]]
}

/// Exact coefficients of the centred force laws, from the equivalent circuit: each pole
/// has reluctance 1.1 g/(mu0 A); the rotor and back-iron rings, being symmetric, add
/// (0.2 + 0.3) g/(mu0 A) x 2/3 per pole pair.
fn exact_coefficients() -> (f64, f64) {
    // Pole flux for currents I: Phi_k = (N I_k - MMF_common) / R_pole, with the ring
    // segments. Computed independently here by nodal analysis of the 3 poles in a star
    // (ring delta -> star: each ring of three equal segments r is a star of r/3 arms).
    let r_pole = 1.1; // g/(mu0 A) units
    let r_star = (0.2 + 0.3) / 3.0;
    let r_arm = r_pole + r_star;
    // Phi_k = (N/r_arm)(I_k - mean(I)) in units of mu0 A/g; B_k = Phi_k / A.
    // f_x = sum B^2 A/(2 mu0) n_x: pole 2 n_x = cos 30, pole 3 n_x = -cos 30.
    // With I = (0,1,0): B = (N mu0/(g r_arm)) (-1/3, 2/3, -1/3).
    let b = [-1.0 / 3.0, 2.0 / 3.0, -1.0 / 3.0].map(|v| v / r_arm);
    let cos30 = 3.0_f64.sqrt() / 2.0;
    let cx = 0.5 * (b[1] * b[1] - b[2] * b[2]) * cos30; // coefficient of Q_x[1][1] = 1
    // With I = (1,0,0): B = (2/3, -1/3, -1/3)/r_arm; f_y = Q_y[0][0] c_y = 2 c_y.
    let b = [2.0 / 3.0, -1.0 / 3.0, -1.0 / 3.0].map(|v| v / r_arm);
    let fy = 0.5 * (b[0] * b[0] - 0.5 * b[1] * b[1] - 0.5 * b[2] * b[2]);
    (cx, fy / 2.0)
}

/// The printed quadratic forms, with the coefficients as arguments.
fn printed_law(i: [f64; 3], cx: f64, cy: f64) -> [f64; 2] {
    let qx = [[0.0, -1.0, 1.0], [-1.0, 1.0, 0.0], [1.0, 0.0, -1.0]];
    let qy = [[2.0, -1.0, -1.0], [-1.0, -1.0, 2.0], [-1.0, 2.0, -1.0]];
    let quad = |q: [[f64; 3]; 3]| {
        (0..3)
            .map(|a| (0..3).map(|b| i[a] * q[a][b] * i[b]).sum::<f64>())
            .sum::<f64>()
    };
    [cx * unit() * quad(qx), cy * unit() * quad(qy)]
}

/// The force coefficients of the centred laws `f_x = c_x (mu0 N^2 A/g^2) I^T Q_x I`,
/// `f_y = c_y (...) I^T Q_y I`.
///
/// Exact (from the described circuit, and equally from the text's own nominal R matrix):
/// `c_x = 0.089961`, `c_y = 0.051939` (relative 1e-10 against the independent
/// star-equivalent evaluation). The text prints 0.1199 and 0.0693: both are 4/3 of the
/// exact values (0.089961 x 4/3 = 0.11995, 0.051939 x 4/3 = 0.069252, matching the printed
/// digits), so the printed coefficients are inconsistent with the printed R (errata).
/// For reference: ideal iron gives 0.14434 and 0.08333; legs only (rings ignored) 0.11929
/// and 0.06887.
#[test]
fn sec_2_11_3_three_pole_force_coefficients() {
    let fx = force([0.0, 1.0, 0.0], Pose::CENTRED)[0] / unit();
    let fy = force([1.0, 0.0, 0.0], Pose::CENTRED)[1] / unit() / 2.0;
    let (cx, cy) = exact_coefficients();
    assert!(
        (fx - cx).abs() <= 1e-10 * cx,
        "fx coefficient {fx} vs exact {cx}"
    );
    assert!(
        (fy - cy).abs() <= 1e-10 * cy,
        "fy coefficient {fy} vs exact {cy}"
    );
    assert!((fx - 0.089961).abs() <= 1e-5, "c_x = {fx}");
    assert!((fy - 0.051939).abs() <= 1e-5, "c_y = {fy}");
    // The printed digits are 4/3 of the exact coefficients (to the printed rounding).
    assert!((fx * 4.0 / 3.0 - 0.1199).abs() <= 0.5e-4, "printed 0.1199");
    assert!((fy * 4.0 / 3.0 - 0.0693).abs() <= 0.5e-4, "printed 0.0693");
}

/// The centred force laws f = I^T Q I for arbitrary currents (relative 1e-10 with the
/// exact coefficients), including the null direction I_1 = I_2 = I_3 (no force).
#[test]
fn sec_2_11_3_three_pole_quadratic_force_laws() {
    let (cx, cy) = exact_coefficients();
    for i in [
        [1.0, 0.0, 0.0],
        [0.3, -1.2, 0.7],
        [2.0, 1.0, -0.5],
        [-0.4, 0.9, 1.6],
    ] {
        let f = force(i, Pose::CENTRED);
        let p = printed_law(i, cx, cy);
        for k in 0..2 {
            assert!(
                (f[k] - p[k]).abs() <= 1e-10 * unit() * 10.0,
                "I = {i:?}: f[{k}] = {} vs law {}",
                f[k],
                p[k]
            );
        }
    }
    let f = force([1.5, 1.5, 1.5], Pose::CENTRED);
    assert!(f[0].abs() < 1e-12 * unit() && f[1].abs() < 1e-12 * unit());
}

/// The reduced selection I_3 = -I_1 - I_2. The printed matrices [-3 -3; -3 0] and
/// [1 -1; -1 -2] are right; the printed closed form of f_x, `-0.3597 (I_1^2 + I_1 I_2)`,
/// is not: the matrix gives `-3 c_x (I_1^2 + 2 I_1 I_2)` (errata; the text's
/// 0.3597 = 3 x 0.1199 inherits the coefficient error). f_y's closed form
/// `0.2079 (I_1^2 - 2 I_1 I_2 - 2 I_2^2)` is right. Relative 1e-10.
#[test]
fn sec_2_11_3_three_pole_reduced_force_laws() {
    let (cx, cy) = exact_coefficients();
    let c = three_pole_reduced_selection().unwrap();
    for (i1, i2) in [(1.0, 0.0), (0.0, 1.0), (0.7, -0.4), (1.3, 0.6)] {
        let i = c.currents(&[i1, i2]).unwrap();
        let f = force([i[0], i[1], i[2]], Pose::CENTRED);
        let fx = -3.0 * cx * unit() * (i1 * i1 + 2.0 * i1 * i2);
        let fy = 3.0 * cy * unit() * (i1 * i1 - 2.0 * i1 * i2 - 2.0 * i2 * i2);
        assert!((f[0] - fx).abs() <= 1e-9 * unit(), "fx {} vs {fx}", f[0]);
        assert!((f[1] - fy).abs() <= 1e-9 * unit(), "fy {} vs {fy}", f[1]);
    }
    // The printed closed form of f_x differs whenever I_1 I_2 != 0.
    let (i1, i2) = (1.0, 1.0);
    let printed = -3.0 * cx * unit() * (i1 * i1 + i1 * i2);
    let f = force([1.0, 1.0, -2.0], Pose::CENTRED);
    assert!((f[0] - printed).abs() > 0.1 * unit());
    // The printed 0.3597 and 0.2079 are 3 x the printed 0.1199 and 0.0693; exact:
    // 3 c_x = 0.26988, 3 c_y = 0.15582.
    assert!((3.0 * cx - 0.26988).abs() <= 1e-5);
    assert!((3.0 * cy - 0.15582).abs() <= 1e-5);
}

/// K_i = df/dI at the centre: the gradient of the quadratic forms, `2 Q I`. The printed
/// matrix drops the factor 2: with its own coefficients its entries
/// `0.1199 (I_3 - I_2)` etc. should read `2 x 0.1199 (I_3 - I_2)` and
/// `0.0693 (2 I_1 - I_2 - I_3)` should read `2 x 0.0693 (...)`; exactly,
/// `0.17992 (I_3 - I_2)` and `0.10388 (2 I_1 - I_2 - I_3)` (errata). Absolute 1e-8 in
/// units of mu0 N^2 A/g^2.
#[test]
fn sec_2_11_3_three_pole_current_gain() {
    let (cx, cy) = exact_coefficients();
    let act = three_pole(&ThreePoleParams::spec_2_11_3(G, A, N).unwrap()).unwrap();
    let i = [0.8, -0.3, 1.1];
    let lin = linearize(
        &act.network,
        &Pose::CENTRED,
        &act.selection.matrix,
        &i,
        &[ForceComponent::Fx, ForceComponent::Fy],
    )
    .unwrap();
    let u = unit();
    let expected = [
        [
            2.0 * cx * (i[2] - i[1]),
            2.0 * cx * (i[1] - i[0]),
            2.0 * cx * (i[0] - i[2]),
        ],
        [
            2.0 * cy * (2.0 * i[0] - i[1] - i[2]),
            2.0 * cy * (2.0 * i[2] - i[0] - i[1]),
            2.0 * cy * (2.0 * i[1] - i[0] - i[2]),
        ],
    ];
    for r in 0..2 {
        for c in 0..3 {
            let k = lin.current_gain[(r, c)] / u;
            assert!(
                (k - expected[r][c]).abs() <= 1e-8,
                "K_i[{r}][{c}] = {k} vs {}",
                expected[r][c]
            );
        }
    }
}

/// Off centre the laws are the full nonlinear ones: check them against a direct
/// evaluation of the equivalent circuit at x = 0.1 g, y = -0.2 g (relative 1e-9).
#[test]
fn sec_2_11_3_three_pole_nonlinear_force_off_centre() {
    let (x, y) = (0.1 * G, -0.2 * G);
    let i = [1.0, -0.5, 0.2];
    let f = force(i, Pose::xy(x, y));
    let s30 = 0.5;
    let c30 = 3.0_f64.sqrt() / 2.0;
    let g = [G - y, G + s30 * y - c30 * x, G + s30 * y + c30 * x];
    let normals = [[0.0, 1.0], [c30, -s30], [-c30, -s30]];
    // Star equivalent: arm k = gap + leg + ring star arm; common node potential u.
    let r: Vec<f64> = g
        .iter()
        .map(|gk| (gk + 300.0 * G / 3000.0 + (600.0 + 900.0) * G / 3000.0 / 3.0) / (MU0 * A))
        .collect();
    let u = (0..3).map(|k| N * i[k] / r[k]).sum::<f64>() / (0..3).map(|k| 1.0 / r[k]).sum::<f64>();
    let mut expected = [0.0; 2];
    for k in 0..3 {
        let b = (N * i[k] - u) / r[k] / A;
        for d in 0..2 {
            expected[d] += b * b * A / (2.0 * MU0) * normals[k][d];
        }
    }
    for d in 0..2 {
        assert!(
            (f[d] - expected[d]).abs() <= 1e-9 * expected[d].abs().max(1e-3),
            "f[{d}] = {} vs {}",
            f[d],
            expected[d]
        );
    }
}
