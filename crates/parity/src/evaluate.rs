//! Program PARCEV (seed 003 Appendix C.2, eqs. (C-12)-(C-15)): how well a set
//! of parity checks separates no failure and a ± bias of each sensor, as
//! pairwise Bhattacharyya distances, correlations and error-probability bounds.

use crate::bounds::bhattacharyya_bounds;
use crate::distance::{Gaussian, bhattacharyya};
use crate::ensemble::Ensemble;
use crate::error::{ParityError, invalid, require_len};
use crate::redundancy::{ParityCheck, parity_matrix};
use crate::statistics::{Noise, ensemble_window_lag_covariance};
use fdcert_linsys::faer::Mat;

/// E_ℓ[v(k+i) v(k)ᵀ] of the residual vector v = W Z(k) of `checks`, for
/// i = 0..=max_lag, averaged over the ensemble (eqs. (5-9)-(5-11), (C-13)).
///
/// # Errors
/// No checks, an unstable model (named), or Q/R of the wrong size.
///
/// [ref: seed003 eqs. (5-9)-(5-11); seed003 eq. (C-13)]
pub fn residual_lag_covariances(
    checks: &[ParityCheck],
    ensemble: &Ensemble,
    noise: &Noise,
    max_lag: usize,
) -> Result<Vec<Mat<f64>>, ParityError> {
    let (window, w) = parity_matrix(checks)?;
    (0..=max_lag)
        .map(|lag| {
            let z = ensemble_window_lag_covariance(ensemble, noise, &window, lag)?;
            Ok(&w * &z * w.transpose())
        })
        .collect()
}

/// A failure hypothesis of PARCEV: `0` no failure, `+j` / `−j` a positive /
/// negative bias of the design size on sensor j (1-based, eq. (C-14b)-(C-14d)).
pub type Hypothesis = i32;

/// The pairwise separability of the 2·NO + 1 hypotheses.
#[derive(Debug, Clone)]
pub struct SeparabilityTable {
    /// Hypotheses in order −NO, …, −1, 0, 1, …, NO.
    pub hypotheses: Vec<Hypothesis>,
    /// The residual's Gaussian under each hypothesis (PARCEV: mean BFM_j c_j,
    /// eq. (C-14b), and the common covariance W · ACF · Wᵀ, eq. (C-13)).
    pub densities: Vec<Gaussian>,
    /// B_ij (eq. (C-15a)).
    pub distance: Mat<f64>,
    /// ρ_ij = e^{−B_ij} (eq. (C-15b)).
    pub correlation: Mat<f64>,
    /// ½(1 − √(1 − ρ²)) (eq. (C-15c)).
    pub lower_bound: Mat<f64>,
    /// ρ/2 (eq. (C-15d)).
    pub upper_bound: Mat<f64>,
}

impl SeparabilityTable {
    /// Row/column index of a hypothesis.
    ///
    /// [ref: support]
    pub fn index(&self, h: Hypothesis) -> Option<usize> {
        self.hypotheses.iter().position(|&x| x == h)
    }
}

/// PARCEV: see [`SeparabilityTable`].  `bias_sizes` are the design bias
/// magnitudes BFM_j of the sensors (scaled units).
///
/// # Errors
/// No checks, a bias size per sensor missing or non-finite, an unstable
/// model, or a singular C_v (dependent checks).
///
/// [ref: seed003 Appendix C.2]
pub fn evaluate(
    checks: &[ParityCheck],
    ensemble: &Ensemble,
    noise: &Noise,
    bias_sizes: &[f64],
) -> Result<SeparabilityTable, ParityError> {
    let (_, _, no) = ensemble.dims();
    require_len("bias failure magnitudes (one per sensor)", no, bias_sizes.len())?;
    if let Some(&b) = bias_sizes.iter().find(|b| !b.is_finite()) {
        return Err(invalid("bias failure magnitude", b, "finite"));
    }
    let covariance = residual_lag_covariances(checks, ensemble, noise, 0)?.remove(0);
    let sensitivities: Vec<Vec<f64>> = checks.iter().map(ParityCheck::bias_sensitivities).collect::<Result<_, _>>()?;
    let no_i = no as i32;
    let hypotheses: Vec<Hypothesis> = (-no_i..=no_i).collect();
    let means: Vec<Vec<f64>> = hypotheses
        .iter()
        .map(|&h| {
            let j = h.unsigned_abs() as usize;
            let size = if h == 0 { 0.0 } else { f64::from(h.signum()) * bias_sizes[j - 1] };
            sensitivities.iter().map(|c| if h == 0 { 0.0 } else { size * c[j - 1] }).collect()
        })
        .collect();
    let densities: Vec<Gaussian> =
        means.into_iter().map(|m| Gaussian::new(m, covariance.as_ref())).collect::<Result<_, _>>().map_err(
            |e| match e {
                ParityError::NotPositiveDefinite { detail, .. } => {
                    ParityError::NotPositiveDefinite { what: "C_v = W ACF Wᵀ", detail }
                }
                other => other,
            },
        )?;
    pairwise_table(hypotheses, densities)
}

/// B_ij, ρ_ij and the bounds of eqs. (C-15a)-(C-15d) for every pair of hypothesis densities.
///
/// # Errors
/// Densities of different dimensions, or a hypothesis count mismatch.
pub(crate) fn pairwise_table(
    hypotheses: Vec<Hypothesis>,
    densities: Vec<Gaussian>,
) -> Result<SeparabilityTable, ParityError> {
    require_len("hypothesis densities", hypotheses.len(), densities.len())?;
    let k = hypotheses.len();
    let mut distance = Mat::<f64>::zeros(k, k);
    for i in 0..k {
        for j in 0..i {
            let b = bhattacharyya(&densities[i], &densities[j])?;
            distance[(i, j)] = b;
            distance[(j, i)] = b;
        }
    }
    let mut lower_bound = Mat::<f64>::zeros(k, k);
    let mut upper_bound = Mat::<f64>::zeros(k, k);
    for i in 0..k {
        for j in 0..k {
            let bounds = bhattacharyya_bounds(distance[(i, j)], 0.5)?;
            lower_bound[(i, j)] = bounds.lower;
            upper_bound[(i, j)] = bounds.upper;
        }
    }
    let correlation = Mat::from_fn(k, k, |i, j| (-distance[(i, j)]).exp());
    Ok(SeparabilityTable { hypotheses, densities, distance, correlation, lower_bound, upper_bound })
}
