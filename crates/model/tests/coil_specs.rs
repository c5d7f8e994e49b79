//! Coil-sizing specs (spec 3.1-3.2, Table 3.1): the bundled example reads into the
//! library's spec 3.2 case, a matrix law reads row by row, and bad values name the key.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail loudly by design"
)]

use std::path::Path;

use ambkit_design::{CoilSizingCase, SelectionLaw};
use ambkit_model::{load_coil_sizing_spec, parse_coil_sizing_spec};

/// examples/design/sec_3_2.toml is exactly `CoilSizingCase::section_3_2()` at 0.6 T
/// and 0.3 T (the gap area "0.001 m^2", 600 A/cm^2 = 6e6 A/m^2, to 1e-15 relative).
#[test]
fn sec_3_2_example_is_the_library_case() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/design/sec_3_2.toml");
    let spec = load_coil_sizing_spec(&path).unwrap_or_else(|e| panic!("{}", e.to_plain_text()));
    let want = CoilSizingCase::section_3_2();
    assert_eq!(spec.case.law, want.law);
    assert_eq!(spec.case.load, want.load);
    assert_eq!(spec.case.turns, None);
    for (a, b) in [
        (spec.case.gap, want.gap),
        (spec.case.gap_area, want.gap_area),
        (spec.case.gain_coefficient, want.gain_coefficient),
        (spec.case.limits.copper_factor, want.limits.copper_factor),
        (
            spec.case.limits.current_density,
            want.limits.current_density,
        ),
    ] {
        assert!((a - b).abs() <= 1e-15 * b, "{a} vs {b}");
    }
    assert_eq!(spec.bias_densities, vec![0.6, 0.3]);
    assert_eq!(
        spec.display_name(),
        "Spec 3.2 six-pole coil sizing (Table 3.1)"
    );
}

const BASE: &str = r#"
[coil_sizing]
gap = "0.5 mm"
gap_area = "4 cm^2"
gain_coefficient = 2
bias_density = "0.5 T"
static_force = ["10 N", "0 N"]
sinusoidal_force = ["0 N", "5 N"]
"#;

/// A law given as rows, a single bias density, defaults for the limits, turns.
#[test]
fn matrix_law_single_bias_and_defaults() {
    let text = format!("{BASE}selection_law = [[1, 0, 1], [-1, 0, -1]]\nturns = 50\n");
    let spec = parse_coil_sizing_spec(&text, "c.toml").unwrap();
    assert_eq!(
        spec.case.law,
        SelectionLaw::from_rows(vec![[1.0, 0.0, 1.0], [-1.0, 0.0, -1.0]]).unwrap()
    );
    assert_eq!(spec.bias_densities, vec![0.5]);
    assert_eq!(spec.case.turns, Some(50.0));
    assert!((spec.case.gap_area - 4e-4).abs() < 1e-18);
    assert_eq!(spec.case.limits.copper_factor, 0.5);
    assert_eq!(spec.case.limits.current_density, 6e6);
}

/// Bad values: each gives one issue naming its key.
#[test]
fn bad_coil_specs_name_the_key() {
    for (extra, key) in [
        (
            "selection_law = \"seven-pole\"\n",
            "coil_sizing.selection_law",
        ),
        ("selection_law = [[1, 0]]\n", "coil_sizing.selection_law[0]"),
        (
            "selection_law = \"six-pole\"\nturns = 0\n",
            "coil_sizing.turns",
        ),
        (
            "selection_law = \"six-pole\"\ncopper_factor = 2\n",
            "coil_sizing.copper_factor",
        ),
        (
            "selection_law = \"six-pole\"\ncurrent_density = \"6 A\"\n",
            "coil_sizing.current_density",
        ),
    ] {
        let err = parse_coil_sizing_spec(&format!("{BASE}{extra}"), "bad.toml").unwrap_err();
        assert_eq!(err.issues().len(), 1, "{}", err.to_plain_text());
        assert_eq!(
            err.issues()[0].key_path(),
            Some(key),
            "{}",
            err.to_plain_text()
        );
    }
    let err = parse_coil_sizing_spec("[model]\nname = \"x\"\n", "bad.toml").unwrap_err();
    assert!(
        err.to_plain_text().contains("[coil_sizing]"),
        "{}",
        err.to_plain_text()
    );
    let missing = BASE.replace("gap = \"0.5 mm\"\n", "");
    let err = parse_coil_sizing_spec(
        &format!("{missing}selection_law = \"six-pole\"\n"),
        "bad.toml",
    )
    .unwrap_err();
    assert_eq!(err.issues()[0].key_path(), Some("coil_sizing.gap"));
}
