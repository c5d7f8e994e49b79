//! Spec 2.11.4: the six-pole actuator (ideal iron, equal gaps and turns).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    reason = "tests: fail loudly; index matrices by row and column as the text does"
)]

use ambkit_magnetics::builders::{HeteropolarParams, heteropolar};
use ambkit_magnetics::{ForceComponent, MU0, Pose, linearize, wrench};
use std::f64::consts::PI;

const G: f64 = 0.5e-3;
const A: f64 = 3.0e-4;
const N: f64 = 120.0;
const IB: f64 = 2.0;

fn six_pole() -> ambkit_magnetics::builders::Actuator {
    // Poles at 90, 150, ..., 30 deg: g_1 = g - y, g_2 = g - 0.5 y + 0.866 x, ...
    heteropolar(&HeteropolarParams::symmetric(6, PI / 2.0, G, A, N)).unwrap()
}

const XY: [ForceComponent; 2] = [ForceComponent::Fx, ForceComponent::Fy];

/// The builder's gaps reproduce the text's `g_1 .. g_6` (printed to 3 digits: 0.866).
#[test]
fn sec_2_11_4_six_pole_gap_geometry() {
    let act = six_pole();
    let printed = [
        [0.0, 1.0],
        [-0.866, 0.5],
        [-0.866, -0.5],
        [0.0, -1.0],
        [0.866, -0.5],
        [0.866, 0.5],
    ];
    for ((_, _, gap), p) in act.network.air_gaps().zip(printed) {
        // g = g0 - n . t, the text writes g = g - n_y y - n_x x.
        assert!((gap.normal[0] - p[0]).abs() < 5e-4 && (gap.normal[1] - p[1]).abs() < 5e-4);
    }
}

/// The rule of 2.11.5 gives the text's C (rows `0 1 1; 0.866 -0.5 -1; ...`), to its
/// printed 3 digits.
#[test]
fn sec_2_11_4_six_pole_selection_matches_text() {
    let c = six_pole().selection;
    let printed = [
        [0.0, 1.0, 1.0],
        [0.866, -0.5, -1.0],
        [-0.866, -0.5, 1.0],
        [0.0, 1.0, -1.0],
        [0.866, -0.5, 1.0],
        [-0.866, -0.5, -1.0],
    ];
    for (i, row) in printed.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            assert!((c.matrix[(i, j)] - v).abs() < 5e-4, "C[{i}][{j}]");
        }
    }
}

/// Centred forces `f_x = 3 mu0 N^2 A I_b i_px / g^2` (exactly linear in the controls) and
/// `K_i = 3 mu0 N^2 A I_b / g^2`, decoupled. Relative 1e-10.
#[test]
fn sec_2_11_4_six_pole_current_gain() {
    let act = six_pole();
    let ki = 3.0 * MU0 * N * N * A * IB / (G * G);
    for (ix, iy) in [(0.3, 0.0), (0.0, -0.4), (0.25, 0.5)] {
        let i = act.selection.currents(&[ix, iy, IB]).unwrap();
        let w = wrench(&act.network, &Pose::CENTRED, &i).unwrap();
        assert!((w.force[0] - ki * ix).abs() <= 1e-10 * ki);
        assert!((w.force[1] - ki * iy).abs() <= 1e-10 * ki);
    }
    let lin = linearize(
        &act.network,
        &Pose::CENTRED,
        &act.selection.matrix,
        &[0.0, 0.0, IB],
        &XY,
    )
    .unwrap();
    let expected = [[ki, 0.0], [0.0, ki]];
    for r in 0..2 {
        for c in 0..2 {
            assert!((lin.current_gain[(r, c)] - expected[r][c]).abs() <= 1e-10 * ki);
        }
    }
}

/// The K_x matrix at non-zero control currents:
/// `K_x = -(mu0 N^2 A/(2 g^3)) [4.5 i_x^2 + 1.5 i_y^2 + 6 I_b^2, 3 i_x i_y; 3 i_x i_y,
/// 1.5 i_x^2 + 4.5 i_y^2 + 6 I_b^2]`, and `-3 mu0 N^2 I_b^2 A/g^3` at zero control.
/// Relative 1e-9 (analytic), and 1e-6 against central differences of the force.
#[test]
fn sec_2_11_4_six_pole_stiffness() {
    let act = six_pole();
    let k0 = MU0 * N * N * A / (2.0 * G * G * G);
    for (ix, iy) in [(0.0, 0.0), (0.6, 0.0), (0.0, -0.7), (0.5, 0.8)] {
        let lin = linearize(
            &act.network,
            &Pose::CENTRED,
            &act.selection.matrix,
            &[ix, iy, IB],
            &XY,
        )
        .unwrap();
        let expected = [
            [
                -k0 * (4.5 * ix * ix + 1.5 * iy * iy + 6.0 * IB * IB),
                -k0 * 3.0 * ix * iy,
            ],
            [
                -k0 * 3.0 * ix * iy,
                -k0 * (1.5 * ix * ix + 4.5 * iy * iy + 6.0 * IB * IB),
            ],
        ];
        let scale = k0 * 6.0 * IB * IB;
        let i = act.selection.currents(&[ix, iy, IB]).unwrap();
        for r in 0..2 {
            for c in 0..2 {
                let k = lin.stiffness[(r, c)];
                assert!(
                    (k - expected[r][c]).abs() <= 1e-9 * scale,
                    "i = ({ix}, {iy}): K_x[{r}][{c}] = {k} vs {}",
                    expected[r][c]
                );
                let h = 1e-7 * G;
                let mut p = [0.0; 2];
                p[c] = h;
                let fp = wrench(&act.network, &Pose::xy(p[0], p[1]), &i).unwrap();
                let fm = wrench(&act.network, &Pose::xy(-p[0], -p[1]), &i).unwrap();
                let fd = -(fp.force[r] - fm.force[r]) / (2.0 * h);
                assert!((fd - k).abs() <= 1e-6 * scale, "fd {fd} vs {k}");
            }
        }
    }
    let lin = linearize(
        &act.network,
        &Pose::CENTRED,
        &act.selection.matrix,
        &[0.0, 0.0, IB],
        &XY,
    )
    .unwrap();
    let kx = -3.0 * MU0 * N * N * IB * IB * A / (G * G * G);
    assert!((lin.stiffness[(0, 0)] - kx).abs() <= 1e-10 * kx.abs());
}
