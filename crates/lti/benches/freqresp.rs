//! Workload `freqresp` of the peer benchmark: `H(w_k) = C (j w_k I - A)^-1 B` of
//! the n = 100 and n = 400 systems (4 inputs, 4 outputs, D = 0) at the 2000 points
//! of `logspace(-2, 2, 2000)` rad/s, each method separately, plus the eigenvalue
//! computation alone.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "common/mod.rs"]
mod common;

use std::hint::black_box;

use ambkit_lti::StateSpace;
use ambkit_lti::eigen::eigenvalues;
use ambkit_lti::freqresp::{FrequencyMethod, FrequencyOptions, frequency_response};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use faer::Mat;

fn freqresp(c: &mut Criterion) {
    let omega = common::freqresp_omega();
    let mut group = c.benchmark_group("freqresp");
    group.sample_size(10);
    for n in [100usize, 400] {
        let (a, b, cm) = common::freqresp_input(n);
        let sys = StateSpace::new(a, b, cm, Mat::zeros(4, 4)).expect("peer system is well formed");
        for (name, method) in [
            ("hessenberg", FrequencyMethod::Hessenberg),
            ("modal", FrequencyMethod::Modal),
            ("auto", FrequencyMethod::Auto),
        ] {
            let options = FrequencyOptions { method };
            group.bench_with_input(
                BenchmarkId::new(name, format!("n={n}")),
                &sys,
                |bch, sys| {
                    bch.iter(|| frequency_response(black_box(sys), black_box(&omega), &options))
                },
            );
        }
        group.bench_with_input(
            BenchmarkId::new("eigenvalues", format!("n={n}")),
            &sys,
            |bch, sys| bch.iter(|| eigenvalues(black_box(sys.a()))),
        );
    }
    group.finish();
}

criterion_group!(benches, freqresp);
criterion_main!(benches);
