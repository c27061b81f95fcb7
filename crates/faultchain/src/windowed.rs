//! The windowed likelihood-ratio test, one of the decision functions beyond a
//! single threshold that Wheeler et al. name as the next step (Sec. V).
//!
//! # The test
//! For a constant shift b of unknown size in the last L residuals, white with
//! equal variance σ², the generalised log-likelihood ratio of the window is
//! 2 ln Λ_k = L b̂_k² / σ² with b̂_k = (1/L) Σ_{i<L} r_{k−i}, the window mean
//! (the maximum-likelihood estimate of b).  The test 2 ln Λ_k > h is therefore
//! |b̂_k| > ε_k with ε_k = σ √(h / L): a threshold test on the window mean, with
//! its threshold in the residual's units.  Steps before 0 count as r = 0, so
//! the first L − 1 means are shrunk toward 0.
//!
//! # Exact for any residual
//! b̂_k is linear in the residual, so given the failure times it is Gaussian
//! whether or not the residual is white; it is the output of the detector
//! followed by a delay line ([`fdcert_linsys::windowed_output_step`]).  Every
//! metric of eqs. (3)-(8) is the threshold analysis of [`crate::analyze`] on
//! that detector — exact, bounded, sharded, by superposition or by shifting —
//! with its accuracy.

use crate::error::FaultChainError;
use crate::model::Detector;
use crate::response::is_time_invariant;
use fdcert_linsys::faer::Mat;
use fdcert_linsys::{Dynamics, LinsysError, LtvSystem, StepMatrices, windowed_output_step};
use std::ops::Range;

/// The longest window: the delay line adds L − 1 states to the detector.
pub const MAX_LR_WINDOW: usize = 1000;

/// A detector whose residual is the window mean b̂_k of another's (module docs).
pub struct WindowedDetector {
    system: WindowedSystem,
    known: Range<usize>,
    noise: Range<usize>,
    fault: Range<usize>,
    x0: Vec<f64>,
    known_input: Mat<f64>,
}

/// The detector's system with the delay line: one step when the detector is
/// time-invariant over the horizon, one per step otherwise.
pub struct WindowedSystem(Steps);

enum Steps {
    /// The same (A, B, C, D) at every step.
    TimeInvariant(LtiStep),
    /// (A_k, B_k, C_k, D_k) for k = 0..=horizon.
    TimeVarying(LtvSystem),
}

/// One step's matrices, used at every step.
struct LtiStep([Mat<f64>; 4]);

impl Dynamics for LtiStep {
    fn n_states(&self) -> usize {
        self.0[0].nrows()
    }
    fn n_inputs(&self) -> usize {
        self.0[1].ncols()
    }
    fn n_outputs(&self) -> usize {
        self.0[2].nrows()
    }
    fn step(&self, _k: usize) -> Result<StepMatrices<'_>, LinsysError> {
        let [a, b, c, d] = &self.0;
        Ok(StepMatrices { a: a.as_ref(), b: b.as_ref(), c: c.as_ref(), d: d.as_ref() })
    }
}

impl WindowedSystem {
    fn inner(&self) -> &dyn Dynamics {
        match &self.0 {
            Steps::TimeInvariant(s) => s,
            Steps::TimeVarying(s) => s,
        }
    }
}

impl Dynamics for WindowedSystem {
    fn n_states(&self) -> usize {
        self.inner().n_states()
    }
    fn n_inputs(&self) -> usize {
        self.inner().n_inputs()
    }
    fn n_outputs(&self) -> usize {
        self.inner().n_outputs()
    }
    fn step(&self, k: usize) -> Result<StepMatrices<'_>, LinsysError> {
        self.inner().step(k)
    }
}

impl WindowedDetector {
    /// The window mean over `window` steps of `det`'s residual, over `det`'s horizon.
    ///
    /// # Errors
    /// `decision.window` of 0 or above [`MAX_LR_WINDOW`]; a residual that is
    /// not scalar; the system's errors over the horizon.
    ///
    /// [ref: beyond]
    pub fn new<D: Dynamics>(det: &Detector<'_, D>, window: usize) -> Result<Self, FaultChainError> {
        if window == 0 || window > MAX_LR_WINDOW {
            return Err(FaultChainError::InvalidParameter {
                name: "decision.window",
                value: window as f64,
                expected: "between 1 and 1000 steps",
            });
        }
        if det.system.n_outputs() != 1 {
            return Err(FaultChainError::Dimension {
                what: "residual outputs",
                expected: 1,
                found: det.system.n_outputs(),
            });
        }
        let horizon = det.horizon();
        let time_invariant = is_time_invariant(det.system, horizon)?;
        let weights = vec![1.0 / window as f64; window];
        let windowed = |k: usize| -> Result<[Mat<f64>; 4], FaultChainError> {
            Ok(windowed_output_step(det.system.step(k)?, 0, &weights)?)
        };
        let system = if time_invariant {
            WindowedSystem(Steps::TimeInvariant(LtiStep(windowed(0)?)))
        } else {
            WindowedSystem(Steps::TimeVarying(LtvSystem::new((0..=horizon).map(windowed).collect::<Result<_, _>>()?)?))
        };
        let mut x0 = det.x0.clone();
        x0.resize(det.system.n_states() + window - 1, 0.0);
        Ok(WindowedDetector {
            system,
            known: det.known.clone(),
            noise: det.noise.clone(),
            fault: det.fault.clone(),
            x0,
            known_input: det.known_input.clone(),
        })
    }

    /// The detector to analyse: inputs as before, residual b̂_k.
    ///
    /// [ref: beyond]
    pub fn detector(&self) -> Detector<'_, WindowedSystem> {
        Detector {
            system: &self.system,
            known: self.known.clone(),
            noise: self.noise.clone(),
            fault: self.fault.clone(),
            x0: self.x0.clone(),
            known_input: self.known_input.clone(),
        }
    }
}
