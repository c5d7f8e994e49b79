//! Benchmarks of the targets: linearizing a 16-pole stator with iron paths
//! (48 branches) at one pose (< 50 us), and a 101 x 101 nonlinear force map (< 0.2 s).
#![allow(clippy::unwrap_used, reason = "benchmark setup")]

use ambkit_magnetics::{
    AirGap, ForceComponent, IronPath, MagneticNetwork, Material, Pose, PreparedNetwork,
};
use criterion::{Criterion, criterion_group, criterion_main};
use faer::Mat;
use std::hint::black_box;

const G: f64 = 0.5e-3;

fn sixteen_pole() -> MagneticNetwork {
    let n = 16;
    let mut net = MagneticNetwork::new();
    let roots: Vec<_> = (0..n).map(|i| net.add_node(format!("root {i}"))).collect();
    let tips: Vec<_> = (0..n).map(|i| net.add_node(format!("tip {i}"))).collect();
    let rotor = net.add_node("rotor");
    let iron = |l: f64| IronPath {
        length: l,
        area: 2e-4,
        material: Material::linear(2000.0).unwrap(),
    };
    for i in 0..n {
        net.add_iron(
            format!("back {i}"),
            roots[i],
            roots[(i + 1) % n],
            iron(0.03),
        )
        .unwrap();
        let leg = net
            .add_iron(format!("leg {i}"), roots[i], tips[i], iron(0.02))
            .unwrap();
        let t = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
        net.add_air_gap(
            format!("gap {i}"),
            tips[i],
            rotor,
            AirGap {
                area: 2e-4,
                length: G,
                normal: [t.cos(), t.sin(), 0.0],
                lever: [0.0; 3],
            },
        )
        .unwrap();
        net.add_coil(format!("coil {i}"), 80.0, &[(leg, 1.0)])
            .unwrap();
    }
    net
}

fn bench(c: &mut Criterion) {
    let net = sixteen_pole();
    let p = PreparedNetwork::new(&net).unwrap();
    let n = 16;
    // Alternating bias plus x/y control columns.
    let sel = Mat::from_fn(n, 3, |i, j| {
        let t = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
        let s = if i % 2 == 0 { 1.0 } else { -1.0 };
        [s * t.cos(), s * t.sin(), s][j]
    });
    let comps = [ForceComponent::Fx, ForceComponent::Fy];
    c.bench_function("linearize 16-pole stator with iron (48 branches)", |b| {
        b.iter(|| {
            p.linearize(
                black_box(&Pose::xy(1e-5, -2e-5)),
                &sel,
                &[0.3, -0.2, 2.0],
                &comps,
                &comps,
            )
            .unwrap()
        })
    });
    let currents: Vec<f64> = (0..n)
        .map(|i| if i % 2 == 0 { 2.5 } else { -2.0 })
        .collect();
    let xs: Vec<f64> = (0..101)
        .map(|k| (k as f64 - 50.0) / 50.0 * 0.4 * G)
        .collect();
    let mut group = c.benchmark_group("force map");
    group.sample_size(10);
    group.bench_function("101 x 101 nonlinear force map, 16-pole stator", |b| {
        b.iter(|| {
            p.force_map(&Pose::CENTRED, black_box(&xs), &xs, &currents)
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
