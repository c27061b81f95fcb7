//! The crate's error type.

use fdcert_linsys::LinsysError;
use fdcert_parity::ParityError;

/// A bad argument to a decision function, an estimator or a simulation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DetectError {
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
    /// A model or residual computation failed.
    #[error(transparent)]
    Parity(#[from] ParityError),
    /// A state-space computation failed.
    #[error(transparent)]
    System(#[from] LinsysError),
}

pub(crate) fn invalid(name: &'static str, value: f64, expected: &'static str) -> DetectError {
    DetectError::InvalidParameter { name, value, expected }
}

pub(crate) fn require_len(what: &'static str, expected: usize, found: usize) -> Result<(), DetectError> {
    if expected == found { Ok(()) } else { Err(DetectError::Dimension { what, expected, found }) }
}

pub(crate) fn require_positive(name: &'static str, value: f64) -> Result<f64, DetectError> {
    if value.is_finite() && value > 0.0 { Ok(value) } else { Err(invalid(name, value, "positive and finite")) }
}
