//! CLI tests of `ambkit design coils` (spec 3.1-3.2, Table 3.1) on
//! examples/design/sec_3_2.toml and on bad coil-sizing specs.
#![allow(clippy::unwrap_used, clippy::expect_used, reason = "test helpers")]

use serde_json::Value;

mod common;

use common::*;

const SPEC: &str = "examples/design/sec_3_2.toml";

fn f(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

/// Spec Table 3.1 (held out in our copy; derived by the library): per-coil RMS
/// ampere-turns and areas of the six-pole example at 0.6 T and 0.3 T, from
/// `design coils --json` (tolerance 1e-4 A-turns, 1e-6 cm^2); the text's "about
/// 0.4 cm^2" and "about 0.31 cm^2"; the table, and the RMS currents with `turns`.
#[test]
fn sec_3_2_table_3_1_design_coils_json() {
    let v = json(&["design", "coils", SPEC, "--json"]);
    assert_eq!(v["selection_law"].as_array().unwrap().len(), 6);
    assert!((f(&v["gap_m"]) - 0.2e-3).abs() < 1e-15);
    assert!((f(&v["gap_area_m2"]) - 1e-3).abs() < 1e-15);
    assert!((f(&v["current_density_A_per_m2"]) - 6e6).abs() < 1e-6);
    assert_eq!(v["turns"], Value::Null);
    let want = [
        (
            0.6,
            [117.8626, 106.7668, 84.5873, 73.5073, 84.5873, 106.7668],
            [0.392875, 0.355889, 0.281958, 0.245024, 0.281958, 0.355889],
        ),
        (
            0.3,
            [92.9411, 70.9542, 28.1135, 12.2390, 28.1135, 70.9542],
            [0.309804, 0.236514, 0.093712, 0.040797, 0.093712, 0.236514],
        ),
    ];
    let bias = v["bias"].as_array().unwrap();
    assert_eq!(bias.len(), 2);
    for (b, (bb, ni, area)) in bias.iter().zip(want) {
        assert!((f(&b["bias_density_T"]) - bb).abs() < 1e-15);
        // N I_b = B_b g0 / mu0 = 159.15 B_b (spec 3.2)
        assert!((f(&b["bias_ampere_turns"]) / bb - 159.155).abs() < 1e-3);
        // N / K_i = 1 / (15 B_b)
        assert!((f(&b["turns_per_gain_ampere_turns_per_N"]) * 15.0 * bb - 1.0).abs() < 1e-12);
        let coils = b["coils"].as_array().unwrap();
        assert_eq!(coils.len(), 6);
        for (j, c) in coils.iter().enumerate() {
            assert_eq!(c["coil"], Value::from(j + 1));
            assert!((f(&c["rms_ampere_turns"]) - ni[j]).abs() < 1e-4, "{c}");
            assert!((f(&c["area_m2"]) * 1e4 - area[j]).abs() < 1e-6, "{c}");
            assert_eq!(c["rms_current_A"], Value::Null);
        }
        assert_eq!(b["worst_coil"], Value::from(1));
    }
    assert!((f(&bias[0]["worst_area_m2"]) * 1e4 - 0.4).abs() < 0.01);
    assert!((f(&bias[1]["worst_area_m2"]) * 1e4 - 0.31).abs() < 0.005);

    let text = ambkit(&["design", "coils", SPEC]);
    assert!(text.status.success());
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("Table 3.1") && text.contains("117.86") && text.contains("0.30980"),
        "{text}"
    );
    let quiet = ambkit(&["design", "coils", SPEC, "--quiet"]);
    assert!(quiet.status.success() && quiet.stdout.is_empty());

    // with turns, the RMS currents |N I| / N
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("turns.toml");
    let spec = std::fs::read_to_string(root().join(SPEC)).unwrap();
    std::fs::write(&path, format!("{spec}turns = 100\n")).unwrap();
    let v = json(&["design", "coils", path.to_str().unwrap(), "--json"]);
    assert_eq!(v["turns"], Value::from(100.0));
    let c = &v["bias"][0]["coils"][0];
    assert!((f(&c["rms_current_A"]) - 1.178626).abs() < 1e-6, "{c}");
    let text = ambkit(&["design", "coils", path.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&text.stdout).contains("N = 100 turns"));
}

/// `ambkit report` of a coil-sizing spec has its Table 3.1 section.
#[test]
fn sec_3_2_report_of_a_coil_sizing_spec() {
    let dir = tempfile::tempdir().unwrap();
    let out = ambkit(&[
        "report",
        SPEC,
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
    for needle in ["Coil sizing: Spec 3.2", "Table 3.1", "117.86", "0.39288"] {
        assert!(html.contains(needle), "missing {needle}");
    }
}

/// Bad coil-sizing specs exit with 2 and name the key and line.
#[test]
fn design_coils_bad_inputs_name_the_key() {
    let spec = std::fs::read_to_string(root().join(SPEC)).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for (from, to, key) in [
        (
            "selection_law = \"six-pole\"",
            "selection_law = \"five-pole\"",
            "coil_sizing.selection_law",
        ),
        ("gap = \"0.2 mm\"", "gap = \"0.2 s\"", "coil_sizing.gap"),
        (
            "bias_density = [\"0.6 T\", \"0.3 T\"]",
            "bias_density = []",
            "coil_sizing.bias_density",
        ),
        (
            "static_force = [\"0 N\", \"200 N\"]",
            "static_force = [\"200 N\"]",
            "coil_sizing.static_force",
        ),
        (
            "copper_factor = 0.5",
            "copper_factor = 1.5",
            "coil_sizing.copper_factor",
        ),
        (
            "copper_factor = 0.5",
            "copper_factr = 0.5",
            "`copper_factr` in [coil_sizing]",
        ),
        (
            "selection_law = \"six-pole\"",
            "selection_law = [[0, 1, 1], [1, 0]]",
            "coil_sizing.selection_law[1]",
        ),
    ] {
        let text = spec.replace(from, to);
        assert_ne!(text, spec, "{from}");
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, &text).unwrap();
        let out = ambkit(&["design", "coils", path.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{to}");
        let err = String::from_utf8_lossy(&out.stderr);
        let line = text.lines().position(|l| l.contains(to)).unwrap() + 1;
        assert!(err.contains(key), "{to}: {err}");
        assert!(err.contains(&format!("bad.toml:{line}")), "{to}: {err}");
    }
    let out = ambkit(&["design", "coils", "no-such-file.toml"]);
    assert_eq!(out.status.code(), Some(2));
}
