//! Bad inputs give errors naming the element (issue 5 "Bad inputs"), and invariants of
//! the assembly and the eigen solvers: symmetry of M and K, skew-symmetry of G,
//! speed-table interpolation, dense and shift-invert solvers agreeing (1e-8 relative),
//! and Rayleigh damping entering as `a M + b K`.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests"
)]

use ambkit_rotor::{
    DampedModeOptions, DiskElement, EigenMethod, Material, NodeId, RayleighDamping, Rotor,
    RotorError, ShaftElement, SpeedTable, Support, damped_modes,
};

fn shaft(n: usize) -> Vec<ShaftElement> {
    (0..n)
        .map(|_| ShaftElement::new(0.1, 0.0, 0.05, Material::steel()))
        .collect()
}

#[test]
fn zero_length_element_is_an_error_naming_it() {
    let mut s = shaft(5);
    s[3].length = 0.0;
    let err = Rotor::new(s, vec![], vec![]).unwrap_err();
    assert!(
        matches!(&err, RotorError::InvalidProperty { element, property: "length", .. } if element == "shaft element 3"),
        "{err}"
    );
    assert!(
        err.to_string().contains("shaft element 3: length = 0"),
        "{err}"
    );
}

#[test]
fn disk_at_no_node_is_an_error() {
    let d = DiskElement::new(NodeId(9), 1.0, 0.1, 0.05);
    let err = Rotor::new(shaft(5), vec![d], vec![]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "disk 0 is at node 9, but the shaft has nodes 0..=5"
    );
}

#[test]
fn negative_properties_are_errors() {
    let d = DiskElement::new(NodeId(1), -1.0, 0.1, 0.05);
    assert!(
        Rotor::new(shaft(2), vec![d], vec![])
            .unwrap_err()
            .to_string()
            .contains("disk 0: mass = -1")
    );
    let mut s = shaft(2);
    s[1].material.density = -7800.0;
    assert!(
        Rotor::new(s, vec![], vec![])
            .unwrap_err()
            .to_string()
            .contains("shaft element 1: density")
    );
    let mut s = shaft(2);
    s[0].inner_diameter = 0.06;
    assert!(
        Rotor::new(s, vec![], vec![])
            .unwrap_err()
            .to_string()
            .contains("smaller than the outer diameter")
    );
    assert_eq!(
        Rotor::new(vec![], vec![], vec![]).unwrap_err(),
        RotorError::NoShaft
    );
    let mut sup = Support::isotropic(NodeId(0), 1e6, 0.0);
    sup.kxx = SpeedTable::Table {
        speeds: vec![0.0, 0.0],
        values: vec![1.0, 2.0],
    };
    let err = Rotor::new(shaft(2), vec![], vec![sup]).unwrap_err();
    assert!(
        err.to_string()
            .contains("support 0: coefficient table kxx: speeds must increase strictly"),
        "{err}"
    );
}

#[test]
fn speed_table_interpolates_linearly_and_holds_ends() {
    let t = SpeedTable::Table {
        speeds: vec![0.0, 100.0, 300.0],
        values: vec![1.0, 3.0, 7.0],
    };
    assert_eq!(t.at(-5.0), 1.0);
    assert_eq!(t.at(50.0), 2.0);
    assert_eq!(t.at(200.0), 5.0);
    assert_eq!(t.at(1000.0), 7.0);
    let mut sup = Support::isotropic(NodeId(0), 0.0, 0.0);
    sup.kyy = t;
    let rotor = Rotor::new(shaft(2), vec![], vec![sup]).unwrap();
    assert_eq!(
        rotor.stiffness(200.0).unwrap()[(1, 1)] - rotor.shaft_stiffness().unwrap()[(1, 1)],
        5.0
    );
}

fn test_rotor() -> Rotor {
    let steel = Material::steel();
    Rotor::builder()
        .shaft(shaft(12))
        .disk(DiskElement::from_geometry(
            NodeId(4),
            &steel,
            0.05,
            0.05,
            0.25,
        ))
        .support(Support::orthotropic(NodeId(0), 2e7, 1e7, 500.0, 800.0))
        .support(Support {
            kxy: 3e5.into(),
            kyx: (-3e5).into(),
            ..Support::isotropic(NodeId(12), 1.5e7, 300.0)
        })
        .build()
        .unwrap()
}

#[test]
fn mass_and_stiffness_symmetric_gyroscopic_skew() {
    let rotor = test_rotor();
    let (m, k, g) = (
        rotor.mass().unwrap(),
        rotor.shaft_stiffness().unwrap(),
        rotor.gyroscopic().unwrap(),
    );
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            assert!((m[(i, j)] - m[(j, i)]).abs() <= 1e-15 * m[(i, i)].abs().max(1.0));
            assert!((k[(i, j)] - k[(j, i)]).abs() <= 1e-12 * k[(i, i)].abs().max(1.0));
            assert!((g[(i, j)] + g[(j, i)]).abs() <= 1e-18);
        }
    }
}

#[test]
fn dense_and_shift_invert_agree_on_an_anisotropic_cross_coupled_rotor() {
    let rotor = test_rotor();
    for speed in [0.0, 800.0, 3000.0] {
        let run = |method| {
            damped_modes(
                &rotor,
                speed,
                &DampedModeOptions {
                    count: 8,
                    method,
                    ..Default::default()
                },
            )
            .unwrap()
        };
        let (a, b) = (
            run(EigenMethod::Dense),
            run(EigenMethod::ShiftInvert { shift: 1.0 }),
        );
        for (x, y) in a.modes.iter().zip(&b.modes) {
            assert!(
                (x.eigenvalue - y.eigenvalue).norm() <= 1e-8 * x.wn,
                "speed {speed}: {} vs {}",
                x.eigenvalue,
                y.eigenvalue
            );
            assert_eq!(x.whirl, y.whirl);
        }
    }
}

#[test]
fn rayleigh_damping_is_a_m_plus_b_k() {
    use ambkit_rotor::RotorElement;
    let r = RayleighDamping {
        mass: 2.0,
        stiffness: 1e-5,
    };
    let e = ShaftElement::new(0.1, 0.01, 0.05, Material::steel()).with_rayleigh(r);
    let (m, k, c) = (e.mass(), e.stiffness(0.0), e.damping(0.0));
    for i in 0..8 {
        for j in 0..8 {
            let want = 2.0 * m[(i, j)] + 1e-5 * k[(i, j)];
            assert!((c[(i, j)] - want).abs() <= 1e-12 * want.abs().max(1e-9));
        }
    }
}

#[test]
fn zero_modes_requested_is_an_error() {
    let opts = DampedModeOptions {
        count: 0,
        ..Default::default()
    };
    assert!(matches!(
        damped_modes(&test_rotor(), 0.0, &opts),
        Err(RotorError::InvalidOption {
            option: "count",
            ..
        })
    ));
}

/// Issue 11, item 1: a million shaft elements (4 000 004 DOFs) is refused when the
/// rotor is built (at most `MAX_SHAFT_ELEMENTS`, so the element list itself stays
/// bounded); a rotor of that many elements (400 004 DOFs, some 1.3 TB for the dense
/// planar eigenproblem) is refused by every dense analysis with the estimate and the
/// limit, before anything is allocated; a small rotor is not affected.
#[test]
fn issue_11_dense_analyses_refuse_sizes_beyond_the_memory_limit() {
    use ambkit_rotor::{
        CampbellOptions, MAX_SHAFT_ELEMENTS, PlanarModeOptions, campbell, planar_modes,
    };
    let element = || ShaftElement::new(1e-6, 0.0, 0.05, Material::steel());
    let million: Vec<ShaftElement> = (0..1_000_000).map(|_| element()).collect();
    assert!(matches!(
        Rotor::new(million, vec![], vec![]),
        Err(RotorError::TooManyElements {
            elements: 1_000_000,
            max: MAX_SHAFT_ELEMENTS
        })
    ));
    let n = MAX_SHAFT_ELEMENTS;
    let big: Vec<ShaftElement> = (0..n).map(|_| element()).collect();
    let rotor = Rotor::new(big, vec![], vec![]).unwrap();
    let limit = ambkit_lti::memory::MEMORY_LIMIT;
    let check = |e: RotorError| match e {
        RotorError::TooLarge {
            dofs,
            elements,
            bytes,
            limit: l,
            ..
        } => {
            assert_eq!((dofs, elements, l), (4 * (n + 1), n, limit));
            assert!(bytes > limit);
        }
        other => panic!("expected TooLarge, got {other}"),
    };
    check(planar_modes(&rotor, &PlanarModeOptions::default()).unwrap_err());
    check(rotor.mass().unwrap_err());
    check(rotor.matrices(0.0).unwrap_err());
    assert!(rotor.dense_memory() > limit);
    let err = damped_modes(
        &rotor,
        0.0,
        &DampedModeOptions {
            method: EigenMethod::Dense,
            ..DampedModeOptions::default()
        },
    )
    .unwrap_err();
    check(err);
    let text = planar_modes(&rotor, &PlanarModeOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        text.contains("8.59 GB") && text.contains("100000 shaft elements"),
        "{text}"
    );
    // Campbell: the count beyond the modes is named before any solve.
    let small = Rotor::new(shaft(5), vec![], vec![]).unwrap();
    let e = campbell(
        &small,
        &[0.0, 100.0],
        &CampbellOptions {
            count: 1000,
            ..CampbellOptions::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            RotorError::InvalidOption {
                option: "count",
                ..
            }
        ),
        "{e}"
    );
    assert!(small.mass().is_ok() && small.matrices(0.0).is_ok());
}

/// Issue 11, item 3: rigid-body modes are exactly 0 within `RIGID_TOLERANCE` of
/// the largest eigenvalue (a free-free shaft has two per plane), and the first
/// flexible mode is untouched.
#[test]
fn issue_11_rigid_body_modes_are_exactly_zero() {
    use ambkit_rotor::{PlanarModeOptions, planar_modes};
    let rotor = Rotor::new(shaft(12), vec![], vec![]).unwrap();
    let pm = planar_modes(&rotor, &PlanarModeOptions::default()).unwrap();
    assert_eq!(&pm.eigenvalues[..2], &[0.0, 0.0], "{:?}", pm.eigenvalues);
    assert_eq!(&pm.frequencies[..2], &[0.0, 0.0]);
    assert!(pm.frequencies[2] > 100.0, "{:?}", pm.frequencies);
    assert!(pm.largest_eigenvalue >= pm.eigenvalues[pm.eigenvalues.len() - 1]);
}

/// Issue 11, item 4: the modes a truncation keeps are the plane's DOFs when fewer
/// are asked for.
#[test]
fn issue_11_retained_modes_are_capped_at_the_planar_dofs() {
    use ambkit_rotor::{Plane, planar_dofs, retained_modes};
    let rotor = Rotor::new(shaft(5), vec![], vec![]).unwrap();
    assert_eq!(planar_dofs(&rotor, Plane::Xz), 12);
    assert_eq!(retained_modes(&rotor, Plane::Xz, 1000), 12);
    assert_eq!(retained_modes(&rotor, Plane::Yz, 4), 4);
}
