//! End-to-end tests of `ambkit lgmss simulate` on examples/lgmss/eight_coil.toml:
//! every scenario (short durations), the CSV header, the JSON keys, the plot and
//! bad input.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test helpers fail loudly by design"
)]

use serde_json::Value;

mod common;

use common::*;

const EXAMPLE: &str = "examples/lgmss/eight_coil.toml";

fn f(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

const KEYS: [&str; 20] = [
    "model",
    "scenario",
    "force_model",
    "duration_s",
    "coil_names",
    "current_limits_A",
    "max_position_error_m",
    "max_attitude_error_deg",
    "max_current_ratio",
    "saturated",
    "settled",
    "settling_time_s",
    "final_position_error_m",
    "steps",
    "evaluations",
    "state_names",
    "time_s",
    "state",
    "attitude_error_deg",
    "currents_A",
];

#[test]
fn release_json_has_the_contract_keys() {
    let v = json(&[
        "lgmss",
        "simulate",
        EXAMPLE,
        "--scenario",
        "release",
        "--duration",
        "0.05",
        "--json",
    ]);
    for key in KEYS {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["scenario"], "release");
    assert_eq!(v["force_model"], "expansion");
    assert_eq!(v["time_s"].as_array().unwrap().len(), 51);
    assert_eq!(v["state"][0].as_array().unwrap().len(), 13);
    assert_eq!(v["currents_A"][0].as_array().unwrap().len(), 8);
    // Released from 5 mm in x, y and z.
    assert!((f(&v["max_position_error_m"]) - 0.005 * 3f64.sqrt()).abs() < 1e-12);
    assert!(f(&v["max_current_ratio"]) <= 1.0);
    let z0 = f(&v["state"][0][2]);
    let z_end = f(&v["state"][50][2]);
    assert!(
        (z0 - 0.005).abs() < 1e-15 && z_end < z0,
        "moves back towards the origin"
    );
}

#[test]
fn step_and_yaw360_run_and_print_the_summary() {
    let out = ambkit(&[
        "lgmss",
        "simulate",
        EXAMPLE,
        "--scenario",
        "step",
        "--duration",
        "0.05",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    for needle in [
        "Scenario 'step'",
        "max position error",
        "settled",
        "max |I|/limit",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
    // The full default duration (10 s) with the implicit integrator.
    let v = json(&[
        "lgmss",
        "simulate",
        EXAMPLE,
        "--scenario",
        "yaw360",
        "--integrator",
        "rosenbrock",
        "--sample",
        "0.01",
        "--json",
    ]);
    assert!(f(&v["max_position_error_m"]) < 2e-3);
    assert!(f(&v["max_attitude_error_deg"]) < 2.0);
    assert_eq!(v["scenario"], "yaw360");
    let yaw = v["commanded_yaw_deg"].as_array().unwrap();
    assert!((f(yaw.last().unwrap()) - 360.0).abs() < 1e-9);
    assert!(f(&v["max_current_ratio"]) <= 1.0);
}

#[test]
fn csv_header_and_plot_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let svg = dir.path().join("run.svg");
    let out = ambkit(&[
        "lgmss",
        "simulate",
        EXAMPLE,
        "--scenario",
        "release",
        "--duration",
        "0.02",
        "--integrator",
        "rk4",
        "--step",
        "1e-5",
        "--csv",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty(), "--quiet prints nothing");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with(
        "time (s),x (m),y (m),z (m),v_x (m/s),v_y (m/s),v_z (m/s),q0,q1,q2,q3,Omega_x (rad/s),Omega_y (rad/s),Omega_z (rad/s),theta_x (deg),theta_y (deg),theta_z (deg),commanded yaw (deg),roll error (deg),pitch error (deg),yaw error (deg),I[inner 0 deg] (A),"
    ), "{header}");
    assert!(header.ends_with("T_x (N m),T_y (N m),T_z (N m),F_x (N),F_y (N),F_z (N)"));
    let columns = header.split(',').count();
    assert_eq!(columns, 1 + 13 + 3 + 1 + 3 + 8 + 6);
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 21);
    assert!(rows.iter().all(|r| r.split(',').count() == columns));
    let plot = std::fs::read_to_string(&svg).unwrap();
    assert!(plot.contains("<svg") && plot.contains("Coil currents"));
}

#[test]
fn bad_scenario_and_model_are_input_errors() {
    for (args, needles) in [
        (&["--scenario", "sideways"][..], &["sideways", "yaw360"][..]),
        (
            &["--scenario", "release", "--model", "magic"][..],
            &["expansion"][..],
        ),
        (
            &["--scenario", "release", "--integrator", "euler"][..],
            &["rosenbrock"][..],
        ),
        (
            &["--scenario", "release", "--duration", "-1"][..],
            &["duration"][..],
        ),
    ] {
        let mut all = vec!["lgmss", "simulate", EXAMPLE];
        all.extend_from_slice(args);
        let out = ambkit(&all);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(needles.iter().all(|n| err.contains(n)), "{args:?}: {err}");
    }
}

/// The default controller is digital (1 ms); `--controller digital
/// --sample-time "2 ms"` holds every current over 2 ms (equal over each pair
/// of 1 ms output samples), the full yaw360 scenario stays within 2 mm and 2
/// degrees, and `--integrator` implies the continuous controller.
#[test]
fn digital_controller_holds_currents_and_tracks_yaw360() {
    let v = json(&[
        "lgmss",
        "simulate",
        EXAMPLE,
        "--scenario",
        "release",
        "--duration",
        "0.05",
        "--json",
    ]);
    assert_eq!(v["controller"], "digital");
    assert!((f(&v["sample_time_s"]) - 1e-3).abs() < 1e-15);
    let v = json(&[
        "lgmss",
        "simulate",
        EXAMPLE,
        "--scenario",
        "release",
        "--duration",
        "0.02",
        "--controller",
        "digital",
        "--sample-time",
        "2 ms",
        "--json",
    ]);
    assert!((f(&v["sample_time_s"]) - 2e-3).abs() < 1e-15);
    let currents = v["currents_A"].as_array().unwrap();
    assert_eq!(currents.len(), 21);
    for k in (0..20).step_by(2) {
        assert_eq!(
            currents[k],
            currents[k + 1],
            "held over [{k}, {}] ms",
            k + 2
        );
    }
    assert_ne!(currents[0], currents[2], "a new sample every 2 ms");
    let v = json(&[
        "lgmss",
        "simulate",
        EXAMPLE,
        "--scenario",
        "yaw360",
        "--controller",
        "digital",
        "--sample",
        "0.01",
        "--json",
    ]);
    assert!(f(&v["max_position_error_m"]) < 2e-3);
    assert!(f(&v["max_attitude_error_deg"]) < 2.0);
    assert!(f(&v["max_current_ratio"]) < 1.0);
    assert_eq!(v["settled"], true);
    let v = json(&[
        "lgmss",
        "simulate",
        EXAMPLE,
        "--scenario",
        "release",
        "--duration",
        "0.002",
        "--integrator",
        "rosenbrock",
        "--json",
    ]);
    assert_eq!(v["controller"], "continuous");
    assert!(v["sample_time_s"].is_null());
}

/// Bad controller arguments are input errors that name the flag.
#[test]
fn bad_controller_arguments_are_input_errors() {
    for (args, needle) in [
        (&["--controller", "analog"][..], "continuous"),
        (&["--sample-time", "-1 ms"][..], "sample-time"),
        (&["--sample-time", "fast"][..], "sample-time"),
        (
            &["--controller", "continuous", "--sample-time", "1 ms"][..],
            "digital",
        ),
        (
            &["--controller", "digital", "--integrator", "rk4"][..],
            "continuous",
        ),
        (&["--controller", "continuous", "--delay"][..], "--delay"),
    ] {
        let mut all = vec!["lgmss", "simulate", EXAMPLE, "--scenario", "release"];
        all.extend_from_slice(args);
        let out = ambkit(&all);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

/// `--delay`: the digital loop with a one-sample computation delay settles
/// the release and says so in the JSON and the text.
#[test]
fn computation_delay_is_reported_and_settles() {
    let args = [
        "lgmss",
        "simulate",
        EXAMPLE,
        "--scenario",
        "release",
        "--delay",
    ];
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let v = json(&with_json);
    assert_eq!(v["computation_delay"], Value::Bool(true));
    assert_eq!(v["controller"], "digital");
    assert_eq!(v["settled"], Value::Bool(true));
    let text = ambkit(&args);
    assert!(String::from_utf8_lossy(&text.stdout).contains("one-sample computation delay"));
}
