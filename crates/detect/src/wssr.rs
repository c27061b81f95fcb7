//! The WSSR trigger of seed 003 eq. (5-18): s_{k+1} = α s_k + (1 − α) W_k,
//! W_k = v(k)ᵀ C_v⁻¹ v(k) over selected residuals, with α = exp(−Δt/τ).

use crate::error::{DetectError, invalid, require_len, require_positive};
use crate::linalg::{inverse_spd, quadratic};
use fdcert_linsys::faer::{Mat, MatRef};

/// α = exp(−Δt/τ): the age weighting of a first-order low-pass filter with
/// time constant τ sampled every Δt (TAU_WSSR = DEL_T = 0.02 s gives e⁻¹ =
/// 0.368, the ".37" of Sec. 5.1.4; the Euler map 1 − Δt/τ would give 0).
///
/// # Errors
/// Δt or τ not positive.
///
/// [ref: seed003 eq. (5-18)]
pub fn age_weight(dt: f64, tau: f64) -> Result<f64, DetectError> {
    Ok((-require_positive("Δt", dt)? / require_positive("τ (TAU_WSSR)", tau)?).exp())
}

/// One WSSR trigger statistic.
#[derive(Debug, Clone)]
pub struct WssrTrigger {
    residuals: Vec<usize>,
    weight: Mat<f64>,
    alpha: f64,
    threshold: f64,
    state: f64,
}

impl WssrTrigger {
    /// The trigger on residuals `residuals` (indices into the residual
    /// vector) with covariance C_v (WS_COV), weight α ∈ [0, 1), alarm
    /// threshold (THR_WSSR); s starts at 0.
    ///
    /// # Errors
    /// An empty selection, C_v of the wrong size or not positive definite,
    /// α outside [0, 1), a non-positive threshold.
    ///
    /// [ref: seed003 eq. (5-18)]
    pub fn new(
        residuals: Vec<usize>,
        covariance: MatRef<'_, f64>,
        alpha: f64,
        threshold: f64,
    ) -> Result<Self, DetectError> {
        if residuals.is_empty() {
            return Err(DetectError::Dimension { what: "WSSR residual selection", expected: 1, found: 0 });
        }
        require_len("WSSR covariance rows", residuals.len(), covariance.nrows())?;
        if !(0.0..1.0).contains(&alpha) {
            return Err(invalid("WSSR α", alpha, "in [0, 1)"));
        }
        require_positive("WSSR threshold", threshold)?;
        Ok(WssrTrigger { residuals, weight: inverse_spd("WS_COV", covariance)?, alpha, threshold, state: 0.0 })
    }

    /// Feeds v(k) (the whole residual vector): updates s and returns whether
    /// it exceeds the threshold.
    ///
    /// # Errors
    /// A selected index beyond `v`.
    ///
    /// [ref: seed003 eq. (5-18)]
    pub fn step(&mut self, v: &[f64]) -> Result<bool, DetectError> {
        let picked = crate::linalg::pick(v, &self.residuals)?;
        let w = quadratic(&picked, self.weight.as_ref());
        self.state = self.alpha * self.state + (1.0 - self.alpha) * w;
        Ok(self.state > self.threshold)
    }

    /// The statistic s.
    ///
    /// [ref: support]
    pub fn statistic(&self) -> f64 {
        self.state
    }

    /// Resets s to 0.
    ///
    /// [ref: support]
    pub fn reset(&mut self) {
        self.state = 0.0;
    }
}
