//! The windowed decision statistic of seed 003 Sec. 5.1.2 (eqs. (5-13)-(5-17)):
//! λ_i = g_iᵀ Σ_{j=0}^{q} v(k+j) over q + 1 residual vectors, with g_i chosen
//! to separate failure i from normal operation.

use crate::error::{ParityError, require_len};
use crate::linalg::{cholesky, cholesky_solve, column, quadratic};
use fdcert_linsys::faer::{Mat, MatRef};

/// λ_i for one window length q.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowedStatistic {
    /// q: the statistic sums q + 1 residual vectors.
    pub q: usize,
    /// g = S⁻¹ v̄ (eq. (5-14)), S the covariance of the sum.
    pub direction: Vec<f64>,
    /// E(λ) under the failure: (q + 1) gᵀ v̄ (eq. (5-16)); it is 0 under H₀ (eq. (5-15)).
    pub mean_under_failure: f64,
    /// var(λ) = gᵀ S g = v̄ᵀ S⁻¹ v̄, the same under both hypotheses (eq. (5-15)).
    pub variance: f64,
    /// B₁₀ = ⅛ E(λ)² / var(λ) = ⅛ (q + 1)² v̄ᵀ S⁻¹ v̄.  The printed eq. (5-17)
    /// has (q + 1) where substituting eqs. (5-15)-(5-16) gives (q + 1)²
    /// (docs/papers/seed003.md R6); for white residuals both read ⅛ (q + 1) v̄ᵀ C⁰⁻¹ v̄.
    pub bhattacharyya: f64,
}

/// λ_i for q = 0..=max_q from the residual lag covariances C_v^i = E[v(k+i)
/// v(k)ᵀ], i = 0..=max_q (each t × t; C_v^{−i} = (C_v^i)ᵀ), and the residual
/// mean v̄ under the failure.
///
/// # Errors
/// Fewer than max_q + 1 lag covariances, mismatched sizes, or a singular S.
///
/// [ref: seed003 eqs. (5-13)-(5-17)]
pub fn windowed_statistics(
    lag_covariances: &[Mat<f64>],
    failure_mean: &[f64],
    max_q: usize,
) -> Result<Vec<WindowedStatistic>, ParityError> {
    if lag_covariances.len() <= max_q {
        return Err(ParityError::Dimension {
            what: "residual lag covariances (lags 0..=q)",
            expected: max_q + 1,
            found: lag_covariances.len(),
        });
    }
    let t = failure_mean.len();
    for c in lag_covariances {
        require_len("residual lag covariance rows", t, c.nrows())?;
        require_len("residual lag covariance columns", t, c.ncols())?;
    }
    (0..=max_q).map(|q| one_window(lag_covariances, failure_mean, q)).collect()
}

/// S = Σ_{a,b=0}^{q} C_v^{a−b}: the covariance of Σ_{j=0}^{q} v(k+j).
fn sum_covariance(lags: &[Mat<f64>], q: usize) -> Mat<f64> {
    let t = lags[0].nrows();
    let mut s = Mat::<f64>::zeros(t, t);
    for a in 0..=q {
        for b in 0..=q {
            let block: MatRef<'_, f64> = if a >= b { lags[a - b].as_ref() } else { lags[b - a].transpose() };
            s += block;
        }
    }
    s
}

fn one_window(lags: &[Mat<f64>], mean: &[f64], q: usize) -> Result<WindowedStatistic, ParityError> {
    let s = sum_covariance(lags, q);
    let l = cholesky("covariance of the windowed residual sum", s.as_ref())?;
    let g_col = cholesky_solve(l.as_ref(), column(mean).as_ref());
    let g: Vec<f64> = (0..g_col.nrows()).map(|i| g_col[(i, 0)]).collect();
    let variance = quadratic(&g, s.as_ref(), &g);
    let mean_under_failure = (q + 1) as f64 * g.iter().zip(mean).map(|(a, b)| a * b).sum::<f64>();
    Ok(WindowedStatistic {
        q,
        bhattacharyya: mean_under_failure * mean_under_failure / (8.0 * variance),
        direction: g,
        mean_under_failure,
        variance,
    })
}
