//! Spec 2.11.6: the planar force-and-moment actuators (five legs, fig 2.10; six legs,
//! fig 2.11), ideal iron, equal turns N, full legs of area A_g and paired x legs of
//! area A_g/2 at `y = +-d`.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    reason = "tests: fail loudly; index matrices by row and column as the text does"
)]

use ambkit_magnetics::builders::{PlanarParams, planar_five_leg, planar_six_leg};
use ambkit_magnetics::current_selection::null_space;
use ambkit_magnetics::{
    CurrentSelection, ForceComponent, MU0, Pose, book_matrices, linearize, wrench,
};
use faer::Mat;

const G: f64 = 0.8e-3;
const AG: f64 = 4.0e-4;
const N: f64 = 150.0;
const D: f64 = 0.03;
const IB: f64 = 2.0;

fn params() -> PlanarParams {
    PlanarParams {
        gap: G,
        leg_area: AG,
        turns: N,
        offset: D,
        reach: 0.05,
    }
}

/// `mu0 N^2 A_g / (2 g^2)`, the text's prefactor.
fn k() -> f64 {
    MU0 * N * N * AG / (2.0 * G * G)
}

const COMPONENTS: [ForceComponent; 3] =
    [ForceComponent::Fx, ForceComponent::Fy, ForceComponent::Mz];

fn printed_projected_c() -> [[f64; 4]; 5] {
    [
        [1.2, 0.0, 0.0, 0.8],
        [0.2, -1.0, 0.0, -1.2],
        [-0.8, 0.0, 1.0, 0.8],
        [-0.8, 0.0, -1.0, 0.8],
        [0.2, 1.0, 0.0, -1.2],
    ]
}

fn assert_matrix(m: &Mat<f64>, expected: &[[f64; 4]], tol: f64, what: &str) {
    for (i, row) in expected.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            assert!(
                (m[(i, j)] - v).abs() <= tol,
                "{what}[{i}][{j}] = {} vs {v}",
                m[(i, j)]
            );
        }
    }
}

/// The gaps of the five-leg builder are the text's `g_1 = g0 - x`, `g_2 = g0 - y`,
/// `g_3 = g0 + x - d theta`, `g_4 = g0 + x + d theta`, `g_5 = g0 + y` (relative 1e-12).
#[test]
fn sec_2_11_6_five_leg_gaps() {
    let act = planar_five_leg(&params()).unwrap();
    let (x, y, th) = (1e-5, -2e-5, 1e-4);
    let pose = Pose {
        translation: [x, y, 0.0],
        rotation: [0.0, 0.0, th],
    };
    let sol = ambkit_magnetics::solve_fluxes(&act.network, &pose, &[1.0; 5]).unwrap();
    let expected = [G - x, G - y, G + x - D * th, G + x + D * th, G + y];
    for ((_, g), e) in sol.gap_lengths.iter().zip(expected) {
        assert!((g - e).abs() <= 1e-12 * G, "gap {g} vs {e}");
    }
}

/// The null space of N is `{1 1 1 1 1}` and the projection `c (c^T c)^-1 c^T C` gives
/// the printed `C = [1.2 0 0 0.8; 0.2 -1 0 -1.2; -0.8 0 1 0.8; -0.8 0 -1 0.8;
/// 0.2 1 0 -1.2]` exactly, both with the text's basis `c = 0.2 [4 3 2 1; -1 3 2 1; ...]`
/// and with `c` derived from the network's own N (absolute 1e-12).
#[test]
fn sec_2_11_6_five_leg_projected_selection() {
    let act = planar_five_leg(&params()).unwrap();
    let c_text = Mat::from_fn(5, 4, |i, j| {
        0.2 * [
            [4.0, 3.0, 2.0, 1.0],
            [-1.0, 3.0, 2.0, 1.0],
            [-1.0, -2.0, 2.0, 1.0],
            [-1.0, -2.0, -3.0, 1.0],
            [-1.0, -2.0, -3.0, -4.0],
        ][i][j]
    });
    let p1 = act.selection.project_onto(&c_text).unwrap();
    assert_matrix(&p1.matrix, &printed_projected_c(), 1e-12, "C (text basis)");

    let book = book_matrices(&act.network, &Pose::CENTRED).unwrap();
    let z = null_space(&book.n).unwrap();
    assert_eq!(z.ncols(), 1);
    let s = z[(0, 0)];
    for i in 0..5 {
        assert!(
            (z[(i, 0)] - s).abs() <= 1e-12,
            "null(N) is along {{1 1 1 1 1}}"
        );
    }
    let p2 = act.selection.project_out_null_currents(&book.n).unwrap();
    assert_matrix(&p2.matrix, &printed_projected_c(), 1e-12, "C (from N)");
}

/// Projection changes no force: only current in null(N) is removed (relative 1e-12).
#[test]
fn sec_2_11_6_five_leg_projection_keeps_forces() {
    let act = planar_five_leg(&params()).unwrap();
    let book = book_matrices(&act.network, &Pose::CENTRED).unwrap();
    let p = act.selection.project_out_null_currents(&book.n).unwrap();
    let ctl = [0.3, -0.2, 0.4, IB];
    let pose = Pose::xy(2e-5, -1e-5);
    let w1 = wrench(&act.network, &pose, &act.selection.currents(&ctl).unwrap()).unwrap();
    let w2 = wrench(&act.network, &pose, &p.currents(&ctl).unwrap()).unwrap();
    for c in 0..6 {
        let (a, b) = (w1.to_array()[c], w2.to_array()[c]);
        assert!((a - b).abs() <= 1e-12 * k() * IB * IB);
    }
}

/// Centred force and moment of the five-leg actuator for arbitrary controls:
/// `f_x = (mu0 N^2 A_g/2g^2)(4 I_b i_x - i_theta^2)` (the coupling term),
/// `f_y = 2 mu0 N^2 A_g I_b i_y / g^2`,
/// `m_z = (mu0 N^2 A_g d / g^2)(I_b i_theta - i_x i_theta)`, all as printed (relative
/// 1e-10).
#[test]
fn sec_2_11_6_five_leg_force_and_moment() {
    let act = planar_five_leg(&params()).unwrap();
    let book = book_matrices(&act.network, &Pose::CENTRED).unwrap();
    let c = act.selection.project_out_null_currents(&book.n).unwrap();
    for (ix, iy, it) in [
        (0.3, 0.0, 0.0),
        (0.0, 0.0, 0.5),
        (0.4, -0.3, 0.6),
        (-0.2, 0.7, -0.4),
    ] {
        let w = wrench(
            &act.network,
            &Pose::CENTRED,
            &c.currents(&[ix, iy, it, IB]).unwrap(),
        )
        .unwrap();
        let fx = k() * (4.0 * IB * ix - it * it);
        let fy = 2.0 * MU0 * N * N * AG * IB * iy / (G * G);
        let mz = MU0 * N * N * AG * D / (G * G) * (IB * it - ix * it);
        let s = k() * IB * IB;
        assert!(
            (w.force[0] - fx).abs() <= 1e-10 * s,
            "fx {} vs {fx}",
            w.force[0]
        );
        assert!(
            (w.force[1] - fy).abs() <= 1e-10 * s,
            "fy {} vs {fy}",
            w.force[1]
        );
        assert!(
            (w.moment[2] - mz).abs() <= 1e-10 * s * D,
            "mz {} vs {mz}",
            w.moment[2]
        );
        assert!(w.force[2].abs() <= 1e-10 * s && w.moment[0].abs() <= 1e-10 * s);
    }
}

/// The five-leg K_i at a non-zero operating point (columns i_x, i_y, i_theta):
/// `K_i = (2 mu0 N^2 A_g/g^2) [I_b 0 -i_theta/2; 0 I_b 0; -d i_theta/2 0 d(I_b - i_x)/2]`,
/// the derivative of the printed force laws. The text prints
/// `(2 mu0 N^2 A_g I_b/g^2)[I_b 0 -0.25 i_theta; 0 I_b 0; -0.25 d i_theta 0
/// 0.5 d (I_b - 0.5 i_x)]`: a stray I_b in the prefactor, and the coupling entries
/// halved (-0.25 for -0.5, 0.5 i_x for i_x) (errata). Relative 1e-9.
#[test]
fn sec_2_11_6_five_leg_current_gain_coupling() {
    let act = planar_five_leg(&params()).unwrap();
    let book = book_matrices(&act.network, &Pose::CENTRED).unwrap();
    let c = act.selection.project_out_null_currents(&book.n).unwrap();
    let (ix, iy, it) = (0.3, -0.2, 0.5);
    let lin = linearize(
        &act.network,
        &Pose::CENTRED,
        &c.matrix,
        &[ix, iy, it, IB],
        &COMPONENTS,
    )
    .unwrap();
    let p = 2.0 * MU0 * N * N * AG / (G * G);
    let expected = [
        [p * IB, 0.0, -p * it / 2.0],
        [0.0, p * IB, 0.0],
        [-p * D * it / 2.0, 0.0, p * D * (IB - ix) / 2.0],
    ];
    for r in 0..3 {
        for col in 0..3 {
            let v = lin.current_gain[(r, col)];
            assert!(
                (v - expected[r][col]).abs() <= 1e-9 * p * IB,
                "K_i[{r}][{col}] = {v} vs {}",
                expected[r][col]
            );
        }
    }
    // At i = 0 the coupling vanishes: decoupled, as the text says.
    let lin0 = linearize(
        &act.network,
        &Pose::CENTRED,
        &c.matrix,
        &[0.0, 0.0, 0.0, IB],
        &COMPONENTS,
    )
    .unwrap();
    let diag = [p * IB, p * IB, p * D * IB / 2.0];
    for r in 0..3 {
        for col in 0..3 {
            let e = if r == col { diag[r] } else { 0.0 };
            assert!((lin0.current_gain[(r, col)] - e).abs() <= 1e-9 * p * IB);
        }
    }
}

/// The six-leg selection is already orthogonal to null(N): the projection leaves it
/// unchanged (absolute 1e-12).
#[test]
fn sec_2_11_6_six_leg_selection_orthogonal_to_null() {
    let act = planar_six_leg(&params()).unwrap();
    let book = book_matrices(&act.network, &Pose::CENTRED).unwrap();
    let p = act.selection.project_out_null_currents(&book.n).unwrap();
    for i in 0..6 {
        for j in 0..4 {
            assert!((p.matrix[(i, j)] - act.selection.matrix[(i, j)]).abs() <= 1e-12);
        }
    }
    let _ = CurrentSelection::identity(6).unwrap();
}

/// The six-leg actuator is linear in its controls and fully decoupled for arbitrary
/// controls: `f_x = 2 mu0 N^2 I_b A_g i_x / g^2`, `f_y = 2 mu0 N^2 I_b A_g i_y / g^2`
/// (as printed) and `m_z = 2 mu0 N^2 I_b A_g d i_theta / g^2`. The text prints
/// `m_z = 4 mu0 N^2 I_b A_g d i_theta / g^2` (quadratic-form entries 4 instead of 2) and
/// `K_i = (2 mu0 N^2 A_g I_b/g^2) diag(I_b, I_b, 2 d I_b)`; with the same legs as the
/// five-leg actuator (half-area pairs at +-d), each pair gives the five-leg moment
/// `mu0 N^2 A_g d I_b i_theta / g^2`, two pairs twice that, so
/// `K_i = (2 mu0 N^2 A_g I_b/g^2) diag(1, 1, d)` (errata). Relative 1e-10.
#[test]
fn sec_2_11_6_six_leg_decoupled() {
    let act = planar_six_leg(&params()).unwrap();
    let p = 2.0 * MU0 * N * N * AG * IB / (G * G);
    for (ix, iy, it) in [
        (0.3, 0.0, 0.0),
        (0.0, 0.0, 0.5),
        (0.4, -0.3, 0.6),
        (-0.2, 0.7, -0.4),
    ] {
        let w = wrench(
            &act.network,
            &Pose::CENTRED,
            &act.selection.currents(&[ix, iy, it, IB]).unwrap(),
        )
        .unwrap();
        assert!((w.force[0] - p * ix).abs() <= 1e-10 * p);
        assert!((w.force[1] - p * iy).abs() <= 1e-10 * p);
        assert!(
            (w.moment[2] - p * D * it).abs() <= 1e-10 * p * D,
            "mz {}",
            w.moment[2]
        );
        let lin = linearize(
            &act.network,
            &Pose::CENTRED,
            &act.selection.matrix,
            &[ix, iy, it, IB],
            &COMPONENTS,
        )
        .unwrap();
        let diag = [p, p, p * D];
        for r in 0..3 {
            for col in 0..3 {
                let e = if r == col { diag[r] } else { 0.0 };
                assert!(
                    (lin.current_gain[(r, col)] - e).abs() <= 1e-9 * p,
                    "K_i[{r}][{col}] = {} vs {e}",
                    lin.current_gain[(r, col)]
                );
            }
        }
    }
}
