//! Writing results: human text or JSON on stdout, and output files (SVG, CSV, HTML)
//! through one writer ([`write_file`]) after one check that no output overwrites an
//! input or another output of the same command ([`check_files`]).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::error::CliError;

/// Writes text to stdout; a closed pipe ends the command quietly, any other write
/// error (a full disk, `> /dev/full`) is an error naming stdout.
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

/// Writes an output file: through an existing character device, FIFO or socket
/// directly, and to a regular file (or a new path) atomically, via a temporary file
/// beside it and a rename ([`ambkit_report::write_output`]).
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    check_read_files()?;
    ambkit_report::write_output(path, bytes).map_err(|e| CliError::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// The outputs of this run (from [`check_files`]), for [`check_read_files`].
static OUTPUTS: OnceLock<Vec<NamedFile>> = OnceLock::new();

/// Refuses (bad input, exit code 2) an output of this run that is a file the command
/// has read since [`check_files`]: the side files a model names (a matrix file
/// `a = "A.npy"`, an amplifier catalog), which are only known once the model is read.
/// Called when a model is loaded and before every output is written.
pub fn check_read_files() -> Result<(), CliError> {
    let Some(outputs) = OUTPUTS.get() else {
        return Ok(());
    };
    let read = ambkit_model::input::files_read();
    if read.is_empty() {
        return Ok(());
    }
    let read: Vec<(&PathBuf, FileId)> = read.iter().map(|p| (p, identity(p))).collect();
    for out in outputs {
        if ambkit_report::is_special(&out.path) {
            continue;
        }
        let id = identity(&out.path);
        if let Some((input, _)) = read.iter().find(|(_, i)| *i == id) {
            return Err(CliError::argument(
                format!(
                    "{} {} is the input {} the model reads: writing it would destroy the input",
                    out.option,
                    out.path.display(),
                    input.display()
                ),
                format!("write {} to another file", out.option),
            ));
        }
    }
    Ok(())
}

/// One file named on the command line: the option that named it (`"FILE"`,
/// `"--plot"`) and its path.
#[derive(Debug, Clone)]
pub struct NamedFile {
    /// The option or argument, for messages.
    pub option: &'static str,
    /// The path as given.
    pub path: PathBuf,
}

impl NamedFile {
    /// A file named by `option`.
    pub fn new(option: &'static str, path: impl Into<PathBuf>) -> Self {
        Self {
            option,
            path: path.into(),
        }
    }
}

/// What makes two paths the same file: the device and inode of an existing file, or
/// the canonical directory and the name of a file still to be created.
#[derive(Debug, Clone, PartialEq, Eq)]
enum FileId {
    #[cfg(unix)]
    Inode(u64, u64),
    Path(PathBuf),
}

fn identity(path: &Path) -> FileId {
    #[cfg(unix)]
    if let Ok(meta) = std::fs::metadata(path) {
        use std::os::unix::fs::MetadataExt;
        return FileId::Inode(meta.dev(), meta.ino());
    }
    if let Ok(canonical) = std::fs::canonicalize(path) {
        return FileId::Path(canonical);
    }
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let parent = absolute
        .parent()
        .map(|p| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf()));
    match (parent, absolute.file_name()) {
        (Some(dir), Some(name)) => FileId::Path(dir.join(name)),
        _ => FileId::Path(absolute),
    }
}

/// Refuses (bad input, exit code 2) an output that is the same file as an input or
/// as another output of the command: `--plot m.toml` would overwrite the model and
/// `--csv X --plot X` would keep only one of the two. Same file means the same device
/// and inode for existing files (so links and `./x` versus `x` are caught), the same
/// canonical path for new ones. Devices and pipes (`/dev/null`) may be named any
/// number of times.
pub fn check_files(inputs: &[NamedFile], outputs: &[NamedFile]) -> Result<(), CliError> {
    let inputs: Vec<(&NamedFile, FileId)> = inputs.iter().map(|f| (f, identity(&f.path))).collect();
    let mut seen: Vec<(&NamedFile, FileId)> = Vec::new();
    for out in outputs {
        if ambkit_report::is_special(&out.path) {
            continue;
        }
        let id = identity(&out.path);
        if let Some((input, _)) = inputs.iter().find(|(_, i)| *i == id) {
            return Err(CliError::argument(
                format!(
                    "{} {} is the input {} {}: writing it would destroy the input",
                    out.option,
                    out.path.display(),
                    input.option,
                    input.path.display()
                ),
                format!("write {} to another file", out.option),
            ));
        }
        if let Some((other, _)) = seen.iter().find(|(_, i)| *i == id) {
            return Err(CliError::argument(
                format!(
                    "{} {} and {} {} are the same file: one output would overwrite the other",
                    other.option,
                    other.path.display(),
                    out.option,
                    out.path.display()
                ),
                format!("give {} and {} different files", other.option, out.option),
            ));
        }
        seen.push((out, id));
    }
    let _ = OUTPUTS.set(outputs.to_vec());
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, reason = "tests fail loudly by design")]

    use super::*;

    #[test]
    fn same_files_are_found_by_identity() {
        let dir = tempfile::tempdir().unwrap();
        let model = dir.path().join("m.toml");
        std::fs::write(&model, "").unwrap();
        let input = [NamedFile::new("FILE", &model)];
        let dotted = dir.path().join(".").join("m.toml");
        assert!(check_files(&input, &[NamedFile::new("--plot", &dotted)]).is_err());
        let new = dir.path().join("out.svg");
        let twice = [
            NamedFile::new("--csv", &new),
            NamedFile::new("--plot", dir.path().join("./out.svg")),
        ];
        assert!(check_files(&input, &twice).is_err());
        let fine = [
            NamedFile::new("--csv", dir.path().join("a.csv")),
            NamedFile::new("--plot", dir.path().join("a.svg")),
        ];
        check_files(&input, &fine).unwrap();
        #[cfg(unix)]
        check_files(
            &input,
            &[
                NamedFile::new("--csv", "/dev/null"),
                NamedFile::new("--plot", "/dev/null"),
            ],
        )
        .unwrap();
    }
}
