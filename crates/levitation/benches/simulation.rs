//! Speed of the nonlinear 6-DOF simulation as a multiple of real time
//! (simulated seconds per wall-clock second) for both force models, on the
//! example configuration with the example LQR design: the digital
//! controller on the release and yaw360 scenarios, and the continuous law
//! with every integrator on the release from 5 mm.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::print_stdout,
    missing_docs,
    reason = "bench: reports the multiple of real time on stdout"
)]

use std::hint::black_box;
use std::time::Instant;

use ambkit_levitation::simulate::integrator::Integrator;
use ambkit_levitation::{
    ControlMode, CurrentWeighting, LinearModel, LqrWeights, Scenario, ScenarioKind,
    SimulationOptions, Simulator, Suspension, design_lqr,
};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let system = Suspension::lgmss_example(0.10).unwrap();
    let weights = LqrWeights::bryson(30.0);
    // The fastest closed-loop pole bounds every explicit step.
    let lin = LinearModel::new(&system, 0.0, &CurrentWeighting::MinimumNorm).unwrap();
    let design = design_lqr(&lin, &weights).unwrap();
    let fastest = design
        .closed_loop
        .iter()
        .map(|c| c.0.hypot(c.1))
        .fold(0.0, f64::max);
    println!(
        "simulation: fastest closed-loop pole {fastest:.4e} 1/s; explicit stability limits the step to about 3.3/|lambda| = {:.3e} s (Dormand-Prince)",
        3.3 / fastest
    );
    let mut rk4 = SimulationOptions::new(weights.clone());
    rk4.integrator = Integrator::Rk4 { step: 1e-5 };
    let rosenbrock = |mut o: SimulationOptions| {
        o.integrator = Integrator::Rosenbrock { step: 1e-3 };
        o.sample_interval = 1e-2;
        o
    };
    let cases = [
        ("expansion", SimulationOptions::new(weights.clone()), 0.05),
        ("expansion-rk4-1e-5", rk4, 0.05),
        (
            "expansion-rosenbrock-1e-3",
            rosenbrock(SimulationOptions::new(weights.clone())),
            1.0,
        ),
        ("volume", SimulationOptions::volume(weights.clone()), 0.002),
        (
            "volume-rosenbrock-1e-3",
            rosenbrock(SimulationOptions::volume(weights)),
            0.2,
        ),
    ];
    let mut g = c.benchmark_group("simulation");
    g.sample_size(10);
    for (name, options, duration) in cases {
        let sim = Simulator::new(&system, &options).unwrap();
        let scenario = Scenario::release([0.005; 3], duration);
        // The multiple of real time, from one timed run.
        let t = Instant::now();
        let r = sim.run(&scenario, &mut |_| {}).unwrap();
        let wall = t.elapsed().as_secs_f64();
        println!(
            "simulation/{name}: {duration} s simulated in {wall:.4} s = {:.3}x real time ({} steps, {} evaluations, {:.3} us per evaluation)",
            duration / wall,
            r.stats.steps,
            r.stats.evaluations,
            1e6 * wall / r.stats.evaluations as f64
        );
        g.bench_function(format!("{name}/release/duration={duration}s"), |b| {
            b.iter(|| black_box(sim.run(black_box(&scenario), &mut |_| {}).unwrap()))
        });
    }
    g.finish();
}

/// The digital controller (1 ms, discrete LQR, currents held, RK4 at 1 ms;
/// and at 2 ms) on the release (1 s) and full yaw360 (10 s) scenarios,
/// output every 10 ms; the gain table is designed by the first (untimed)
/// run and reused.
fn bench_digital(c: &mut Criterion) {
    let system = Suspension::lgmss_example(0.10).unwrap();
    let weights = LqrWeights::bryson(30.0);
    let digital = |mut o: SimulationOptions| {
        o.control = SimulationOptions::digital(weights.clone()).control;
        o.sample_interval = 1e-2;
        o
    };
    let slower = |mut o: SimulationOptions| {
        o.control = ControlMode::DigitalLqr {
            sample_time: 2e-3,
            substeps: 1,
        };
        o
    };
    let (m, g) = (system.core().mass(), system.gravity());
    let cases = [
        (
            "simulation_digital_release_1s",
            "expansion",
            digital(SimulationOptions::new(weights.clone())),
            ScenarioKind::Release.scenario(1.0, m, g),
        ),
        (
            "simulation_digital_yaw360",
            "expansion",
            digital(SimulationOptions::new(weights.clone())),
            ScenarioKind::Yaw360.scenario(10.0, m, g),
        ),
        (
            "simulation_digital_release_1s",
            "expansion-2ms",
            slower(digital(SimulationOptions::new(weights.clone()))),
            ScenarioKind::Release.scenario(1.0, m, g),
        ),
        (
            "simulation_digital_yaw360",
            "expansion-2ms",
            slower(digital(SimulationOptions::new(weights.clone()))),
            ScenarioKind::Yaw360.scenario(10.0, m, g),
        ),
        // The volume model is far slower: shorter runs (the release's first
        // 0.2 s, a yaw360 turned in 0.8 s).
        (
            "simulation_digital_release_1s",
            "volume/duration=0.2s",
            digital(SimulationOptions::volume(weights.clone())),
            ScenarioKind::Release.scenario(0.2, m, g),
        ),
        (
            "simulation_digital_yaw360",
            "volume/duration=1s",
            digital(SimulationOptions::volume(weights.clone())),
            ScenarioKind::Yaw360.scenario(1.0, m, g),
        ),
    ];
    for (group, model, options, scenario) in cases {
        let sim = Simulator::new(&system, &options).unwrap();
        let duration = scenario.duration;
        let t = Instant::now();
        let first = sim.run(&scenario, &mut |_| {}).unwrap();
        let setup = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let r = sim.run(&scenario, &mut |_| {}).unwrap();
        let wall = t.elapsed().as_secs_f64();
        println!(
            "{group}/{model}: {duration} s simulated in {wall:.5} s = {:.0}x real time ({} RK4 steps, {:.3} us per step; first run with the gain-table design {setup:.4} s; settled {}, max position error {:.3e} m)",
            duration / wall,
            r.stats.steps,
            1e6 * wall / r.stats.steps as f64,
            first.metrics.settled,
            r.metrics.max_position_error
        );
        let mut gr = c.benchmark_group(group);
        gr.sample_size(10);
        if model.starts_with("volume") {
            gr.measurement_time(std::time::Duration::from_secs(1));
        }
        gr.bench_function(model, |b| {
            b.iter(|| black_box(sim.run(black_box(&scenario), &mut |_| {}).unwrap()))
        });
        gr.finish();
    }
}

criterion_group!(benches, bench_digital, bench);
criterion_main!(benches);
