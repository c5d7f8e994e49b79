//! The error type of the crate.

use thiserror::Error;

/// Everything that can go wrong in `ambkit-levitation`.
///
/// Every variant names the coil (or core) and the point involved and states
/// what would have been valid.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LevitationError {
    /// A geometric or physical parameter is outside its valid range.
    #[error("{owner}: {parameter} = {value} is invalid; {valid}")]
    InvalidParameter {
        /// The coil, core or array the parameter belongs to.
        owner: String,
        /// The parameter name (e.g. `"radius"`).
        parameter: &'static str,
        /// The rejected value (SI units).
        value: f64,
        /// What would be valid.
        valid: &'static str,
    },
    /// A pose is not a proper rotation or has a non-finite centre.
    #[error("{owner}: invalid pose: {reason}")]
    InvalidPose {
        /// The coil whose pose is wrong.
        owner: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A field point is not finite, or is farther from the origin than
    /// [`crate::MAX_COORDINATE`] in some coordinate.
    #[error(
        "{owner}: field point {point:?} m is not finite or is beyond 1e9 m; every coordinate must be a finite number from -1e9 to 1e9 m"
    )]
    NonFinitePoint {
        /// The coil or array asked for the field.
        owner: String,
        /// The rejected point (m).
        point: [f64; 3],
    },
    /// The field point lies on a filament wire, where the field is singular.
    #[error(
        "{owner}: field point {point:?} m lies on the wire (distance {distance:e} m < {limit:e} m); the field of a filament is singular there"
    )]
    OnWire {
        /// The coil.
        owner: String,
        /// The point (m, global frame).
        point: [f64; 3],
        /// Its distance from the wire (m).
        distance: f64,
        /// The smallest accepted distance, `1e-12` times the loop radius (m).
        limit: f64,
    },
    /// The field point lies inside (or too close to) a thick winding, where the
    /// section quadrature cannot reach the stated accuracy.
    #[error(
        "{owner}: field point {point:?} m is inside or too close to the winding (would need {nodes} Gauss-Legendre nodes per direction, at most {max_nodes} are allowed); move the point outside the winding section"
    )]
    InsideWinding {
        /// The coil.
        owner: String,
        /// The point (m, global frame).
        point: [f64; 3],
        /// Nodes the accuracy rule asked for (`usize::MAX` when inside).
        nodes: usize,
        /// The cap.
        max_nodes: usize,
    },
    /// A coil current is NaN or infinite.
    #[error("{owner}: current {value} A is not finite; currents must be finite numbers")]
    NonFiniteCurrent {
        /// The coil.
        owner: String,
        /// The rejected current (A).
        value: f64,
    },
    /// A current exceeds its coil's limit.
    #[error(
        "{owner}: current {current} A exceeds the limit of {limit} A (valid: |I| <= {limit} A)"
    )]
    CurrentLimitExceeded {
        /// The coil.
        owner: String,
        /// The current (A).
        current: f64,
        /// The coil's limit (A).
        limit: f64,
    },
    /// The current vector does not have one entry per coil.
    #[error("current vector has {got} entries but the array has {expected} coils")]
    CurrentCountMismatch {
        /// Number of coils.
        expected: usize,
        /// Number of currents supplied.
        got: usize,
    },
    /// Two coils of an array occupy the same place (their windings overlap).
    #[error("coils {first} and {second} overlap: {reason}; coils must not share winding volume")]
    CoincidentCoils {
        /// The first coil.
        first: String,
        /// The second coil.
        second: String,
        /// How they overlap.
        reason: String,
    },
    /// An array was given no coils.
    #[error("a coil array needs at least one coil")]
    EmptyArray,
    /// The levitated core overlaps a coil (inside its bore or its winding).
    #[error(
        "the core (centroid {centroid:?} m) reaches into coil {coil}: {reason}; the core must sit wholly outside every coil"
    )]
    CoreInsideCoil {
        /// The coil, `#n 'name'`.
        coil: String,
        /// The core centroid (m).
        centroid: [f64; 3],
        /// Which core point lies inside which part of the coil.
        reason: String,
    },
    /// The K matrix of eq. 54 (or eq. 60 at a yaw angle) does not have full row
    /// rank: some field combination the core needs cannot be produced.
    #[error(
        "the coil array cannot produce {missing} at the core{at}: the K matrix of eq. 54 has rank {rank} < {required} (smallest scaled singular value {sigma_min:e} vs largest {sigma_max:e}); {consequence}"
    )]
    RankDeficient {
        /// Rank found.
        rank: usize,
        /// Rank required (6).
        required: usize,
        /// The missing field component, or combination, in the paper's symbols.
        missing: String,
        /// What the missing component controls.
        consequence: String,
        /// Where (e.g. `" at yaw 30 deg"`), empty at the nominal pose.
        at: String,
        /// Smallest singular value of the row-scaled K.
        sigma_min: f64,
        /// Largest singular value of the row-scaled K.
        sigma_max: f64,
    },
    /// A linear-algebra step (SVD, eigenvalues, LQR) failed.
    #[error("{context}: {source}")]
    Linear {
        /// What was being computed.
        context: String,
        /// The underlying failure.
        source: ambkit_lti::LtiError,
    },
    /// A duration and an interval (output sample interval, integration step,
    /// controller sample time) that imply more samples or steps than the
    /// simulation allows; refused before the run.
    #[error(
        "{owner}: {option} = {} s over the duration {} s implies {} {what}, more than the {limit} allowed; lengthen {option} or shorten the duration",
        short(*interval),
        short(*duration),
        short(*count)
    )]
    TooManySteps {
        /// What is run (`"scenario 'yaw360'"`).
        owner: String,
        /// The interval option (`"sample_interval"`, `"step"`, `"sample_time"`, `"max_step"`).
        option: &'static str,
        /// Its value (s).
        interval: f64,
        /// The duration (s).
        duration: f64,
        /// The implied count (may exceed any integer).
        count: f64,
        /// What is counted (`"output samples"`, `"integration steps"`).
        what: &'static str,
        /// The limit ([`crate::simulate::MAX_SAMPLES`] or [`crate::simulate::MAX_STEPS`]).
        limit: u64,
    },
    /// The digital controller's sample time is too slow for the open loop's
    /// fastest unstable pole: the discrete design failed (or cannot be made)
    /// because the state grows by `growth` within one sample.
    #[error(
        "the sample time {sample_time} s is too slow for the fastest unstable open-loop pole {pole:.4} 1/s: lambda T = {:.3}, so the state grows {growth:.3e}-fold within one sample and the discrete LQR (zero-order hold and Riccati equation) has no reliable solution; use a sample time below 1/lambda = {limit:.3e} s (the default is 1 ms)",
        pole * sample_time
    )]
    SampleTimeTooSlow {
        /// The sample time (s).
        sample_time: f64,
        /// The fastest unstable open-loop pole (1/s).
        pole: f64,
        /// `e^(pole sample_time)`.
        growth: f64,
        /// `1 / pole` (s): sample times below it are fine for the discretization.
        limit: f64,
    },
    /// A numerical step produced no usable result.
    #[error("{context}: {reason}")]
    Numerical {
        /// What was being computed.
        context: String,
        /// Why it failed.
        reason: String,
    },
}

/// A number for messages: 4 significant digits, exponent form outside
/// `[1e-3, 1e6)` (`"0.001"`, `"10"`, `"1.000e308"`, `"inf"`).
fn short(x: f64) -> String {
    let a = x.abs();
    if !x.is_finite() || a == 0.0 {
        format!("{x}")
    } else if (1e-3..1e6).contains(&a) {
        let rounded: f64 = format!("{x:.3e}").parse().unwrap_or(x);
        format!("{rounded}")
    } else {
        format!("{x:.3e}")
    }
}
