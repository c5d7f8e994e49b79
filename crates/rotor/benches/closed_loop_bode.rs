//! Bode of one channel of a ~400-state AMB closed loop at 2000 log-spaced frequencies:
//! the peer-bench ROSS rotor (README section 4, N = 50, full finite-element model, 408
//! rotor states, stiffness-proportional shaft damping `1e-7 K`) on two magnetic bearings
//! at the shaft ends (amplifier/magnetics with a 2 kHz bandwidth and negative stiffness,
//! ideal sensors, PD controllers with roll-off): 416 states, stable. Channel `A1.x.f -> A1.x.w` (closed-loop compliance), 0.1 Hz to 10 kHz.
//! Peer figures for a 400-state, 4x4 system at 2000 frequencies
//! (results-baseline.jsonl, `freqresp/n=400`): python-control 13.7 s, with slycot
//! (TB05AD, Hessenberg) 0.86 s, eigen-decomposition and modal sum 0.094 s.
//! Timed: the SISO channel extraction and `ambkit_lti::freqresp::frequency_response`.
#![allow(clippy::unwrap_used, clippy::expect_used, reason = "benchmark")]
#![allow(missing_docs)]

mod common;

use ambkit_lti::freqresp::{FrequencyMethod, FrequencyOptions, frequency_response};
use criterion::{Criterion, criterion_group, criterion_main};

fn bode(c: &mut Criterion) {
    let (_, cl) = common::amb_closed_loop(50);
    assert!(cl.system.states() >= 400, "{} states", cl.system.states());
    assert!(cl.eigen_table().unwrap().stable);
    let omega: Vec<f64> = (0..2000)
        .map(|k| 2.0 * std::f64::consts::PI * 10f64.powf(-1.0 + 5.0 * k as f64 / 1999.0))
        .collect();
    let mut g = c.benchmark_group("closed_loop_bode");
    g.sample_size(10);
    for (name, method) in [
        ("hessenberg", FrequencyMethod::Hessenberg),
        ("auto", FrequencyMethod::Auto),
    ] {
        g.bench_function(
            format!("closed_loop_bode_400_states_2000_freqs/{name}"),
            |b| {
                b.iter(|| {
                    let ch = cl.channel("A1.x.f", "A1.x.w").unwrap();
                    frequency_response(
                        std::hint::black_box(&ch),
                        &omega,
                        &FrequencyOptions { method },
                    )
                    .unwrap()
                })
            },
        );
    }
    g.finish();
}

criterion_group!(benches, bode);
criterion_main!(benches);
