//! # fdcert
//!
//! Certify model-based fault detection and isolation: exact or rigorously
//! bounded probabilities of false alarm, detection and system failure, from
//! Rust, from spec files and from the `fdcert` command-line tool.
//!
//! | module | what |
//! |---|---|
//! | [`gauss`] | tail-accurate Gaussian probabilities, Sidak bounds (re-export of fdcert-gauss) |
//! | [`linsys`] | discrete state-space algebra: Lyapunov, Kalman, spectra, LFT (re-export of fdcert-linsys) |
//! | [`detect`] | decision logic, SIMULATE, Monte Carlo with confidence intervals, seed 003 (re-export of fdcert-detect) |
//! | [`parity`] | robust parity relations, distances, DESIGN and PARCEV, seed 003 (re-export of fdcert-parity) |
//! | [`reliability`] | duplex failure probability per hour, seed 002 (re-export of fdcert-reliability) |
//! | [`certify`] | the whole chain for a user's residual: false alarm, missed detection, P_S,N, verdict (re-export of fdcert-certify); [`worst_case`] is its worst-case false alarm module |
//! | [`examples`] | the seeds' example systems: [`examples::duplex`] |
//! | [`figure`] | SVG/PNG figures with a bundled font, CSV tables |
//! | [`plots`] | the figures of analysis results |
//! | [`papers`] | the papers implemented, their ids and citations |
//! | [`cli`] | the `fdcert` command line |
//!
//! ```
//! let system = fdcert::examples::duplex::PAPER.system().unwrap();
//! let best = system.optimize(3.5).unwrap();
//! assert!((best.at.h_over_sigma - 5.0).abs() < 0.1); // seed 002 Sec. 5.4: H* ≈ 5.0
//! ```

pub mod cli;
pub mod examples;
pub mod figure;
pub mod papers;
pub mod plots;
pub mod spec;

pub use fdcert_certify as certify;
pub use fdcert_certify::worst_case;
pub use fdcert_detect as detect;
pub use fdcert_faultchain as faultchain;
pub use fdcert_gauss as gauss;
pub use fdcert_linsys as linsys;
pub use fdcert_parity as parity;
pub use fdcert_reliability as reliability;
