//! Bounds on the probability of error of the optimal (MAP) test between two
//! hypotheses in terms of their distances (seed 003 Appendix,
//! eqs. (A-3-27)-(A-3-32), (A-3-47); programs PARCEV and KFRES, eqs.
//! (C-15b)-(C-15d)).

use crate::error::{ParityError, invalid};

/// Lower and upper bounds on the MAP error probability P_e.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorBounds {
    /// A lower bound.
    pub lower: f64,
    /// An upper bound.
    pub upper: f64,
}

fn check_prior(prior: f64) -> Result<(f64, f64), ParityError> {
    if !(prior > 0.0 && prior < 1.0) {
        return Err(invalid("prior probability", prior, "in (0, 1)"));
    }
    Ok((prior, 1.0 - prior))
}

/// Kailath's bounds from the Bhattacharyya coefficient ρ = e^{−B} (eq.
/// (A-3-28)): ½ − ½√(1 − 4 δ_N δ_F ρ²) <= P_e <= √(δ_N δ_F) ρ, with prior δ_F
/// of the failure.  For δ_F = ½ these are PARCEV's LB = ½(1 − √(1 − ρ²)) and
/// UB = ρ/2 (eqs. (C-15c)-(C-15d)).  The lower bound is evaluated as
/// 2δ_Nδ_Fρ² / (1 + √(1 − 4δ_Nδ_Fρ²)), without cancellation, so it keeps
/// full relative accuracy for tiny ρ.
///
/// # Errors
/// B < 0 or NaN, or a prior outside (0, 1).
///
/// [ref: seed003 eqs. (A-3-27)-(A-3-32); seed003 eq. (C-15b)]
pub fn bhattacharyya_bounds(b: f64, prior_failure: f64) -> Result<ErrorBounds, ParityError> {
    if b.is_nan() || b < 0.0 {
        return Err(invalid("Bhattacharyya distance", b, ">= 0"));
    }
    let (df, dn) = check_prior(prior_failure)?;
    let rho = (-b).exp();
    let x = 4.0 * dn * df * rho * rho;
    Ok(ErrorBounds { lower: 0.5 * x / (1.0 + (1.0 - x).sqrt()), upper: (dn * df).sqrt() * rho })
}

/// A lower bound from the J-divergence: P_e >= δ_N δ_F e^{−J/2}.  It follows
/// from ρ >= e^{−J/4} (Jensen) and eq. (A-3-28).  It replaces the printed
/// ½ min(δ_N, δ_F) e^{−J/8} of eq. (A-3-29), which is false (two unit-variance
/// Gaussians at distance 4, J = 16: P_e = 0.0228 < 0.0338; docs/papers/seed003.md R4).
///
/// # Errors
/// J < 0 or NaN, or a prior outside (0, 1).
///
/// [ref: seed003 eq. (A-3-29)]
pub fn j_divergence_lower_bound(j: f64, prior_failure: f64) -> Result<f64, ParityError> {
    if j.is_nan() || j < 0.0 {
        return Err(invalid("J-divergence", j, ">= 0"));
    }
    let (df, dn) = check_prior(prior_failure)?;
    Ok(dn * df * (-0.5 * j).exp())
}

/// The number of independent samples after which the upper bound of eq.
/// (A-3-28) guarantees P_e <= `target`, for a per-sample Bhattacharyya
/// distance B̄ (eq. (A-3-47)): k = ⌈ln(√(δ_Nδ_F)/target) / B̄⌉.  Being built on
/// an upper bound, this many samples suffice; fewer may too.
///
/// # Errors
/// B̄ <= 0, a target outside (0, 1), or a prior outside (0, 1).
///
/// [ref: seed003 eq. (A-3-47)]
pub fn sufficient_samples(b_per_sample: f64, target: f64, prior_failure: f64) -> Result<u64, ParityError> {
    if !(b_per_sample > 0.0 && b_per_sample.is_finite()) {
        return Err(invalid("per-sample Bhattacharyya distance", b_per_sample, "positive and finite"));
    }
    if !(target > 0.0 && target < 1.0) {
        return Err(invalid("target error probability", target, "in (0, 1)"));
    }
    let (df, dn) = check_prior(prior_failure)?;
    let k = ((dn * df).sqrt() / target).ln() / b_per_sample;
    Ok(k.max(0.0).ceil() as u64)
}
