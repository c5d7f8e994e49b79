//! Current selection laws `I = C Î` (spec 2.10 step 8, 2.11.1, 2.11.5, 2.11.6).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    reason = "tests: fail loudly; index matrices by row and column as the text does"
)]

use ambkit_magnetics::CurrentSelection;
use ambkit_magnetics::current_selection::{column_space, null_space};
use faer::Mat;
use std::f64::consts::PI;

#[test]
fn user_given_matrix_is_validated() {
    let c =
        CurrentSelection::from_rows(&[vec![1.0, 1.0], vec![-1.0, 1.0]], &["i_p", "I_b"]).unwrap();
    assert_eq!((c.coils(), c.controls()), (2, 2));
    assert_eq!(c.currents(&[0.5, 6.32]).unwrap(), vec![6.82, 5.82]);
    assert!(c.currents(&[1.0]).is_err());
    assert!(c.check_coils(2).is_ok() && c.check_coils(3).is_err());
    // Ragged rows, a NaN, a name count that does not match.
    assert!(CurrentSelection::from_rows(&[vec![1.0], vec![1.0, 2.0]], &["a"]).is_err());
    let e = CurrentSelection::from_rows(&[vec![1.0, f64::NAN]], &["i_x", "I_b"]).unwrap_err();
    assert!(e.to_string().contains("I_b"), "{e}");
    assert!(CurrentSelection::new(Mat::zeros(2, 2), vec!["a".into()]).is_err());
    assert!(CurrentSelection::new(Mat::zeros(0, 0), vec![]).is_err());
}

/// The rule of 2.11.5 for the eight-pole stator of 2.11.2 (poles at 0, 45, ... deg)
/// reproduces the text's C (`1 0 1; -0.707 -0.707 -1; 0 1 1; ...`), to its 3 digits.
#[test]
fn sec_2_11_5_rule_reproduces_eight_pole_c() {
    let angles: Vec<f64> = (0..8).map(|k| k as f64 * PI / 4.0).collect();
    let c = CurrentSelection::heteropolar(&angles).unwrap();
    let printed = [
        [1.0, 0.0, 1.0],
        [-0.707, -0.707, -1.0],
        [0.0, 1.0, 1.0],
        [0.707, -0.707, -1.0],
        [-1.0, 0.0, 1.0],
        [0.707, 0.707, -1.0],
        [0.0, -1.0, 1.0],
        [-0.707, 0.707, -1.0],
    ];
    for (i, row) in printed.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            assert!((c.matrix[(i, j)] - v).abs() < 5e-4, "C[{i}][{j}]");
        }
    }
    assert_eq!(c.control_names, vec!["i_x", "i_y", "I_b"]);
    assert!(CurrentSelection::heteropolar(&[0.0, 1.0, 2.0]).is_err());
    assert!(CurrentSelection::heteropolar(&[0.0, f64::NAN]).is_err());
}

/// Horseshoe wiring: adjacent poles in series with opposite sense, one current per
/// horseshoe `I_b + cos phi i_x + sin phi i_y`. For two horseshoes (poles at +-10 deg and
/// 180 +- 10 deg) this is the push-pull `C` of 2.11.1 in its first and last columns.
#[test]
fn horseshoe_wiring() {
    let d = 10.0_f64.to_radians();
    let c = CurrentSelection::horseshoe(&[-d, d, PI - d, PI + d]).unwrap();
    let expected = [
        [1.0, 0.0, 1.0],
        [-1.0, 0.0, -1.0],
        [-1.0, 0.0, 1.0],
        [1.0, 0.0, -1.0],
    ];
    for (i, row) in expected.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            assert!((c.matrix[(i, j)] - v).abs() < 1e-12, "C[{i}][{j}]");
        }
    }
    // Eight-pole quadrant wiring: four horseshoes on +x, +y, -x, -y.
    let q: Vec<f64> = (0..8)
        .map(|k| (k as f64 * 45.0 - 22.5).to_radians())
        .collect();
    let c = CurrentSelection::horseshoe(&q).unwrap();
    for m in 0..4 {
        let phi = m as f64 * PI / 2.0;
        for s in 0..2 {
            let sign = if s == 0 { 1.0 } else { -1.0 };
            let row = 2 * m + s;
            assert!((c.matrix[(row, 0)] - sign * phi.cos()).abs() < 1e-12);
            assert!((c.matrix[(row, 1)] - sign * phi.sin()).abs() < 1e-12);
            assert!((c.matrix[(row, 2)] - sign).abs() < 1e-12);
        }
    }
}

/// Spec 2.11.6: `C' = c (c^T c)^-1 c^T C` with the text's basis c gives the printed
/// `C = [1.2 0 0 0.8; 0.2 -1 0 -1.2; -0.8 0 1 0.8; -0.8 0 -1 0.8; 0.2 1 0 -1.2]`
/// (absolute 1e-12); the same from the text's N via its row space; projecting twice
/// changes nothing; and a rank-deficient basis is an error.
#[test]
fn sec_2_11_6_projection() {
    let c = CurrentSelection::from_rows(
        &[
            vec![1.0, 0.0, 0.0, 1.0],
            vec![0.0, -1.0, 0.0, -1.0],
            vec![-1.0, 0.0, 1.0, 1.0],
            vec![-1.0, 0.0, -1.0, 1.0],
            vec![0.0, 1.0, 0.0, -1.0],
        ],
        &["i_x", "i_y", "i_theta", "I_b"],
    )
    .unwrap();
    let basis = Mat::from_fn(5, 4, |i, j| {
        0.2 * [
            [4.0, 3.0, 2.0, 1.0],
            [-1.0, 3.0, 2.0, 1.0],
            [-1.0, -2.0, 2.0, 1.0],
            [-1.0, -2.0, -3.0, 1.0],
            [-1.0, -2.0, -3.0, -4.0],
        ][i][j]
    });
    let printed = [
        [1.2, 0.0, 0.0, 0.8],
        [0.2, -1.0, 0.0, -1.2],
        [-0.8, 0.0, 1.0, 0.8],
        [-0.8, 0.0, -1.0, 0.8],
        [0.2, 1.0, 0.0, -1.2],
    ];
    let check = |m: &Mat<f64>| {
        for (i, row) in printed.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert!(
                    (m[(i, j)] - v).abs() <= 1e-12,
                    "C[{i}][{j}] = {}",
                    m[(i, j)]
                );
            }
        }
    };
    let p = c.project_onto(&basis).unwrap();
    check(&p.matrix);
    // The text's N (5 x 5, last row zero).
    let n = Mat::from_fn(5, 5, |i, j| {
        if i < 4 && j == i {
            1.0
        } else if i < 4 && j == i + 1 {
            -1.0
        } else {
            0.0
        }
    });
    let z = null_space(&n).unwrap();
    assert_eq!(z.ncols(), 1);
    let p2 = c.project_out_null_currents(&n).unwrap();
    check(&p2.matrix);
    check(&p2.project_out_null_currents(&n).unwrap().matrix);
    assert_eq!(column_space(&basis).unwrap().ncols(), 4);
    // A dependent column makes c^T c singular.
    let bad = Mat::from_fn(5, 2, |i, _| i as f64);
    assert!(c.project_onto(&bad).is_err());
    assert!(c.project_onto(&Mat::zeros(4, 4)).is_err());
    assert!(c.project_out_null_currents(&Mat::zeros(5, 5)).is_err());
}

#[test]
fn identity_selection() {
    let c = CurrentSelection::identity(3).unwrap();
    assert_eq!(c.control_names, vec!["I_1", "I_2", "I_3"]);
    assert_eq!(c.currents(&[1.0, 2.0, 3.0]).unwrap(), vec![1.0, 2.0, 3.0]);
}
