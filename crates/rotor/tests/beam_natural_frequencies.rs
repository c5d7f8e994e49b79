//! Uniform-beam natural frequencies against closed forms (issue 5 acceptance "Beam
//! elements"): Euler-Bernoulli free-free, pinned-free, pinned-pinned and cantilever
//! within 0.1% (slender steel beam, L/d = 100, converged mesh), the mesh convergence,
//! and the Timoshenko correction of a stubby pinned-pinned beam (L/d = 5) against the
//! exact Timoshenko frequency equation.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests"
)]

use ambkit_rotor::{
    Constraint, Material, NodeId, PlanarModeOptions, Plane, Rotor, ShaftElement, planar_modes,
};

const L: f64 = 1.0;
const D: f64 = 0.01;

fn steel() -> Material {
    Material::from_poisson(7850.0, 210e9, 0.3)
}

fn beam(n: usize, euler: bool, length: f64, d: f64, constraints: &[Constraint]) -> Rotor {
    let le = length / n as f64;
    let e = |_| {
        if euler {
            ShaftElement::euler_bernoulli(le, 0.0, d, steel())
        } else {
            ShaftElement::new(le, 0.0, d, steel())
        }
    };
    let mut b = Rotor::builder().shaft((0..n).map(e));
    for c in constraints {
        b = b.constraint(*c);
    }
    b.build().unwrap()
}

/// Flexible natural frequencies (rigid modes, below 1 rad/s from rounding, skipped), rad/s.
fn flexible(rotor: &Rotor, plane: Plane, count: usize) -> Vec<f64> {
    let opts = PlanarModeOptions {
        plane,
        count: count + 2,
        supports: false,
        speed: 0.0,
    };
    let modes = planar_modes(rotor, &opts).unwrap();
    modes
        .frequencies
        .into_iter()
        .filter(|&w| w > 1.0)
        .take(count)
        .collect()
}

/// `omega = (beta L)^2 sqrt(E I / (rho A L^4))`.
fn euler_bernoulli(beta_l: f64) -> f64 {
    let m = steel();
    let a = std::f64::consts::PI * D * D / 4.0;
    let i = std::f64::consts::PI * D.powi(4) / 64.0;
    beta_l * beta_l * (m.young * i / (m.density * a * L.powi(4))).sqrt()
}

fn check(name: &str, constraints: &[Constraint], beta_l: &[f64]) {
    let rotor = beam(40, true, L, D, constraints);
    for plane in [Plane::Xz, Plane::Yz] {
        let w = flexible(&rotor, plane, beta_l.len());
        for (k, &bl) in beta_l.iter().enumerate() {
            let exact = euler_bernoulli(bl);
            let err = (w[k] - exact).abs() / exact;
            assert!(
                err < 1e-3,
                "{name} {plane:?} mode {k}: {} vs {exact} ({err:e})",
                w[k]
            );
        }
    }
}

#[test]
fn free_free_euler_bernoulli_within_0_1_percent() {
    check(
        "free-free",
        &[],
        &[
            4.730_040_744_862_704,
            7.853_204_624_095_838,
            10.995_607_838_001_671,
            14.137_165_491_257_464,
        ],
    );
}

#[test]
fn pinned_free_euler_bernoulli_within_0_1_percent() {
    // one rigid rotation about the pin, then tan(beta L) = tanh(beta L)
    check(
        "pinned-free",
        &[Constraint::pinned(NodeId(0))],
        &[
            3.926_602_312_047_919,
            7.068_582_745_628_732,
            10.210_176_122_813_031,
            13.351_768_777_756_622,
        ],
    );
}

#[test]
fn pinned_pinned_euler_bernoulli_within_0_1_percent() {
    let pi = std::f64::consts::PI;
    check(
        "pinned-pinned",
        &[
            Constraint::pinned(NodeId(0)),
            Constraint::pinned(NodeId(40)),
        ],
        &[pi, 2.0 * pi, 3.0 * pi, 4.0 * pi],
    );
}

#[test]
fn cantilever_euler_bernoulli_within_0_1_percent() {
    check(
        "cantilever",
        &[Constraint::clamped(NodeId(0))],
        &[
            1.875_104_068_711_961,
            4.694_091_132_974_175,
            7.854_757_438_237_613,
            10.995_540_734_875_467,
        ],
    );
}

#[test]
fn mesh_convergence_cantilever_first_four_modes() {
    // Cubic Hermite elements: frequency errors fall about as h^4; with 2 -> 32 elements the
    // error of mode 1 drops monotonically to below 2e-8 and of mode 4 to below 1e-4.
    let bl = [
        1.875_104_068_711_961,
        4.694_091_132_974_175,
        7.854_757_438_237_613,
        10.995_540_734_875_467,
    ];
    let mut previous = [f64::INFINITY; 4];
    for n in [2, 4, 8, 16, 32] {
        let rotor = beam(n, true, L, D, &[Constraint::clamped(NodeId(0))]);
        let w = flexible(&rotor, Plane::Xz, 4.min(2 * n));
        for (k, wk) in w.iter().enumerate() {
            let err = (wk - euler_bernoulli(bl[k])).abs() / euler_bernoulli(bl[k]);
            assert!(
                err < previous[k] || err < 1e-12,
                "n = {n}, mode {k}: error {err:e} did not fall from {:e}",
                previous[k]
            );
            previous[k] = err;
        }
    }
    assert!(previous[0] < 2e-8, "{previous:?}");
    assert!(previous[3] < 1e-4, "{previous:?}");
}

/// Lowest root omega^2 of the Timoshenko pinned-pinned frequency equation for wave
/// number k = n pi / L: (rho A w^2 - kGA k^2)(rho I w^2 - E I k^2 - kGA) = (kGA k)^2.
fn timoshenko_pinned(n: usize, length: f64, d: f64, kappa: f64) -> f64 {
    let m = steel();
    let a = std::f64::consts::PI * d * d / 4.0;
    let i = std::f64::consts::PI * d.powi(4) / 64.0;
    let k = n as f64 * std::f64::consts::PI / length;
    let kga = kappa * m.shear * a;
    let qa = m.density * a * m.density * i;
    let qb = -(m.density * a * (m.young * i * k * k + kga) + kga * k * k * m.density * i);
    let qc = kga * m.young * i * k.powi(4);
    (2.0 * qc / (-qb + (qb * qb - 4.0 * qa * qc).sqrt())).sqrt()
}

#[test]
fn timoshenko_stubby_pinned_pinned_matches_exact_timoshenko_within_0_1_percent() {
    let (length, d) = (0.5, 0.1); // L/d = 5
    let n = 40;
    let rotor = beam(
        n,
        false,
        length,
        d,
        &[Constraint::pinned(NodeId(0)), Constraint::pinned(NodeId(n))],
    );
    let kappa = rotor.shaft()[0].kappa();
    let w = flexible(&rotor, Plane::Xz, 3);
    for (k, wk) in w.iter().enumerate() {
        let exact = timoshenko_pinned(k + 1, length, d, kappa);
        let err = (wk - exact).abs() / exact;
        assert!(err < 1e-3, "mode {k}: {wk} vs Timoshenko {exact} ({err:e})");
        // Euler-Bernoulli (no shear, no rotary inertia) overestimates a stubby beam
        let m = steel();
        let a = std::f64::consts::PI * d * d / 4.0;
        let i = std::f64::consts::PI * d.powi(4) / 64.0;
        let eb = ((k + 1) as f64 * std::f64::consts::PI / length).powi(2)
            * (m.young * i / (m.density * a)).sqrt();
        assert!(
            eb > exact * 1.02,
            "mode {k}: EB {eb} should exceed Timoshenko {exact} by > 2%"
        );
    }
}

#[test]
fn planar_modes_are_mass_normalized_and_k_orthogonal() {
    let rotor = beam(
        20,
        false,
        L,
        D,
        &[
            Constraint::pinned(NodeId(0)),
            Constraint::pinned(NodeId(20)),
        ],
    );
    let modes = planar_modes(
        &rotor,
        &PlanarModeOptions {
            count: 6,
            supports: false,
            ..Default::default()
        },
    )
    .unwrap();
    let m = rotor.mass().unwrap();
    let k = rotor.stiffness(0.0).unwrap();
    let idx = &modes.dofs;
    for a in 0..6 {
        for b in 0..6 {
            let (mut mab, mut kab) = (0.0, 0.0);
            for (i, &gi) in idx.iter().enumerate() {
                for (j, &gj) in idx.iter().enumerate() {
                    mab += modes.shapes[(i, a)] * m[(gi, gj)] * modes.shapes[(j, b)];
                    kab += modes.shapes[(i, a)] * k[(gi, gj)] * modes.shapes[(j, b)];
                }
            }
            let want_m = if a == b { 1.0 } else { 0.0 };
            let want_k = if a == b { modes.eigenvalues[a] } else { 0.0 };
            assert!((mab - want_m).abs() < 1e-10, "Phi'M Phi [{a}][{b}] = {mab}");
            assert!(
                (kab - want_k).abs() < 1e-9 * modes.eigenvalues[5],
                "Phi'K Phi [{a}][{b}] = {kab}"
            );
        }
    }
}
