//! Engine invariants (property tests, seeded): analytic K_x and K_i equal central
//! finite differences; the Maxwell-stress force equals the virtual-work derivative of
//! the co-energy, and K_x its negative second derivative; L is symmetric and equals
//! the finite-difference flux-linkage derivative; forces vanish at the centred pose of
//! symmetric stators with symmetric currents; flux is conserved at every node; bad
//! inputs give errors naming the element.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    reason = "test helpers and property tests; index loops mirror the matrix maths"
)]

use ambkit_magnetics::{
    AirGap, ForceComponent, IronPath, MU0, MagneticNetwork, MagneticsError, Material,
    NewtonOptions, Pose, PreparedNetwork, derive_equations,
};
use faer::Mat;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

const G: f64 = 0.5e-3;
const AREA: f64 = 2.0e-4;
const Z0: f64 = 0.02;
const R: f64 = 0.03;

/// An n-pole radial stator with iron: back-iron segments between pole roots, pole legs
/// (wound), gaps to a rotor iron ring with one node per pole, and optional leakage
/// between pole tips. Pole faces sit at axial offset Z0, so tilts change the gaps.
fn stator(n: usize, material: &Material, leakage: bool) -> MagneticNetwork {
    let mut net = MagneticNetwork::new();
    let roots: Vec<_> = (0..n).map(|i| net.add_node(format!("root {i}"))).collect();
    let tips: Vec<_> = (0..n).map(|i| net.add_node(format!("tip {i}"))).collect();
    let rotor: Vec<_> = (0..n).map(|i| net.add_node(format!("rotor {i}"))).collect();
    let iron = |l: f64| IronPath {
        length: l,
        area: AREA,
        material: material.clone(),
    };
    for i in 0..n {
        let j = (i + 1) % n;
        net.add_iron(format!("back iron {i}"), roots[i], roots[j], iron(0.03))
            .unwrap();
        net.add_iron(format!("rotor iron {i}"), rotor[i], rotor[j], iron(0.02))
            .unwrap();
        let leg = net
            .add_iron(format!("leg {i}"), roots[i], tips[i], iron(0.02))
            .unwrap();
        let t = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
        net.add_air_gap(
            format!("gap {i}"),
            tips[i],
            rotor[i],
            AirGap {
                area: AREA,
                length: G,
                normal: [t.cos(), t.sin(), 0.0],
                lever: [R * t.cos(), R * t.sin(), Z0],
            },
        )
        .unwrap();
        if leakage {
            net.add_leakage(format!("leakage {i}"), tips[i], tips[j], 2e-8)
                .unwrap();
        }
        net.add_coil(format!("coil {i}"), 80.0, &[(leg, 1.0)])
            .unwrap();
    }
    net
}

fn linear_iron() -> Material {
    Material::linear(2000.0).unwrap()
}

fn saturating_iron() -> Material {
    Material::ideal_saturation("test iron", 2000.0, 1.0).unwrap()
}

fn seeded(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(0x05ee_da3b),
        failure_persistence: None,
        ..Config::default()
    }
}

fn max_abs(m: &Mat<f64>) -> f64 {
    let mut a = 0.0_f64;
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            a = a.max(m[(i, j)].abs());
        }
    }
    a
}

fn step(k: usize) -> f64 {
    if k < 3 { 1e-7 } else { 1e-7 / Z0 }
}

/// Checks all analytic derivatives of `net` at `pose`, `currents` against finite
/// differences and virtual work. Tolerance: 1e-6 relative to the largest entry for first
/// differences (K_x, K_i, L against the force, linkage; force against dW'/dq); the second
/// difference of W' is Richardson-extrapolated to meet the same 1e-6.
fn check_derivatives(net: &MagneticNetwork, pose: Pose, currents: &[f64]) {
    let p = PreparedNetwork::new(net).unwrap();
    let s = p.sensitivities(&pose, currents).unwrap();
    let f0 = s.wrench.to_array();
    let fscale = f0.iter().fold(1e-3_f64, |a, b| a.max(b.abs()));
    let kscale = max_abs(&s.force_per_pose);
    // df/dq by central differences of the force; force by differences of W'.
    for k in 0..6 {
        let h = step(k);
        let qp = pose.with_coordinate(k, pose.coordinate(k) + h);
        let qm = pose.with_coordinate(k, pose.coordinate(k) - h);
        let fp = p.wrench(&qp, currents).unwrap().to_array();
        let fm = p.wrench(&qm, currents).unwrap().to_array();
        for i in 0..6 {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            let an = s.force_per_pose[(i, k)];
            assert!(
                (fd - an).abs() <= 1e-6 * kscale,
                "df{i}/dq{k}: fd {fd} analytic {an}"
            );
        }
        let wp = p.coenergy(&qp, currents).unwrap();
        let wm = p.coenergy(&qm, currents).unwrap();
        let vw = (wp - wm) / (2.0 * h);
        assert!(
            (vw - f0[k]).abs() <= 1e-6 * fscale,
            "virtual work dW'/dq{k} {vw} vs Maxwell {}",
            f0[k]
        );
    }
    // K_x = -d2W'/dq_i dq_j (virtual work), mixed central differences.
    for i in [0, 1, 3, 4] {
        for j in [0, 1, 3, 4] {
            let d2 = |scale: f64| {
                let (hi, hj) = (step(i) * scale, step(j) * scale);
                let w = |si: f64, sj: f64| {
                    let q = pose.with_coordinate(i, pose.coordinate(i) + si * hi);
                    let q = q.with_coordinate(j, q.coordinate(j) + sj * hj);
                    p.coenergy(&q, currents).unwrap()
                };
                (w(1.0, 1.0) - w(1.0, -1.0) - w(-1.0, 1.0) + w(-1.0, -1.0)) / (4.0 * hi * hj)
            };
            // Richardson extrapolation removes the O(h^2) truncation error.
            let d2 = (4.0 * d2(10.0) - d2(20.0)) / 3.0;
            let an = s.force_per_pose[(i, j)];
            assert!(
                (d2 - an).abs() <= 1e-6 * kscale,
                "d2W'/dq{i}dq{j} {d2} vs {an}"
            );
        }
    }
    // df/dI and L = dlambda/dI by central differences.
    let lscale = max_abs(&s.inductance);
    let iscale = max_abs(&s.force_per_current);
    for k in 0..currents.len() {
        let h = 1e-6 * currents.iter().fold(1.0_f64, |a, b| a.max(b.abs()));
        let mut ip = currents.to_vec();
        let mut im = currents.to_vec();
        ip[k] += h;
        im[k] -= h;
        let fp = p.wrench(&pose, &ip).unwrap().to_array();
        let fm = p.wrench(&pose, &im).unwrap().to_array();
        for i in 0..6 {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            assert!((fd - s.force_per_current[(i, k)]).abs() <= 1e-6 * iscale);
        }
        let sp = p.solve(&pose, &ip).unwrap();
        let sm = p.solve(&pose, &im).unwrap();
        for (j, coil) in net.coils().iter().enumerate() {
            let lam = |f: &[f64]| {
                coil.links
                    .iter()
                    .map(|&(b, sg)| sg * coil.turns * f[b.0])
                    .sum::<f64>()
            };
            let fd = (lam(&sp.flux) - lam(&sm.flux)) / (2.0 * h);
            assert!(
                (fd - s.inductance[(j, k)]).abs() <= 1e-6 * lscale,
                "L[{j}][{k}]"
            );
        }
    }
    for i in 0..currents.len() {
        for j in 0..currents.len() {
            assert_eq!(s.inductance[(i, j)], s.inductance[(j, i)]);
        }
    }
    // Conservation of flux at every node.
    let sol = &s.solution;
    let phi_scale = sol.flux.iter().fold(1e-30_f64, |a, b| a.max(b.abs()));
    let mut net_flux = vec![0.0; net.nodes().len()];
    for (b, br) in net.branches().iter().enumerate() {
        net_flux[br.from.0] += sol.flux[b];
        net_flux[br.to.0] -= sol.flux[b];
    }
    for (node, f) in net_flux.iter().enumerate() {
        assert!(
            f.abs() <= 1e-12 * phi_scale,
            "node {} net flux {f}",
            net.nodes()[node]
        );
    }
}

fn pose_strategy() -> impl Strategy<Value = Pose> {
    (-0.2..0.2f64, -0.2..0.2f64, -0.15..0.15f64, -0.15..0.15f64).prop_map(|(x, y, a, b)| Pose {
        translation: [x * G, y * G, 0.0],
        rotation: [a * G / Z0, b * G / Z0, 0.0],
    })
}

proptest! {
    #![proptest_config(seeded(12))]

    /// Linear iron, with leakage, 3..=8 poles, random currents and pose.
    #[test]
    fn linear_iron_derivatives_match_differences_and_virtual_work(
        n in 3usize..=8,
        pose in pose_strategy(),
        currents in proptest::collection::vec(-3.0..3.0f64, 8),
        leakage in any::<bool>(),
    ) {
        let net = stator(n, &linear_iron(), leakage);
        check_derivatives(&net, pose, &currents[..n]);
    }

    /// Saturating iron (tangent linearization): currents up to 12 A drive parts of the
    /// iron beyond B_sat = 1 T.
    #[test]
    fn saturating_iron_derivatives_match_differences_and_virtual_work(
        n in 3usize..=6,
        pose in pose_strategy(),
        currents in proptest::collection::vec(-12.0..12.0f64, 6),
    ) {
        let net = stator(n, &saturating_iron(), false);
        check_derivatives(&net, pose, &currents[..n]);
    }

    /// Symmetric stator, alternating bias (symmetric under rotation by two poles):
    /// zero force and moment at the centred pose.
    #[test]
    fn centred_symmetric_stator_has_zero_force(
        half in 2usize..=8,
        bias in 0.5..10.0f64,
        saturating in any::<bool>(),
    ) {
        let n = 2 * half;
        let material = if saturating { saturating_iron() } else { linear_iron() };
        let net = stator(n, &material, true);
        let currents: Vec<f64> = (0..n).map(|i| if i % 2 == 0 { bias } else { -bias }).collect();
        let p = PreparedNetwork::new(&net).unwrap();
        let s = p.solve(&Pose::CENTRED, &currents).unwrap();
        let w = p.wrench_of(&s).unwrap();
        let pole = s.flux_density.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
        let scale = pole * pole * AREA / (2.0 * MU0);
        for c in w.to_array() {
            prop_assert!(c.abs() <= 1e-9 * scale, "force {c} vs pole force {scale}");
        }
    }
}

#[test]
fn saturating_iron_needs_newton_and_reports_non_convergence() {
    let net = stator(4, &saturating_iron(), false);
    let currents = [20.0, -20.0, 20.0, -20.0];
    let p = PreparedNetwork::new(&net).unwrap();
    let s = p.solve(&Pose::xy(1e-5, 0.0), &currents).unwrap();
    assert!(s.iterations > 0);
    let peak = s.flux_density.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
    assert!(peak > 1.0, "the test case should saturate: peak {peak} T");
    let strict = p.with_newton_options(NewtonOptions {
        max_iterations: 1,
        tolerance: 1e-14,
    });
    match strict.solve(&Pose::xy(1e-5, 0.0), &currents) {
        Err(MagneticsError::NoConvergence {
            iterations,
            residual,
        }) => {
            assert_eq!(iterations, 1);
            assert!(residual > 0.0);
        }
        other => panic!("expected NoConvergence, got {other:?}"),
    }
}

#[test]
fn linearize_checks_dimensions() {
    let net = stator(4, &linear_iron(), false);
    let p = PreparedNetwork::new(&net).unwrap();
    let c = Mat::<f64>::identity(3, 3);
    let err = p
        .linearize(
            &Pose::CENTRED,
            &c,
            &[0.0; 3],
            &[ForceComponent::Fx],
            &[ForceComponent::Fx],
        )
        .unwrap_err();
    assert!(matches!(err, MagneticsError::Size { .. }), "{err}");
    let err = p.solve(&Pose::CENTRED, &[1.0; 3]).unwrap_err();
    assert!(
        err.to_string()
            .contains("coil currents has 3 entries, expected 4"),
        "{err}"
    );
}

#[test]
fn bad_input_pose_closing_a_gap_names_the_gap() {
    let net = stator(4, &linear_iron(), false);
    let p = PreparedNetwork::new(&net).unwrap();
    let err = p.solve(&Pose::xy(0.6e-3, 0.0), &[1.0; 4]).unwrap_err();
    match &err {
        MagneticsError::GapClosed { gap, length, .. } => {
            assert_eq!(gap, "gap 0");
            assert!(*length < 0.0);
        }
        other => panic!("expected GapClosed, got {other:?}"),
    }
    assert!(err.to_string().contains("gap 0"));
}

#[test]
fn bad_input_floating_node_and_dangling_branch_are_named() {
    let mut net = stator(3, &linear_iron(), false);
    net.add_node("spare");
    let err = derive_equations(&net).unwrap_err();
    assert!(err.to_string().contains("node spare is floating"), "{err}");

    let mut net = stator(3, &linear_iron(), false);
    let dangling = net.add_node("dangling");
    net.add_leakage("stray", dangling, ambkit_magnetics::NodeId(0), 1e-8)
        .unwrap();
    let err = PreparedNetwork::new(&net).unwrap_err();
    assert!(
        err.to_string()
            .contains("branch stray lies on no closed flux path"),
        "{err}"
    );
}

#[test]
fn bad_input_coil_linking_nothing_and_negative_area_are_named() {
    let mut net = MagneticNetwork::new();
    let a = net.add_node("a");
    let b = net.add_node("b");
    let err = net.add_coil("lonely", 10.0, &[]).unwrap_err();
    assert!(
        err.to_string().contains("coil lonely links no branch"),
        "{err}"
    );
    let err = net
        .add_air_gap(
            "pole 3",
            a,
            b,
            AirGap {
                area: -1e-4,
                length: G,
                normal: [1.0, 0.0, 0.0],
                lever: [0.0; 3],
            },
        )
        .unwrap_err();
    assert!(
        err.to_string().contains("pole 3") && err.to_string().contains("area"),
        "{err}"
    );
    let err = net
        .add_iron(
            "yoke",
            a,
            b,
            IronPath {
                length: 0.1,
                area: -2.0,
                material: linear_iron(),
            },
        )
        .unwrap_err();
    assert!(err.to_string().contains("yoke"), "{err}");
}

#[test]
fn network_equation_counts_follow_spec_2_10_step_5() {
    for n in [3, 8, 16] {
        let net = stator(n, &linear_iron(), true);
        let eq = derive_equations(&net).unwrap();
        assert_eq!(eq.nodes.len() + eq.loops.len(), eq.n_branches);
        assert_eq!(eq.nodes.len(), 3 * n - 1);
        assert_eq!(eq.n_components, 1);
    }
}
