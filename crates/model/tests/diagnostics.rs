//! Rendering a `ModelError` with miette shows the file, the line and the key.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use ambkit_model::parse_lti_model;
use miette::{GraphicalReportHandler, GraphicalTheme};

fn render(source: &str) -> String {
    let err = parse_lti_model(source, "models/plant.toml", Path::new(".")).unwrap_err();
    let mut out = String::new();
    GraphicalReportHandler::new_themed(GraphicalTheme::unicode_nocolor())
        .with_width(120)
        .render_report(&mut out, &err)
        .unwrap();
    if std::env::var_os("AMBKIT_SHOW_DIAGNOSTICS").is_some() {
        eprintln!("{out}");
    }
    out
}

#[test]
fn single_issue_renders_file_line_label_and_help() {
    let out = render(
        "[transfer_function]\nnumerator = [1.0]\ndenominator = [1.0, 1.0]\nsample_time = \"0.5 mm\"\n",
    );
    assert!(out.contains("models/plant.toml:4:15"), "{out}");
    assert!(out.contains("sample_time = \"0.5 mm\""), "{out}");
    assert!(out.contains("this is a length (m)"), "{out}");
    assert!(out.contains("help:"), "{out}");
    assert!(out.contains("ambkit::model::unit"), "{out}");
}

#[test]
fn several_issues_render_each_with_its_snippet() {
    let out = render("[state_space]\naa = [[1.0]]\na = [[0.0, 1.0]]\n");
    assert!(
        out.contains("2 problems in model file models/plant.toml"),
        "{out}"
    );
    assert!(out.contains("models/plant.toml:2:1"), "{out}");
    assert!(out.contains("models/plant.toml:3:5"), "{out}");
    assert!(out.contains("did you mean `a`?"), "{out}");
}
