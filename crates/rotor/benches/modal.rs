//! Modal analysis of the peer-bench ROSS rotor (README section 4) at 1000 rad/s,
//! 8 modes: N = 200 (ROSS `run_modal` 1.68 s baseline) and N = 50 (ROSS 73 ms).
//! Also a 100-speed Campbell diagram for N = 50 (ROSS 50 speeds: 4.58 s).
//! Timed: assembly of M, K, C, G plus the shift-invert eigen solve and mode post-processing.
#![allow(clippy::unwrap_used, clippy::expect_used, reason = "benchmark")]
#![allow(missing_docs)]

use ambkit_rotor::{
    CampbellOptions, DampedModeOptions, DiskElement, Material, NodeId, Rotor, ShaftElement,
    Support, campbell, damped_modes,
};
use criterion::{Criterion, criterion_group, criterion_main};

fn benchmark_rotor(n: usize) -> Rotor {
    let steel = Material::steel();
    let le = 1.5 / n as f64;
    let disk = |node| DiskElement::from_geometry(NodeId(node), &steel, 0.07, 0.05, 0.28);
    Rotor::builder()
        .shaft((0..n).map(|_| ShaftElement::new(le, 0.0, 0.05, steel)))
        .disk(disk(3 * n / 10))
        .disk(disk(7 * n / 10))
        .support(Support::isotropic(NodeId(0), 1e7, 1e3))
        .support(Support::isotropic(NodeId(n), 1e7, 1e3))
        .build()
        .unwrap()
}

fn modal(c: &mut Criterion) {
    for n in [50, 200] {
        let rotor = benchmark_rotor(n);
        let opts = DampedModeOptions::default();
        c.bench_function(&format!("modal/N={n}/speed=1000"), |b| {
            b.iter(|| damped_modes(std::hint::black_box(&rotor), 1000.0, &opts).unwrap())
        });
    }
}

/// 100-speed Campbell diagram, 0..2000 rad/s, 8 tracked modes, N = 50 (ROSS
/// `run_campbell` with 50 speeds: 4.58 s baseline).
fn campbell_bench(c: &mut Criterion) {
    let rotor = benchmark_rotor(50);
    let speeds: Vec<f64> = (0..100).map(|i| 2000.0 * i as f64 / 99.0).collect();
    let opts = CampbellOptions::default();
    let mut g = c.benchmark_group("campbell");
    g.sample_size(10);
    g.bench_function("N=50/speeds=100", |b| {
        b.iter(|| campbell(std::hint::black_box(&rotor), &speeds, &opts).unwrap())
    });
    g.finish();
}

criterion_group!(benches, modal, campbell_bench);
criterion_main!(benches);
