//! The linear model of Groom, NASA TM-112868 (eqs. 38-39, 48, 50-54) for the
//! documented eight-coil configuration (issue 6, item 8).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    reason = "tests: failures should panic; index loops mirror the tensor notation"
)]

use ambkit_levitation::{
    CoilArray, CurrentWeighting, LevitationError, LinearModel, MagnetCore, Ring, Suspension,
};

fn example() -> Suspension {
    Suspension::lgmss_example(0.10).unwrap()
}

/// Eq. 50-51: at I_o, B_x = B_y = B_(xy)z = B_xz = B_yz = 0 and F_z = m_c g.
/// Tolerance: 1e-9 relative to the scale of each quantity.
#[test]
fn eq_50_51_equilibrium_fields_and_lift() {
    let s = example();
    let m = LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap();
    let e = &m.equilibrium_field;
    let bzz = e.gradient[2][2];
    let h = s.height();
    assert!((bzz - s.required_bzz()).abs() < 1e-9 * bzz.abs());
    for v in [
        e.b[0] / h,
        e.b[1] / h,
        e.gradient[0][2],
        e.gradient[1][2],
        e.second_gradient[0][1][2] * h,
    ] {
        assert!(v.abs() < 1e-9 * bzz.abs(), "{v}");
    }
    let w = m.equilibrium_wrench();
    let mg = s.core().mass() * s.gravity();
    assert!(
        (w.force[2] - mg).abs() < 1e-9 * mg,
        "{} vs {mg}",
        w.force[2]
    );
    // Currents within limits, symmetric pattern: each ring equal by symmetry.
    let i = &m.equilibrium_currents;
    for n in 1..4 {
        assert!((i[n] - i[0]).abs() < 1e-9 * i[0].abs());
        assert!((i[4 + n] - i[4]).abs() < 1e-9 * i[4].abs().max(1e-12));
    }
    println!(
        "I_o = {i:?} A, m_c = {} kg, B_zz = {bzz} T/m",
        s.core().mass()
    );
}

/// Eqs. 38-39 and 48: the structural zeros and the identities of rows 4-6 and
/// 10-12 (exact), eq. 52-53 at equilibrium: A(7,5) = vM B_xx / m_c + ...
#[test]
fn eq_38_39_48_structure_of_a_and_b() {
    let s = example();
    let m = LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap();
    let (a, b) = (&m.a, &m.b);
    for r in 0..12 {
        for c in 0..12 {
            let v = a[r][c];
            let must_be_zero = match r {
                0..=2 | 6..=8 => c < 3 || (6..9).contains(&c),
                3..=5 => c != r - 3,
                _ => c != r - 3,
            };
            if must_be_zero {
                assert_eq!(v, 0.0, "A[{}][{}]", r + 1, c + 1);
            }
        }
    }
    for r in 3..6 {
        assert_eq!(a[r][r - 3], 1.0);
        assert_eq!(a[r + 6][r + 3], 1.0);
    }
    // Row 3 has zero position columns (third-order gradients dropped) and
    // row 9 has a zero theta_z entry.
    for c in 9..12 {
        assert_eq!(a[2][c], 0.0);
    }
    assert_eq!(a[8][5], 0.0);
    // B: rows 4-6 and 10-12 zero.
    for r in [3, 4, 5, 9, 10, 11] {
        assert!(b[r].iter().all(|&x| x == 0.0));
    }
    // Entries of eq. 39 with W2 at equilibrium (eqs. 52-53).
    let e = &m.equilibrium_field;
    let w = m.moment / m.mass;
    let rel = |x: f64, y: f64| (x - y).abs() <= 1e-12 * y.abs().max(1e-300);
    assert!(rel(a[6][4], w * e.gradient[0][0]), "eq. 52");
    assert!(rel(a[7][3], -w * e.gradient[1][1]), "eq. 53");
    assert!(rel(a[8][11], w * e.second_gradient[2][2][2]));
    assert!(rel(a[0][3], -m.moment * e.b[2] / m.inertia[0]));
    // B row 3 = W2 c_z K_(xy)z.
    for n in 0..8 {
        assert!(rel(b[2][n], m.moment * m.c_z * m.k.bxyz[n] / m.inertia[2]) || m.k.bxyz[n] == 0.0);
        assert!(rel(b[8][n], w * m.k.bzz[n]));
    }
}

/// The weighted variant satisfies eq. 54 too and minimizes its own norm.
#[test]
fn eq_54_weighted_equilibrium() {
    let s = example();
    let w = vec![1.0, 1.0, 1.0, 1.0, 4.0, 4.0, 4.0, 4.0];
    let m = LinearModel::new(&s, 0.0, &CurrentWeighting::Weighted(w.clone())).unwrap();
    let m0 = LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap();
    let e = &m.equilibrium_field;
    assert!((e.gradient[2][2] - s.required_bzz()).abs() < 1e-9 * s.required_bzz());
    let cost = |i: &[f64]| i.iter().zip(&w).map(|(x, w)| w * x * x).sum::<f64>();
    assert!(cost(&m.equilibrium_currents) <= cost(&m0.equilibrium_currents) * (1.0 + 1e-12));
    let r = LinearModel::new(&s, 0.0, &CurrentWeighting::RelativeToLimits).unwrap();
    assert_eq!(r.equilibrium_currents.len(), 8);
    assert!(matches!(
        LinearModel::new(&s, 0.0, &CurrentWeighting::Weighted(vec![1.0; 3])),
        Err(LevitationError::CurrentCountMismatch { .. })
    ));
}

/// Without the 45-degree offset of the outer ring, K_(xy)z = 0 for every coil:
/// rank 5, and the error names B_(xy)z and yaw.
#[test]
fn rank_deficient_array_names_missing_b_xyz() {
    let design = CoilArray::lgmss_coil_design();
    let array = CoilArray::planar_rings(
        &design,
        &[
            Ring::equally_spaced(0.10, 4, 0.0),
            Ring::equally_spaced(0.25, 4, 0.0),
        ],
        -0.10,
    )
    .unwrap();
    let s = Suspension::new(array, MagnetCore::lgmss_example(), 9.81).unwrap();
    let err = LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap_err();
    let text = err.to_string();
    println!("{text}");
    match err {
        LevitationError::RankDeficient { rank, missing, .. } => {
            assert_eq!(rank, 5);
            assert_eq!(missing, "B_(xy)z");
        }
        other => panic!("{other:?}"),
    }
    assert!(text.contains("yaw is uncontrollable"));
}

/// A single ring cannot control B_x and B_xz independently (reference 4).
#[test]
fn single_ring_is_rank_deficient() {
    let design = CoilArray::lgmss_coil_design();
    let array =
        CoilArray::planar_rings(&design, &[Ring::equally_spaced(0.20, 8, 0.0)], -0.10).unwrap();
    let s = Suspension::new(array, MagnetCore::lgmss_example(), 9.81).unwrap();
    let err = LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap_err();
    println!("{err}");
    assert!(matches!(err, LevitationError::RankDeficient { .. }));
}

/// Bad inputs: zero suspension height, a core inside a coil, equilibrium
/// currents beyond the limit.
#[test]
fn bad_inputs_height_core_inside_and_current_limit() {
    // Zero height: top faces through the centroid.
    let err = CoilArray::lgmss_eight_coil(0.0).unwrap_err();
    assert!(err.to_string().contains("suspension height"), "{err}");
    let design = CoilArray::lgmss_coil_design();
    let rings = [
        Ring::equally_spaced(0.10, 4, 0.0),
        Ring::equally_spaced(0.25, 4, std::f64::consts::FRAC_PI_4),
    ];
    let flat = CoilArray::planar_rings(&design, &rings, 0.0).unwrap();
    let err = Suspension::new(flat, MagnetCore::lgmss_example(), 9.81).unwrap_err();
    println!("{err}");
    assert!(matches!(
        err,
        LevitationError::InvalidParameter {
            parameter: "suspension height",
            ..
        } | LevitationError::CoreInsideCoil { .. }
    ));
    // Core inside a coil: a coil centred on the core.
    let inner =
        CoilArray::planar_rings(&design, &[Ring::equally_spaced(0.0, 1, 0.0)], 0.035).unwrap();
    let err = Suspension::new(inner, MagnetCore::lgmss_example(), 9.81).unwrap_err();
    println!("{err}");
    assert!(
        matches!(err, LevitationError::CoreInsideCoil { .. }),
        "{err:?}"
    );
    // Too heavy a core: 10 x the density needs 10 x the currents.
    let heavy = MagnetCore::from_remanence(0.010, 0.050, 1.2, 7500.0 * 200.0).unwrap();
    let s = example().with_core(heavy).unwrap();
    let err = LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap_err();
    println!("{err}");
    assert!(matches!(err, LevitationError::CurrentLimitExceeded { .. }));
    assert!(err.to_string().contains("equilibrium current"));
}
