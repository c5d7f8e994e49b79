//! The crate's error type.

use std::path::PathBuf;

/// Everything a renderer or writer in this crate can fail with.
///
/// Every variant names the object that was wrong (table, column, plot, axis,
/// file) and what would have been valid.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// A file-system operation failed.
    #[error("cannot {action} {}: {source}", path.display())]
    Io {
        /// What was being done, e.g. "create directory" or "rename temporary file to".
        action: &'static str,
        /// The path the operation was about.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A path cannot be written to at all.
    #[error("cannot write {}: {reason}", path.display())]
    InvalidPath {
        /// The offending path.
        path: PathBuf,
        /// Why it is unusable, e.g. "the path has no file name".
        reason: &'static str,
    },
    /// A value could not be serialized to JSON.
    #[error("cannot serialize the result to JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// A table row has the wrong number of cells.
    #[error(
        "row {row} of table {table:?} has {found} cells, but the table has {expected} columns; \
         pass one cell per column (use an empty cell for a missing value)"
    )]
    RowLength {
        /// The table's title (empty when it has none).
        table: String,
        /// Zero-based index of the row that was being added.
        row: usize,
        /// The number of columns.
        expected: usize,
        /// The number of cells given.
        found: usize,
    },
    /// Columns of columnar data have different lengths.
    #[error(
        "column {column:?} has {found} values, but column {first:?} has {expected}; \
         all columns must have the same length"
    )]
    ColumnLength {
        /// The first column, whose length sets the expected length.
        first: String,
        /// The offending column.
        column: String,
        /// Length of the first column.
        expected: usize,
        /// Length of the offending column.
        found: usize,
    },
    /// A plot series has different numbers of x and y values.
    #[error(
        "series {series:?} of plot {plot:?} has {x_len} x values but {y_len} y values; \
         x and y must have the same length"
    )]
    SeriesLength {
        /// The plot's title.
        plot: String,
        /// The series' name.
        series: String,
        /// Number of x values.
        x_len: usize,
        /// Number of y values.
        y_len: usize,
    },
    /// An axis setting cannot be drawn.
    #[error("{axis} axis of plot {plot:?} is invalid: {reason}")]
    InvalidAxis {
        /// The plot's title.
        plot: String,
        /// Which axis: "x" or "y".
        axis: &'static str,
        /// What is wrong and what would be valid.
        reason: String,
    },
    /// A figure has an unusable size or layout.
    #[error("figure {figure:?} cannot be drawn: {reason}")]
    InvalidFigure {
        /// The figure's title.
        figure: String,
        /// What is wrong and what would be valid.
        reason: String,
    },
    /// The drawing library failed while rendering a figure.
    #[error("drawing figure {figure:?} failed: {message}")]
    Draw {
        /// The figure's title.
        figure: String,
        /// The drawing library's message.
        message: String,
    },
}

/// Shorthand for results of this crate.
pub type Result<T, E = ReportError> = std::result::Result<T, E>;
