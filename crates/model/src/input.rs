//! Bounded reads of input files: model files, matrix files, catalogs and point lists.
//!
//! Every file ambkit reads goes through [`read_bounded`], so that no input can make it
//! read without end or hold more than [`MAX_INPUT_BYTES`] in memory: a regular file
//! larger than the limit is refused from its size before anything is read, and a
//! non-regular file (a pipe, a character device such as `/dev/zero`) is read until the
//! limit and refused as soon as it passes it. A directory is refused at once.

use std::fs::File;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The largest input file ambkit reads: 256 MiB (a model file is a few kB; a dense
/// 4000 x 4000 matrix as CSV is about 100 MB).
pub const MAX_INPUT_BYTES: u64 = 256 * 1024 * 1024;

/// Every file opened by [`read_bounded`] in this process, in order (paths as given).
static READ: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn record(path: &Path) {
    if let Ok(mut read) = READ.lock() {
        read.push(path.to_path_buf());
    }
}

/// The files this process has opened for reading so far through [`read_bounded`]
/// (model files and the side files they name: matrix files, catalogs, point lists),
/// so that a front end can refuse to write an output over one of them.
pub fn files_read() -> Vec<PathBuf> {
    READ.lock().map(|r| r.clone()).unwrap_or_default()
}

/// Why an input file could not be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum InputError {
    /// The operating system refused to open or read the file.
    #[error("{source}")]
    Io {
        /// The path tried.
        path: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// The path is a directory.
    #[error("it is a directory, not a file")]
    Directory {
        /// The path given.
        path: PathBuf,
    },
    /// The file is larger than the limit.
    #[error("{}", too_large(*.size, *.limit, *.stream))]
    TooLarge {
        /// The path given.
        path: PathBuf,
        /// Its size in bytes (for a stream: the bytes read before giving up).
        size: u64,
        /// The limit in bytes.
        limit: u64,
        /// True when the file is not a regular file (a device or a pipe), which may
        /// never end.
        stream: bool,
    },
    /// The file is not UTF-8 text.
    #[error("it is not UTF-8 text")]
    NotText {
        /// The path given.
        path: PathBuf,
    },
}

impl InputError {
    /// What would be valid, for a help text.
    pub fn help(&self) -> Option<String> {
        match self {
            InputError::TooLarge { stream: true, .. } => Some(format!(
                "give a regular file of at most {} (a link to a device such as /dev/zero never ends)",
                describe_size(MAX_INPUT_BYTES)
            )),
            InputError::TooLarge { .. } => Some(format!(
                "ambkit reads input files of at most {}; split or shrink the file",
                describe_size(MAX_INPUT_BYTES)
            )),
            InputError::Directory { .. } => Some("give the path of a file".into()),
            _ => None,
        }
    }
}

fn too_large(size: u64, limit: u64, stream: bool) -> String {
    if stream {
        format!(
            "it is a device or a pipe that gives more than the {} input limit",
            describe_size(limit)
        )
    } else {
        format!(
            "it is {}, more than the {} input limit",
            describe_size(size),
            describe_size(limit)
        )
    }
}

/// A byte count for messages: `"256 MiB"`, `"1.5 GiB"`, `"812 bytes"`.
pub fn describe_size(bytes: u64) -> String {
    const UNITS: [&str; 5] = ["KiB", "MiB", "GiB", "TiB", "PiB"];
    if bytes < 1024 {
        return format!("{bytes} bytes");
    }
    let mut value = bytes as f64 / 1024.0;
    let mut unit = 0;
    while value >= 1024.0 && unit + 1 < UNITS.len() {
        value /= 1024.0;
        unit += 1;
    }
    if (value - value.round()).abs() < 0.05 {
        format!("{} {}", value.round(), UNITS[unit])
    } else {
        format!("{value:.1} {}", UNITS[unit])
    }
}

/// Reads at most `limit` bytes of the file at `path`.
///
/// A regular file larger than `limit` is refused from its size, without reading; a
/// device or a pipe is read until it ends or passes `limit`, whichever comes first.
/// O(size of the file).
///
/// ```
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("m.toml");
/// std::fs::write(&path, "x = 1\n")?;
/// assert_eq!(ambkit_model::input::read_bounded(&path, 100)?, b"x = 1\n");
/// assert!(ambkit_model::input::read_bounded(&path, 3).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn read_bounded(path: &Path, limit: u64) -> Result<Vec<u8>, InputError> {
    let io = |source| InputError::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = File::open(path).map_err(io)?;
    record(path);
    let meta = file.metadata().map_err(io)?;
    if meta.is_dir() {
        return Err(InputError::Directory {
            path: path.to_path_buf(),
        });
    }
    let regular = meta.is_file();
    if regular && meta.len() > limit {
        return Err(InputError::TooLarge {
            path: path.to_path_buf(),
            size: meta.len(),
            limit,
            stream: false,
        });
    }
    let mut bytes = Vec::with_capacity(if regular { meta.len() as usize } else { 0 });
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(InputError::TooLarge {
            path: path.to_path_buf(),
            size: bytes.len() as u64,
            limit,
            stream: !regular,
        });
    }
    Ok(bytes)
}

/// Reads the text of the file at `path`, at most [`MAX_INPUT_BYTES`] (see
/// [`read_bounded`]).
pub fn read_text(path: &Path) -> Result<String, InputError> {
    let bytes = read_bounded(path, MAX_INPUT_BYTES)?;
    String::from_utf8(bytes).map_err(|_| InputError::NotText {
        path: path.to_path_buf(),
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, reason = "tests fail loudly by design")]

    use super::*;

    #[test]
    fn sizes_read_in_binary_units() {
        assert_eq!(describe_size(812), "812 bytes");
        assert_eq!(describe_size(MAX_INPUT_BYTES), "256 MiB");
        assert_eq!(describe_size(3 * 1024 * 1024 / 2), "1.5 MiB");
    }

    #[cfg(unix)]
    #[test]
    fn an_endless_device_is_refused_at_the_limit() {
        let err = read_bounded(Path::new("/dev/zero"), 4096).unwrap_err();
        assert!(
            matches!(
                err,
                InputError::TooLarge {
                    stream: true,
                    size: 4097,
                    ..
                }
            ),
            "{err:?}"
        );
        assert!(err.to_string().contains("device or a pipe"), "{err}");
    }

    #[test]
    fn a_directory_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        assert!(matches!(
            read_bounded(dir.path(), 10),
            Err(InputError::Directory { .. })
        ));
    }
}
