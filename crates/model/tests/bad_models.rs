//! Bad model files: each test checks the issue's line number and message fragment.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use ambkit_model::{IssueKind, ModelError, parse_lti_model};

fn errors_of(source: &str) -> ModelError {
    match parse_lti_model(source, "bad.toml", Path::new(".")) {
        Ok(model) => panic!("expected an error, got {model:?}"),
        Err(e) => e,
    }
}

/// Asserts there is exactly one issue, of `kind`, on `line`, whose message contains `fragment`.
fn assert_single(source: &str, kind: IssueKind, line: usize, fragment: &str) -> ModelError {
    let err = errors_of(source);
    let issues = err.issues();
    assert_eq!(issues.len(), 1, "{}", err.to_plain_text());
    assert_eq!(issues[0].kind(), kind, "{}", err.to_plain_text());
    assert_eq!(issues[0].line(), Some(line), "{}", err.to_plain_text());
    assert!(
        issues[0].message().contains(fragment),
        "{:?} lacks {fragment:?}",
        issues[0].message()
    );
    err
}

#[test]
fn length_unit_in_time_field_names_both_dimensions() {
    let src = "[transfer_function]\nnumerator = [1.0]\ndenominator = [1.0, 1.0]\nsample_time = \"0.5 mm\"\n";
    let err = assert_single(src, IssueKind::Unit, 4, "`transfer_function.sample_time`");
    let issue = &err.issues()[0];
    assert!(
        issue
            .message()
            .contains("\"mm\" is a length (m), expected a time (s)"),
        "{}",
        issue.message()
    );
    assert!(issue.help_text().unwrap().contains("\"100 us\""));
    assert_eq!(issue.column(), Some(15));
}

#[test]
fn unknown_key_suggests_the_close_valid_key() {
    let src = "[transfer_function]\nnumerater = [1.0]\ndenominator = [1.0, 1.0]\n";
    let err = errors_of(src);
    let unknown = err
        .issues()
        .iter()
        .find(|i| i.kind() == IssueKind::UnknownKey)
        .unwrap();
    assert_eq!(unknown.line(), Some(2));
    assert!(
        unknown
            .message()
            .contains("unknown key `numerater` in [transfer_function]")
    );
    assert!(
        unknown
            .help_text()
            .unwrap()
            .contains("did you mean `numerator`?")
    );
    // The missing numerator is reported in the same run.
    let missing = err
        .issues()
        .iter()
        .find(|i| i.kind() == IssueKind::MissingKey)
        .unwrap();
    assert_eq!(missing.line(), Some(1));
    assert!(missing.message().contains("missing key `numerator`"));
}

#[test]
fn unknown_top_level_table_lists_valid_keys() {
    let src = "[transfer_function]\nnumerator = [1.0]\ndenominator = [1.0, 1.0]\n\n[statespace]\na = [[1.0]]\n";
    let err = assert_single(
        src,
        IssueKind::UnknownKey,
        5,
        "unknown key `statespace` at the top level",
    );
    assert!(
        err.issues()[0]
            .help_text()
            .unwrap()
            .contains("did you mean `state_space`?")
    );
}

#[test]
fn non_square_a_is_rejected_at_its_line() {
    let src = "[state_space]\na = [[1.0, 2.0, 3.0],\n     [4.0, 5.0, 6.0]]\n";
    assert_single(
        src,
        IssueKind::Shape,
        2,
        "`state_space.a` is 2x3, but A must be square",
    );
}

#[test]
fn b_rows_and_c_columns_must_match_the_states() {
    let src = "[state_space]\na = [[0.0, 1.0], [-2.0, -3.0]]\nb = [[0.0], [1.0], [2.0]]\nc = [[1.0, 0.0, 0.0]]\n";
    let err = errors_of(src);
    let issues = err.issues();
    assert_eq!(issues.len(), 2, "{}", err.to_plain_text());
    assert_eq!(issues[0].line(), Some(3));
    assert!(
        issues[0]
            .message()
            .contains("`state_space.b` has 3 rows, expected 2")
    );
    assert_eq!(issues[1].line(), Some(4));
    assert!(
        issues[1]
            .message()
            .contains("`state_space.c` has 3 columns, expected 2")
    );
}

#[test]
fn d_must_be_outputs_by_inputs() {
    let src = "[state_space]\na = [[-1.0]]\nb = [[1.0]]\nc = [[1.0]]\nd = [[0.0, 0.0]]\n";
    assert_single(
        src,
        IssueKind::Shape,
        5,
        "`state_space.d` is 1x2, expected 1x1",
    );
}

#[test]
fn empty_a_is_rejected() {
    let src = "[state_space]\na = []\n";
    assert_single(src, IssueKind::Shape, 2, "`state_space.a` is empty");
}

#[test]
fn ragged_matrix_row_is_rejected() {
    let src = "[state_space]\na = [\n  [0.0, 1.0],\n  [-2.0],\n]\n";
    assert_single(
        src,
        IssueKind::Shape,
        4,
        "row 1 of `state_space.a` has 1 entries, but row 0 has 2",
    );
}

#[test]
fn nan_matrix_entry_is_rejected_with_its_location() {
    let src = "[state_space]\na = [[0.0, 1.0],\n     [nan, -3.0]]\n";
    let err = assert_single(src, IssueKind::NonFinite, 3, "`state_space.a[1][0]` is nan");
    assert_eq!(err.issues()[0].column(), Some(7));
}

#[test]
fn infinite_polynomial_coefficient_is_rejected() {
    let src = "[transfer_function]\nnumerator = [1.0]\ndenominator = [1.0, -inf]\n";
    assert_single(
        src,
        IssueKind::NonFinite,
        3,
        "`transfer_function.denominator[1]` is -inf",
    );
}

#[test]
fn empty_numerator_polynomial_is_rejected() {
    let src = "[transfer_function]\nnumerator = []\ndenominator = [1.0, 30.0, 200.0]\n";
    assert_single(
        src,
        IssueKind::System,
        2,
        "polynomial `transfer_function.numerator` is empty",
    );
}

#[test]
fn all_zero_denominator_is_rejected() {
    let src = "[transfer_function]\nnumerator = [1.0]\ndenominator = [0.0, 0]\n";
    assert_single(
        src,
        IssueKind::System,
        3,
        "`transfer_function.denominator` is identically zero",
    );
}

#[test]
fn string_coefficient_is_a_type_error() {
    let src = "[transfer_function]\nnumerator = [\"1.0\"]\ndenominator = [1.0]\n";
    assert_single(
        src,
        IssueKind::WrongType,
        2,
        "`transfer_function.numerator[0]` must be a number, found a string",
    );
}

#[test]
fn one_dimensional_inline_matrix_asks_for_rows() {
    let src = "[state_space]\na = [[-1.0]]\nb = [1.0]\n";
    let err = assert_single(
        src,
        IssueKind::WrongType,
        3,
        "`state_space.b` must be an array of rows",
    );
    assert!(
        err.issues()[0]
            .help_text()
            .unwrap()
            .contains("a column [[1.0], [2.0]]")
    );
}

#[test]
fn names_must_match_the_sizes() {
    let src = "[state_space]\na = [[-1.0]]\nb = [[1.0]]\nc = [[1.0]]\ninputs = [\"u\", \"v\"]\n";
    assert_single(
        src,
        IssueKind::Shape,
        5,
        "`state_space.inputs` has 2 names, but the system has 1 inputs",
    );
}

#[test]
fn duplicate_state_names_are_rejected_by_the_system_check() {
    let src = "[state_space]\na = [[-1.0, 0.0], [0.0, -2.0]]\nstates = [\"x\", \"x\"]\n";
    assert_single(src, IssueKind::System, 1, "state name \"x\" is used twice");
}

#[test]
fn negative_sample_time_is_out_of_range() {
    let src = "[state_space]\na = [[0.5]]\nsample_time = -1e-3\n";
    assert_single(
        src,
        IssueKind::OutOfRange,
        3,
        "sample time must be positive",
    );
}

#[test]
fn both_systems_conflict() {
    let src = "[transfer_function]\nnumerator = [1.0]\ndenominator = [1.0, 1.0]\n\n[state_space]\na = [[1.0]]\n";
    assert_single(
        src,
        IssueKind::Conflict,
        5,
        "both [transfer_function] and [state_space]",
    );
}

#[test]
fn no_system_is_a_missing_key_without_location() {
    let err = errors_of("[model]\nname = \"empty\"\n");
    assert_eq!(err.issues().len(), 1);
    assert_eq!(err.issues()[0].kind(), IssueKind::MissingKey);
    assert_eq!(err.issues()[0].line(), None);
    assert!(err.issues()[0].message().contains("defines no system"));
}

#[test]
fn toml_syntax_error_points_at_its_line() {
    let src = "[transfer_function]\nnumerator = [1.0, 200.0\ndenominator = [1.0]\n";
    let err = errors_of(src);
    assert!(err.issues().iter().all(|i| i.kind() == IssueKind::Syntax));
    assert!(err.issues()[0].message().starts_with("invalid TOML"));
    assert!(
        matches!(err.issues()[0].line(), Some(2 | 3)),
        "{}",
        err.to_plain_text()
    );
}

#[test]
fn several_problems_are_reported_in_one_run_in_file_order() {
    let src = "[model]\ntitle = \"x\"\n\n[state_space]\na = [[0.0, inf]]\nb = [[1.0]]\ncolour = 3\nsample_time = \"1 kg\"\n";
    let err = errors_of(src);
    let lines: Vec<_> = err.issues().iter().map(|i| i.line()).collect();
    assert_eq!(
        lines,
        [Some(2), Some(5), Some(7), Some(8)],
        "{}",
        err.to_plain_text()
    );
    assert_eq!(err.to_string(), "4 problems in model file bad.toml");
}
