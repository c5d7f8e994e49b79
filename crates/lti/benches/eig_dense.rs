//! Workload `eig_dense` of the peer benchmark: the eigenvalues of
//! `stable_dense(n, 1000 + n)` for n = 200, 400, 800 (peer: `scipy.linalg.eigvals`,
//! LAPACK dgeev without vectors). Also times the decomposition with eigenvectors
//! used by the modal frequency response.
//!
//! Parallelism: faer is built without its `rayon` feature in this workspace, so
//! everything runs on one thread, like the peer's 1-thread case.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "common/mod.rs"]
mod common;

use std::hint::black_box;

use ambkit_lti::eigen::{eigen, eigenvalues};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

fn eig_dense(c: &mut Criterion) {
    let mut group = c.benchmark_group("eig_dense");
    for n in [200usize, 400, 800] {
        let a = common::eig_input(n);
        if n == 800 {
            group.sample_size(10);
        }
        group.bench_with_input(
            BenchmarkId::new("eigenvalues", format!("n={n}")),
            &a,
            |b, a| b.iter(|| eigenvalues(black_box(a))),
        );
        group.bench_with_input(
            BenchmarkId::new("eigen_vectors", format!("n={n}")),
            &a,
            |b, a| b.iter(|| eigen(black_box(a))),
        );
    }
    group.finish();
}

criterion_group!(benches, eig_dense);
criterion_main!(benches);
