//! The error type of this crate.

/// Everything that can go wrong when building a rotor or analysing it.
///
/// Every variant names the element, node or option at fault and what would be valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RotorError {
    /// A rotor needs at least one shaft element.
    #[error("the rotor has no shaft elements; give at least one")]
    NoShaft,
    /// More shaft elements than [`crate::rotor::MAX_SHAFT_ELEMENTS`].
    #[error("the rotor has {elements} shaft elements; at most {max} are allowed")]
    TooManyElements {
        /// Shaft elements given.
        elements: usize,
        /// The limit ([`crate::rotor::MAX_SHAFT_ELEMENTS`]).
        max: usize,
    },
    /// A property of an element is out of its valid range.
    #[error("{element}: {property} = {value} is invalid; it must be {valid}")]
    InvalidProperty {
        /// The element, e.g. "shaft element 3" or "disk 1".
        element: String,
        /// The property, e.g. "length".
        property: &'static str,
        /// The value given.
        value: f64,
        /// The valid range, e.g. "finite and > 0".
        valid: &'static str,
    },
    /// An element refers to a node that the shaft does not have.
    #[error("{element} is at node {node}, but the shaft has nodes 0..={last}")]
    NodeOutOfRange {
        /// The element, e.g. "disk 0".
        element: String,
        /// The node asked for.
        node: usize,
        /// The last node of the shaft.
        last: usize,
    },
    /// An element's matrices have the wrong size for its DOF mapping.
    #[error(
        "{element}: its matrices are {rows}x{cols}, but its {nodes} node(s) need {expected}x{expected}"
    )]
    ElementShape {
        /// The element.
        element: String,
        /// Rows of the offending matrix.
        rows: usize,
        /// Columns of the offending matrix.
        cols: usize,
        /// Number of nodes of the element.
        nodes: usize,
        /// Required size (4 per node).
        expected: usize,
    },
    /// A speed-dependent coefficient table is malformed.
    #[error("{element}: coefficient table {coefficient}: {problem}")]
    BadTable {
        /// The element, e.g. "support 1".
        element: String,
        /// The coefficient, e.g. "kxx".
        coefficient: &'static str,
        /// What is wrong ("speeds must increase strictly").
        problem: String,
    },
    /// An analysis option is out of range.
    #[error("option {option} = {value} is invalid; it must be {valid}")]
    InvalidOption {
        /// The option name.
        option: &'static str,
        /// The value given.
        value: f64,
        /// The valid range.
        valid: String,
    },
    /// The mass matrix (on the free DOFs) is not positive definite.
    #[error(
        "the mass matrix of the {what} is not positive definite (a DOF without mass or inertia?)"
    )]
    MassNotPositiveDefinite {
        /// Which mass matrix ("x-z plane", "rotor").
        what: &'static str,
    },
    /// A matrix to be factored is singular.
    #[error("{what} is singular (pivot {pivot} of {size} is {value:e}); choose another shift")]
    Singular {
        /// The matrix, e.g. "K + s D + s^2 M at the shift s = 1".
        what: String,
        /// Index of the zero pivot.
        pivot: usize,
        /// Matrix size.
        size: usize,
        /// The pivot value.
        value: f64,
    },
    /// An eigensolver did not converge.
    #[error("{algorithm} did not converge after {iterations} iterations ({detail})")]
    NoConvergence {
        /// The algorithm.
        algorithm: &'static str,
        /// Iterations or subspace size reached.
        iterations: usize,
        /// More information.
        detail: String,
    },
    /// A closed-loop component (sensor, actuator, controller) or its wiring is invalid.
    #[error("{element}: {problem}")]
    Component {
        /// The component, e.g. `controller "C1"` or `sensor "S1"`.
        element: String,
        /// What is wrong and what would be valid.
        problem: String,
    },
    /// An analysis whose dense matrices would exceed the memory limit; refused
    /// before anything is allocated.
    #[error(
        "{what} of a rotor with {dofs} DOFs ({elements} shaft elements) would need about {} of memory (estimate), more than the {} ambkit allows one dense computation; use fewer shaft elements",
        ambkit_lti::memory::format_bytes(*bytes),
        ambkit_lti::memory::format_bytes(*limit)
    )]
    TooLarge {
        /// What would be allocated ("the planar eigenproblem").
        what: String,
        /// The size that decides (DOFs of the matrices).
        dofs: usize,
        /// Shaft elements of the rotor.
        elements: usize,
        /// Estimated bytes.
        bytes: u64,
        /// The limit ([`ambkit_lti::memory::memory_limit`]), bytes.
        limit: u64,
    },
    /// An error from the linear-systems crate.
    #[error(transparent)]
    Lti(#[from] ambkit_lti::LtiError),
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, RotorError>;

/// Ok when `bytes` is within [`ambkit_lti::memory::memory_limit`], otherwise
/// [`RotorError::TooLarge`] for `what` on `dofs` DOFs of a rotor with `elements`
/// shaft elements.
pub(crate) fn check_memory(what: &str, dofs: usize, elements: usize, bytes: u64) -> Result<()> {
    let limit = ambkit_lti::memory::memory_limit();
    if bytes <= limit {
        return Ok(());
    }
    Err(RotorError::TooLarge {
        what: what.to_string(),
        dofs,
        elements,
        bytes,
        limit,
    })
}

/// Checks `value` is finite and > 0.
pub(crate) fn positive(
    element: &dyn Fn() -> String,
    property: &'static str,
    value: f64,
) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(RotorError::InvalidProperty {
            element: element(),
            property,
            value,
            valid: "finite and > 0",
        })
    }
}

/// Checks `value` is finite and >= 0.
pub(crate) fn non_negative(
    element: &dyn Fn() -> String,
    property: &'static str,
    value: f64,
) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(RotorError::InvalidProperty {
            element: element(),
            property,
            value,
            valid: "finite and >= 0",
        })
    }
}

/// Checks `value` is finite.
pub(crate) fn finite(
    element: &dyn Fn() -> String,
    property: &'static str,
    value: f64,
) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(RotorError::InvalidProperty {
            element: element(),
            property,
            value,
            valid: "finite",
        })
    }
}
