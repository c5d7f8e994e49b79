//! Atomic file writes: a reader sees the old file or the new one, never half; and
//! [`write_output`], the one writer of every output file, which writes devices and
//! pipes directly instead of replacing them.

use std::ffi::OsString;
use std::fs::{self, File, OpenOptions};
use std::io::{ErrorKind, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{ReportError, Result};

/// Distinguishes temporary files of concurrent writes within one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// How many temporary names are tried before giving up.
const ATTEMPTS: u32 = 64;

/// Writes `bytes` to `path` atomically.
///
/// Missing parent directories are created. The bytes go to a temporary file
/// beside the target (`.NAME.PID.N.tmp`, same directory so the rename cannot
/// cross file systems), which is flushed to disk and then renamed over
/// `path`. On failure the temporary file is removed and the target is left
/// as it was.
///
/// # Errors
/// [`ReportError::InvalidPath`] when `path` has no file name (e.g. `..`), and
/// [`ReportError::Io`] naming the directory, temporary file or target when
/// an operation fails.
///
/// ```
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("plots/bode.svg");
/// ambkit_report::write_atomic(&path, "<svg/>")?;
/// assert_eq!(std::fs::read_to_string(&path)?, "<svg/>");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn write_atomic(path: impl AsRef<Path>, bytes: impl AsRef<[u8]>) -> Result<()> {
    let path = path.as_ref();
    let Some(file_name) = path.file_name() else {
        return Err(ReportError::InvalidPath {
            path: path.to_path_buf(),
            reason: "the path has no file name",
        });
    };
    let directory = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&directory).map_err(|source| ReportError::Io {
        action: "create directory",
        path: directory.clone(),
        source,
    })?;

    let (temp_path, mut file) = create_temporary(&directory, file_name)?;
    let written = file
        .write_all(bytes.as_ref())
        .and_then(|()| file.sync_all())
        .map_err(|source| ReportError::Io {
            action: "write temporary file",
            path: temp_path.clone(),
            source,
        });
    drop(file);
    let renamed = written.and_then(|()| {
        fs::rename(&temp_path, path).map_err(|source| ReportError::Io {
            action: "replace",
            path: path.to_path_buf(),
            source,
        })
    });
    if renamed.is_err() {
        // Best effort: the original error is the one worth reporting.
        let _ = fs::remove_file(&temp_path);
    }
    renamed
}

/// Writes an output file: `bytes` go to a character device, a FIFO or a socket that
/// already exists at `path` directly (opened for writing, never replaced), and to
/// anything else (a regular file, a new path) atomically by [`write_atomic`].
///
/// Renaming a temporary file over `/dev/null` or over a named pipe would replace the
/// device or the pipe with a regular file; this writes through it instead.
///
/// # Errors
/// As [`write_atomic`]; [`ReportError::Io`] naming the device when opening or writing
/// it fails.
///
/// ```
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("run.csv");
/// ambkit_report::write_output(&path, "t,x\n")?;
/// assert_eq!(std::fs::read_to_string(&path)?, "t,x\n");
/// # #[cfg(unix)]
/// ambkit_report::write_output("/dev/null", "discarded")?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn write_output(path: impl AsRef<Path>, bytes: impl AsRef<[u8]>) -> Result<()> {
    let path = path.as_ref();
    if is_special(path) {
        let io = |action, source| ReportError::Io {
            action,
            path: path.to_path_buf(),
            source,
        };
        let mut file = OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| io("open", e))?;
        return file
            .write_all(bytes.as_ref())
            .and_then(|()| file.flush())
            .map_err(|e| io("write to", e));
    }
    write_atomic(path, bytes)
}

/// True when `path` exists and is a character device, a FIFO or a socket (followed
/// through symbolic links): something to write through, not to replace.
pub fn is_special(path: &Path) -> bool {
    let Ok(meta) = fs::metadata(path) else {
        return false;
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        t.is_char_device() || t.is_fifo() || t.is_socket()
    }
    #[cfg(not(unix))]
    {
        !meta.is_file() && !meta.is_dir()
    }
}

/// Creates a new, unique temporary file in `directory`.
fn create_temporary(directory: &Path, file_name: &std::ffi::OsStr) -> Result<(PathBuf, File)> {
    let mut last_error = None;
    for _ in 0..ATTEMPTS {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let mut name = OsString::from(".");
        name.push(file_name);
        name.push(format!(".{}.{n}.tmp", std::process::id()));
        let candidate = directory.join(name);
        match OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&candidate)
        {
            Ok(file) => return Ok((candidate, file)),
            Err(error) if error.kind() == ErrorKind::AlreadyExists => last_error = Some(error),
            Err(source) => {
                return Err(ReportError::Io {
                    action: "create a temporary file in",
                    path: directory.to_path_buf(),
                    source,
                });
            }
        }
    }
    Err(ReportError::Io {
        action: "create a temporary file in",
        path: directory.to_path_buf(),
        source: last_error.unwrap_or_else(|| ErrorKind::AlreadyExists.into()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn writes_creates_parents_and_leaves_no_temporary_files() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a/b/report.html");
        write_atomic(&path, b"first").unwrap();
        write_atomic(&path, "second, longer").unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "second, longer");
        assert_eq!(entries(&dir.path().join("a/b")), vec!["report.html"]);
    }

    #[test]
    fn failed_rename_cleans_up_and_names_the_path() {
        let dir = tempfile::tempdir().unwrap();
        // A non-empty directory cannot be replaced by a file.
        let target = dir.path().join("occupied");
        fs::create_dir_all(target.join("inner")).unwrap();
        let error = write_atomic(&target, b"x").unwrap_err();
        assert!(matches!(
            error,
            ReportError::Io {
                action: "replace",
                ..
            }
        ));
        assert!(error.to_string().contains("occupied"), "{error}");
        assert_eq!(entries(dir.path()), vec!["occupied"]);
    }

    #[test]
    fn parent_that_is_a_file_is_reported() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("plain");
        fs::write(&file, b"").unwrap();
        let error = write_atomic(file.join("child.svg"), b"x").unwrap_err();
        assert!(
            error.to_string().starts_with("cannot create directory"),
            "{error}"
        );
        assert!(error.to_string().contains("plain"));
    }

    #[cfg(unix)]
    #[test]
    fn devices_are_written_through_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        write_output("/dev/null", b"discarded").unwrap();
        assert!(
            fs::metadata("/dev/null")
                .unwrap()
                .file_type()
                .is_char_device()
        );
        let dir = tempfile::tempdir().unwrap();
        let regular = dir.path().join("plot.svg");
        write_output(&regular, b"<svg/>").unwrap();
        assert_eq!(fs::read(&regular).unwrap(), b"<svg/>");
        assert!(!is_special(&regular));
        assert!(is_special(Path::new("/dev/null")));
    }

    #[test]
    fn path_without_file_name_is_rejected() {
        let error = write_atomic("..", b"x").unwrap_err();
        assert!(matches!(error, ReportError::InvalidPath { .. }));
    }
}
