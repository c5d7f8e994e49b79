//! Matrices stored beside a model file: NumPy `.npy` and plain-text CSV.
//!
//! - `.npy`: format versions 1.0, 2.0 and 3.0, dtype little- or big-endian float64
//!   (`'<f8'`, `'>f8'`), C or Fortran order, shape `()`, `(k,)` or `(r, c)`.
//!   Write one with `numpy.save("A.npy", A.astype("<f8"))` or [`encode_npy`].
//! - CSV: one matrix row per line, values separated by commas (or by whitespace if the
//!   first row has no comma, as `numpy.savetxt` writes by default). Blank lines and
//!   lines starting with `#` are skipped. A header row is an error: the file must hold
//!   numbers only.
//!
//! A 1-D array (`.npy` shape `(k,)`) is reported with [`MatrixData::one_dimensional`]
//! set, so the schema can read it as a row or a column as fits its role.

use std::path::{Path, PathBuf};

use faer::Mat;

/// A matrix read from a file.
#[derive(Debug, Clone, PartialEq)]
pub struct MatrixData {
    /// The values; a 1-D array is returned as a `k x 1` column.
    pub matrix: Mat<f64>,
    /// True if the file held a 1-D array.
    pub one_dimensional: bool,
}

/// What can go wrong reading a matrix file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MatrixFileError {
    /// The file could not be read.
    #[error("cannot read {}: {source}", .path.display())]
    Io {
        /// The path tried.
        path: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// The file is a directory, too large, or an endless device or pipe.
    #[error("cannot read {}: {source}", .path.display())]
    Input {
        /// The path tried.
        path: PathBuf,
        /// Why it was refused.
        source: crate::input::InputError,
    },
    /// The extension is neither `.npy` nor `.csv`.
    #[error("{} has an unsupported extension; matrix files must end in .npy or .csv", .path.display())]
    Extension {
        /// The path given.
        path: PathBuf,
    },
    /// The `.npy` magic string is missing.
    #[error("not a .npy file: it does not start with the bytes \\x93NUMPY")]
    NpyMagic,
    /// An `.npy` format version this reader does not know.
    #[error(".npy format version {major}.{minor} is not supported; versions 1.0, 2.0 and 3.0 are")]
    NpyVersion {
        /// Major version byte.
        major: u8,
        /// Minor version byte.
        minor: u8,
    },
    /// The file ends inside its header or data.
    #[error(".npy file is truncated: {what} needs {needed} bytes, the file has {available}")]
    NpyTruncated {
        /// Which part is cut short.
        what: &'static str,
        /// Bytes needed.
        needed: usize,
        /// Bytes present.
        available: usize,
    },
    /// The header dictionary cannot be read.
    #[error(".npy header is malformed: {reason}")]
    NpyHeader {
        /// What is wrong.
        reason: String,
    },
    /// An element type other than float64.
    #[error(
        ".npy array has dtype '{descr}'; only float64 ('<f8' or '>f8') is supported, save it with A.astype('<f8')"
    )]
    NpyDtype {
        /// The dtype descriptor found.
        descr: String,
    },
    /// More than two dimensions.
    #[error(".npy array has shape {shape:?}; only 0-D, 1-D and 2-D arrays are matrices")]
    NpyShape {
        /// The shape found.
        shape: Vec<usize>,
    },
    /// The data length does not match the shape.
    #[error(".npy data has {found} bytes but shape {shape:?} of float64 needs {expected}")]
    NpyLength {
        /// The shape from the header.
        shape: Vec<usize>,
        /// Bytes expected.
        expected: usize,
        /// Bytes found.
        found: usize,
    },
    /// A CSV header row.
    #[error(
        "row {row} looks like a header ({text:?} at column {column}); matrix CSV files hold numbers only: delete the row or start it with #"
    )]
    CsvHeader {
        /// 1-based line number.
        row: usize,
        /// 1-based column.
        column: usize,
        /// The text found.
        text: String,
    },
    /// A CSV field that is not a number.
    #[error("row {row}, column {column}: {text:?} is not a number")]
    CsvNumber {
        /// 1-based line number.
        row: usize,
        /// 1-based column.
        column: usize,
        /// The text found.
        text: String,
    },
    /// A CSV row with a different number of values than the first.
    #[error("row {row} has {found} values, the first row has {expected}")]
    CsvRagged {
        /// 1-based line number.
        row: usize,
        /// Values on this row.
        found: usize,
        /// Values on the first row.
        expected: usize,
    },
    /// A NaN or infinite entry.
    #[error("entry at row {row}, column {column} is {value}; matrices must be finite")]
    NonFinite {
        /// 1-based row (a CSV line number for CSV files).
        row: usize,
        /// 1-based column.
        column: usize,
        /// The value found.
        value: f64,
    },
    /// The file is not UTF-8 text (CSV only).
    #[error("CSV file is not UTF-8 text")]
    NotText,
}

/// Reads a `.npy` or `.csv` matrix file, chosen by extension.
pub fn read_matrix_file(path: &Path) -> Result<MatrixData, MatrixFileError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    // Bounded: a matrix file larger than MAX_INPUT_BYTES, or an endless device, is
    // refused (crate::input).
    let read = || {
        crate::input::read_bounded(path, crate::input::MAX_INPUT_BYTES).map_err(|e| match e {
            crate::input::InputError::Io { source, .. } => MatrixFileError::Io {
                path: path.to_path_buf(),
                source,
            },
            other => MatrixFileError::Input {
                path: path.to_path_buf(),
                source: other,
            },
        })
    };
    match ext.as_deref() {
        Some("npy") => read_npy(&read()?),
        Some("csv") => {
            let bytes = read()?;
            let text = std::str::from_utf8(&bytes).map_err(|_| MatrixFileError::NotText)?;
            read_csv(text)
        }
        _ => Err(MatrixFileError::Extension {
            path: path.to_path_buf(),
        }),
    }
}

const NPY_MAGIC: &[u8] = b"\x93NUMPY";

/// Reads the bytes of a `.npy` file holding a float64 array of at most two dimensions.
///
/// Non-finite entries are an error. O(size of the file).
pub fn read_npy(bytes: &[u8]) -> Result<MatrixData, MatrixFileError> {
    if bytes.len() < NPY_MAGIC.len() || &bytes[..NPY_MAGIC.len()] != NPY_MAGIC {
        return Err(MatrixFileError::NpyMagic);
    }
    let truncated = |what, needed| MatrixFileError::NpyTruncated {
        what,
        needed,
        available: bytes.len(),
    };
    let (major, minor) = match bytes.get(6..8) {
        Some(&[a, b]) => (a, b),
        _ => return Err(truncated("the version", 8)),
    };
    let (header_start, header_len) = match major {
        1 => match bytes.get(8..10) {
            Some(&[a, b]) => (10, usize::from(u16::from_le_bytes([a, b]))),
            _ => return Err(truncated("the header length", 10)),
        },
        2 | 3 => match bytes.get(8..12) {
            Some(&[a, b, c, d]) => (12, u32::from_le_bytes([a, b, c, d]) as usize),
            _ => return Err(truncated("the header length", 12)),
        },
        _ => return Err(MatrixFileError::NpyVersion { major, minor }),
    };
    let data_start = header_start + header_len;
    let header_bytes = bytes
        .get(header_start..data_start)
        .ok_or_else(|| truncated("the header", data_start))?;
    let header: String = if major == 3 {
        std::str::from_utf8(header_bytes)
            .map_err(|_| MatrixFileError::NpyHeader {
                reason: "header is not UTF-8".into(),
            })?
            .to_string()
    } else {
        header_bytes.iter().map(|&b| char::from(b)).collect()
    };
    let header = NpyHeader::parse(&header)?;
    let big_endian = match header.descr.as_str() {
        "<f8" => false,
        ">f8" => true,
        _ => {
            return Err(MatrixFileError::NpyDtype {
                descr: header.descr,
            });
        }
    };
    let (rows, cols, one_dimensional) = match header.shape.as_slice() {
        [] => (1, 1, false),
        &[k] => (k, 1, true),
        &[r, c] => (r, c, false),
        _ => {
            return Err(MatrixFileError::NpyShape {
                shape: header.shape,
            });
        }
    };
    let count = rows
        .checked_mul(cols)
        .ok_or_else(|| MatrixFileError::NpyShape {
            shape: header.shape.clone(),
        })?;
    let expected = count.saturating_mul(8);
    let data = &bytes[data_start..];
    if data.len() != expected {
        return Err(MatrixFileError::NpyLength {
            shape: header.shape,
            expected,
            found: data.len(),
        });
    }
    let value = |k: usize| {
        let mut b = [0u8; 8];
        b.copy_from_slice(&data[8 * k..8 * k + 8]);
        if big_endian {
            f64::from_be_bytes(b)
        } else {
            f64::from_le_bytes(b)
        }
    };
    let matrix = if header.fortran_order {
        Mat::from_fn(rows, cols, |i, j| value(j * rows + i))
    } else {
        Mat::from_fn(rows, cols, |i, j| value(i * cols + j))
    };
    check_finite(&matrix, |i| i + 1)?;
    Ok(MatrixData {
        matrix,
        one_dimensional,
    })
}

fn check_finite(m: &Mat<f64>, row_number: impl Fn(usize) -> usize) -> Result<(), MatrixFileError> {
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            let value = m[(i, j)];
            if !value.is_finite() {
                return Err(MatrixFileError::NonFinite {
                    row: row_number(i),
                    column: j + 1,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// The three keys of a `.npy` header dictionary.
struct NpyHeader {
    descr: String,
    fortran_order: bool,
    shape: Vec<usize>,
}

/// A Python literal of the small subset used in `.npy` headers.
enum PyValue {
    Str(String),
    Bool(bool),
    Tuple(Vec<usize>),
}

impl NpyHeader {
    /// Parses `{'descr': '<f8', 'fortran_order': False, 'shape': (3, 3), }`.
    fn parse(text: &str) -> Result<Self, MatrixFileError> {
        let bad = |reason: String| MatrixFileError::NpyHeader { reason };
        let mut p = PyParser {
            chars: text.trim().chars().collect(),
            pos: 0,
        };
        p.expect('{').map_err(bad)?;
        let (mut descr, mut fortran, mut shape) = (None, None, None);
        loop {
            p.skip_ws();
            if p.eat('}') {
                break;
            }
            let key = p.string().map_err(bad)?;
            p.skip_ws();
            p.expect(':').map_err(bad)?;
            let value = p.value().map_err(bad)?;
            match (key.as_str(), value) {
                ("descr", PyValue::Str(s)) => descr = Some(s),
                ("fortran_order", PyValue::Bool(b)) => fortran = Some(b),
                ("shape", PyValue::Tuple(t)) => shape = Some(t),
                ("descr" | "fortran_order" | "shape", _) => {
                    return Err(bad(format!("key '{key}' has a value of the wrong type")));
                }
                _ => return Err(bad(format!("unexpected key '{key}'"))),
            }
            p.skip_ws();
            if !p.eat(',') {
                p.skip_ws();
                p.expect('}').map_err(bad)?;
                break;
            }
        }
        Ok(Self {
            descr: descr.ok_or_else(|| bad("missing key 'descr'".into()))?,
            fortran_order: fortran.ok_or_else(|| bad("missing key 'fortran_order'".into()))?,
            shape: shape.ok_or_else(|| bad("missing key 'shape'".into()))?,
        })
    }
}

struct PyParser {
    chars: Vec<char>,
    pos: usize,
}

impl PyParser {
    fn skip_ws(&mut self) {
        while self.chars.get(self.pos).is_some_and(|c| c.is_whitespace()) {
            self.pos += 1;
        }
    }

    fn eat(&mut self, c: char) -> bool {
        if self.chars.get(self.pos) == Some(&c) {
            self.pos += 1;
            true
        } else {
            false
        }
    }

    fn expect(&mut self, c: char) -> Result<(), String> {
        self.skip_ws();
        if self.eat(c) {
            Ok(())
        } else {
            Err(format!("expected '{c}' at character {}", self.pos + 1))
        }
    }

    fn string(&mut self) -> Result<String, String> {
        self.skip_ws();
        let quote = match self.chars.get(self.pos) {
            Some(&q @ ('\'' | '"')) => q,
            _ => {
                return Err(format!(
                    "expected a quoted string at character {}",
                    self.pos + 1
                ));
            }
        };
        self.pos += 1;
        let start = self.pos;
        while self.chars.get(self.pos).is_some_and(|&c| c != quote) {
            self.pos += 1;
        }
        if self.pos >= self.chars.len() {
            return Err("unterminated string".into());
        }
        let s: String = self.chars[start..self.pos].iter().collect();
        self.pos += 1;
        Ok(s)
    }

    fn word(&mut self) -> String {
        let start = self.pos;
        while self
            .chars
            .get(self.pos)
            .is_some_and(|c| c.is_alphanumeric())
        {
            self.pos += 1;
        }
        self.chars[start..self.pos].iter().collect()
    }

    fn value(&mut self) -> Result<PyValue, String> {
        self.skip_ws();
        match self.chars.get(self.pos) {
            Some('\'' | '"') => self.string().map(PyValue::Str),
            Some('(') => {
                self.pos += 1;
                let mut items = Vec::new();
                loop {
                    self.skip_ws();
                    if self.eat(')') {
                        break;
                    }
                    let w = self.word();
                    let n: usize = w
                        .trim_end_matches('L')
                        .parse()
                        .map_err(|_| format!("shape entry {w:?} is not an integer"))?;
                    items.push(n);
                    self.skip_ws();
                    if !self.eat(',') {
                        self.expect(')')?;
                        break;
                    }
                }
                Ok(PyValue::Tuple(items))
            }
            _ => match self.word().as_str() {
                "True" => Ok(PyValue::Bool(true)),
                "False" => Ok(PyValue::Bool(false)),
                w => Err(format!(
                    "unexpected value {w:?} at character {}",
                    self.pos + 1
                )),
            },
        }
    }
}

/// Reads CSV text: one matrix row per line, comma- or whitespace-separated numbers.
///
/// Errors name the 1-based line and column. O(length of the text).
pub fn read_csv(text: &str) -> Result<MatrixData, MatrixFileError> {
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut line_numbers = Vec::new();
    let mut comma: Option<bool> = None;
    for (index, line) in text.lines().enumerate() {
        let row = index + 1;
        let trimmed = line.trim().trim_start_matches('\u{feff}');
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let uses_comma = *comma.get_or_insert_with(|| trimmed.contains(','));
        let fields: Vec<&str> = if uses_comma {
            trimmed.split(',').map(str::trim).collect()
        } else {
            trimmed.split_whitespace().collect()
        };
        let mut values = Vec::with_capacity(fields.len());
        for (j, field) in fields.iter().enumerate() {
            match field.parse::<f64>() {
                Ok(v) if v.is_finite() => values.push(v),
                Ok(v) => {
                    return Err(MatrixFileError::NonFinite {
                        row,
                        column: j + 1,
                        value: v,
                    });
                }
                Err(_) if rows.is_empty() && field.chars().any(char::is_alphabetic) => {
                    return Err(MatrixFileError::CsvHeader {
                        row,
                        column: j + 1,
                        text: field.to_string(),
                    });
                }
                Err(_) => {
                    return Err(MatrixFileError::CsvNumber {
                        row,
                        column: j + 1,
                        text: field.to_string(),
                    });
                }
            }
        }
        if let Some(first) = rows.first() {
            if first.len() != values.len() {
                return Err(MatrixFileError::CsvRagged {
                    row,
                    found: values.len(),
                    expected: first.len(),
                });
            }
        }
        rows.push(values);
        line_numbers.push(row);
    }
    let ncols = rows.first().map_or(0, Vec::len);
    let matrix = Mat::from_fn(rows.len(), ncols, |i, j| rows[i][j]);
    Ok(MatrixData {
        matrix,
        one_dimensional: false,
    })
}

/// Encodes a matrix as a version 1.0 `.npy` file (`'<f8'`, C order, 2-D).
pub fn encode_npy(m: &Mat<f64>) -> Vec<u8> {
    let mut header = format!(
        "{{'descr': '<f8', 'fortran_order': False, 'shape': ({}, {}), }}",
        m.nrows(),
        m.ncols()
    );
    // Magic (6) + version (2) + length (2) + header + '\n' is padded to a multiple of 64.
    let unpadded = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - unpadded % 64) % 64));
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + 8 * m.nrows() * m.ncols());
    out.extend_from_slice(NPY_MAGIC);
    out.extend_from_slice(&[1, 0]);
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            out.extend_from_slice(&m[(i, j)].to_le_bytes());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Mat<f64> {
        Mat::from_fn(2, 3, |i, j| (10 * i + j) as f64 + 0.5)
    }

    #[test]
    fn npy_round_trip_c_order() {
        let m = sample();
        let bytes = encode_npy(&m);
        assert_eq!((bytes.len() - 6 * 8) % 64, 0);
        let back = read_npy(&bytes).unwrap();
        assert_eq!(back.matrix, m);
        assert!(!back.one_dimensional);
    }

    fn npy_with_header(major: u8, header: &str, data: &[f64]) -> Vec<u8> {
        let mut out = NPY_MAGIC.to_vec();
        out.extend_from_slice(&[major, 0]);
        if major == 1 {
            out.extend_from_slice(&(header.len() as u16).to_le_bytes());
        } else {
            out.extend_from_slice(&(header.len() as u32).to_le_bytes());
        }
        out.extend_from_slice(header.as_bytes());
        for v in data {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out
    }

    #[test]
    fn npy_fortran_order_v2_and_v3_headers() {
        let data = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        for major in [2, 3] {
            let bytes = npy_with_header(
                major,
                "{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }\n",
                &data,
            );
            let m = read_npy(&bytes).unwrap().matrix;
            assert_eq!(m[(0, 1)], 3.0);
            assert_eq!(m[(1, 0)], 2.0);
        }
    }

    #[test]
    fn npy_one_dimensional_is_flagged() {
        let bytes = npy_with_header(
            1,
            "{'descr': '<f8', 'fortran_order': False, 'shape': (3,), }\n",
            &[1.0, 2.0, 3.0],
        );
        let d = read_npy(&bytes).unwrap();
        assert!(d.one_dimensional);
        assert_eq!((d.matrix.nrows(), d.matrix.ncols()), (3, 1));
    }

    #[test]
    fn npy_rejects_int_dtype_and_short_data() {
        let bytes = npy_with_header(
            1,
            "{'descr': '<i8', 'fortran_order': False, 'shape': (1,), }\n",
            &[1.0],
        );
        assert!(matches!(
            read_npy(&bytes),
            Err(MatrixFileError::NpyDtype { .. })
        ));
        let bytes = npy_with_header(
            1,
            "{'descr': '<f8', 'fortran_order': False, 'shape': (2,), }\n",
            &[1.0],
        );
        assert!(matches!(
            read_npy(&bytes),
            Err(MatrixFileError::NpyLength {
                expected: 16,
                found: 8,
                ..
            })
        ));
        assert!(matches!(read_npy(b"hello"), Err(MatrixFileError::NpyMagic)));
    }

    #[test]
    fn csv_reads_commas_whitespace_and_comments() {
        let d = read_csv("# A matrix\n1, 2\n3, 4\n\n").unwrap();
        assert_eq!(d.matrix[(1, 0)], 3.0);
        let d = read_csv("1.0e0 2\n3 4\n").unwrap();
        assert_eq!(d.matrix[(0, 1)], 2.0);
    }

    #[test]
    fn csv_errors_name_row_and_column() {
        assert!(matches!(
            read_csv("x1,x2\n1,2\n"),
            Err(MatrixFileError::CsvHeader {
                row: 1,
                column: 1,
                ..
            })
        ));
        assert!(matches!(
            read_csv("1,2\n3,abc\n"),
            Err(MatrixFileError::CsvNumber {
                row: 2,
                column: 2,
                ..
            })
        ));
        assert!(matches!(
            read_csv("1,2\n3\n"),
            Err(MatrixFileError::CsvRagged {
                row: 2,
                found: 1,
                expected: 2
            })
        ));
        assert!(matches!(
            read_csv("1,nan\n"),
            Err(MatrixFileError::NonFinite {
                row: 1,
                column: 2,
                ..
            })
        ));
    }
}
