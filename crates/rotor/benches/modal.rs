//! Modal analysis of the peer-bench ROSS rotor (README section 4) at 1000 rad/s,
//! 8 modes: N = 200 (ROSS `run_modal` 1.68 s baseline) and N = 50 (ROSS 73 ms).
//! Also Campbell diagrams: 50 speeds for N = 20 and 50 (ROSS: 1.5 s and 4.58 s), and
//! 100 speeds for N = 50.
//! Timed: assembly of M, K, C, G plus the shift-invert eigen solve and mode post-processing.
#![allow(clippy::unwrap_used, clippy::expect_used, reason = "benchmark")]
#![allow(missing_docs)]

mod common;

use ambkit_rotor::{CampbellOptions, DampedModeOptions, campbell, damped_modes};
use common::benchmark_rotor;
use criterion::{Criterion, criterion_group, criterion_main};

fn modal(c: &mut Criterion) {
    for n in [50, 200] {
        let rotor = benchmark_rotor(n);
        let opts = DampedModeOptions::default();
        c.bench_function(&format!("modal/N={n}/speed=1000"), |b| {
            b.iter(|| damped_modes(std::hint::black_box(&rotor), 1000.0, &opts).unwrap())
        });
    }
}

/// Campbell diagrams, 0..2000 rad/s, 8 tracked modes: the peer-bench workload
/// `run_campbell(np.linspace(0, 2000, 50), frequencies=8)` for N = 20 and 50 (ROSS
/// baselines 1.5 s and 4.58 s), and 100 speeds for N = 50.
fn campbell_bench(c: &mut Criterion) {
    let opts = CampbellOptions::default();
    let mut g = c.benchmark_group("campbell");
    g.sample_size(10);
    for (n, count) in [(20, 50), (50, 50), (50, 100)] {
        let rotor = benchmark_rotor(n);
        let speeds: Vec<f64> = (0..count)
            .map(|i| 2000.0 * i as f64 / (count - 1) as f64)
            .collect();
        g.bench_function(format!("N={n}/speeds={count}"), |b| {
            b.iter(|| campbell(std::hint::black_box(&rotor), &speeds, &opts).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, modal, campbell_bench);
criterion_main!(benches);
