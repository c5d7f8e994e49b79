//! LGMSS model files: the bundled example parses into the documented eight-coil
//! configuration, and bad inputs are reported with their line and key.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "tests fail loudly by design"
)]

use std::path::Path;

use ambkit_levitation::Suspension;
use ambkit_model::{IssueKind, ModelError, load_lgmss_model, parse_lgmss_model};

fn example_text() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/lgmss/eight_coil.toml"),
    )
    .unwrap()
}

fn err(text: &str) -> ModelError {
    parse_lgmss_model(text, "bad.toml").expect_err("the model must be rejected")
}

/// 1-based line of the first line of `text` containing `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

fn lines(e: &ModelError) -> Vec<(usize, String)> {
    e.issues()
        .iter()
        .map(|i| (i.line().unwrap_or(0), i.message().to_string()))
        .collect()
}

#[test]
fn eight_coil_example_matches_the_documented_configuration() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/lgmss/eight_coil.toml");
    let m = load_lgmss_model(&path).unwrap();
    let reference = Suspension::lgmss_example(0.10).unwrap();
    let (a, b) = (m.suspension.array(), reference.array());
    assert_eq!(a.len(), 8);
    for (x, y) in a.coils().iter().zip(b.coils()) {
        assert_eq!(x.winding(), y.winding());
        assert_eq!(x.turns(), y.turns());
        assert_eq!(x.current_limit(), y.current_limit());
        for k in 0..3 {
            assert!((x.pose().centre()[k] - y.pose().centre()[k]).abs() < 1e-15);
        }
    }
    assert_eq!(a.coils()[0].name(), "inner 0 deg");
    assert_eq!(a.coils()[7].name(), "outer 315 deg");
    assert!((m.suspension.height() - 0.10).abs() < 1e-15);
    assert_eq!(m.suspension.gravity(), 9.81);
    assert!((m.suspension.core().mass() - reference.core().mass()).abs() < 1e-15);
    assert_eq!(m.lqr.q.len(), 12);
    assert!((m.lqr.q[9] - 1e6).abs() < 1e-6);
    assert!((m.lqr.r[0] - 1.0 / 900.0).abs() < 1e-15);
    assert_eq!(m.display_name(), "eight_coil");
}

#[test]
fn explicit_coil_list_is_read_and_checked() {
    let text = r#"
[lgmss]
[[lgmss.coils]]
name = "a"
centre = ["0.1 m", 0.0, "-0.135 m"]
normal = [0.0, 0.0, 1.0]
inner_radius = "20 mm"
outer_radius = "65 mm"
winding_height = "70 mm"
turns = 2000
current_limit = "30 A"
[lgmss.core]
radius = "10 mm"
length = "50 mm"
remanence = "1.2 T"
density = "7500 kg/m^3"
"#;
    // One coil cannot produce the six fields: a rank error, located at [lgmss].
    let e = err(text);
    let issue = &e.issues()[0];
    assert_eq!(issue.kind(), IssueKind::System);
    assert!(issue.message().contains("rank"), "{:?}", lines(&e));
    assert_eq!(issue.line(), Some(2));
}

#[test]
fn coincident_coils_point_at_the_second_ring() {
    let text = example_text().replace("radius = \"0.25 m\"", "radius = \"0.10 m\"");
    let e = err(&text);
    let issue = &e.issues()[0];
    assert!(issue.message().contains("overlap"), "{:?}", lines(&e));
    let second_ring = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.starts_with("[[lgmss.ring]]"))
        .nth(1)
        .unwrap()
        .0
        + 1;
    assert_eq!(issue.line(), Some(second_ring), "{:?}", lines(&e));
}

#[test]
fn zero_height_is_an_error_at_the_height_key() {
    let text = example_text().replace("height = \"0.10 m\"", "height = \"0 m\"");
    let e = err(&text);
    let issue = &e.issues()[0];
    assert!(
        issue.message().contains("suspension height"),
        "{:?}",
        lines(&e)
    );
    assert_eq!(issue.line(), Some(line_of(&text, "height = \"0 m\"")));
}

#[test]
fn core_inside_a_coil_points_at_the_ring() {
    // A single coil ring right under the core with a large bore and a tall
    // winding reaching above the core: the core sits inside its bore.
    let text = example_text()
        .replace("height = \"0.10 m\"", "height = \"-0.03 m\"")
        .replace("radius = \"0.10 m\"", "radius = \"0 m\"")
        .replace(
            "angles_deg = [0.0, 90.0, 180.0, 270.0]",
            "angles_deg = [0.0]",
        )
        .replace("inner_radius = \"20 mm\"", "inner_radius = \"40 mm\"")
        .replace("outer_radius = \"65 mm\"", "outer_radius = \"60 mm\"");
    let e = err(&text);
    let issue = &e.issues()[0];
    assert!(
        issue.message().contains("reaches into coil"),
        "{:?}",
        lines(&e)
    );
    let first_ring = line_of(&text, "[[lgmss.ring]]");
    assert_eq!(issue.line(), Some(first_ring), "{:?}", lines(&e));
}

#[test]
fn rank_deficient_array_names_the_missing_field() {
    let text = example_text().replace(
        "angles_deg = [45.0, 135.0, 225.0, 315.0]",
        "angles_deg = [0.0, 90.0, 180.0, 270.0]",
    );
    let e = err(&text);
    let msg = e.issues()[0].message().to_string();
    assert!(msg.contains("cannot produce"), "{msg}");
    assert!(msg.contains("yaw"), "{msg}");
}

#[test]
fn bad_keys_units_and_values_are_all_reported_with_lines() {
    let text = example_text()
        .replace("turns = 2000", "turns = 0\nturnz = 3")
        .replace("remanence = \"1.2 T\"", "remanence = \"1.2 m\"")
        .replace("max_angle = \"1 deg\"", "max_angle = \"-1 deg\"");
    let e = err(&text);
    let found = lines(&e);
    let has = |line: usize, what: &str| found.iter().any(|(l, m)| *l == line && m.contains(what));
    assert!(has(line_of(&text, "turns = 0"), "turns"), "{found:?}");
    assert!(has(line_of(&text, "turnz"), "unknown key"), "{found:?}");
    assert!(has(line_of(&text, "remanence"), "remanence"), "{found:?}");
    assert!(has(line_of(&text, "max_angle"), "max_angle"), "{found:?}");
}

#[test]
fn missing_core_and_coils() {
    let e = err("[lgmss]\ngravity = \"9.81 m/s^2\"\n");
    let found = lines(&e);
    assert!(
        found.iter().any(|(_, m)| m.contains("no coils")),
        "{found:?}"
    );
    assert!(found.iter().any(|(_, m)| m.contains("core")), "{found:?}");
    let e = err("[model]\nname = \"x\"\n");
    assert!(e.issues()[0].message().contains("[lgmss]"));
}
