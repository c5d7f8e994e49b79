//! The error type of `ambkit-model`: every problem found in one model file, with spans.

use std::fmt;
use std::ops::Range;
use std::sync::Arc;

use miette::{Diagnostic, LabeledSpan, NamedSource, SourceCode};

/// The kind of a model-file problem, for callers that want to match on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum IssueKind {
    /// The model file could not be read.
    Io,
    /// The file is not valid TOML.
    Syntax,
    /// A key or table the schema does not define.
    UnknownKey,
    /// A required key or table is missing.
    MissingKey,
    /// A value of the wrong TOML type (a string where a number is needed, ...).
    WrongType,
    /// A quantity with a unit that cannot be read or has the wrong dimension.
    Unit,
    /// A NaN or infinite number.
    NonFinite,
    /// A number outside its valid range (a negative sample time, ...).
    OutOfRange,
    /// Matrices or name lists whose sizes do not fit together.
    Shape,
    /// A referenced `.npy` or `.csv` matrix file that is missing or malformed.
    MatrixFile,
    /// Keys or tables that exclude each other.
    Conflict,
    /// The values are well formed but do not make a valid system.
    System,
}

impl IssueKind {
    /// A stable diagnostic code such as `ambkit::model::unknown_key`.
    pub fn code(&self) -> &'static str {
        match self {
            IssueKind::Io => "ambkit::model::io",
            IssueKind::Syntax => "ambkit::model::syntax",
            IssueKind::UnknownKey => "ambkit::model::unknown_key",
            IssueKind::MissingKey => "ambkit::model::missing_key",
            IssueKind::WrongType => "ambkit::model::wrong_type",
            IssueKind::Unit => "ambkit::model::unit",
            IssueKind::NonFinite => "ambkit::model::non_finite",
            IssueKind::OutOfRange => "ambkit::model::out_of_range",
            IssueKind::Shape => "ambkit::model::shape",
            IssueKind::MatrixFile => "ambkit::model::matrix_file",
            IssueKind::Conflict => "ambkit::model::conflict",
            IssueKind::System => "ambkit::model::system",
        }
    }
}

/// One problem in a model file: what is wrong, where, and what would be valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct Issue {
    kind: IssueKind,
    message: String,
    key: Option<String>,
    span: Option<Range<usize>>,
    label: String,
    help: Option<String>,
    line: Option<usize>,
    column: Option<usize>,
}

impl Issue {
    /// A new issue without a location.
    pub(crate) fn new(kind: IssueKind, message: impl Into<String>) -> Self {
        Self {
            kind,
            message: message.into(),
            key: None,
            span: None,
            label: String::new(),
            help: None,
            line: None,
            column: None,
        }
    }

    /// Points the issue at a byte range of the model file.
    pub(crate) fn at(mut self, span: Range<usize>, label: impl Into<String>) -> Self {
        self.span = Some(span);
        self.label = label.into();
        self
    }

    /// Records the dotted key path (`state_space.a`).
    pub(crate) fn key(mut self, key: impl Into<String>) -> Self {
        self.key = Some(key.into());
        self
    }

    /// Adds a help text saying what would be valid.
    pub(crate) fn help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// Fills line and column from the span, with the byte offsets at which the lines of
    /// `source` start ([`line_starts`]): a binary search, so that thousands of issues in
    /// a big file do not each scan it from the start.
    pub(crate) fn locate_in(mut self, source: &str, starts: &[usize]) -> Self {
        if let Some(span) = &self.span {
            let (line, column) = line_column_in(source, starts, span.start);
            self.line = Some(line);
            self.column = Some(column);
        }
        self
    }

    /// What kind of problem this is.
    pub fn kind(&self) -> IssueKind {
        self.kind
    }
    /// The message, naming the key and what was wrong.
    pub fn message(&self) -> &str {
        &self.message
    }
    /// The dotted key path the issue is about (`state_space.b`), if any.
    pub fn key_path(&self) -> Option<&str> {
        self.key.as_deref()
    }
    /// Byte range in the model file, if the issue has a location.
    pub fn span(&self) -> Option<Range<usize>> {
        self.span.clone()
    }
    /// 1-based line of the location.
    pub fn line(&self) -> Option<usize> {
        self.line
    }
    /// 1-based column (in chars) of the location.
    pub fn column(&self) -> Option<usize> {
        self.column
    }
    /// What would be valid, if known.
    pub fn help_text(&self) -> Option<&str> {
        self.help.as_deref()
    }
}

/// 1-based line and column (in chars) of a byte offset.
/// The byte offsets at which the lines of `source` start.
pub(crate) fn line_starts(source: &str) -> Vec<usize> {
    std::iter::once(0)
        .chain(source.match_indices('\n').map(|(i, _)| i + 1))
        .collect()
}

/// 1-based line and column (in chars) of `offset`, by the line starts of `source`.
fn line_column_in(source: &str, starts: &[usize], offset: usize) -> (usize, usize) {
    let offset = offset.min(source.len());
    let line = starts.partition_point(|&s| s <= offset).max(1);
    let start = starts.get(line - 1).copied().unwrap_or(0).min(offset);
    let column = source.get(start..offset).map_or(0, |t| t.chars().count()) + 1;
    (line, column)
}

#[cfg(test)]
fn line_column(source: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(source.len());
    let before = source.get(..offset).unwrap_or(source);
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

impl Diagnostic for Issue {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        Some(Box::new(self.kind.code()))
    }
    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn fmt::Display>)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let span = self.span.clone()?;
        let label = (!self.label.is_empty()).then(|| self.label.clone());
        Some(Box::new(std::iter::once(LabeledSpan::new_with_span(
            label, span,
        ))))
    }
}

/// Every problem found in one model file.
///
/// Holds the file name and text, so that rendering it with `miette` shows each
/// problem at its line and key:
///
/// ```no_run
/// # fn main() -> miette::Result<()> {
/// let model = ambkit_model::load_lti_model(std::path::Path::new("model.toml"))
///     .map_err(miette::Report::new)?;
/// # Ok(()) }
/// ```
///
/// With one issue the error is that issue; with several, the message counts them
/// and each is rendered as a related diagnostic with its own snippet.
#[derive(Debug)]
pub struct ModelError {
    file: String,
    source: Option<NamedSource<Arc<str>>>,
    issues: Vec<Issue>,
    /// The line that stands for the issues beyond [`MAX_SHOWN`] in the report.
    more: Option<Box<Issue>>,
}

/// Most issues the report renders (all stay in [`ModelError::issues`]): a file with ten
/// thousand mistakes repeated (a fuzzer's duplicated table) must not print 120 000 lines.
pub const MAX_SHOWN: usize = 20;

impl ModelError {
    /// An error for `file` with its text (if it could be read) and at least one issue.
    pub(crate) fn new(file: &str, source: Option<&str>, issues: Vec<Issue>) -> Self {
        let issues = if issues.is_empty() {
            vec![Issue::new(
                IssueKind::System,
                "model file rejected for an unknown reason",
            )]
        } else {
            issues
        };
        let source =
            source.map(|s| NamedSource::new(file, Arc::<str>::from(s)).with_language("TOML"));
        let more = (issues.len() > MAX_SHOWN).then(|| {
            Box::new(
                Issue::new(
                    IssueKind::System,
                    format!(
                        "... and {} more problems not shown",
                        issues.len() - MAX_SHOWN
                    ),
                )
                .help("fix the problems above and run again"),
            )
        });
        Self {
            file: file.to_string(),
            source,
            issues,
            more,
        }
    }

    /// The model file name as given to the loader.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// All problems, in file order (issues without a location first).
    pub fn issues(&self) -> &[Issue] {
        &self.issues
    }

    /// Every issue on its own line as `file:line:column: message`, for plain-text logs.
    pub fn to_plain_text(&self) -> String {
        let mut out = String::new();
        for issue in &self.issues {
            match (issue.line, issue.column) {
                (Some(l), Some(c)) => {
                    out.push_str(&format!("{}:{l}:{c}: {}", self.file, issue.message))
                }
                _ => out.push_str(&format!("{}: {}", self.file, issue.message)),
            }
            if let Some(h) = &issue.help {
                out.push_str(&format!(" (help: {h})"));
            }
            out.push('\n');
        }
        out
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.issues.as_slice() {
            [one] => write!(f, "{}", one.message),
            many => write!(f, "{} problems in model file {}", many.len(), self.file),
        }
    }
}

impl std::error::Error for ModelError {}

impl ModelError {
    fn single(&self) -> Option<&Issue> {
        match self.issues.as_slice() {
            [one] => Some(one),
            _ => None,
        }
    }
}

impl Diagnostic for ModelError {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.single().and_then(Diagnostic::code)
    }
    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.single().and_then(Diagnostic::help)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        self.single().and_then(Diagnostic::labels)
    }
    fn source_code(&self) -> Option<&dyn SourceCode> {
        self.source.as_ref().map(|s| s as &dyn SourceCode)
    }
    fn related<'a>(&'a self) -> Option<Box<dyn Iterator<Item = &'a dyn Diagnostic> + 'a>> {
        if self.issues.len() < 2 {
            return None;
        }
        Some(Box::new(
            self.issues
                .iter()
                .take(MAX_SHOWN)
                .chain(self.more.as_deref())
                .map(|i| i as &dyn Diagnostic),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file with thousands of repeated mistakes (fuzz case: a controller table
    /// repeated 10 000 times, 9998 duplicate names) printed 120 000 lines in 49 s: the
    /// report shows the first [`MAX_SHOWN`] and a count; every issue is kept.
    #[test]
    fn a_report_of_many_issues_shows_the_first_and_counts_the_rest() {
        let issues: Vec<Issue> = (0..30)
            .map(|k| Issue::new(IssueKind::Conflict, format!("problem {k}")))
            .collect();
        let e = ModelError::new("m.toml", Some("a = 1\n"), issues);
        assert_eq!(e.issues().len(), 30);
        let shown: Vec<String> = e.related().unwrap().map(|d| d.to_string()).collect();
        assert_eq!(shown.len(), MAX_SHOWN + 1);
        assert_eq!(shown[MAX_SHOWN], "... and 10 more problems not shown");
        assert_eq!(e.to_string(), "30 problems in model file m.toml");
    }

    #[test]
    fn indexed_line_column_agrees_with_the_scan() {
        let s = "a = 1\nbb = \"é\"\n\nccc = 3";
        let starts = line_starts(s);
        for offset in 0..=s.len() + 2 {
            if s.is_char_boundary(offset.min(s.len())) {
                assert_eq!(
                    line_column_in(s, &starts, offset),
                    line_column(s, offset),
                    "{offset}"
                );
            }
        }
    }

    #[test]
    fn line_column_counts_from_one() {
        let s = "a = 1\nbb = 2\n";
        assert_eq!(line_column(s, 0), (1, 1));
        assert_eq!(line_column(s, 6), (2, 1));
        assert_eq!(line_column(s, 11), (2, 6));
    }
}
