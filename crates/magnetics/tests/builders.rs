//! Structural tests of every actuator builder: counts, `n_n + n_l = n_b` (spec 2.10
//! step 5), zero force at the centre of symmetric stators, parameter validation.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    reason = "tests: fail loudly; index matrices by row and column as the text does"
)]

use ambkit_magnetics::builders::{
    Actuator, HeteropolarParams, HomopolarParams, IronSegment, PlanarParams, ThreePoleParams,
    ThrustParams, TwoHorseshoesParams, heteropolar, homopolar, planar_five_leg, planar_six_leg,
    three_pole, thrust, two_horseshoes,
};
use ambkit_magnetics::{
    ForceComponent, MU0, Material, MaterialPreset, PermanentMagnet, Pose, derive_equations,
    linearize, solve_fluxes, wrench,
};
use std::f64::consts::PI;

/// Nodes, branches, coils, loops, node equations.
fn counts(act: &Actuator) -> (usize, usize, usize, usize, usize) {
    let eq = derive_equations(&act.network).unwrap();
    assert_eq!(
        eq.nodes.len() + eq.loops.len(),
        eq.n_branches,
        "n_n + n_l = n_b"
    );
    assert_eq!(act.selection.coils(), act.network.coils().len());
    (
        act.network.nodes().len(),
        act.network.branches().len(),
        act.network.coils().len(),
        eq.loops.len(),
        eq.nodes.len(),
    )
}

fn iron(length: f64, area: f64) -> IronSegment {
    IronSegment {
        length,
        area,
        material: Material::linear(2000.0).unwrap(),
    }
}

fn centred_force(act: &Actuator, control: &[f64]) -> [f64; 6] {
    let i = act.selection.currents(control).unwrap();
    wrench(&act.network, &Pose::CENTRED, &i).unwrap().to_array()
}

/// Spec 2.11.1 with the builder: `I_b = 2 g0 B_b/(N mu0) = 6.32 A`,
/// `K_i = mu0 N^2 I_b A_g / g0^2 = 178.5 N/A` and `K_x = -mu0 N^2 A_g I_b^2/g0^3 =
/// -1.504e6 N/m` (relative 2e-3, with I_b = 6.32 as printed). The text prints
/// `K_x = -1.52e6 N/m^2`: the exact arithmetic of its own formula gives -1.5043e6, and the
/// unit is N/m (errata).
#[test]
fn two_horseshoes_structure_and_sec_2_11_1_numbers() {
    let p = TwoHorseshoesParams::spec_2_11_1();
    let act = two_horseshoes(&p).unwrap();
    assert_eq!(counts(&act), (4, 4, 2, 2, 2));
    assert_eq!(act.components, vec![ForceComponent::Fx]);
    let ib = 2.0 * p.gap * 0.45 / (p.turns * MU0);
    assert!((ib - 6.32).abs() < 5e-3);
    let lin = linearize(
        &act.network,
        &Pose::CENTRED,
        &act.selection.matrix,
        &[0.0, 6.32],
        &act.components,
    )
    .unwrap();
    assert!((lin.current_gain[(0, 0)] - 178.5).abs() <= 2e-3 * 178.5);
    let kx = -MU0 * p.turns.powi(2) * p.pole_area * 6.32_f64.powi(2) / p.gap.powi(3);
    assert!((lin.stiffness[(0, 0)] - kx).abs() <= 1e-10 * kx.abs());
    assert!((lin.stiffness[(0, 0)] + 1.5043e6).abs() <= 1e-4 * 1.5043e6);
    assert!(lin.force[0].abs() < 1e-9);
    // Bias flux density 0.45 T at I_b from the formula.
    let sol = solve_fluxes(&act.network, &Pose::CENTRED, &[ib, ib]).unwrap();
    for (_, b) in sol.gap_flux_density() {
        assert!((b.abs() - 0.45).abs() < 1e-12);
    }
    let with_iron = two_horseshoes(&TwoHorseshoesParams {
        stator_iron: Some(iron(0.2, 0.035 * 0.05)),
        rotor_iron: Some(iron(0.05, 0.035 * 0.05)),
        ..p.clone()
    })
    .unwrap();
    assert_eq!(counts(&with_iron), (8, 8, 2, 2, 6));
    let bad = TwoHorseshoesParams {
        gap: -1.0,
        ..p.clone()
    };
    assert!(
        two_horseshoes(&bad)
            .unwrap_err()
            .to_string()
            .contains("gap")
    );
}

#[test]
fn heteropolar_structure_all_options() {
    for n in [2, 3, 4, 8, 16] {
        let mut p = HeteropolarParams::symmetric(n, 0.0, 0.5e-3, 2e-4, 80.0);
        let act = heteropolar(&p).unwrap();
        assert_eq!(counts(&act), (2, n, n, n - 1, 1), "n = {n}, ideal iron");
        p.pole_leg = Some(iron(0.03, 2e-4));
        p.back_iron = Some(iron(0.04, 2e-4));
        p.rotor_iron = Some(iron(0.02, 2e-4));
        p.pole_leakage = Some(1e-8);
        let act = heteropolar(&p).unwrap();
        let ring = if n == 2 { 1 } else { n };
        let (nodes, branches, coils, loops, node_eqs) = counts(&act);
        assert_eq!(nodes, 3 * n);
        assert_eq!(branches, 2 * n + 3 * ring);
        assert_eq!(coils, n);
        assert_eq!(loops + node_eqs, branches);
        assert_eq!(node_eqs, 3 * n - 1);
    }
    // 16 poles with iron paths: the benchmark size of the issue (about 50 branches).
    let mut p = HeteropolarParams::symmetric(16, 0.0, 0.5e-3, 2e-4, 80.0);
    p.pole_leg = Some(iron(0.03, 2e-4));
    p.back_iron = Some(iron(0.04, 2e-4));
    p.rotor_iron = Some(iron(0.02, 2e-4));
    assert_eq!(heteropolar(&p).unwrap().network.branches().len(), 64);
}

/// A symmetric stator with the 2.11.5 rule and bias only gives zero force at the centre,
/// with and without iron paths and leakage (absolute 1e-9 of the one-pole force).
#[test]
fn symmetric_stators_have_zero_centred_force() {
    let (g, a, turns, ib): (f64, f64, f64, f64) = (0.5e-3, 2e-4, 80.0, 2.0);
    let one_pole = MU0 * (turns * ib / g).powi(2) * a / 2.0;
    for n in [4, 6, 8, 12, 16] {
        let mut p = HeteropolarParams::symmetric(n, 0.2, g, a, turns);
        for with_iron in [false, true] {
            if with_iron {
                p.pole_leg = Some(iron(0.03, a));
                p.back_iron = Some(iron(0.04, a));
                p.rotor_iron = Some(iron(0.02, a));
                p.pole_leakage = Some(1e-8);
            }
            let act = heteropolar(&p).unwrap();
            let f = centred_force(&act, &[0.0, 0.0, ib]);
            for v in f {
                assert!(
                    v.abs() <= 1e-9 * one_pole,
                    "n = {n}, iron {with_iron}: {f:?}"
                );
            }
        }
    }
}

/// Saturating iron (the Table 2.2 silicon-iron preset, ideal saturation): the Newton
/// solve converges past B_sat, the flux density stays near B_sat in the legs, and the
/// centred force of the symmetric stator stays zero.
#[test]
fn heteropolar_with_saturating_iron_converges() {
    let si = Material::from_preset(MaterialPreset::SiliconIron3, 3000.0).unwrap();
    let a = 2e-4;
    let seg = |l: f64| IronSegment {
        length: l,
        area: a,
        material: si.clone(),
    };
    let mut p = HeteropolarParams::symmetric(8, 0.0, 0.5e-3, a, 100.0);
    p.pole_leg = Some(seg(0.03));
    p.back_iron = Some(seg(0.04));
    p.rotor_iron = Some(seg(0.02));
    let act = heteropolar(&p).unwrap();
    // Linear-iron bias density would be about mu0 N I/g = 2.5 T at 10 A: saturated.
    let i = act.selection.currents(&[0.0, 0.0, 10.0]).unwrap();
    let sol = solve_fluxes(&act.network, &Pose::CENTRED, &i).unwrap();
    assert!(sol.iterations > 0);
    for (_, b) in sol.gap_flux_density() {
        assert!(b.abs() > 1.0 && b.abs() < 1.3, "gap B = {b}");
    }
    let w = wrench(&act.network, &Pose::CENTRED, &i).unwrap();
    assert!(w.force[0].abs() < 1e-6 && w.force[1].abs() < 1e-6);
}

#[test]
fn heteropolar_validation() {
    let base = HeteropolarParams::symmetric(8, 0.0, 0.5e-3, 2e-4, 80.0);
    let err = |p: HeteropolarParams| heteropolar(&p).unwrap_err().to_string();
    assert!(
        err(HeteropolarParams {
            pole_angles: vec![0.0],
            ..base.clone()
        })
        .contains("number of poles")
    );
    assert!(
        err(HeteropolarParams {
            pole_area: 0.0,
            ..base.clone()
        })
        .contains("pole area")
    );
    assert!(
        err(HeteropolarParams {
            pole_leakage: Some(1e-8),
            ..base.clone()
        })
        .contains("pole legs")
    );
    let mut angles = base.pole_angles.clone();
    angles[3] = f64::NAN;
    assert!(
        err(HeteropolarParams {
            pole_angles: angles,
            ..base.clone()
        })
        .contains("pole 4")
    );
    assert!(
        err(HeteropolarParams {
            back_iron: Some(iron(-0.1, 2e-4)),
            ..base.clone()
        })
        .contains("back iron")
    );
    // Odd pole counts get the identity selection.
    let odd = heteropolar(&HeteropolarParams::symmetric(5, 0.0, 0.5e-3, 2e-4, 80.0)).unwrap();
    assert_eq!(odd.selection.controls(), 5);
}

/// Tilts move the gaps of a stator placed off the reference point: with the stator plane
/// at z = 0.1 m, a rotation ry = 1e-4 rad moves the rotor by 1e-5 m along x there.
#[test]
fn heteropolar_levers_follow_the_axial_position() {
    let mut p = HeteropolarParams::symmetric(4, 0.0, 0.5e-3, 2e-4, 80.0);
    p.axial_position = 0.1;
    p.rotor_radius = 0.02;
    let act = heteropolar(&p).unwrap();
    let pose = Pose {
        translation: [0.0; 3],
        rotation: [0.0, 1e-4, 0.0],
    };
    let sol = solve_fluxes(&act.network, &pose, &[1.0, -1.0, 1.0, -1.0]).unwrap();
    let g: Vec<f64> = sol.gap_lengths.iter().map(|&(_, g)| g).collect();
    assert!((g[0] - (0.5e-3 - 1e-5)).abs() < 1e-12);
    assert!((g[2] - (0.5e-3 + 1e-5)).abs() < 1e-12);
    assert!((g[1] - 0.5e-3).abs() < 1e-12);
}

/// Three-pole: 9 nodes, 12 branches (each of the text's pole branches B_1..B_3 is a gap
/// and a leg in series), 4 loops as the text, 8 node equations.
#[test]
fn three_pole_structure() {
    let act = three_pole(&ThreePoleParams::spec_2_11_3(1e-3, 4e-4, 100.0).unwrap()).unwrap();
    assert_eq!(counts(&act), (9, 12, 3, 4, 8));
    assert_eq!(act.selection.control_names, vec!["I_1", "I_2", "I_3"]);
    let mut bad = ThreePoleParams::spec_2_11_3(1e-3, 4e-4, 100.0).unwrap();
    bad.leg_length = 0.0;
    assert!(
        three_pole(&bad)
            .unwrap_err()
            .to_string()
            .contains("leg length")
    );
}

/// Thrust actuator (fig 2.4): counts, push-pull gain `K_i = mu0 N^2 A I_b/g^2` with equal
/// pole areas A (each stator: two gaps in series), zero force at the centre with bias
/// only, negative axial stiffness `-mu0 N^2 A I_b^2 / g^3` (relative 1e-10).
#[test]
fn thrust_structure_and_gain() {
    let (g, a, turns, ib) = (0.6e-3, 5e-4, 120.0, 3.0);
    let p = ThrustParams {
        inner_pole_area: a,
        outer_pole_area: a,
        gap: g,
        turns,
        stator_iron: None,
        disk_iron: None,
    };
    let act = thrust(&p).unwrap();
    assert_eq!(counts(&act), (4, 4, 2, 2, 2));
    let lin = linearize(
        &act.network,
        &Pose::CENTRED,
        &act.selection.matrix,
        &[0.0, ib],
        &act.components,
    )
    .unwrap();
    let ki = MU0 * turns * turns * a * ib / (g * g);
    let kx = -MU0 * turns * turns * a * ib * ib / (g * g * g);
    assert!((lin.current_gain[(0, 0)] - ki).abs() <= 1e-10 * ki);
    assert!((lin.stiffness[(0, 0)] - kx).abs() <= 1e-10 * kx.abs());
    assert!(lin.force[0].abs() <= 1e-10 * ki);
    let full = thrust(&ThrustParams {
        stator_iron: Some(iron(0.1, a)),
        disk_iron: Some(iron(0.03, a)),
        ..p.clone()
    })
    .unwrap();
    assert_eq!(counts(&full), (8, 8, 2, 2, 6));
    assert!(
        thrust(&ThrustParams {
            outer_pole_area: -1.0,
            ..p
        })
        .unwrap_err()
        .to_string()
        .contains("outer pole area")
    );
}

fn homopolar_params() -> HomopolarParams {
    HomopolarParams {
        pole_angles: (0..4).map(|k| k as f64 * PI / 2.0).collect(),
        gap: 0.5e-3,
        pole_area: 2e-4,
        turns: 100.0,
        magnet: PermanentMagnet {
            length: 5e-3,
            area: 1.5e-3,
            coercivity: 9.0e5,
            recoil_permeability: 1.05,
        },
        plane_separation: 0.04,
        rotor_iron: None,
        stator_iron: None,
        magnet_leakage: None,
        rotor_radius: 0.02,
    }
}

/// Homopolar PM-biased actuator (fig 2.5): counts; the magnet alone biases every gap
/// with the same polarity per plane and gives zero centred force; control currents give
/// a positive, decoupled K_i and a negative K_x.
#[test]
fn homopolar_structure_bias_and_gain() {
    let act = homopolar(&homopolar_params()).unwrap();
    assert_eq!(counts(&act), (3, 9, 8, 7, 2));
    let sol = solve_fluxes(&act.network, &Pose::CENTRED, &[0.0; 8]).unwrap();
    let b: Vec<f64> = sol.gap_flux_density().iter().map(|&(_, b)| b).collect();
    for k in 0..8 {
        assert!((b[k] - b[0]).abs() < 1e-12 && b[0] > 0.1, "bias {b:?}");
    }
    let w = wrench(&act.network, &Pose::CENTRED, &[0.0; 8]).unwrap();
    assert!(w.force.iter().chain(&w.moment).all(|v| v.abs() < 1e-9));
    let lin = linearize(
        &act.network,
        &Pose::CENTRED,
        &act.selection.matrix,
        &[0.0, 0.0],
        &act.components,
    )
    .unwrap();
    let ki = lin.current_gain[(0, 0)];
    assert!(ki > 0.0);
    assert!((lin.current_gain[(1, 1)] - ki).abs() <= 1e-9 * ki);
    assert!(lin.current_gain[(0, 1)].abs() <= 1e-9 * ki);
    assert!(lin.stiffness[(0, 0)] < 0.0);
    // Control flux does not pass through the magnet: each plane's four gaps see
    // B_b + b_c, B_b, B_b - b_c, B_b (x control), so K_i = 2 planes x 2 poles x B_b N/(g)
    // x A... checked against the ideal-iron closed form 4 A N B_b / g.
    let ki_closed = 4.0 * 2e-4 * 100.0 * b[0] / 0.5e-3;
    assert!((ki - ki_closed).abs() <= 1e-9 * ki, "{ki} vs {ki_closed}");
    let full = homopolar(&HomopolarParams {
        rotor_iron: Some(iron(0.04, 1e-3)),
        stator_iron: Some(iron(0.03, 1e-3)),
        magnet_leakage: Some(1e-7),
        ..homopolar_params()
    })
    .unwrap();
    assert_eq!(counts(&full), (6, 13, 8, 8, 5));
    assert!(
        homopolar(&HomopolarParams {
            plane_separation: 0.0,
            ..homopolar_params()
        })
        .unwrap_err()
        .to_string()
        .contains("plane separation")
    );
}

#[test]
fn planar_structure() {
    let p = PlanarParams {
        gap: 1e-3,
        leg_area: 4e-4,
        turns: 100.0,
        offset: 0.03,
        reach: 0.05,
    };
    let five = planar_five_leg(&p).unwrap();
    assert_eq!(counts(&five), (2, 5, 5, 4, 1));
    let six = planar_six_leg(&p).unwrap();
    assert_eq!(counts(&six), (2, 6, 6, 5, 1));
    assert_eq!(
        six.components,
        vec![ForceComponent::Fx, ForceComponent::Fy, ForceComponent::Mz]
    );
    // Bias only: no force or moment at the centre.
    for act in [&five, &six] {
        let f = centred_force(act, &[0.0, 0.0, 0.0, 2.0]);
        assert!(f.iter().all(|v| v.abs() < 1e-9), "{f:?}");
    }
    assert!(
        planar_six_leg(&PlanarParams {
            offset: f64::NAN,
            ..p
        })
        .unwrap_err()
        .to_string()
        .contains("offset")
    );
}

/// A tabulated B-H curve in every iron path of a three-pole-like stator: the Newton solve
/// converges, and at low current (linear part of the curve) the force matches a
/// linear-iron network with the curve's initial permeability (relative 1e-3).
#[test]
fn heteropolar_with_bh_curve_iron() {
    let table = [
        (50.0, 0.3),
        (100.0, 0.7),
        (200.0, 1.1),
        (400.0, 1.3),
        (1000.0, 1.45),
        (5000.0, 1.6),
        (20000.0, 1.75),
    ];
    let curve = Material::curve("M270", &table).unwrap();
    let a = 2e-4;
    let seg = |m: &Material| IronSegment {
        length: 0.05,
        area: a,
        material: m.clone(),
    };
    let build = |m: &Material| {
        let mut p = HeteropolarParams::symmetric(4, 0.0, 0.5e-3, a, 100.0);
        p.pole_leg = Some(seg(m));
        p.back_iron = Some(seg(m));
        p.rotor_iron = Some(seg(m));
        heteropolar(&p).unwrap()
    };
    let act = build(&curve);
    for ib in [0.5, 3.0, 20.0] {
        let i = act.selection.currents(&[0.2 * ib, 0.0, ib]).unwrap();
        let sol = solve_fluxes(&act.network, &Pose::xy(1e-5, 0.0), &i).unwrap();
        assert!(sol.flux_density.iter().all(|b| b.is_finite()));
    }
    // Initial slope of the curve: 0.3 T / 50 A/m (the first secant).
    let mu_r0 = 0.3 / 50.0 / MU0;
    let lin = build(&Material::linear(mu_r0).unwrap());
    let i = act.selection.currents(&[0.002, 0.0, 0.01]).unwrap();
    let f1 = wrench(&act.network, &Pose::CENTRED, &i).unwrap().force[0];
    let f2 = wrench(&lin.network, &Pose::CENTRED, &i).unwrap().force[0];
    assert!((f1 - f2).abs() <= 1e-3 * f2.abs(), "{f1} vs {f2}");
}
