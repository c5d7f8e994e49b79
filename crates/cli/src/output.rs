//! Writing results: human text or JSON on stdout, SVG and HTML files atomically.

use std::io::Write;
use std::path::Path;

use crate::error::CliError;

/// Writes text to stdout; a closed pipe ends the command quietly.
pub fn print(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                CliError::BrokenPipe
            } else {
                CliError::Write {
                    path: "<stdout>".into(),
                    message: e.to_string(),
                }
            }
        })
}

/// Prints a serializable result as pretty JSON.
pub fn print_json<T: serde::Serialize>(value: &T) -> Result<(), CliError> {
    print(&ambkit_report::json::to_json_string(value)?)
}

/// Writes a file atomically, reporting the path on failure.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    ambkit_report::write_atomic(path, bytes).map_err(|e| CliError::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}
