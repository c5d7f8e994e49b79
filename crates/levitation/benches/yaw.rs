//! `ambkit lgmss yaw examples/lgmss/eight_coil.toml` with the torque column: the
//! eq.-60 equilibrium currents at 361 angles (1 degree) and the exact yaw torque
//! (the volume integral over the core as surface charges, 8 x 12 nodes) at those
//! currents and with the currents frozen at 0 deg, for the example array
//! (`Suspension::lgmss_example(0.10)`, the file's configuration).
//!
//! Measured on the 2-core reference machine (shared): before issue 11 (two volume
//! integrals of 480 nodes per angle with second-order jets of every coil) about
//! 109 s of CPU; see the report of issue 11 for the median after.
#![allow(clippy::unwrap_used, missing_docs, reason = "bench")]

use ambkit_levitation::{Suspension, YawOptions, yaw_sweep};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let s = Suspension::lgmss_example(0.10).unwrap();
    let options = YawOptions::default();
    let mut g = c.benchmark_group("yaw");
    g.sample_size(10);
    g.bench_function("sweep_361_angles_with_torque", |b| {
        b.iter(|| {
            let sweep = yaw_sweep(black_box(&s), &options).unwrap();
            black_box(sweep.largest_frozen_torque())
        })
    });
    g.bench_function("sweep_361_angles_no_torque", |b| {
        let no = YawOptions {
            volume: None,
            ..YawOptions::default()
        };
        b.iter(|| black_box(yaw_sweep(black_box(&s), &no).unwrap().points.len()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
