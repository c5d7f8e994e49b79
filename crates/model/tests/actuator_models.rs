//! Actuator model files: the examples parse, builder and network forms agree with the
//! text's numbers, and bad input is reported with its line and key.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "tests fail loudly by design"
)]

use std::path::{Path, PathBuf};

use ambkit_magnetics::{BranchKind, MU0, Material};
use ambkit_model::{
    IssueKind, ModelError, load_actuator_model, parse_actuator_model, parse_controls, parse_pose,
    parse_range,
};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/actuators")
        .join(name)
}

fn err(text: &str) -> ModelError {
    parse_actuator_model(text, "bad.toml").expect_err("the model must be rejected")
}

/// Every issue as `line: message`, for assertions and failure output.
fn lines(e: &ModelError) -> Vec<(usize, String)> {
    e.issues()
        .iter()
        .map(|i| (i.line().unwrap_or(0), i.message().to_string()))
        .collect()
}

#[test]
fn every_example_parses() {
    let dir = example("");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let model = load_actuator_model(&path)
                .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.to_plain_text()));
            assert!(!model.network.coils().is_empty());
            count += 1;
        }
    }
    assert!(count >= 3, "expected at least three actuator examples");
}

/// Spec 2.11.1: I_b = 2 g B_b / (N mu0) = 6.3198 A exactly (the text rounds to 6.32 A).
#[test]
fn sec_2_11_1_two_horseshoes_bias_current_from_flux_density() {
    let model = load_actuator_model(&example("two_horseshoes.toml")).unwrap();
    assert_eq!(model.controls, ["i_x", "I_b"]);
    assert_eq!(model.bias, Some(1));
    let i_b = model.operating_point.control[1];
    let exact = 2.0 * 0.75e-3 * 0.45 / (85.0 * MU0);
    assert!((i_b - exact).abs() <= 1e-9 * exact, "{i_b} vs {exact}");
    assert!((i_b - 6.32).abs() < 5e-3, "printed 6.32 A, got {i_b}");
    assert_eq!(model.network.air_gaps().count(), 4);
    assert_eq!(model.supply_voltage, Some(150.0));
    assert_eq!(model.component_names(), ["fx"]);
}

#[test]
fn sec_2_11_2_eight_pole_builder_and_selection() {
    let model = load_actuator_model(&example("eight_pole.toml")).unwrap();
    assert_eq!(model.network.coils().len(), 8);
    assert_eq!(model.selection.nrows(), 8);
    assert_eq!(model.selection.ncols(), 3);
    assert_eq!(model.component_names(), ["fx", "fy"]);
    // I_b from 0.4 T: with ideal iron every gap carries the same |B| = mu0 N I_b / g
    // scaled by the parallel combination: here B = mu0 N I_b / g (alternating poles).
    let i_b = model.operating_point.control[2];
    let expected = 0.4 * 0.5e-3 / (MU0 * 100.0);
    assert!(
        (i_b - expected).abs() <= 1e-9 * expected,
        "{i_b} vs {expected}"
    );
}

#[test]
fn general_network_example_reads_iron_and_links() {
    let model = load_actuator_model(&example("horseshoes_network.toml")).unwrap();
    let iron = model
        .network
        .branches()
        .iter()
        .filter(|b| matches!(&b.kind, BranchKind::Iron(i) if i.material == Material::Linear { relative_permeability: 5000.0 }))
        .count();
    assert_eq!(iron, 2);
    assert_eq!(model.operating_point.control, [0.0, 6.32]);
    // The left gaps point along -x.
    let left: Vec<_> = model
        .network
        .air_gaps()
        .filter(|(_, b, _)| b.name.starts_with("left"))
        .collect();
    assert!(
        left.iter()
            .all(|(_, _, g)| (g.normal[0] + 1.0).abs() < 1e-12)
    );
}

#[test]
fn unknown_keys_units_and_links_are_reported_together_with_lines() {
    let text = r#"[actuator]
type = "network"
[[actuator.node]]
name = "s"
[[actuator.node]]
name = "r"
[[actuator.gap]]
name = "g1"
from = "s"
to = "r"
area = "2 mm"
length = "0.5 mm"
angle = "0 deg"
colour = "red"
[[actuator.coil]]
name = "c1"
turns = 10
links = [["g2", 1]]
"#;
    let e = err(text);
    let found = lines(&e);
    let has =
        |line: usize, needle: &str| found.iter().any(|(l, m)| *l == line && m.contains(needle));
    assert!(has(11, "gap[0].area"), "{found:?}");
    assert!(has(14, "unknown key `colour`"), "{found:?}");
    assert!(has(18, "unknown branch \"g2\""), "{found:?}");
    assert_eq!(found.len(), 3, "{found:?}");
    // A link to the rejected gap g1 adds no second error.
    let e = err(&text.replace("\"g2\"", "\"g1\""));
    assert_eq!(lines(&e).len(), 2, "{:?}", lines(&e));
}

#[test]
fn pose_closing_a_gap_is_an_error_at_the_pose() {
    let text = r#"[actuator]
type = "two_horseshoes"
pole_area = "17.5 cm^2"
gap = "0.75 mm"
turns = 85

[operating_point]
pose = "x = 0.8 mm"
"#;
    let e = err(text);
    let issue = &e.issues()[0];
    assert_eq!(issue.line(), Some(8), "{}", e.to_plain_text());
    assert!(
        issue.message().contains("closes air gap"),
        "{}",
        issue.message()
    );
}

#[test]
fn negative_area_unknown_node_and_empty_links_are_named() {
    let text = r#"[[actuator.node]]
name = "s"
[[actuator.node]]
name = "r"
[[actuator.gap]]
name = "g1"
from = "s"
to = "rotor"
area = -1e-4
length = "0.5 mm"
normal = [1, 0, 0]
[[actuator.coil]]
name = "c1"
turns = 10
links = []
"#;
    let e = err(text);
    let found = lines(&e);
    assert!(
        found
            .iter()
            .any(|(l, m)| *l == 8 && m.contains("unknown node \"rotor\"")),
        "{found:?}"
    );
    assert!(
        found
            .iter()
            .any(|(l, m)| *l == 9 && m.contains("must be positive")),
        "{found:?}"
    );
}

#[test]
fn coil_linking_nothing_is_an_error() {
    let text = r#"[[actuator.node]]
name = "s"
[[actuator.node]]
name = "r"
[[actuator.gap]]
name = "g1"
from = "s"
to = "r"
area = 1e-4
length = 5e-4
angle = 0
[[actuator.gap]]
name = "g2"
from = "r"
to = "s"
area = 1e-4
length = 5e-4
angle = "180 deg"
[[actuator.coil]]
name = "c1"
turns = 10
links = []
"#;
    let e = err(text);
    assert!(
        lines(&e)
            .iter()
            .any(|(l, m)| *l == 22 && m.contains("links nothing")),
        "{}",
        e.to_plain_text()
    );
}

#[test]
fn non_monotone_bh_table_is_an_error_naming_the_iron() {
    let text = r#"[[actuator.node]]
name = "s"
[[actuator.node]]
name = "r"
[[actuator.gap]]
name = "g1"
from = "s"
to = "r"
area = 1e-4
length = 5e-4
angle = 0
[[actuator.iron]]
name = "yoke"
from = "r"
to = "s"
length = 0.1
area = 1e-4
material = { h = [100, 200, 300], b = ["1.0 T", "0.9 T", "1.5 T"] }
[[actuator.coil]]
name = "c1"
turns = 10
links = [["yoke", 1]]
"#;
    let e = err(text);
    let issue = &e.issues()[0];
    assert_eq!(issue.kind(), IssueKind::System);
    assert_eq!(issue.line(), Some(18), "{}", e.to_plain_text());
    assert!(issue.message().contains("iron[0]"), "{}", issue.message());
}

#[test]
fn selection_rows_must_match_the_coils() {
    let text = r#"[actuator]
type = "two_horseshoes"
pole_area = "17.5 cm^2"
gap = "0.75 mm"
turns = 85

[selection]
controls = ["a", "b"]
matrix = [[1, 1], [1, -1], [0, 1]]
"#;
    let e = err(text);
    assert_eq!(e.issues()[0].kind(), IssueKind::Shape);
    assert_eq!(e.issues()[0].line(), Some(9));
}

#[test]
fn builder_types_reject_keys_of_other_types() {
    let text = r#"[actuator]
type = "two_horseshoes"
pole_area = "17.5 cm^2"
gap = "0.75 mm"
turns = 85
poles = 8
"#;
    let e = err(text);
    assert_eq!(e.issues()[0].kind(), IssueKind::UnknownKey);
    assert_eq!(e.issues()[0].line(), Some(6));
}

#[test]
fn pose_controls_and_range_notations() {
    let p = parse_pose("x=10 um, y = -0.1 mm, rz = 1 mrad").unwrap();
    assert!((p.translation[0] - 1e-5).abs() < 1e-18);
    assert!((p.translation[1] + 1e-4).abs() < 1e-18);
    assert!((p.rotation[2] - 1e-3).abs() < 1e-18);
    assert!(parse_pose("q = 1").is_err());
    assert!(parse_pose("x = 1 s").is_err());
    let names = vec!["i_x".to_string(), "I_b".to_string()];
    assert_eq!(
        parse_controls("i_x = 1 A", &names, &[0.0, 6.0]).unwrap(),
        [1.0, 6.0]
    );
    assert_eq!(
        parse_controls("0.5, 200 mA", &names, &[]).unwrap(),
        [0.5, 0.2]
    );
    assert!(parse_controls("i_z = 1", &names, &[]).is_err());
    assert!(parse_controls("1, 2, 3", &names, &[]).is_err());
    let (lo, hi) = parse_range("-0.3 mm..0.3 mm", ambkit_model::units::Dimension::LENGTH).unwrap();
    assert!((lo + 3e-4).abs() < 1e-18 && (hi - 3e-4).abs() < 1e-18);
    assert!(parse_range("0.3 mm", ambkit_model::units::Dimension::LENGTH).is_err());
}
