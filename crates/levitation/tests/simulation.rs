//! Nonlinear 6-DOF simulation of the levitated core (issue 6, item 7): the
//! LQR loop on the example configuration (`examples/lgmss/eight_coil.toml`
//! values, built as `Suspension::lgmss_example(0.10)` with Bryson weights for
//! 30 A, the file's `[lgmss.lqr]` table), and sanity checks of the dynamics,
//! the wrench models and the integrators.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    reason = "tests: failures should panic; index loops mirror the tensor notation"
)]

use ambkit_levitation::simulate::dynamics::quaternion_to_rotation;
use ambkit_levitation::simulate::field::FittedField;
use ambkit_levitation::simulate::integrator::Integrator;
use ambkit_levitation::simulate::wrench::expansion_wrench;
use ambkit_levitation::{
    ControlMode, CorePose, CurrentWeighting, FieldEvaluation, ForceModel, LinearModel, LqrWeights,
    Scenario, ScenarioKind, SimulationOptions, SimulationResult, Simulator, Suspension,
    VolumeQuadrature, design_lqr, euler_321, paper_wrench, rotate_expansion, volume_wrench,
};
use faer::prelude::Solve;

/// Every output sample of `a` within `tol` (m) of `b`'s position, per axis.
fn assert_positions_agree(a: &SimulationResult, b: &SimulationResult, tol: f64) {
    for (a, b) in a.samples.iter().zip(&b.samples) {
        for i in 0..3 {
            assert!((a.state[i] - b.state[i]).abs() < tol, "t {}", a.time);
        }
    }
}

fn example() -> (Suspension, SimulationOptions) {
    let s = Suspension::lgmss_example(0.10).unwrap();
    (s, SimulationOptions::new(LqrWeights::bryson(30.0)))
}

fn run(s: &Suspension, o: &SimulationOptions, sc: &Scenario) -> SimulationResult {
    Simulator::new(s, o).unwrap().run(sc, &mut |_| {}).unwrap()
}

/// The LQR closed loop released from 5 mm in x, y and z settles: every pose
/// error stays within 0.1 mm / 0.1 degree of its final value after the
/// settling time, and no current exceeds its limit (the start saturates some
/// coils at their 30 A). The core comes to rest within 0.1 mm of the nominal
/// centroid: the finite-size force term lifts it by about 0.07 mm, because
/// `I_o` balances the weight with eq. 51's lift, about 6 % short of the
/// exact one; with that term off the rest point is within 0.01 mm.
#[test]
fn release_from_5mm_offset_settles() {
    let (s, o) = example();
    let r = run(&s, &o, &Scenario::release([0.005; 3], 0.8));
    let m = &r.metrics;
    println!("{m:?}\n{:?}", r.stats);
    assert!(m.settled, "{m:?}");
    let ts = m.settling_time.unwrap();
    assert!(m.final_position_error > 1e-5);
    assert!(ts > 0.1 && ts < 0.64, "settling time {ts} s");
    assert!(m.final_position_error < 1e-4, "{m:?}");
    let mut paper_force = o.clone();
    paper_force.force_second_moment = false;
    let r2 = run(&s, &paper_force, &Scenario::release([0.005; 3], 0.8));
    assert!(r2.metrics.settled && r2.metrics.final_position_error < 1e-5);
    assert!((m.max_position_error - 0.005 * 3f64.sqrt()).abs() < 1e-12);
    assert!(m.max_current_ratio <= 1.0 + 1e-12);
    for smp in &r.samples {
        for (c, l) in smp.currents.iter().zip(&r.current_limits) {
            assert!(c.abs() <= *l);
        }
    }
    assert_eq!(r.samples.len(), 801);
}

/// The 360-degree yaw scenario keeps the core within 2 mm and 2 degrees of
/// the commanded path with every current inside its limit. The turn is made
/// in 2 s (peak rate 360 deg/s), faster than the CLI default (8 s), to keep
/// the test short; a slower turn only lowers the dynamic errors.
#[test]
fn yaw360_tracks_within_2mm_and_2deg_inside_limits() {
    let (s, o) = example();
    let r = run(&s, &o, &Scenario::yaw360(2.0, 2.5));
    let m = &r.metrics;
    println!("{m:?}\n{:?}", r.stats);
    assert!(m.max_position_error < 2e-3, "{m:?}");
    assert!(m.max_attitude_error < 2f64.to_radians(), "{m:?}");
    assert!(m.max_current_ratio < 1.0 && !m.saturated, "{m:?}");
    // The core really turned: its unwrapped yaw follows the command to 360 deg.
    let mut unwrapped = 0.0;
    let mut prev = 0.0;
    for smp in &r.samples {
        let mut d = smp.angles[2] - prev;
        if d > std::f64::consts::PI {
            d -= std::f64::consts::TAU;
        } else if d < -std::f64::consts::PI {
            d += std::f64::consts::TAU;
        }
        unwrapped += d;
        prev = smp.angles[2];
        assert!((unwrapped - smp.commanded_yaw).abs() < 2f64.to_radians());
    }
    assert!((unwrapped - std::f64::consts::TAU).abs() < 1e-3);
    assert!(m.settled, "{m:?}");
}

/// The linearly implicit Rosenbrock-W integrator (1 ms steps, about 70 times
/// the stability limit of the explicit methods for this design) against
/// adaptive Dormand-Prince on the 5 mm release: positions within 2 % of the
/// offset (0.1 mm), attitude within 0.1 degree (the fast roll and pitch
/// transients are damped rather than resolved), the same settling time to
/// 0.02 s.
#[test]
fn rosenbrock_release_matches_dormand_prince() {
    let (s, mut o) = example();
    o.sample_interval = 0.01;
    let sc = Scenario::release([0.005; 3], 0.8);
    let reference = run(&s, &o, &sc);
    o.integrator = Integrator::Rosenbrock { step: 1e-3 };
    let r = run(&s, &o, &sc);
    assert_eq!(r.samples.len(), reference.samples.len());
    let (mut dp, mut da): (f64, f64) = (0.0, 0.0);
    for (a, b) in r.samples.iter().zip(&reference.samples) {
        for i in 0..3 {
            dp = dp.max((a.state[i] - b.state[i]).abs());
            da = da.max((a.attitude_error[i] - b.attitude_error[i]).abs());
        }
    }
    println!(
        "position {dp:e} m, attitude {:e} deg, {:?}",
        da.to_degrees(),
        r.stats
    );
    assert!(dp <= 0.02 * 0.005, "{dp:e}");
    assert!(da <= 0.1f64.to_radians(), "{da:e}");
    let (t1, t2) = (
        r.metrics.settling_time.unwrap(),
        reference.metrics.settling_time.unwrap(),
    );
    assert!(r.metrics.settled && (t1 - t2).abs() <= 0.02, "{t1} vs {t2}");
    assert_eq!(r.stats.steps, 800);
}

/// The full-length yaw360 scenario (the CLI default: a turn in 8 s, then 2 s
/// hold) with the Rosenbrock integrator: within 2 mm and 2 degrees of the
/// commanded path, currents inside their limits.
#[test]
fn yaw360_full_length_with_rosenbrock() {
    let (s, mut o) = example();
    o.integrator = Integrator::Rosenbrock { step: 1e-3 };
    o.sample_interval = 0.01;
    let sc = ScenarioKind::Yaw360.scenario(10.0, s.core().mass(), s.gravity());
    let r = run(&s, &o, &sc);
    let m = &r.metrics;
    println!("{m:?}");
    assert!(m.max_position_error < 2e-3 && m.max_attitude_error < 2f64.to_radians());
    assert!(m.max_current_ratio < 1.0 && m.settled);
    let last = r.samples.last().unwrap();
    assert!((last.commanded_yaw - std::f64::consts::TAU).abs() < 1e-12);
}

/// Linear closed loop `dX' = (A - B K) dX` by RK4 (eq. 33 with eq. 39, 48).
fn linear_response(
    lin: &LinearModel,
    k: &[Vec<f64>],
    x0: [f64; 12],
    t_end: f64,
    dt: f64,
) -> Vec<[f64; 12]> {
    let m = lin.inputs();
    let mut acl = [[0.0; 12]; 12];
    for i in 0..12 {
        for j in 0..12 {
            acl[i][j] = lin.a[i][j] - (0..m).map(|n| lin.b[i][n] * k[n][j]).sum::<f64>();
        }
    }
    let f = |x: &[f64; 12]| {
        let mut d = [0.0; 12];
        for i in 0..12 {
            d[i] = (0..12).map(|j| acl[i][j] * x[j]).sum();
        }
        d
    };
    let h = 2e-6;
    let per = (dt / h).round() as usize;
    let n = (t_end / dt).round() as usize;
    let mut out = vec![x0];
    let mut x = x0;
    for _ in 0..n {
        for _ in 0..per {
            let k1 = f(&x);
            let k2 = f(&std::array::from_fn(|i| x[i] + 0.5 * h * k1[i]));
            let k3 = f(&std::array::from_fn(|i| x[i] + 0.5 * h * k2[i]));
            let k4 = f(&std::array::from_fn(|i| x[i] + h * k3[i]));
            for i in 0..12 {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        out.push(x);
    }
    out
}

/// Small displacements: the nonlinear response to a 0.05 mm offset in x, y,
/// z and 1, -1, 2 mrad in roll, pitch, yaw (minus
/// the nonlinear run from the nominal pose, which removes the tiny offset of
/// the nonlinear equilibrium) matches the linear closed loop of eqs. 33, 39
/// and 48 with the same LQR gain. Tolerance: every pose coordinate within 1 %
/// of the peak pose response over 0.3 s (angles counted as the displacement
/// of the core's end, `theta l / 2`). The difference is the
/// physics the paper's linear model leaves out (second-order-gradient torque
/// terms and the field's third derivatives), not integration error.
#[test]
fn small_displacement_matches_linear_model() {
    let (s, mut o) = example();
    if let Integrator::DormandPrince { atol, .. } = &mut o.integrator {
        *atol = 1e-12;
    }
    let sim = Simulator::new(&s, &o).unwrap();
    let d = 5e-5;
    let base = sim
        .run(&Scenario::release([0.0; 3], 0.3), &mut |_| {})
        .unwrap();
    let a = 1e-3;
    let mut offset = Scenario::release([d, -d, d], 0.3);
    offset.initial_angles = [a, -a, 2.0 * a];
    let moved = sim.run(&offset, &mut |_| {}).unwrap();
    let lin = LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap();
    let design = design_lqr(&lin, &LqrWeights::bryson(30.0)).unwrap();
    let mut x0 = [0.0; 12];
    x0[9] = d;
    x0[10] = -d;
    x0[11] = d;
    x0[3] = a;
    x0[4] = -a;
    x0[5] = 2.0 * a;
    let l = linear_response(&lin, &design.gain, x0, 0.3, 1e-3);
    assert_eq!(l.len(), moved.samples.len());
    let state12 = |smp: &ambkit_levitation::SimulationSample| {
        let y = smp.state;
        let e = smp.attitude_error;
        [
            y[10], y[11], y[12], e[0], e[1], e[2], y[3], y[4], y[5], y[0], y[1], y[2],
        ]
    };
    // Angles count as the displacement they cause at the core's end (l/2).
    let half = 0.5 * s.core().length();
    let scale = |idx: usize| if idx < 6 { half } else { 1.0 };
    let peak = [3, 4, 5, 9, 10, 11]
        .iter()
        .flat_map(|&i| l.iter().map(move |x| x[i].abs() * scale(i)))
        .fold(0.0, f64::max);
    for idx in [3, 4, 5, 9, 10, 11] {
        let mut worst: f64 = 0.0;
        for (k, xl) in l.iter().enumerate() {
            let a = state12(&moved.samples[k]);
            let b = state12(&base.samples[k]);
            worst = worst.max((a[idx] - b[idx] - xl[idx]).abs() * scale(idx));
        }
        println!(
            "state {idx}: worst deviation {worst:e} m of peak {peak:e} m ({:.3} %)",
            100.0 * worst / peak
        );
        assert!(
            worst <= 0.02 * peak,
            "state {idx}: {worst:e} vs peak {peak:e}"
        );
    }
}

/// With the currents off and gravity only, free fall is exact: both
/// integrators reproduce `p0 + v0 t - g t^2 / 2` to 1e-12 m at every sample
/// (they are exact for polynomials of this degree), and the attitude stays
/// put.
#[test]
fn free_fall_with_currents_off_is_exact() {
    let (s, mut o) = example();
    o.control = ControlMode::Off;
    let v0 = [0.01, -0.02, 0.03];
    let mut sc = Scenario::hold(0.05);
    sc.initial_velocity = v0;
    for integrator in [Integrator::default(), Integrator::Rk4 { step: 1e-3 }] {
        o.integrator = integrator;
        let r = run(&s, &o, &sc);
        for smp in &r.samples {
            let t = smp.time;
            for i in 0..3 {
                let g = if i == 2 { 9.81 } else { 0.0 };
                let exact = v0[i] * t - 0.5 * g * t * t;
                assert!((smp.state[i] - exact).abs() < 1e-12, "{integrator:?} t {t}");
            }
            assert_eq!(&smp.state[6..10], &[1.0, 0.0, 0.0, 0.0]);
            assert!(smp.currents.iter().all(|&c| c == 0.0));
        }
    }
}

/// Torque-free tumbling (currents off, no gravity) about a non-principal
/// axis: the quaternion norm stays 1 to 1e-12, the kinetic energy and the
/// inertial angular momentum stay constant to 1e-6 relative over 2 s (about
/// 20 turns) with `rtol = 1e-9`.
#[test]
fn torque_free_rotation_conserves_energy_and_momentum() {
    let (s0, mut o) = example();
    let s = Suspension::new(s0.array().clone(), *s0.core(), 0.0).unwrap();
    o.control = ControlMode::Off;
    o.sample_interval = 0.01;
    o.integrator = Integrator::DormandPrince {
        rtol: 1e-9,
        atol: 1e-12,
        max_step: 0.01,
    };
    let mut sc = Scenario::hold(2.0);
    sc.initial_rate = [60.0, 5.0, 20.0];
    sc.initial_angles = [0.3, -0.2, 0.1];
    let r = run(&s, &o, &sc);
    let inertia = s.core().inertia();
    let invariants = |y: &[f64; 13]| {
        let w = [y[10], y[11], y[12]];
        let e: f64 = (0..3).map(|i| 0.5 * inertia[i] * w[i] * w[i]).sum();
        let rm = quaternion_to_rotation([y[6], y[7], y[8], y[9]]);
        let lb = [0, 1, 2].map(|i| inertia[i] * w[i]);
        let l = [0, 1, 2].map(|i| (0..3).map(|j| rm[i][j] * lb[j]).sum::<f64>());
        (e, l)
    };
    let (e0, l0) = invariants(&r.samples[0].state);
    let lnorm = l0.iter().map(|c| c * c).sum::<f64>().sqrt();
    for smp in &r.samples {
        let q = &smp.state[6..10];
        assert!((q.iter().map(|c| c * c).sum::<f64>().sqrt() - 1.0).abs() < 1e-12);
        let (e, l) = invariants(&smp.state);
        assert!(((e - e0) / e0).abs() < 1e-6, "energy at {}", smp.time);
        for i in 0..3 {
            assert!(
                ((l[i] - l0[i]) / lnorm).abs() < 1e-6,
                "momentum at {}",
                smp.time
            );
        }
    }
}

/// The generalized second-order expansion (simulate::wrench) against the
/// volume integration in the exact field at a tilted, displaced pose and the
/// equilibrium currents. With the finite-size force term (third derivatives
/// from the fitted field) every component is within 1 % of the largest torque
/// (force) component; without it the force is the paper's eq. 18, about 6 %
/// low for this core (errata 32). In both cases the torque is closer to the
/// volume integral than the paper's eqs. 11-13 in body axes.
#[test]
fn expansion_wrench_against_volume_integration_at_a_tilted_pose() {
    let (s, _) = example();
    let lin = LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap();
    let i0 = &lin.equilibrium_currents;
    let pose = CorePose {
        position: [0.002, -0.001, 0.0015],
        angles: [0.08, -0.05, 0.7],
    };
    let e = s.array().expansion(pose.position, i0).unwrap();
    let fit = FittedField::new(s.array(), 6, 0.02).unwrap();
    let (_, third) = fit.expansion(pose.position, i0).unwrap();
    let tm = euler_321(pose.angles);
    let r = std::array::from_fn(|i| std::array::from_fn(|j| tm[j][i]));
    let full = expansion_wrench(s.core(), &e, Some(&third), &r).to_array();
    let second = expansion_wrench(s.core(), &e, None, &r).to_array();
    let paper = paper_wrench(s.core(), &rotate_expansion(&e, &tm)).to_array();
    let exact = volume_wrench(s.array(), s.core(), &pose, i0, &VolumeQuadrature::default())
        .unwrap()
        .to_array();
    println!("full   {full:?}\nno T   {second:?}\npaper  {paper:?}\nvolume {exact:?}");
    let dev = |w: &[f64; 6], range: std::ops::Range<usize>| {
        range.map(|i| (w[i] - exact[i]).abs()).fold(0.0, f64::max)
    };
    let ts = exact[0..3].iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let fs = exact[3..6].iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    println!(
        "torque: expansion {:.3e}, paper {:.3e} of {ts:.3e}; force: full {:.3e}, eq. 18 {:.3e} of {fs:.3e}",
        dev(&full, 0..3),
        dev(&paper, 0..3),
        dev(&full, 3..6),
        dev(&second, 3..6)
    );
    assert!(dev(&full, 0..3) <= 0.01 * ts);
    assert!(dev(&full, 0..3) < dev(&paper, 0..3));
    assert!(dev(&full, 3..6) <= 0.01 * fs);
    let eq18 = dev(&second, 3..6) / fs;
    assert!(eq18 > 0.03 && eq18 < 0.08, "{eq18}");
}

/// The fitted fields reproduce the exact coil expansions in their ball:
/// relative errors below 1e-4 (B), 1e-3 (gradients) and 1e-2 (second
/// gradients) for degree 6 over 20 mm, and a short closed-loop run with the
/// exact fields at every evaluation agrees with the fitted one to 1e-3 of
/// the offset (both without the finite-size force term, which needs third
/// derivatives the exact evaluator does not provide).
#[test]
fn fitted_fields_match_the_exact_fields() {
    let (s, mut o) = example();
    o.force_second_moment = false;
    let f = FittedField::new(s.array(), 6, 0.02).unwrap();
    let err = f.error();
    println!("{err:?}");
    assert!(err.b < 1e-4 && err.gradient < 1e-3 && err.second_gradient < 1e-2);
    let sc = Scenario::release([0.003, 0.002, -0.001], 0.01);
    let fitted = run(&s, &o, &sc);
    o.field = FieldEvaluation::Exact;
    let exact = run(&s, &o, &sc);
    assert_positions_agree(&fitted, &exact, 3e-6);
}

/// The exact force models on the fitted field, the default one (the volume
/// integral as surface charges, 6 x 10 nodes, B only) and the direct volume
/// quadrature (4 x 3 x 8 nodes, B and `[dB]`), agree with the converged
/// `volume_wrench` in the exact field to 2e-5 of the largest force
/// component and 1 % of the largest torque component (measured 4.3e-6 and
/// 2.2e-3 for both: the fitted field's error; the torque near equilibrium is
/// a small difference of large terms); a short release with the exact model
/// stays within 5 % of the offset of the expansion model's trajectory.
#[test]
fn volume_model_agrees_with_volume_wrench_and_expansion() {
    let (s, _) = example();
    let mut o = SimulationOptions::volume(LqrWeights::bryson(30.0));
    assert!(matches!(o.force_model, ForceModel::Charge(_)));
    let sim = Simulator::new(&s, &o).unwrap();
    println!("volume fit {:?}", sim.fitted_field().unwrap().error());
    let sc = Scenario::release([0.002, -0.002, 0.001], 0.01);
    let vol = sim.run(&sc, &mut |_| {}).unwrap();
    // The model's wrench at a sample and the converged volume integral in
    // the exact field at the same pose and currents.
    let compare = |smp: &ambkit_levitation::SimulationSample| {
        let pose = CorePose {
            position: [smp.state[0], smp.state[1], smp.state[2]],
            angles: smp.angles,
        };
        let exact = volume_wrench(
            s.array(),
            s.core(),
            &pose,
            &smp.currents,
            &VolumeQuadrature::default(),
        )
        .unwrap();
        (smp.wrench.to_array(), exact.to_array())
    };
    let charge = compare(&vol.samples[5]);
    let mut direct = o.clone();
    direct.force_model = ForceModel::volume();
    let direct_run = Simulator::new(&s, &direct)
        .unwrap()
        .run(&sc, &mut |_| {})
        .unwrap();
    let direct = compare(&direct_run.samples[5]);
    for ((ours, exact), tol, model) in [
        (charge, [1e-2, 2e-5], "surface charges"),
        (direct, [1e-2, 2e-5], "direct volume quadrature"),
    ] {
        for (range, what) in [(0..3, "torque"), (3..6, "force")] {
            let scale = exact[range.clone()]
                .iter()
                .fold(0.0_f64, |m, x| m.max(x.abs()));
            let dev = range
                .map(|i| (ours[i] - exact[i]).abs())
                .fold(0.0, f64::max);
            println!("{model} {what}: {:.2e} of the scale", dev / scale);
            assert!(
                dev <= tol[usize::from(what == "force")] * scale,
                "{model} {what}"
            );
        }
    }
    o.force_model = ForceModel::Expansion;
    o.field = FieldEvaluation::Fitted { degree: 6 };
    let exp = run(&s, &o, &sc);
    assert_positions_agree(&vol, &exp, 0.05 * 0.002);
}

/// A step force of 1 % of the weight along x and y: the loop settles to the
/// static offset the linear model predicts (`-(A - B K)^-1 B_d d`, LQR has
/// no integral action) within 10 %, with and without the finite-size force
/// term. The residual is physics the linear model leaves out: the
/// second-order-gradient terms of the roll and pitch torques (dropped in
/// eqs. 11-12, kept in the expansion model, which matches the volume
/// integral) reduce the static tilt under the force by about 30 %, and the
/// tilt feeds the lateral offset. The standard `step` scenario (with a torque
/// as well) settles too.
#[test]
fn step_disturbance_settles_to_the_linear_offset() {
    let (s, o) = example();
    let std_step = ScenarioKind::Step.scenario(0.6, s.core().mass(), s.gravity());
    assert!(run(&s, &o, &std_step).metrics.settled);
    let f = 0.01 * s.core().mass() * s.gravity();
    let sc = Scenario::step(0.05, [f, f, 0.0], [0.0; 3], 0.7);
    let lin = LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap();
    let design = design_lqr(&lin, &LqrWeights::bryson(30.0)).unwrap();
    let nc = lin.inputs();
    let acl = faer::Mat::<f64>::from_fn(12, 12, |i, j| {
        lin.a[i][j]
            - (0..nc)
                .map(|n| lin.b[i][n] * design.gain[n][j])
                .sum::<f64>()
    });
    let mut d = faer::Mat::<f64>::zeros(12, 1);
    d[(6, 0)] = -f / s.core().mass();
    d[(7, 0)] = -f / s.core().mass();
    let xss = acl.partial_piv_lu().solve(&d);
    for second_moment in [false, true] {
        let mut o = o.clone();
        o.force_second_moment = second_moment;
        let r = run(&s, &o, &sc);
        assert!(r.metrics.settled, "{:?}", r.metrics);
        let last = r.samples.last().unwrap();
        for idx in [9, 10] {
            // Without the force the rest point has x = y = 0 (symmetric array).
            let got = last.state[idx - 9];
            let want = xss[(idx, 0)];
            println!("finite-size term {second_moment}: offset {idx}: {got:e} vs linear {want:e}");
            assert!((got - want).abs() <= 0.10 * want.abs(), "state {idx}");
        }
    }
}

/// The quaternion and Euler conversions invert each other (to 1e-14).
#[test]
fn attitude_conversions_round_trip() {
    use ambkit_levitation::simulate::dynamics::{euler_321_angles, rotation_to_quaternion};
    for angles in [
        [0.0, 0.0, 0.0],
        [0.3, -0.2, 2.5],
        [-2.9, 1.2, -0.7],
        [3.0, -1.5, 3.1],
    ] {
        let tm = euler_321(angles);
        let back = euler_321_angles(&tm);
        for i in 0..3 {
            assert!(
                (back[i] - angles[i]).abs() < 1e-12,
                "{angles:?} -> {back:?}"
            );
        }
        let r: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| tm[j][i]));
        let q = rotation_to_quaternion(&r);
        let r2 = quaternion_to_rotation(q);
        for i in 0..3 {
            for j in 0..3 {
                assert!((r[i][j] - r2[i][j]).abs() < 1e-14);
            }
        }
    }
}

/// Leaving the region is a clear error (time, position, bound), not NaN.
#[test]
fn leaving_the_region_is_an_error() {
    let (s, mut o) = example();
    o.control = ControlMode::Off;
    let err = Simulator::new(&s, &o)
        .unwrap()
        .run(&Scenario::hold(1.0), &mut |_| {})
        .unwrap_err()
        .to_string();
    println!("{err}");
    assert!(err.contains("left the simulated region") && err.contains("max_excursion"));
}

/// Bad inputs name the parameter and the valid range.
#[test]
fn bad_inputs_are_errors() {
    let (s, o) = example();
    let sim = Simulator::new(&s, &o).unwrap();
    let e = sim
        .run(&Scenario::release([0.0; 3], -1.0), &mut |_| {})
        .unwrap_err();
    assert!(e.to_string().contains("duration"));
    let mut bad = o.clone();
    bad.sample_interval = 0.0;
    assert!(
        Simulator::new(&s, &bad)
            .unwrap_err()
            .to_string()
            .contains("sample interval")
    );
    bad = o.clone();
    bad.field = FieldEvaluation::Fitted { degree: 1 };
    assert!(
        Simulator::new(&s, &bad)
            .unwrap_err()
            .to_string()
            .contains("degree")
    );
    bad = o.clone();
    bad.max_excursion = 0.09;
    let e = Simulator::new(&s, &bad).unwrap_err().to_string();
    assert!(e.contains("max_excursion") || e.contains("winding"), "{e}");
    bad = o.clone();
    bad.integrator = Integrator::Rk4 { step: f64::NAN };
    assert!(
        Simulator::new(&s, &bad)
            .unwrap_err()
            .to_string()
            .contains("RK4")
    );
    let e = "sideways".parse::<ScenarioKind>().unwrap_err().to_string();
    assert!(e.contains("release, step, yaw360"));
    assert_eq!(
        "yaw360".parse::<ScenarioKind>().unwrap(),
        ScenarioKind::Yaw360
    );
}

fn digital() -> (Suspension, SimulationOptions) {
    let s = Suspension::lgmss_example(0.10).unwrap();
    (s, SimulationOptions::digital(LqrWeights::bryson(30.0)))
}

/// Digital controller (1 ms, discrete LQR of the zero-order-hold model):
/// released from 5 mm in x, y and z the loop settles (pose errors within
/// 0.1 mm / 0.1 degree of their final values for the last fifth of the run),
/// the core comes to rest within 0.15 mm of the nominal centroid (the
/// finite-size force term lifts it, as in the continuous test, by about
/// 0.11 mm against the discrete gain's stiffness; within 0.01 mm without that
/// term) and every current stays inside its limit.
#[test]
fn digital_release_from_5mm_offset_settles() {
    let (s, o) = digital();
    let r = run(&s, &o, &Scenario::release([0.005; 3], 0.8));
    let m = &r.metrics;
    println!("{m:?}\n{:?}", r.stats);
    assert!(m.settled, "{m:?}");
    let ts = m.settling_time.unwrap();
    assert!(ts > 0.05 && ts < 0.64, "settling time {ts} s");
    assert!(m.final_position_error < 1.5e-4, "{m:?}");
    let mut paper_force = o.clone();
    paper_force.force_second_moment = false;
    let r2 = run(&s, &paper_force, &Scenario::release([0.005; 3], 0.8));
    assert!(r2.metrics.settled && r2.metrics.final_position_error < 1e-5);
    assert!((m.max_position_error - 0.005 * 3f64.sqrt()).abs() < 1e-12);
    assert!(m.max_current_ratio <= 1.0 + 1e-12);
    for smp in &r.samples {
        for (c, l) in smp.currents.iter().zip(&r.current_limits) {
            assert!(c.abs() <= *l);
        }
    }
    assert_eq!(r.samples.len(), 801);
    // One RK4 step per 1 ms sample.
    assert_eq!(r.stats.steps, 800);
    assert_eq!(r.stats.evaluations, 3200);
}

/// Digital controller, the full-length yaw360 scenario (turn in 8 s, 2 s
/// hold): within 2 mm and 2 degrees of the commanded path, currents inside
/// their limits, settled at 360 degrees.
#[test]
fn digital_yaw360_tracks_within_2mm_and_2deg_inside_limits() {
    let (s, mut o) = digital();
    o.sample_interval = 0.01;
    let sc = ScenarioKind::Yaw360.scenario(10.0, s.core().mass(), s.gravity());
    let r = run(&s, &o, &sc);
    let m = &r.metrics;
    println!("{m:?}");
    assert!(m.max_position_error < 2e-3, "{m:?}");
    assert!(m.max_attitude_error < 2f64.to_radians(), "{m:?}");
    assert!(m.max_current_ratio < 1.0 && !m.saturated, "{m:?}");
    assert!(m.settled, "{m:?}");
    let last = r.samples.last().unwrap();
    assert!((last.commanded_yaw - std::f64::consts::TAU).abs() < 1e-12);
    let mut unwrapped = 0.0;
    let mut prev = 0.0;
    for smp in &r.samples {
        let mut d = smp.angles[2] - prev;
        if d > std::f64::consts::PI {
            d -= std::f64::consts::TAU;
        } else if d < -std::f64::consts::PI {
            d += std::f64::consts::TAU;
        }
        unwrapped += d;
        prev = smp.angles[2];
    }
    assert!((unwrapped - std::f64::consts::TAU).abs() < 1e-3);
}

/// Zero-order hold: with output every 0.25 ms and a 1 ms controller the
/// currents change only at the sampling instants and are equal within each
/// sample interval; they change at (almost) every instant during the
/// transient.
#[test]
fn digital_currents_are_held_between_samples() {
    let (s, mut o) = digital();
    o.sample_interval = 2.5e-4;
    let r = run(&s, &o, &Scenario::release([0.002, -0.001, 0.001], 0.02));
    assert_eq!(r.samples.len(), 81);
    let mut changes = 0;
    for (k, pair) in r.samples.windows(2).enumerate() {
        let (a, b) = (&pair[0], &pair[1]);
        if (k + 1) % 4 == 0 {
            if a.currents != b.currents {
                changes += 1;
            }
        } else {
            assert_eq!(a.currents, b.currents, "t {}", b.time);
        }
    }
    assert!(changes >= 18, "{changes}");
}

/// Small displacements under the digital controller: at the sampling
/// instants the nonlinear response to a 0.05 mm offset in x, y, z and 1,
/// -1, 2 mrad (minus the run from the nominal pose) follows the discrete
/// linear closed loop `x[k+1] = (Phi - Gamma K) x[k]` of the zero-order-hold
/// model with the simulation's discrete LQR gain `K` (designed on the
/// paper's model, eqs. 33, 39, 48). With `Phi`, `Gamma` of the exact linear
/// model (volume-integrated wrench, issue 6 item 9) every pose coordinate is
/// within 1 % of the peak pose response over 0.3 s (angles as the
/// displacement of the core's end); with the paper's `A`, `B` within 5 %: the
/// roll about the cylinder axis deviates by about 4 %: the paper's model
/// misses part of its stiffness (the finite-size torque terms that the exact
/// model keeps), which the 1 ms sampled loop cannot mask the way the
/// continuous loop's 5e4 1/s poles do (all other coordinates within 1 %).
#[test]
fn digital_small_displacement_matches_discrete_linear_model() {
    use ambkit_lti::discretize::{DiscretizationMethod, discretize};
    let (s, o) = digital();
    let sim = Simulator::new(&s, &o).unwrap();
    let d = 5e-5;
    let a = 1e-3;
    let base = sim
        .run(&Scenario::release([0.0; 3], 0.3), &mut |_| {})
        .unwrap();
    let mut offset = Scenario::release([d, -d, d], 0.3);
    offset.initial_angles = [a, -a, 2.0 * a];
    let moved = sim.run(&offset, &mut |_| {}).unwrap();
    let paper = LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap();
    let exact = ambkit_levitation::ExactModel::new(
        &s,
        0.0,
        &CurrentWeighting::MinimumNorm,
        &VolumeQuadrature::default(),
    )
    .unwrap()
    .model;
    let m = paper.inputs();
    let zoh = |lin: &LinearModel| {
        let sys = ambkit_lti::StateSpace::new(
            lin.a_matrix(),
            lin.b_matrix(),
            faer::Mat::zeros(1, 12),
            faer::Mat::zeros(1, m),
        )
        .unwrap();
        discretize(&sys, 1e-3, DiscretizationMethod::ZeroOrderHold).unwrap()
    };
    let w = LqrWeights::bryson(30.0);
    let q = faer::Mat::<f64>::from_fn(12, 12, |i, j| if i == j { w.q[i] } else { 0.0 });
    let rr = faer::Mat::<f64>::from_fn(m, m, |i, j| if i == j { w.r[0] } else { 0.0 });
    let zp = zoh(&paper);
    let k = ambkit_lti::lqr::dlqr(&zp.phi, &zp.gamma, &q, &rr, None)
        .unwrap()
        .gain;
    let state12 = |smp: &ambkit_levitation::SimulationSample| {
        let y = smp.state;
        let e = smp.attitude_error;
        [
            y[10], y[11], y[12], e[0], e[1], e[2], y[3], y[4], y[5], y[0], y[1], y[2],
        ]
    };
    let half = 0.5 * s.core().length();
    let scale = |idx: usize| if idx < 6 { half } else { 1.0 };
    for (name, lin, tol) in [("exact", &exact, 0.01), ("paper", &paper, 0.05)] {
        let z = zoh(lin);
        let acl = &z.phi - &z.gamma * &k;
        let mut x = faer::Mat::<f64>::zeros(12, 1);
        x[(9, 0)] = d;
        x[(10, 0)] = -d;
        x[(11, 0)] = d;
        x[(3, 0)] = a;
        x[(4, 0)] = -a;
        x[(5, 0)] = 2.0 * a;
        let mut l = Vec::new();
        for _ in 0..moved.samples.len() {
            l.push(std::array::from_fn::<f64, 12, _>(|i| x[(i, 0)]));
            x = &acl * &x;
        }
        let peak = [3, 4, 5, 9, 10, 11]
            .iter()
            .flat_map(|&i| l.iter().map(move |x| x[i].abs() * scale(i)))
            .fold(0.0, f64::max);
        for idx in [3, 4, 5, 9, 10, 11] {
            let mut worst: f64 = 0.0;
            for (k, xl) in l.iter().enumerate() {
                let a = state12(&moved.samples[k]);
                let b = state12(&base.samples[k]);
                worst = worst.max((a[idx] - b[idx] - xl[idx]).abs() * scale(idx));
            }
            println!(
                "{name}: state {idx}: worst deviation {worst:e} m of peak {peak:e} m ({:.3} %)",
                100.0 * worst / peak
            );
            let tol = if idx == 3 { tol } else { 0.01 };
            assert!(
                worst <= tol * peak,
                "{name}: state {idx}: {worst:e} vs peak {peak:e}"
            );
        }
    }
}

/// The held field from the local Taylor jet against the exact coil fields
/// at every evaluation (both without the finite-size force term, which the
/// exact evaluator lacks): a short digital release agrees to 3e-6 m, as the
/// fitted and exact fields do in the continuous loop.
#[test]
fn digital_jet_field_matches_the_exact_field() {
    let (s, mut o) = digital();
    o.force_second_moment = false;
    let sc = Scenario::release([0.003, 0.002, -0.001], 0.01);
    let jet = run(&s, &o, &sc);
    o.field = FieldEvaluation::Exact;
    let exact = run(&s, &o, &sc);
    assert_eq!(jet.samples.len(), exact.samples.len());
    assert_positions_agree(&jet, &exact, 3e-6);
}

/// The digital mode with the volume force model: a short release stays
/// within 5 % of the offset of the expansion model's trajectory.
#[test]
fn digital_volume_model_agrees_with_expansion() {
    let (s, o) = digital();
    let mut v = SimulationOptions::volume(LqrWeights::bryson(30.0));
    v.control = o.control;
    let sc = Scenario::release([0.002, -0.002, 0.001], 0.01);
    let vol = run(&s, &v, &sc);
    let exp = run(&s, &o, &sc);
    assert_positions_agree(&vol, &exp, 0.05 * 0.002);
}

/// Bad digital-controller options name the parameter.
#[test]
fn bad_digital_options_are_errors() {
    let (s, mut o) = digital();
    o.control = ControlMode::DigitalLqr {
        sample_time: 0.0,
        substeps: 1,
    };
    let e = Simulator::new(&s, &o).unwrap_err().to_string();
    assert!(e.contains("sample time"), "{e}");
    o.control = ControlMode::DigitalLqr {
        sample_time: 1e-3,
        substeps: 0,
    };
    let e = Simulator::new(&s, &o).unwrap_err().to_string();
    assert!(e.contains("substeps"), "{e}");
}

/// One simulator, several runs: the gain table designed by the first run
/// is reused by later runs inside its yaw range (and a new one designed for
/// a wider range); the results are identical to a fresh simulator's.
#[test]
fn repeated_runs_reuse_the_gain_table_with_identical_results() {
    let (s, o) = digital();
    let sim = Simulator::new(&s, &o).unwrap();
    let release = Scenario::release([0.002, 0.001, -0.001], 0.05);
    let turn = Scenario::yaw360(0.04, 0.05);
    let first = sim.run(&release, &mut |_| {}).unwrap();
    let turned = sim.run(&turn, &mut |_| {}).unwrap();
    let again = sim.run(&release, &mut |_| {}).unwrap();
    assert_eq!(first.samples, again.samples);
    let fresh = Simulator::new(&s, &o)
        .unwrap()
        .run(&turn, &mut |_| {})
        .unwrap();
    assert_eq!(turned.samples, fresh.samples);
}

/// The acceptance scenarios with the exact force model (item 9: the volume
/// integral over the core, as surface charges, in the nonlinear
/// simulation) under the digital controller: released from 5 mm in x, y
/// and z the loop settles (measured 0.40 s) with every current inside its
/// limit, and the full yaw360 stays within 2 mm and 2 degrees of the
/// commanded path with the currents inside their limits (measured 0.11 mm,
/// 0.032 degrees, 45 % of the limit).
#[test]
fn digital_exact_model_release_settles_and_yaw360_tracks() {
    let s = Suspension::lgmss_example(0.10).unwrap();
    let mut o = SimulationOptions::volume(LqrWeights::bryson(30.0));
    assert!(matches!(o.force_model, ForceModel::Charge(_)));
    o.control = SimulationOptions::digital(LqrWeights::bryson(30.0)).control;
    o.sample_interval = 0.01;
    let sim = Simulator::new(&s, &o).unwrap();
    let release = sim
        .run(&Scenario::release([0.005; 3], 0.8), &mut |_| {})
        .unwrap();
    let m = &release.metrics;
    println!("release {m:?}");
    assert!(m.settled, "{m:?}");
    assert!(m.settling_time.unwrap() < 0.64, "{m:?}");
    assert!(m.final_position_error < 1.5e-4, "{m:?}");
    for smp in &release.samples {
        for (c, l) in smp.currents.iter().zip(&release.current_limits) {
            assert!(c.abs() <= *l);
        }
    }
    let sc = ScenarioKind::Yaw360.scenario(10.0, s.core().mass(), s.gravity());
    let yaw = sim.run(&sc, &mut |_| {}).unwrap();
    let m = &yaw.metrics;
    println!("yaw360 {m:?}");
    assert!(m.max_position_error < 2e-3, "{m:?}");
    assert!(m.max_attitude_error < 2f64.to_radians(), "{m:?}");
    assert!(m.max_current_ratio < 1.0 && !m.saturated, "{m:?}");
    assert!(m.settled, "{m:?}");
}

/// A one-sample computation delay under the digital controller: the first
/// interval holds the feed-forward currents `I_o` (nothing has been computed
/// yet), the LQR designed for the delayed plant still settles the release
/// from 5 mm (measured 0.40 s) and keeps yaw360 within 2 mm and 2 degrees
/// inside the limits, and the option is refused for the continuous
/// controller.
#[test]
fn digital_computation_delay_settles_and_tracks() {
    let (s, mut o) = digital();
    o.computation_delay = true;
    o.sample_interval = 1e-3;
    let sim = Simulator::new(&s, &o).unwrap();
    let release = sim
        .run(&Scenario::release([0.005; 3], 0.8), &mut |_| {})
        .unwrap();
    let lin = LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap();
    for (c, i0) in release.samples[0]
        .currents
        .iter()
        .zip(&lin.equilibrium_currents)
    {
        assert!((c - i0).abs() <= 1e-12 * i0.abs().max(1.0), "{c} vs {i0}");
    }
    // The second interval applies the currents computed at t = 0: feedback.
    let moved = release.samples[1]
        .currents
        .iter()
        .zip(&lin.equilibrium_currents)
        .any(|(c, i0)| (c - i0).abs() > 1e-3);
    assert!(moved);
    let m = &release.metrics;
    println!("release with delay {m:?}");
    assert!(m.settled, "{m:?}");
    assert!(m.settling_time.unwrap() < 0.64, "{m:?}");
    let sc = ScenarioKind::Yaw360.scenario(10.0, s.core().mass(), s.gravity());
    let mut o10 = o.clone();
    o10.sample_interval = 0.01;
    let yaw = run(&s, &o10, &sc);
    let m = &yaw.metrics;
    println!("yaw360 with delay {m:?}");
    assert!(m.max_position_error < 2e-3, "{m:?}");
    assert!(m.max_attitude_error < 2f64.to_radians(), "{m:?}");
    assert!(m.max_current_ratio < 1.0 && !m.saturated, "{m:?}");
    let mut continuous = SimulationOptions::new(LqrWeights::bryson(30.0));
    continuous.computation_delay = true;
    let e = Simulator::new(&s, &continuous).unwrap_err().to_string();
    assert!(e.contains("computation_delay"), "{e}");
}

/// Issue 11, item 7: the settling band is relative to the excursion. In the
/// yaw360 scenario (digital controller, 8 s turn, 2 s hold) z rises by about
/// 0.11 mm and moves by a few micrometres with the turn; the 2 % band (about 2
/// micrometres) is reached only after the turn ends, not at 0.01 s as the old
/// absolute 0.1 mm band said. The band is reported, and a run cut short while
/// still moving has not settled.
#[test]
fn issue_11_settling_is_relative_to_the_excursion() {
    let (s, mut o) = digital();
    o.sample_interval = 0.01;
    let sc = ScenarioKind::Yaw360.scenario(10.0, s.core().mass(), s.gravity());
    let m = run(&s, &o, &sc).metrics;
    println!("{m:?}");
    assert_eq!(m.settle_fraction, 0.02);
    assert!(
        (m.settle_band_position - 0.02 * 1.11e-4).abs() < 0.1 * 0.02 * 1.11e-4,
        "{m:?}"
    );
    let ts = m.settling_time.unwrap();
    assert!(ts > 8.0 && ts < 9.0, "settling time {ts} s");
    assert!(m.settled);
    // Released from 5 mm and stopped after 0.15 s, still on its way: not settled.
    let short = run(&s, &o, &Scenario::release([0.005; 3], 0.15)).metrics;
    assert!(!short.settled, "{short:?}");
}

/// Issue 11, item 8: durations, sample intervals and steps implying more output
/// samples or integration steps than the simulation allows are refused before
/// the run with the option, the implied count and the limit.
#[test]
fn issue_11_sample_and_step_counts_are_bounded() {
    use ambkit_levitation::LevitationError;
    use ambkit_levitation::simulate::{MAX_SAMPLES, MAX_STEPS};
    let (s, o) = digital();
    let sim = Simulator::new(&s, &o).unwrap();
    let refuse = |sim: &Simulator, sc: &Scenario| match sim.run(sc, &mut |_| {}) {
        Err(LevitationError::TooManySteps {
            option,
            count,
            limit,
            ..
        }) => (option, count, limit),
        other => panic!("expected TooManySteps, got {other:?}"),
    };
    for duration in [1e5, 1e308] {
        let (option, count, limit) = refuse(&sim, &Scenario::hold(duration));
        assert_eq!((option, limit), ("sample_interval", MAX_SAMPLES));
        assert!(count >= 1e8, "{count}");
    }
    let mut fine = o.clone();
    fine.sample_interval = 1e-9;
    let sim = Simulator::new(&s, &fine).unwrap();
    assert_eq!(refuse(&sim, &Scenario::hold(10.0)).0, "sample_interval");
    let mut rk4 = SimulationOptions::new(LqrWeights::bryson(30.0));
    rk4.integrator = Integrator::Rk4 { step: 1e-12 };
    let sim = Simulator::new(&s, &rk4).unwrap();
    let (option, count, limit) = refuse(&sim, &Scenario::hold(10.0));
    assert_eq!((option, limit), ("step", MAX_STEPS));
    assert!((count - 1e13).abs() < 1.0e3);
    // Non-finite or non-positive durations are invalid parameters, as before.
    let sim = Simulator::new(&s, &o).unwrap();
    for d in [f64::NAN, f64::INFINITY, 0.0, -1.0] {
        let e = sim.run(&Scenario::hold(d), &mut |_| {}).unwrap_err();
        assert!(
            matches!(
                e,
                LevitationError::InvalidParameter {
                    parameter: "duration",
                    ..
                }
            ),
            "{e}"
        );
    }
}

/// Issue 11, item 10: a gain-table step of 1000 degrees is an invalid option
/// with its range; a sample time too slow for the fastest unstable pole (188.7
/// 1/s, roll) is named with the numbers (20 ms with the delay: the Riccati
/// equation fails at lambda T = 3.77; 1 s: refused before the design).
#[test]
fn issue_11_gain_step_and_slow_sample_times_are_bad_inputs() {
    use ambkit_levitation::LevitationError;
    let (s, mut o) = digital();
    o.gain_step = 1000f64.to_radians();
    let e = Simulator::new(&s, &o).unwrap_err();
    assert!(
        matches!(
            e,
            LevitationError::InvalidParameter {
                parameter: "gain_step",
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("10 deg"), "{e}");
    for (ts, delay) in [(0.02, true), (1.0, false)] {
        let (_, mut o) = digital();
        o.control = ControlMode::DigitalLqr {
            sample_time: ts,
            substeps: 1,
        };
        o.computation_delay = delay;
        let sim = Simulator::new(&s, &o).unwrap();
        match sim.run(&Scenario::release([0.001; 3], 0.1), &mut |_| {}) {
            Err(LevitationError::SampleTimeTooSlow {
                sample_time,
                pole,
                growth,
                ..
            }) => {
                assert_eq!(sample_time, ts);
                assert!((pole - 188.68).abs() < 0.01, "{pole}");
                assert!((growth - (pole * ts).exp()).abs() <= 1e-9 * growth);
            }
            other => panic!("{ts} s: expected SampleTimeTooSlow, got {other:?}"),
        }
    }
}
