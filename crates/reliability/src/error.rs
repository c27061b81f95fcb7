//! The crate's error type.

/// A bad argument to one of the reliability computations.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ReliabilityError {
    /// A parameter is outside its domain.
    #[error("invalid {name} = {value:?}: must be {expected}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// The value passed.
        value: f64,
        /// The condition it must satisfy.
        expected: &'static str,
    },
    /// An entry of a user-supplied probability array is not a probability.
    #[error("{what}[{index}] = {value:?} is not a probability in [0, 1]")]
    NotAProbability {
        /// Which array.
        what: &'static str,
        /// The offending index (0-based).
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A probability mass function does not sum to one.
    #[error("{what} sums to {sum:?}, not 1 (tolerance 1e-12)")]
    NotNormalized {
        /// Which pmf.
        what: &'static str,
        /// Its sum.
        sum: f64,
    },
    /// Two inputs that must share a horizon N do not.
    #[error("horizon mismatch: {what} has N = {found}, expected N = {expected}")]
    HorizonMismatch {
        /// Which input.
        what: &'static str,
        /// The horizon it must have.
        expected: u64,
        /// The horizon it has.
        found: u64,
    },
    /// The inspection chain needs memoryless (geometric) failure times.
    #[error(
        "the {what}'s failure law is not geometric: an inspection interval needs memoryless failure times (an ageing \
         unit's law depends on the flights behind it)"
    )]
    NotMemoryless {
        /// Which unit.
        what: &'static str,
    },
}
