//! The crate's error type.

use fdcert_linsys::LinsysError;

/// What went wrong in a fault-chain analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FaultChainError {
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
    /// The system could not be simulated.
    #[error(transparent)]
    System(#[from] LinsysError),
    /// An algorithm was asked for something it cannot do (shifting an LTV system,
    /// a general-chain enumeration of a horizon it cannot finish).
    #[error("{0}")]
    Unsupported(String),
    /// Shards given to [`merge`](crate::merge) do not make one analysis.
    #[error("the shards do not make one analysis: {0}")]
    Shards(String),
    /// One of the parts given to [`merge`](crate::merge) is refused.
    #[error("the shards do not make one analysis: part {part}: {reason}")]
    ShardPart {
        /// Its position among the parts given, from 0.
        part: usize,
        /// The field and why, in words.
        reason: String,
    },
}
