//! Rotor and AMB-system model files (issue 5, spec chapter 8): the bundled examples,
//! the factor forms of spec 8.15.1, and the bad-input errors with their file line and key.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail loudly by design"
)]

use std::path::Path;

use ambkit_model::{
    FeedbackSign, IssueKind, ModelError, RotorModel, load_rotor_model, parse_rotor_model,
};
use ambkit_rotor::pinned_beam::{
    DIAMETER_MODELLED, PinnedBeam, book_material, printed_interlacing_repair_0_5,
    printed_pid_expanded, table_8_3_pid,
};
use ambkit_rotor::{Complex64, ControlLaw};

fn example(name: &str) -> RotorModel {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/rotor")
        .join(name);
    load_rotor_model(&path).unwrap_or_else(|e| panic!("{}", e.to_plain_text()))
}

fn sorted(mut v: Vec<Complex64>) -> Vec<Complex64> {
    v.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
    v
}

/// Every closed-loop eigenvalue of `model` equals the fixture's with `law` (1e-9 relative).
fn same_closed_loop(model: &RotorModel, beam: &PinnedBeam, law: &[ambkit_lti::TransferFunction]) {
    let from_file = model.closed_loop(0.0).unwrap();
    let fixture = beam.closed_loop(law).unwrap();
    assert_eq!(from_file.system.states(), fixture.system.states());
    let a = sorted(ambkit_lti::eigen::eigenvalues(from_file.system.a()).unwrap());
    let b = sorted(ambkit_lti::eigen::eigenvalues(fixture.system.a()).unwrap());
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).norm() <= 1e-9 * y.norm(), "{x} vs {y}");
    }
    assert!(from_file.eigen_table().unwrap().stable);
}

/// The transfer-function factors of a parsed model's controller.
fn factors(model: &RotorModel, k: usize) -> &[ambkit_lti::TransferFunction] {
    match &model.controllers[k].law {
        ControlLaw::Factors(f) => f,
        other => panic!("controller {k} is not a factor law: {other:?}"),
    }
}

fn same_coefficients(a: &ambkit_lti::TransferFunction, b: &ambkit_lti::TransferFunction) {
    let pairs = a
        .numerator()
        .coeffs()
        .iter()
        .zip(b.numerator().coeffs())
        .chain(
            a.denominator()
                .coeffs()
                .iter()
                .zip(b.denominator().coeffs()),
        );
    assert_eq!(a.numerator().coeffs().len(), b.numerator().coeffs().len());
    assert_eq!(
        a.denominator().coeffs().len(),
        b.denominator().coeffs().len()
    );
    for (x, y) in pairs {
        assert!((x - y).abs() <= 1e-12 * y.abs(), "{x} vs {y}");
    }
}

/// Issue 12 item 7: examples/rotor/pinned_beam.toml is the book's beam and Table 8.3's
/// controller, read back from the parsed model: 60 Timoshenko elements of 1 cm,
/// 25.4 mm, E = 2.06e11 Pa, rho = 7850 kg/m^3, nu = 0.3 with Cowper's shear
/// coefficient (6 (1 + nu)/(7 + 6 nu) = 0.886364 for a solid section), the pin at
/// 10 cm, 6 modes, 0.5 % damping, and the factors printed H_ir x the series-form
/// H_PID 9e6 (0.00186 s + 1)(s + 33)/(s (0.000124 s + 1)) (exact coefficients, 1e-12).
#[test]
fn sec_8_15_1_pinned_beam_file_is_the_book_beam_and_table_8_3_controller() {
    let model = example("pinned_beam.toml");
    let shaft = model.rotor.shaft();
    assert_eq!(shaft.len(), 60);
    for e in shaft {
        assert!((e.length - 0.01).abs() < 1e-15);
        assert!((e.outer_diameter - 0.0254).abs() < 1e-15);
        assert_eq!(e.inner_diameter, 0.0);
        assert!(e.shear_effects && e.rotary_inertia);
        assert_eq!(e.shear_coefficient, ambkit_rotor::ShearCoefficient::Cowper);
        assert_eq!(e.material, book_material());
        assert!((e.material.density - 7850.0).abs() < 1e-9);
        assert!((e.material.young - 2.06e11).abs() < 1.0);
        assert!((e.material.poisson() - 0.3).abs() < 1e-12);
        assert!((e.kappa() - 7.8 / 8.8).abs() < 1e-12);
    }
    assert_eq!(model.modes, Some(6));
    assert!((model.modal_damping - 0.005).abs() < 1e-15);
    assert_eq!(model.feedback, FeedbackSign::Negative);
    assert_eq!(model.controllers.len(), 2);
    assert_eq!(model.controllers[0].input, "S.x");
    assert_eq!(model.controllers[1].output, "A.y");
    assert!((model.sensors[0].position - 0.5).abs() < 1e-15);
    assert!((model.actuators[0].position - 0.45).abs() < 1e-15);
    let mut law = printed_interlacing_repair_0_5().unwrap();
    law.push(table_8_3_pid().unwrap());
    for k in 0..2 {
        let f = factors(&model, k);
        assert_eq!(f.len(), 3);
        for (a, b) in f.iter().zip(&law) {
            same_coefficients(a, b);
        }
    }
    // the series form, written out: 9e6 (0.00186 s^2 + 1.06138 s + 33) / (0.000124 s^2 + s)
    let pid = &factors(&model, 0)[2];
    let want = [9e6 * 0.00186, 9e6 * (1.0 + 0.00186 * 33.0), 9e6 * 33.0];
    for (x, y) in pid.numerator().coeffs().iter().zip(want) {
        assert!((x - y).abs() <= 1e-12 * y, "{x} vs {y}");
    }
    for (x, y) in pid.denominator().coeffs().iter().zip([0.000124, 1.0, 0.0]) {
        assert!((x - y).abs() <= 1e-15, "{x} vs {y}");
    }
    same_closed_loop(
        &model,
        &PinnedBeam::new(DIAMETER_MODELLED, 0.005, 0.5),
        &law,
    );
}

/// examples/rotor/pinned_beam_printed_pid.toml: the same beam with the printed
/// expanded H_PID `9e6 (0.00186 s^2 + 1.0041 s + 33.3)/(0.000124 s^2 + s)`; every
/// closed-loop eigenvalue equals the fixture's with that law (1e-9 relative).
#[test]
fn sec_8_15_1_pinned_beam_printed_pid_file_reproduces_the_fixture() {
    let model = example("pinned_beam_printed_pid.toml");
    assert_eq!(model.rotor.shaft().len(), 60);
    assert_eq!(model.rotor.shaft()[0].material, book_material());
    let mut law = printed_interlacing_repair_0_5().unwrap();
    law.push(printed_pid_expanded().unwrap());
    for (a, b) in factors(&model, 0).iter().zip(&law) {
        same_coefficients(a, b);
    }
    same_closed_loop(
        &model,
        &PinnedBeam::new(DIAMETER_MODELLED, 0.005, 0.5),
        &law,
    );
}

/// The compressor-like example: two disks, two AMBs with PID control, stable at rest
/// and at its rated speed (exact verdicts).
#[test]
fn compressor_like_is_stable() {
    let model = example("compressor_like.toml");
    assert_eq!(model.rotor.disks().len(), 2);
    assert_eq!(model.actuators.len(), 2);
    assert_eq!(model.controllers.len(), 4);
    assert!(model.speed > 0.0);
    for speed in [0.0, model.speed] {
        let cl = model.closed_loop(speed).unwrap();
        assert!(
            cl.eigen_table().unwrap().stable,
            "unstable at {speed} rad/s"
        );
    }
}

fn error(text: &str) -> ModelError {
    match parse_rotor_model(text, "bad.toml") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

/// The one issue of `err`, with its line and key.
fn issue(err: &ModelError) -> (usize, String, String) {
    assert_eq!(err.issues().len(), 1, "{}", err.to_plain_text());
    let i = &err.issues()[0];
    (
        i.line().expect("a line"),
        i.key_path().expect("a key").to_string(),
        i.message().to_string(),
    )
}

const BEAM: &str = r#"
[[rotor.shaft]]
length = "0.6 m"
elements = 6
outer_diameter = "25.4 mm"
"#;

const LOOP: &str = r#"
[[sensor]]
name = "S"
position = "0.5 m"

[[actuator]]
name = "A"
position = "0.4 m"

[[controller]]
name = "C"
input = "S"
output = "A"
[[controller.factor]]
kind = "pd"
k = 1e6
tz = "1 ms"
tp = "0.1 ms"
"#;

/// Acceptance (issue 5): a shaft element of zero length is an error at its line and key.
#[test]
fn zero_length_element_names_line_and_key() {
    let text = "[[rotor.shaft]]\nouter_diameter = 0.02\nlength = 0.0\n";
    let (line, key, msg) = issue(&error(text));
    assert_eq!((line, key.as_str()), (3, "rotor.shaft[0].length"));
    assert!(msg.contains("zero"), "{msg}");
    let text = "[[rotor.shaft]]\nouter_diameter = 0.02\nnodes = [0.0, 0.1, 0.1, 0.3]\n";
    let (line, key, msg) = issue(&error(text));
    assert_eq!((line, key.as_str()), (3, "rotor.shaft[0].nodes[2]"));
    assert!(msg.contains("zero"), "{msg}");
}

/// Acceptance (issue 5): a sensor outside the rotor is an error at its `position`,
/// saying where the rotor is.
#[test]
fn sensor_outside_the_rotor_names_line_and_key() {
    let text = format!(
        "{BEAM}{}",
        LOOP.replace("position = \"0.5 m\"", "position = \"0.75 m\"")
    );
    let err = error(&text);
    let (line, key, msg) = issue(&err);
    assert_eq!(key, "sensor[0].position");
    assert_eq!(line, 9);
    assert!(msg.contains("outside the rotor"), "{msg}");
    assert!(
        err.issues()[0].help_text().unwrap().contains("0.6"),
        "{:?}",
        err.issues()[0].help_text()
    );
}

/// Acceptance (issue 5): a disk between nodes is an error naming the nearest nodes.
#[test]
fn disk_at_no_node_names_line_and_key() {
    let text = format!(
        "{BEAM}\n[[rotor.disk]]\nposition = \"0.25 m\"\nmass = 2.0\npolar_inertia = 0.01\ndiametral_inertia = 0.005\n"
    );
    let err = error(&text);
    let (line, key, msg) = issue(&err);
    assert_eq!((line, key.as_str()), (8, "rotor.disk[0].position"));
    assert!(msg.contains("no node"), "{msg}");
    let help = err.issues()[0].help_text().unwrap();
    assert!(help.contains("0.2") && help.contains("0.3"), "{help}");
}

/// Acceptance (issue 5): a controller whose input names nothing is an error at its
/// `input`, listing the valid sensor signals.
#[test]
fn controller_input_naming_nothing_names_line_and_key() {
    let text = format!(
        "{BEAM}{}",
        LOOP.replace("input = \"S\"", "input = \"probe.x\"")
    );
    let err = error(&text);
    let (line, key, msg) = issue(&err);
    assert_eq!((line, key.as_str()), (17, "controller[0].input"));
    assert!(
        msg.contains("probe.x") && msg.contains("names no sensor"),
        "{msg}"
    );
    assert!(err.issues()[0].help_text().unwrap().contains("S.x"));
    let output = format!("{BEAM}{}", LOOP.replace("output = \"A\"", "output = \"B\""));
    let (line, key, _) = issue(&error(&output));
    assert_eq!((line, key.as_str()), (18, "controller[0].output"));
}

/// Unknown keys, bad kinds and mixed forms are rejected with their keys.
#[test]
fn unknown_keys_and_mixed_forms_are_rejected() {
    let (_, key, _) = issue(&error(&format!("{BEAM}\n[system]\nmodez = 6\n")));
    assert_eq!(key, "system.modez");
    let (_, key, msg) = issue(&error(&format!("{BEAM}\n[system]\nmodal_damping = 0.01\n")));
    assert_eq!(key, "system.modal_damping");
    assert!(msg.contains("modes"), "{msg}");
    let (_, key, _) = issue(&error(&format!(
        "{BEAM}{}",
        LOOP.replace("kind = \"pd\"", "kind = \"pdd\"")
    )));
    assert_eq!(key, "controller[0].factor[0].kind");
    let (_, key, _) = issue(&error(&format!(
        "{BEAM}{}",
        LOOP.replace("k = 1e6", "k = 1e6\nfrequency = 10.0")
    )));
    assert_eq!(key, "controller[0].factor[0].frequency");
    let err = error(&format!(
        "{BEAM}\n[[rotor.support]]\nposition = 0.1\nkind = \"pinned\"\nstiffness = 1e6\n"
    ));
    assert_eq!(issue(&err).1, "rotor.support[0].stiffness");
    assert_eq!(err.issues()[0].kind(), IssueKind::Conflict);
    let (_, key, _) = issue(&error(&format!(
        "{BEAM}\n[[rotor.shaft]]\nlength = 0.1\nouter_diameter = 0.02\nmaterial = \"bronze\"\n"
    )));
    assert_eq!(key, "rotor.shaft[1].material");
}

/// Spec 8.15.1: the PID in its sum, expanded and series forms, the PD from stiffness
/// and damping, lead/lag, notch, roll-off and pole/zero pairs all read; the digital
/// form keeps the sampling.
#[test]
fn sec_8_15_1_factor_forms_and_digital_controller() {
    let factors = r#"
[[controller.factor]]
kind = "pid"
form = "expanded"
k = 9e6
a2 = 0.00186
a1 = 1.0041
a0 = 33.3
b2 = 0.000124
[[controller.factor]]
kind = "pid"
form = "series"
k = 9e6
c_over_k = "1.86 ms"
z = "5 Hz"
ratio = 0.067
[[controller.factor]]
kind = "pd"
stiffness = 9e6
damping = 16740.0
alpha = 15.0
[[controller.factor]]
kind = "lead_lag"
zero = "100 Hz"
pole = "1 kHz"
[[controller.factor]]
kind = "notch"
frequency = "1 kHz"
zeta_zero = 0.0
zeta_pole = 0.3
[[controller.factor]]
kind = "rolloff"
frequency = "5 kHz"
[[controller.factor]]
kind = "pole_zero_pair"
zero_frequency = "280 Hz"
zero_damping = "0.5 %"
pole_frequency = "320 Hz"
pole_damping = "0.5 %"
[controller.digital]
sample_time = "50 us"
method = "zoh"
delay_samples = 1
"#;
    let text = format!(
        "{BEAM}{}",
        LOOP.replace(
            "[[controller.factor]]\nkind = \"pd\"\nk = 1e6\ntz = \"1 ms\"\ntp = \"0.1 ms\"\n",
            factors
        )
    );
    let model =
        parse_rotor_model(&text, "forms.toml").unwrap_or_else(|e| panic!("{}", e.to_plain_text()));
    let ControlLaw::Digital(d) = &model.controllers[0].law else {
        panic!("not digital");
    };
    assert_eq!(d.design.len(), 7);
    assert!((d.ts - 50e-6).abs() < 1e-18);
    assert_eq!(d.delay_samples, 1);
    // The expanded form is the rounded sum form of 8.15.1 (DC behaviour: the
    // integrator; the s^2 coefficient K a2 / b2 equals K tz / tp exactly).
    let e = &d.design[0];
    assert!((e.numerator().coeffs()[0] - 9e6 * 0.00186).abs() < 1e-6);
}

fn eigenvalues(model: &RotorModel) -> Vec<Complex64> {
    let cl = model.closed_loop(0.0).unwrap();
    sorted(ambkit_lti::eigen::eigenvalues(cl.system.a()).unwrap())
}

/// Spec 8.15.1 sign convention: `feedback = "positive"` with the law negated is the same
/// closed loop as the default `c = -H v` (eigenvalues equal to 1e-12 relative).
#[test]
fn sec_8_15_1_feedback_sign_convention() {
    let text = format!("{BEAM}{LOOP}");
    let negative = parse_rotor_model(&text, "n.toml").unwrap();
    let flipped = format!(
        "{BEAM}\n[system]\nfeedback = \"positive\"\n{}",
        LOOP.replace("k = 1e6", "k = -1e6")
    );
    let positive = parse_rotor_model(&flipped, "p.toml").unwrap();
    assert_eq!(positive.feedback, FeedbackSign::Positive);
    for (a, b) in eigenvalues(&negative).iter().zip(eigenvalues(&positive)) {
        assert!((a - b).norm() <= 1e-12 * b.norm().max(1.0), "{a} vs {b}");
    }
}

/// The `nodes` form of a shaft segment builds the same rotor as `length`/`elements`,
/// and materials by Poisson's ratio give `G = E / (2 (1 + nu))` (exact to rounding).
#[test]
fn node_positions_and_custom_materials() {
    let by_nodes = r#"
[[rotor.material]]
name = "alloy"
density = "7850 kg/m^3"
young = "200 GPa"
poisson = 0.25
[[rotor.shaft]]
nodes = ["0 m", "0.1 m", "0.2 m", "0.3 m"]
outer_diameter = "25.4 mm"
material = "alloy"
theory = "euler_bernoulli"
[[rotor.shaft]]
nodes = ["0.3 m", "0.6 m"]
outer_diameter = "25.4 mm"
material = "alloy"
theory = "euler_bernoulli"
"#;
    let a = parse_rotor_model(by_nodes, "a.toml").unwrap();
    assert_eq!(a.rotor.node_count(), 5);
    let e = &a.rotor.shaft()[0];
    assert!(!e.shear_effects);
    assert!((e.material.shear - 200e9 / 2.5).abs() <= 1e-6);
    let p = a.rotor.node_positions();
    assert!((p[4] - 0.6).abs() < 1e-15 && (p[3] - 0.3).abs() < 1e-15);
    // a segment whose nodes do not start at the shaft's end
    let gap = by_nodes.replace(
        "nodes = [\"0.3 m\", \"0.6 m\"]",
        "nodes = [\"0.35 m\", \"0.6 m\"]",
    );
    let (_, key, _) = issue(&error(&gap));
    assert_eq!(key, "rotor.shaft[1].nodes[0]");
}
