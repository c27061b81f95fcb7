//! # fdcert-faultchain
//!
//! Exact time-varying performance metrics of a threshold fault detector
//! whose plant is driven by the faults of ℓ independently failing,
//! fail-permanent components (Wheeler, Seiler, Packard, Balas; seed 000).
//!
//! | piece | items | seed 000 |
//! |---|---|---|
//! | failure-time laws (geometric, any pmf) | [`FailureLaw`] | Sec. III-A, IV-B |
//! | detector, fault components, thresholds | [`Detector`], [`combined_system`], [`FaultComponent`], [`FaultSignal`], [`Threshold`] | eqs. (1)-(2), (11), (14) |
//! | metrics P^TN, P^FP, P^FN, P^TP, P^D, P^F, exact or with a rigorous bound | [`analyze`], [`Analysis`], [`StepMetrics`], [`Precision`] | eqs. (3)-(8) |
//! | the joint density's Gaussian mixture | [`mixture`] | eq. (9) |
//! | the algorithms of Table I | [`Algorithm`] | Table I, Sec. III-B, III-C |
//! | conditional moments, fault responses | [`residual_moments`], [`fault_response`] | eqs. (12)-(13), Sec. III-C |
//! | the transition matrix of fail-permanent components | [`fail_permanent_chain`] | Sec. III-A |
//! | a general finite chain (Π, π0), brute force | [`MarkovChain`], [`analyze_chain`] | Sec. II, Table I row 1 |
//! | persistence and up-down counter decisions (exact for residuals white given the mode sequence, rigorous bounds otherwise) | [`DecisionRule`], [`analyze_rule`] | Sec. V (the next step) |
//! | the windowed likelihood-ratio test (exact for any residual: a threshold test on the window mean) | [`DecisionRule::WindowedLikelihoodRatio`], [`WindowedDetector`] | Sec. V (the next step) |
//! | intermittent faults: on/off by their own two-state chain (exact over a window of activity, bounded before it) | [`Activity`], [`analyze_intermittent`] | eqs. (3)-(8); Hu and Seiler Sec. 6 |
//! | a Monte Carlo estimate of the metrics (an independent check where they are not rare) | [`simulate_metrics`], [`Simulation`] | eqs. (3)-(6) |
//! | shards that merge bit-identically | [`Shard`], [`analyze_shard`], [`PartialAnalysis`], [`merge`] | eqs. (5)-(6) |
//!
//! Time is discrete, k = 0, 1, …, the chain starts nominal (θ_0 = 0) and a
//! component's failure time τ is in {1, 2, …} (docs/papers/seed000.md R4).  Memory
//! grows with ℓ·k, not with the k^ℓ failure-time tuples, which are streamed;
//! the sums run in parallel (rayon) in fixed chunks combined in a fixed
//! order, so results are bit-identical whatever the thread count.

mod decision;
mod error;
mod failure;
mod intermittent;
mod metrics;
mod model;
mod oracle;
mod response;
mod shard;
mod simulation;
mod windowed;

pub use decision::{DecisionRule, MAX_RULE_STATES, WHITENESS_TOL, analyze_rule};
pub use error::FaultChainError;
pub use failure::FailureLaw;
pub use intermittent::{MAX_ACTIVITY_WINDOW, MAX_INTERMITTENT_TERMS, analyze_intermittent};
pub use metrics::{
    Algorithm, Analysis, AnalysisOptions, MIN_TOLERANCE, MetricBrackets, Precision, StepMetrics, ThresholdSeries,
    analyze, mixture,
};
pub use model::{Activity, Detector, FaultComponent, FaultSignal, Threshold, combined_system};
pub use oracle::{MarkovChain, analyze_chain, fail_permanent_chain};
pub use response::{fault_response, residual_moments};
pub use shard::{PartialAnalysis, Shard, analyze_shard, merge};
pub use simulation::{
    RunProgress, SIMULATION_BATCH, SimulatedProbability, SimulatedStep, Simulation, simulate_metrics,
    simulate_metrics_observed,
};
pub use windowed::{MAX_LR_WINDOW, WindowedDetector, WindowedSystem};
