//! Matrices referenced by path: `.npy` and CSV files beside the model file.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use ambkit_model::matrix_file::encode_npy;
use ambkit_model::{IssueKind, LtiSystem, ModelError, parse_lti_model};
use faer::Mat;

const MODEL: &str = "[state_space]\na = \"A.npy\"\nb = [[0.0], [1.0]]\nc = [[200.0, 1.0]]\n";

fn a_matrix() -> Mat<f64> {
    Mat::from_fn(2, 2, |i, j| [[0.0, 1.0], [-200.0, -30.0]][i][j])
}

fn parse_in(dir: &Path, source: &str) -> Result<ambkit_model::LtiModel, ModelError> {
    parse_lti_model(source, "model.toml", dir)
}

fn single_matrix_issue(err: &ModelError, line: usize, fragment: &str) {
    let issues = err.issues();
    assert_eq!(issues.len(), 1, "{}", err.to_plain_text());
    assert_eq!(issues[0].kind(), IssueKind::MatrixFile);
    assert_eq!(issues[0].line(), Some(line));
    assert!(
        issues[0].message().contains(fragment),
        "{:?} lacks {fragment:?}",
        issues[0].message()
    );
}

#[test]
fn npy_file_is_resolved_relative_to_the_model_directory() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("A.npy"), encode_npy(&a_matrix())).unwrap();
    let model = parse_in(dir.path(), MODEL).unwrap();
    let LtiSystem::StateSpace(ss) = model.system else {
        panic!("expected state space")
    };
    assert_eq!(ss.a(), &a_matrix());
}

#[test]
fn a_alone_is_a_valid_model_for_eigenvalues() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("A.npy"), encode_npy(&a_matrix())).unwrap();
    let model = parse_in(dir.path(), "[state_space]\na = \"A.npy\"\n").unwrap();
    let LtiSystem::StateSpace(ss) = model.system else {
        panic!("expected state space")
    };
    assert_eq!((ss.states(), ss.inputs(), ss.outputs()), (2, 0, 0));
}

#[test]
fn csv_file_with_commas_is_read() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("A.csv"),
        "# A of spec 7.19\n0.0, 1.0\n-200.0, -30.0\n",
    )
    .unwrap();
    let model = parse_in(dir.path(), &MODEL.replace("A.npy", "A.csv")).unwrap();
    let LtiSystem::StateSpace(ss) = model.system else {
        panic!("expected state space")
    };
    assert_eq!(ss.a(), &a_matrix());
}

#[test]
fn missing_npy_file_names_the_key_and_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let err = parse_in(dir.path(), MODEL).unwrap_err();
    single_matrix_issue(
        &err,
        2,
        "`state_space.a`: matrix file \"A.npy\": cannot read",
    );
    assert!(err.issues()[0].message().contains("A.npy"));
    assert!(
        err.issues()[0]
            .help_text()
            .unwrap()
            .contains("relative to the model file's directory")
    );
}

#[test]
fn malformed_npy_file_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("A.npy"),
        b"PK\x03\x04 this is a zip, not npy",
    )
    .unwrap();
    let err = parse_in(dir.path(), MODEL).unwrap_err();
    single_matrix_issue(&err, 2, "not a .npy file");
}

#[test]
fn truncated_npy_data_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = encode_npy(&a_matrix());
    bytes.truncate(bytes.len() - 8);
    std::fs::write(dir.path().join("A.npy"), bytes).unwrap();
    let err = parse_in(dir.path(), MODEL).unwrap_err();
    single_matrix_issue(
        &err,
        2,
        "data has 24 bytes but shape [2, 2] of float64 needs 32",
    );
}

#[test]
fn npy_with_nan_is_rejected_with_row_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = a_matrix();
    a[(1, 0)] = f64::NAN;
    std::fs::write(dir.path().join("A.npy"), encode_npy(&a)).unwrap();
    let err = parse_in(dir.path(), MODEL).unwrap_err();
    single_matrix_issue(&err, 2, "entry at row 2, column 1 is NaN");
}

#[test]
fn csv_header_row_is_rejected_clearly() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("A.csv"), "x,v\n0.0,1.0\n-200.0,-30.0\n").unwrap();
    let err = parse_in(dir.path(), &MODEL.replace("A.npy", "A.csv")).unwrap_err();
    single_matrix_issue(&err, 2, "row 1 looks like a header (\"x\" at column 1)");
}

#[test]
fn csv_bad_number_names_row_and_column() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("A.csv"), "0.0,1.0\n-200.0,-3O.0\n").unwrap();
    let err = parse_in(dir.path(), &MODEL.replace("A.npy", "A.csv")).unwrap_err();
    single_matrix_issue(&err, 2, "row 2, column 2: \"-3O.0\" is not a number");
}

#[test]
fn unsupported_extension_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let err = parse_in(dir.path(), &MODEL.replace("A.npy", "A.mat")).unwrap_err();
    single_matrix_issue(&err, 2, "must end in .npy or .csv");
}

#[test]
fn one_dimensional_npy_is_a_column_for_b_and_a_row_for_c() {
    let dir = tempfile::tempdir().unwrap();
    let one_d = |values: &[f64]| {
        let header = format!(
            "{{'descr': '<f8', 'fortran_order': False, 'shape': ({},), }}\n",
            values.len()
        );
        let mut out = b"\x93NUMPY\x01\x00".to_vec();
        out.extend_from_slice(&(header.len() as u16).to_le_bytes());
        out.extend_from_slice(header.as_bytes());
        for v in values {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out
    };
    std::fs::write(dir.path().join("b.npy"), one_d(&[0.0, 1.0])).unwrap();
    std::fs::write(dir.path().join("c.npy"), one_d(&[200.0, 1.0])).unwrap();
    let src = "[state_space]\na = [[0.0, 1.0], [-200.0, -30.0]]\nb = \"b.npy\"\nc = \"c.npy\"\n";
    let model = parse_in(dir.path(), src).unwrap();
    let LtiSystem::StateSpace(ss) = model.system else {
        panic!("expected state space")
    };
    assert_eq!((ss.b().nrows(), ss.b().ncols()), (2, 1));
    assert_eq!((ss.c().nrows(), ss.c().ncols()), (1, 2));
}
