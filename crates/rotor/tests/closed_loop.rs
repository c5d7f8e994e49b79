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
        println!("{:?} {:10.2} Hz {:8.3} %", r.kind, r.hz, r.damping_percent);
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
/// method equals a direct solve to 1e-9 relative, for every channel.
#[test]
#[ignore = "QR eigenvectors are inaccurate for the exactly repeated eigenvalues of identical planes: forced Modal now returns an error (Auto falls back; see the auto test below)"]
fn spec_8_8_modal_frequency_response_equals_direct() {
    let beam = PinnedBeam::new(DIAMETER_MODELLED, 0.005, 0.5);
    let mut law = printed_interlacing_repair_0_5().unwrap();
    law.push(printed_pid_sum().unwrap());
    // The y axis gets 10 % more gain: identical planes give exactly repeated
    // eigenvalues, which ambkit-lti's modal method does not handle (reported upstream).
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
