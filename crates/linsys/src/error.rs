//! The crate's error type.

/// A bad argument to, or a failure of, a state-space computation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LinsysError {
    /// A matrix has the wrong shape for its place.
    #[error("{what}: expected {expected:?} (rows, cols), found {found:?}")]
    DimensionMismatch {
        /// Which matrix or argument.
        what: &'static str,
        /// The shape it must have.
        expected: (usize, usize),
        /// The shape it has.
        found: (usize, usize),
    },
    /// A matrix that must be square is not.
    #[error("{what} must be square, found {rows}×{cols}")]
    NotSquare {
        /// Which matrix.
        what: &'static str,
        /// Its rows.
        rows: usize,
        /// Its columns.
        cols: usize,
    },
    /// A descriptor system E x⁺ = A x + B u whose algebraic part does not
    /// determine its algebraic states: not of index one.
    #[error(
        "the descriptor system is not of index one: its algebraic part A₂₂ is singular (reciprocal condition \
         {rcond:e}), so it has impulsive modes or is not regular and has no state-space form"
    )]
    NotIndexOne {
        /// The reciprocal condition number of A₂₂.
        rcond: f64,
    },
    /// A matrix has a NaN or infinite entry.
    #[error("{what}[{row}, {col}] = {value:?} is not finite")]
    NonFinite {
        /// Which matrix.
        what: &'static str,
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// Its value.
        value: f64,
    },
    /// A steady-state solve needs a Schur-stable A.
    #[error(
        "{what} is not Schur stable: spectral radius {spectral_radius:?} is not below 1 - {margin:.1e} \
         (1 less the eigenvalues' rounding margin; poles on the unit circle count as unstable)"
    )]
    NotStable {
        /// Which matrix.
        what: &'static str,
        /// Its spectral radius.
        spectral_radius: f64,
        /// How far below 1 the radius must be (the eigenvalue iteration's rounding margin).
        margin: f64,
    },
    /// A matrix that must be symmetric (a covariance) is not, beyond rounding.
    #[error("{what} must be symmetric: ‖M − Mᵀ‖₁/‖M‖₁ = {asymmetry:.3e} exceeds 100 ε")]
    NotSymmetric {
        /// Which matrix.
        what: &'static str,
        /// ‖M − Mᵀ‖₁/‖M‖₁.
        asymmetry: f64,
    },
    /// A covariance has a negative eigenvalue beyond rounding.
    #[error("{what} must be positive {definiteness} ({why}): its smallest eigenvalue is {min_eigenvalue:e}")]
    NotDefinite {
        /// Which matrix.
        what: &'static str,
        /// "definite" or "semidefinite".
        definiteness: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
        /// Why the computation needs it.
        why: &'static str,
    },
    /// A Riccati equation has no stabilizing solution (or the iteration failed to find it).
    #[error("the {equation} has no stabilizing solution: {reason}")]
    NoStabilizingSolution {
        /// Which equation.
        equation: &'static str,
        /// Why.
        reason: &'static str,
    },
    /// An interconnection is not well posed: an algebraic loop has a singular matrix.
    #[error("{what} is ill-posed: I - {loop_gain} is singular (reciprocal condition {rcond:e})")]
    IllPosed {
        /// Which interconnection.
        what: &'static str,
        /// The loop gain whose identity complement is singular.
        loop_gain: &'static str,
        /// Smallest over largest singular value of the loop matrix.
        rcond: f64,
    },
    /// Δ ⋆ M is not well posed everywhere on the uncertainty ranges:
    /// det(I − D11 Δ) does not keep one sign over the box, so it vanishes inside.
    #[error(
        "Δ ⋆ M is ill-posed inside the uncertainty ranges: det(I - D11 Δ) is {first:e} at Δ = {first_at:?} and {second:e} at Δ = {second_at:?}, so I - D11 Δ is singular between them (the loop must be well posed on the whole ranges: narrow them)"
    )]
    IllPosedOnRanges {
        /// A corner of the box.
        first_at: Vec<f64>,
        /// det(I − D11 Δ) there.
        first: f64,
        /// A corner where the determinant has the other sign (or is 0).
        second_at: Vec<f64>,
        /// det(I − D11 Δ) there.
        second: f64,
    },
    /// A scalar parameter is outside its domain.
    #[error("invalid {name} = {value:?}: must be {expected}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The condition it must satisfy.
        expected: &'static str,
    },
    /// A named input or output group does not exist, or groups do not tile the signals.
    #[error("signal groups: {0}")]
    Signals(String),
    /// A decomposition inside faer failed.
    #[error("{what}: the {decomposition} did not converge")]
    Decomposition {
        /// The matrix.
        what: &'static str,
        /// The decomposition.
        decomposition: &'static str,
    },
    /// A result does not fit in double precision.
    #[error("{what} overflows the floating-point range (the system's gains or noise are too large)")]
    Overflow {
        /// Which result.
        what: &'static str,
    },
    /// A result that rounding leaves without a correct digit.
    #[error("{what} is lost to rounding: the system's states are excited and observed on scales too far apart")]
    Unresolved {
        /// Which result.
        what: &'static str,
    },
    /// A time-varying system was asked for a step beyond its horizon.
    #[error("step {step} is beyond the horizon of {horizon} steps")]
    BeyondHorizon {
        /// The step asked for.
        step: usize,
        /// The number of steps the system has.
        horizon: usize,
    },
}
