//! Closed-loop AMB systems (issue 5 part 3; spec 8.3-8.8, 8.13-8.15) on the pinned beam
//! of spec 8.13.1/8.15.1 (1 inch diameter: see `ambkit_rotor::pinned_beam`).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::print_stdout,
    reason = "tests"
)]

use ambkit_lti::freqresp::{FrequencyMethod, FrequencyOptions, frequency_response};
use ambkit_rotor::closed_loop::pole_zero_table;
use ambkit_rotor::controller::{pade_delay, pd, pole_zero_pair};
use ambkit_rotor::pinned_beam::{
    DIAMETER_MODELLED, DIAMETER_PRINTED, PinnedBeam, interlacing_repair,
    printed_interlacing_repair_0_5, printed_interlacing_repair_2_0, printed_pid_expanded,
    printed_pid_sum,
};
use ambkit_rotor::{
    Actuator, AxisController, IsoZone, Plane, RotorError, Sensor, assemble, iso_14839_zone,
};

fn violations(sensor: f64, damping: f64) -> Vec<usize> {
    let beam = PinnedBeam::new(DIAMETER_MODELLED, damping, sensor);
    let t = pole_zero_table(
        &beam.model().unwrap(),
        &beam.actuator(),
        &beam.sensor(),
        Plane::Xz,
    )
    .unwrap();
    for r in &t.rows {
        println!("{:?} {:10.2} Hz {:?} %", r.kind, r.hz, r.damping_percent);
    }
    t.violations.iter().map(|v| v.mode).collect()
}

/// Spec 8.14.3: sensor at 50 cm, modes 2 and 6 violate the interlacing.
#[test]
fn spec_8_14_3_sensor_50cm_violates_modes_2_and_6() {
    assert_eq!(violations(0.50, 0.005), vec![2, 6]);
    assert_eq!(violations(0.50, 0.02), vec![2, 6]);
}

/// Spec 8.14.2: sensor at 40 cm, mode 5 violates the interlacing.
#[test]
fn spec_8_14_2_sensor_40cm_violates_mode_5() {
    assert_eq!(violations(0.40, 0.005), vec![5]);
}

/// Spec 8.13.1: collocated sensor, no violation (the residues are squares).
#[test]
fn spec_8_13_1_collocated_is_interlaced() {
    assert!(violations(0.45, 0.005).is_empty());
}

/// Spec 8.13.1 Table 8.1 layout: 6 poles (rigid pair at 0 Hz plus 5 flexible pairs)
/// and the second and sixth modes bracketed by the repair pairs of 8.15.1.
#[test]
fn spec_8_15_1_table_8_1_and_diameter_finding() {
    let beam = PinnedBeam::new(DIAMETER_MODELLED, 0.005, 0.5);
    let t = pole_zero_table(
        &beam.model().unwrap(),
        &beam.actuator(),
        &beam.sensor(),
        Plane::Xz,
    )
    .unwrap();
    let v: Vec<f64> = t.violations.iter().map(|v| v.hz).collect();
    println!("violations hz {v:?}");
    assert!(v[0] > 280.0 && v[0] < 320.0, "mode 2 at {} Hz", v[0]);
    assert!(v[1] > 3500.0 && v[1] < 3900.0, "mode 6 at {} Hz", v[1]);
    // with the printed 1 cm the same modes miss the repair bands
    let small = PinnedBeam::new(DIAMETER_PRINTED, 0.005, 0.5);
    let ts = pole_zero_table(
        &small.model().unwrap(),
        &small.actuator(),
        &small.sensor(),
        Plane::Xz,
    )
    .unwrap();
    println!("1 cm violations {:?}", ts.violations);
    assert!(ts.violations[0].hz < 200.0);
}

fn verdict(damping: f64, law: &[ambkit_lti::TransferFunction]) -> bool {
    let beam = PinnedBeam::new(DIAMETER_MODELLED, damping, 0.5);
    let cl = beam.closed_loop(law).unwrap();
    let t = cl.eigen_table().unwrap();
    println!("damping {damping}: stable {}", t.stable);
    for r in &t.real {
        println!("  real {:12.4}", r.exponent);
    }
    for c in &t.complex {
        println!(
            "  {:12.4} {:12.4} {:8.4} {:10.2}",
            c.real, c.imaginary, c.log_dec, c.frequency
        );
    }
    t.stable
}

/// Spec 8.15.1 (Table 8.3) and 8.15.2 (Table 8.4): the printed controller
/// `H_ir H_PID` stabilizes the beam with the 50 cm sensor at 0.5 % and at 2 % damping;
/// without the interlacing repair the same PID does not (spec 8.14.4). Exact verdicts,
/// no tolerance.
#[test]
fn spec_8_15_printed_controller_stability() {
    let mut law = printed_interlacing_repair_0_5().unwrap();
    law.push(printed_pid_sum().unwrap());
    assert!(verdict(0.005, &law));
    let mut law = printed_interlacing_repair_0_5().unwrap();
    law.push(printed_pid_expanded().unwrap());
    assert!(verdict(0.005, &law));
    let mut law = printed_interlacing_repair_2_0().unwrap();
    law.push(printed_pid_sum().unwrap());
    assert!(verdict(0.02, &law));
    let mut law = interlacing_repair(0.005).unwrap();
    law.push(printed_pid_sum().unwrap());
    assert!(verdict(0.005, &law));
    assert!(!verdict(0.005, &[printed_pid_sum().unwrap()]));
}

/// Spec 8.15.1: the printed H_ir is unit-DC-gain pole/zero pairs at 280/320 and
/// 3500/3900 Hz whose middle coefficients are `zeta w`, half of `2 zeta w` (1e-4 rel,
/// the print has 5 digits).
#[test]
fn spec_8_15_1_printed_repair_has_half_damping() {
    let printed = printed_interlacing_repair_0_5().unwrap();
    let exact = interlacing_repair(0.0025).unwrap();
    for (p, e) in printed.iter().zip(&exact) {
        let (pn, en) = (p.numerator().coeffs(), e.numerator().coeffs());
        let (pd_, ed) = (p.denominator().coeffs(), e.denominator().coeffs());
        for (a, b) in pn.iter().zip(en).chain(pd_.iter().zip(ed)) {
            assert!((a - b).abs() <= 1e-4 * b.abs(), "{a} vs {b}");
        }
    }
}

/// Spec 8.8/8.11.1: the frequency response of the assembled closed loop by the modal
/// method equals a direct solve to 1e-9 relative, for every channel. Identical x and
/// y planes give exactly repeated eigenvalues: the modal form keeps each such
/// cluster as one small block (ambkit-lti's cluster handling).
#[test]
fn spec_8_8_modal_frequency_response_equals_direct() {
    let beam = PinnedBeam::new(DIAMETER_MODELLED, 0.005, 0.5);
    let mut law = printed_interlacing_repair_0_5().unwrap();
    law.push(printed_pid_sum().unwrap());
    let cl = assemble(
        &beam.model().unwrap(),
        &[beam.sensor()],
        &[beam.actuator()],
        &beam.controllers(&law),
    )
    .unwrap();
    let omega: Vec<f64> = (0..200)
        .map(|k| 10f64.powf(0.5 + 4.0 * k as f64 / 199.0))
        .collect();
    let run =
        |method| frequency_response(&cl.system, &omega, &FrequencyOptions { method }).unwrap();
    let (m, d) = (run(FrequencyMethod::Modal), run(FrequencyMethod::Direct));
    let scale = d.values.iter().map(|v| v.norm()).fold(0.0, f64::max);
    for (a, b) in m.values.iter().zip(&d.values) {
        assert!((a - b).norm() <= 1e-9 * scale.max(b.norm()), "{a} vs {b}");
    }
}

/// The automatically chosen frequency-response method on the closed loop with
/// identical x and y planes (exactly repeated eigenvalues, whose QR eigenvectors are
/// inaccurate): Auto must detect that and still match a direct solve to 1e-9.
#[test]
fn spec_8_8_auto_frequency_response_equals_direct_with_repeated_eigenvalues() {
    let beam = PinnedBeam::new(DIAMETER_MODELLED, 0.005, 0.5);
    let mut law = printed_interlacing_repair_0_5().unwrap();
    law.push(printed_pid_sum().unwrap());
    let cl = assemble(
        &beam.model().unwrap(),
        &[beam.sensor()],
        &[beam.actuator()],
        &beam.controllers(&law),
    )
    .unwrap();
    let omega: Vec<f64> = (0..200)
        .map(|k| 10f64.powf(0.5 + 4.0 * k as f64 / 199.0))
        .collect();
    let run =
        |method| frequency_response(&cl.system, &omega, &FrequencyOptions { method }).unwrap();
    let (auto, direct) = (run(FrequencyMethod::Auto), run(FrequencyMethod::Direct));
    let scale = direct.values.iter().map(|v| v.norm()).fold(0.0, f64::max);
    for (a, b) in auto.values.iter().zip(&direct.values) {
        assert!(
            (a - b).norm() <= 1e-9 * scale.max(b.norm()),
            "{a} vs {b} ({:?})",
            auto.method
        );
    }
    // Forcing the modal method is an error here, never a wrong answer.
    let forced = frequency_response(
        &cl.system,
        &omega,
        &FrequencyOptions {
            method: FrequencyMethod::Modal,
        },
    );
    if let Ok(r) = forced {
        for (a, b) in r.values.iter().zip(&direct.values) {
            assert!(
                (a - b).norm() <= 1e-9 * scale.max(b.norm()),
                "forced modal {a} vs {b}"
            );
        }
    }
}

/// ISO 14839-3 zones and the sensitivity of the pinned beam's x axis with the y loop
/// closed: S = 1/(1 + L) checked against the SISO loop at one frequency (1e-9).
#[test]
fn iso_14839_3_sensitivity_zone() {
    assert_eq!(iso_14839_zone(2.9), IsoZone::A);
    assert_eq!(iso_14839_zone(3.0), IsoZone::B);
    assert_eq!(iso_14839_zone(4.5), IsoZone::C);
    assert_eq!(iso_14839_zone(5.0), IsoZone::D);
    let beam = PinnedBeam::new(DIAMETER_MODELLED, 0.02, 0.5);
    let mut law = printed_interlacing_repair_2_0().unwrap();
    law.push(printed_pid_sum().unwrap());
    let cl = beam.closed_loop(&law).unwrap();
    let s = cl.sensitivity("A.x").unwrap();
    println!("peak {} at {} Hz zone {:?}", s.peak, s.peak_hz, s.zone);
    assert!(s.peak >= 1.0);
    assert_eq!(s.zone, iso_14839_zone(s.peak));
    // L(jw) = H(jw) G(jw) from the open-loop plant
    let w = 2.0 * std::f64::consts::PI * 100.0;
    let jw = ambkit_rotor::Complex64::new(0.0, w);
    let g =
        ambkit_lti::freqresp::evaluate(&cl.channel("A.x.f", "S.x.w").unwrap(), jw).unwrap()[(0, 0)];
    // closed-loop G_cl = G/(1+L) and S = 1/(1+L): so G_open = G_cl / S
    let sv = ambkit_lti::freqresp::evaluate(&s.system, jw).unwrap()[(0, 0)];
    let h: ambkit_rotor::Complex64 = law.iter().map(|f| f.eval(jw).unwrap()).product();
    let g_open = g / sv;
    let expect = 1.0 / (1.0 + h * g_open);
    assert!((expect - sv).norm() <= 1e-9 * sv.norm());
}

/// Bad inputs (issue 5 acceptance): a sensor outside the rotor and a controller whose
/// input names nothing give errors naming the component.
#[test]
fn bad_inputs_name_the_component() {
    let beam = PinnedBeam::new(DIAMETER_MODELLED, 0.005, 0.5);
    let model = beam.model().unwrap();
    let law = vec![pd(9e6, 0.00186, 0.000124).unwrap()];
    let far = Sensor::ideal("far", 0.75);
    let err = assemble(&model, &[far], &[beam.actuator()], &[]).unwrap_err();
    assert!(matches!(err, RotorError::Component { .. }));
    let msg = err.to_string();
    assert!(
        msg.contains("sensor \"far\"") && msg.contains("outside the rotor"),
        "{msg}"
    );
    let ctrl = AxisController::new("C1", "nothing.x", "A.x", law.clone());
    let err = assemble(&model, &[beam.sensor()], &[beam.actuator()], &[ctrl]).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("controller \"C1\"") && msg.contains("nothing.x"),
        "{msg}"
    );
    let act = Actuator::ideal_force("A", -0.1);
    let err = assemble(&model, &[beam.sensor()], &[act], &[]).unwrap_err();
    assert!(err.to_string().contains("actuator \"A\""), "{err}");
}

/// Spec 8.5/8.3: amplifier and sensor bandwidths add their states to the eigenproblem;
/// a Pade delay and pole/zero pair have unit DC gain.
#[test]
fn spec_8_5_component_states_in_eigenproblem() {
    use ambkit_rotor::Dynamics;
    let beam = PinnedBeam::new(DIAMETER_MODELLED, 0.005, 0.45);
    let model = beam.model().unwrap();
    let s = Sensor::ideal("S", 0.45).with_dynamics(1.0, Dynamics::second_order_hz(20e3, 0.7));
    let a = Actuator::new("A", 0.45, 1.0, 1.0, 0.0, Dynamics::first_order_hz(10e3));
    let c = beam.controllers(&[pd(9e6, 0.00186, 0.000124).unwrap()]);
    let cl = assemble(&model, &[s], &[a], &c).unwrap();
    // rotor 2 x 12, sensor 2 x 2, actuator 2 x 1, controller 2 x 1
    assert_eq!(cl.system.states(), 24 + 4 + 2 + 2);
    assert_eq!(
        cl.eigen_table().unwrap().real.len() + 2 * cl.eigen_table().unwrap().complex.len(),
        32
    );
    assert!((pade_delay(1e-4, 3).unwrap().dc_gain().unwrap() - 1.0).abs() < 1e-12);
    assert!(
        (pole_zero_pair(280.0, 0.01, 320.0, 0.01)
            .unwrap()
            .dc_gain()
            .unwrap()
            - 1.0)
            .abs()
            < 1e-12
    );
}

// ---------------------------------------------------------------------------------
// The ROSS comparison mode: AMBs reduced to equivalent stiffness and damping
// (`ambkit_rotor::equivalent`).

/// ROSS 2.3.0 `MagneticBearingElement` of peer-bench README section 5 (`amb_bearing`):
/// g0 = 0.5 mm, i0 = 2 A, ag = 6e-4 m^2, nw = 200, alpha = 0.39269908, k_amp = 1,
/// k_sense = 1e4, kp = 5, kd = 5e-4, ki = 0, n_f = 1e4. Numbers from the harness
/// results (`results-baseline.jsonl`, `amb_bearing`, `results_summary`).
mod ross_amb {
    pub const G0: f64 = 0.5e-3;
    pub const I0: f64 = 2.0;
    pub const AG: f64 = 6e-4;
    pub const NW: f64 = 200.0;
    #[allow(
        clippy::approx_constant,
        reason = "ROSS's literal argument, not pi / 8"
    )]
    pub const ALPHA: f64 = 0.392_699_08;
    pub const K_SENSE: f64 = 1e4;
    pub const KP: f64 = 5.0;
    pub const KD: f64 = 5e-4;
    pub const N_F: f64 = 1e4;
    /// `ks` and `ki`.
    pub const KS: f64 = -891_633.608_964_617_4;
    pub const KI: f64 = 222.908_402_241_154_36;
    /// `k_eq`, `c_eq` at the first and last of ROSS's default `logspace(0, 4)` frequencies.
    pub const K_EQ_1: f64 = 10_253_786.614_547_301;
    pub const K_EQ_1E4: f64 = 15_826_496.559_121_957;
    pub const C_EQ_1: f64 = 1_114.542_000_060_352;
    pub const C_EQ_1E4: f64 = 557.271_005_602_886;
    /// `run_modal(speed, num_modes=16)` of the N = 50 benchmark rotor with two such
    /// bearings: the lateral modes (ROSS's 5th mode, 707.055 rad/s, is torsional).
    pub const WD_0: [f64; 7] = [
        126.088_544_625_092_23,
        126.088_544_673_190_58,
        420.564_246_746_810_97,
        420.564_246_747_734_2,
        1_362.565_980_090_961_6,
        1_362.565_980_846_320_6,
        1_906.469_077_839_739_6,
    ];
    pub const LOG_DEC_0: [f64; 7] = [
        0.002_792_892_920_365_277_4,
        0.002_792_892_922_859_23,
        0.019_589_053_195_838_098,
        0.019_589_053_311_544_733,
        0.131_280_898_750_189_22,
        0.131_280_898_441_179_82,
        0.229_390_844_549_509_3,
    ];
    pub const WD_1000: [f64; 7] = [
        118.025_525_024_954_45,
        133.635_054_791_172_56,
        410.593_217_778_299,
        428.896_134_651_512_06,
        959.702_095_606_479_5,
        1_473.339_595_030_536_7,
        1_838.950_291_533_316_2,
    ];
    pub const LOG_DEC_1000: [f64; 7] = [
        0.002_054_869_633_500_873_3,
        0.003_401_132_644_949_920_6,
        0.020_965_485_629_519_182,
        0.017_402_713_966_202_94,
        0.077_365_620_797_732_75,
        0.092_693_934_886_447_52,
        0.242_799_701_097_096_73,
    ];
}

/// ROSS's controller `kp + kd s / (1 + s / n_f)` as one transfer function.
fn ross_law() -> ambkit_rotor::ControlLaw {
    use ross_amb::*;
    ambkit_rotor::ControlLaw::Factors(vec![
        ambkit_lti::TransferFunction::new(vec![KD + KP / N_F, KP], vec![1.0 / N_F, 1.0]).unwrap(),
    ])
}

/// A static AMB with ROSS's gains.
fn ross_components() -> (Sensor, Actuator) {
    use ross_amb::*;
    let (k_i, k_x) = ambkit_rotor::ross_actuator_gains(G0, I0, AG, NW, ALPHA).unwrap();
    (
        Sensor::ideal("S", 0.0).with_dynamics(K_SENSE, ambkit_rotor::Dynamics::Static),
        Actuator::new("A", 0.0, 1.0, k_i, k_x, ambkit_rotor::Dynamics::Static),
    )
}

/// The peer-bench benchmark rotor (README section 4) with `n` elements and no supports.
fn bare_benchmark_rotor(n: usize) -> ambkit_rotor::Rotor {
    use ambkit_rotor::{DiskElement, Material, NodeId, Rotor, ShaftElement};
    let steel = Material::steel();
    let le = 1.5 / n as f64;
    let disk = |node| DiskElement::from_geometry(NodeId(node), &steel, 0.07, 0.05, 0.28);
    Rotor::builder()
        .shaft((0..n).map(|_| ShaftElement::new(le, 0.0, 0.05, steel)))
        .disk(disk(3 * n / 10))
        .disk(disk(7 * n / 10))
        .build()
        .unwrap()
}

/// ROSS `MagneticBearingElement`: the actuator gains `ki`, `ks` to 1e-14 and the
/// equivalent `k_eq`, `c_eq` at 1 and 1e4 rad/s to 1e-12 relative (both are the same
/// closed form; ROSS evaluates the controller with python-control).
#[test]
fn ross_magnetic_bearing_equivalent_coefficients() {
    use ross_amb::*;
    let (k_i, k_x) = ambkit_rotor::ross_actuator_gains(G0, I0, AG, NW, ALPHA).unwrap();
    assert!((k_i - KI).abs() <= 1e-14 * KI, "ki {k_i} vs {KI}");
    assert!((-k_x - KS).abs() <= 1e-14 * KS.abs(), "ks {} vs {KS}", -k_x);
    let (sensor, actuator) = ross_components();
    let law = ross_law();
    for (w, k, c) in [(1.0, K_EQ_1, C_EQ_1), (1e4, K_EQ_1E4, C_EQ_1E4)] {
        let e = ambkit_rotor::equivalent_coefficients(&sensor, &actuator, &law, w).unwrap();
        assert!(
            (e.stiffness - k).abs() <= 1e-12 * k,
            "k({w}) {} vs {k}",
            e.stiffness
        );
        assert!(
            (e.damping - c).abs() <= 1e-12 * c,
            "c({w}) {} vs {c}",
            e.damping
        );
    }
    assert!(ambkit_rotor::equivalent_coefficients(&sensor, &actuator, &law, 0.0).is_err());
    assert!(ambkit_rotor::ross_actuator_gains(0.0, I0, AG, NW, ALPHA).is_err());
}

/// `k = Re G(j w)`, `c = Im G(j w) / w` with amplifier and sensor dynamics against the
/// formula `G = a / (jw + a) (K_a K_i K_s w_s^2 / (w_s^2 - w^2 + 2 j z w_s w) H(jw) - K_x)`
/// written out by hand, `H` a PD with roll-off (1e-12 relative).
#[test]
fn equivalent_coefficients_with_dynamics_match_the_closed_form() {
    use ambkit_rotor::Dynamics;
    let (a, ws, z) = (
        2.0 * std::f64::consts::PI * 1500.0,
        2.0 * std::f64::consts::PI * 5000.0,
        0.7,
    );
    let (k_a, k_i, k_x, k_s) = (0.8, 150.0, 6e5, 8e3);
    let (kp, tz, tp) = (4.0, 1.2e-3, 1.0e-4);
    let sensor =
        Sensor::ideal("S", 0.0).with_dynamics(k_s, Dynamics::SecondOrder { omega: ws, zeta: z });
    let actuator = Actuator::new("A", 0.0, k_a, k_i, k_x, Dynamics::FirstOrder { a });
    let law = ambkit_rotor::ControlLaw::Factors(vec![pd(kp, tz, tp).unwrap()]);
    for w in [3.0, 150.0, 1200.0, 9000.0] {
        let jw = ambkit_rotor::Complex64::new(0.0, w);
        let h = kp * (tz * jw + 1.0) / (tp * jw + 1.0);
        let fs = ws * ws / (ws * ws - w * w + 2.0 * z * ws * jw);
        let g = a / (jw + a) * (k_a * k_i * k_s * fs * h - k_x);
        let e = ambkit_rotor::equivalent_coefficients(&sensor, &actuator, &law, w).unwrap();
        assert!(
            (e.stiffness - g.re).abs() <= 1e-12 * g.norm(),
            "k({w}) {} vs {}",
            e.stiffness,
            g.re
        );
        assert!(
            (e.damping - g.im / w).abs() <= 1e-12 * g.norm() / w,
            "c({w}) {} vs {}",
            e.damping,
            g.im / w
        );
    }
}

/// The N = 50 benchmark rotor on two ROSS magnetic bearings (README section 5): the
/// lateral damped modes of the equivalent-bearing rotor at 0 and 1000 rad/s against
/// ROSS's `run_modal`. ROSS evaluates the bearing through a smoothing spline fitted to
/// its 50 tabulated points; the harness recorded the spline's K and C at both speeds.
/// With those exact coefficients (plain isotropic supports) the modes agree as for the
/// bare rotor (wd 1e-8, log dec 1e-5: ROSS's ARPACK run-to-run noise). With ambkit's
/// closed form tabulated at the speeds (the 1 rad/s value held at 0), C differs from
/// the spline by -1.5e-4 at 0 and +7.4e-4 at 1000 rad/s, K by under 5e-7: the log decs
/// follow C (tolerance 1e-3) and wd moves by up to 7e-6 (tolerance 1e-5).
#[test]
fn equivalent_bearing_rotor_matches_ross_magnetic_bearing_rotor() {
    let (sensor, actuator) = ross_components();
    let n = 50;
    let bearings: Vec<_> = [0, n]
        .iter()
        .map(|&node| ambkit_rotor::EquivalentBearing {
            node: ambkit_rotor::NodeId(node),
            sensor: sensor.clone(),
            actuator: actuator.clone(),
            law: ross_law(),
        })
        .collect();
    let speeds = [1.0, 250.0, 500.0, 750.0, 1000.0, 1500.0, 2000.0];
    let rotor =
        ambkit_rotor::equivalent_rotor(&bare_benchmark_rotor(n), &bearings, &speeds).unwrap();
    let opts = ambkit_rotor::DampedModeOptions {
        count: 7,
        ..Default::default()
    };
    // ROSS's spline values of the bearing K (N/m) and C (N s/m) at 0 and 1000 rad/s.
    let spline = [
        (0.0, 10_253_786.516_264_418, 1_114.712_383_643_453),
        (1000.0, 10_364_135.490_212_215, 1_102.694_472_452_562_2),
    ];
    for (speed, k, c) in spline {
        let exact = ambkit_rotor::Rotor::builder()
            .shaft(bare_benchmark_rotor(n).shaft().iter().cloned())
            .disk(bare_benchmark_rotor(n).disks()[0].clone())
            .disk(bare_benchmark_rotor(n).disks()[1].clone())
            .support(ambkit_rotor::Support::isotropic(
                ambkit_rotor::NodeId(0),
                k,
                c,
            ))
            .support(ambkit_rotor::Support::isotropic(
                ambkit_rotor::NodeId(n),
                k,
                c,
            ))
            .build()
            .unwrap();
        let (wd, ld) = if speed == 0.0 {
            (ross_amb::WD_0, ross_amb::LOG_DEC_0)
        } else {
            (ross_amb::WD_1000, ross_amb::LOG_DEC_1000)
        };
        let modes = ambkit_rotor::damped_modes(&exact, speed, &opts).unwrap();
        for (k, m) in modes.modes.iter().enumerate() {
            assert!(
                (m.wd - wd[k]).abs() <= 1e-8 * wd[k],
                "spline K, C: speed {speed} mode {k}"
            );
            assert!(
                (m.log_dec - ld[k]).abs() <= 1e-5 * ld[k],
                "spline K, C: speed {speed} mode {k}: log dec {} vs ROSS {}",
                m.log_dec,
                ld[k]
            );
        }
    }
    for (speed, wd, ld) in [
        (0.0, ross_amb::WD_0, ross_amb::LOG_DEC_0),
        (1000.0, ross_amb::WD_1000, ross_amb::LOG_DEC_1000),
    ] {
        let modes = ambkit_rotor::damped_modes(&rotor, speed, &opts).unwrap();
        assert_eq!(modes.modes.len(), 7);
        for (k, m) in modes.modes.iter().enumerate() {
            assert!(
                (m.wd - wd[k]).abs() <= 1e-5 * wd[k],
                "speed {speed} mode {k}: wd {} vs ROSS {}",
                m.wd,
                wd[k]
            );
            assert!(
                (m.log_dec - ld[k]).abs() <= 1e-3 * ld[k],
                "speed {speed} mode {k}: log dec {} vs ROSS {}",
                m.log_dec,
                ld[k]
            );
        }
    }
    assert!(ambkit_rotor::equivalent_rotor(&bare_benchmark_rotor(n), &bearings, &[]).is_err());
    assert!(
        ambkit_rotor::equivalent_rotor(&bare_benchmark_rotor(n), &bearings, &[2.0, 1.0]).is_err()
    );
}

/// Issue 5: the closed loop keeps the controller, amplifier and sensor states; the
/// equivalent-bearing rotor (ROSS's reduction) is exact only for motion at
/// `s = j Omega`. At the spin speed where the first forward mode whirls at the spin
/// (`wd = Omega`, found by fixed-point iteration on the equivalent rotor), the
/// equivalent rotor's eigenvalue must reproduce the corresponding closed-loop
/// eigenvalue of the N = 20 benchmark rotor on two AMBs with a 5 kHz amplifier and
/// a 20 kHz sensor (ROSS's bearing gains and PD law). The bearing terms then differ by `sigma (c - G'(j Omega))`, of
/// relative size about the damping ratio `zeta = -sigma / |lambda|` times the
/// relative slope of the bearing impedance: the tolerance is `|lambda_eq -
/// lambda_cl| <= 0.1 |zeta| |lambda|` on top of a 1e-9 floor. At a speed far from the
/// crossing (wd = 1.6 Omega here) the difference must be larger, showing that the
/// agreement comes from whirl = spin.
#[test]
fn equivalent_bearing_reproduces_closed_loop_eigenvalue_at_whirl_equal_spin() {
    use ambkit_rotor::{
        ControlLaw, Dynamics, EquivalentBearing, NodeId, StructuralModel, Whirl, damped_modes,
        equivalent_rotor,
    };
    let n = 20;
    let bare = bare_benchmark_rotor(n);
    let (k_i, k_x) = ambkit_rotor::ross_actuator_gains(
        ross_amb::G0,
        ross_amb::I0,
        ross_amb::AG,
        ross_amb::NW,
        ross_amb::ALPHA,
    )
    .unwrap();
    let amp = Dynamics::first_order_hz(5000.0);
    let probe = Dynamics::second_order_hz(20000.0, 0.7);
    let ends = [(0usize, 0.0), (n, 1.5)];
    let sensors: Vec<Sensor> = ends
        .iter()
        .enumerate()
        .map(|(b, &(_, z))| {
            Sensor::ideal(&format!("S{b}"), z).with_dynamics(ross_amb::K_SENSE, probe)
        })
        .collect();
    let actuators: Vec<Actuator> = ends
        .iter()
        .enumerate()
        .map(|(b, &(_, z))| Actuator::new(&format!("A{b}"), z, 1.0, k_i, k_x, amp))
        .collect();
    let law = ross_law();
    let ControlLaw::Factors(factors) = &law else {
        unreachable!()
    };
    let controllers: Vec<AxisController> = (0..2)
        .flat_map(|b| {
            ["x", "y"].map(|ax| {
                AxisController::new(
                    &format!("C{b}{ax}"),
                    &format!("S{b}.{ax}"),
                    &format!("A{b}.{ax}"),
                    factors.clone(),
                )
            })
        })
        .collect();
    let bearings: Vec<EquivalentBearing> = ends
        .iter()
        .enumerate()
        .map(|(b, &(node, _))| EquivalentBearing {
            node: NodeId(node),
            sensor: sensors[b].clone(),
            actuator: actuators[b].clone(),
            law: law.clone(),
        })
        .collect();
    let opts = ambkit_rotor::DampedModeOptions {
        count: 4,
        ..Default::default()
    };
    // The first forward mode of the equivalent rotor with the bearing taken at `speed`.
    let forward = |speed: f64| {
        let rotor = equivalent_rotor(&bare, &bearings, &[speed]).unwrap();
        let modes = damped_modes(&rotor, speed, &opts).unwrap();
        modes
            .modes
            .into_iter()
            .find(|m| m.whirl == Whirl::Forward)
            .unwrap()
            .eigenvalue
    };
    let nearest_closed_loop = |speed: f64, target: ambkit_rotor::Complex64| {
        let cl = assemble(
            &StructuralModel::full(&bare, speed).unwrap(),
            &sensors,
            &actuators,
            &controllers,
        )
        .unwrap();
        let table = cl.eigen_table().unwrap();
        table
            .complex
            .iter()
            .map(|c| ambkit_rotor::Complex64::new(c.real, c.imaginary))
            .min_by(|a, b| (a - target).norm().total_cmp(&(b - target).norm()))
            .unwrap()
    };
    let mut speed = 100.0;
    for _ in 0..50 {
        let next = forward(speed).im;
        if (next - speed).abs() <= 1e-12 * speed {
            break;
        }
        speed = next;
    }
    let eq = forward(speed);
    assert!(
        (eq.im - speed).abs() <= 1e-9 * speed,
        "no whirl = spin crossing: {eq} at {speed}"
    );
    let cl = nearest_closed_loop(speed, eq);
    let zeta = (eq.re / eq.norm()).abs();
    let diff = (eq - cl).norm() / cl.norm();
    assert!(
        diff <= 0.1 * zeta + 1e-9,
        "whirl = spin at {speed} rad/s: equivalent {eq} vs closed loop {cl} (relative {diff:e}, zeta {zeta:e})"
    );
    // Far from the crossing the reduction is off by much more.
    let far = 0.6 * speed;
    let (eq_far, cl_far) = {
        let e = forward(far);
        (e, nearest_closed_loop(far, e))
    };
    let diff_far = (eq_far - cl_far).norm() / cl_far.norm();
    println!("at whirl = spin {speed}: {diff:e}; at {far}: {diff_far:e}");
    assert!(diff_far > 10.0 * diff, "{diff_far:e} vs {diff:e}");
}

/// Spec 8.8/8.11.1, soundness of the automatic method choice on a stiff closed loop:
/// the y controller carries a pole/zero pair at 1e9 rad/s (gain 1.1), so the balanced
/// `A` has norm about 1e9 and the QR eigenvectors of the close x/y twin modes are off
/// by `eps |A| / gap`, up to 1e-4. Auto must notice (residual / gap estimate, cluster
/// blocks that are not multiples of the identity) and stay within 1e-9 of Direct.
#[test]
fn spec_8_8_auto_frequency_response_is_accurate_on_a_stiff_closed_loop() {
    let beam = PinnedBeam::new(DIAMETER_MODELLED, 0.005, 0.5);
    let mut law = printed_interlacing_repair_0_5().unwrap();
    law.push(printed_pid_sum().unwrap());
    let mut ctrl = beam.controllers(&law);
    let mut law_y = law.clone();
    law_y.push(pd(1.1, 1e-9, 1e-9).unwrap());
    ctrl[1] = AxisController::new("Cy", "S.y", "A.y", law_y);
    let cl = assemble(
        &beam.model().unwrap(),
        &[beam.sensor()],
        &[beam.actuator()],
        &ctrl,
    )
    .unwrap();
    let omega: Vec<f64> = (0..200)
        .map(|k| 10f64.powf(0.5 + 4.0 * k as f64 / 199.0))
        .collect();
    let run =
        |method| frequency_response(&cl.system, &omega, &FrequencyOptions { method }).unwrap();
    let (auto, direct) = (run(FrequencyMethod::Auto), run(FrequencyMethod::Direct));
    let scale = direct.values.iter().map(|v| v.norm()).fold(0.0, f64::max);
    for (a, b) in auto.values.iter().zip(&direct.values) {
        assert!(
            (a - b).norm() <= 1e-9 * scale.max(b.norm()),
            "{a} vs {b} ({:?})",
            auto.method
        );
    }
}
