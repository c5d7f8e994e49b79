//! Every example model under `examples/lti/` parses and holds the documented system.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};

use ambkit_model::matrix_file::{encode_npy, read_npy};
use ambkit_model::{LtiSystem, load_lti_model};
use faer::Mat;

fn examples_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/lti")
}

/// The A matrix of `examples/lti/state_space.toml`: m = 2.5 kg, k_s = 2e5 N/m,
/// k_i = 50 N/A, tau = 200 us.
fn amb_axis_a() -> Mat<f64> {
    let rows = [
        [0.0, 1.0, 0.0],
        [2e5 / 2.5, 0.0, 50.0 / 2.5],
        [0.0, 0.0, -1.0 / 200e-6],
    ];
    Mat::from_fn(3, 3, |i, j| rows[i][j])
}

/// Checks the committed `A.npy`; `AMBKIT_UPDATE_EXAMPLES=1` rewrites it.
#[test]
fn state_space_example_a_npy_holds_the_amb_axis_matrix() {
    let path = examples_dir().join("A.npy");
    let a = amb_axis_a();
    if std::env::var_os("AMBKIT_UPDATE_EXAMPLES").is_some() {
        std::fs::write(&path, encode_npy(&a)).unwrap();
    }
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(read_npy(&bytes).unwrap().matrix, a);
}

#[test]
fn second_order_example_is_spec_7_19_transfer_function() {
    let model = load_lti_model(&examples_dir().join("second_order.toml")).unwrap();
    let LtiSystem::TransferFunction(tf) = &model.system else {
        panic!("expected a transfer function")
    };
    assert_eq!(tf.numerator().coeffs(), &[1.0, 200.0]);
    assert_eq!(tf.denominator().coeffs(), &[1.0, 30.0, 200.0]);
    assert_eq!(model.display_name(), "second-order example (spec 7.19)");
}

#[test]
fn type1_loop_example_is_type_1_loop() {
    let model = load_lti_model(&examples_dir().join("type1_loop.toml")).unwrap();
    let LtiSystem::TransferFunction(tf) = &model.system else {
        panic!("expected a transfer function")
    };
    assert_eq!(tf.numerator().coeffs(), &[100.0]);
    assert_eq!(tf.denominator().coeffs(), &[1.0, 10.0, 0.0]);
}

#[test]
fn state_space_example_reads_a_from_npy_beside_it() {
    let model = load_lti_model(&examples_dir().join("state_space.toml")).unwrap();
    let LtiSystem::StateSpace(ss) = &model.system else {
        panic!("expected a state-space model")
    };
    assert_eq!(ss.a(), &amb_axis_a());
    assert_eq!((ss.states(), ss.inputs(), ss.outputs()), (3, 1, 1));
    assert_eq!(ss.names().states, ["x", "v", "i"]);
    assert_eq!(ss.names().inputs, ["current_command"]);
}

#[test]
fn modes_example_is_six_state_lightly_damped() {
    let model = load_lti_model(&examples_dir().join("modes.toml")).unwrap();
    let LtiSystem::StateSpace(ss) = &model.system else {
        panic!("expected a state-space model")
    };
    assert_eq!(ss.states(), 6);
    // Mode 2 block: -w^2 and -2 zeta w with f = 320 Hz, zeta = 0.02.
    let w = 2.0 * std::f64::consts::PI * 320.0;
    assert!((ss.a()[(3, 2)] + w * w).abs() < 1e-6 * w * w);
    assert!((ss.a()[(3, 3)] + 2.0 * 0.02 * w).abs() < 1e-12 * w);
}

#[test]
fn every_example_model_file_parses() {
    let mut count = 0;
    for entry in std::fs::read_dir(examples_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            if let Err(e) = load_lti_model(&path) {
                panic!("{}:\n{}", path.display(), e.to_plain_text());
            }
            count += 1;
        }
    }
    assert!(count >= 4, "found only {count} example files");
}

#[test]
fn transfer_function_model_realizes_as_two_state_system() {
    let model = load_lti_model(&examples_dir().join("second_order.toml")).unwrap();
    let ss = model.to_state_space().unwrap();
    assert_eq!((ss.states(), ss.inputs(), ss.outputs()), (2, 1, 1));
}
