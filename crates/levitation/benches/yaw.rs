//! `ambkit lgmss yaw examples/lgmss/eight_coil.toml` with the torque column: the
//! eq.-60 equilibrium currents at 361 angles (1 degree) and the exact yaw torque
//! (the volume integral over the core as surface charges, 8 x 12 nodes) at those
//! currents and with the currents frozen at 0 deg, for the example array
//! (`Suspension::lgmss_example(0.10)`, the file's configuration).
//!
//! Before issue 11 each angle took two volume integrals of 480 nodes with the
//! second-order jets of every coil (`old_volume_pair_per_angle`, the old cost of
//! one angle: times 361 for the sweep, about 109 s of CPU as reported); now one
//! field value per coil and charge node serves both torque columns.
#![allow(clippy::unwrap_used, missing_docs, reason = "bench")]

use ambkit_levitation::{
    CorePose, Suspension, VolumeQuadrature, YawOptions, volume_wrench, yaw_sweep,
};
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
    let currents = yaw_sweep(
        &s,
        &YawOptions {
            volume: None,
            ..YawOptions::default()
        },
    )
    .unwrap()
    .points[0]
        .currents
        .clone();
    let pose = CorePose {
        position: [0.0; 3],
        angles: [0.0, 0.0, 0.3],
    };
    let q = VolumeQuadrature::default();
    g.bench_function("old_volume_pair_per_angle", |b| {
        b.iter(|| {
            let a = volume_wrench(s.array(), s.core(), &pose, black_box(&currents), &q).unwrap();
            let f = volume_wrench(s.array(), s.core(), &pose, black_box(&currents), &q).unwrap();
            black_box(a.torque[2] + f.torque[2])
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
