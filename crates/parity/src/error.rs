//! The crate's error type.

use fdcert_linsys::LinsysError;

/// What went wrong in a parity design or evaluation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ParityError {
    /// A parameter is outside its domain.
    #[error("invalid {name} = {value:?}: must be {expected}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The condition it must satisfy.
        expected: &'static str,
    },
    /// Two things that must have the same size do not.
    #[error("{what}: expected {expected}, found {found}")]
    Dimension {
        /// Which argument.
        what: &'static str,
        /// The size it must have.
        expected: usize,
        /// The size it has.
        found: usize,
    },
    /// A covariance (or C₀) that must be positive definite is not.
    #[error("{what} is not positive definite ({detail})")]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
        /// What was found (the smallest eigenvalue, or that Cholesky failed).
        detail: String,
    },
    /// More parity checks were asked for than the window has.
    #[error("{requested} parity checks requested, but only {available} exist for this window")]
    TooManyChecks {
        /// Checks asked for.
        requested: usize,
        /// Checks that exist.
        available: usize,
    },
    /// A model of the ensemble has no stationary statistics (its A is not Schur stable).
    #[error("model {index} of the ensemble: {source}")]
    Model {
        /// Index of the model in the ensemble (0-based).
        index: usize,
        /// What the state-space algebra said.
        source: LinsysError,
    },
    /// A state-space computation failed.
    #[error(transparent)]
    System(#[from] LinsysError),
    /// An iteration did not converge within its budget.
    #[error("{what} did not converge in {iterations} iterations (gradient norm {gradient_norm:e})")]
    NotConverged {
        /// Which iteration.
        what: &'static str,
        /// Iterations spent.
        iterations: usize,
        /// Norm of the last gradient.
        gradient_norm: f64,
    },
    /// A combination of settings the method does not support (named in the message).
    #[error("{0}")]
    Unsupported(&'static str),
}

pub(crate) fn invalid(name: &'static str, value: f64, expected: &'static str) -> ParityError {
    ParityError::InvalidParameter { name, value, expected }
}

pub(crate) fn require_len(what: &'static str, expected: usize, found: usize) -> Result<(), ParityError> {
    if expected == found { Ok(()) } else { Err(ParityError::Dimension { what, expected, found }) }
}
