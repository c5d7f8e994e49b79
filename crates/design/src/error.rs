//! Error type of the design crate.

use thiserror::Error;

/// Everything that can go wrong in a sizing or design computation.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DesignError {
    /// A parameter lies outside its physical or modelled range.
    #[error(
        "{field} = {} is out of range: expected {valid}",
        ambkit_magnetics::readable(*value)
    )]
    InvalidParameter {
        /// Name of the offending field, as it appears in the params struct.
        field: &'static str,
        /// The value that was supplied.
        value: f64,
        /// The valid range, in words.
        valid: &'static str,
    },
    /// Two inputs disagree in size.
    #[error("{what}: expected {expected} entries, found {found}")]
    DimensionMismatch {
        /// What was being compared.
        what: &'static str,
        /// Required length.
        expected: usize,
        /// Supplied length.
        found: usize,
    },
    /// An amplifier catalog with no entries was supplied.
    #[error("the amplifier catalog is empty: supply at least one amplifier")]
    EmptyCatalog,
    /// A named amplifier is not in the catalog.
    #[error("amplifier model `{model}` is not in the catalog")]
    UnknownAmplifier {
        /// The requested model name.
        model: String,
    },
    /// No amplifier of the catalog can meet the requirement.
    #[error(
        "no amplifier in the catalog meets the slew requirement: {required_kva_at_max_bias:.4} kVA \
         is needed at the largest allowed biasing ratio {max_bias_ratio}, the largest amplifier offers \
         {largest_kva:.4} kVA (binding constraint: biasing ratio I_b/I_sat <= {max_bias_ratio})"
    )]
    NoFeasibleAmplifier {
        /// kVA needed if the biasing ratio is raised to its limit.
        required_kva_at_max_bias: f64,
        /// The largest allowed biasing ratio.
        max_bias_ratio: f64,
        /// kVA of the largest catalog amplifier.
        largest_kva: f64,
    },
    /// A named amplifier cannot meet the requirement.
    #[error(
        "amplifier `{model}` ({kva:.4} kVA) would need biasing ratio {needed_bias_ratio:.4} to meet the \
         slew requirement, above the allowed {max_bias_ratio}"
    )]
    AmplifierTooSmall {
        /// The requested model.
        model: String,
        /// Its kVA rating.
        kva: f64,
        /// Biasing ratio it would need.
        needed_bias_ratio: f64,
        /// The largest allowed biasing ratio.
        max_bias_ratio: f64,
    },
    /// The magnetic analysis of a stator failed (e.g. its load capacity).
    #[error(transparent)]
    Magnetics(#[from] ambkit_magnetics::MagneticsError),
    /// A geometric construction has no solution.
    #[error("{what}")]
    Infeasible {
        /// What failed and why.
        what: String,
    },
    /// A design search found no candidate meeting every constraint.
    #[error(
        "no feasible design among {candidates} candidates: the binding constraint is the {}; \
         rejected: {tally}",
        binding.describe()
    )]
    NoFeasibleDesign {
        /// Number of candidates evaluated.
        candidates: usize,
        /// The constraint that rejected the most candidates with valid choices.
        binding: crate::search::Rejection,
        /// Rejections per constraint, in words.
        tally: String,
    },
    /// A catalog text could not be parsed.
    #[error("amplifier catalog line {line}: {message}")]
    CatalogParse {
        /// 1-based line number.
        line: usize,
        /// What was wrong.
        message: String,
    },
}

/// Result alias of the design crate.
pub type Result<T> = std::result::Result<T, DesignError>;

/// Checks `lo < value < hi` (open interval).
pub(crate) fn check_open(
    field: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    valid: &'static str,
) -> Result<()> {
    if value.is_finite() && value > lo && value < hi {
        Ok(())
    } else {
        Err(DesignError::InvalidParameter {
            field,
            value,
            valid,
        })
    }
}

/// Checks `value > 0` and finite.
pub(crate) fn check_positive(field: &'static str, value: f64) -> Result<()> {
    check_open(field, value, 0.0, f64::INFINITY, "a finite value > 0")
}

/// Checks `value >= 0` and finite.
pub(crate) fn check_non_negative(field: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(DesignError::InvalidParameter {
            field,
            value,
            valid: "a finite value >= 0",
        })
    }
}

/// Checks a finite value.
pub(crate) fn check_finite(field: &'static str, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(DesignError::InvalidParameter {
            field,
            value,
            valid: "a finite number",
        })
    }
}
