//! The exact (volume-integrated) linear model of the eight-coil LGMSS example with the
//! default 8 x 5 x 12 quadrature, beside the paper's expansion model.
#![allow(clippy::unwrap_used, missing_docs, reason = "bench")]

use ambkit_levitation::{CurrentWeighting, ExactModel, LinearModel, Suspension, VolumeQuadrature};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let s = Suspension::lgmss_example(0.10).unwrap();
    let mut g = c.benchmark_group("lgmss_model");
    g.sample_size(10);
    g.bench_function("exact_8_coils_480_nodes", |b| {
        b.iter(|| {
            ExactModel::new(
                &s,
                0.0,
                &CurrentWeighting::MinimumNorm,
                &VolumeQuadrature::default(),
            )
            .unwrap()
        })
    });
    g.bench_function("paper_8_coils", |b| {
        b.iter(|| LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
