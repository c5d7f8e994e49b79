//! Modal analysis of the peer-bench ROSS rotor (README section 4) at 1000 rad/s,
//! 8 modes: N = 200 (ROSS `run_modal` 1.68 s baseline) and N = 50 (ROSS 73 ms).
//! Timed: assembly of M, K, C, G plus the shift-invert eigen solve and mode post-processing.
#![allow(clippy::unwrap_used, clippy::expect_used, reason = "benchmark")]
#![allow(missing_docs)]

use ambkit_rotor::{
    DampedModeOptions, DiskElement, Material, NodeId, Rotor, ShaftElement, Support, damped_modes,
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

criterion_group!(benches, modal);
criterion_main!(benches);
