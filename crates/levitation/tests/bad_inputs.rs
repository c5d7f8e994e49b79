//! Bad inputs are clear errors that name the coil, never NaN or a panic.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    clippy::manual_range_contains,
    reason = "tests: failures should panic; index loops mirror the tensor notation"
)]

use ambkit_levitation::{
    CircularLoop, Coil, CoilArray, LevitationError, MagnetCore, Pose, Winding,
};

fn filament(name: &str, r: f64, centre: [f64; 3]) -> Coil {
    Coil::new(
        name,
        Winding::Filament { radius: r },
        1,
        10.0,
        Pose::at(centre).unwrap(),
    )
    .unwrap()
}

#[test]
fn zero_or_negative_radius_is_rejected_with_the_coil_name() {
    assert!(CircularLoop::new(0.0).is_err());
    assert!(CircularLoop::new(f64::NAN).is_err());
    let e = Coil::new(
        "left coil",
        Winding::Filament { radius: 0.0 },
        1,
        1.0,
        Pose::identity(),
    )
    .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("left coil") && msg.contains("radius") && msg.contains("> 0"),
        "{msg}"
    );
    let e = Coil::new(
        "c2",
        Winding::Rectangular {
            inner_radius: 0.05,
            outer_radius: 0.04,
            height: 0.01,
        },
        1,
        1.0,
        Pose::identity(),
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("c2") && e.to_string().contains("outer radius"),
        "{e}"
    );
    assert!(
        Coil::new(
            "t",
            Winding::Filament { radius: 0.1 },
            0,
            1.0,
            Pose::identity()
        )
        .is_err()
    );
    assert!(
        Coil::new(
            "t",
            Winding::Filament { radius: 0.1 },
            1,
            0.0,
            Pose::identity()
        )
        .is_err()
    );
}

#[test]
fn coincident_coils_are_rejected_naming_both() {
    let e = CoilArray::new(vec![
        filament("a", 0.05, [0.0; 3]),
        filament("b", 0.03, [0.2, 0.0, 0.0]),
        filament("c", 0.05, [0.0; 3]),
    ])
    .unwrap_err();
    match &e {
        LevitationError::CoincidentCoils { first, second, .. } => {
            assert!(first.contains("#1 'a'") && second.contains("#3 'c'"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    // overlapping thick windings side by side in one plane
    let w = Winding::Rectangular {
        inner_radius: 0.02,
        outer_radius: 0.065,
        height: 0.07,
    };
    let e = CoilArray::new(vec![
        Coil::new("p", w, 1, 1.0, Pose::at([0.0, 0.0, 0.0]).unwrap()).unwrap(),
        Coil::new("q", w, 1, 1.0, Pose::at([0.1, 0.0, 0.0]).unwrap()).unwrap(),
    ])
    .unwrap_err();
    assert!(
        e.to_string().contains("'p'") && e.to_string().contains("'q'"),
        "{e}"
    );
    // nested concentric coils that do not overlap are fine
    assert!(
        CoilArray::new(vec![
            filament("in", 0.03, [0.0; 3]),
            filament("out", 0.05, [0.0; 3])
        ])
        .is_ok()
    );
    assert!(matches!(
        CoilArray::new(vec![]),
        Err(LevitationError::EmptyArray)
    ));
}

#[test]
fn non_finite_current_names_the_coil() {
    let a = CoilArray::lgmss_eight_coil(0.1).unwrap();
    let mut i = vec![1.0; 8];
    i[5] = f64::NAN;
    let e = a.field([0.0; 3], &i).unwrap_err();
    assert!(e.to_string().contains("#6 'outer 135 deg'"), "{e}");
    assert!(matches!(
        a.field([0.0; 3], &[1.0; 3]),
        Err(LevitationError::CurrentCountMismatch {
            expected: 8,
            got: 3
        })
    ));
    let c = filament("solo", 0.05, [0.0; 3]);
    assert!(
        c.field([0.0, 0.0, 0.1], f64::INFINITY)
            .unwrap_err()
            .to_string()
            .contains("solo")
    );
    let mut over = vec![0.0; 8];
    over[2] = -31.0;
    let e = a.check_current_limits(&over).unwrap_err();
    assert!(
        e.to_string().contains("inner 180 deg") && e.to_string().contains("30"),
        "{e}"
    );
}

#[test]
fn points_on_the_wire_inside_a_winding_or_non_finite_are_errors() {
    let c = filament("ring", 0.05, [0.0, 0.0, 1.0]);
    let e = c.field_per_ampere([0.0, 0.05, 1.0]).unwrap_err();
    assert!(
        matches!(e, LevitationError::OnWire { .. }) && e.to_string().contains("ring"),
        "{e}"
    );
    let a = CoilArray::lgmss_eight_coil(0.1).unwrap();
    let e = a.field_per_ampere([0.14, 0.0, -0.135]).unwrap_err();
    assert!(
        matches!(e, LevitationError::InsideWinding { .. }) && e.to_string().contains("inner 0 deg"),
        "{e}"
    );
    assert!(matches!(
        c.field_per_ampere([f64::NAN, 0.0, 0.0]),
        Err(LevitationError::NonFinitePoint { .. })
    ));
    // A finite point so far away that its squared distance overflows (the field was NaN).
    for far in [-1e308, 2e9] {
        assert!(matches!(
            a.field_per_ampere([-0.061, far, 0.0986]),
            Err(LevitationError::NonFinitePoint { .. })
        ));
    }
}

#[test]
fn bad_poses_and_cores_are_rejected() {
    assert!(Pose::from_axis([0.0; 3], [0.0; 3]).is_err());
    assert!(
        Pose::new(
            [0.0; 3],
            [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]
        )
        .is_err()
    );
    assert!(
        Pose::new(
            [0.0; 3],
            [[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
        )
        .is_err()
    );
    assert!(Pose::at([f64::INFINITY, 0.0, 0.0]).is_err());
    assert!(MagnetCore::new(0.0, 0.05, 1e6, 7500.0).is_err());
    assert!(MagnetCore::from_remanence(0.01, 0.05, f64::NAN, 7500.0).is_err());
    assert!(CoilArray::lgmss_eight_coil(0.0).is_err());
}
