//! CLI tests of the capacity and design commands (spec 2.12, 3.6, 5.2-5.4):
//! `ambkit actuator capacity` on the bundled eight-pole example, `ambkit capacity table`
//! (spec Table 2.3 layout), `ambkit design size` and `ambkit design search`.
#![allow(clippy::unwrap_used, clippy::expect_used, reason = "test helpers")]

mod common;

use common::*;

/// An example file under examples/.
fn example(name: &str) -> String {
    example_file(name)
}

/// Spec 2.12.1: the eight-pole stator's limiting capacity α = (1 + √2)/2 = 1.2071 on a
/// pole, (cos 22.5° + cos 67.5°) = 1.30656 between poles (tolerance 1e-6).
#[test]
fn sec_2_12_1_actuator_capacity_json_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("polar.svg");
    let v = json(&[
        "actuator",
        "capacity",
        &example("actuators/eight_pole.toml"),
        "--directions",
        "8",
        "--plot",
        svg.to_str().unwrap(),
        "--json",
    ]);
    let alpha = v["alpha"].as_f64().unwrap();
    assert!((alpha - (1.0 + 2f64.sqrt()) / 2.0).abs() < 1e-6, "{alpha}");
    let polar = v["polar"].as_array().unwrap();
    assert_eq!(polar.len(), 8);
    let unit = v["unit_force_N"].as_f64().unwrap();
    for p in polar {
        assert!(p["gap_N"].as_f64().unwrap() <= 1e-6 * unit);
        assert_eq!(p["flux_density_T"].as_array().unwrap().len(), 8);
    }
    assert!(v["min_capacity_N"].as_f64().unwrap() > 0.0);
    assert!(v["worst_direction_deg"].is_number());
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<polygon"));
}

#[test]
fn sec_2_12_actuator_capacity_current_law() {
    let v = json(&[
        "actuator",
        "capacity",
        &example("actuators/eight_pole.toml"),
        "--directions",
        "4",
        "--mode",
        "current-law",
        "--json",
    ]);
    let lim = json(&[
        "actuator",
        "capacity",
        &example("actuators/eight_pole.toml"),
        "--directions",
        "4",
        "--json",
    ]);
    let c = v["min_capacity_N"].as_f64().unwrap();
    assert!(c > 0.0 && c <= lim["min_capacity_N"].as_f64().unwrap() + 1e-9);
}

#[test]
fn bad_capacity_arguments_exit_2() {
    let out = ambkit(&[
        "actuator",
        "capacity",
        &example("actuators/eight_pole.toml"),
        "--directions",
        "0",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let out = ambkit(&["capacity", "table", "--iron-ratio", "1.5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("iron"));
}

/// Spec 2.12.2: the 12-leg, f_i = 0.75, independent entry f_c = 0.364 (tolerance 5e-4).
#[test]
fn sec_2_12_2_capacity_table_json() {
    let v = json(&[
        "capacity",
        "table",
        "--legs",
        "3,4,6,8,12",
        "--iron-ratio",
        "0.5,0.75",
        "--coils",
        "independent,horseshoe",
        "--json",
    ]);
    let rows = v["rows"].as_array().unwrap();
    let fc = rows
        .iter()
        .find(|r| {
            r["legs"] == 12 && r["coils"] == "independent" && r["iron_ratio"].as_f64() == Some(0.75)
        })
        .unwrap()["specific_capacity"]
        .as_f64()
        .unwrap();
    assert!((fc - 0.364).abs() < 5e-4, "{fc}");
    let out = ambkit(&["capacity", "table"]);
    assert!(out.status.success());
}

/// `design size` on the four example specs: the JSON contract keys and the text's
/// numbers (exact values; see crates/design/tests for the printed ones and errata).
/// 3.6: A_g 5.0383e-4 m², w 1.8665 cm, l 2.6994 cm, r_c 3.7813 cm, r_s 4.7146 cm.
/// 5.2: A_g 1.8267e-3 m², r_j 5.803 cm, 50A8. 5.3: 25A20, N = 42, I_b 9.1762 A,
/// A_c 1.8168 cm², r_c 7.4032 cm, r_s 8.8260 cm. 5.4: 12A8, N = 88, I_b 4.9975 A,
/// A_c 1.8484 cm², r_c 7.2372 cm, r_s 7.6546 cm. Tolerance 1e-4 relative.
#[test]
fn sec_3_6_and_5_2_to_5_4_design_size_json_contract() {
    let size = |name: &str| {
        json(&[
            "design",
            "size",
            &example(&format!("design/{name}.toml")),
            "--json",
        ])
    };
    let keys = [
        "gap_area_m2",
        "journal_radius_m",
        "pole_width_m",
        "axial_length_m",
        "coil_area_m2",
        "coil_space_radius_m",
        "stator_radius_m",
        "turns",
        "bias_current_A",
        "amplifier",
        "kva",
        "weights_kg",
    ];
    let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap();
    let s36 = size("sec_3_6");
    for k in keys {
        assert!(s36.get(k).is_some(), "3.6 lacks {k}");
    }
    assert!(close(f(&s36, "gap_area_m2"), 5.0383e-4, 1e-4));
    assert!(close(f(&s36, "pole_width_m"), 1.8665e-2, 1e-4));
    assert!(close(f(&s36, "axial_length_m"), 2.6994e-2, 1e-4));
    assert!(close(f(&s36, "coil_space_radius_m"), 3.7813e-2, 1e-4));
    assert!(close(f(&s36, "stator_radius_m"), 4.7146e-2, 1e-4));
    assert!(s36["amplifier"].is_null() && s36["turns"].is_null());
    let s52 = size("sec_5_2");
    assert!(close(f(&s52, "gap_area_m2"), 1.82668e-3, 1e-4));
    assert!(close(f(&s52, "journal_radius_m"), 5.803e-2, 1e-4));
    assert_eq!(s52["amplifier"], "50A8");
    let s53 = size("sec_5_3");
    for k in keys {
        assert!(s53.get(k).is_some(), "5.3 lacks {k}");
    }
    for k in ["stator", "coils", "journal", "total"] {
        assert!(s53["weights_kg"][k].as_f64().unwrap() > 0.0);
    }
    assert_eq!(s53["amplifier"], "25A20");
    assert_eq!(f(&s53, "turns"), 42.0);
    assert!(close(f(&s53, "bias_current_A"), 9.1762, 1e-4));
    assert!(close(f(&s53, "kva"), 4.4252, 1e-4));
    assert!(close(f(&s53, "coil_area_m2"), 1.8168e-4, 1e-4));
    assert!(close(f(&s53, "coil_space_radius_m"), 7.4032e-2, 1e-4));
    assert!(close(f(&s53, "stator_radius_m"), 8.8260e-2, 1e-4));
    let s54 = size("sec_5_4");
    assert_eq!(s54["amplifier"], "12A8");
    assert_eq!(f(&s54, "turns"), 88.0);
    assert!(close(f(&s54, "bias_current_A"), 4.9975, 1e-4));
    assert!(close(f(&s54, "coil_area_m2"), 1.8484e-4, 1e-4));
    assert!(close(f(&s54, "coil_space_radius_m"), 7.2372e-2, 1e-4));
    assert!(close(f(&s54, "stator_radius_m"), 7.6546e-2, 1e-4));
    // The text output has the tables.
    let out = ambkit(&["design", "size", &example("design/sec_5_3.toml")]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("25A20") && text.contains("total weight"),
        "{text}"
    );
}

/// `design search`: a small space written to a temp spec; the best weight is no heavier
/// than the 5.4 hand design, the Pareto plot is written, and the JSON has the front.
#[test]
fn design_search_json_pareto_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("search.toml");
    std::fs::write(
        &spec,
        r#"
[requirements]
peak_force = "6500 N"
rms_force = "3500 N"
slew_rate = "5e6 N/s"
gap = "0.6 mm"
shaft_radius = "5 cm"
max_speed = "8000 rpm"
[search]
poles = [8, 12]
coils = ["independent", "horseshoe"]
iron_ratio = ["square", 0.25, 0.35]
flux_splitting = [0.5, 1.0]
materials = ["vanadium-permendur"]
"#,
    )
    .unwrap();
    let svg = dir.path().join("pareto.svg");
    let v = json(&[
        "design",
        "search",
        spec.to_str().unwrap(),
        "--pareto",
        "weight,kva",
        "--plot",
        svg.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["candidates"], 24);
    assert!(v["feasible"].as_u64().unwrap() > 0);
    let best = v["best"]["objectives"]["weight"].as_f64().unwrap();
    let hand = json(&["design", "size", &example("design/sec_5_4.toml"), "--json"]);
    assert!(best <= hand["weights_kg"]["total"].as_f64().unwrap() * (1.0 + 1e-12));
    assert!(!v["pareto"].as_array().unwrap().is_empty());
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    // The bundled 10^5-candidate example is a valid spec (not run here: see the bench).
    let out = ambkit(&[
        "design",
        "search",
        spec.to_str().unwrap(),
        "--objective",
        "copper-loss",
    ]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("Best copper-loss"));
}

/// Impossible requirements and bad specs: the binding constraint or the line is named.
#[test]
fn design_bad_inputs_name_the_constraint_or_line() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    };
    let req = r#"
[requirements]
peak_force = "6500 N"
rms_force = "3500 N"
slew_rate = "5e12 N/s"
gap = "0.6 mm"
shaft_radius = "5 cm"
"#;
    // A slew rate no amplifier reaches: exit 1, the binding constraint named.
    let f = write("slew.toml", &format!("{req}[search]\npoles = [8, 12]\n"));
    let out = ambkit(&["design", "search", &f]);
    assert_eq!(out.status.code(), Some(1));
    // The message is printed once (issue 11), wrapped by miette: compare unwrapped.
    let err = flat(&String::from_utf8_lossy(&out.stderr));
    assert!(
        err.contains("binding constraint") && err.contains("amplifier"),
        "{err}"
    );
    let out = ambkit(&["design", "size", &f]);
    assert_eq!(out.status.code(), Some(1));
    // An iron ratio outside (0, 1): exit 2 with the line.
    let f = write(
        "iron.toml",
        &format!(
            "{}[choices]\niron_ratio = 1.2\n",
            req.replace("5e12", "5e6")
        ),
    );
    let out = ambkit(&["design", "size", &f]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("iron_ratio") && err.contains("0 < f_i < 1"),
        "{err}"
    );
    assert!(err.contains("iron.toml:9:14"), "no line number: {err}");
    // An empty catalog.
    let f = write(
        "empty.toml",
        &format!("{}[catalog]\namplifier = []\n", req.replace("5e12", "5e6")),
    );
    let out = ambkit(&["design", "size", &f]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("catalog is empty"));
    // A single design beyond the journal-speed limit says so.
    let f = write(
        "fast.toml",
        &format!("{}max_speed = \"200000 rpm\"\n", req.replace("5e12", "5e6")),
    );
    let v = json(&["design", "size", &f, "--json"]);
    let violations = v["violations"].as_array().unwrap();
    assert!(
        violations
            .iter()
            .any(|x| x.as_str().unwrap().contains("surface speed")),
        "{violations:?}"
    );
    // A search spec without [search].
    let f = write("nosearch.toml", &req.replace("5e12", "5e6"));
    let out = ambkit(&["design", "search", &f]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("[search]"));
}
