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
#[derive(Debug)]
pub struct Rendered {
    error: CliError,
    chain: Option<Box<Link>>,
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
        Self { error, chain }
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
        self.error.help()
    }
    fn url<'a>(&'a self) -> Option<Box<dyn std::fmt::Display + 'a>> {
        self.error.url()
    }
    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        self.error.source_code()
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = miette::LabeledSpan> + '_>> {
        self.error.labels()
    }
    fn related<'a>(&'a self) -> Option<Box<dyn Iterator<Item = &'a dyn miette::Diagnostic> + 'a>> {
        self.error.related()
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
