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

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().expect("an array").iter().map(f).collect()
}

/// `lgmss model --exact --json` (issue 6, items 8-9): the contract keys of the
/// paper's model plus `model_kind`, `exact` and `difference_from_paper`; the
/// volume-integrated wrench at the exact I_o balances gravity (1e-12 of m_c g),
/// the paper's model is carried unchanged beside it (its A and I_o equal those of
/// the plain command to 1e-12), and the stiffnesses differ by a few to tens of
/// percent for the example core.
#[test]
fn model_exact_json_balances_the_volume_wrench_and_reports_the_difference() {
    let v = json(&["lgmss", "model", EXAMPLE, "--exact", "--json"]);
    let paper = json(&["lgmss", "model", EXAMPLE, "--json"]);
    for key in ["equilibrium_currents_A", "a", "b", "eigenvalues", "k"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["model_kind"], "exact");
    assert!(paper.get("model_kind").is_none());
    assert!(paper.get("difference_from_paper").is_none());
    assert_eq!(v["a"].as_array().unwrap().len(), 12);
    assert_eq!(v["b"][0].as_array().unwrap().len(), 8);
    assert_eq!(v["eigenvalues"].as_array().unwrap().len(), 12);
    let mg = f(&v["mass_kg"]) * f(&v["gravity_m_per_s2"]);
    let l = 0.05;
    let force = numbers(&v["equilibrium_force_N"]);
    let torque = numbers(&v["equilibrium_torque_N_m"]);
    assert!((force[2] - mg).abs() < 1e-12 * mg, "{force:?}");
    assert!(force[0].abs() < 1e-12 * mg && force[1].abs() < 1e-12 * mg);
    assert!(
        torque.iter().all(|t| t.abs() < 1e-12 * mg * l),
        "{torque:?}"
    );
    assert!(f(&v["exact"]["equilibrium_residual_relative"]) < 1e-12);
    assert_eq!(
        numbers(&v["exact"]["quadrature_nodes"]),
        vec![8.0, 5.0, 12.0]
    );
    let d = &v["difference_from_paper"];
    let (ip, ip_plain) = (
        numbers(&d["equilibrium_currents_A"]),
        numbers(&paper["equilibrium_currents_A"]),
    );
    for (a, b) in ip.iter().zip(&ip_plain) {
        assert!(close(*a, *b, 1e-12), "{a} vs {b}");
    }
    for (ra, rb) in d["a"]
        .as_array()
        .unwrap()
        .iter()
        .zip(paper["a"].as_array().unwrap())
    {
        for (a, b) in numbers(ra).iter().zip(numbers(rb)) {
            assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} vs {b}");
        }
    }
    // The exact currents differ from the paper's (the lift of the paper's I_o
    // falls short by the finite-size terms).
    let ie = numbers(&v["equilibrium_currents_A"]);
    let rel = f(&d["currents_relative"]);
    assert!(rel > 1e-3 && rel < 0.5, "{rel}");
    assert!(
        ie.iter()
            .zip(&ip)
            .any(|(a, b)| (a - b).abs() > 1e-3 * b.abs())
    );
    assert!(f(&d["paper_currents_residual"][5]).abs() > 1e-3 * mg);
    let smax = f(&d["stiffness_max_relative"]);
    assert!(smax > 1e-2 && smax < 1.0, "{smax}");
    // dF_z/dz: exact vs paper, the stated relative difference.
    let kz_exact = f(&v["exact"]["magnetic_jacobian"][5][5]);
    let kz_paper = f(&d["magnetic_jacobian"][5][5]);
    let kz_rel = f(&d["stiffness_relative"][5][5]);
    assert!(close(kz_rel, (kz_exact - kz_paper) / kz_paper.abs(), 1e-12));
    assert!(kz_rel.abs() > 1e-2, "{kz_rel}");
    assert_eq!(d["eigenvalues"].as_array().unwrap().len(), 12);
    assert!(f(&d["b_max_relative"]) > 1e-3);
}

/// `--quadrature`: a coarser rule gives nearly the same exact model (4x3x8 vs
/// the default 8x5x12: A within 1e-3 of each row's scale), text output carries
/// the comparison tables, and bad node counts or `--quadrature` without
/// `--exact` exit 2.
#[test]
fn model_exact_quadrature_text_and_bad_arguments() {
    let fine = json(&["lgmss", "model", EXAMPLE, "--exact", "--json"]);
    let coarse = json(&[
        "lgmss",
        "model",
        EXAMPLE,
        "--exact",
        "--quadrature",
        "4x3x8",
        "--json",
    ]);
    for (ra, rb) in fine["a"]
        .as_array()
        .unwrap()
        .iter()
        .zip(coarse["a"].as_array().unwrap())
    {
        let (ra, rb) = (numbers(ra), numbers(rb));
        let scale = ra.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        for (a, b) in ra.iter().zip(&rb) {
            assert!((a - b).abs() <= 1e-3 * scale, "{a} vs {b}");
        }
    }
    let out = ambkit(&["lgmss", "model", EXAMPLE, "--exact"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for want in [
        "Exact model (issue 6, item 9)",
        "Stiffness, exact vs paper",
        "dF_z/dz",
        "Eigenvalues of A, exact vs paper",
    ] {
        assert!(text.contains(want), "missing {want:?} in {text}");
    }
    for args in [
        vec![
            "lgmss",
            "model",
            EXAMPLE,
            "--exact",
            "--quadrature",
            "8x0x12",
        ],
        vec!["lgmss", "model", EXAMPLE, "--exact", "--quadrature", "8x5"],
        vec!["lgmss", "model", EXAMPLE, "--quadrature", "8x5x12"],
    ] {
        let out = ambkit(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
    }
}
