//! # fdcert-reliability
//!
//! The failure probability of a redundant architecture whose switching is
//! done by FDI logic: the duplex actuator system of seed 002 (Hu & Seiler,
//! "A probabilistic method for certification of analytically redundant
//! systems").
//!
//! | piece | items | seed 002 |
//! |---|---|---|
//! | failure-time laws over an N-frame window | [`FailureTime`] | eqs. (1), (3) |
//! | FDI metrics: N-step false alarm, missed detection | [`FdiPerformance`], [`threshold_test`] | eqs. (4)-(5), (28)-(31) |
//! | P_S,N exact, regrouped, closed form | [`exact_sum`], [`regrouped`], [`closed_form`] | eqs. (14), (16), (22)-(24) |
//! | the approximation and its validity | [`approximate`] | eqs. (21), (26), (27) |
//! | correlated failures | [`JointFailureTimes`], [`correlated_exact`], [`correlated_regrouped`] | eqs. (A1), (A2) |
//! | benchmarks | [`single_actuator`], [`triplex`] | Sec. 5.1 |
//! | threshold design and ROC curves | [`ThresholdDuplex`] | Secs. 5.2-5.4 |
//! | intermittent actuator faults (bad, dormant, bad again by their own chain) | [`Intermittency`], [`intermittent_duplex`] | Definition 2; Sec. 6 (future work) |
//! | per flight hour over an inspection interval (latent backup failures) | [`Flight`], [`latent_interval`] | beyond the paper: AC 25.1309-1B |
//!
//! Every probability is computed on its small side (log1p/expm1 for the
//! products over N frames, which reach 1e9), so the terms keep their relative
//! accuracy down to 1e-15 and below.
//!
//! ```
//! use fdcert_reliability::{FailureTime, FdiPerformance, threshold_test, exact_sum, regrouped};
//! let n = 360_000; // one hour at 100 Hz
//! let act = FailureTime::from_mtbf(1000.0, 0.01, n).unwrap();
//! let fdi = FdiPerformance::iid(threshold_test(5.03, 3.5).unwrap(), 20, n).unwrap();
//! let terms = exact_sum(&act, &act, &fdi).unwrap();
//! let split = regrouped(&act, &act, &fdi).unwrap();
//! assert!((terms.p_system() / split.p_system() - 1.0).abs() < 1e-12);
//! ```

mod design;
mod duplex;
mod error;
mod failure;
mod fdi;
mod inspection;
mod intermittent;

pub use design::{
    MAX_OPTIMIZED_FAULT, Optimum, RocPoint, ThresholdDuplex, ThresholdEvaluation, ThresholdMinimum, minimize_threshold,
};
pub use duplex::{
    Approximation, ExactTerms, JointFailureTimes, RegroupedTerms, approximate, closed_form, correlated_exact,
    correlated_regrouped, exact_sum, regrouped, single_actuator, triplex,
};
pub use error::ReliabilityError;
pub use failure::FailureTime;
pub use fdi::{FdiPerformance, SingleFrame, threshold_test};
pub use inspection::{Flight, IntervalTerms, MAX_INSPECTION_FLIGHTS, latent_interval};
pub use intermittent::{Intermittency, IntermittentDuplex, intermittent_duplex};
