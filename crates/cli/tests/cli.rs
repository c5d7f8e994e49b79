//! End-to-end tests of the `ambkit` binary on the bundled examples and on bad input.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test helpers outside #[test] functions fail loudly by design"
)]

use serde_json::Value;

mod common;

use common::*;

/// An example file under examples/lti/.
fn example(name: &str) -> String {
    example_file(&format!("lti/{name}"))
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

#[test]
fn eig_json_contract_and_values() {
    let v = json(&["lti", "eig", &example("second_order.toml"), "--json"]);
    let eig = v["eigenvalues"].as_array().unwrap();
    assert_eq!(eig.len(), 2);
    let mut re: Vec<f64> = eig.iter().map(|e| e["re"].as_f64().unwrap()).collect();
    re.sort_by(f64::total_cmp);
    // Poles of s^2 + 30 s + 200: -20 and -10 (tolerance 1e-12 relative).
    assert!(
        close(re[0], -20.0, 1e-12) && close(re[1], -10.0, 1e-12),
        "{re:?}"
    );
    assert_eq!(v["stable"], Value::Bool(true));
    assert!(v["table"]["real"].is_array() && v["table"]["complex"].is_array());
}

#[test]
fn eig_plot_writes_a_pole_map() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("poles.svg");
    let out = ambkit(&[
        "lti",
        "eig",
        &example("modes.toml"),
        "--plot",
        svg.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("eigenvalues"));
}

#[test]
fn eig_table_for_modes_lists_hz_and_cpm() {
    let out = ambkit(&["lti", "eig", &example("modes.toml")]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for needle in ["log dec", "frequency [Hz]", "frequency [cpm]", "stable"] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
}

#[test]
fn sec_7_19_c2d_json_has_the_difference_equation() {
    let v = json(&[
        "lti",
        "c2d",
        &example("second_order.toml"),
        "--ts",
        "100 us",
        "--json",
    ]);
    assert_eq!(v["ts_s"].as_f64(), Some(1e-4));
    // Spec 7.19 step 4 prints these divided by 100 (see docs/errata.md); exact to 1e-12.
    let num = numbers(&v["numerator"]);
    let den = numbers(&v["denominator"]);
    for (got, want) in num.iter().zip([20200.0, 400.0, -19800.0]) {
        assert!(close(*got, want, 1e-12), "numerator {num:?}");
    }
    for (got, want) in den.iter().zip([400600200.0, -799999600.0, 399400200.0]) {
        assert!(close(*got, want, 1e-12), "denominator {den:?}");
    }
    // Spec 7.22.1: Phi = [[1, 0.00009985], [-0.01997, 0.997]] to the printed 4 digits.
    let phi = &v["phi"];
    assert!(close(phi[0][1].as_f64().unwrap(), 0.00009985, 5e-4));
    assert!(close(phi[1][0].as_f64().unwrap(), -0.01997, 5e-4));
    assert!(v["gamma"].is_array() && v["c"].is_array() && v["d"].is_array());
}

#[test]
fn c2d_zoh_and_delayed_forms_run() {
    for method in ["zoh", "tustin-delayed", "bilinear"] {
        let v = json(&[
            "lti",
            "c2d",
            &example("modes.toml"),
            "--ts",
            "1e-4",
            "--method",
            method,
            "--json",
        ]);
        assert_eq!(v["method"], Value::String(method.into()));
        assert_eq!(v["phi"].as_array().unwrap().len(), 6);
    }
}

#[test]
fn bode_json_contract_one_row_per_channel_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("bode.svg");
    let v = json(&[
        "lti",
        "bode",
        &example("second_order.toml"),
        "--from",
        "1",
        "--to",
        "10 kHz",
        "--points",
        "50",
        "--plot",
        svg.to_str().unwrap(),
        "--json",
    ]);
    let f = numbers(&v["frequency_hz"]);
    assert_eq!(f.len(), 50);
    assert!(close(f[0], 1.0, 1e-12) && close(f[49], 1e4, 1e-12));
    assert_eq!(v["magnitude_db"].as_array().unwrap().len(), 1);
    assert_eq!(v["phase_deg"].as_array().unwrap().len(), 1);
    // |G(j 2 pi 1e4)| ~ 1/w at high frequency: 20 log10(1/(2 pi 1e4)) = -95.96 dB (0.05 dB).
    let mag = v["magnitude_db"][0][49].as_f64().unwrap();
    assert!((mag + 95.96).abs() < 0.05, "{mag}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("</svg>"));
}

#[test]
fn margins_of_the_type_1_loop() {
    let v = json(&["lti", "margins", &example("type1_loop.toml"), "--json"]);
    // L = 100/(s(s+10)): w_c^2 = (-100 + sqrt(1e4 + 4e4))/2, PM = 90 - atan(w_c/10) deg.
    let wc = ((-100.0 + (1e4_f64 + 4e4).sqrt()) / 2.0).sqrt();
    let pm = 90.0 - (wc / 10.0).atan().to_degrees();
    let got = v["phase_margin"]["phase_margin"].as_f64().unwrap();
    assert!(close(got, pm, 1e-9), "{got} vs {pm}");
    assert!(v["gain_margin"].is_null(), "infinite gain margin is null");
}

#[test]
fn step_json_settles_at_the_dc_gain() {
    let v = json(&[
        "lti",
        "step",
        &example("second_order.toml"),
        "--duration",
        "2 s",
        "--json",
    ]);
    let y = numbers(&v["responses"][0]["values"][0]);
    // DC gain 1; at t = 2 s the slowest mode e^{-10 t} has decayed to 2e-9 (tolerance 1e-6).
    assert!((y.last().unwrap() - 1.0).abs() < 1e-6);
}

#[test]
fn report_writes_the_default_html() {
    let dir = tempfile::tempdir().unwrap();
    let out = ambkit_in(dir.path(), &["report"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html = std::fs::read_to_string(dir.path().join("ambkit-report/index.html")).unwrap();
    assert!(html.contains("<svg") && html.contains("Eigenvalues"));
    // The levitation section shows the exact model and the nonlinear
    // simulation with it, and their verdicts.
    for needle in [
        "Exact model vs the paper",
        "Nonlinear simulation (exact force model)",
        "Scenario &#39;yaw360&#39;",
        "settled after",
    ] {
        assert!(
            html.contains(needle) || html.contains(&needle.replace("&#39;", "'")),
            "{needle}"
        );
    }
    let again = ambkit_in(dir.path(), &["report", "--out", "second"]);
    assert!(again.status.success());
    let html2 = std::fs::read_to_string(dir.path().join("second/index.html")).unwrap();
    assert_eq!(html, html2, "reports are reproducible byte for byte");
}

/// Writes `text` as a model file, runs `lti eig` (or `args`) on it and returns
/// (exit code, stderr).
fn bad_model(text: &str, args: &[&str]) -> (i32, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, text).unwrap();
    let mut full: Vec<&str> = args.to_vec();
    full.push("bad.toml");
    let out = ambkit_in(dir.path(), &full);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn assert_bad(text: &str, args: &[&str], line: usize, fragment: &str) {
    let (code, err) = bad_model(text, args);
    assert_eq!(code, 2, "bad input exits with 2; stderr:\n{err}");
    let location = format!("bad.toml:{line}:");
    assert!(err.contains(&location), "expected {location} in\n{err}");
    // miette wraps long messages at the terminal width: compare with the wrapping undone.
    let flat: String = err
        .replace('│', " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(flat.contains(fragment), "expected {fragment:?} in\n{err}");
}

#[test]
fn bad_unit_of_the_wrong_dimension() {
    assert_bad(
        "[transfer_function]\nnumerator = [1.0]\ndenominator = [1.0, 1.0]\nsample_time = \"0.5 mm\"\n",
        &["lti", "eig"],
        4,
        "expected a time",
    );
}

#[test]
fn bad_unknown_key() {
    assert_bad(
        "[transfer_function]\nnumerator = [1.0]\ndenominater = [1.0, 1.0]\n",
        &["lti", "eig"],
        3,
        "unknown key",
    );
}

#[test]
fn bad_non_square_a() {
    assert_bad(
        "[state_space]\na = [[1.0, 2.0]]\n",
        &["lti", "eig"],
        2,
        "square",
    );
}

#[test]
fn bad_mismatched_b_and_c() {
    assert_bad(
        "[state_space]\na = [[0.0, 1.0], [-2.0, -3.0]]\nb = [[0.0], [1.0]]\nc = [[1.0, 0.0, 0.0]]\n",
        &["lti", "bode"],
        4,
        "c",
    );
    assert_bad(
        "[state_space]\na = [[0.0, 1.0], [-2.0, -3.0]]\nb = [[0.0], [1.0], [2.0]]\n",
        &["lti", "eig"],
        3,
        "b",
    );
}

#[test]
fn bad_nan_entry() {
    assert_bad(
        "[state_space]\na = [[nan, 1.0], [0.0, -1.0]]\n",
        &["lti", "eig"],
        2,
        "finite",
    );
}

#[test]
fn bad_empty_polynomial() {
    assert_bad(
        "[transfer_function]\nnumerator = []\ndenominator = [1.0, 1.0]\n",
        &["lti", "step"],
        2,
        "numerator",
    );
}

#[test]
fn bad_command_line_values_exit_2() {
    let out = ambkit(&["lti", "c2d", &example("second_order.toml"), "--ts", "3 kg"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr).replace('│', " ");
    assert!(
        err.split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
            .contains("expected a time")
    );
    let out = ambkit(&["lti", "eig", "no/such/file.toml"]);
    assert_eq!(out.status.code(), Some(2));
    let out = ambkit(&["lti", "frobnicate"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn json_mode_prints_nothing_else_on_stdout() {
    let out = ambkit(&[
        "lti",
        "margins",
        &example("type1_loop.toml"),
        "--json",
        "--quiet",
    ]);
    assert!(out.status.success());
    let _: Value = serde_json::from_slice(&out.stdout).unwrap();
    let quiet = ambkit(&["lti", "eig", &example("modes.toml"), "--quiet"]);
    assert!(quiet.status.success() && quiet.stdout.is_empty());
}

#[test]
fn eig_accepts_a_model_with_only_a() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("a.toml"),
        "[state_space]\na = [[0.0, 1.0], [-4.0, 0.0]]\n",
    )
    .unwrap();
    let out = ambkit_in(dir.path(), &["lti", "eig", "a.toml", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    // Eigenvalues +-2j: an undamped pair, which is not asymptotically stable.
    assert_eq!(v["stable"], Value::Bool(false));
    let pair = &v["table"]["complex"][0];
    assert!(close(
        pair["imaginary_rad_per_s"].as_f64().unwrap(),
        2.0,
        1e-12
    ));
    assert!(close(
        pair["frequency_Hz"].as_f64().unwrap(),
        1.0 / std::f64::consts::PI,
        1e-12
    ));
}

#[test]
fn state_space_example_with_npy_matrix_runs_every_verb() {
    let file = example("state_space.toml");
    for args in [
        vec!["lti", "eig", file.as_str()],
        vec!["lti", "bode", file.as_str(), "--points", "20"],
        vec!["lti", "step", file.as_str(), "--points", "50"],
        vec![
            "lti",
            "c2d",
            file.as_str(),
            "--ts",
            "50 us",
            "--method",
            "zoh",
        ],
    ] {
        let out = ambkit(&args);
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn margins_flag_open_loop_unstable_plants_and_check_the_closed_loop() {
    // The bearing axis of state_space.toml is open-loop unstable (a pole at +282.8 1/s)
    // and has no controller: the unity-feedback loop stays unstable.
    let v = json(&["lti", "margins", &example("state_space.toml"), "--json"]);
    assert_eq!(v["open_loop_unstable_poles"].as_u64(), Some(1));
    assert_eq!(v["closed_loop_stable"], Value::Bool(false));
    // The integrator of the type-1 loop is on the boundary, not counted.
    let v = json(&["lti", "margins", &example("type1_loop.toml"), "--json"]);
    assert_eq!(v["open_loop_unstable_poles"].as_u64(), Some(0));
    assert_eq!(v["closed_loop_stable"], Value::Bool(true));
}
