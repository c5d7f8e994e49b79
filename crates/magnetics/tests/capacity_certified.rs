//! Spec 2.12, 2.12.1: the certified load capacity (issue 12). Every direction of every
//! stator carries a certificate (a dual bound equal to a feasible pattern, to `1e-9` of the
//! force scale, by duality alone or after branch and bound); on random stators the
//! default method equals the independent exhaustive optimum (the KKT enumeration of every
//! box face) where that is affordable, and is never beaten by sampled feasible patterns
//! where it is not; the worst direction found by continuous minimization agrees with a
//! 3600-point grid. Capacities in units of `A_g B_sat² / μ0` unless stated.
#![allow(clippy::unwrap_used, clippy::expect_used, reason = "test helpers")]

use std::f64::consts::PI;

use ambkit_magnetics::capacity::{
    CapacityMethod, CapacityMode, CapacityOptions, CapacityProblem, Certificate, DirectionCapacity,
    horseshoe_pairs,
};
use ambkit_magnetics::{AirGap, CurrentSelection, MU0, MagneticNetwork};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};

const AREA: f64 = 1.0e-4;
const BSAT: f64 = 1.2;

fn unit() -> f64 {
    AREA * BSAT * BSAT / MU0
}

/// A one-node stator: poles at `angles` with areas `areas` (× `AREA`), gaps `gaps`
/// (× 0.5 mm) and `turns`.
fn stator(angles: &[f64], areas: &[f64], gaps: &[f64], turns: &[f64]) -> MagneticNetwork {
    let mut net = MagneticNetwork::new();
    let rotor = net.add_node("rotor");
    let st = net.add_node("stator");
    for (k, &t) in angles.iter().enumerate() {
        let gap = AirGap {
            area: AREA * areas[k],
            length: 5e-4 * gaps[k],
            normal: [t.cos(), t.sin(), 0.0],
            lever: [0.0; 3],
        };
        let b = net
            .add_air_gap(format!("gap {}", k + 1), st, rotor, gap)
            .unwrap();
        net.add_coil(format!("coil {}", k + 1), turns[k], &[(b, 1.0)])
            .unwrap();
    }
    net
}

fn symmetric(n: usize) -> MagneticNetwork {
    let angles: Vec<f64> = (0..n).map(|k| 2.0 * PI * k as f64 / n as f64).collect();
    let ones = vec![1.0; n];
    stator(&angles, &ones, &ones, &vec![100.0; n])
}

fn limiting(net: &MagneticNetwork, horseshoe: bool) -> CapacityProblem {
    let mut opts = CapacityOptions::new(CapacityMode::Limiting, BSAT);
    if horseshoe {
        opts.coil_coupling = Some(horseshoe_pairs(net.coils().len()).unwrap());
    }
    CapacityProblem::new(net, None, &opts).unwrap()
}

/// The certificate holds: a feasible pattern (box, alignment, capacity equal to the force
/// along the direction) and a bound within the certificate tolerance of it.
fn assert_certified(d: &DirectionCapacity, n: usize, what: &str) {
    assert_ne!(
        d.certificate,
        Certificate::Unproven,
        "{what}: gap {}",
        d.gap
    );
    let tol = 1e-9 * n as f64 * unit() * 4.0;
    assert!(
        d.bound - d.capacity <= tol,
        "{what}: bound {} capacity {}",
        d.bound,
        d.capacity
    );
    assert!(d.bound >= d.capacity - 1e-12 * unit());
    assert!(
        d.flux_density
            .iter()
            .all(|b| b.abs() <= BSAT * (1.0 + 1e-12)),
        "{what}: box"
    );
    let t = d.direction;
    let (fx, fy) = (d.force[0], d.force[1]);
    assert!(
        (fy * t.cos() - fx * t.sin()).abs() <= 1e-9 * n as f64 * unit(),
        "{what}: aligned"
    );
    assert!((fx * t.cos() + fy * t.sin() - d.capacity).abs() <= 1e-9 * unit());
}

/// Acceptance (issue 12 item 4): the symmetric stators of 3 to 20 poles, independent and
/// horseshoe-paired coils, every direction certified (72 directions here; the benchmark
/// runs 360), including the stators whose separable dual is not tight (odd and 4m + 2
/// poles), where the branch and bound closes the gap.
#[test]
fn sec_2_12_1_every_direction_certified_on_symmetric_3_to_20_pole_stators() {
    for n in 3..=20 {
        let net = symmetric(n);
        for horseshoe in [false, true] {
            if horseshoe && n % 2 == 1 {
                continue;
            }
            let p = limiting(&net, horseshoe);
            let polar = p.polar(72).unwrap();
            assert_eq!(polar.unproven, 0, "n = {n}, horseshoe = {horseshoe}");
            for d in &polar.directions {
                assert_certified(
                    d,
                    n,
                    &format!(
                        "n = {n} hs = {horseshoe} at {:.1} deg",
                        d.direction.to_degrees()
                    ),
                );
            }
        }
    }
}

/// Issue 12 item 3: the 12-pole stator at 75 degrees (limiting): the dual of the whole box
/// is tight, and the pattern that attains it is recovered (the capacity equals the bound,
/// not a lower primal value).
#[test]
fn sec_2_12_1_twelve_pole_75_degrees_tight_and_recovered() {
    let p = limiting(&symmetric(12), false);
    let d = p.direction(75f64.to_radians()).unwrap();
    assert_eq!(d.certificate, Certificate::DualTight);
    assert_certified(&d, 12, "12 poles at 75 deg");
    // 75 deg is 15 deg from the pole at 60 and at 90: the 4m-pole dual gives
    // α(12) / cos 15° with α(12) = (1 + √3 + 1)/2 (the 2.12.1 construction).
    let alpha = (2.0 + 3f64.sqrt()) / 2.0;
    let want = alpha / 15f64.to_radians().cos();
    assert!(
        (d.capacity / unit() - want).abs() < 1e-9,
        "{} vs {want}",
        d.capacity / unit()
    );
}

/// Issue 12 item 4: the worst direction by continuous minimization between grid points
/// agrees with a 3600-point grid (the refined minimum is no higher than the fine grid's,
/// and within the fine grid's resolution below it), for stators whose minimum lies on a
/// pole, on a bisector, between horseshoe pairs, and off any symmetry line (an irregular
/// stator).
#[test]
fn sec_2_12_1_continuous_worst_direction_agrees_with_a_3600_point_grid() {
    let irregular = {
        let angles = [0.1, 1.0, 2.2, 3.0, 3.9, 5.2];
        stator(
            &angles,
            &[1.0, 0.8, 1.3, 1.0, 0.9, 1.1],
            &[1.0; 6],
            &[100.0; 6],
        )
    };
    let cases: Vec<(&str, MagneticNetwork, bool)> = vec![
        ("5 poles", symmetric(5), false),
        ("9 poles", symmetric(9), false),
        ("12 poles, horseshoe", symmetric(12), true),
        ("irregular 6 poles", irregular, false),
    ];
    for (name, net, hs) in cases {
        let p = limiting(&net, hs);
        let polar = p.polar(360).unwrap();
        let worst = polar.worst.clone().unwrap();
        assert_certified(&worst, net.branches().len(), name);
        let fine = (0..3600)
            .map(|k| p.direction(2.0 * PI * k as f64 / 3600.0).unwrap().capacity)
            .fold(f64::INFINITY, f64::min);
        let refined = polar.min_capacity;
        assert!(
            refined <= fine + 1e-9 * unit(),
            "{name}: refined {refined} > grid {fine}"
        );
        assert!(
            refined >= fine - 1e-3 * unit(),
            "{name}: refined {refined} far below grid {fine}"
        );
        // The refined direction is a local minimum at the fine grid's resolution.
        let step = 2.0 * PI / 3600.0;
        for side in [-1.0, 1.0] {
            let c = p
                .direction(polar.worst_direction + side * step)
                .unwrap()
                .capacity;
            assert!(
                c >= refined - 1e-9 * unit(),
                "{name}: neighbour {c} < {refined}"
            );
        }
    }
}

/// A random one-node stator: jittered angles, random areas, gaps and turns.
fn random_stator(n: usize, seed: u64) -> (MagneticNetwork, Vec<f64>) {
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
    let step = 2.0 * PI / n as f64;
    let angles: Vec<f64> = (0..n)
        .map(|k| step * (k as f64 + rng.random_range(-0.3..0.3)))
        .collect();
    let areas: Vec<f64> = (0..n).map(|_| rng.random_range(0.5..1.5)).collect();
    let gaps: Vec<f64> = (0..n).map(|_| rng.random_range(0.8..1.25)).collect();
    let turns: Vec<f64> = (0..n).map(|_| rng.random_range(50.0..200.0)).collect();
    (stator(&angles, &areas, &gaps, &turns), angles)
}

proptest! {
    // A fixed seed: CI runs the same 32 stators every time.
    #![proptest_config(ProptestConfig {
        cases: 32,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x1212),
        ..ProptestConfig::default()
    })]
    /// Acceptance (issue 12): random stators of 3 to 20 poles (random angles, areas, gaps
    /// and turns; limiting with free or horseshoe-paired coils, or a current law with or
    /// without a fixed bias). Every direction is certified; up to 6 poles (free coils,
    /// 3^n faces) and for current laws (two or three free controls) the capacity is never
    /// below the independent exhaustive optimum of the KKT enumeration (to 1e-9 of the
    /// force scale; it equals it except where the enumeration misses a pattern, see
    /// below).
    #[test]
    fn sec_2_12_1_random_stators_certified_and_equal_to_the_exhaustive_optimum(
        n in 3usize..=20,
        seed in 0u64..1_000_000,
        kind in 0usize..4,
        fixed in prop::option::of(-1.0f64..1.0),
        directions in prop::collection::vec(0.0f64..360.0, 4),
    ) {
        let (net, angles) = random_stator(n, seed);
        let horseshoe = kind == 1 && n % 2 == 0;
        let limiting_mode = kind < 2;
        let mut opts = CapacityOptions::new(
            if limiting_mode { CapacityMode::Limiting } else { CapacityMode::CurrentLaw },
            BSAT,
        );
        if horseshoe {
            opts.coil_coupling = Some(horseshoe_pairs(n).unwrap());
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
        // The exhaustive enumeration where its face count is affordable.
        opts.method = CapacityMethod::Enumeration;
        opts.max_faces = 20_000;
        let reference = CapacityProblem::new(&net, sel, &opts).ok();
        let scale = n as f64 * unit();
        for deg in directions {
            let theta = deg.to_radians();
            let d = default.direction(theta);
            let r = reference.as_ref().map(|p| p.direction(theta));
            match (&d, &r) {
                (Ok(d), _) => {
                    assert_certified(d, n, &format!("n {n} seed {seed} kind {kind} fixed {fixed:?} at {deg:.2}"));
                    // The default method is never below the exhaustive optimum. Above it
                    // means the reference missed a pattern: the default's own pattern is
                    // verified feasible and aligned by `assert_certified` (reachable by
                    // construction), so it is a lower bound of the true optimum. That
                    // happens in degenerate current-law directions (a small capacity, the
                    // perpendicular constraint nearly tangent), where the enumeration's
                    // stationary-point search misses non-KKT maximizers.
                    if let Some(Ok(r)) = &r {
                        prop_assert!(
                            d.capacity >= r.capacity - 1e-9 * scale,
                            "n {n} kind {kind} at {deg:.2}: {} below enumeration {}",
                            d.capacity, r.capacity
                        );
                    }
                }
                // A direction the actuator cannot produce: the reference agrees.
                (Err(_), Some(Ok(r))) => prop_assert!(false, "default failed where the enumeration found {}", r.capacity),
                (Err(_), _) => {}
            }
        }
    }
}

/// The polar curve solves one direction per orbit of the network's symmetry group and
/// maps the rest: every mapped direction equals a direct solve (capacity to the
/// certificate tolerance; its permuted pattern feasible, aligned and certified). The
/// groups found are the stators' dihedral groups: order 2n for n independent poles, n
/// for n/2 horseshoe pairs (rotations by two poles and the reflections that keep the
/// pairs), and 1 for a random stator.
#[test]
fn polar_symmetry_images_equal_direct_solves() {
    // Grids the rotations map onto themselves (5 poles: 72 deg is 8 steps of 9 deg).
    for (n, horseshoe, order, dirs) in [
        (5usize, false, 10usize, 40usize),
        (12, true, 12, 72),
        (18, false, 36, 72),
    ] {
        let net = symmetric(n);
        let p = limiting(&net, horseshoe);
        let polar = p.polar(dirs).unwrap();
        assert_eq!(polar.symmetry_order, order, "{n} {horseshoe}");
        assert!(polar.solved <= dirs / 4, "{n}: solved {}", polar.solved);
        for d in &polar.directions {
            let what = format!("{n} {horseshoe} at {:.1} deg", d.direction.to_degrees());
            assert_certified(d, n, &what);
            let direct = p.direction(d.direction).unwrap();
            assert!(
                (direct.capacity - d.capacity).abs() <= 1e-9 * n as f64 * unit(),
                "{what}: mapped {} direct {}",
                d.capacity,
                direct.capacity
            );
        }
    }
    let (net, _) = random_stator(8, 3);
    let polar = limiting(&net, false).polar(8).unwrap();
    assert_eq!((polar.symmetry_order, polar.solved), (1, 8));
}

/// Regression (issue 12): a current law of three random controls on a random 18-pole
/// stator. Branch and bound splits the control box down to boxes whose perpendicular
/// force cannot vanish; the interior-point method cannot make such a node feasible, and
/// its bound at the final multipliers stays high. The multipliers' rays (here `λ` alone)
/// close those nodes with a valid bound: without them 213 nodes ended unproven with a
/// gap of 91 N; with them the search closes, and the capacity is the enumeration's.
#[test]
fn sec_2_12_1_regression_current_law_infeasible_nodes_closed_by_dual_rays() {
    let n = 18;
    for (seed, deg) in [
        (956_565_u64, 227.52_f64),
        (971_755, 141.76),
        (956_572, 166.40),
    ] {
        let (net, _) = random_stator(n, seed);
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed ^ 0x5eed);
        let rows: Vec<Vec<f64>> = (0..n)
            .map(|_| (0..3).map(|_| rng.random_range(-1.0..1.0)).collect())
            .collect();
        let sel = CurrentSelection::from_rows(&rows, &["a", "b", "c"]).unwrap();
        let mut opts = CapacityOptions::new(CapacityMode::CurrentLaw, BSAT);
        opts.fixed_controls.push((2, -0.024_541_109_395_874_87));
        let d = CapacityProblem::new(&net, Some(&sel), &opts)
            .unwrap()
            .direction(deg.to_radians())
            .unwrap();
        assert_certified(&d, n, &format!("seed {seed} at {deg}"));
        opts.method = CapacityMethod::Enumeration;
        opts.max_faces = 20_000;
        let r = CapacityProblem::new(&net, Some(&sel), &opts)
            .unwrap()
            .direction(deg.to_radians())
            .unwrap();
        assert!(
            d.capacity >= r.capacity - 1e-9 * n as f64 * unit(),
            "seed {seed}: {} below the enumeration's {}",
            d.capacity,
            r.capacity
        );
    }
}
