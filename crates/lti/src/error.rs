//! The error type of `ambkit-lti`.

/// Everything that can go wrong in a linear-systems computation.
///
/// Each variant names what was wrong and, where it helps, what would be valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LtiError {
    /// A matrix has the wrong shape for its role.
    #[error("matrix {name} is {rows}x{cols}, expected {expected}")]
    Dimension {
        /// Which matrix (`"A"`, `"B"`, ...).
        name: &'static str,
        /// Rows found.
        rows: usize,
        /// Columns found.
        cols: usize,
        /// The shape that would be valid, in words (`"2x2 (square, n = 2)"`).
        expected: String,
    },
    /// A matrix or coefficient is NaN or infinite.
    #[error("{name} has a non-finite entry at ({row}, {col}): {value}")]
    NonFinite {
        /// Which matrix or vector.
        name: &'static str,
        /// Row of the offending entry.
        row: usize,
        /// Column of the offending entry.
        col: usize,
        /// The value found.
        value: f64,
    },
    /// A polynomial has no coefficients or only zeros where a nonzero one is required.
    #[error("polynomial {name} is empty or identically zero")]
    EmptyPolynomial {
        /// Which polynomial (`"numerator"`, `"denominator"`).
        name: &'static str,
    },
    /// A transfer function whose numerator degree exceeds its denominator degree.
    #[error("transfer function is improper: numerator degree {num} > denominator degree {den}")]
    Improper {
        /// Numerator degree.
        num: usize,
        /// Denominator degree.
        den: usize,
    },
    /// A matrix that had to be inverted or factored is singular to working precision.
    #[error("{what} is singular (reciprocal condition estimate {rcond:.3e})")]
    Singular {
        /// What was being solved, in words.
        what: String,
        /// Reciprocal condition estimate, 0 when exactly singular.
        rcond: f64,
    },
    /// An iterative algorithm did not converge.
    #[error("{algorithm} did not converge after {iterations} iterations")]
    NoConvergence {
        /// The algorithm (`"Schur decomposition"`, `"Riccati Newton iteration"`).
        algorithm: &'static str,
        /// Iterations spent.
        iterations: usize,
    },
    /// An option value outside its valid range.
    #[error("{name} = {value} is out of range: {valid}")]
    OutOfRange {
        /// Option name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The valid range, in words.
        valid: String,
    },
    /// Something that needs a SISO system got a MIMO one.
    #[error(
        "{operation} needs a single-input single-output system, got {inputs} inputs and {outputs} outputs"
    )]
    NotSiso {
        /// The operation requested.
        operation: &'static str,
        /// Inputs of the given system.
        inputs: usize,
        /// Outputs of the given system.
        outputs: usize,
    },
    /// Two systems with different timebases were combined.
    #[error("cannot combine systems with timebases {left} and {right}")]
    TimebaseMismatch {
        /// Timebase of the first system.
        left: String,
        /// Timebase of the second system.
        right: String,
    },
    /// An interconnection by signal names failed.
    #[error("interconnection: {message}")]
    Interconnection {
        /// What went wrong (unknown signal, dangling input, duplicate name).
        message: String,
    },
    /// A request that does not make sense for the given system.
    #[error("{0}")]
    Invalid(String),
    /// A computation whose estimated working memory exceeds
    /// [`crate::memory::memory_limit`]; refused before anything is allocated.
    #[error(
        "{what} would need about {} of memory (estimate), more than the {} ambkit allows one dense computation; reduce the problem size",
        crate::memory::format_bytes(*bytes),
        crate::memory::format_bytes(*limit)
    )]
    TooLarge {
        /// What would be allocated, with its size (`"the 200001 x 200001 state
        /// matrix of a transfer function of order 200001"`).
        what: String,
        /// The estimated bytes.
        bytes: u64,
        /// The limit, bytes ([`crate::memory::memory_limit`]).
        limit: u64,
    },
}

/// Shorthand for results of this crate.
pub type Result<T, E = LtiError> = std::result::Result<T, E>;
