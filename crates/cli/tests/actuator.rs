//! End-to-end tests of `ambkit actuator analyze` and `ambkit actuator force-map` on the
//! bundled examples/actuators and on bad input.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test helpers outside #[test] functions fail loudly by design"
)]

use serde_json::Value;

mod common;

use common::*;

/// An example file under examples/actuators/.
fn example(name: &str) -> String {
    example_file(&format!("actuators/{name}"))
}

const MU0: f64 = 4.0e-7 * std::f64::consts::PI;

fn num(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

/// Spec 2.11.1 (tolerance 1e-9 relative against the exact closed forms).
///
/// With `I_b = 2 g B_b / (N mu0)` from the exact flux density, `K_i = mu0 N^2 I_b A / g^2
/// = 2 N A B_b / g = 178.5 N/A` exactly (the text prints 178.5 from the rounded 6.32 A),
/// and `K_x = -mu0 N^2 A I_b^2 / g^3 = -4 A B_b^2 / (mu0 g) = -1.504e6 N/m`. The text
/// prints -1.52e6: its own numbers give -1.504e6 (a slip of 1.1 %), so the printed value
/// is checked only to 2 %.
#[test]
fn sec_2_11_1_two_horseshoes_gain_and_stiffness() {
    let v = json(&[
        "actuator",
        "analyze",
        &example("two_horseshoes.toml"),
        "--json",
    ]);
    let (a, g, n, b) = (0.035 * 0.05, 0.75e-3, 85.0, 0.45);
    let i_b = 2.0 * g * b / (n * MU0);
    let k_i_exact = MU0 * n * n * i_b * a / (g * g);
    let k_x_exact = -MU0 * n * n * a * i_b * i_b / (g * g * g);
    let k_i = num(&v["current_gain_N_per_A"][0][0]);
    let k_x = num(&v["stiffness_N_per_m"][0][0]);
    assert!(
        close(k_i, k_i_exact, 1e-9),
        "K_i = {k_i}, exact {k_i_exact}"
    );
    assert!(close(k_i, 2.0 * n * a * b / g, 1e-9));
    assert!(close(k_i, 178.5, 5e-4), "printed 178.5 N/A, got {k_i}");
    assert!(
        close(k_x, k_x_exact, 1e-9),
        "K_x = {k_x}, exact {k_x_exact}"
    );
    assert!(close(k_x, -1.504e6, 1e-3));
    assert!(close(k_x, -1.52e6, 0.02), "printed -1.52e6 N/m, got {k_x}");
    assert!(close(num(&v["control_A"][1]), i_b, 1e-9));
    assert!(
        close(num(&v["control_A"][1]), 6.32, 1e-3),
        "printed I_b = 6.32 A"
    );
    for b_gap in v["gap_flux_density_T"].as_array().unwrap() {
        assert!(close(num(b_gap).abs(), 0.45, 1e-9));
    }
    // L = mu0 N^2 A / (2 g) per coil (two gaps in series), no coupling.
    let l = &v["inductance_H"];
    assert!(close(num(&l[0][0]), MU0 * n * n * a / (2.0 * g), 1e-9));
    assert!(num(&l[0][1]).abs() < 1e-12);
    assert_eq!(num(&v["force_N"][0]), 0.0);
}

#[test]
fn analyze_json_contract_keys() {
    let v = json(&["actuator", "analyze", &example("eight_pole.toml"), "--json"]);
    for key in [
        "force_N",
        "current_gain_N_per_A",
        "stiffness_N_per_m",
        "inductance_H",
        "gap_flux_density_T",
        "slew_rate_limit_N_per_s_per_V",
        "components",
        "controls",
        "coils",
        "gaps",
    ] {
        assert!(v.get(key).is_some(), "missing key {key} in {v}");
    }
    assert_eq!(v["components"], serde_json::json!(["fx", "fy"]));
    assert_eq!(v["force_N"].as_array().unwrap().len(), 2);
    assert_eq!(v["current_gain_N_per_A"].as_array().unwrap().len(), 2);
    assert_eq!(v["current_gain_N_per_A"][0].as_array().unwrap().len(), 3);
    assert_eq!(v["inductance_H"].as_array().unwrap().len(), 8);
    assert_eq!(v["gap_flux_density_T"].as_array().unwrap().len(), 8);
}

/// Spec 2.11.2 eight-pole at the centre: K_i = 4 mu0 A N^2 I_b / g^2 on the diagonal,
/// K_x = -4 mu0 A N^2 I_b^2 / g^3 (2.11.5 with n = 8), L = (mu0 N^2 A / 8 g)[7 -1 ...],
/// least-squares slew bound 4.828 V_sup I_b / g (tolerance 1e-9; 4.828 is 2 + 2 sqrt 2
/// to the printed digits).
#[test]
fn sec_2_11_2_eight_pole_gain_stiffness_inductance_slew() {
    let v = json(&["actuator", "analyze", &example("eight_pole.toml"), "--json"]);
    let (a, g, n) = (6e-4, 0.5e-3, 100.0);
    let i_b = num(&v["control_A"][2]);
    assert!(close(i_b, 0.4 * g / (MU0 * n), 1e-9));
    let k_i = 4.0 * MU0 * a * n * n * i_b / (g * g);
    let k_x = -4.0 * MU0 * a * n * n * i_b * i_b / (g * g * g);
    let gain = &v["current_gain_N_per_A"];
    let stiff = &v["stiffness_N_per_m"];
    assert!(close(num(&gain[0][0]), k_i, 1e-9) && close(num(&gain[1][1]), k_i, 1e-9));
    assert!(num(&gain[0][1]).abs() < 1e-9 * k_i);
    assert!(close(num(&stiff[0][0]), k_x, 1e-9) && close(num(&stiff[1][1]), k_x, 1e-9));
    let l0 = MU0 * n * n * a / (8.0 * g);
    assert!(close(num(&v["inductance_H"][0][0]), 7.0 * l0, 1e-9));
    assert!(close(num(&v["inductance_H"][0][1]), -l0, 1e-9));
    let ls = num(&v["slew_rate_least_squares_N_per_s_per_V"][0]);
    assert!(close(ls, (2.0 + 2.0 * 2f64.sqrt()) * i_b / g, 1e-9), "{ls}");
    assert!(close(ls, 4.828 * i_b / g, 1e-4));
}

/// Spec 2.11.4 six-pole with the rule of 2.11.5: K_i = 3 mu0 N^2 A I_b / g^2 and
/// K_x = -3 mu0 N^2 A I_b^2 / g^3 on the diagonal (tolerance 1e-9).
#[test]
fn sec_2_11_4_six_pole_gain_and_stiffness() {
    let v = json(&["actuator", "analyze", &example("six_pole.toml"), "--json"]);
    let (a, g, n) = (6e-4, 0.5e-3, 100.0);
    let i_b = num(&v["control_A"][2]);
    let k_i = 3.0 * MU0 * n * n * a * i_b / (g * g);
    let k_x = -3.0 * MU0 * n * n * a * i_b * i_b / (g * g * g);
    for k in 0..2 {
        assert!(close(num(&v["current_gain_N_per_A"][k][k]), k_i, 1e-9));
        assert!(close(num(&v["stiffness_N_per_m"][k][k]), k_x, 1e-9));
    }
}

#[test]
fn every_actuator_example_analyzes() {
    for entry in std::fs::read_dir(root().join("examples/actuators")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let v = json(&["actuator", "analyze", path.to_str().unwrap(), "--json"]);
            assert!(v["force_N"].is_array(), "{}", path.display());
        }
    }
}

#[test]
fn analyze_table_states_the_stiffness_sign_and_matrices() {
    let out = ambkit(&[
        "actuator",
        "analyze",
        &example("horseshoes_network.toml"),
        "--matrices",
        "--at",
        "x = 10 um",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    for needle in [
        "K_x = -df/dx",
        "Current gain K_i",
        "Inductance matrix",
        "Air gaps",
        "R (loop rows",
        "N (linkage)",
        "A_x",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
}

#[test]
fn currents_option_moves_the_operating_point() {
    let v = json(&[
        "actuator",
        "analyze",
        &example("two_horseshoes.toml"),
        "--currents",
        "i_x = 1 A",
        "--json",
    ]);
    // Spec 2.11.1 at x = 0: f = mu0 N^2 A I_b i_p / g^2 = K_i i_p.
    let f = num(&v["force_N"][0]);
    assert!(
        close(f, num(&v["current_gain_N_per_A"][0][0]) * 1.0, 1e-9),
        "{f}"
    );
}

#[test]
fn force_map_json_dimensions_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("map.svg");
    let v = json(&[
        "actuator",
        "force-map",
        &example("two_horseshoes.toml"),
        "--x",
        "-0.3 mm..0.3 mm",
        "--y",
        "-0.1 mm..0.1 mm",
        "--points",
        "7",
        "--plot",
        svg.to_str().unwrap(),
        "--json",
    ]);
    let fx = v["fx_N"].as_array().unwrap();
    assert_eq!(v["x_m"].as_array().unwrap().len(), 7);
    assert_eq!(v["y_m"].as_array().unwrap().len(), 7);
    assert_eq!(fx.len(), 7);
    assert!(fx.iter().all(|row| row.as_array().unwrap().len() == 7));
    // Spec 2.11.1 nonlinear law at i_p = 0: f = mu0 N^2 A I_b^2 g x / (g^2 - x^2)^2.
    let (a, g, n) = (0.035 * 0.05, 0.75e-3, 85.0);
    let i_b = 2.0 * g * 0.45 / (n * MU0);
    let x = num(&v["x_m"][6]);
    let want = MU0 * n * n * a * i_b * i_b * g * x / (g * g - x * x).powi(2);
    assert!(close(num(&fx[6][3]), want, 1e-9), "{} vs {want}", fx[6][3]);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
}

#[test]
fn bad_inputs_exit_2_with_lines_or_arguments() {
    // A file whose operating pose closes a gap: the error points at line 8.
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "[actuator]\ntype = \"two_horseshoes\"\npole_area = \"17.5 cm^2\"\ngap = \"0.75 mm\"\nturns = 85\n\n[operating_point]\npose = \"x = 0.8 mm\"\n",
    )
    .unwrap();
    let out = ambkit(&["actuator", "analyze", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("closes air gap") && err.contains("bad.toml:8:"),
        "{err}"
    );

    // An unknown branch in a coil's links: line and name.
    let bad2 = dir.path().join("links.toml");
    std::fs::write(
        &bad2,
        "[[actuator.node]]\nname = \"s\"\n[[actuator.node]]\nname = \"r\"\n[[actuator.gap]]\nname = \"g1\"\nfrom = \"s\"\nto = \"r\"\narea = 1e-4\nlength = 5e-4\nangle = 0\n[[actuator.coil]]\nname = \"c1\"\nturns = 10\nlinks = [[\"gap1\", 1]]\n",
    )
    .unwrap();
    let out = ambkit(&["actuator", "analyze", bad2.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("unknown branch \"gap1\"") && err.contains("links.toml:15:"),
        "{err}"
    );

    // --at closing a gap, an unknown control, a bad range: argument errors.
    for args in [
        vec!["actuator", "analyze", "EX", "--at", "x = 0.8 mm"],
        vec!["actuator", "analyze", "EX", "--currents", "i_z = 1 A"],
        vec!["actuator", "analyze", "EX", "--at", "x = 1 s"],
        vec![
            "actuator",
            "force-map",
            "EX",
            "--x",
            "-1 mm..1 mm",
            "--y",
            "0..1 um",
        ],
        vec![
            "actuator",
            "force-map",
            "EX",
            "--x",
            "0.3 mm",
            "--y",
            "0..1 um",
        ],
    ] {
        let ex = example("two_horseshoes.toml");
        let args: Vec<&str> = args
            .iter()
            .map(|a| if *a == "EX" { ex.as_str() } else { a })
            .collect();
        let out = ambkit(&args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("--at") || err.contains("--currents") || err.contains("--x"),
            "{err}"
        );
    }
}

#[test]
fn report_has_an_actuator_section() {
    let dir = tempfile::tempdir().unwrap();
    let out = ambkit(&[
        "report",
        &example("eight_pole.toml"),
        "--out",
        dir.path().to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html = std::fs::read_to_string(dir.path().join("index.html")).unwrap();
    assert!(html.contains("K_x = -df/dx") && html.contains("<svg"));
}

/// Issue 12: a thrust actuator has no radial load capacity: a clear error (exit 2),
/// no panic, no capacity of zero.
#[test]
fn capacity_of_a_thrust_actuator_is_a_clear_error() {
    let out = ambkit(&["actuator", "capacity", &example("thrust.toml")]);
    assert_eq!(out.status.code(), Some(2));
    let err = flat(&String::from_utf8_lossy(&out.stderr));
    assert!(
        err.contains("no force in Fx or Fy") && err.contains("thrust actuator"),
        "{err}"
    );
}

/// Issue 12: a saturation density whose pole forces overflow is refused at once, with
/// the value in exponent form and the valid range.
#[test]
fn capacity_with_an_overflowing_saturation_is_refused() {
    let out = ambkit(&[
        "actuator",
        "capacity",
        &example("eight_pole.toml"),
        "--saturation",
        "1e155 T",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = flat(&String::from_utf8_lossy(&out.stderr));
    assert!(
        err.contains("saturation = 1e155") && err.contains("below about 1e150 T"),
        "{err}"
    );
}

/// Issue 12 items 1, 2 through the CLI: `capacity table` is proven in every cell and
/// gives the closed forms (5 poles: `α = 5/8`, on a pole; 12-leg horseshoe: the support
/// at `3π/n`, 1.6730326; 12 independent: `½ (1 + 2 cos 30° + 2 cos 60°)` on a pole, the
/// text's 0.364).
#[test]
fn capacity_table_cells_are_proven_and_match_closed_forms() {
    let v = json(&[
        "capacity",
        "table",
        "--legs",
        "5,12",
        "--iron-ratio",
        "0.75",
        "--coils",
        "independent,horseshoe",
        "--json",
    ]);
    let rows = v["rows"].as_array().unwrap();
    let cell = |legs: u64, coils: &str| {
        rows.iter()
            .find(|r| r["legs"].as_u64() == Some(legs) && r["coils"] == coils)
            .unwrap()
    };
    assert!(rows.iter().all(|r| r["proven"] == true), "{v}");
    assert!(close(num(&cell(5, "independent")["alpha"]), 0.625, 1e-9));
    let c = |deg: f64| deg.to_radians().cos();
    assert!(close(
        num(&cell(12, "independent")["alpha"]),
        0.5 * (1.0 + 2.0 * c(30.0) + 2.0 * c(60.0)),
        1e-9
    ));
    assert!(close(
        num(&cell(12, "independent")["specific_capacity"]),
        0.364,
        2e-3
    ));
    assert!(close(
        num(&cell(12, "horseshoe")["alpha"]),
        1.673032607,
        1e-8
    ));
}
