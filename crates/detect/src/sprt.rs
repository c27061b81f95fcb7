//! Wald's sequential probability ratio test between two Gaussian mean
//! signatures in white noise (seed 003 eq. (5-19)):
//! s_k = s_{k−1} + (v̄_i − v̄_j)ᵀ C⁻¹ v(k) − ½(v̄_iᵀ C⁻¹ v̄_i − v̄_jᵀ C⁻¹ v̄_j),
//! deciding i when s > t⁺, j when s < t⁻.

use crate::error::{DetectError, invalid, require_len};
use crate::linalg::{inverse_spd, pick, quadratic};
use fdcert_linsys::faer::MatRef;

/// What an SPRT says after a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SprtOutcome {
    /// t⁻ <= s <= t⁺: keep sampling.
    Continue,
    /// s > t⁺: hypothesis i (the first signature).
    AcceptFirst,
    /// s < t⁻: hypothesis j (the second signature).
    AcceptSecond,
}

/// Wald's thresholds for error probabilities α (choosing i under j) and β
/// (choosing j under i): t⁺ = ln((1 − β)/α), t⁻ = ln(β/(1 − α)).  α = β =
/// 1.0e-4 gives ±9.21, the ±9.2 of Sec. 5.1.4.
///
/// # Errors
/// α or β outside (0, 1), or α + β >= 1.
///
/// [ref: seed003 eq. (5-19)]
pub fn wald_thresholds(alpha: f64, beta: f64) -> Result<(f64, f64), DetectError> {
    for (name, x) in [("SPRT α", alpha), ("SPRT β", beta)] {
        if !(x > 0.0 && x < 1.0) {
            return Err(invalid(name, x, "in (0, 1)"));
        }
    }
    if alpha + beta >= 1.0 {
        return Err(invalid("SPRT α + β", alpha + beta, "below 1"));
    }
    // As differences of logarithms: (1 − β)/α overflows for subnormal α.
    Ok(((-beta).ln_1p() - alpha.ln(), beta.ln() - (-alpha).ln_1p()))
}

/// One SPRT on selected residuals.
#[derive(Debug, Clone)]
pub struct Sprt {
    residuals: Vec<usize>,
    gain: Vec<f64>,
    offset: f64,
    upper: f64,
    lower: f64,
    state: f64,
    /// d² = (v̄_i − v̄_j)ᵀ C⁻¹ (v̄_i − v̄_j): each step adds ±½ d² on average.
    separation: f64,
}

impl Sprt {
    /// The test of signature `first` (SP_SIG1) against `second` (SP_SIG2) on
    /// residuals `residuals` with covariance C (SP_COV) and thresholds
    /// t⁻ < 0 < t⁺.
    ///
    /// # Errors
    /// Sizes that disagree, C not positive definite, t⁻ >= 0 or t⁺ <= 0.
    ///
    /// [ref: seed003 eq. (5-19)]
    pub fn new(
        residuals: Vec<usize>,
        first: &[f64],
        second: &[f64],
        covariance: MatRef<'_, f64>,
        (upper, lower): (f64, f64),
    ) -> Result<Self, DetectError> {
        let t = residuals.len();
        require_len("SPRT first signature", t, first.len())?;
        require_len("SPRT second signature", t, second.len())?;
        require_len("SPRT covariance rows", t, covariance.nrows())?;
        if !(upper > 0.0 && lower < 0.0) {
            return Err(invalid("SPRT thresholds t⁺", upper, "t⁺ > 0 > t⁻"));
        }
        let w = inverse_spd("SP_COV", covariance)?;
        let delta: Vec<f64> = first.iter().zip(second).map(|(a, b)| a - b).collect();
        let gain: Vec<f64> = (0..t).map(|i| (0..t).map(|j| w[(i, j)] * delta[j]).sum()).collect();
        let offset = 0.5 * (quadratic(first, w.as_ref()) - quadratic(second, w.as_ref()));
        Ok(Sprt { residuals, gain, offset, upper, lower, state: 0.0, separation: quadratic(&delta, w.as_ref()) })
    }

    /// Feeds v(k); returns the outcome after the update.
    ///
    /// # Errors
    /// A selected index beyond `v`.
    ///
    /// [ref: seed003 eq. (5-19)]
    pub fn step(&mut self, v: &[f64]) -> Result<SprtOutcome, DetectError> {
        let x = pick(v, &self.residuals)?;
        self.state += self.gain.iter().zip(&x).map(|(g, v)| g * v).sum::<f64>() - self.offset;
        Ok(if self.state > self.upper {
            SprtOutcome::AcceptFirst
        } else if self.state < self.lower {
            SprtOutcome::AcceptSecond
        } else {
            SprtOutcome::Continue
        })
    }

    /// The statistic s.
    ///
    /// [ref: support]
    pub fn statistic(&self) -> f64 {
        self.state
    }

    /// Restarts at s = 0.
    ///
    /// [ref: support]
    pub fn reset(&mut self) {
        self.state = 0.0;
    }

    /// Wald's approximations of the average sample number under each
    /// hypothesis, ignoring overshoot: E[n | i] ≈ [(1 − β) t⁺ + β t⁻]/(½ d²),
    /// E[n | j] ≈ [α t⁺ + (1 − α) t⁻]/(−½ d²), with α, β the error
    /// probabilities implied by the thresholds (α ≈ e^{−t⁺}·(1 − β), …).
    ///
    /// [ref: beyond]
    pub fn wald_average_sample_numbers(&self, alpha: f64, beta: f64) -> (f64, f64) {
        let drift = 0.5 * self.separation;
        (
            ((1.0 - beta) * self.upper + beta * self.lower) / drift,
            (alpha * self.upper + (1.0 - alpha) * self.lower) / -drift,
        )
    }
}
