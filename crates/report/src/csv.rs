//! CSV for columnar data: named columns of numbers or text, RFC 4180 quoting.
//!
//! ```
//! use ambkit_report::csv::CsvWriter;
//!
//! let mut csv = CsvWriter::new();
//! csv.numbers("frequency [Hz]", [1.0, 10.0])
//!     .numbers("magnitude [dB]", [-0.5, -20.25])
//!     .text("note", ["", "roll-off, 20 dB/decade"]);
//! assert_eq!(
//!     csv.render()?,
//!     "frequency [Hz],magnitude [dB],note\n1,-0.5,\n10,-20.25,\"roll-off, 20 dB/decade\"\n"
//! );
//! # Ok::<(), ambkit_report::ReportError>(())
//! ```

use std::borrow::Cow;

use crate::error::{ReportError, Result};
use crate::number::{NumberFormat, format_round_trip};

/// Quotes a field when it needs it (RFC 4180): fields containing a comma, a
/// double quote, a line break, or leading/trailing spaces are wrapped in double
/// quotes, with inner quotes doubled. Other fields are returned unchanged.
pub fn escape_field(field: &str) -> Cow<'_, str> {
    let needs_quotes =
        field.contains([',', '"', '\n', '\r']) || field.starts_with(' ') || field.ends_with(' ');
    if needs_quotes {
        Cow::Owned(format!("\"{}\"", field.replace('"', "\"\"")))
    } else {
        Cow::Borrowed(field)
    }
}

/// One column's values.
#[derive(Debug, Clone, PartialEq)]
enum Values {
    Numbers(Vec<f64>),
    Text(Vec<String>),
}

impl Values {
    fn len(&self) -> usize {
        match self {
            Values::Numbers(v) => v.len(),
            Values::Text(v) => v.len(),
        }
    }
}

/// Columnar data rendered as CSV: a header line, then one line per row.
///
/// Lines end in `\n`. Numbers are written with the fewest digits that read
/// back exactly ([`format_round_trip`]) unless a [`NumberFormat`] is set;
/// NaN and infinities are written `NaN`, `inf`, `-inf`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CsvWriter {
    columns: Vec<(String, Values)>,
    format: Option<NumberFormat>,
}

impl CsvWriter {
    /// No columns yet.
    pub fn new() -> Self {
        CsvWriter::default()
    }

    /// Appends a column of numbers.
    pub fn numbers(
        &mut self,
        header: impl Into<String>,
        values: impl IntoIterator<Item = f64>,
    ) -> &mut Self {
        self.columns
            .push((header.into(), Values::Numbers(values.into_iter().collect())));
        self
    }

    /// Appends a column of text.
    pub fn text<S: Into<String>>(
        &mut self,
        header: impl Into<String>,
        values: impl IntoIterator<Item = S>,
    ) -> &mut Self {
        self.columns.push((
            header.into(),
            Values::Text(values.into_iter().map(Into::into).collect()),
        ));
        self
    }

    /// Writes numbers with `format` instead of full round-trip precision.
    pub fn number_format(&mut self, format: NumberFormat) -> &mut Self {
        self.format = Some(format);
        self
    }

    /// Number of columns.
    pub fn column_count(&self) -> usize {
        self.columns.len()
    }

    /// Renders the CSV text. No columns give an empty string.
    ///
    /// # Errors
    /// [`ReportError::ColumnLength`] when the columns differ in length.
    pub fn render(&self) -> Result<String> {
        let Some((first, first_values)) = self.columns.first() else {
            return Ok(String::new());
        };
        let rows = first_values.len();
        if let Some((column, values)) = self.columns.iter().find(|(_, v)| v.len() != rows) {
            return Err(ReportError::ColumnLength {
                first: first.clone(),
                column: column.clone(),
                expected: rows,
                found: values.len(),
            });
        }
        let number = |value: f64| match &self.format {
            Some(format) => format.format(value),
            None => format_round_trip(value),
        };
        let mut out = String::new();
        let header: Vec<Cow<'_, str>> = self.columns.iter().map(|(h, _)| escape_field(h)).collect();
        out.push_str(&header.join(","));
        out.push('\n');
        for row in 0..rows {
            let mut fields = Vec::with_capacity(self.columns.len());
            for (_, values) in &self.columns {
                let field = match values {
                    Values::Numbers(v) => {
                        Cow::Owned(v.get(row).map_or_else(String::new, |x| number(*x)))
                    }
                    Values::Text(v) => v.get(row).map_or(Cow::Borrowed(""), |t| escape_field(t)),
                };
                fields.push(field);
            }
            out.push_str(&fields.join(","));
            out.push('\n');
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_follows_rfc_4180() {
        assert_eq!(escape_field("plain"), "plain");
        assert_eq!(escape_field(""), "");
        assert_eq!(escape_field("a,b"), "\"a,b\"");
        assert_eq!(escape_field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(escape_field("two\nlines"), "\"two\nlines\"");
        assert_eq!(escape_field("cr\r"), "\"cr\r\"");
        assert_eq!(escape_field(" padded"), "\" padded\"");
        assert_eq!(escape_field("µm; ok"), "µm; ok");
    }

    #[test]
    fn numbers_round_trip_and_specials() {
        let mut csv = CsvWriter::new();
        csv.numbers("x", [0.1, 1e-300, f64::NAN, f64::INFINITY, -0.0]);
        let text = csv.render().unwrap();
        assert_eq!(text, "x\n0.1\n1e-300\nNaN\ninf\n0\n");
    }

    #[test]
    fn number_format_overrides_precision() {
        let mut csv = CsvWriter::new();
        csv.numbers("x", [1.0 / 3.0])
            .number_format(NumberFormat::significant(3));
        assert_eq!(csv.render().unwrap(), "x\n0.333\n");
    }

    #[test]
    fn mismatched_columns_are_an_error() {
        let mut csv = CsvWriter::new();
        csv.numbers("t", [0.0, 1.0]).text("label", ["a"]);
        let error = csv.render().unwrap_err();
        assert!(matches!(
            error,
            ReportError::ColumnLength {
                expected: 2,
                found: 1,
                ..
            }
        ));
        assert!(error.to_string().contains("column \"label\" has 1 values"));
    }

    #[test]
    fn empty_writer_and_empty_columns() {
        assert_eq!(CsvWriter::new().render().unwrap(), "");
        let mut csv = CsvWriter::new();
        csv.numbers("a,b", Vec::new());
        assert_eq!(csv.render().unwrap(), "\"a,b\"\n");
    }
}
