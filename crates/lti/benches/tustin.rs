//! Workload `tustin` of the peer benchmark: the bilinear (Tustin) discretization of
//! the n = 400 frequency-response system at Ts = 0.01 s, and 100 000 steps of the
//! 20-state, 2-input, 2-output discrete system `ds_A, ds_B, ds_C` from rest.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "common/mod.rs"]
mod common;

use std::hint::black_box;

use ambkit_lti::discretize::{DiscretizationMethod, discretize};
use ambkit_lti::time_response::{SimulationOptions, simulate};
use ambkit_lti::{SignalNames, StateSpace, Timebase, numbered};
use criterion::{Criterion, criterion_group, criterion_main};
use faer::Mat;

fn tustin(c: &mut Criterion) {
    let mut group = c.benchmark_group("tustin");
    group.sample_size(20);
    let (a, b, cm) = common::freqresp_input(400);
    let sys = StateSpace::new(a, b, cm, Mat::zeros(4, 4)).unwrap();
    group.bench_function("c2d/n=400", |bch| {
        bch.iter(|| discretize(black_box(&sys), 0.01, DiscretizationMethod::BILINEAR))
    });

    // ds_A = sym(5000, 400) * 0.8 sqrt(3/20), ds_B = sym(5001, 40), ds_C = sym(5002, 40).
    let scale = 0.8 * (3.0_f64 / 20.0).sqrt();
    let a = Mat::from_fn(20, 20, |i, j| common::sym(5000, 400)[i * 20 + j] * scale);
    let b = common::sym_mat(5001, 20, 2);
    let cm = common::sym_mat(5002, 2, 20);
    let names = SignalNames {
        inputs: numbered("u", 2),
        outputs: numbered("y", 2),
        states: numbered("x", 20),
    };
    let dsys = StateSpace::with_names(
        a,
        b,
        cm,
        Mat::zeros(2, 2),
        names,
        Timebase::Discrete { sample_time: 1.0 },
    )
    .unwrap();
    // ds_U: row k is the input at step k, so input j is every other draw.
    let draws = common::sym(5003, 200_000);
    let u: Vec<Vec<f64>> = (0..2)
        .map(|j| (0..100_000).map(|k| draws[2 * k + j]).collect())
        .collect();
    group.bench_function("dsim/n=20", |bch| {
        bch.iter(|| {
            simulate(
                black_box(&dsys),
                black_box(&u),
                &SimulationOptions::default(),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, tustin);
criterion_main!(benches);
