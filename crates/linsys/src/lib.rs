//! # fdcert-linsys
//!
//! The discrete-time state-space algebra every fdcert analysis stands on.
//!
//! | piece | items | seeds |
//! |---|---|---|
//! | LTI systems, named signal groups, interconnection | [`StateSpace`] (`series`, `parallel`, `feedback`, `append`, `select_inputs`) | 000 eq. (11) |
//! | the fault signal after a failure (bias, ramp, samples) | [`FaultSignal`] | 000 eq. (14), 002 Sec. 2 |
//! | LTV systems, simulation, moments | [`LtvSystem`], [`PiecewiseSystem`], [`Dynamics`], [`simulate`], [`propagate_moments`] | 000 eqs. (11)-(13) |
//! | descriptor systems E x⁺ = A x + B u (FDITOOLS, FaultDetectionTools.jl) | [`descriptor_to_state_space`] (E invertible, or singular of index one) | beyond |
//! | minimal realization (unreachable and unobservable states removed) | [`minimal_realization`] | beyond |
//! | continuous → discrete | [`expm`], [`c2d_zoh`], [`van_loan`] | 000 Sec. IV |
//! | Lyapunov | [`dlyap`], [`lyapunov_residual`] | 001 eq. (6), 003 (A-2-45)-(A-2-47) |
//! | Riccati, Kalman | [`kalman_steady_state`], [`kalman_steady_state_with_noise_input`] | 003 Table 5-2, (5-24)-(5-31) |
//! | a weighted window over one output (windowed likelihood-ratio tests) | [`StateSpace::with_output_window`], [`windowed_output_step`] | 000 Sec. V |
//! | parity windows | [`observability`], [`input_toeplitz`], [`noise_toeplitz`], [`augmented_observability`] | 003 (4-4)-(4-7) |
//! | spectra, autocovariances, H2 | [`frequency_response`], [`output_spectrum`], [`autocovariances`], [`autocovariances_from_spectrum`], [`h2_norm`] | 001 (4)-(6), (13)-(14) |
//! | uncertain systems | [`upper_lft`], [`UncertainSystem`] (autocovariances at Δ, exact spectral envelope, boundary operators M⁻/M⁺) | 001 eqs. (3), (28)-(30) |
//!
//! Matrices are `faer::Mat<f64>` (re-exported as [`faer`], so callers use the
//! same version); faer runs sequentially here, so results are bit-identical
//! whatever the thread count.  Bad shapes, NaN entries, unstable matrices for
//! steady-state solves and ill-posed loops are typed [`LinsysError`]s.

mod box_extremes;
mod descriptor;
mod discretize;
mod error;
mod fault_signal;
mod lft;
mod lyapunov;
mod matrix;
mod minimal;
mod output_window;
mod riccati;
mod simulate;
mod spectrum;
mod statespace;
mod uncertain;
mod window;

pub use descriptor::{DESCRIPTOR_RANK_TOL, descriptor_to_state_space};
pub use discretize::{c2d_zoh, expm, van_loan};
pub use error::LinsysError;
pub use faer;
pub use fault_signal::FaultSignal;
pub use lft::upper_lft;
pub use lyapunov::{dlyap, lyapunov_residual};
pub use matrix::{mat_from_rows, require_schur_stable, spectral_radius};
pub use minimal::{MINIMAL_RANK_TOL, minimal_realization};
pub use output_window::windowed_output_step;
pub use riccati::{KalmanSolution, kalman_steady_state, kalman_steady_state_with_noise_input};
pub use simulate::{
    Dynamics, LtvSystem, Moments, PiecewiseSystem, StepMatrices, Trajectory, propagate_moments, simulate,
};
pub use spectrum::{autocovariances, autocovariances_from_spectrum, frequency_response, h2_norm, output_spectrum};
pub use statespace::{SignalGroup, StateSpace, invert_checked};
pub use uncertain::{
    BoundaryOperator, BoundaryPoint, MAX_SPECTRUM_RANGE_CELLS, SPECTRUM_RANGE_GAP, SpectralEnvelope, SpectrumRange,
    UncertainSystem,
};
pub use window::{augmented_observability, input_toeplitz, noise_toeplitz, observability};
