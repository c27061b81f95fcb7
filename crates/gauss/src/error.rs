//! The crate's error type.

/// What went wrong in a call to one of the functions that return `Result`.
///
/// Scalar special functions (erf, the normal tails, the bivariate normal) do
/// not use it: they follow libm and return NaN for NaN input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GaussError {
    /// A parameter is outside the domain of the function.
    #[error("invalid {name} = {value:?}: must be {expected}")]
    InvalidParameter {
        /// The parameter's name as in the function signature.
        name: &'static str,
        /// The value that was passed.
        value: f64,
        /// The condition it must satisfy.
        expected: &'static str,
    },
    /// Two slices that must have the same length do not.
    #[error("length mismatch: {what} has length {found}, expected {expected}")]
    LengthMismatch {
        /// Which argument has the wrong length.
        what: &'static str,
        /// The length it must have.
        expected: usize,
        /// The length it has.
        found: usize,
    },
}
