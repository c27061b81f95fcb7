//! # fdcert-detect
//!
//! Decision logic over residual streams, robust accommodation, the SIMULATE
//! program of seed 003, and Monte Carlo estimators with confidence intervals.
//!
//! | piece | items | seed |
//! |---|---|---|
//! | threshold, up-down counter (with its exact Markov-chain false alarm) | [`Threshold`], [`UpDownCounter`] | 000 eq. (14), Sec. V |
//! | WSSR trigger, α from τ and Δt | [`WssrTrigger`], [`age_weight`] | 003 eq. (5-18) |
//! | SPRT, Wald thresholds and average sample numbers | [`Sprt`], [`wald_thresholds`] | 003 eq. (5-19) |
//! | windowed ML/LLR statistic | [`WindowedLlr`], [`window_covariance`] | 003 eqs. (5-1)-(5-11) |
//! | two-level trigger → verify/isolate logic | [`TwoLevel`], [`PairTest`], [`FdiEvent`] | 003 Sec. 5.1.3, Fig. 5-2 |
//! | accommodation: estimator per sensor, the bank | [`SensorEstimator`], [`AccommodationBank`] | 003 eqs. (B-3)-(B-6), (B-9) |
//! | the FDI loop of SIMULATE, accommodation switched by isolation | [`run_fdi`], [`FdiRun`] | 003 Sec. 5.1.3, App. B |
//! | simulation (SIMULATE) | [`simulate`], [`Simulation`], [`InputModel`], [`BiasFailure`], [`Trace`] | 003 eqs. (C-23)-(C-26) |
//! | Monte Carlo with Wilson / Clopper–Pearson intervals | [`estimate_probability`], [`Proportion`], [`sample_mean`], [`trial_rng`] | all |
//!
//! Every random draw comes from a seeded ChaCha20 stream, so runs are
//! bit-identical; bad parameters are typed [`DetectError`]s naming the parameter.
//!
//! ```
//! use fdcert_detect::{Sprt, SprtOutcome, estimate_probability, wald_thresholds};
//! use fdcert_linsys::faer::mat;
//! use rand_distr::{Distribution, StandardNormal};
//! // An SPRT of mean 1 against mean 0 in unit white noise, α = β = 1e-4 (t± = ±9.21, seed 003 Sec. 5.1.4),
//! // and its error rate under "mean 0" by Monte Carlo with a 99.9 % Wilson interval.
//! let t = wald_thresholds(1e-4, 1e-4).unwrap();
//! let sprt = Sprt::new(vec![0], &[1.0], &[0.0], mat![[1.0]].as_ref(), t).unwrap();
//! let wrong = estimate_probability(2_000, 7, |rng| {
//!     let mut s = sprt.clone();
//!     loop {
//!         let z: f64 = StandardNormal.sample(rng);
//!         match s.step(&[z]).unwrap() {
//!             SprtOutcome::Continue => continue,
//!             outcome => return outcome == SprtOutcome::AcceptFirst,
//!         }
//!     }
//! });
//! let (_, upper) = wrong.wilson(0.999).unwrap();
//! assert!(upper < 0.01);
//! ```

mod accommodation;
mod error;
mod fdi_run;
mod linalg;
mod llr;
mod monte_carlo;
mod simulate;
mod sprt;
mod threshold;
mod two_level;
mod wssr;

pub use accommodation::{AccommodationBank, SensorEstimator};
pub use error::DetectError;
pub use fdi_run::{FdiRun, run_fdi};
pub use llr::{WindowedLlr, window_covariance};
pub use monte_carlo::{Proportion, SampleMean, estimate_probability, sample_mean, trial_rng};
pub use simulate::{BiasFailure, InputModel, Simulation, Trace, simulate};
pub use sprt::{Sprt, SprtOutcome, wald_thresholds};
pub use threshold::{Threshold, UpDownCounter};
pub use two_level::{FdiEvent, Hypothesis, PairTest, SensorChecks, TwoLevel};
pub use wssr::{WssrTrigger, age_weight};
