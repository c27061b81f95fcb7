//! What can go wrong in a certification.

use crate::worst_case::WorstCaseError;
use fdcert_gauss::GaussError;
use fdcert_linsys::LinsysError;
use fdcert_reliability::ReliabilityError;

/// What went wrong in a certification.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CertifyError {
    /// An input is out of range: names the field and the value.
    #[error("invalid {name} = {value:?}: must be {expected}")]
    InvalidParameter {
        /// The field (spec key or argument).
        name: &'static str,
        /// Its value.
        value: f64,
        /// The condition it must satisfy.
        expected: &'static str,
    },
    /// The residual generator is not usable (shapes, stability, Δ).
    #[error("residual: {0}")]
    System(#[from] LinsysError),
    /// A Gaussian kernel's parameters are outside its domain.
    #[error(transparent)]
    Gauss(#[from] GaussError),
    /// The architecture's failure model or the FDI tables are invalid.
    #[error(transparent)]
    Reliability(#[from] ReliabilityError),
    /// The worst case over the uncertainty failed.
    #[error(transparent)]
    WorstCase(#[from] WorstCaseError),
    /// The rare-event validation cannot be run for this residual.
    #[error("validation: {0}")]
    Validation(String),
    /// One of the parts given to [`merge_validation`](crate::merge_validation) is refused.
    #[error("validation: the validation shards do not make one run: part {part}: {reason}")]
    ShardPart {
        /// Its position among the parts given, from 0.
        part: usize,
        /// The field and why, in words.
        reason: String,
    },
}

/// `Err(InvalidParameter)` unless `ok`.
pub(crate) fn require(ok: bool, name: &'static str, value: f64, expected: &'static str) -> Result<(), CertifyError> {
    if ok { Ok(()) } else { Err(CertifyError::InvalidParameter { name, value, expected }) }
}
