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

/// A random stator for the cross-check: `n` poles at jittered angles with random areas,
/// one coil each, one stator node.
fn random_stator(n: usize, seed: u64) -> (MagneticNetwork, Vec<f64>) {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
    let step = 2.0 * std::f64::consts::PI / n as f64;
    let angles: Vec<f64> = (0..n)
        .map(|k| step * (k as f64 + rng.random_range(-0.3..0.3)))
        .collect();
    let mut net = MagneticNetwork::new();
    let rotor = net.add_node("rotor");
    let st = net.add_node("stator");
    for (k, &t) in angles.iter().enumerate() {
        let gap = AirGap {
            area: AREA * rng.random_range(0.5..1.5),
            length: 5e-4 * rng.random_range(0.8..1.25),
            normal: [t.cos(), t.sin(), 0.0],
            lever: [0.0; 3],
        };
        let b = net
            .add_air_gap(format!("gap {}", k + 1), st, rotor, gap)
            .unwrap();
        net.add_coil(format!("coil {}", k + 1), 100.0, &[(b, 1.0)])
            .unwrap();
    }
    (net, angles)
}

/// Feasibility of a returned pattern: box `|B| <= B_sat (1 + 1e-9)`, force aligned with
/// the direction to `1e-5` unit (net of the external load; the solvers accept a
/// perpendicular residual up to `1e-6` of `n` times the largest branch weight), and the
/// capacity equal to the force along the direction.
fn assert_feasible(
    d: &ambkit_magnetics::capacity::DirectionCapacity,
    theta: f64,
) -> Result<(), TestCaseError> {
    prop_assert!(
        d.flux_density
            .iter()
            .all(|b| b.abs() <= BSAT * (1.0 + 1e-9)),
        "box violated: {:?}",
        d.flux_density
    );
    let (fx, fy) = (d.force[0], d.force[1]);
    prop_assert!(
        (fy * theta.cos() - fx * theta.sin()).abs() <= 1e-5 * unit(),
        "perpendicular force {} at {theta}",
        fy * theta.cos() - fx * theta.sin()
    );
    prop_assert!((fx * theta.cos() + fy * theta.sin() - d.capacity).abs() <= 1e-6 * unit());
    prop_assert!(d.bound >= d.capacity - 1e-9 * unit());
    Ok(())
}

proptest! {
    // A fixed seed: CI runs the same 40 stators every time (PROPTEST_CASES raises the
    // count locally).
    #![proptest_config(ProptestConfig {
        cases: 40,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x2121),
        ..ProptestConfig::default()
    })]
    /// Acceptance (spec 2.12, 2.12.1): on random stators of 3 to 8 poles (random pole
    /// angles, areas and gaps; limiting mode with free or horseshoe-paired coils, or a
    /// current law with or without a fixed control; optional external load), the default
    /// method agrees with the exhaustive enumeration to 1e-6 unit in every direction
    /// (40 stators × 25 directions = 1000 directions; under a current law it may exceed a
    /// reference that missed a verified pattern), the fast-only method never exceeds
    /// it and equals it wherever it claims optimality, and every returned pattern is
    /// feasible ([`assert_feasible`]; flux conservation `|Σ A_i B_i| <= 1e-9 A_g T` in
    /// limiting mode, where
    /// the pattern is the gap flux densities of one stator node).
    #[test]
    fn sec_2_12_1_default_method_agrees_with_enumeration_on_random_stators(
        n in 3usize..=8,
        seed in 0u64..1_000_000,
        kind in 0usize..4,
        load in prop::option::of((-0.3f64..0.3, -0.3f64..0.3)),
        fixed in prop::option::of(-1.0f64..1.0),
        directions in prop::collection::vec(0.0f64..360.0, 25),
    ) {
        use ambkit_magnetics::CurrentSelection;
        use ambkit_magnetics::capacity::{CapacityMethod, DirectionCapacity};
        use rand::{Rng, SeedableRng};
        let (net, angles) = random_stator(n, seed);
        let limiting_mode = kind < 2;
        // Free-coil limiting stators of 7 and 8 poles (2059 and 6305 faces per direction
        // for the reference) are cross-checked in the deterministic test below.
        prop_assume!(!(limiting_mode && n >= 7 && (kind == 0 || n % 2 == 1)));
        let mut opts = CapacityOptions::new(
            if limiting_mode { CapacityMode::Limiting } else { CapacityMode::CurrentLaw },
            BSAT,
        );
        if kind == 1 && n % 2 == 0 {
            opts.coil_coupling = Some(horseshoe_pairs(n).unwrap());
        }
        if let Some((wx, wy)) = load {
            opts.external_load = [wx * unit(), wy * unit()];
        }
        let selection = if limiting_mode {
            None
        } else if kind == 2 && n % 2 == 0 {
            Some(CurrentSelection::heteropolar(&angles).unwrap())
        } else {
            let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed ^ 0x5eed);
            let rows: Vec<Vec<f64>> = (0..n)
                .map(|_| (0..3).map(|_| rng.random_range(-1.0..1.0)).collect())
                .collect();
            Some(CurrentSelection::from_rows(&rows, &["a", "b", "c"]).unwrap())
        };
        if let (Some(v), false) = (fixed, limiting_mode) {
            opts.fixed_controls.push((2, v));
        }
        let sel = selection.as_ref();
        let default = CapacityProblem::new(&net, sel, &opts).unwrap();
        opts.method = CapacityMethod::Fast;
        // The fast-only method declines networks with more than two equalities among
        // their flux blocks (current laws with three free controls): then only Auto runs.
        let fast = CapacityProblem::new(&net, sel, &opts).ok();
        opts.method = CapacityMethod::Enumeration;
        let reference = CapacityProblem::new(&net, sel, &opts).unwrap();
        // Area-weighted flux conservation of the gap fluxes (limiting mode, one node).
        let areas: Vec<f64> = net
            .branches()
            .iter()
            .filter_map(|b| match &b.kind {
                ambkit_magnetics::BranchKind::AirGap(g) => Some(g.area),
                _ => None,
            })
            .collect();
        let conserved = |d: &DirectionCapacity| {
            let flux: f64 = d.flux_density.iter().zip(&areas).map(|(b, a)| b * a).sum();
            flux.abs() <= 1e-9 * AREA
        };
        for deg in directions {
            let theta = deg.to_radians();
            let r = reference.direction(theta);
            let a = default.direction(theta);
            let f = fast.as_ref().map(|p| p.direction(theta));
            match (&r, &a) {
                (Ok(r), Ok(a)) => {
                    // Equal in limiting mode; under a current law the default is never
                    // below the reference (above it only where the enumeration misses a
                    // verified pattern, see below).
                    prop_assert!(
                        a.capacity >= r.capacity - 1e-6 * unit()
                            && (!limiting_mode || a.capacity <= r.capacity + 1e-6 * unit()),
                        "{deg} deg: default {} vs enumeration {} ({:?})",
                        a.capacity / unit(), r.capacity / unit(), a.certificate
                    );
                    assert_feasible(a, theta)?;
                    assert_feasible(r, theta)?;
                    prop_assert_ne!(a.certificate, Certificate::Unproven);
                    if limiting_mode {
                        prop_assert!(conserved(a) && conserved(r), "flux conservation");
                    }
                }
                (Err(_), Err(_)) => {}
                // The reference found no aligned pattern where the default did: the
                // default's pattern is verified feasible (box, alignment, flux), so the
                // enumeration missed it (degenerate current-law directions, see
                // `capacity_certified.rs`).
                (Err(_), Ok(a)) => {
                    prop_assert!(!limiting_mode, "{deg} deg: the enumeration failed in limiting mode");
                    assert_feasible(a, theta)?;
                    if limiting_mode {
                        prop_assert!(conserved(a), "flux conservation");
                    }
                }
                _ => prop_assert!(false, "{deg} deg: default {a:?} vs enumeration {r:?}"),
            }
            // The fast-only method against the certified default (which is never below
            // the reference, above): never above it, equal where it claims optimality.
            if let (Some(Ok(f)), Ok(a)) = (&f, &a) {
                assert_feasible(f, theta)?;
                if limiting_mode {
                    prop_assert!(conserved(f), "flux conservation (fast)");
                }
                prop_assert!(f.capacity <= a.capacity + 1e-6 * unit());
                if f.certificate != Certificate::Unproven {
                    prop_assert!((f.capacity - a.capacity).abs() <= 1e-6 * unit());
                }
            }
        }
    }
}

/// Spec 2.12.1 extended to 12 and 16 poles (free coils, the text's 8-pole construction:
/// alternating saturation on the load side, an opposite pole pair trimming flux
/// conservation and the force direction). For `n = 4m` equal poles at `2πk/n` the
/// separable dual at `λ = tan Φ`, `μ = 0` (Φ the angle from the load line to the nearest
/// pole, `|Φ| <= π/n`) is `Σ_k max(0, d_k)` with
/// `d_k = ½ (cos(θ_k − φ) − tan Φ sin(θ_k − φ)) = ½ cos(θ_k − θ_near) / cos Φ`, i.e.
/// `f̄(Φ) <= α(n) / cos Φ` with `α(n) = ½ Σ_{|θ_k| < 90°} cos θ_k` (1.207 for 8 poles as
/// in the text, 1.866 for 12, 2.514 for 16). The bound is computed here from the dual
/// formula, independently of the solver; the solver's pattern is feasible (checked), so
/// equality to 1e-6 unit proves both optimal. Every one of 360 directions must also carry
/// the solver's own DualTight certificate.
#[test]
fn sec_2_12_1_twelve_and_sixteen_pole_limiting_capacity() {
    for n in [12usize, 16] {
        let angles = symmetric(n, 0.0);
        let p = limiting(&stator(&angles, n));
        let alpha: f64 = 0.5
            * angles
                .iter()
                .map(|t| t.cos())
                .filter(|c| *c > 1e-12)
                .sum::<f64>();
        let spacing = 2.0 * std::f64::consts::PI / n as f64;
        let poly = p.polar(360).unwrap();
        assert_eq!(poly.unproven, 0, "n = {n}");
        assert!((poly.alpha.unwrap() - alpha).abs() < 1e-6, "n = {n}: α");
        for d in &poly.directions {
            let phi_dir = d.direction;
            let near = (phi_dir / spacing).round() * spacing;
            let phi = phi_dir - near;
            let lam = phi.tan();
            let dual: f64 = angles
                .iter()
                .map(|&t| 0.5 * ((t - phi_dir).cos() - lam * (t - phi_dir).sin()))
                .filter(|dk| *dk > 0.0)
                .sum();
            assert!(
                (dual - alpha / phi.cos()).abs() < 1e-9,
                "closed form of the dual"
            );
            let c = d.capacity / unit();
            assert!(
                (c - dual).abs() < 1e-6,
                "n = {n}, {:.1} deg: capacity {c} vs dual bound {dual}",
                phi_dir.to_degrees()
            );
            assert_eq!(d.certificate, Certificate::DualTight);
            assert!(
                d.flux_density
                    .iter()
                    .all(|b| b.abs() <= BSAT * (1.0 + 1e-9))
            );
            assert!(
                d.flux_density.iter().sum::<f64>().abs() < 1e-9,
                "flux conservation"
            );
            let perp = d.force[1] * phi_dir.cos() - d.force[0] * phi_dir.sin();
            assert!(perp.abs() < 1e-6 * unit());
        }
    }
    // The text's worked example rests on α(12) = 1.866 (f_c = 0.364 at f_i = 0.75 with
    // the pole-face area A_g = d_j ℓ_j sin(π f_i / n)).
    let p = limiting(&stator(&symmetric(12, 0.0), 12));
    let a12 = p.polar(48).unwrap().alpha.unwrap();
    assert!((a12 - 1.866).abs() < 5e-4, "{a12}");
    assert!((a12 * (std::f64::consts::PI * 0.75 / 12.0).sin() - 0.364).abs() < 5e-4);
}

/// Spec 2.12.1, horseshoe pairing (reverse-series pairs on a one-piece stator) for 12 and
/// 16 poles. Pair `m` has `b_2m = −b_2m+1 = β_m` and acts as one pole of weight
/// `cos(π/n)` at the pair centre `ψ_m`, so the capacity is the linear programme
/// `max Σ c_m x_m` subject to `Σ s_m x_m = 0`, `0 <= x_m = β_m² <= 1` (`c_m`, `s_m` the
/// pair weight times the cosine and sine of `ψ_m − φ`). By LP duality it equals
/// `min_λ Σ_m max(0, c_m − λ s_m)`, attained at a breakpoint `λ = c_m / s_m`; the test
/// evaluates that independently of the solver (tolerance 1e-6 unit) and requires the
/// DualTight certificate in every direction (72 directions per stator).
#[test]
fn sec_2_12_1_horseshoe_twelve_and_sixteen_pole() {
    for n in [12usize, 16] {
        let angles = symmetric(n, 0.0);
        let net = stator(&angles, n);
        let mut opts = CapacityOptions::new(CapacityMode::Limiting, BSAT);
        opts.coil_coupling = Some(horseshoe_pairs(n).unwrap());
        let p = CapacityProblem::new(&net, None, &opts).unwrap();
        let weight = (std::f64::consts::PI / n as f64).cos();
        let centres: Vec<f64> = (0..n / 2)
            .map(|m| 0.5 * (angles[2 * m] + angles[2 * m + 1]))
            .collect();
        let poly = p.polar(72).unwrap();
        assert_eq!(poly.unproven, 0);
        for d in &poly.directions {
            let phi = d.direction;
            let cs: Vec<(f64, f64)> = centres
                .iter()
                .map(|&psi| (weight * (psi - phi).cos(), weight * (psi - phi).sin()))
                .collect();
            let lp = |lam: f64| -> f64 { cs.iter().map(|(c, s)| (c - lam * s).max(0.0)).sum() };
            let expected = cs
                .iter()
                .filter(|(_, s)| s.abs() > 1e-12)
                .map(|(c, s)| lp(c / s))
                .fold(lp(0.0), f64::min);
            let c = d.capacity / unit();
            assert!(
                (c - expected).abs() < 1e-6,
                "n = {n}, {:.1} deg: {c} vs LP {expected}",
                phi.to_degrees()
            );
            assert_eq!(d.certificate, Certificate::DualTight);
            for m in 0..n / 2 {
                let (a, b) = (d.flux_density[2 * m], d.flux_density[2 * m + 1]);
                assert!((a + b).abs() < 1e-9, "pair {m} carries opposite densities");
            }
        }
    }
}

/// The acceptance cross-check for the free-coil limiting stators the property test leaves
/// out for run time: random 7- and 8-pole stators (with and without an external load), 8
/// and 4 directions, the default method against the exhaustive enumeration to 1e-6 unit,
/// with feasibility and flux conservation to 1e-9 A_g T of every pattern.
#[test]
fn sec_2_12_1_default_method_agrees_with_enumeration_seven_and_eight_poles() {
    use ambkit_magnetics::capacity::CapacityMethod;
    for (n, seed, dirs, load) in [(7usize, 11u64, 8usize, false), (8, 12, 4, true)] {
        let (net, _) = random_stator(n, seed);
        let mut opts = CapacityOptions::new(CapacityMode::Limiting, BSAT);
        if load {
            opts.external_load = [0.1 * unit(), -0.2 * unit()];
        }
        let default = CapacityProblem::new(&net, None, &opts).unwrap();
        opts.method = CapacityMethod::Enumeration;
        let reference = CapacityProblem::new(&net, None, &opts).unwrap();
        let areas: Vec<f64> = net
            .branches()
            .iter()
            .filter_map(|b| match &b.kind {
                ambkit_magnetics::BranchKind::AirGap(g) => Some(g.area),
                _ => None,
            })
            .collect();
        for k in 0..dirs {
            let theta = 2.0 * std::f64::consts::PI * (k as f64 + 0.3) / dirs as f64;
            let a = default.direction(theta).unwrap();
            let r = reference.direction(theta).unwrap();
            assert!(
                (a.capacity - r.capacity).abs() <= 1e-6 * unit(),
                "n = {n}, {theta}: {} vs {}",
                a.capacity / unit(),
                r.capacity / unit()
            );
            assert_ne!(a.certificate, Certificate::Unproven);
            assert!(
                a.flux_density
                    .iter()
                    .all(|b| b.abs() <= BSAT * (1.0 + 1e-9))
            );
            let perp = a.force[1] * theta.cos() - a.force[0] * theta.sin();
            assert!(perp.abs() <= 1e-5 * unit());
            let flux: f64 = a.flux_density.iter().zip(&areas).map(|(b, a)| b * a).sum();
            assert!(flux.abs() <= 1e-9 * AREA);
        }
    }
}

/// Regression (found by the cross-check above): an 8-pole random stator with
/// horseshoe-paired coils at 25.43°, where the default method once returned a capacity
/// above the enumerated minimum while claiming a branch-and-bound certificate.
#[test]
fn sec_2_12_1_regression_eight_pole_horseshoe_seed_170642() {
    let (net, _) = random_stator(8, 170642);
    let mut opts = CapacityOptions::new(CapacityMode::Limiting, BSAT);
    opts.coil_coupling = Some(horseshoe_pairs(8).unwrap());
    let default = CapacityProblem::new(&net, None, &opts).unwrap();
    opts.method = ambkit_magnetics::capacity::CapacityMethod::Enumeration;
    let reference = CapacityProblem::new(&net, None, &opts).unwrap();
    let theta = 25.42627275611495_f64.to_radians();
    let a = default.direction(theta).unwrap();
    let r = reference.direction(theta).unwrap();
    eprintln!(
        "default b {:?} force {:?} lam {}",
        a.flux_density, a.force, a.multiplier
    );
    assert_feasible(&a, theta).unwrap();
    assert_feasible(&r, theta).unwrap();
    assert!(
        (a.capacity - r.capacity).abs() <= 1e-6 * unit(),
        "default {} ({:?}, bound {}) vs enumeration {}",
        a.capacity / unit(),
        a.certificate,
        a.bound / unit(),
        r.capacity / unit()
    );
}

/// Regression (found by the cross-check above): a 4-pole random current law with three
/// free controls and an external load at 263.67°, where the branch and bound once closed
/// a node whose relaxation had not converged to feasibility, pruning the optimum
/// (0.49568 certified against the enumeration's feasible 0.49917 unit).
#[test]
fn sec_2_12_1_regression_four_pole_current_law_unconverged_relaxation() {
    use ambkit_magnetics::CurrentSelection;
    use ambkit_magnetics::capacity::CapacityMethod;
    use rand::{Rng, SeedableRng};
    let seed = 904344;
    let (net, _) = random_stator(4, seed);
    let mut opts = CapacityOptions::new(CapacityMode::CurrentLaw, BSAT);
    opts.external_load = [-0.16300024817585532 * unit(), -0.20452163520197827 * unit()];
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed ^ 0x5eed);
    let rows: Vec<Vec<f64>> = (0..4)
        .map(|_| (0..3).map(|_| rng.random_range(-1.0..1.0)).collect())
        .collect();
    let sel = CurrentSelection::from_rows(&rows, &["a", "b", "c"]).unwrap();
    let default = CapacityProblem::new(&net, Some(&sel), &opts).unwrap();
    opts.method = CapacityMethod::Enumeration;
    let reference = CapacityProblem::new(&net, Some(&sel), &opts).unwrap();
    let theta = 263.6675494044802_f64.to_radians();
    let a = default.direction(theta).unwrap();
    let r = reference.direction(theta).unwrap();
    assert_feasible(&a, theta).unwrap();
    assert_feasible(&r, theta).unwrap();
    assert!(
        (a.capacity - r.capacity).abs() <= 1e-6 * unit(),
        "default {} ({:?}) vs enumeration {}",
        a.capacity / unit(),
        a.certificate,
        r.capacity / unit()
    );
    assert!((a.capacity / unit() - 0.49917478312).abs() <= 1e-9);
}

/// A work limit bounds the whole computation: a limit below the setup's estimate refuses
/// the problem before the setup, one below the first directions' needs stops the polar
/// curve with the estimate, and one above it changes nothing.
#[test]
fn a_work_limit_refuses_or_stops_the_computation_with_its_estimate() {
    use ambkit_magnetics::MagneticsError;
    let net = stator(&symmetric(17, 0.0), 17);
    let with_limit = |limit: f64| {
        let mut options = CapacityOptions::new(CapacityMode::Limiting, BSAT);
        options.max_work = Some(limit);
        CapacityProblem::new(&net, None, &options).and_then(|p| p.polar(360))
    };
    for limit in [1e3, 1e6] {
        match with_limit(limit) {
            Err(MagneticsError::WorkLimit {
                estimate,
                limit: l,
                what,
            }) => {
                assert_eq!(l, limit);
                assert!(estimate > limit, "{what}: {estimate} <= {limit}");
                assert!(what.contains("load capacity"), "{what}");
            }
            other => panic!("limit {limit}: expected a work-limit error, got {other:?}"),
        }
    }
    let free = limiting(&net).polar(360).unwrap();
    let bounded = with_limit(1e12).unwrap();
    assert_eq!(bounded.min_capacity, free.min_capacity);
}
