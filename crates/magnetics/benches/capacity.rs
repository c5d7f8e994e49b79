//! Polar load capacity (spec 2.12): 360 directions of a 16-pole stator with its
//! current selection law (bias fixed: two free flux directions, pruned face
//! enumeration), 360 directions of the limiting capacity of every symmetric stator of
//! 3 to 20 poles with free coils (the separable dual is tight for 4m poles; branch and
//! bound closes the gap for the others) and of every even one with horseshoe-paired
//! coils, and 36 directions of the eight-pole limiting capacity (the
//! exhaustive enumeration of its 6305 faces is the reference,
//! `CapacityMethod::Enumeration`). Every run is certified (`unproven == 0`).
#![allow(missing_docs, clippy::unwrap_used, reason = "benchmark")]

use ambkit_magnetics::capacity::{CapacityMode, CapacityOptions, CapacityProblem, horseshoe_pairs};
use ambkit_magnetics::{AirGap, CurrentSelection, MagneticNetwork};
use criterion::{Criterion, criterion_group, criterion_main};

fn stator(n: usize) -> (MagneticNetwork, Vec<f64>) {
    let mut net = MagneticNetwork::new();
    let rotor = net.add_node("rotor");
    let st = net.add_node("stator");
    let angles: Vec<f64> = (0..n)
        .map(|k| 2.0 * std::f64::consts::PI * k as f64 / n as f64)
        .collect();
    for (k, &t) in angles.iter().enumerate() {
        let gap = AirGap {
            area: 1e-4,
            length: 5e-4,
            normal: [t.cos(), t.sin(), 0.0],
            lever: [0.0; 3],
        };
        let b = net.add_air_gap(format!("g{k}"), st, rotor, gap).unwrap();
        net.add_coil(format!("c{k}"), 100.0, &[(b, 1.0)]).unwrap();
    }
    (net, angles)
}

fn bench(c: &mut Criterion) {
    let (net16, a16) = stator(16);
    let sel = CurrentSelection::heteropolar(&a16).unwrap();
    let mut opts = CapacityOptions::new(CapacityMode::CurrentLaw, 1.2);
    opts.fixed_controls.push((2, 1.0));
    let mut g = c.benchmark_group("capacity");
    g.sample_size(10);
    g.bench_function("polar_360_16_pole_current_law", |b| {
        b.iter(|| {
            CapacityProblem::new(&net16, Some(&sel), &opts)
                .unwrap()
                .polar(360)
                .unwrap()
        })
    });
    let lim = CapacityOptions::new(CapacityMode::Limiting, 1.2);
    for n in 3usize..=20 {
        let (net, _) = stator(n);
        let certified = CapacityProblem::new(&net, None, &lim)
            .unwrap()
            .polar(360)
            .unwrap();
        assert_eq!(certified.unproven, 0, "{n} poles");
        g.bench_function(format!("polar_360_{n}_pole_limiting"), |b| {
            b.iter(|| {
                CapacityProblem::new(&net, None, &lim)
                    .unwrap()
                    .polar(360)
                    .unwrap()
            })
        });
    }
    for n in (4usize..=20).step_by(2) {
        let (net, _) = stator(n);
        let mut hs = lim.clone();
        hs.coil_coupling = Some(horseshoe_pairs(n).unwrap());
        let certified = CapacityProblem::new(&net, None, &hs)
            .unwrap()
            .polar(360)
            .unwrap();
        assert_eq!(certified.unproven, 0, "{n} legs, horseshoe");
        g.bench_function(format!("polar_360_{n}_leg_horseshoe"), |b| {
            b.iter(|| {
                CapacityProblem::new(&net, None, &hs)
                    .unwrap()
                    .polar(360)
                    .unwrap()
            })
        });
    }
    let (net8, _) = stator(8);
    g.bench_function("polar_36_8_pole_limiting", |b| {
        b.iter(|| {
            CapacityProblem::new(&net8, None, &lim)
                .unwrap()
                .polar(36)
                .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
