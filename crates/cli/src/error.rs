//! The CLI's error type: what went wrong, rendered by miette, and its exit code.

use std::path::PathBuf;

/// Everything a subcommand can fail with.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum CliError {
    /// The model file is unreadable or invalid (rendered with its source span).
    #[error(transparent)]
    #[diagnostic(transparent)]
    Model(#[from] ambkit_model::ModelError),
    /// A command-line value is invalid.
    #[error("{message}")]
    #[diagnostic(code(ambkit::argument))]
    Argument {
        /// What is wrong.
        message: String,
        /// What would be valid.
        #[help]
        help: Option<String>,
    },
    /// A numerical analysis failed on valid input.
    #[error("analysis failed: {0}")]
    #[diagnostic(code(ambkit::analysis))]
    Analysis(#[from] ambkit_lti::LtiError),
    /// A magnetic-network analysis failed, or its input is unusable (a pose closing a
    /// gap, a size mismatch: exit code 2; a singular network or a non-converged
    /// saturating solve: exit code 1).
    #[error("actuator analysis failed: {0}")]
    #[diagnostic(code(ambkit::magnetics))]
    Magnetics(#[from] ambkit_magnetics::MagneticsError),
    /// A levitation (LGMSS) analysis failed, or its input is unusable (a rank-deficient
    /// K, currents beyond their limits, a bad point: exit code 2; a failed linear-algebra
    /// or numerical step: exit code 1).
    #[error("levitation analysis failed: {0}")]
    #[diagnostic(code(ambkit::levitation))]
    Levitation(#[from] ambkit_levitation::LevitationError),
    /// A rotor or AMB closed-loop analysis failed, or its input is unusable (a bad
    /// option, an unknown signal or component: exit code 2; a singular or
    /// non-converged numerical step: exit code 1).
    #[error("rotor analysis failed: {0}")]
    #[diagnostic(code(ambkit::rotor))]
    Rotor(#[from] ambkit_rotor::RotorError),
    /// A bearing design failed: a bad choice (exit code 2) or requirements no design
    /// meets, with the binding constraint named (exit code 1).
    #[error("design failed: {0}")]
    #[diagnostic(code(ambkit::design))]
    Design(#[from] ambkit_design::DesignError),
    /// Rendering a result failed.
    #[error("rendering failed: {0}")]
    #[diagnostic(code(ambkit::render))]
    Render(#[from] ambkit_report::ReportError),
    /// Writing an output file failed.
    #[error("cannot write {path}: {message}")]
    #[diagnostic(code(ambkit::write))]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// stdout was closed by the reader (e.g. `| head`): not an error.
    #[error("broken pipe")]
    BrokenPipe,
}

impl CliError {
    /// 2 for bad input, 1 for a failed analysis or output.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Model(_) | CliError::Argument { .. } => 2,
            // A problem too large to allocate is bad input, not a failed analysis.
            CliError::Analysis(ambkit_lti::LtiError::TooLarge { .. }) => 2,
            CliError::Analysis(_) | CliError::Render(_) | CliError::Write { .. } => 1,
            CliError::Magnetics(e) => match e {
                ambkit_magnetics::MagneticsError::Singular(_)
                | ambkit_magnetics::MagneticsError::NoConvergence { .. } => 1,
                _ => 2,
            },
            CliError::Levitation(e) => match e {
                ambkit_levitation::LevitationError::Linear {
                    source: ambkit_lti::LtiError::TooLarge { .. },
                    ..
                } => 2,
                ambkit_levitation::LevitationError::Linear { .. }
                | ambkit_levitation::LevitationError::Numerical { .. } => 1,
                _ => 2,
            },
            CliError::Rotor(e) => match e {
                ambkit_rotor::RotorError::MassNotPositiveDefinite { .. }
                | ambkit_rotor::RotorError::Singular { .. }
                | ambkit_rotor::RotorError::NoConvergence { .. } => 1,
                ambkit_rotor::RotorError::Lti(ambkit_lti::LtiError::TooLarge { .. }) => 2,
                ambkit_rotor::RotorError::Lti(_) => 1,
                _ => 2,
            },
            CliError::Design(e) => match e {
                ambkit_design::DesignError::NoFeasibleDesign { .. }
                | ambkit_design::DesignError::NoFeasibleAmplifier { .. }
                | ambkit_design::DesignError::AmplifierTooSmall { .. }
                | ambkit_design::DesignError::Infeasible { .. } => 1,
                _ => 2,
            },
            CliError::BrokenPipe => 0,
        }
    }

    /// A dense computation refused as too large for the memory cap (by a domain
    /// crate's check, which the CLI's `--max-memory` cap lowers).
    pub fn is_too_large(&self) -> bool {
        matches!(
            self,
            CliError::Analysis(ambkit_lti::LtiError::TooLarge { .. })
                | CliError::Rotor(
                    ambkit_rotor::RotorError::TooLarge { .. }
                        | ambkit_rotor::RotorError::Lti(ambkit_lti::LtiError::TooLarge { .. })
                )
                | CliError::Levitation(ambkit_levitation::LevitationError::Linear {
                    source: ambkit_lti::LtiError::TooLarge { .. },
                    ..
                })
        )
    }

    /// A bad command-line value.
    pub fn argument(message: impl Into<String>, help: impl Into<String>) -> Self {
        CliError::Argument {
            message: message.into(),
            help: Some(help.into()),
        }
    }
}

/// A [`CliError`] as rendered on stderr: the error with its cause chain cut down to
/// the links that add something. Many errors here quote their cause in their own
/// message ("analysis failed: X is singular"), and miette would then print the cause
/// again below it; a link whose text is already in the message above it is dropped.
///
/// The source snippet is read through [`CroppedSource`], so an error on a very long
/// line (a 10^5-element array on one line) shows a window of that line around the
/// error instead of the whole line (which miette cannot render past column 65535).
#[derive(Debug)]
pub struct Rendered {
    error: CliError,
    chain: Option<Box<Link>>,
    source: Option<CroppedSource>,
    /// The labels, cropped like the source (when there is one).
    labels: Option<Vec<miette::LabeledSpan>>,
    /// The related diagnostics with their labels cropped (when there is a source).
    related: Option<Vec<Related>>,
}

/// A related diagnostic (one issue of a model file with several) as rendered: its
/// text and its labels cropped to [`CroppedSource`]'s windows.
#[derive(Debug)]
struct Related {
    message: String,
    code: Option<String>,
    help: Option<String>,
    severity: Option<miette::Severity>,
    labels: Option<Vec<miette::LabeledSpan>>,
}

impl std::fmt::Display for Related {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Related {}

impl miette::Diagnostic for Related {
    fn code<'a>(&'a self) -> Option<Box<dyn std::fmt::Display + 'a>> {
        self.code
            .as_ref()
            .map(|c| Box::new(c) as Box<dyn std::fmt::Display>)
    }
    fn severity(&self) -> Option<miette::Severity> {
        self.severity
    }
    fn help<'a>(&'a self) -> Option<Box<dyn std::fmt::Display + 'a>> {
        self.help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn std::fmt::Display>)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = miette::LabeledSpan> + '_>> {
        self.labels
            .as_ref()
            .map(|l| Box::new(l.iter().cloned()) as Box<dyn Iterator<Item = _>>)
    }
}

/// Lines longer than this many bytes are cropped in error snippets.
const LONG_LINE: usize = 160;

/// Bytes of a cropped line kept on each side of the error.
const WINDOW: usize = 60;

/// The source of a diagnostic with its long lines cropped around the error: a
/// snippet line longer than [`LONG_LINE`] bytes shows only [`WINDOW`] bytes on either
/// side of the label, with the true line and column in the header. Snippets of
/// ordinary lines are exactly miette's.
#[derive(Debug)]
pub struct CroppedSource {
    text: String,
    name: Option<String>,
    language: Option<String>,
}

impl CroppedSource {
    /// The whole text of `source` (with its name and language), if it can be read.
    fn read(source: &dyn miette::SourceCode) -> Option<Self> {
        let all = source
            .read_span(&(0, 0).into(), usize::MAX, usize::MAX)
            .ok()?;
        Some(Self {
            text: String::from_utf8_lossy(all.data()).into_owned(),
            name: all.name().map(str::to_string),
            language: all.language().map(str::to_string),
        })
    }

    fn contents<'a>(
        &self,
        data: &'a [u8],
        span: miette::SourceSpan,
        line: usize,
        column: usize,
        line_count: usize,
    ) -> Box<dyn miette::SpanContents<'a> + 'a> {
        let mut c = match &self.name {
            Some(name) => miette::MietteSpanContents::new_named(
                name.clone(),
                data,
                span,
                line,
                column,
                line_count,
            ),
            None => miette::MietteSpanContents::new(data, span, line, column, line_count),
        };
        if let Some(language) = &self.language {
            c = c.with_language(language.clone());
        }
        Box::new(c)
    }
}

/// The largest char boundary of `text` at or below `i`.
fn floor_boundary(text: &str, i: usize) -> usize {
    let mut i = i.min(text.len());
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// The smallest char boundary of `text` at or above `i`.
fn ceil_boundary(text: &str, i: usize) -> usize {
    let mut i = i.min(text.len());
    while !text.is_char_boundary(i) {
        i += 1;
    }
    i
}

impl CroppedSource {
    /// `label` with its length cut to [`WINDOW`] bytes when it starts on a long line
    /// (so it renders as a single-line underline inside the cropped window).
    fn crop_label(&self, label: miette::LabeledSpan) -> miette::LabeledSpan {
        let text = self.text.as_str();
        let start = floor_boundary(text, label.offset());
        let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
        if line_end - line_start <= LONG_LINE || label.len() <= WINDOW {
            return label;
        }
        let len = ceil_boundary(text, start + WINDOW).min(line_end) - start;
        let name = label.label().map(str::to_string);
        if label.primary() {
            miette::LabeledSpan::new_primary_with_span(name, (start, len))
        } else {
            miette::LabeledSpan::new_with_span(name, (start, len))
        }
    }

    fn crop_labels(&self, d: &dyn miette::Diagnostic) -> Option<Vec<miette::LabeledSpan>> {
        d.labels()
            .map(|labels| labels.map(|l| self.crop_label(l)).collect())
    }
}

impl miette::SourceCode for CroppedSource {
    fn read_span<'a>(
        &'a self,
        span: &miette::SourceSpan,
        before: usize,
        after: usize,
    ) -> Result<Box<dyn miette::SpanContents<'a> + 'a>, miette::MietteError> {
        let full = self.text.as_bytes().read_span(span, before, after)?;
        let long = full
            .data()
            .split(|&b| b == b'\n')
            .any(|l| l.len() > LONG_LINE);
        if !long {
            return Ok(self.contents(
                full.data(),
                *full.span(),
                full.line(),
                full.column(),
                full.line_count(),
            ));
        }
        // One window of the line holding the span's start (no context lines: a
        // neighbouring line may be as long).
        let text = self.text.as_str();
        let start = floor_boundary(text, span.offset());
        let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
        let line = text[..line_start].matches('\n').count();
        let end = (span.offset() + span.len()).min(line_end);
        let from = if before == 0 && after == 0 {
            // The header's reference point: the span itself, as miette reads it.
            start
        } else {
            floor_boundary(text, start.saturating_sub(WINDOW).max(line_start))
        };
        let to = ceil_boundary(text, end.max(start).min(start + WINDOW) + WINDOW).min(line_end);
        let to = ceil_boundary(text, to);
        Ok(self.contents(
            &text.as_bytes()[from..to],
            (from, to - from).into(),
            line,
            from - line_start,
            1,
        ))
    }
}

/// One distinct link of a cause chain.
#[derive(Debug)]
struct Link {
    message: String,
    next: Option<Box<Link>>,
}

impl std::fmt::Display for Link {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Link {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.next
            .as_deref()
            .map(|l| l as &(dyn std::error::Error + 'static))
    }
}

impl Rendered {
    /// Wraps `error`, keeping the links of its cause chain whose text is new.
    pub fn new(error: CliError) -> Self {
        let mut shown = vec![error.to_string()];
        let mut kept = Vec::new();
        let mut cause = std::error::Error::source(&error);
        while let Some(c) = cause {
            let text = c.to_string();
            if !text.is_empty() && !shown.iter().any(|s| s.contains(&text)) {
                kept.push(text.clone());
            }
            shown.push(text);
            cause = c.source();
        }
        let chain = kept
            .into_iter()
            .rev()
            .fold(None, |next, message| Some(Box::new(Link { message, next })));
        let source = miette::Diagnostic::source_code(&error).and_then(CroppedSource::read);
        let labels = source.as_ref().and_then(|s| s.crop_labels(&error));
        let related = source.as_ref().and_then(|s| {
            miette::Diagnostic::related(&error).map(|related| {
                related
                    .map(|d| Related {
                        message: d.to_string(),
                        code: d.code().map(|c| c.to_string()),
                        help: d.help().map(|h| h.to_string()),
                        severity: d.severity(),
                        labels: s.crop_labels(d),
                    })
                    .collect()
            })
        });
        Self {
            error,
            chain,
            source,
            labels,
            related,
        }
    }
}

impl std::fmt::Display for Rendered {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Display::fmt(&self.error, f)
    }
}

impl std::error::Error for Rendered {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.chain
            .as_deref()
            .map(|l| l as &(dyn std::error::Error + 'static))
    }
}

impl miette::Diagnostic for Rendered {
    fn code<'a>(&'a self) -> Option<Box<dyn std::fmt::Display + 'a>> {
        self.error.code()
    }
    fn severity(&self) -> Option<miette::Severity> {
        self.error.severity()
    }
    fn help<'a>(&'a self) -> Option<Box<dyn std::fmt::Display + 'a>> {
        match self.error.help() {
            None if self.error.is_too_large() => Some(Box::new(
                "reduce the problem size, or raise the memory cap with --max-memory \
                 (e.g. --max-memory \"8 GiB\") or lift it with --no-limits",
            )),
            help => help,
        }
    }
    fn url<'a>(&'a self) -> Option<Box<dyn std::fmt::Display + 'a>> {
        self.error.url()
    }
    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        match &self.source {
            Some(s) => Some(s as &dyn miette::SourceCode),
            None => self.error.source_code(),
        }
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = miette::LabeledSpan> + '_>> {
        match &self.labels {
            Some(l) => Some(Box::new(l.iter().cloned())),
            None => self.error.labels(),
        }
    }
    fn related<'a>(&'a self) -> Option<Box<dyn Iterator<Item = &'a dyn miette::Diagnostic> + 'a>> {
        match &self.related {
            Some(r) => Some(Box::new(r.iter().map(|d| d as &dyn miette::Diagnostic))),
            None => self.error.related(),
        }
    }
    fn diagnostic_source(&self) -> Option<&dyn miette::Diagnostic> {
        self.error.diagnostic_source()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// "analysis failed: X" is not followed by X again.
    #[test]
    fn a_cause_quoted_in_the_message_is_not_repeated() {
        let e = CliError::Analysis(ambkit_lti::LtiError::Invalid(
            "the matrix is singular".into(),
        ));
        let r = Rendered::new(e);
        assert!(std::error::Error::source(&r).is_none());
        let text = format!("{:?}", miette::Report::new(r));
        assert_eq!(text.matches("the matrix is singular").count(), 1, "{text}");
    }
}
