//! Moments of the weighted sum of squared residuals (WSSR) over a window
//! (seed 003 eqs. (5-36)-(5-38), Theorem 3.3 of Appendix A):
//! d = Σ_{k=0}^{N−1} v(k)ᵀ W⁻¹ v(k) for a stationary Gaussian residual with
//! mean m and lag covariances C^i = E[(v(k+i) − m)(v(k) − m)ᵀ].
//!
//! The printed variance (5-38) is wrong whenever the residual has a mean or is
//! correlated (for white residuals it gives 2N tr(W⁻¹C⁰)² − N(N−1) tr²(W⁻¹C⁰),
//! negative for N > 3; docs/papers/seed003.md R13).  This module uses the Gaussian
//! identity E[x₁ᵀAx₁ x₂ᵀBx₂] − E[x₁ᵀAx₁]E[x₂ᵀBx₂] = 2 tr(A P₁₂ B P₂₁) + 4 m₁ᵀ A P₁₂ B m₂,
//! proved by Monte Carlo in tests/wssr.rs.

use crate::error::{ParityError, invalid, require_len};
use crate::linalg::{column, require_finite};
use fdcert_linsys::faer::{Mat, MatRef};

/// Mean and variance of the WSSR statistic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WssrMoments {
    /// E\[d\] = N (tr(W⁻¹ C⁰) + mᵀ W⁻¹ m) (eq. (5-37) with a centred C⁰).
    pub mean: f64,
    /// Var\[d\] = Σ_k Σ_j \[2 tr(W⁻¹ P_kj W⁻¹ P_jk) + 4 mᵀ W⁻¹ P_kj W⁻¹ m\], P_kj = C^{k−j}.
    pub variance: f64,
}

/// The WSSR moments over `window` = N samples with weight inverse `w_inv`
/// (symmetric), residual mean `mean` and lag covariances `lags` (lags 0..N−1).
///
/// # Errors
/// N = 0, fewer than N lag covariances, mismatched sizes, a non-symmetric or
/// non-finite weight.
///
/// [ref: seed003 eqs. (5-36)-(5-38)]
pub fn wssr_moments(
    lags: &[Mat<f64>],
    mean: &[f64],
    w_inv: MatRef<'_, f64>,
    window: usize,
) -> Result<WssrMoments, ParityError> {
    if window == 0 {
        return Err(invalid("WSSR window N", 0.0, "at least 1"));
    }
    if lags.len() < window {
        return Err(ParityError::Dimension {
            what: "residual lag covariances (lags 0..N−1)",
            expected: window,
            found: lags.len(),
        });
    }
    let t = mean.len();
    require_len("W⁻¹ rows", t, w_inv.nrows())?;
    require_len("W⁻¹ columns", t, w_inv.ncols())?;
    require_finite("W⁻¹", w_inv)?;
    for i in 0..t {
        for j in 0..i {
            if (w_inv[(i, j)] - w_inv[(j, i)]).abs() > 1e-12 * (w_inv[(i, j)].abs() + w_inv[(j, i)].abs()) {
                return Err(invalid("W⁻¹", w_inv[(i, j)] - w_inv[(j, i)], "symmetric (this is W⁻¹[i,j] − W⁻¹[j,i])"));
            }
        }
    }
    for c in &lags[..window] {
        require_len("lag covariance rows", t, c.nrows())?;
        require_len("lag covariance columns", t, c.ncols())?;
    }
    let m = column(mean);
    let wm = w_inv * &m;
    let trace = |x: &Mat<f64>| (0..x.nrows()).map(|i| x[(i, i)]).sum::<f64>();
    let c0 = &lags[0];
    let mean_value = window as f64 * (trace(&(w_inv * c0)) + (m.transpose() * &wm)[(0, 0)]);
    // Σ over d = k − j of (N − |d|)·term(d); term(−d) = term(d).
    let term = |p: &Mat<f64>| {
        let a = w_inv * p;
        2.0 * trace(&(&a * w_inv * p.transpose())) + 4.0 * (wm.transpose() * p * &wm)[(0, 0)]
    };
    let mut variance = window as f64 * term(c0);
    for (d, p) in lags.iter().enumerate().take(window).skip(1) {
        variance += 2.0 * (window - d) as f64 * term(p);
    }
    Ok(WssrMoments { mean: mean_value, variance })
}
