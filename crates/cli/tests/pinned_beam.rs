//! The book's pinned beam (issue 12 item 7) through the CLI:
//! `examples/rotor/pinned_beam.toml` (Table 8.3's controller) and
//! `pinned_beam_printed_pid.toml` (the printed expanded PID): the poles/zeros and
//! closed-loop EIGS tables, and the report's rotor section showing both.
#![allow(clippy::unwrap_used, clippy::expect_used, reason = "test helpers")]

use serde_json::Value;

mod common;

use common::*;

const BEAM: &str = "examples/rotor/pinned_beam.toml";
const PRINTED: &str = "examples/rotor/pinned_beam_printed_pid.toml";

fn f(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

/// Spec Table 8.1 of the book's beam from `system poles-zeros --json` (regression,
/// 1e-6 relative; the same numbers as the library test in ambkit-rotor).
#[test]
fn sec_8_15_1_table_8_1_poles_zeros_json() {
    let v = json(&[
        "system",
        "poles-zeros",
        BEAM,
        "--input",
        "A.x",
        "--output",
        "S.x",
        "--json",
    ]);
    let hz = |k: &str| -> Vec<f64> {
        v[k].as_array()
            .unwrap()
            .iter()
            .map(|r| f(&r["hz"]))
            .filter(|h| *h > 1e-2)
            .collect()
    };
    let poles = [
        305.033349,
        835.487820,
        1364.039379,
        2321.339685,
        3700.928359,
    ];
    let zeros = [
        313.662168,
        746.668582,
        1154.927678,
        2045.538473,
        3858.077520,
    ];
    for (got, want) in [(hz("poles"), &poles), (hz("zeros"), &zeros)] {
        assert_eq!(got.len(), want.len(), "{got:?}");
        for (x, y) in got.iter().zip(want) {
            assert!((x - y).abs() <= 1e-6 * y, "{x} vs {y}");
        }
    }
    // the rigid pivot mode: its double pole at the origin, listed once like every other
    // mode (one row per pair), exactly 0 with undefined damping
    let origin: Vec<&Value> = v["poles"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| f(&r["hz"]) <= 1e-2)
        .collect();
    assert_eq!(origin.len(), 1, "{origin:?}");
    assert_eq!((f(&origin[0]["re"]), f(&origin[0]["im"])), (0.0, 0.0));
    assert!(origin[0]["damping"].is_null());
}

/// The real closed-loop roots of a model's `system stability --json`, one per plane.
fn real_roots(model: &str) -> Vec<f64> {
    let v = json(&["system", "stability", model, "--json"]);
    assert_eq!(v["stable"], Value::Bool(true));
    let r: Vec<f64> = v["real"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| f(&r["exponent"]))
        .collect();
    assert_eq!(r.len(), 4);
    vec![r[0], r[2]]
}

/// Spec Table 8.3 from `system stability --json` (regression, 1e-6 relative): the
/// book's controller gives real roots -32.995 and -559.21 1/s and the eight pairs;
/// the printed expansion (second example) -35.492 and -523.57 1/s (errata 36).
#[test]
fn sec_8_15_1_table_8_3_stability_json_both_controllers() {
    let v = json(&["system", "stability", BEAM, "--json"]);
    let hz: Vec<f64> = v["complex"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| f(&c["hz"]))
        .collect();
    assert_eq!(hz.len(), 16);
    let want = [
        278.489564, 313.580852, 732.364456, 1105.96704, 1887.24817, 2948.08139, 3816.01679,
        4082.85556,
    ];
    for (pair, y) in hz.chunks(2).zip(want) {
        assert!((pair[0] - y).abs() <= 1e-6 * y && (pair[1] - y).abs() <= 1e-6 * y);
    }
    for (x, y) in real_roots(BEAM).iter().zip([-32.9949442, -559.207388]) {
        assert!((x - y).abs() <= 1e-6 * y.abs(), "{x} vs {y}");
    }
    for (x, y) in real_roots(PRINTED).iter().zip([-35.4915264, -523.570309]) {
        assert!((x - y).abs() <= 1e-6 * y.abs(), "{x} vs {y}");
    }
}

/// The report's rotor section for the bundled beam shows both tables: the poles and
/// zeros (Table 8.1 layout) and the closed-loop EIGS table (Table 8.3 layout), with
/// the book beam's numbers as the tables print them.
#[test]
fn sec_8_15_1_report_shows_tables_8_1_and_8_3_of_the_book_beam() {
    let dir = tempfile::tempdir().unwrap();
    let out = ambkit(&[
        "report",
        BEAM,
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
    for needle in [
        "Rotor: pinned beam (spec 8.15.1)",
        "Poles and zeros from A.x to S.x (spec Tables 8.1/8.2)",
        "305.03",
        "313.66",
        "3858.1",
        "Interlacing violations: mode 2 (305.03 Hz), mode 6 (3700.9 Hz)",
        "EIGS form, spec Table 8.3",
        "Real eigenvalues",
        "-32.9949",
        "-559.207",
        "Complex eigenvalues",
        "278.49",
        "4082.86",
        "series form",
    ] {
        assert!(html.contains(needle), "the report lacks {needle:?}");
    }
}
