//! # fdcert-certify
//!
//! The whole chain for a user's system, from a residual generator and a
//! decision rule to the failure probability per flight hour of the redundant
//! architecture the FDI logic switches, with every number labelled
//! [`Kind::Exact`], [`Kind::UpperBound`] or [`Kind::Estimate`].
//!
//! | step | items | source |
//! |---|---|---|
//! | the residual: noise statistics, fault response, its class | [`Residual`], [`ResidualModel`] | Hu & Seiler 2015 eq. (28) generalised; Wheeler et al. 2011 (fault responses) |
//! | N-step false alarm, worst case over Δ | [`worst_case`], [`FdiMetrics`] | Hu & Seiler (worst-case false alarm) eqs. (17)-(20), Sec. IV |
//! | missed detection after each failure frame | [`FdiMetrics`], [`halfspace_miss_bound`] | Hu & Seiler 2015 Sec. 2.2 item 3, Sec. 4.2 |
//! | P_S,N of the duplex architecture | [`Certification`] | Hu & Seiler 2015 eqs. (14), (16) |
//! | the windowed likelihood-ratio test (a threshold test on the window mean) | [`ResidualModel::with_window_mean`] | Wheeler et al. 2011 Sec. V (the next step) |
//! | the m-consecutive persistence rule (exact for independent frames, bounds otherwise) | [`Problem::with_persistence`] | Wheeler et al. 2011 Sec. V (the next step) |
//! | threshold design | [`Problem::optimize`] | Hu & Seiler 2015 Sec. 5.3 |
//! | requirement verdict | [`Verdict`] | |
//! | the window as an Open-PSA MEF fault tree (the FDI metrics as basic events) | [`open_psa`] | Hu & Seiler 2015 eq. (16), (A2) |
//! | rare-event validation | [`validate`] | Hu & Seiler 2015 Sec. 4.2 (importance sampling) |
//! | the spec file | [`spec::CertifySpec`] | |
//!
//! docs/certify.md derives every bound used and states where each method is exact.

mod error;
mod metrics;
mod miss_bound;
mod open_psa;
mod persistence;
mod problem;
mod residual;
mod robust_miss;
pub mod spec;
mod validation;
mod verdict;
pub mod worst_case;

pub use error::CertifyError;
/// The fault signal after the failure (one definition, in fdcert-linsys, shared with the fault chains).
pub use fdcert_linsys::FaultSignal;
pub use metrics::{FdiMetrics, Kind, LowerPoint, Metric, Missed};
pub use miss_bound::{MissBound, MissLowerBound, halfspace_miss_bound, minimax_miss_bound, tilted_miss_lower_bound};
pub use open_psa::open_psa;
pub use persistence::MAX_PERSISTENCE;
pub use problem::{Actuator, Certification, Design, Duplex, MAX_TABLE_FRAMES, Problem, Timing};
pub use residual::{
    MAX_TAIL_LAGS, MAX_WINDOW_MEAN, Residual, ResidualClass, ResidualModel, TAIL_TARGET, autocovariances_with_tail,
};
pub use validation::{
    BATCH, BatchProgress, BatchRun, BatchSums, Estimate, MAX_WINDOW, Unclamped, Validation, ValidationOptions,
    ValidationPart, estimate_false_alarm, merge_validation, validate, validate_observed, validate_shard,
    validation_work, window_of,
};
pub use verdict::Verdict;
