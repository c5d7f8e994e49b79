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
    printed_pid_sum, table_8_3_pid,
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

// ---------------------------------------------------------------------------------
// Issue 12 item 7: the book's beam (Timoshenko, 25.4 mm, E = 2.06e11 Pa, 7850 kg/m^3,
// nu = 0.3, 60 elements) with Table 8.3's controller, tables pinned.

/// Table 8.1 of the book's beam (regression: numbers written in from ambkit 0.1.0,
/// 1e-6 relative on Hz, 1e-5 absolute on damping %): the x-plane plant from A.x to
/// S.x, actuator 45 cm, sensor 50 cm, 0.5 % modal damping. Rows: the double pole of
/// the rigid pivot mode at the origin (two real roots within 1e-2 Hz of it, rounding
/// noise of a double zero), then by frequency. The pole/zero pattern
/// P P Z Z P Z P Z P P Z is the text's Table 8.1 layout (its numbers are held out).
#[test]
fn spec_8_15_1_table_8_1_book_beam_poles_and_zeros_pinned() {
    use ambkit_rotor::closed_loop::PoleZeroKind::{Pole, Zero};
    use ambkit_rotor::closed_loop::PoleZeroRow;
    let beam = PinnedBeam::new(DIAMETER_MODELLED, 0.005, 0.5);
    let t = pole_zero_table(
        &beam.model().unwrap(),
        &beam.actuator(),
        &beam.sensor(),
        Plane::Xz,
    )
    .unwrap();
    let (origin, rest): (Vec<&PoleZeroRow>, Vec<&PoleZeroRow>) =
        t.rows.iter().partition(|r| r.hz < 1e-2);
    // The rigid pivot mode's double pole at the origin is one row, like every other
    // mode: the table has Table 8.1's 11 rows (6 poles, 5 zeros).
    assert_eq!(origin.len(), 1, "{origin:?}");
    assert!(
        origin
            .iter()
            .all(|r| r.kind == Pole && r.damping_percent.is_none())
    );
    assert_eq!(t.rows.len(), 11);
    let want = [
        (Pole, 305.033349, 0.500000),
        (Zero, 313.662168, 0.515722),
        (Zero, 746.668582, 0.426651),
        (Pole, 835.487820, 0.500000),
        (Zero, 1154.927678, 0.436762),
        (Pole, 1364.039379, 0.500000),
        (Zero, 2045.538473, 0.466302),
        (Pole, 2321.339685, 0.500000),
        (Pole, 3700.928359, 0.500000),
        (Zero, 3858.077520, 0.512878),
    ];
    assert_eq!(rest.len(), want.len(), "{rest:?}");
    for (r, (kind, hz, zeta)) in rest.iter().zip(want) {
        assert_eq!(r.kind, kind, "{r:?}");
        assert!((r.hz - hz).abs() <= 1e-6 * hz, "{} Hz vs {hz}", r.hz);
        let damping = r.damping_percent.expect("a pole or zero off the origin");
        assert!((damping - zeta).abs() <= 1e-5, "{damping} % vs {zeta}");
    }
    let v: Vec<(usize, f64)> = t.violations.iter().map(|v| (v.mode, v.hz)).collect();
    assert_eq!(v.len(), 2);
    assert_eq!((v[0].0, v[1].0), (2, 6));
    assert!((v[0].1 - 305.033349).abs() <= 1e-6 * 305.0);
    assert!((v[1].1 - 3700.928359).abs() <= 1e-6 * 3700.0);
}

/// The closed-loop EIGS table (Table 8.3 layout) of `law` on the book's beam, one
/// plane: every entry comes twice (identical x and y planes); returns the real
/// exponents and the complex rows `(real, imaginary, log dec, Hz)` of one plane.
fn one_plane_eigs(law: &[ambkit_lti::TransferFunction]) -> (Vec<f64>, Vec<[f64; 4]>) {
    let beam = PinnedBeam::new(DIAMETER_MODELLED, 0.005, 0.5);
    let t = beam.closed_loop(law).unwrap().eigen_table().unwrap();
    assert!(t.stable);
    assert_eq!((t.real.len(), t.complex.len()), (4, 16));
    let real: Vec<f64> = t
        .real
        .chunks(2)
        .map(|p| {
            assert!((p[0].exponent - p[1].exponent).abs() <= 1e-8 * p[0].exponent.abs());
            p[0].exponent
        })
        .collect();
    let complex: Vec<[f64; 4]> = t
        .complex
        .chunks(2)
        .map(|p| {
            assert!((p[0].frequency - p[1].frequency).abs() <= 1e-8 * p[0].frequency);
            [p[0].real, p[0].imaginary, p[0].log_dec, p[0].frequency]
        })
        .collect();
    (real, complex)
}

/// Table 8.3 of the book's beam and controller (printed H_ir, H_PID in series form
/// `9e6 (0.00186 s + 1)(s + 33)/(s (0.000124 s + 1))`), regression: 1e-6 relative on
/// every entry (numbers written in from ambkit 0.1.0). Two real eigenvalues and
/// eight complex pairs per plane, as the text's table (its numbers are held out).
#[test]
fn spec_8_15_1_table_8_3_book_beam_closed_loop_eigs_pinned() {
    let mut law = printed_interlacing_repair_0_5().unwrap();
    law.push(table_8_3_pid().unwrap());
    let (real, complex) = one_plane_eigs(&law);
    let want_real = [-32.9949442, -559.207388];
    let want_complex = [
        [-24.0299123, 1749.80154, 0.0862865809, 278.489564],
        [-11.3998604, 1970.28660, 0.0363538153, 313.580852],
        [-200.874271, 4601.58159, 0.274281841, 732.364456],
        [-378.902274, 6948.99583, 0.342598163, 1105.96704],
        [-771.021395, 11857.9299, 0.408542665, 1887.24817],
        [-1538.74715, 18523.3417, 0.521948667, 2948.08139],
        [-293.487806, 23976.7406, 0.0769094642, 3816.01679],
        [-851.859013, 25653.3381, 0.208642946, 4082.85556],
    ];
    for (x, y) in real.iter().zip(want_real) {
        assert!((x - y).abs() <= 1e-6 * y.abs(), "real {x} vs {y}");
    }
    assert_eq!(complex.len(), want_complex.len());
    for (row, want) in complex.iter().zip(want_complex) {
        for (x, y) in row.iter().zip(want) {
            assert!((x - y).abs() <= 1e-6 * y.abs(), "{row:?} vs {want:?}");
        }
        // log dec = -2 pi sigma / omega_d, Hz = omega_d / 2 pi
        assert!((row[2] + 2.0 * std::f64::consts::PI * row[0] / row[1]).abs() <= 1e-12);
        assert!((row[3] - row[1] / (2.0 * std::f64::consts::PI)).abs() <= 1e-9 * row[3]);
    }
}

/// Errata 36 (extended by issue 12): the three forms of H_PID on the book's beam.
/// The printed expansion `9e6 (0.00186 s^2 + 1.0041 s + 33.3)/(0.000124 s^2 + s)`
/// rounds the sum form (s^1 coefficient 1.0041333, s^0 33.333): the two give the same
/// closed loop to 0.1 % (real roots -35.528 and -523.55 against -35.492 and
/// -523.57 1/s; the flexible pairs to 1e-5). Table 8.3's series form has the s^1
/// coefficient 1 + 33 x 0.00186 = 1.06138 and s^0 33: its real roots -32.995 and
/// -559.21 1/s are 7.0 % and 6.8 % from the printed expansion's, while every flexible
/// pair stays within 0.04 % in frequency and 1 % in real part. Roots asserted to 1e-4
/// relative.
#[test]
fn errata_36_pid_forms_move_the_real_closed_loop_roots() {
    let with = |pid: ambkit_lti::TransferFunction| {
        let mut law = printed_interlacing_repair_0_5().unwrap();
        law.push(pid);
        one_plane_eigs(&law)
    };
    let (series_r, series_c) = with(table_8_3_pid().unwrap());
    let (expanded_r, expanded_c) = with(printed_pid_expanded().unwrap());
    let (sum_r, sum_c) = with(printed_pid_sum().unwrap());
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    for (x, y) in [
        (series_r[0], -32.9949442),
        (series_r[1], -559.207388),
        (expanded_r[0], -35.4915264),
        (expanded_r[1], -523.570309),
        (sum_r[0], -35.5283734),
        (sum_r[1], -523.551561),
    ] {
        assert!(rel(x, y) <= 1e-4, "{x} vs {y}");
    }
    assert!((rel(series_r[0], expanded_r[0]) - 0.0703).abs() < 1e-3);
    assert!((rel(series_r[1], expanded_r[1]) - 0.0681).abs() < 1e-3);
    assert!(rel(sum_r[0], expanded_r[0]) < 1.1e-3 && rel(sum_r[1], expanded_r[1]) < 1e-4);
    for ((s, e), m) in series_c.iter().zip(&expanded_c).zip(&sum_c) {
        assert!(rel(s[3], e[3]) < 4e-4, "{s:?} vs {e:?}");
        assert!(rel(s[0], e[0]) < 1e-2, "{s:?} vs {e:?}");
        assert!(
            rel(m[3], e[3]) < 1e-5 && rel(m[0], e[0]) < 1e-5,
            "{m:?} vs {e:?}"
        );
    }
    // the coefficients themselves
    let series = table_8_3_pid().unwrap();
    let n = series.numerator().coeffs();
    assert!((n[1] / 9e6 - 1.06138).abs() < 1e-12 && (n[2] / 9e6 - 33.0).abs() < 1e-12);
    let sum = printed_pid_sum().unwrap();
    let m = sum.numerator().coeffs();
    assert!((m[1] / 9e6 - (1.0 + 3e8 * 0.000124 / 9e6)).abs() < 1e-12);
    assert!((m[2] / 9e6 - 3e8 / 9e6).abs() < 1e-12);
}

/// The fixture before issue 12 (ROSS's `steel` preset, 7810 kg/m^3, E = 211 GPa,
/// G = 81.2 GPa) against the book's steel: the planar modes 0, 309.50, 847.73,
/// 1384.04, 2355.38, 3755.23 Hz become 0, 305.03, 835.49, 1364.04, 2321.34,
/// 3700.93 Hz (1e-6 relative), both bracketed by the repair pairs; at the printed
/// 1 cm the book's beam has 120.58 and 1531.34 Hz for modes 2 and 6 (errata 34).
#[test]
fn errata_34_book_steel_against_the_old_preset() {
    let hz = |beam: PinnedBeam| -> Vec<f64> {
        let m = beam.model().unwrap();
        let f = m.modal_frequencies.unwrap();
        f[..6]
            .iter()
            .map(|w| w / (2.0 * std::f64::consts::PI))
            .collect()
    };
    let book = PinnedBeam::new(DIAMETER_MODELLED, 0.005, 0.5);
    assert_eq!(book.material, ambkit_rotor::pinned_beam::book_material());
    let old = book.with_material(ambkit_rotor::Material::steel());
    for (got, want) in [
        (
            hz(book),
            [
                305.033349,
                835.487820,
                1364.039379,
                2321.339685,
                3700.928359,
            ],
        ),
        (
            hz(old),
            [
                309.502915,
                847.732235,
                1384.038033,
                2355.384760,
                3755.228601,
            ],
        ),
    ] {
        assert!(got[0].abs() < 1e-2, "rigid pivot mode {}", got[0]);
        for (x, y) in got[1..].iter().zip(want) {
            assert!((x - y).abs() <= 1e-6 * y, "{x} vs {y}");
        }
    }
    let small = hz(PinnedBeam {
        diameter: DIAMETER_PRINTED,
        ..book
    });
    assert!(
        (small[1] - 120.576).abs() < 1e-3 && (small[5] - 1531.34).abs() < 1e-2,
        "{small:?}"
    );
}
