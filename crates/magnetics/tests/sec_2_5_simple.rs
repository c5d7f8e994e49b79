//! Spec 2.5.1, the simple horseshoe: f = 2.51 I^2, I_sat = 12.73 A, f_max = 406.9 N,
//! magnetic pressure 1.02 MPa, from a network built with the text's geometry
//! (100 turns, gaps 1 cm wide, 0.5 mm long, structure 2 cm thick, ideal iron).
#![allow(clippy::unwrap_used, reason = "test helpers")]

use ambkit_magnetics::{
    AirGap, ForceComponent, MU0, MagneticNetwork, Pose, PreparedNetwork, solve_fluxes,
};

const N: f64 = 100.0;
const G: f64 = 0.0005;
const AREA: f64 = 0.01 * 0.02;

/// One horseshoe above the rotor: flux crosses gap 1 downwards into the rotor and gap 2
/// upwards back into the stator; both gaps pull the rotor up (+y). The coil sits on the
/// yoke; with infinitely permeable iron its MMF may be placed in any branch of the loop.
fn horseshoe() -> MagneticNetwork {
    let mut net = MagneticNetwork::new();
    let stator = net.add_node("stator");
    let rotor = net.add_node("rotor");
    let gap = AirGap {
        area: AREA,
        length: G,
        normal: [0.0, 1.0, 0.0],
        lever: [0.0; 3],
    };
    let g1 = net
        .add_air_gap("gap 1", stator, rotor, gap.clone())
        .unwrap();
    net.add_air_gap("gap 2", rotor, stator, gap).unwrap();
    net.add_coil("coil", N, &[(g1, 1.0)]).unwrap();
    net
}

/// Tolerance: 1e-12 relative against the closed form; printed 3-4 digit numbers to
/// their last printed digit.
#[test]
fn sec_2_5_1_simple_horseshoe_force_saturation_pressure() {
    let net = horseshoe();
    let prepared = PreparedNetwork::new(&net).unwrap();
    // f = mu0 N^2 A I^2 / (4 g^2): coefficient 2.5133 N/A^2 (printed 2.51).
    let coeff = prepared.wrench(&Pose::CENTRED, &[1.0]).unwrap().force[1];
    let exact = MU0 * N * N * AREA / (4.0 * G * G);
    assert!((coeff - exact).abs() <= 1e-12 * exact);
    assert!((coeff - 2.51).abs() < 0.005, "coefficient {coeff}");
    let f3 = prepared.wrench(&Pose::CENTRED, &[3.0]).unwrap();
    assert!((f3.component(ForceComponent::Fy) - 9.0 * exact).abs() <= 1e-12 * 9.0 * exact);
    assert!(f3.force[0].abs() < 1e-12 && f3.force[2].abs() < 1e-12);

    // I_sat for B_sat = 1.6 T: B is linear in I, so I_sat = 1.6 / B(1 A) = 12.732 A.
    let b1 = solve_fluxes(&net, &Pose::CENTRED, &[1.0])
        .unwrap()
        .gap_flux_density()[0]
        .1;
    assert!((b1 - MU0 * N / (2.0 * G)).abs() <= 1e-12 * b1);
    let i_sat = 1.6 / b1.abs();
    assert!((i_sat - 12.73).abs() < 0.005, "I_sat {i_sat}");

    // f_max at I_sat: exact 2 B_sat^2 A/(2 mu0) = 407.44 N; the text prints 406.9 N
    // (it squares the rounded 12.73 and multiplies by the rounded 2.51: 406.7).
    let f_max = prepared.wrench(&Pose::CENTRED, &[i_sat]).unwrap().force[1];
    let f_exact = 1.6 * 1.6 * AREA / MU0;
    assert!((f_max - f_exact).abs() <= 1e-12 * f_exact);
    assert!((f_max - 407.44).abs() < 0.005, "f_max {f_max}");
    assert!((f_max - 406.9).abs() < 0.6, "printed 406.9 within rounding");

    // Magnetic pressure over the total gap area 0.0004 m^2: 1.0186 MPa (printed 1.02).
    let pressure = f_max / (2.0 * AREA);
    assert!((pressure - 1.6 * 1.6 / (2.0 * MU0)).abs() <= 1e-9 * pressure);
    assert!((pressure / 1e6 - 1.02).abs() < 0.005, "pressure {pressure}");
}
