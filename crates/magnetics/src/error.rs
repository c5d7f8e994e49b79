//! The error type of `ambkit-magnetics`.

/// Everything that can go wrong building or analysing a magnetic network.
///
/// Variants name the element (node, branch, coil, pole) and what would be valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MagneticsError {
    /// A geometric or material parameter is out of its valid range.
    #[error("{element}: {quantity} = {} is invalid; {valid}", readable(*value))]
    InvalidParameter {
        /// The element (`"branch gap3"`, `"material M270"`).
        element: String,
        /// The parameter (`"area"`, `"turns"`).
        quantity: &'static str,
        /// The value given.
        value: f64,
        /// What would be valid.
        valid: String,
    },
    /// A node or branch reference points nowhere.
    #[error("{element} refers to {what} {index}, but the network has only {count}")]
    UnknownReference {
        /// The element holding the reference.
        element: String,
        /// `"node"`, `"branch"`, `"coil"`.
        what: &'static str,
        /// The index given.
        index: usize,
        /// How many exist.
        count: usize,
    },
    /// The network topology is unusable (floating node, disconnected part, coil linking nothing).
    #[error("{0}")]
    Topology(String),
    /// The rotor pose closes (or inverts) an air gap.
    #[error(
        "rotor pose closes air gap {gap}: length {length:.4e} m at this pose, below 1 nm (nominal {nominal:.4e} m)"
    )]
    GapClosed {
        /// The gap's name.
        gap: String,
        /// Its length at the pose, m (below [`crate::MIN_GAP`]).
        length: f64,
        /// Its nominal length, m.
        nominal: f64,
    },
    /// A vector has the wrong length (currents, selection columns, pose).
    #[error("{what} has {found} entries, expected {expected}")]
    Size {
        /// What was given.
        what: String,
        /// Entries found.
        found: usize,
        /// Entries expected.
        expected: usize,
    },
    /// A computation would need more work than its limit allows.
    #[error(
        "{what} needs more than the work limit of {limit:.1e} floating-point operations \
         (about {estimate:.1e} estimated): use a smaller network or fewer directions, or \
         lift the limit"
    )]
    WorkLimit {
        /// The computation and its size.
        what: String,
        /// The estimated operations: those spent, plus the next step's when it was
        /// refused before it started.
        estimate: f64,
        /// The limit.
        limit: f64,
    },
    /// The network equations are singular (e.g. an iron loop of zero reluctance with no gap).
    #[error("the network equations are singular: {0}")]
    Singular(String),
    /// The saturating-iron Newton iteration did not converge.
    #[error(
        "saturating-iron solve did not converge after {iterations} iterations (residual {residual:.3e} A)"
    )]
    NoConvergence {
        /// Iterations spent.
        iterations: usize,
        /// Final MMF residual, ampere-turns.
        residual: f64,
    },
    /// A B-H table or material definition is invalid.
    #[error("material {material}: {message}")]
    Material {
        /// The material's name.
        material: String,
        /// What is wrong.
        message: String,
    },
}

/// Shorthand for results of this crate.
pub type Result<T, E = MagneticsError> = std::result::Result<T, E>;

/// A value for a message: plain in the usual range, otherwise in exponent form (never
/// three hundred digits). Shared by the error messages of the crates above this one.
///
/// ```
/// assert_eq!(ambkit_magnetics::readable(0.5), "0.5");
/// assert_eq!(ambkit_magnetics::readable(1.5e308), "1.5e308");
/// ```
pub fn readable(value: f64) -> String {
    let a = value.abs();
    if value == 0.0 || !value.is_finite() || (1e-4..1e9).contains(&a) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}
