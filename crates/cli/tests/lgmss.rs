//! End-to-end tests of `ambkit lgmss model|yaw|control` and `ambkit field` on
//! examples/lgmss/eight_coil.toml and on bad input.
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

#[test]
fn model_json_has_the_contract_keys_and_lifts_the_core() {
    let v = json(&["lgmss", "model", EXAMPLE, "--json"]);
    for key in ["equilibrium_currents_A", "a", "b", "eigenvalues", "k"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    for key in ["bx", "by", "bxz", "byz", "bzz", "bxyz"] {
        assert_eq!(v["k"][key].as_array().unwrap().len(), 8, "{key}");
    }
    assert_eq!(v["a"].as_array().unwrap().len(), 12);
    assert_eq!(v["a"][0].as_array().unwrap().len(), 12);
    assert_eq!(v["b"][0].as_array().unwrap().len(), 8);
    assert_eq!(v["eigenvalues"].as_array().unwrap().len(), 12);
    assert!(v["eigenvalues"][0].get("re").is_some());
    // F_z = m_c g at I_o (eq. 51), the other force components zero.
    let mg = f(&v["mass_kg"]) * f(&v["gravity_m_per_s2"]);
    let force = v["equilibrium_force_N"].as_array().unwrap();
    assert!((f(&force[2]) - mg).abs() < 1e-9 * mg, "{force:?} vs {mg}");
    assert!(f(&force[0]).abs() < 1e-9 * mg && f(&force[1]).abs() < 1e-9 * mg);
    // The same from the K matrices and the currents: F_z = v M sum(K_zz I).
    let i: Vec<f64> = v["equilibrium_currents_A"]
        .as_array()
        .unwrap()
        .iter()
        .map(f)
        .collect();
    let bzz: f64 = v["k"]["bzz"]
        .as_array()
        .unwrap()
        .iter()
        .map(f)
        .zip(&i)
        .map(|(k, i)| k * i)
        .sum();
    assert!((f(&v["moment_A_m2"]) * bzz - mg).abs() < 1e-9 * mg);
    let turned = json(&["lgmss", "model", EXAMPLE, "--yaw", "30", "--json"]);
    assert!((f(&turned["yaw_deg"]) - 30.0).abs() < 1e-12);
}

#[test]
fn yaw_sweep_covers_361_angles_within_limits() {
    let v = json(&["lgmss", "yaw", EXAMPLE, "--no-torque", "--json"]);
    let angles = v["angles_deg"].as_array().unwrap();
    assert_eq!(angles.len(), 361);
    assert_eq!(f(&angles[360]), 360.0);
    let limits: Vec<f64> = v["current_limits_A"]
        .as_array()
        .unwrap()
        .iter()
        .map(f)
        .collect();
    for row in v["currents_A"].as_array().unwrap() {
        for (i, l) in row.as_array().unwrap().iter().map(f).zip(&limits) {
            assert!(i.abs() <= *l);
        }
    }
    assert_eq!(v["within_limits"], Value::Bool(true));
    assert!(f(&v["worst_utilization"]) <= 1.0);
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("currents.svg");
    let out = ambkit(&[
        "lgmss",
        "yaw",
        EXAMPLE,
        "--no-torque",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
}

#[test]
fn lqr_closed_loop_is_stable() {
    let v = json(&["lgmss", "control", EXAMPLE, "--json"]);
    assert_eq!(v["controllability_rank"], 12);
    assert!(!v["unstable_axes"].as_array().unwrap().is_empty());
    assert_eq!(v["closed_loop_stable"], Value::Bool(true));
    let cl = v["closed_loop"].as_array().unwrap();
    assert_eq!(cl.len(), 12);
    assert!(cl.iter().all(|c| f(&c["re"]) < 0.0));
    assert_eq!(v["lqr_gain"].as_array().unwrap().len(), 8);
}

#[test]
fn bad_inputs_exit_2_with_line_numbers() {
    let text = std::fs::read_to_string(root().join(EXAMPLE)).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            text.replace("height = \"0.10 m\"", "height = \"0 m\""),
            "height",
        ),
        (
            text.replace("radius = \"0.25 m\"", "radius = \"0.10 m\""),
            "overlap",
        ),
        (
            text.replace(
                "angles_deg = [45.0, 135.0, 225.0, 315.0]",
                "angles_deg = [0.0, 90.0, 180.0, 270.0]",
            ),
            "cannot produce",
        ),
        (text.replace("turns = 2000", "turnz = 2000"), "turnz"),
    ];
    for (k, (bad, what)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("bad{k}.toml"));
        std::fs::write(&path, bad).unwrap();
        let out = ambkit(&["lgmss", "model", path.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "case {k}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(what), "case {k}: {err}");
        assert!(
            err.contains(&format!("bad{k}.toml:")),
            "case {k}: no file:line in {err}"
        );
    }
    let out = ambkit(&["lgmss", "model", EXAMPLE, "--yaw", "ten"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn field_matches_the_library_at_a_point() {
    let dir = tempfile::tempdir().unwrap();
    let pts = dir.path().join("points.csv");
    std::fs::write(&pts, "x,y,z\n0.01, -0.02, 0.03\n0,0,0\n").unwrap();
    let v = json(&[
        "field",
        EXAMPLE,
        "--points",
        pts.to_str().unwrap(),
        "--gradients",
        "--json",
    ]);
    let model = ambkit_model::load_lgmss_model(&root().join(EXAMPLE)).unwrap();
    let lin = model.linear_model(0.0).unwrap();
    let e = model
        .suspension
        .array()
        .expansion([0.01, -0.02, 0.03], &lin.equilibrium_currents)
        .unwrap();
    for k in 0..3 {
        let got = f(&v["b_T"][0][k]);
        assert!(
            (got - e.b[k]).abs() <= 1e-12 * e.b[k].abs().max(1e-6),
            "{k}"
        );
        for j in 0..3 {
            let g = f(&v["gradient_T_per_m"][0][k][j]);
            assert!((g - e.gradient[k][j]).abs() <= 1e-10 * e.gradient[k][j].abs().max(1e-6));
        }
    }
    assert!(v["second_gradient_T_per_m2"][1][2][2][2].is_number());
    // At the centroid the equilibrium field is B_x = B_y = 0 (eq. 50).
    assert!(f(&v["b_T"][1][0]).abs() < 1e-12);
    let plain = json(&[
        "field",
        EXAMPLE,
        "--points",
        pts.to_str().unwrap(),
        "--json",
    ]);
    assert!(plain.get("gradient_T_per_m").is_none());
}
