//! System analyses of spec chapter 8 (issue 5): unbalance response versus speed (bare
//! rotor and AMB closed loop), critical speed map (fig. 8.15), bandwidth sweep
//! (8.15-8.16, fig. 8.19), API 617 compliance and MIMO sensitivity (ISO 14839-3).
//!
//! The rotor is the ROSS benchmark rotor of the peer-bench README section 4 (N
//! elements, two disks, bearings `1e7 N/m, 1e3 N s/m` at the ends).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::print_stdout,
    clippy::needless_range_loop,
    reason = "tests"
)]

use std::f64::consts::PI;

use ambkit_lti::TransferFunction;
use ambkit_lti::freqresp::{FrequencyMethod, FrequencyOptions, evaluate};
use ambkit_rotor::closed_loop::StructuralModel;
use ambkit_rotor::controller::pd;
use ambkit_rotor::pinned_beam::{
    DIAMETER_MODELLED, PinnedBeam, printed_interlacing_repair_2_0, printed_pid_sum,
};
use faer::Mat;
use faer::linalg::solvers::Solve;
use num_complex::Complex64;

use ambkit_rotor::{
    Actuator, AxisController, BandwidthSweepOptions, ClosedLoopUnbalanceOptions,
    CriticalSpeedMapOptions, Direction, DiskElement, Gyroscopics, Material, NodeId, Probe, Rotor,
    RotorError, Sensor, ShaftElement, Support, Unbalance, assemble, bandwidth_sweep,
    closed_loop_compliance, closed_loop_unbalance_response, critical_speed_map, iso_14839_zone,
    mimo_sensitivity, mimo_sensitivity_with, orbit_axes, plant_compliance, unbalance_response,
    with_rolloff,
};

const J: Complex64 = Complex64::new(0.0, 1.0);

/// The benchmark rotor with the given bearings `(k, c)` at nodes 0 and N.
fn benchmark_rotor(n: usize, k: f64, c: f64) -> Rotor {
    let steel = Material::steel();
    let le = 1.5 / n as f64;
    let disk = |node| DiskElement::from_geometry(NodeId(node), &steel, 0.07, 0.05, 0.28);
    Rotor::builder()
        .shaft((0..n).map(|_| ShaftElement::new(le, 0.0, 0.05, steel)))
        .disk(disk(3 * n / 10))
        .disk(disk(7 * n / 10))
        .support(Support::isotropic(NodeId(0), k, c))
        .support(Support::isotropic(NodeId(n), k, c))
        .build()
        .unwrap()
}

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
        .collect()
}

fn all_probes(rotor: &Rotor) -> Vec<Probe> {
    (0..rotor.node_count())
        .flat_map(|n| {
            [
                Direction::X,
                Direction::Y,
                Direction::Alpha,
                Direction::Beta,
            ]
            .map(|d| Probe::new(n, d))
        })
        .collect()
}

/// Dense reference: `(K - w^2 M + j w (C + w G)) q = w^2 f0` with faer's complex LU,
/// returned over all global DOFs (the rotor has no constraints here).
fn dense_unbalance(rotor: &Rotor, unb: &[Unbalance], w: f64) -> Vec<Complex64> {
    let mat = rotor.matrices(w).unwrap();
    let n = mat.free.len();
    let z = Mat::from_fn(n, n, |i, j| {
        Complex64::new(
            mat.k[(i, j)] - w * w * mat.m[(i, j)],
            w * (mat.c[(i, j)] + w * mat.g[(i, j)]),
        )
    });
    let mut f = Mat::<Complex64>::zeros(n, 1);
    for u in unb {
        let a = Complex64::from_polar(u.magnitude, u.phase);
        f[(4 * u.node.0, 0)] += a * w * w;
        f[(4 * u.node.0 + 1, 0)] += -J * a * w * w;
    }
    let q = z.partial_piv_lu().solve(&f);
    (0..n).map(|i| q[(i, 0)]).collect()
}

/// Spec 8 unbalance response: the banded solver equals a dense direct complex solve of
/// the same equations at 40 speeds, every DOF, to 1e-9 relative (to the largest
/// response at that speed); two unbalances with different phases.
#[test]
fn spec_8_unbalance_banded_equals_dense_solve() {
    let rotor = benchmark_rotor(50, 1e7, 1e3);
    let unb = [Unbalance::new(15, 1e-4, 0.0), Unbalance::new(35, 3e-5, 1.2)];
    let speeds: Vec<f64> = linspace(0.0, 2000.0, 40)
        .into_iter()
        .map(|s| s + 0.37)
        .collect();
    let probes = all_probes(&rotor);
    let r = unbalance_response(&rotor, &unb, &speeds, &probes).unwrap();
    assert_eq!(r.outputs.len(), probes.len());
    for (k, &w) in speeds.iter().enumerate() {
        let q = dense_unbalance(&rotor, &unb, w);
        let scale = q.iter().map(|v| v.norm()).fold(0.0, f64::max);
        for (p, out) in r.outputs.iter().enumerate() {
            let err = (out.values[k] - q[p]).norm();
            assert!(
                err <= 1e-9 * scale,
                "speed {w} dof {p}: {err:e} vs {scale:e}"
            );
        }
    }
}

/// Spec 8 unbalance response with speed-dependent, cross-coupled supports
/// (`SpeedTable` coefficients re-evaluated per speed) and a constrained node (pinned
/// at node 5): the banded solver equals a dense solve on the free DOFs (1e-9 relative);
/// probes on the constrained DOFs read zero.
#[test]
fn spec_8_unbalance_speed_dependent_supports_and_constraints() {
    use ambkit_rotor::{Constraint, SpeedTable};
    let steel = Material::steel();
    let table = |a: f64, b: f64| SpeedTable::Table {
        speeds: vec![0.0, 1000.0, 2000.0],
        values: vec![a, b, 0.5 * (a + b)],
    };
    let mut s0 = Support::isotropic(NodeId(0), 0.0, 0.0);
    s0.kxx = table(5e6, 2e7);
    s0.kyy = table(6e6, 1.5e7);
    s0.kxy = table(1e5, 4e6);
    s0.kyx = table(-1e5, -4e6);
    s0.cxx = table(800.0, 2000.0);
    s0.cyy = 900.0.into();
    let rotor = Rotor::builder()
        .shaft((0..12).map(|_| ShaftElement::new(0.1, 0.0, 0.05, steel)))
        .disk(DiskElement::from_geometry(
            NodeId(8),
            &steel,
            0.05,
            0.05,
            0.2,
        ))
        .support(s0)
        .support(Support::isotropic(NodeId(12), 1e7, 1e3))
        .constraint(Constraint::pinned(NodeId(5)))
        .build()
        .unwrap();
    let unb = [Unbalance::new(8, 5e-5, -0.4), Unbalance::new(2, 2e-5, 2.0)];
    let speeds = [40.0, 333.0, 950.0, 1500.0, 2500.0];
    let probes = all_probes(&rotor);
    let r = unbalance_response(&rotor, &unb, &speeds, &probes).unwrap();
    for (k, &w) in speeds.iter().enumerate() {
        let mat = rotor.matrices(w).unwrap();
        let n = mat.free.len();
        let z = Mat::from_fn(n, n, |i, j| {
            Complex64::new(
                mat.k[(i, j)] - w * w * mat.m[(i, j)],
                w * (mat.c[(i, j)] + w * mat.g[(i, j)]),
            )
        });
        let mut f = Mat::<Complex64>::zeros(n, 1);
        for u in &unb {
            let a = Complex64::from_polar(u.magnitude, u.phase) * w * w;
            for (local, v) in [(0, a), (1, -J * a)] {
                if let Some(i) = mat.free.iter().position(|&g| g == 4 * u.node.0 + local) {
                    f[(i, 0)] += v;
                }
            }
        }
        let q = z.partial_piv_lu().solve(&f);
        let scale = (0..n).map(|i| q[(i, 0)].norm()).fold(0.0, f64::max);
        for (g, out) in r.outputs.iter().enumerate() {
            let expect = mat
                .free
                .iter()
                .position(|&d| d == g)
                .map_or(Complex64::new(0.0, 0.0), |i| q[(i, 0)]);
            let err = (out.values[k] - expect).norm();
            assert!(
                err <= 1e-9 * scale,
                "{} at {w}: {} vs {expect}",
                out.label,
                out.values[k]
            );
        }
    }
    let pinned = r.output("node 5 x").unwrap();
    assert!(pinned.values.iter().all(|v| *v == Complex64::new(0.0, 0.0)));
}

/// Spec 8 / ROSS `run_unbalance_response` on the benchmark rotor (node 15, 1e-4 kg m,
/// phase 0, speeds `linspace(0, 2000, 1000)`): the peak of |x| at node 15 is
/// 1.7953947065084123e-4 m at 424.42442442442444 rad/s (peer-bench
/// results-baseline.jsonl, `unbalance_N50`, ROSS 2.3.0). The speed must match exactly
/// (same grid point) and the peak to 1e-6 relative (our matrices equal ROSS's to 1e-9).
/// At speed 0 the response is exactly zero, as in ROSS.
#[test]
fn ross_unbalance_peak_at_node_15() {
    let rotor = benchmark_rotor(50, 1e7, 1e3);
    let speeds = linspace(0.0, 2000.0, 1000);
    let r = unbalance_response(
        &rotor,
        &[Unbalance::new(15, 1e-4, 0.0)],
        &speeds,
        &Probe::translations(15),
    )
    .unwrap();
    let x = r.output("node 15 x").unwrap();
    let (k, peak) = x.peak();
    println!("peak {peak:e} at {} rad/s", speeds[k]);
    assert_eq!(k, 212);
    assert!((speeds[k] - 424.42442442442444).abs() < 1e-9);
    assert!((peak - 1.7953947065084123e-4).abs() <= 1e-6 * 1.7953947065084123e-4);
    assert_eq!(x.values[0], Complex64::new(0.0, 0.0));
}

/// Force convention (ROSS): `f_y = -j f_x`, so an isotropic, axisymmetric rotor
/// whirls forward and circularly: `Y = -j X` at every node (1e-9 relative), the orbit's
/// minor axis equals its major axis and the backward component `|X + jY|` vanishes.
#[test]
fn spec_8_unbalance_isotropic_rotor_whirls_forward_circularly() {
    let rotor = benchmark_rotor(20, 1e7, 1e3);
    let speeds = [300.0, 900.0, 1700.0];
    let probes: Vec<Probe> = (0..=20).flat_map(Probe::translations).collect();
    let r = unbalance_response(&rotor, &[Unbalance::new(6, 2e-4, 0.7)], &speeds, &probes).unwrap();
    for pair in r.outputs.chunks(2) {
        for k in 0..speeds.len() {
            let (x, y) = (pair[0].values[k], pair[1].values[k]);
            assert!((y + J * x).norm() <= 1e-9 * x.norm(), "{x} {y}");
            let (major, minor) = orbit_axes(x, y);
            assert!((major - x.norm()).abs() <= 1e-9 * x.norm());
            assert!((major - minor).abs() <= 1e-9 * x.norm());
        }
    }
}

/// Bad inputs of the unbalance response: a node that does not exist, an empty speed
/// list, a negative speed, no probes, a probe at a missing node, a negative magnitude.
#[test]
fn unbalance_bad_inputs_give_clear_errors() {
    let rotor = benchmark_rotor(10, 1e7, 1e3);
    let p = Probe::translations(3);
    let err =
        unbalance_response(&rotor, &[Unbalance::new(11, 1e-4, 0.0)], &[10.0], &p).unwrap_err();
    assert!(
        matches!(
            err,
            RotorError::NodeOutOfRange {
                node: 11,
                last: 10,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("unbalance 0"), "{err}");
    let u = [Unbalance::new(3, 1e-4, 0.0)];
    let err = unbalance_response(&rotor, &u, &[], &p).unwrap_err();
    assert!(err.to_string().contains("speeds"), "{err}");
    let err = unbalance_response(&rotor, &u, &[-1.0], &p).unwrap_err();
    assert!(err.to_string().contains(">= 0 rad/s"), "{err}");
    let err = unbalance_response(&rotor, &u, &[1.0], &[]).unwrap_err();
    assert!(err.to_string().contains("probe"), "{err}");
    let err = unbalance_response(&rotor, &u, &[1.0], &[Probe::new(12, Direction::X)]).unwrap_err();
    assert!(err.to_string().contains("probe 0"), "{err}");
    let err = unbalance_response(&rotor, &[Unbalance::new(3, -1.0, 0.0)], &[1.0], &p).unwrap_err();
    assert!(err.to_string().contains("magnitude"), "{err}");
    let err = unbalance_response(&rotor, &[], &[1.0], &p).unwrap_err();
    assert!(err.to_string().contains("unbalances"), "{err}");
}

/// ROSS 2.3.0 `run_unbalance_response(node=15, unbalance_magnitude=1e-4,
/// unbalance_phase=0, frequency=[100, 424.42442442442444, 1000, 1500])` on the N = 50
/// benchmark rotor (computed once in the peer-bench Python environment; ROSS DOFs
/// `[x, y, z, alpha, beta, theta]` mapped to ours `[x, y, alpha, beta]`): complex
/// amplitudes at node 15 (x, y, beta) and node 35 (x, alpha), per speed. Tolerance
/// 1e-6 relative to the largest of the listed amplitudes at that speed.
/// One ROSS reference row: node, DOF, `(re, im)` at each of the four speeds.
type RossRow = (usize, Direction, [(f64, f64); 4]);

const ROSS_UNBALANCE: [RossRow; 5] = [
    (
        15,
        Direction::X,
        [
            (2.064719304694691e-06, -3.6338524828949933e-09),
            (-0.00010953863978989948, -0.0001422522685735132),
            (-2.7617515537187493e-06, -1.0611948002824219e-08),
            (-2.531782623496561e-06, -1.9116554387137327e-08),
        ],
    ),
    (
        15,
        Direction::Y,
        [
            (-3.6338524829695884e-09, -2.064719304716726e-06),
            (-0.00014225226857275024, 0.00010953863978954228),
            (-1.0611948003150962e-08, 2.7617515537194294e-06),
            (-1.9116554387130256e-08, 2.531782623496244e-06),
        ],
    ),
    (
        15,
        Direction::Beta,
        [
            (2.6446176922850777e-06, -2.7597460504345805e-09),
            (0.00014882975902584484, 0.00019493747236899421),
            (6.384656319905299e-07, -8.560165733961918e-08),
            (9.480298412888927e-07, -3.463136012565749e-07),
        ],
    ),
    (
        35,
        Direction::X,
        [
            (1.9139249597887173e-06, -3.4526148573339513e-09),
            (0.00010686856664072323, 0.0001422512047436243),
            (3.1391655349213084e-07, 9.195834223515787e-09),
            (1.4812974278097926e-07, 1.480997717097208e-08),
        ],
    ),
    (
        35,
        Direction::Alpha,
        [
            (-3.3430020842028293e-09, -2.848541438416295e-06),
            (-0.00019495183140320898, 0.0001525323814887224),
            (1.899238329373213e-08, 4.096704688081453e-06),
            (3.378731389994136e-08, 4.292853141684675e-06),
        ],
    ),
];

/// The unbalance response against ROSS 2.3.0 numbers ([`ROSS_UNBALANCE`]).
#[test]
fn ross_unbalance_response_values() {
    let rotor = benchmark_rotor(50, 1e7, 1e3);
    let speeds = [100.0, 424.42442442442444, 1000.0, 1500.0];
    let probes: Vec<Probe> = ROSS_UNBALANCE
        .iter()
        .map(|(n, d, _)| Probe::new(*n, *d))
        .collect();
    let r = unbalance_response(&rotor, &[Unbalance::new(15, 1e-4, 0.0)], &speeds, &probes).unwrap();
    for k in 0..speeds.len() {
        let scale = ROSS_UNBALANCE
            .iter()
            .map(|(_, _, v)| Complex64::new(v[k].0, v[k].1).norm())
            .fold(0.0, f64::max);
        for ((_, _, v), out) in ROSS_UNBALANCE.iter().zip(&r.outputs) {
            let expect = Complex64::new(v[k].0, v[k].1);
            let got = out.values[k];
            assert!(
                (got - expect).norm() <= 1e-6 * scale,
                "{} at {}: {got} vs ROSS {expect}",
                out.label,
                speeds[k]
            );
        }
    }
}

/// The AMB benchmark rotor: damping-only supports (`c = 1e3 N s/m`) at both ends,
/// ideal collocated sensors and force actuators at nodes 0 and N, and static-gain
/// controllers `H = k` (N/m), so that the closed loop is exactly the bare rotor on
/// `Support::isotropic(k, c)`.
fn amb_benchmark(
    n: usize,
    k: f64,
    speed: f64,
) -> (Rotor, StructuralModel, ambkit_rotor::ClosedLoop) {
    let rotor = benchmark_rotor(n, 0.0, 1e3);
    let model = StructuralModel::full(&rotor, speed).unwrap();
    let z1 = rotor.node_positions()[n];
    let sensors = [Sensor::ideal("S1", 0.0), Sensor::ideal("S2", z1)];
    let actuators = [
        Actuator::ideal_force("A1", 0.0),
        Actuator::ideal_force("A2", z1),
    ];
    let law = vec![TransferFunction::new(vec![k], vec![1.0]).unwrap()];
    let ctrl: Vec<AxisController> = ["1", "2"]
        .iter()
        .flat_map(|b| {
            ["x", "y"].map(|ax| {
                AxisController::new(
                    &format!("C{b}{ax}"),
                    &format!("S{b}.{ax}"),
                    &format!("A{b}.{ax}"),
                    law.clone(),
                )
            })
        })
        .collect();
    let cl = assemble(&model, &sensors, &actuators, &ctrl).unwrap();
    (rotor, model, cl)
}

/// Spec 8.8 closed-loop unbalance response: with static-gain AMB controllers the
/// closed loop equals the bare rotor on springs, so (a) at the assembly speed and (b)
/// with the gyroscopics following the speed, the closed-loop response equals the
/// banded bare-rotor response (1e-8 relative), and the bearing force signal
/// `A1.x.force` is `-k x(node 0)`.
#[test]
fn spec_8_8_closed_loop_unbalance_equals_bare_rotor() {
    let n = 20;
    let k = 1e7;
    let speed0 = 800.0;
    let (_, model, cl) = amb_benchmark(n, k, speed0);
    let bare = benchmark_rotor(n, k, 1e3);
    let unb = [Unbalance::new(6, 1e-4, 0.3)];
    let probes = [
        Probe::new(0, Direction::X),
        Probe::new(6, Direction::X),
        Probe::new(14, Direction::Y),
    ];
    let at = closed_loop_unbalance_response(
        &model,
        &cl,
        &unb,
        &[0.0, speed0],
        &probes,
        &["A1.x.force"],
        &ClosedLoopUnbalanceOptions::default(),
    )
    .unwrap();
    let reference = unbalance_response(&bare, &unb, &[speed0], &probes).unwrap();
    for (o, r) in at.outputs.iter().zip(&reference.outputs) {
        assert_eq!(o.values[0], Complex64::new(0.0, 0.0));
        let (a, b) = (o.values[1], r.values[0]);
        assert!((a - b).norm() <= 1e-8 * b.norm(), "{}: {a} vs {b}", o.label);
    }
    let force = at.output("A1.x.force").unwrap().values[1];
    let x0 = reference.outputs[0].values[0];
    assert!(
        (force + k * x0).norm() <= 1e-8 * (k * x0).norm(),
        "{force} vs {}",
        -k * x0
    );

    let speeds = [150.0, 420.0, 1300.0];
    let follow = closed_loop_unbalance_response(
        &model,
        &cl,
        &unb,
        &speeds,
        &probes,
        &[],
        &ClosedLoopUnbalanceOptions {
            gyroscopics: Gyroscopics::FollowSpeed,
        },
    )
    .unwrap();
    let reference = unbalance_response(&bare, &unb, &speeds, &probes).unwrap();
    for (o, r) in follow.outputs.iter().zip(&reference.outputs) {
        for kk in 0..speeds.len() {
            let (a, b) = (o.values[kk], r.values[kk]);
            assert!(
                (a - b).norm() <= 1e-8 * b.norm(),
                "{} at {}: {a} vs {b}",
                o.label,
                speeds[kk]
            );
        }
    }
}

/// Issue 5 acceptance: an unstable closed loop asked for an unbalance response gives a
/// clear error that says it is unstable and lists the unstable modes; the same for the
/// sensitivity and the closed-loop compliance. Rotations and unknown signals are errors.
#[test]
fn unstable_closed_loop_unbalance_is_a_clear_error() {
    // negative stiffness: the rotor is pushed off the bearings
    let (_, model, cl) = amb_benchmark(10, -1e6, 0.0);
    let unb = [Unbalance::new(3, 1e-4, 0.0)];
    let err = closed_loop_unbalance_response(
        &model,
        &cl,
        &unb,
        &[100.0],
        &[Probe::new(3, Direction::X)],
        &[],
        &ClosedLoopUnbalanceOptions::default(),
    )
    .unwrap_err();
    let msg = err.to_string();
    println!("{msg}");
    assert!(msg.contains("unstable") && msg.contains("Re >= 0"), "{msg}");
    assert!(msg.contains("1/s (real)") || msg.contains("rad/s"), "{msg}");
    assert!(
        mimo_sensitivity(&cl, &[10.0])
            .unwrap_err()
            .to_string()
            .contains("unstable")
    );
    assert!(
        closed_loop_compliance(&cl, &[10.0])
            .unwrap_err()
            .to_string()
            .contains("unstable")
    );

    let (_, model, cl) = amb_benchmark(10, 1e7, 0.0);
    let err = closed_loop_unbalance_response(
        &model,
        &cl,
        &unb,
        &[100.0],
        &[Probe::new(3, Direction::Alpha)],
        &[],
        &ClosedLoopUnbalanceOptions::default(),
    )
    .unwrap_err();
    assert!(err.to_string().contains("translations"), "{err}");
    let err = closed_loop_unbalance_response(
        &model,
        &cl,
        &unb,
        &[100.0],
        &[],
        &["nothing"],
        &ClosedLoopUnbalanceOptions::default(),
    )
    .unwrap_err();
    assert!(err.to_string().contains("\"nothing\""), "{err}");
    let err = closed_loop_unbalance_response(
        &model,
        &cl,
        &[Unbalance::new(99, 1e-4, 0.0)],
        &[100.0],
        &[Probe::new(3, Direction::X)],
        &[],
        &ClosedLoopUnbalanceOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(err, RotorError::NodeOutOfRange { node: 99, .. }),
        "{err}"
    );
}

/// Spec 8 fig. 8.15 critical speed map, limits against closed forms for a uniform
/// Euler-Bernoulli beam (L = 1 m, d = 50 mm steel, 40 elements, springs at both ends):
/// - soft springs (k = 1e2 N/m, 3e-5 of the beam's 48 EI / L^3): rigid bounce
///   `sqrt(2k/m)` and tilt `sqrt(6k/m)` (I = m L^2 / 12), 1e-4 relative;
/// - stiff springs (k = 1e12 N/m): pinned-pinned `(n pi / L)^2 sqrt(EI / rho A)`,
///   n = 1, 2, 3, 1e-4 relative;
/// - every frequency increases with stiffness.
#[test]
fn spec_8_fig_8_15_critical_speed_map_limits() {
    let steel = Material::steel();
    let (l, d, ne) = (1.0, 0.05, 40);
    let beam = Rotor::builder()
        .shaft((0..ne).map(|_| ShaftElement::euler_bernoulli(l / ne as f64, 0.0, d, steel)))
        .support(Support::isotropic(NodeId(0), 1e7, 0.0))
        .support(Support::isotropic(NodeId(ne), 1e7, 0.0))
        .build()
        .unwrap();
    let map = critical_speed_map(
        &beam,
        &CriticalSpeedMapOptions {
            stiffness_min: 1e2,
            stiffness_max: 1e12,
            points: 21,
            modes: 4,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(map.stiffness.len(), 21);
    assert_eq!(map.bearing_nodes, vec![NodeId(0), NodeId(ne)]);
    let area = PI * d * d / 4.0;
    let ei = steel.young * PI * d.powi(4) / 64.0;
    let m = steel.density * area * l;
    let k0 = map.stiffness[0];
    let hz = |w: f64| w / (2.0 * PI);
    let bounce = hz((2.0 * k0 / m).sqrt());
    let tilt = hz((6.0 * k0 / m).sqrt());
    let f = &map.frequencies_hz;
    println!("soft {} {} vs {bounce} {tilt}", f[0][0], f[1][0]);
    assert!((f[0][0] - bounce).abs() <= 1e-4 * bounce);
    assert!((f[1][0] - tilt).abs() <= 1e-4 * tilt);
    let last = map.stiffness.len() - 1;
    for mode in 1..=3 {
        let w = (mode as f64 * PI / l).powi(2) * (ei / (steel.density * area)).sqrt();
        let got = f[mode - 1][last];
        println!("pinned mode {mode}: {got} vs {}", hz(w));
        assert!((got - hz(w)).abs() <= 1e-4 * hz(w));
    }
    for row in f {
        assert!(row.windows(2).all(|w| w[1] >= w[0] * (1.0 - 1e-12)));
    }
}

/// Bad inputs of the critical speed map: non-positive or reversed stiffness range,
/// too few points, a bearing node that does not exist.
#[test]
fn critical_speed_map_bad_inputs() {
    let rotor = benchmark_rotor(10, 1e7, 1e3);
    let bad = |o: CriticalSpeedMapOptions| critical_speed_map(&rotor, &o).unwrap_err().to_string();
    let d = CriticalSpeedMapOptions::default;
    assert!(
        bad(CriticalSpeedMapOptions {
            stiffness_min: 0.0,
            ..d()
        })
        .contains("stiffness_min")
    );
    assert!(
        bad(CriticalSpeedMapOptions {
            stiffness_min: -1.0,
            ..d()
        })
        .contains("> 0")
    );
    assert!(
        bad(CriticalSpeedMapOptions {
            stiffness_max: 1e4,
            ..d()
        })
        .contains("stiffness_max")
    );
    assert!(bad(CriticalSpeedMapOptions { points: 1, ..d() }).contains("points"));
    assert!(bad(CriticalSpeedMapOptions { modes: 0, ..d() }).contains("modes"));
    let msg = bad(CriticalSpeedMapOptions {
        bearing_nodes: vec![NodeId(11)],
        ..d()
    });
    assert!(msg.contains("node 11") || msg.contains("11"), "{msg}");
}

/// Spec 8.15-8.16 fig. 8.19 bandwidth sweep on the pinned beam (spec 8.15.2 controller,
/// 2 % modal damping): a low roll-off pole destabilizes the loop, a high one does not;
/// the bisected boundary is bracketed to 1e-6 relative and the closed loop is unstable
/// just below and stable just above it (re-evaluated here). `with_rolloff` adds one
/// state per controller.
#[test]
fn spec_8_16_bandwidth_sweep_finds_the_stability_boundary() {
    let beam = PinnedBeam::new(DIAMETER_MODELLED, 0.02, 0.5);
    let model = beam.model().unwrap();
    let mut law = printed_interlacing_repair_2_0().unwrap();
    law.push(printed_pid_sum().unwrap());
    let ctrl = beam.controllers(&law);
    let build = |hz: f64| {
        assemble(
            &model,
            &[beam.sensor()],
            &[beam.actuator()],
            &with_rolloff(&ctrl, hz)?,
        )
    };
    let base = assemble(&model, &[beam.sensor()], &[beam.actuator()], &ctrl).unwrap();
    assert_eq!(
        build(1e3).unwrap().system.states(),
        base.system.states() + 2
    );
    let sweep = bandwidth_sweep(
        build,
        &BandwidthSweepOptions {
            pole_min_hz: 50.0,
            pole_max_hz: 1e6,
            points: 25,
            modes: 4,
            tolerance: 1e-6,
        },
    )
    .unwrap();
    for p in &sweep.points {
        println!(
            "{:12.2} Hz max re {:12.4} stable {} lead {:?}",
            p.pole_hz,
            p.max_real,
            p.stable,
            p.leading.first()
        );
        assert_eq!(p.leading.len(), 4);
        assert!(p.leading.windows(2).all(|w| w[0].real >= w[1].real));
    }
    assert!(!sweep.points[0].stable);
    assert!(sweep.points.last().unwrap().stable);
    assert!(!sweep.boundaries.is_empty());
    let b = sweep.boundaries.last().unwrap();
    println!("boundary {b:?}");
    assert!(b.stable_above);
    assert!(b.bracket_hz[1] / b.bracket_hz[0] - 1.0 <= 1e-6);
    let eig_max = |hz: f64| {
        let cl = assemble(
            &model,
            &[beam.sensor()],
            &[beam.actuator()],
            &with_rolloff(&ctrl, hz).unwrap(),
        )
        .unwrap();
        cl.eigen_table().unwrap().stable
    };
    assert!(!eig_max(b.bracket_hz[0]));
    assert!(eig_max(b.bracket_hz[1]));
    assert!(
        b.critical_root.real < 0.0 && b.critical_root.real.abs() < 1.0,
        "{b:?}"
    );
    let bad = bandwidth_sweep(
        |_| Err(RotorError::NoShaft),
        &BandwidthSweepOptions {
            pole_min_hz: -1.0,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(bad.to_string().contains("pole_min_hz"), "{bad}");
}

/// API 617 plant compliance (rotor only, loops open) at the bearings equals
/// `r^T Z(w)^-1 r` by a dense solve of the structural model (1e-9 relative); the
/// closed-loop compliance with static-gain AMBs equals the bare rotor's receptance on
/// springs (1e-8).
#[test]
fn api_617_plant_and_closed_loop_compliance() {
    let n = 20;
    let (rotor, model, cl) = amb_benchmark(n, 1e7, 0.0);
    let actuators = [
        Actuator::new(
            "A1",
            0.0,
            1.0,
            50.0,
            3e5,
            ambkit_rotor::Dynamics::first_order_hz(2e3),
        ),
        Actuator::ideal_force("A2", rotor.node_positions()[n]),
    ];
    let freqs = [5.0, 37.0, 120.0, 400.0];
    let open = plant_compliance(&model, &actuators, &freqs).unwrap();
    assert!(!open.closed_loop);
    assert_eq!(
        open.axes
            .iter()
            .map(|a| a.axis.as_str())
            .collect::<Vec<_>>(),
        ["A1.x", "A1.y", "A2.x", "A2.y"]
    );
    let receptance = |r: &Rotor, node: usize, local: usize, w: f64| {
        let mat = r.matrices(0.0).unwrap();
        let nn = mat.free.len();
        let z = Mat::from_fn(nn, nn, |i, j| {
            Complex64::new(mat.k[(i, j)] - w * w * mat.m[(i, j)], w * mat.c[(i, j)])
        });
        let mut f = Mat::<Complex64>::zeros(nn, 1);
        f[(4 * node + local, 0)] = Complex64::new(1.0, 0.0);
        z.partial_piv_lu().solve(&f)[(4 * node + local, 0)]
    };
    for (a, (node, local)) in open.axes.iter().zip([(0, 0), (0, 1), (n, 0), (n, 1)]) {
        for (k, &f) in freqs.iter().enumerate() {
            let g = receptance(&rotor, node, local, 2.0 * PI * f);
            assert!(
                (a.values[k] - g).norm() <= 1e-9 * g.norm(),
                "{} {f}: {} vs {g}",
                a.axis,
                a.values[k]
            );
            assert!((a.magnitude[k] - g.norm()).abs() <= 1e-9 * g.norm());
        }
    }
    let closed = closed_loop_compliance(&cl, &freqs).unwrap();
    assert!(closed.closed_loop);
    let bare = benchmark_rotor(n, 1e7, 1e3);
    for (k, &f) in freqs.iter().enumerate() {
        let g = receptance(&bare, 0, 0, 2.0 * PI * f);
        let v = closed.axes[0].values[k];
        assert!((v - g).norm() <= 1e-8 * g.norm(), "{f}: {v} vs {g}");
    }
    assert!(plant_compliance(&model, &[], &freqs).is_err());
    assert!(plant_compliance(&model, &actuators, &[]).is_err());
    assert!(plant_compliance(&model, &actuators, &[-1.0]).is_err());
}

/// ISO 14839-3 MIMO sensitivity: on the benchmark AMB rotor (two bearings, PD with
/// roll-off, speed 1000 rad/s so the planes are gyroscopically coupled),
/// `sigma_max(S)` equals the largest singular value of `(I + H G)^-1` built from the
/// open-loop plant `G` (actuator force to sensor, loops open) and the controller laws
/// `H`, at 5 frequencies: by the direct method to 1e-9 and by the default Hessenberg
/// method to 1e-6, both relative to `max(1, sigma_max)` (`S = I + C (jwI - A)^-1 B`
/// carries rounding relative to the identity; on this stiff FE closed loop the
/// Hessenberg response agrees with the direct one to about 1e-7). sigma_max bounds every
/// diagonal entry; the zone is that of the peak. On the decoupled pinned beam
/// sigma_max at the SISO peak frequency equals the peak of `ClosedLoop::sensitivity`
/// (1e-6), and the grid peak is within 1e-2 of it (4000-point grid).
#[test]
fn iso_14839_3_mimo_sensitivity() {
    let n = 20;
    let rotor = benchmark_rotor(n, 0.0, 0.0);
    let model = StructuralModel::full(&rotor, 1000.0).unwrap();
    let z1 = rotor.node_positions()[n];
    let sensors = [Sensor::ideal("S1", 0.0), Sensor::ideal("S2", z1)];
    let actuators = [
        Actuator::ideal_force("A1", 0.0),
        Actuator::ideal_force("A2", z1),
    ];
    let law = vec![pd(1e7, 2e-4, 2e-5).unwrap()];
    let mut ctrl = Vec::new();
    for b in ["1", "2"] {
        for ax in ["x", "y"] {
            ctrl.push(AxisController::new(
                &format!("C{b}{ax}"),
                &format!("S{b}.{ax}"),
                &format!("A{b}.{ax}"),
                law.clone(),
            ));
        }
    }
    let cl = assemble(&model, &sensors, &actuators, &ctrl).unwrap();
    let freqs: Vec<f64> = (0..400)
        .map(|k| 10f64.powf(0.5 + 3.5 * k as f64 / 399.0))
        .collect();
    let s = mimo_sensitivity(&cl, &freqs).unwrap();
    println!("peak {} at {} Hz zone {:?}", s.peak, s.peak_hz, s.zone);
    assert_eq!(s.axes, ["A1.x", "A1.y", "A2.x", "A2.y"]);
    assert_eq!(s.zone, iso_14839_zone(s.peak));
    for (k, sm) in s.sigma_max.iter().enumerate() {
        for d in &s.diagonal {
            assert!(d[k] <= sm * (1.0 + 1e-12));
        }
    }
    let open = assemble(&model, &sensors, &actuators, &[]).unwrap();
    let names = open.system.names().clone();
    for &f in &[3.0, 21.0, 77.0, 150.0, 900.0] {
        let jw = Complex64::new(0.0, 2.0 * PI * f);
        let g_all = evaluate(&open.system, jw).unwrap();
        let axes = ["1.x", "1.y", "2.x", "2.y"];
        let g = Mat::from_fn(4, 4, |i, j| {
            let o = names.output_index(&format!("S{}", axes[i])).unwrap();
            let inp = names.input_index(&format!("A{}.f", axes[j])).unwrap();
            g_all[(o, inp)]
        });
        let h = law[0].eval(jw).unwrap();
        let ihg = Mat::from_fn(4, 4, |i, j| {
            Complex64::new(if i == j { 1.0 } else { 0.0 }, 0.0) + h * g[(i, j)]
        });
        let eye = Mat::from_fn(4, 4, |i, j| {
            Complex64::new(if i == j { 1.0 } else { 0.0 }, 0.0)
        });
        let sm = ihg.partial_piv_lu().solve(&eye);
        let expect = sm.singular_values().unwrap()[0];
        let got = mimo_sensitivity(&cl, &[f]).unwrap().sigma_max[0];
        let direct = mimo_sensitivity_with(
            &cl,
            &[f],
            &FrequencyOptions {
                method: FrequencyMethod::Direct,
            },
        )
        .unwrap()
        .sigma_max[0];
        println!("{f} Hz: {got} (direct {direct}) vs {expect}");
        assert!(
            (direct - expect).abs() <= 1e-9 * expect.max(1.0),
            "{f} Hz: direct {direct} vs {expect}"
        );
        assert!(
            (got - expect).abs() <= 1e-6 * expect.max(1.0),
            "{f} Hz: {got} vs {expect}"
        );
    }

    let beam = PinnedBeam::new(DIAMETER_MODELLED, 0.02, 0.5);
    let mut law = printed_interlacing_repair_2_0().unwrap();
    law.push(printed_pid_sum().unwrap());
    let cl = beam.closed_loop(&law).unwrap();
    let siso = cl.sensitivity("A.x").unwrap();
    let freqs: Vec<f64> = (0..4000)
        .map(|k| 10f64.powf(-1.0 + 5.0 * k as f64 / 3999.0))
        .collect();
    let mimo = mimo_sensitivity(&cl, &freqs).unwrap();
    println!(
        "siso {} at {} Hz, mimo {} at {} Hz",
        siso.peak, siso.peak_hz, mimo.peak, mimo.peak_hz
    );
    assert!(mimo.peak <= siso.peak * (1.0 + 1e-9));
    assert!((mimo.peak - siso.peak).abs() <= 1e-2 * siso.peak);
    let at_peak = mimo_sensitivity(&cl, &[siso.peak_hz]).unwrap().sigma_max[0];
    assert!(
        (at_peak - siso.peak).abs() <= 1e-6 * siso.peak,
        "{at_peak} vs {}",
        siso.peak
    );
}
