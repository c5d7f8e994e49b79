//! Peer workload 6 `coil_field` (see shared/peer-bench/README.md):
//! one loop (100 A, diameter 0.1 m) at 1e5 and 1e6 points, the ring of 8
//! rotated loops at 1e4 points, and the full expansion of the eight-coil LGMSS
//! array at one point. Inputs regenerated bit-for-bit with SplitMix64.
//! The peers run on one thread: compare with `RAYON_NUM_THREADS=1`.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    missing_docs,
    reason = "bench"
)]

use ambkit_levitation::{CircularLoop, Coil, CoilArray, Pose, Winding};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// `scale * sym(seed, 3 n)` as n points.
fn points(seed: u64, n: usize, scale: f64) -> Vec<[f64; 3]> {
    let mut state = seed;
    let mut sym = || {
        let u = (splitmix64(&mut state) >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        scale * (2.0 * u - 1.0)
    };
    (0..n).map(|_| [sym(), sym(), sym()]).collect()
}

fn bench(c: &mut Criterion) {
    // check value of the README
    let mut s = 1_234_567u64;
    assert_eq!(splitmix64(&mut s), 6_457_827_717_110_365_317);

    let lp = CircularLoop::new(0.05).unwrap();
    let mut g = c.benchmark_group("coil_field");
    g.sample_size(20);
    for (name, seed, n) in [
        ("single/points=1e5", 6001, 100_000),
        ("single/points=1e6", 6002, 1_000_000),
    ] {
        let p = points(seed, n, 0.1);
        let mut out = vec![[0.0; 3]; n];
        g.bench_function(name, |b| {
            b.iter(|| {
                lp.field_at_points(black_box(&p), 100.0, &mut out).unwrap();
                black_box(out[0]);
            })
        });
    }
    let coils: Vec<Coil> = (0..8)
        .map(|k| {
            let t = (45.0 * k as f64).to_radians();
            let pose = Pose::from_axis(
                [0.06 * t.cos(), 0.06 * t.sin(), 0.0],
                [t.cos(), t.sin(), 0.0],
            )
            .unwrap();
            Coil::new(
                format!("loop {k}"),
                Winding::Filament { radius: 0.02 },
                1,
                1e3,
                pose,
            )
            .unwrap()
        })
        .collect();
    let ring = CoilArray::new(coils).unwrap();
    let currents: Vec<f64> = (0..8)
        .map(|k| if k % 2 == 0 { 100.0 } else { -100.0 })
        .collect();
    let p8 = points(6003, 10_000, 0.04);
    let mut out8 = vec![[0.0; 3]; p8.len()];
    g.bench_function("ring8/points=1e4", |b| {
        b.iter(|| {
            ring.field_at_points(black_box(&p8), &currents, &mut out8)
                .unwrap();
            black_box(out8[0]);
        })
    });
    let lgmss = CoilArray::lgmss_eight_coil(0.1).unwrap();
    g.bench_function("lgmss8/expansion_per_ampere/point=1", |b| {
        b.iter(|| {
            black_box(
                lgmss
                    .expansion_per_ampere(black_box([0.001, -0.002, 0.0005]))
                    .unwrap(),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
