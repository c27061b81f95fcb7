//! # fdcert-parity
//!
//! Robust parity relations and statistical distance metrics for sensor fault
//! detection and isolation under model uncertainty (Weiss, Pattipati,
//! Willsky, Eterno, Crawford, NASA CR-174797, 1985; seed 003 Sec. 4, Sec.
//! 5.1, Appendices A and C).
//!
//! | piece | items | seed 003 |
//! |---|---|---|
//! | model ensembles, Gaussian perturbation | [`Ensemble`], [`Perturbation`] | eqs. (4-1)-(4-2), (C-2) |
//! | parity windows, bias directions | [`Window`] | eqs. (4-3)-(4-7), (C-9), (C-14a) |
//! | stationary window statistics, the ACF | [`Noise`], [`signal_lag_covariances`], [`window_lag_covariance`], [`acf`] | eqs. (C-5)-(C-8), (A-2-45)-(A-2-47) |
//! | exact parity space, robust redundancy, J*(p, t) | [`parity_space`], [`gram`], [`expected_gram`] (exact, any p), [`expected_gram_order0`], [`estimate_gram`], [`robust_residual`], [`robust_redundancy_function`] | Table 4-2, eqs. (4-8)-(4-9), (C-4), (A-2-56) |
//! | robust detection, S/N | [`robust_detection`], [`signal_to_noise`] | eqs. (4-10)-(4-12), (C-10)-(C-11) |
//! | minimum-entropy parity | [`minimum_entropy_parity`], [`average_entropy`] | eqs. (A-2-31)-(A-2-35), (A-2-57)-(A-2-59) |
//! | distances between Gaussians | [`Gaussian`], [`i_divergence`], [`j_divergence`], [`bhattacharyya`], [`mahalanobis`] | eqs. (4-17)-(4-21), (A-3-16)-(A-3-22), (C-15a) |
//! | maximal-separation parity | [`mean_separation`], [`covariance_separation`] | eqs. (4-21)-(4-22), Theorems 3.1-3.2 |
//! | the criterion in the frequency domain (a second route to wᵀ ACF w) | [`spectral_residual_variance`] | eqs. (A-2-72)-(A-2-76) |
//! | the frequency-sampled design, frequency-weighted outputs | [`frequency_sampled_checks`], [`OutputWeighting`], [`weighted_acf`] | eqs. (A-2-77)-(A-2-80) |
//! | general failure modes (mean and covariance change) | [`general_separation`], [`Criterion`], [`GeneralChoice`] | eqs. (A-3-102)-(A-3-108) |
//! | error-probability bounds | [`bhattacharyya_bounds`], [`j_divergence_lower_bound`], [`sufficient_samples`] | eqs. (A-3-27)-(A-3-32), (A-3-47), (C-15b)-(C-15d) |
//! | the windowed statistic λ_i, B₁₀(q) | [`windowed_statistics`] | eqs. (5-13)-(5-17) |
//! | programs DESIGN and PARCEV | [`design`], [`evaluate`], [`residual_lag_covariances`] | Appendix C.1-C.2 |
//! | Kalman-filter residuals under mismatch, bias, base-point error (KFRES) | [`KalmanFilter`], [`residual_statistics`], [`ensemble_residuals`], [`kalman_separability`], [`BasePointError`] | eqs. (5-20)-(5-35), (C-16)-(C-22) |
//! | WSSR moments (corrected), and the failures' distinguishability in the WSSR statistic | [`wssr_moments`], [`wssr_separability`] | eqs. (5-36)-(5-38), Theorem 3.3, Sec. 5.2.4 |
//! | robust ARMA (MISO) and AR models | [`miso_arma`], [`robust_ar_predictor`] | Table 5-8, eqs. (B-9)-(B-18) |
//!
//! Where the printed mathematics is wrong the functions implement the
//! correct form and say so in their docs (the Bhattacharyya square-root form,
//! the eigenvalue choice of eq. (4-22), the lower bound of eq. (A-3-29), the
//! successive substitution of eq. (A-2-35), the (q + 1)² of eq. (5-17)).
//! Random ensembles are drawn from a seeded ChaCha20 stream: the same seed
//! gives the same models on every machine.
//!
//! ```
//! use fdcert_parity::{Ensemble, GramMethod, Noise, Window, gram, robust_detection};
//! use fdcert_linsys::{StateSpace, faer::mat};
//! // Two sensors of one state, y = [x; 1.2 x]: the p = 0 detection check for sensor 1.
//! let sys = StateSpace::new(mat![[0.5]].as_ref(), mat![[0.0]].as_ref(), mat![[1.0], [1.2]].as_ref(),
//!                           mat![[0.0], [0.0]].as_ref(), 1.0).unwrap();
//! let ensemble = Ensemble::uniform(vec![sys]).unwrap();
//! let c0 = gram(&ensemble, 0, GramMethod::NullSpace, &Noise::diagonal(&[0.0], &[0.0, 0.0]).unwrap()).unwrap();
//! let check = robust_detection(c0.as_ref(), &Window::new(0, 2, 1), 0).unwrap();
//! assert!(check.coefficients[0] > 0.0 && check.metric > 0.0);
//! ```

mod arma;
mod bounds;
mod design;
mod distance;
mod ensemble;
mod entropy;
mod error;
mod evaluate;
mod frequency_design;
mod gram_expectation;
mod kalman;
mod linalg;
mod redundancy;
mod separation;
mod spectral;
mod statistics;
mod weighting;
mod window;
mod windowed;
mod wssr;

pub use arma::{ArPredictor, ArmaModel, miso_arma, robust_ar_predictor};
pub use bounds::{ErrorBounds, bhattacharyya_bounds, j_divergence_lower_bound, sufficient_samples};
pub use design::{CheckMethod, Design, DesignOptions, DesignedCheck, MAX_ORDER, OrderSummary, design};
pub use distance::{Gaussian, bhattacharyya, i_divergence, j_divergence, mahalanobis};
pub use ensemble::{Ensemble, MAX_ENSEMBLE, Perturbation};
pub use entropy::{EntropyOptions, MinimumEntropy, average_entropy, minimum_entropy_parity};
pub use error::ParityError;
pub use evaluate::{Hypothesis, SeparabilityTable, evaluate, residual_lag_covariances};
pub use frequency_design::frequency_sampled_checks;
pub use gram_expectation::{MAX_GRAM_TERMS, expected_gram};
pub use kalman::{
    BasePointEquations, BasePointError, KalmanFilter, MAX_WSSR_WINDOW, ModelProgress, ResidualStatistics,
    ensemble_residuals, ensemble_residuals_observed, kalman_separability, kalman_separability_observed,
    residual_statistics, wssr_separability,
};
pub use redundancy::{
    GramEstimate, GramMethod, ParityCheck, augmented_window_matrix, estimate_gram, expected_gram_order0, gram,
    gram_eigenvalues, model_grams, parity_matrix, parity_space, robust_detection, robust_redundancy_function,
    robust_residual, signal_to_noise,
};
pub use separation::{
    CovarianceSeparation, Criterion, Divergence, GeneralChoice, GeneralSeparation, MeanSeparation,
    covariance_separation, general_separation, mean_separation,
};
pub use spectral::{MAX_SPECTRAL_POINTS, spectral_residual_variance};
pub use statistics::{Noise, acf, ensemble_window_lag_covariance, signal_lag_covariances, window_lag_covariance};
pub use weighting::{OutputWeighting, weighted_acf};
pub use window::Window;
pub use windowed::{WindowedStatistic, windowed_statistics};
pub use wssr::{WssrMoments, wssr_moments};
