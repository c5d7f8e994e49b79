//! Unbalance response of the peer-bench ROSS rotor (README section 4, N = 50): node 15,
//! 1e-4 kg m, phase 0, speeds `linspace(0, 2000, 1000)` rad/s, every DOF of every node
//! returned (as ROSS's `forced_resp`). Baselines on this machine
//! (results-baseline.jsonl): ROSS `run_unbalance_response` 20.75 s, one dense
//! `scipy.linalg.solve` per speed 3.76 s.
//! Timed: band assembly, one complex band LU and solve per speed (rayon over speeds),
//! and the result (magnitudes and phases) for 204 DOFs x 1000 speeds.
#![allow(clippy::unwrap_used, clippy::expect_used, reason = "benchmark")]
#![allow(missing_docs)]

mod common;

use ambkit_rotor::{
    ClosedLoopUnbalanceOptions, Direction, Probe, Unbalance, closed_loop_unbalance_response,
    unbalance_response,
};
use common::benchmark_rotor;
use criterion::{Criterion, criterion_group, criterion_main};

fn unbalance(c: &mut Criterion) {
    let rotor = benchmark_rotor(50);
    let speeds: Vec<f64> = (0..1000).map(|i| 2000.0 * i as f64 / 999.0).collect();
    let probes: Vec<Probe> = (0..rotor.node_count())
        .flat_map(|n| {
            [
                Direction::X,
                Direction::Y,
                Direction::Alpha,
                Direction::Beta,
            ]
            .map(|d| Probe::new(n, d))
        })
        .collect();
    let unb = [Unbalance::new(15, 1e-4, 0.0)];
    let mut g = c.benchmark_group("unbalance");
    g.sample_size(20);
    g.bench_function("unbalance_1000_speeds_n50", |b| {
        b.iter(|| unbalance_response(std::hint::black_box(&rotor), &unb, &speeds, &probes).unwrap())
    });
    g.finish();
}

/// The same rotor without supports on two magnetic bearings at the ends (as in the
/// `closed_loop_bode` bench: 416 states), gyroscopics at 1000 rad/s, the same
/// unbalance and speeds; outputs: x and y at node 15 and both bearing forces in x.
/// Timed: the stability check (eigenvalues), one Hessenberg reduction and the response
/// at 1000 speeds.
fn closed_loop_unbalance(c: &mut Criterion) {
    let (model, cl) = common::amb_closed_loop(50);
    let speeds: Vec<f64> = (0..1000).map(|i| 2000.0 * i as f64 / 999.0).collect();
    let unb = [Unbalance::new(15, 1e-4, 0.0)];
    let probes = Probe::translations(15);
    let signals = ["A1.x.force", "A2.x.force"];
    let opts = ClosedLoopUnbalanceOptions::default();
    let mut g = c.benchmark_group("unbalance");
    g.sample_size(10);
    g.bench_function("closed_loop_unbalance_1000_speeds_n50", |b| {
        b.iter(|| {
            closed_loop_unbalance_response(
                &model,
                std::hint::black_box(&cl),
                &unb,
                &speeds,
                &probes,
                &signals,
                &opts,
            )
            .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, unbalance, closed_loop_unbalance);
criterion_main!(benches);
