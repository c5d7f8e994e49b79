//! CLI tests of the capacity commands (spec 2.12): `ambkit actuator capacity` on the
//! bundled eight-pole example and `ambkit capacity table` (spec Table 2.3 layout).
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
