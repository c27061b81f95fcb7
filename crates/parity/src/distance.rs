//! Distances between Gaussian hypotheses (seed 003 Sec. 4, Appendix A-3):
//! I-divergence (Kullback–Leibler, eq. (A-3-17)), J-divergence (eqs. (4-19),
//! (A-3-18b)), Bhattacharyya distance in the determinant form of eq. (C-15a)
//! (the square-root forms printed as (4-20), (A-3-25) are wrong for
//! non-commuting covariances, docs/papers/seed003.md R2), the Mahalanobis case, and the
//! moment-matched Gaussian of a weighted sum of Gaussians (eqs. (4-17)-(4-18)).
//!
//! Accuracy: the log-determinants come from Cholesky factors and the
//! quadratic forms from triangular solves, so each distance carries a
//! relative error of a few ε·κ(Σ); tests/reference.rs checks 1e-10 against numpy.

use crate::error::{ParityError, invalid, require_len};
use crate::linalg::{cholesky, column, forward_solve, ln_det_from_cholesky, require_finite, symmetrized};
use fdcert_linsys::faer::{Mat, MatRef};

/// A Gaussian N(mean, covariance) with a positive-definite covariance.
#[derive(Debug, Clone, PartialEq)]
pub struct Gaussian {
    mean: Vec<f64>,
    covariance: Mat<f64>,
    chol: Mat<f64>,
}

impl Gaussian {
    /// N(mean, covariance).
    ///
    /// # Errors
    /// Mismatched sizes, non-finite entries, or a covariance that is not
    /// positive definite ([`ParityError::NotPositiveDefinite`]).
    ///
    /// [ref: support]
    pub fn new(mean: Vec<f64>, covariance: MatRef<'_, f64>) -> Result<Self, ParityError> {
        require_len("covariance rows", mean.len(), covariance.nrows())?;
        require_len("covariance columns", mean.len(), covariance.ncols())?;
        require_finite("covariance", covariance)?;
        if let Some(&m) = mean.iter().find(|m| !m.is_finite()) {
            return Err(invalid("mean entry", m, "finite"));
        }
        let covariance = symmetrized(covariance);
        let chol = cholesky("covariance", covariance.as_ref())?;
        Ok(Gaussian { mean, covariance, chol })
    }

    /// The mean.
    ///
    /// [ref: support]
    pub fn mean(&self) -> &[f64] {
        &self.mean
    }

    /// The covariance.
    ///
    /// [ref: support]
    pub fn covariance(&self) -> MatRef<'_, f64> {
        self.covariance.as_ref()
    }

    /// The dimension.
    ///
    /// [ref: support]
    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    fn ln_det(&self) -> f64 {
        ln_det_from_cholesky(self.chol.as_ref())
    }

    /// dᵀ Σ⁻¹ d.
    fn inverse_quadratic(&self, d: &[f64]) -> f64 {
        let y = forward_solve(self.chol.as_ref(), column(d).as_ref());
        (0..y.nrows()).map(|i| y[(i, 0)].powi(2)).sum()
    }

    /// tr(Σ⁻¹ M) = ‖L⁻¹ M L⁻ᵀ‖ trace, via two triangular solves.
    fn inverse_trace(&self, m: MatRef<'_, f64>) -> f64 {
        let y = forward_solve(self.chol.as_ref(), m);
        let z = forward_solve(self.chol.as_ref(), y.transpose());
        (0..z.nrows()).map(|i| z[(i, i)]).sum()
    }

    /// The Gaussian of W x for x ~ self: N(W m, W Σ Wᵀ) (a parity residual WᵀY, eqs. (4-19)-(4-20)).
    ///
    /// # Errors
    /// W has the wrong width, or W Σ Wᵀ is singular (W rank deficient).
    ///
    /// [ref: seed003 eqs. (4-19)-(4-20)]
    pub fn transformed(&self, w: MatRef<'_, f64>) -> Result<Gaussian, ParityError> {
        require_len("transform columns", self.dim(), w.ncols())?;
        let mean = (0..w.nrows()).map(|i| (0..w.ncols()).map(|j| w[(i, j)] * self.mean[j]).sum()).collect();
        let cov = w * &self.covariance * w.transpose();
        Gaussian::new(mean, cov.as_ref())
    }

    /// The Gaussian with the first two moments of Σ_ℓ p_ℓ N(m_ℓ, Σ_ℓ)
    /// (eqs. (4-17)-(4-18), (5-4), (C-22)): mean Σ p_ℓ m_ℓ, covariance
    /// Σ p_ℓ [Σ_ℓ + (m_ℓ − m)(m_ℓ − m)ᵀ].
    ///
    /// # Errors
    /// No components, mismatched dimensions, weights that are negative or do
    /// not sum to 1 within 1e-9.
    ///
    /// [ref: seed003 eqs. (4-17)-(4-18); seed003 eq. (5-4); seed003 eq. (C-22)]
    pub fn moment_match(components: &[(f64, Gaussian)]) -> Result<Gaussian, ParityError> {
        let first =
            components.first().ok_or(ParityError::Dimension { what: "mixture components", expected: 1, found: 0 })?;
        let n = first.1.dim();
        let total: f64 = components.iter().map(|(w, _)| w).sum();
        if components.iter().any(|(w, _)| !(*w >= 0.0 && w.is_finite())) || (total - 1.0).abs() > 1e-9 {
            return Err(invalid("sum of the mixture weights", total, "1, with every weight >= 0"));
        }
        let mut mean = vec![0.0; n];
        for (w, g) in components {
            require_len("mixture component dimension", n, g.dim())?;
            mean.iter_mut().zip(&g.mean).for_each(|(m, x)| *m += w * x);
        }
        let mut cov = Mat::<f64>::zeros(n, n);
        for (w, g) in components {
            cov +=
                Mat::from_fn(n, n, |i, j| w * (g.covariance[(i, j)] + (g.mean[i] - mean[i]) * (g.mean[j] - mean[j])));
        }
        Gaussian::new(mean, cov.as_ref())
    }
}

fn require_same_dim(a: &Gaussian, b: &Gaussian) -> Result<Vec<f64>, ParityError> {
    require_len("hypothesis dimension", a.dim(), b.dim())?;
    Ok(a.mean.iter().zip(&b.mean).map(|(x, y)| x - y).collect())
}

/// The I-divergence I_FN = ∫ p_F ln(p_F / p_N) (eq. (A-3-17), corrected as docs/papers/seed003.md R18):
/// ½[ln det Σ_N − ln det Σ_F + tr(Σ_N⁻¹ Σ_F) − t + Δᵀ Σ_N⁻¹ Δ], Δ = m_F − m_N.
///
/// # Errors
/// Different dimensions.
///
/// [ref: seed003 eq. (A-3-17)]
pub fn i_divergence(f: &Gaussian, n: &Gaussian) -> Result<f64, ParityError> {
    let delta = require_same_dim(f, n)?;
    let t = f.dim() as f64;
    Ok(0.5 * (n.ln_det() - f.ln_det() + n.inverse_trace(f.covariance.as_ref()) - t + n.inverse_quadratic(&delta)))
}

/// The J-divergence J = I_FN + I_NF (eqs. (4-19), (A-3-18b)):
/// ½ tr(Σ_F Σ_N⁻¹ + Σ_N Σ_F⁻¹) − t + ½ Δᵀ(Σ_F⁻¹ + Σ_N⁻¹)Δ.
///
/// # Errors
/// Different dimensions.
///
/// [ref: seed003 eq. (4-19); seed003 eq. (A-3-18b)]
pub fn j_divergence(a: &Gaussian, b: &Gaussian) -> Result<f64, ParityError> {
    Ok(i_divergence(a, b)? + i_divergence(b, a)?)
}

/// The Bhattacharyya distance B = −ln ∫ √(p₁ p₂) (eqs. (4-14), (C-15a)):
/// ⅛ Δᵀ S̄⁻¹ Δ + ½ ln(det S̄ / √(det Σ₁ det Σ₂)), S̄ = (Σ₁ + Σ₂)/2.
///
/// # Errors
/// Different dimensions.
///
/// [ref: seed003 eq. (4-14); seed003 eq. (C-15a)]
pub fn bhattacharyya(a: &Gaussian, b: &Gaussian) -> Result<f64, ParityError> {
    let delta = require_same_dim(a, b)?;
    let n = a.dim();
    let mean_cov = Mat::from_fn(n, n, |i, j| 0.5 * (a.covariance[(i, j)] + b.covariance[(i, j)]));
    let average = Gaussian::new(vec![0.0; n], mean_cov.as_ref())?;
    Ok(average.inverse_quadratic(&delta) / 8.0 + 0.5 * (average.ln_det() - 0.5 * (a.ln_det() + b.ln_det())))
}

/// The Mahalanobis distance d² = Δᵀ Σ⁻¹ Δ (eqs. (A-3-20)-(A-3-22)): for equal
/// covariances I = d²/2, J = d², B = d²/8.
///
/// # Errors
/// Mismatched sizes or a covariance that is not positive definite.
///
/// [ref: seed003 eqs. (A-3-20)-(A-3-22)]
pub fn mahalanobis(delta: &[f64], covariance: MatRef<'_, f64>) -> Result<f64, ParityError> {
    let g = Gaussian::new(vec![0.0; delta.len()], covariance)?;
    Ok(g.inverse_quadratic(delta))
}
