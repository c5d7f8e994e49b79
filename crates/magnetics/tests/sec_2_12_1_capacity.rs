//! Spec 2.12.1, limiting-performance load capacity: the eight-pole, horseshoe eight-pole,
//! six-pole and double-horseshoe stators of fig 2.12 / 2.13, with the optimizer's
//! certificate (dual bound and gap) and a brute-force cross-check.
//! Capacities are in units of `A_g B_sat² / μ0`; tolerance 5e-4 on the text's 3-4 digit
//! numbers, 1e-6 on closed forms.
#![allow(clippy::unwrap_used, clippy::expect_used, reason = "test helpers")]

use ambkit_magnetics::capacity::{
    CapacityMode, CapacityOptions, CapacityProblem, Certificate, horseshoe_pairs,
};
use ambkit_magnetics::{AirGap, MU0, MagneticNetwork};
use proptest::prelude::*;

const AREA: f64 = 1.0e-4;
const BSAT: f64 = 1.2;

fn unit() -> f64 {
    AREA * BSAT * BSAT / MU0
}

/// `n` equal poles at `first + 2πk/n`, one coil each, one stator node per group of
/// `group` consecutive poles (group = n: ordinary stator; group = 2: quadrant cut).
fn stator(angles: &[f64], group: usize) -> MagneticNetwork {
    let mut net = MagneticNetwork::new();
    let rotor = net.add_node("rotor");
    let mut stator = net.add_node("stator 0");
    for (k, &t) in angles.iter().enumerate() {
        if k > 0 && k % group == 0 {
            stator = net.add_node(format!("stator {k}"));
        }
        let gap = AirGap {
            area: AREA,
            length: 5e-4,
            normal: [t.cos(), t.sin(), 0.0],
            lever: [0.0; 3],
        };
        let b = net
            .add_air_gap(format!("gap {}", k + 1), stator, rotor, gap)
            .unwrap();
        net.add_coil(format!("coil {}", k + 1), 100.0, &[(b, 1.0)])
            .unwrap();
    }
    net
}

fn symmetric(n: usize, first_deg: f64) -> Vec<f64> {
    (0..n)
        .map(|k| (first_deg + 360.0 * k as f64 / n as f64).to_radians())
        .collect()
}

fn limiting(net: &MagneticNetwork) -> CapacityProblem {
    CapacityProblem::new(
        net,
        None,
        &CapacityOptions::new(CapacityMode::Limiting, BSAT),
    )
    .unwrap()
}

fn cap(p: &CapacityProblem, deg: f64) -> f64 {
    let d = p.direction(deg.to_radians()).unwrap();
    assert!(d.gap <= 1e-6 * unit(), "duality gap {} at {deg}", d.gap);
    d.capacity / unit()
}

#[test]
fn sec_2_12_1_eight_pole_limiting_capacity() {
    let p = limiting(&stator(&symmetric(8, 0.0), 8));
    // Text: 1.207 on a pole, 1.23 at 10 deg, 1.306 between poles.
    assert!((cap(&p, 0.0) - 1.207).abs() < 5e-4);
    assert!((cap(&p, 10.0) - 1.23).abs() < 5e-3);
    // Exact: cos 22.5 + cos 67.5 = 1.306563; the text truncates to 1.306.
    let between = 22.5f64.to_radians().cos() + 67.5f64.to_radians().cos();
    assert!((cap(&p, 22.5) - between).abs() < 1e-6);
    assert!((between - 1.306).abs() < 1e-3);
    // Closed form (1 + √2)/2 / cos Φ (1.207 = (1+√2)/2).
    let a0 = (1.0 + 2.0_f64.sqrt()) / 2.0;
    for k in -9..=9 {
        let phi = 2.5 * k as f64;
        let c = cap(&p, phi);
        assert!(
            (c - a0 / phi.to_radians().cos()).abs() < 1e-6,
            "{phi} deg: {c} vs {}",
            a0 / phi.to_radians().cos()
        );
    }
}

#[test]
fn sec_2_12_1_fig_2_12_flux_pattern_at_10_deg() {
    let p = limiting(&stator(&symmetric(8, 0.0), 8));
    let d = p.direction(10f64.to_radians()).unwrap();
    assert_eq!(d.certificate, Certificate::DualTight);
    let b: Vec<f64> = d.flux_density.iter().map(|v| v / BSAT).collect();
    // Pole 0, 45, 315 deg saturated with alternating sign; B+ on the 90 deg pole (load side),
    // B- on the 270 deg pole... per the text: B+ = 0.713, B- = 0.287 (magnitudes).
    let mut mags: Vec<f64> = b.iter().map(|v| v.abs()).collect();
    let sat = mags.iter().filter(|m| (*m - 1.0).abs() < 1e-6).count();
    assert_eq!(sat, 3, "three saturated poles: {b:?}");
    mags.retain(|m| *m > 1e-6 && (*m - 1.0).abs() > 1e-6);
    mags.sort_by(f64::total_cmp);
    assert_eq!(mags.len(), 2, "two control poles: {b:?}");
    assert!(
        (mags[0] - 0.287).abs() < 1e-3 && (mags[1] - 0.713).abs() < 1e-3,
        "{mags:?}"
    );
    // B+ is on the 80 deg leg (load side), B- on the 100 deg... text: 80 and 100 from load.
    assert!(
        (b[2].abs() - 0.713).abs() < 1e-3,
        "pole at 90 deg carries B+: {b:?}"
    );
    assert!(b.iter().sum::<f64>().abs() < 1e-9, "flux conservation");
}

#[test]
fn sec_2_12_1_horseshoe_eight_pole() {
    // Quadrants centred on the axes: poles at ±22.5 deg about each axis.
    let net = stator(&symmetric(8, -22.5), 2);
    let p = limiting(&net);
    assert!((cap(&p, 0.0) - 0.9239).abs() < 5e-4);
    // Exact cos 22.5 + cos 67.5 = 1.306563 (text: 1.306).
    let between = 22.5f64.to_radians().cos() + 67.5f64.to_radians().cos();
    assert!((cap(&p, 45.0) - between).abs() < 1e-6);
    // Same with reverse-series wiring on a one-piece stator.
    let one = stator(&symmetric(8, -22.5), 8);
    let mut opts = CapacityOptions::new(CapacityMode::Limiting, BSAT);
    opts.coil_coupling = Some(horseshoe_pairs(8).unwrap());
    let q = CapacityProblem::new(&one, None, &opts).unwrap();
    assert!((cap(&q, 0.0) - 0.9239).abs() < 5e-4);
    assert!((cap(&q, 45.0) - between).abs() < 1e-6);
    // Closed form 0.9239 / cos Φ, Φ from the quadrant centre.
    let c0 = (22.5f64.to_radians()).cos();
    for phi in [5.0, 15.0, 30.0, 40.0] {
        assert!((cap(&p, phi) - c0 / phi.to_radians().cos()).abs() < 1e-6);
    }
}

#[test]
fn sec_2_12_1_six_pole() {
    let p = limiting(&stator(&symmetric(6, 0.0), 6));
    assert!((cap(&p, 0.0) - 0.9).abs() < 5e-4);
    let d = p.direction(30f64.to_radians()).unwrap();
    assert!((d.bound / unit() - 0.866).abs() < 5e-4);
    assert!((d.capacity / unit() - 3f64.sqrt() / 2.0).abs() < 1e-6);
    let poly = p.polar(72).unwrap();
    assert!((poly.alpha.unwrap() - 3f64.sqrt() / 2.0).abs() < 1e-6);
}

#[test]
fn sec_2_12_1_double_horseshoe() {
    // Two opposed horseshoes along y: poles at 67.5/112.5 (up) and 247.5/292.5 (down).
    let angles: Vec<f64> = [67.5f64, 112.5, 247.5, 292.5]
        .iter()
        .map(|a| a.to_radians())
        .collect();
    let mut net = stator(&angles, 2);
    // Vertical pole faces as in fig 2.12: normals along ±y.
    net = {
        let _ = &mut net;
        let mut n2 = MagneticNetwork::new();
        let rotor = n2.add_node("rotor");
        for (m, sgn) in [(0, 1.0), (1, -1.0)] {
            let s = n2.add_node(format!("horseshoe {m}"));
            for k in 0..2 {
                let gap = AirGap {
                    area: AREA,
                    length: 5e-4,
                    normal: [0.0, sgn, 0.0],
                    lever: [0.0; 3],
                };
                let b = n2
                    .add_air_gap(format!("gap {m}{k}"), s, rotor, gap)
                    .unwrap();
                n2.add_coil(format!("coil {m}{k}"), 100.0, &[(b, 1.0)])
                    .unwrap();
            }
        }
        n2
    };
    let p = limiting(&net);
    assert!((cap(&p, 90.0) - 1.0).abs() < 1e-6);
    assert!((cap(&p, 270.0) - 1.0).abs() < 1e-6);
}

#[test]
fn sec_2_12_1_agrees_with_design_alpha() {
    // ambkit-design's α(n) (water-filling support function): 6 -> 0.866, 8 -> 1.207.
    for (n, alpha) in [(6, 3f64.sqrt() / 2.0), (8, (1.0 + 2f64.sqrt()) / 2.0)] {
        let p = limiting(&stator(&symmetric(n, 0.0), n));
        let poly = p.polar(48).unwrap();
        assert!((poly.alpha.unwrap() - alpha).abs() < 1e-6, "n = {n}");
    }
}

#[test]
fn sec_2_12_current_law_and_external_load() {
    use ambkit_magnetics::CurrentSelection;
    let angles = symmetric(8, 0.0);
    let net = stator(&angles, 8);
    let sel = CurrentSelection::heteropolar(&angles).unwrap();
    let p = CapacityProblem::new(
        &net,
        Some(&sel),
        &CapacityOptions::new(CapacityMode::CurrentLaw, BSAT),
    )
    .unwrap();
    let lim = limiting(&net);
    for deg in [0.0, 10.0, 22.5, 77.0] {
        let c = p.direction(f64::to_radians(deg)).unwrap();
        assert!(c.capacity <= lim.direction(f64::to_radians(deg)).unwrap().capacity + 1e-9);
        assert!(
            c.flux_density
                .iter()
                .all(|b| b.abs() <= BSAT * (1.0 + 1e-9))
        );
    }
    // A downward external load of 0.2 unit raises the upward... lowers the upward capacity.
    let mut opts = CapacityOptions::new(CapacityMode::Limiting, BSAT);
    opts.external_load = [0.0, -0.2 * unit()];
    let q = CapacityProblem::new(&net, None, &opts).unwrap();
    let up = q.direction(f64::to_radians(90.0)).unwrap().capacity / unit();
    assert!((up - (1.207_106_781 - 0.2)).abs() < 1e-6, "{up}");
}

/// Brute force: a grid over the free densities of a 4-pole-group... exhaustive random
/// sampling of feasible patterns never beats the optimizer, and its pattern is feasible.
fn brute_force_lower(n: usize, theta: f64, seed: u64) -> f64 {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
    let angles = symmetric(n, 0.0);
    let (u, p) = ([theta.cos(), theta.sin()], [-theta.sin(), theta.cos()]);
    let mut best = f64::NEG_INFINITY;
    // Patterns: n-2 densities random in {-1, 0, 1, uniform}, last two solved from
    // conservation and alignment (a 1-D quadratic), checked in the box.
    for _ in 0..20000 {
        let mut b = vec![0.0; n];
        for v in b.iter_mut().take(n - 2) {
            *v = match rng.random_range(0..4) {
                0 => 1.0,
                1 => -1.0,
                2 => 0.0,
                _ => rng.random_range(-1.0..1.0),
            };
        }
        let (i, j) = (n - 2, n - 1);
        let idx: Vec<usize> = {
            let mut v: Vec<usize> = (0..n).collect();
            let k = rng.random_range(0..n);
            v.rotate_left(k);
            v
        };
        let mut bb = vec![0.0; n];
        for (pos, &k) in idx.iter().enumerate().take(n - 2) {
            bb[k] = b[pos];
        }
        let (ki, kj) = (idx[i], idx[j]);
        let s: f64 = bb.iter().sum();
        // bb[ki] = x, bb[kj] = -s - x; perpendicular force = 0 => quadratic in x.
        let cp = |k: usize| (angles[k].cos() * p[0] + angles[k].sin() * p[1]) / 2.0;
        let cu = |k: usize| (angles[k].cos() * u[0] + angles[k].sin() * u[1]) / 2.0;
        let rest: f64 = (0..n)
            .filter(|&k| k != ki && k != kj)
            .map(|k| cp(k) * bb[k] * bb[k])
            .sum();
        // cp_i x² + cp_j (s + x)² + rest = 0
        let (a, bq, c) = (cp(ki) + cp(kj), 2.0 * cp(kj) * s, cp(kj) * s * s + rest);
        let mut roots = Vec::new();
        if a.abs() < 1e-14 {
            if bq.abs() > 1e-14 {
                roots.push(-c / bq);
            }
        } else {
            let disc = bq * bq - 4.0 * a * c;
            if disc >= 0.0 {
                roots.push((-bq + disc.sqrt()) / (2.0 * a));
                roots.push((-bq - disc.sqrt()) / (2.0 * a));
            }
        }
        for x in roots {
            bb[ki] = x;
            bb[kj] = -s - x;
            if bb.iter().all(|v| v.abs() <= 1.0) {
                let t: f64 = (0..n).map(|k| cu(k) * bb[k] * bb[k]).sum();
                best = best.max(t);
            }
        }
    }
    best
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn sec_2_12_1_optimizer_beats_sampling_and_is_feasible(
        n in 3usize..=8, deg in 0.0f64..360.0, seed in 0u64..1000
    ) {
        let net = stator(&symmetric(n, 0.0), n);
        let p = limiting(&net);
        let d = p.direction(deg.to_radians()).unwrap();
        let c = d.capacity / unit();
        // Feasible: box, conservation, alignment.
        prop_assert!(d.flux_density.iter().all(|b| b.abs() <= BSAT * (1.0 + 1e-9)));
        prop_assert!(d.flux_density.iter().sum::<f64>().abs() < 1e-9);
        let (fx, fy) = (d.force[0], d.force[1]);
        let t = deg.to_radians();
        prop_assert!((fy * t.cos() - fx * t.sin()).abs() < 1e-6 * unit());
        // Global: no sampled feasible pattern does better; the dual bound is above.
        let brute = brute_force_lower(n, t, seed);
        prop_assert!(brute <= c + 1e-6, "sampled {brute} > optimizer {c}");
        prop_assert!(d.bound / unit() >= c - 1e-9);
    }
}

#[test]
fn sec_2_12_current_law_with_fixed_bias_is_certified() {
    use ambkit_magnetics::CurrentSelection;
    let angles = symmetric(8, 0.0);
    let net = stator(&angles, 8);
    let sel = CurrentSelection::heteropolar(&angles).unwrap();
    let mut opts = CapacityOptions::new(CapacityMode::CurrentLaw, BSAT);
    opts.fixed_controls.push((2, 1.0));
    let p = CapacityProblem::new(&net, Some(&sel), &opts).unwrap();
    let lim = limiting(&net);
    for deg in [0.0, 10.0, 45.0, 200.0] {
        let d = p.direction(f64::to_radians(deg)).unwrap();
        assert!(d.gap <= 1e-6 * unit(), "gap {} at {deg}", d.gap);
        assert!(d.capacity > 0.0);
        assert!(d.capacity <= lim.direction(f64::to_radians(deg)).unwrap().capacity + 1e-9);
        let sat = d.flux_density.iter().fold(0.0_f64, |m, b| m.max(b.abs()));
        assert!((sat - BSAT).abs() < 1e-9, "some element saturates: {sat}");
    }
}
