//! Tables of results, rendered for terminals, Markdown, CSV and HTML.
//!
//! A [`Table`] is a title, a list of [`Column`]s (header, optional unit,
//! alignment, [`NumberFormat`]) and rows of [`Cell`]s. Numeric columns are
//! right-aligned, text columns left-aligned, unless a column says otherwise.
//!
//! ```
//! use ambkit_report::table::{Cell, Column, Table};
//!
//! let mut table = Table::new([
//!     Column::new("mode"),
//!     Column::new("frequency").unit("Hz"),
//!     Column::new("shape"),
//! ])
//! .title("Natural frequencies");
//! table.push_row([Cell::from(1_i64), Cell::from(12.5), Cell::from("bending")])?;
//! table.push_row([Cell::from(2_i64), Cell::from(431.25), Cell::from("conical")])?;
//! assert_eq!(
//!     table.to_text(),
//!     "Natural frequencies\n\
//!      mode  frequency [Hz]  shape\n\
//!      ----  --------------  -------\n   \
//!         1            12.5  bending\n   \
//!         2          431.25  conical\n"
//! );
//! # Ok::<(), ambkit_report::ReportError>(())
//! ```

use std::fmt;

use crate::csv::escape_field;
use crate::error::{ReportError, Result};
use crate::number::{NumberFormat, format_round_trip};
use crate::text::{display_width, escape_html, pad, single_line};

/// Horizontal alignment of a column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// Flush left (the default for text).
    Left,
    /// Flush right (the default for numbers).
    Right,
}

/// One value of a table.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A real number, written with the column's [`NumberFormat`].
    Number(f64),
    /// An integer (a count, an index, a pole number), written in full.
    Integer(i64),
    /// Text, written as given (line breaks become spaces).
    Text(String),
    /// No value.
    Empty,
}

impl Cell {
    fn is_numeric(&self) -> bool {
        matches!(self, Cell::Number(_) | Cell::Integer(_))
    }

    /// The cell as it is displayed in a column with the given format.
    fn display(&self, format: &NumberFormat) -> String {
        match self {
            Cell::Number(value) => format.format(*value),
            Cell::Integer(value) => value.to_string(),
            Cell::Text(text) => single_line(text).into_owned(),
            Cell::Empty => String::new(),
        }
    }
}

impl From<f64> for Cell {
    fn from(value: f64) -> Self {
        Cell::Number(value)
    }
}

impl From<f32> for Cell {
    fn from(value: f32) -> Self {
        Cell::Number(f64::from(value))
    }
}

impl From<i64> for Cell {
    fn from(value: i64) -> Self {
        Cell::Integer(value)
    }
}

impl From<i32> for Cell {
    fn from(value: i32) -> Self {
        Cell::Integer(i64::from(value))
    }
}

impl From<u32> for Cell {
    fn from(value: u32) -> Self {
        Cell::Integer(i64::from(value))
    }
}

impl From<usize> for Cell {
    /// Integers beyond `i64::MAX` become (rounded) numbers.
    fn from(value: usize) -> Self {
        i64::try_from(value).map_or(Cell::Number(value as f64), Cell::Integer)
    }
}

impl From<&str> for Cell {
    fn from(value: &str) -> Self {
        Cell::Text(value.to_string())
    }
}

impl From<String> for Cell {
    fn from(value: String) -> Self {
        Cell::Text(value)
    }
}

impl<T: Into<Cell>> From<Option<T>> for Cell {
    /// `None` is an empty cell.
    fn from(value: Option<T>) -> Self {
        value.map_or(Cell::Empty, Into::into)
    }
}

/// A column's header, unit, alignment and number format.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    header: String,
    unit: Option<String>,
    align: Option<Align>,
    format: Option<NumberFormat>,
}

impl Column {
    /// A column with a header, no unit, automatic alignment and the table's
    /// number format.
    pub fn new(header: impl Into<String>) -> Self {
        Column {
            header: header.into(),
            unit: None,
            align: None,
            format: None,
        }
    }

    /// Sets the unit, shown after the header in brackets (`frequency [Hz]`).
    pub fn unit(mut self, unit: impl Into<String>) -> Self {
        self.unit = Some(unit.into());
        self
    }

    /// Forces an alignment (otherwise: right when every non-empty cell is a
    /// number, left otherwise).
    pub fn align(mut self, align: Align) -> Self {
        self.align = Some(align);
        self
    }

    /// Sets this column's number format (otherwise the table's).
    pub fn format(mut self, format: NumberFormat) -> Self {
        self.format = Some(format);
        self
    }

    /// The header without the unit.
    pub fn header(&self) -> &str {
        &self.header
    }

    /// The unit, if any.
    pub fn unit_text(&self) -> Option<&str> {
        self.unit.as_deref()
    }

    /// The header with its unit, as printed: `frequency [Hz]`.
    pub fn label(&self) -> String {
        let header = single_line(&self.header);
        match &self.unit {
            Some(unit) if !unit.is_empty() => format!("{header} [{}]", single_line(unit)),
            _ => header.into_owned(),
        }
    }
}

/// A titled table of cells, one [`Column`] description per column.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    title: Option<String>,
    columns: Vec<Column>,
    rows: Vec<Vec<Cell>>,
    format: NumberFormat,
}

/// A column's resolved rendering: label, alignment and displayed cells.
struct Laid {
    label: String,
    right: bool,
    cells: Vec<String>,
    width: usize,
}

impl Table {
    /// An empty table with the given columns, no title, and six significant
    /// digits for numbers.
    pub fn new(columns: impl IntoIterator<Item = Column>) -> Self {
        Table {
            title: None,
            columns: columns.into_iter().collect(),
            rows: Vec::new(),
            format: NumberFormat::default(),
        }
    }

    /// Sets the title.
    pub fn title(mut self, title: impl Into<String>) -> Self {
        self.title = Some(title.into());
        self
    }

    /// Sets the number format of columns that have none of their own.
    pub fn number_format(mut self, format: NumberFormat) -> Self {
        self.format = format;
        self
    }

    /// Appends a row.
    ///
    /// # Errors
    /// [`ReportError::RowLength`] when the number of cells differs from the
    /// number of columns; the table is left unchanged.
    pub fn push_row<C: Into<Cell>>(&mut self, cells: impl IntoIterator<Item = C>) -> Result<()> {
        let row: Vec<Cell> = cells.into_iter().map(Into::into).collect();
        if row.len() != self.columns.len() {
            return Err(ReportError::RowLength {
                table: self.title.clone().unwrap_or_default(),
                row: self.rows.len(),
                expected: self.columns.len(),
                found: row.len(),
            });
        }
        self.rows.push(row);
        Ok(())
    }

    /// The title, if any.
    pub fn title_text(&self) -> Option<&str> {
        self.title.as_deref()
    }

    /// The columns.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// The rows, each with one cell per column.
    pub fn rows(&self) -> &[Vec<Cell>] {
        &self.rows
    }

    fn column_is_right_aligned(&self, index: usize) -> bool {
        if let Some(align) = self.columns.get(index).and_then(|c| c.align) {
            return align == Align::Right;
        }
        let mut cells = self
            .rows
            .iter()
            .filter_map(|row| row.get(index))
            .filter(|cell| !matches!(cell, Cell::Empty))
            .peekable();
        cells.peek().is_some() && cells.all(Cell::is_numeric)
    }

    fn lay_out(&self) -> Vec<Laid> {
        self.columns
            .iter()
            .enumerate()
            .map(|(index, column)| {
                let format = column.format.unwrap_or(self.format);
                let cells: Vec<String> = self
                    .rows
                    .iter()
                    .map(|row| {
                        row.get(index)
                            .map_or_else(String::new, |c| c.display(&format))
                    })
                    .collect();
                let label = column.label();
                let width = cells
                    .iter()
                    .map(|c| display_width(c))
                    .chain([display_width(&label)])
                    .max()
                    .unwrap_or(0);
                Laid {
                    label,
                    right: self.column_is_right_aligned(index),
                    cells,
                    width,
                }
            })
            .collect()
    }

    /// Plain text for terminals: title line, header, a dashed rule per
    /// column, then the rows; columns separated by two spaces, no trailing
    /// spaces, every line ending in `\n`.
    pub fn to_text(&self) -> String {
        let laid = self.lay_out();
        let mut out = String::new();
        if let Some(title) = &self.title {
            out.push_str(&single_line(title));
            out.push('\n');
        }
        let line = |cells: Vec<String>| -> String {
            let mut text = cells.join("  ");
            text.truncate(text.trim_end().len());
            text.push('\n');
            text
        };
        out.push_str(&line(
            laid.iter()
                .map(|c| pad(&c.label, c.width, c.right))
                .collect(),
        ));
        out.push_str(&line(laid.iter().map(|c| "-".repeat(c.width)).collect()));
        for row in 0..self.rows.len() {
            out.push_str(&line(
                laid.iter()
                    .map(|c| pad(&c.cells[row], c.width, c.right))
                    .collect(),
            ));
        }
        out
    }

    /// GitHub-flavoured Markdown: the title in bold, then a pipe table with
    /// alignment markers (`---:` for right-aligned columns). `|` in cells is
    /// escaped.
    pub fn to_markdown(&self) -> String {
        let laid = self.lay_out();
        let escape = |text: &str| text.replace('|', "\\|");
        let mut out = String::new();
        if let Some(title) = &self.title {
            out.push_str(&format!("**{}**\n\n", escape(&single_line(title))));
        }
        let widths: Vec<usize> = laid
            .iter()
            .map(|c| {
                c.cells
                    .iter()
                    .map(|t| display_width(&escape(t)))
                    .chain([display_width(&escape(&c.label)), 3])
                    .max()
                    .unwrap_or(3)
            })
            .collect();
        let row_line = |cells: Vec<String>| format!("| {} |\n", cells.join(" | "));
        out.push_str(&row_line(
            laid.iter()
                .zip(&widths)
                .map(|(c, &w)| pad(&escape(&c.label), w, c.right))
                .collect(),
        ));
        out.push_str(&row_line(
            laid.iter()
                .zip(&widths)
                .map(|(c, &w)| {
                    if c.right {
                        format!("{}:", "-".repeat(w - 1))
                    } else {
                        format!(":{}", "-".repeat(w - 1))
                    }
                })
                .collect(),
        ));
        for row in 0..self.rows.len() {
            out.push_str(&row_line(
                laid.iter()
                    .zip(&widths)
                    .map(|(c, &w)| pad(&escape(&c.cells[row]), w, c.right))
                    .collect(),
            ));
        }
        out
    }

    /// CSV for machines: one header line of column labels (with units in
    /// brackets), then one line per row. Numbers are written with
    /// [`format_round_trip`] (full precision, not the display format); empty
    /// cells are empty fields. The title is not written.
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        let header: Vec<String> = self
            .columns
            .iter()
            .map(|c| escape_field(&c.label()).into_owned())
            .collect();
        out.push_str(&header.join(","));
        out.push('\n');
        for row in &self.rows {
            let fields: Vec<String> = row
                .iter()
                .map(|cell| match cell {
                    Cell::Number(value) => format_round_trip(*value),
                    Cell::Integer(value) => value.to_string(),
                    Cell::Text(text) => escape_field(text).into_owned(),
                    Cell::Empty => String::new(),
                })
                .collect();
            out.push_str(&fields.join(","));
            out.push('\n');
        }
        out
    }

    /// An HTML `<table>` with the title as `<caption>`, units in
    /// `<span class="unit">`, and `class="num"` on right-aligned cells (the
    /// [`HtmlReport`](crate::html::HtmlReport) stylesheet aligns them).
    pub fn to_html(&self) -> String {
        let laid = self.lay_out();
        let class = |right: bool| if right { " class=\"num\"" } else { "" };
        let mut out = String::from("<table>\n");
        if let Some(title) = &self.title {
            out.push_str(&format!("<caption>{}</caption>\n", escape_html(title)));
        }
        out.push_str("<thead>\n<tr>");
        for (column, laid) in self.columns.iter().zip(&laid) {
            out.push_str(&format!(
                "<th{}>{}",
                class(laid.right),
                escape_html(&column.header)
            ));
            if let Some(unit) = column.unit.as_deref().filter(|u| !u.is_empty()) {
                out.push_str(&format!(
                    " <span class=\"unit\">[{}]</span>",
                    escape_html(unit)
                ));
            }
            out.push_str("</th>");
        }
        out.push_str("</tr>\n</thead>\n<tbody>\n");
        for row in 0..self.rows.len() {
            out.push_str("<tr>");
            for column in &laid {
                out.push_str(&format!(
                    "<td{}>{}</td>",
                    class(column.right),
                    escape_html(&column.cells[row])
                ));
            }
            out.push_str("</tr>\n");
        }
        out.push_str("</tbody>\n</table>\n");
        out
    }
}

impl fmt::Display for Table {
    /// The plain-text rendering ([`Table::to_text`]).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.to_text())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        let mut table = Table::new([
            Column::new("pole"),
            Column::new("force").unit("N"),
            Column::new("state"),
            Column::new("gap").unit("µm").format(NumberFormat::fixed(1)),
        ])
        .title("Pole forces")
        .number_format(NumberFormat::significant(4));
        table
            .push_row([
                Cell::from(1_i64),
                1.9970025.into(),
                "ok".into(),
                500.0.into(),
            ])
            .unwrap();
        table
            .push_row([
                Cell::from(12_i64),
                5.0421e-5.into(),
                "saturated".into(),
                Cell::Empty,
            ])
            .unwrap();
        table
            .push_row([
                Cell::from(3_i64),
                (-1234.25).into(),
                "a|b".into(),
                12.26.into(),
            ])
            .unwrap();
        table
    }

    #[test]
    fn text_aligns_numbers_right_and_text_left() {
        let expected = "\
Pole forces
pole  force [N]  state      gap [µm]
----  ---------  ---------  --------
   1      1.997  ok            500.0
  12  5.042e-05  saturated
   3      -1234  a|b            12.3
";
        assert_eq!(sample().to_text(), expected);
    }

    #[test]
    fn wide_characters_are_padded_by_display_width() {
        let mut table = Table::new([Column::new("名前"), Column::new("x")]);
        table
            .push_row([Cell::from("磁気軸受"), Cell::from(1.0)])
            .unwrap();
        table
            .push_row([Cell::from("ab"), Cell::from(22.0)])
            .unwrap();
        let expected = format!(
            "名前{}x\n{}  --\n磁気軸受   1\nab{}22\n",
            " ".repeat(7),
            "-".repeat(8),
            " ".repeat(8)
        );
        assert_eq!(table.to_text(), expected);
    }

    #[test]
    fn forced_alignment_and_empty_columns() {
        let mut table = Table::new([Column::new("id").align(Align::Left), Column::new("note")]);
        table.push_row([Cell::from(7_i64), Cell::Empty]).unwrap();
        assert_eq!(table.to_text(), "id  note\n--  ----\n7\n");
    }

    #[test]
    fn row_length_is_checked() {
        let mut table = Table::new([Column::new("a"), Column::new("b")]).title("t");
        let error = table.push_row([1.0]).unwrap_err();
        assert!(matches!(
            error,
            ReportError::RowLength {
                row: 0,
                expected: 2,
                found: 1,
                ..
            }
        ));
        assert!(error.to_string().contains("table \"t\" has 1 cells"));
        assert!(table.rows().is_empty());
    }

    #[test]
    fn markdown_has_alignment_markers_and_escapes_pipes() {
        let markdown = sample().to_markdown();
        let lines: Vec<&str> = markdown.lines().collect();
        assert_eq!(lines[0], "**Pole forces**");
        assert_eq!(lines[2], "| pole | force [N] | state     | gap [µm] |");
        assert_eq!(lines[3], "| ---: | --------: | :-------- | -------: |");
        assert_eq!(lines[6], "|    3 |     -1234 | a\\|b      |     12.3 |");
    }

    #[test]
    fn csv_uses_full_precision_and_quotes() {
        let csv = sample().to_csv();
        assert_eq!(
            csv,
            "pole,force [N],state,gap [µm]\n1,1.9970025,ok,500\n12,0.000050421,saturated,\n3,-1234.25,a|b,12.26\n"
        );
        let mut table = Table::new([Column::new("name, full")]);
        table.push_row(["say \"hi\""]).unwrap();
        assert_eq!(table.to_csv(), "\"name, full\"\n\"say \"\"hi\"\"\"\n");
    }

    #[test]
    fn html_escapes_and_marks_numeric_cells() {
        let mut table =
            Table::new([Column::new("<x>").unit("m&m"), Column::new("v")]).title("A & B");
        table
            .push_row([Cell::from("<script>"), Cell::from(2.0)])
            .unwrap();
        let html = table.to_html();
        assert!(html.contains("<caption>A &amp; B</caption>"));
        assert!(html.contains("<th>&lt;x&gt; <span class=\"unit\">[m&amp;m]</span></th>"));
        assert!(html.contains("<td>&lt;script&gt;</td><td class=\"num\">2</td>"));
        assert!(!html.contains("<script>"));
    }

    #[test]
    fn cells_convert_from_common_types() {
        assert_eq!(Cell::from(3_usize), Cell::Integer(3));
        assert_eq!(Cell::from(None::<f64>), Cell::Empty);
        assert_eq!(Cell::from(Some("x")), Cell::Text("x".into()));
        assert_eq!(Cell::from("a\nb").display(&NumberFormat::default()), "a b");
    }
}
